//! Whole legs: what the high level really asks of the low level and a door trial does
//! not see — from a door through every corner and dead end to the next landmark, by
//! [`Driver::take`].

use maze::{DoorId, Exit, Heading, Maze};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Sim};

use super::start::{StartLimits, random_start};
use super::stats::{Outcome, TrialStats};
use crate::SkillsError;
use crate::driver::{Driver, DriverConfig, Landmark, Leg, Skills};
use crate::frame::Frame;

/// Whole-leg trial settings: what the high level really asks of the low level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegsConfig {
    /// Largest |lateral offset| of the start, metres (±3 cm, as the door trials).
    pub max_offset_m: f32,
    /// Largest |heading error| of the start, radians (±10°).
    pub max_heading: f32,
    /// The start lies this far at most behind the approach cell's centre, metres (the
    /// high level puts the robot just inside the cell's entry edge, 14 cm behind it).
    pub max_back_m: f32,
    /// Time cap: this many seconds…
    pub cap_base_s: f32,
    /// … plus this many per metre of the topological route (the forward action drives
    /// at 4.1 cm/s, about 24 s per metre).
    pub cap_per_m_s: f32,
    /// The driver's switching settings.
    pub driver: DriverConfig,
}

impl Default for LegsConfig {
    fn default() -> Self {
        LegsConfig {
            max_offset_m: 0.03,
            max_heading: 10f32.to_radians(),
            max_back_m: 0.14,
            cap_base_s: 60.0,
            cap_per_m_s: 50.0,
            driver: DriverConfig::default(),
        }
    }
}

/// One leg of a maze: a door, an exit it offers, and where the topology says the
/// robot must arrive next (after turning around in a dead-end on the way, if any).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegSpec {
    /// The door the leg starts at.
    pub door: DoorId,
    /// The exit commanded there.
    pub exit: Exit,
    /// The landmark the leg must end on.
    pub expect: Landmark,
    /// The route turns around in a dead-end.
    pub dead_end: bool,
    /// Route length, metres (both ways through a dead-end).
    pub length_m: f32,
}

/// Every (door, exit) leg of `maze` whose end the topology defines: the next door or
/// goal, or, past a dead-end, the door or goal met on the way back. Legs whose way back
/// from a dead-end meets another dead-end are left out (no landmark to arrive at).
pub fn leg_specs(maze: &Maze) -> Vec<LegSpec> {
    use maze::Place;
    let topo = maze.topology();
    let mut out = Vec::new();
    for (door, d) in topo.door_ids().zip(topo.doors()) {
        for exit in d.label.kind.exits() {
            let edge = topo.follow(door, exit);
            let mut length_m = edge.length_m;
            let mut dead_end = false;
            let mut to = edge.to;
            if let Place::DeadEnd(c) = to {
                let n = edge.cells.len();
                if n < 2 {
                    continue;
                }
                let (a, b) = (edge.cells[n - 1], edge.cells[n - 2]);
                let Some(back) = Heading::ALL.into_iter().find(|&h| a.step(h) == b) else {
                    continue;
                };
                let ret = topo.follow_from(c, back);
                length_m += ret.length_m;
                dead_end = true;
                to = ret.to;
            }
            let expect = match to {
                Place::Door(x) => Landmark::Door(x),
                Place::Goal(g, h) => Landmark::Goal(g, h),
                Place::DeadEnd(_) => continue,
            };
            out.push(LegSpec {
                door,
                exit,
                expect,
                dead_end,
                length_m,
            });
        }
    }
    out
}

/// Runs leg trials `range` in `maze`: trial `i` drives leg `i mod n` of
/// [`leg_specs`] with seed `seed + i`. An empty statistic if the maze has no leg.
pub fn legs(
    skills: &Skills,
    maze: &Maze,
    cfg: &LegsConfig,
    range: std::ops::Range<usize>,
    seed: u64,
) -> Result<TrialStats, SkillsError> {
    let specs = leg_specs(maze);
    let mut stats = TrialStats::default();
    if specs.is_empty() {
        return Ok(stats);
    }
    for i in range {
        let spec = specs[i % specs.len()];
        let (outcome, t) = leg_trial(skills, maze, &spec, cfg, seed.wrapping_add(i as u64))?;
        stats.record(outcome, t, spec.dead_end);
    }
    Ok(stats)
}

/// One leg trial: a random start in the door's approach cell (offset, heading, and
/// how far behind the cell's centre, within the limits), [`Driver::take`] with the
/// leg's exit, judged by the landmark it ends on. Returns the outcome and the seconds.
pub fn leg_trial(
    skills: &Skills,
    maze: &Maze,
    spec: &LegSpec,
    cfg: &LegsConfig,
    seed: u64,
) -> Result<(Outcome, f32), SkillsError> {
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(maze, EpuckConfig::default(), seed ^ 0x2545_f491_4f6c_dd1d)
        .expect("the built-in configuration passes its check");
    let no_door = || SkillsError::NoDoor {
        maze: maze.source().to_string(),
        action: spec.exit.name(),
    };
    let d = *maze.topology().door_at(spec.door).ok_or_else(no_door)?;
    let f = Frame::through(maze, d.approach, d.heading);
    // Approached from a one-cell dead-end (a stub next to the junction), nothing lies
    // behind the cell: the robot starts no further back than its centre.
    let max_back_m = if maze.is_open(d.approach.step(d.heading.opposite())) {
        cfg.max_back_m
    } else {
        0.0
    };
    let limits = StartLimits {
        max_offset_m: cfg.max_offset_m,
        max_heading: cfg.max_heading,
        max_back_m,
    };
    sim.set_pose(random_start(&f, limits, &mut rng))?;
    let mut driver = Driver::with_config(skills, maze, cfg.driver);
    let cap = cfg.cap_base_s + cfg.cap_per_m_s * spec.length_m;
    let leg = driver.take(&mut sim, spec.exit, cap);
    Ok((judge_leg(&leg, spec.expect), leg.time_s))
}

/// A leg's outcome against the landmark it should end on: a collision first, then no
/// landmark (time-out), then the right landmark (a goal in any facing) or a wrong one.
pub fn judge_leg(leg: &Leg, expect: Landmark) -> Outcome {
    if leg.collisions > 0 {
        return Outcome::Collision;
    }
    match (leg.arrived, expect) {
        (None, _) => Outcome::Timeout,
        (Some(Landmark::Goal(g, _)), Landmark::Goal(e, _)) if g == e => Outcome::Success,
        (Some(a), e) if a == e => Outcome::Success,
        _ => Outcome::WrongWay,
    }
}

/// A validation score from the leg trials: successful legs over `mazes`, `trials`
/// trials each (at least every leg once), seeds of its own.
pub fn legs_score(
    skills: &Skills,
    mazes: &[Maze],
    trials: usize,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let cfg = LegsConfig {
        driver,
        ..LegsConfig::default()
    };
    let mut ok = 0usize;
    for m in mazes {
        let n = trials.max(leg_specs(m).len());
        if let Ok(s) = legs(skills, m, &cfg, 0..n, seed) {
            ok += s.successes();
        }
    }
    ok as f32
}
