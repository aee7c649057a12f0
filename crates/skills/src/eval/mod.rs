//! The low-level evaluation of §3.5 and what the high level asks beyond it, one module per
//! trial family, one statistic ([`TrialStats`]) and one random start ([`random_start`])
//! for all of them:
//!
//! * [`converge`]: convergence to the centre line from 6 offsets × 8 headings (Fig. 3.11);
//! * door actions (Table 3.4) by two protocols: [`doors`], teleported trials near the
//!   centre of a door's approach cell (`--protocol trials`), and [`laps`], the thesis's
//!   continuous driving of Fig. 3.19 (`--protocol laps`);
//! * [`legs`]: whole legs from a door through every corner and dead end to the next
//!   landmark, by [`crate::Driver::take`];
//! * [`dead_ends`]: dead-end turnarounds, approached as a leg would.
//!
//! [`evaluate`] schedules all of them over rayon's threads and returns the typed
//! [`EvalReport`] the CLI prints.

mod converge;
mod dead_ends;
mod doors;
mod laps;
mod legs;
mod report;
mod start;
mod stats;

pub use converge::{
    ConvergeConfig, ConvergeReport, ConvergeTrial, converge, converge_score, converge_starts,
};
pub use dead_ends::{
    DeadEndApproach, dead_end_approach, dead_end_approaches, dead_end_cells, dead_end_trial,
    dead_ends,
};
pub use doors::{
    DoorTrial, DoorsConfig, door_route, door_start, door_trial, doors, doors_offering, doors_score,
};
pub use laps::{LapLeg, LapStats, LapsConfig, laps, laps_traced};
pub use legs::{LegSpec, LegsConfig, judge_leg, leg_specs, leg_trial, legs, legs_score};
pub use report::{
    ConvergeSummary, DoorFigures, EvalConfig, EvalReport, LapFigures, Protocol, evaluate,
};
pub use start::{StartLimits, random_start};
pub use stats::{Outcome, TrialStats};
