//! The high level (thesis ch. 4): door-state SMDP Q-learning over a maze's topology,
//! multi-goal paths and tours, the oracle that judges them, the experience graph
//! planner, and adaptation to blocked corridors.
//!
//! * [`World`] — the state space: doors (3 per junction), goal and start facings;
//!   two actions each (a door's exits, or forward / invert direction in a corridor).
//! * [`LowLevel`] — what the layer below must do: reset, take an exit to the next
//!   landmark, invert, place obstacles. [`SimLowLevel`] drives the simulated E-puck
//!   with the learned skills; [`CorridorTimeModel`] is the corridor-time model
//!   over the topology (fast, no physics: for tests and quick runs).
//! * [`Trainer`] — Q-learning episodes (§4.2, Eq. 4.1), one decision at a time, with
//!   visits, steps, reward sums, Alg. 6's path memory and the experience graph.
//! * [`Oracle`] — shortest-time routes over the true topology with driven edge times.
//! * [`flat`] — a flat Q-learner over (cell, heading) for the §5.2 comparison.
//! * [`Preset`] — chapter 4 as written or this project's defaults (the four settings
//!   that differ, each switchable on its own).
//! * [`paths`] — Alg. 6–8; [`Tour`] — multi-goal tours; [`dynamic`] — §4.4.
//! * [`session`] — the rules every front end follows (low level and seeds, a tour's
//!   training goal and starts, names and route checks), so the CLI and the page agree.
//!
//! Result structs ([`EpisodeStats`], [`GreedyRun`], [`LegResult`], [`TourReport`],
//! [`DynamicReport`] …) are plain data deriving `serde::Serialize` so the CLI and the
//! page serialise them the same way; the working types (world, trainer, tour) are not
//! serialisable. The only file format here is the blocked-door memory (JSON).

pub mod dynamic;
pub mod flat;
pub mod flat_sim;
pub mod graph;
mod lowlevel;
pub mod oracle;
pub mod paths;
pub mod preset;
pub mod report;
pub mod session;
mod sim_ll;
mod topo;
pub mod tour;
pub mod train;
pub mod world;

pub use dynamic::{BlockedMemory, DynamicConfig, DynamicReport, run_dynamic};
pub use graph::ExperienceGraph;
pub use lowlevel::{Arrival, BlockChange, Checkpoint, Landmark, LowLevel, TrailPoint};
pub use oracle::{ORACLE_CAP_S, Oracle};
pub use preset::{Preset, Task};
pub use sim_ll::SimLowLevel;
pub use topo::{CorridorTimeConfig, CorridorTimeModel};
pub use tour::{Decision, LegResult, Planner, Tour, TourConfig, TourEvent, TourReport};
pub use train::{
    EpisodeStats, GreedyRun, MAX_EPISODES, StepInfo, Trainer, TrainerConfig, greedy_run,
};
pub use world::{Action, LOST_SLOWEST_M_PER_S, State, StateId, StateKind, Transition, World};

use maze::{Cell, Heading};

/// Everything that can go wrong in the high level.
#[derive(Debug, thiserror::Error)]
pub enum HierError {
    /// A reset pose the low level refused.
    #[error("cannot put the robot at {cell} heading {heading}: {why}")]
    Pose {
        /// The cell.
        cell: Cell,
        /// The heading.
        heading: Heading,
        /// Why.
        why: String,
    },
    /// Invert direction asked at a door (§4.2.3: corridors only).
    #[error("invert direction is only possible in a corridor, not at door index {}", door.0)]
    InvertAtDoor {
        /// The door.
        door: maze::DoorId,
    },
    /// A goal index that does not exist.
    #[error("goal index {} does not exist (the maze has {goals} goals)", index.0)]
    NoGoal {
        /// The goal asked for.
        index: maze::GoalId,
        /// How many there are.
        goals: usize,
    },
    /// A goal name that does not exist.
    #[error("maze {maze:?} has no goal named {name:?} (goals: {known})")]
    UnknownGoal {
        /// The maze.
        maze: String,
        /// The name asked for.
        name: String,
        /// The names there are.
        known: String,
    },
    /// No goal named where the maze has several.
    #[error("maze {maze:?} has {goals} goals; pick one ({known})")]
    PickGoal {
        /// The maze.
        maze: String,
        /// How many goals it has.
        goals: usize,
        /// Their names.
        known: String,
    },
    /// A route of fewer than two goals.
    #[error("a route needs at least two goals")]
    ShortRoute,
    /// A route that goes from a goal to itself: that leg has nothing to drive.
    #[error("a route cannot go from {goal} to {goal}: name another goal in between")]
    RepeatedGoal {
        /// The goal named twice in a row.
        goal: String,
    },
    /// A name (of a planner, a low level) that names nothing.
    #[error("unknown {what} {name:?} ({known})")]
    UnknownName {
        /// What was named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names there are.
        known: String,
    },
    /// The simulated robot asked for without its low-level tables.
    #[error("the low-level tables are not loaded: the simulated robot cannot drive")]
    NoTables,
    /// No start to train from.
    #[error("maze {maze:?} has no start pose to train from (besides the goal itself)")]
    NoStarts {
        /// The maze.
        maze: String,
    },
    /// A loaded Q table of the wrong shape.
    #[error("the Q table has {states} states × {actions} actions; this maze needs {want} × 2")]
    TableShape {
        /// Its states.
        states: usize,
        /// Its actions.
        actions: usize,
        /// The states wanted.
        want: usize,
    },
    /// A bad blocked-memory file.
    #[error("blocked-door memory {path}: {why}")]
    Memory {
        /// The file.
        path: String,
        /// What is wrong.
        why: String,
    },
    /// A file that could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A configuration field out of range ([`TrainerConfig::check`]).
    #[error(transparent)]
    Config(#[from] bounds::RangeError),
    /// A file that could not be read or written (the error names it).
    #[error(transparent)]
    File(#[from] files::FileError),
    /// A saved high level that does not fit.
    #[error("high-level table: {0}")]
    Knowledge(String),
    /// The low level failed.
    #[error("low level: {0}")]
    LowLevel(String),
}

/// The index of the goal named `name` in `maze`, or an error listing the names.
pub fn goal_index(maze: &maze::Maze, name: &str) -> Result<maze::GoalId, HierError> {
    maze.goal_index(name).ok_or_else(|| HierError::UnknownGoal {
        maze: maze.name.clone(),
        name: name.to_string(),
        known: maze
            .goals
            .iter()
            .map(|g| g.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

#[cfg(test)]
mod tests;
