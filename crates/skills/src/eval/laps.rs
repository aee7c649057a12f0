//! The thesis's evaluation protocol of Fig. 3.19 (`--protocol laps`, §3.5): the robot is
//! placed once and drives on and on; at every door it takes the action under evaluation,
//! turns the corners (and dead ends) on the way by itself and goes on into the next lap.
//! A door that does not offer the action is passed by another of its exits, drawn at
//! random — such a leg is a *transfer*, not a trial. Every leg is judged by the landmark
//! the topology says it ends on ([`super::judge_leg`]); a failure (collision, wrong exit
//! or landmark, stall or time-out) is counted, and only then is the robot put back, at
//! the approach of the door it should have reached.

use maze::{DoorId, Exit, Maze, Place};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use serde::Serialize;
use sim::{EpuckConfig, Sim};

use super::doors::doors_offering;
use super::legs::{LegSpec, judge_leg, leg_specs};
use super::start::{StartLimits, random_start};
use super::stats::{Outcome, TrialStats};
use crate::SkillsError;
use crate::driver::{Driver, DriverConfig, Landmark, Leg, Skills};
use crate::frame::Frame;

/// Settings of the laps protocol.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LapsConfig {
    /// Door actions under evaluation to drive (500 in Table 3.4).
    pub laps: usize,
    /// Where the robot is put, at the start and after a failure: within these limits of
    /// the approach cell's centre line (±3 cm, ±10°, as the teleported trials).
    pub start: StartLimits,
    /// Time cap of a leg: this many seconds…
    pub cap_base_s: f32,
    /// … plus this many per metre of the leg's topological route.
    pub cap_per_m_s: f32,
    /// The driver's switching settings.
    pub driver: DriverConfig,
}

impl Default for LapsConfig {
    fn default() -> Self {
        LapsConfig {
            laps: 500,
            start: StartLimits {
                max_offset_m: 0.03,
                max_heading: 10f32.to_radians(),
                max_back_m: 0.0,
            },
            cap_base_s: 60.0,
            cap_per_m_s: 50.0,
            driver: DriverConfig::default(),
        }
    }
}

/// What one laps run of one action produced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LapStats {
    /// The legs that started with the action under evaluation: the Table 3.4 figure.
    pub doors: TrialStats,
    /// The legs through doors that do not offer the action, and the drives on from a goal
    /// cell to the next door.
    pub transfers: TrialStats,
    /// Times the robot was put back after a failure.
    pub resets: usize,
    /// Simulated seconds driven.
    pub time_s: f32,
}

impl LapStats {
    /// Adds another run.
    pub fn merge(&mut self, o: &LapStats) {
        self.doors.merge(&o.doors);
        self.transfers.merge(&o.transfers);
        self.resets += o.resets;
        self.time_s += o.time_s;
    }
}

/// One leg of a laps run, as [`laps_traced`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LapLeg {
    /// The door it started at.
    pub door: DoorId,
    /// The exit taken there.
    pub exit: Exit,
    /// It started with the action under evaluation (a trial, not a transfer).
    pub counted: bool,
    /// The robot was put there after a failure (or at the start), not driven there.
    pub put_back: bool,
    /// The pose it started from.
    pub start: sim::Pose,
    /// The landmark the topology says it ends on (`None`: dead end to dead end).
    pub expect: Option<Landmark>,
    /// What the driver reached.
    pub leg: Leg,
    /// How it was judged.
    pub outcome: Outcome,
}

/// Drives the laps protocol for `exit` in `maze` with seed `seed` until `cfg.laps` door
/// actions have been judged (the robot starts at the first door offering it).
///
/// # Errors
/// No door of `maze` offers `exit` ([`SkillsError::NoDoor`]); a pose refused.
pub fn laps(
    skills: &Skills,
    maze: &Maze,
    exit: Exit,
    cfg: &LapsConfig,
    seed: u64,
) -> Result<LapStats, SkillsError> {
    laps_traced(skills, maze, exit, cfg, seed, |_| {})
}

/// [`laps`], calling `on_leg` after every leg from a door (not the drives on from a goal
/// cell): for the probes that trace where the laps fail.
///
/// # Errors
/// As [`laps`].
pub fn laps_traced(
    skills: &Skills,
    maze: &Maze,
    exit: Exit,
    cfg: &LapsConfig,
    seed: u64,
    mut on_leg: impl FnMut(&LapLeg),
) -> Result<LapStats, SkillsError> {
    let offering = doors_offering(maze, exit);
    if offering.is_empty() {
        return Err(SkillsError::NoDoor {
            maze: maze.source().to_string(),
            action: exit.name(),
        });
    }
    let topo = maze.topology();
    let specs = leg_specs(maze);
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(maze, EpuckConfig::default(), seed ^ 0x6c8e_9cf5_7093_2bd5)
        .expect("the built-in configuration passes its check");
    let mut driver = Driver::with_config(skills, maze, cfg.driver);
    let mut stats = LapStats::default();
    let put_at = |sim: &mut Sim, door: DoorId, rng: &mut Pcg32| -> Result<(), SkillsError> {
        let d = &topo.doors()[door];
        let f = Frame::through(maze, d.approach, d.heading);
        sim.set_pose(random_start(&f, cfg.start, rng))?;
        Ok(())
    };
    put_at(&mut sim, offering[0], &mut rng)?;
    let mut door = offering[0];
    let mut next_offering = 1;
    // Every counted leg is one trial; a maze whose transfers never lead back to a door
    // offering the action would loop for ever, so legs are capped too.
    let max_legs = cfg.laps.saturating_mul(20).max(100);
    let mut legs = 0;
    let mut put_back = true;
    while stats.doors.trials < cfg.laps && legs < max_legs {
        legs += 1;
        let exits = topo.exits(door);
        let counted = exits.contains(&exit);
        let e = if counted {
            exit
        } else {
            exits[rng.random_range(0..exits.len())]
        };
        let spec: Option<&LegSpec> = specs.iter().find(|s| s.door == door && s.exit == e);
        let length_m = spec.map_or_else(|| topo.follow(door, e).length_m, |s| s.length_m);
        let start = sim.pose();
        let leg = driver.take(&mut sim, e, cfg.cap_base_s + cfg.cap_per_m_s * length_m);
        stats.time_s += leg.time_s;
        // A leg with no landmark at its end (dead end to dead end) is judged by what it
        // reached: any door.
        let outcome = match spec {
            Some(s) => judge_leg(&leg, s.expect),
            None => match leg.arrived {
                _ if leg.collisions > 0 => Outcome::Collision,
                Some(Landmark::Door(_)) => Outcome::Success,
                Some(Landmark::Goal(..)) => Outcome::WrongWay,
                None => Outcome::Timeout,
            },
        };
        let dead_end = spec.is_some_and(|s| s.dead_end);
        if counted {
            stats.doors.record(outcome, leg.time_s, dead_end);
        } else {
            stats.transfers.record(outcome, leg.time_s, dead_end);
        }
        on_leg(&LapLeg {
            door,
            exit: e,
            counted,
            put_back,
            start,
            expect: spec.map(|s| s.expect),
            leg,
            outcome,
        });
        put_back = false;
        let mut at = (outcome == Outcome::Success)
            .then_some(leg.arrived)
            .flatten();
        // From a goal cell the robot drives on to the next door (not a trial).
        if let Some(Landmark::Goal(..)) = at {
            let on = driver.take(&mut sim, Exit::Forward, cfg.cap_base_s);
            stats.time_s += on.time_s;
            let ok = on.collisions == 0 && matches!(on.arrived, Some(Landmark::Door(_)));
            let outcome = match on.arrived {
                _ if on.collisions > 0 => Outcome::Collision,
                None => Outcome::Timeout,
                _ if ok => Outcome::Success,
                _ => Outcome::WrongWay,
            };
            stats.transfers.record(outcome, on.time_s, false);
            at = if ok { on.arrived } else { None };
        }
        door = match at {
            Some(Landmark::Door(d)) => d,
            _ => {
                // Put back at the door the leg should have reached, or at the next door
                // offering the action when it should have reached a goal.
                let target = match spec.map(|s| s.expect) {
                    Some(Landmark::Door(d)) => d,
                    _ => match topo.follow(door, e).to {
                        Place::Door(d) => d,
                        _ => {
                            let d = offering[next_offering % offering.len()];
                            next_offering += 1;
                            d
                        }
                    },
                };
                stats.resets += 1;
                put_back = true;
                put_at(&mut sim, target, &mut rng)?;
                target
            }
        };
    }
    Ok(stats)
}
