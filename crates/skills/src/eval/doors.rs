//! The door trials of Table 3.4 as teleported trials (`--protocol trials`): the robot is
//! put at a random pose near the centre of a door's approach cell and takes one door
//! action; [`crate::eval::laps`] is the thesis's continuous protocol.

use maze::{Cell, DoorId, Exit, Heading, Maze};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Platform, Pose, Sim, wrap_angle};

use super::start::{StartLimits, random_start};
use super::stats::{Outcome, TrialStats};
use crate::SkillsError;
use crate::driver::{Driver, DriverConfig, Mode, Skills};
use crate::frame::Frame;

/// Door-trial settings (§3.5, Table 3.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoorsConfig {
    /// Trials per action.
    pub trials: usize,
    /// Largest |lateral offset| of the start, metres (±3 cm).
    pub max_offset_m: f32,
    /// Largest |heading error| of the start, radians (±10°).
    pub max_heading: f32,
    /// Simulated-time cap per trial, seconds (60).
    pub cap_s: f32,
    /// The driver's switching settings.
    pub driver: DriverConfig,
}

impl Default for DoorsConfig {
    fn default() -> Self {
        DoorsConfig {
            trials: 500,
            max_offset_m: 0.03,
            max_heading: 10f32.to_radians(),
            cap_s: 60.0,
            driver: DriverConfig::default(),
        }
    }
}

/// The doors of `maze` that offer `exit`.
pub fn doors_offering(maze: &Maze, exit: Exit) -> Vec<DoorId> {
    let topo = maze.topology();
    topo.door_ids()
        .filter(|&d| topo.exits(d).contains(&exit))
        .collect()
}

/// The route of a door action: the approach cell, the junction, then the exit
/// corridor's cells up to (not including) the next corner, junction or dead-end, each
/// with the heading of travel.
pub fn door_route(maze: &Maze, door: DoorId, exit: Exit) -> Vec<(Cell, Heading)> {
    let topo = maze.topology();
    let Some(d) = topo.door_at(door) else {
        return Vec::new();
    };
    let out = exit.heading(d.heading);
    let mut route = vec![(d.approach, d.heading), (d.junction, out)];
    let mut c = d.junction.step(out);
    while maze.class(c) == maze::CellClass::Corridor {
        route.push((c, out));
        c = c.step(out);
    }
    if matches!(maze.class(c), maze::CellClass::DeadEnd) {
        route.push((c, out));
    }
    route
}

/// Runs trials `range` of the door action `exit` in `maze`; trial `i` uses the `i`-th
/// door offering it (cyclically) and seed `seed + i`.
pub fn doors(
    skills: &Skills,
    maze: &Maze,
    exit: Exit,
    cfg: &DoorsConfig,
    range: std::ops::Range<usize>,
    seed: u64,
) -> Result<TrialStats, SkillsError> {
    let offering = doors_offering(maze, exit);
    if offering.is_empty() {
        return Err(SkillsError::NoDoor {
            maze: maze.source().to_string(),
            action: exit.name(),
        });
    }
    let mut stats = TrialStats::default();
    for i in range {
        let door = offering[i % offering.len()];
        let s = seed.wrapping_add(i as u64);
        let (outcome, t) = door_trial(skills, maze, door, exit, cfg, s)?;
        stats.record(outcome, t, false);
    }
    Ok(stats)
}

/// A random start in the approach cell of `door`: lateral offset and heading error
/// uniform within the limits, at the cell's centre.
pub fn door_start(
    maze: &Maze,
    door: DoorId,
    max_offset: f32,
    max_heading: f32,
    rng: &mut Pcg32,
) -> Option<Pose> {
    let d = maze.topology().door_at(door)?;
    let f = Frame::through(maze, d.approach, d.heading);
    let limits = StartLimits {
        max_offset_m: max_offset,
        max_heading,
        max_back_m: 0.0,
    };
    Some(random_start(&f, limits, rng))
}

/// A door trial at its start (see [`door_trial`]): the simulator with the robot put
/// near the approach cell's centre, the driver begun on the door action, the route the
/// action must follow, and the collision count at the start.
pub struct DoorTrial<'a> {
    /// The simulator (seeded from the trial's seed).
    pub sim: Sim,
    /// The driver, in the door skill of the action.
    pub driver: Driver<'a>,
    /// [`door_route`] of the door and action.
    pub route: Vec<(Cell, Heading)>,
    /// Collisions before the first step.
    pub collisions_at_start: u64,
}

impl<'a> DoorTrial<'a> {
    /// The trial of `exit` at `door` with seed `seed`, as [`door_trial`] runs it.
    ///
    /// # Errors
    /// No such door ([`SkillsError::NoDoor`]); a start pose refused.
    pub fn start(
        skills: &'a Skills,
        maze: &'a Maze,
        door: DoorId,
        exit: Exit,
        cfg: &DoorsConfig,
        seed: u64,
    ) -> Result<DoorTrial<'a>, SkillsError> {
        let mut rng = Pcg32::seed_from_u64(seed);
        let mut sim = Sim::new(maze, EpuckConfig::default(), seed ^ 0x5851_f42d_4c95_7f2d)
            .expect("the built-in configuration passes its check");
        let start = door_start(maze, door, cfg.max_offset_m, cfg.max_heading, &mut rng)
            .ok_or_else(|| SkillsError::NoDoor {
                maze: maze.source().to_string(),
                action: exit.name(),
            })?;
        sim.set_pose(start)?;
        let mut driver = Driver::with_config(skills, maze, cfg.driver);
        driver.begin(&sim, exit);
        Ok(DoorTrial {
            collisions_at_start: sim.collisions(),
            sim,
            driver,
            route: door_route(maze, door, exit),
        })
    }

    /// The judge after a step (the rules of [`door_trial`]): the outcome once it is
    /// decided, `None` while the trial goes on.
    pub fn judge(&self, maze: &Maze) -> Option<Outcome> {
        if self.sim.collisions() > self.collisions_at_start {
            return Some(Outcome::Collision);
        }
        let p = self.sim.pose();
        let Some(cell) = maze.cell_at(p.x, p.y) else {
            return Some(Outcome::WrongWay);
        };
        let Some(k) = self.route.iter().position(|&(c, _)| c == cell) else {
            return Some(Outcome::WrongWay);
        };
        let mode = self.driver.mode();
        let in_dead_end = maze.class(cell) == maze::CellClass::DeadEnd;
        if k >= 2 && in_dead_end && mode == Mode::DeadEnd {
            return Some(Outcome::Success);
        }
        let heading_out = wrap_angle(p.theta - self.route[k].1.angle()).abs() < 60f32.to_radians();
        (k >= 2 && mode == Mode::Corridor && heading_out).then_some(Outcome::Success)
    }
}

/// One door trial (see [`DoorsConfig`]): success once the robot is back in corridor
/// mode in the exit's corridor heading away from the junction (within 60°), or, for an
/// exit into a dead end, once the turnaround has taken over in the dead-end cell (a door
/// action into a one-cell stub hands over to it there, [`DriverConfig::door_dead_end`]:
/// the door action has brought the robot into its exit, and turning round is the next
/// leg's part, judged by the dead-end trials); wrong way when it leaves the route.
/// Returns the outcome and the seconds taken.
pub fn door_trial(
    skills: &Skills,
    maze: &Maze,
    door: DoorId,
    exit: Exit,
    cfg: &DoorsConfig,
    seed: u64,
) -> Result<(Outcome, f32), SkillsError> {
    let mut t = DoorTrial::start(skills, maze, door, exit, cfg, seed)?;
    let steps = (cfg.cap_s / t.sim.config().control_dt()) as u32;
    for _ in 0..steps {
        t.driver.tick(&mut t.sim);
        if let Some(outcome) = t.judge(maze) {
            return Ok((outcome, t.sim.time_s() as f32));
        }
    }
    Ok((Outcome::Timeout, t.sim.time_s() as f32))
}

/// A validation score for fine-tuning checkpoints: successful door trials (all three
/// actions, `trials` each) in the given training mazes, seeds of its own.
pub fn doors_score(
    skills: &Skills,
    mazes: &[Maze],
    trials: usize,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let cfg = DoorsConfig {
        trials,
        driver,
        ..DoorsConfig::default()
    };
    let mut ok = 0usize;
    for m in mazes {
        for e in [Exit::Forward, Exit::Left, Exit::Right] {
            if let Ok(s) = doors(skills, m, e, &cfg, 0..trials, seed) {
                ok += s.successes();
            }
        }
    }
    ok as f32
}
