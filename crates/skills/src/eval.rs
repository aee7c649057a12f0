//! The low-level evaluation of §3.5: convergence to the centre line from 6 offsets ×
//! 8 headings (Fig. 3.11), and per-door-action fail rates (Table 3.4) — plus what the
//! high level really asks of the low level and a door trial does not see: whole legs
//! ([`legs`]: from a door through every corner and dead-end to the next landmark, by
//! [`Driver::take`]) and dead-end turnarounds ([`dead_ends`]).

use core::f32::consts::PI;

use maze::{Cell, Exit, Heading, Maze};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{Platform, Pose, Sim, SimConfig, wrap_angle};
use tabular::Table;

use crate::SkillsError;
use crate::action::Action;
use crate::discretize;
use crate::driver::{Driver, DriverConfig, Landmark, Mode, Skills};
use crate::frame::{Frame, Local};
use crate::run::StraightRun;

/// Convergence-trial settings (§3.5, Fig. 3.11).
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergeConfig {
    /// Start offsets from the centre line, metres (−9…9 cm, 6 values).
    pub offsets_m: Vec<f32>,
    /// Start headings, radians (−60…60°, 8 values).
    pub headings: Vec<f32>,
    /// Converged: within this lateral offset, metres (1.5 cm)…
    pub tolerance_m: f32,
    /// … and this heading error, radians (10°)…
    pub tolerance_heading: f32,
    /// … reached within this much travel, metres (0.30)…
    pub within_m: f32,
    /// … and held for this much more travel (0.30).
    pub hold_m: f32,
    /// Distance of the start from the dead-end wall behind it, metres.
    pub start_from_wall_m: f32,
    /// Simulated-time cap per trial, seconds.
    pub cap_s: f32,
}

impl Default for ConvergeConfig {
    fn default() -> Self {
        ConvergeConfig {
            offsets_m: vec![-0.09, -0.054, -0.018, 0.018, 0.054, 0.09],
            headings: (0..8)
                .map(|i| (-60.0 + i as f32 * 120.0 / 7.0).to_radians())
                .collect(),
            tolerance_m: 0.015,
            tolerance_heading: 10f32.to_radians(),
            within_m: 0.30,
            hold_m: 0.30,
            start_from_wall_m: 0.45,
            cap_s: 60.0,
        }
    }
}

/// One convergence trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvergeTrial {
    /// Start offset, metres.
    pub offset_m: f32,
    /// Start heading error, radians.
    pub heading: f32,
    /// Travel until the tolerance was entered for good, metres: the distance covered
    /// along the corridor axis, the "space" of Fig. 3.11 ("converges in a space of
    /// about 30 cm", §3.5); `None` if it never was within `within_m` (+ hold).
    pub travel_m: Option<f32>,
    /// The path length of the robot centre up to the same moment, metres.
    pub path_m: Option<f32>,
    /// Mean |offset| over the hold stretch after convergence, metres.
    pub mean_abs_offset_m: f32,
    /// Collisions during the trial.
    pub collisions: u64,
}

/// The `"converge"` figures.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergeReport {
    /// Every trial.
    pub trials: Vec<ConvergeTrial>,
}

impl ConvergeReport {
    /// Trials that converged without collision.
    pub fn converged(&self) -> usize {
        self.trials
            .iter()
            .filter(|t| t.travel_m.is_some() && t.collisions == 0)
            .count()
    }

    /// Largest travel to convergence over the converged trials, metres.
    pub fn max_travel_m(&self) -> f32 {
        self.trials
            .iter()
            .filter_map(|t| t.travel_m)
            .fold(0.0, f32::max)
    }

    /// Largest path length to convergence over the converged trials, metres.
    pub fn max_path_m(&self) -> f32 {
        self.trials
            .iter()
            .filter_map(|t| t.path_m)
            .fold(0.0, f32::max)
    }

    /// Mean over converged trials of their mean |offset| after convergence, metres.
    pub fn mean_abs_offset_m(&self) -> f32 {
        let c: Vec<f32> = self
            .trials
            .iter()
            .filter(|t| t.travel_m.is_some())
            .map(|t| t.mean_abs_offset_m)
            .collect();
        if c.is_empty() {
            f32::NAN
        } else {
            c.iter().sum::<f32>() / c.len() as f32
        }
    }

    /// Collisions over all trials.
    pub fn collisions(&self) -> u64 {
        self.trials.iter().map(|t| t.collisions).sum()
    }
}

/// Runs the convergence trials with the corridor (`forward`) table alone in `maze`'s
/// longest straight run, heading from one end toward the other; trial `i` uses seed
/// `seed + i`.
pub fn converge(
    forward: &Table,
    maze: &Maze,
    cfg: &ConvergeConfig,
    seed: u64,
) -> Result<ConvergeReport, SkillsError> {
    let run = StraightRun::longest(maze)
        .ok_or_else(|| SkillsError::NoCorridor(maze.source().to_string()))?;
    let needed = cfg.start_from_wall_m + cfg.within_m + cfg.hold_m + 0.35;
    if run.length_m() < needed {
        return Err(SkillsError::CorridorTooShort {
            maze: maze.source().to_string(),
            length_m: run.length_m(),
            needed_m: needed,
        });
    }
    let mut trials = Vec::new();
    let mut i = 0;
    for &offset_m in &cfg.offsets_m {
        for &heading in &cfg.headings {
            let mut sim = Sim::new(maze, SimConfig::default(), seed.wrapping_add(i));
            i += 1;
            let start = run.frame.world(Local {
                x: offset_m,
                along: run.start_wall() + cfg.start_from_wall_m,
                theta: heading,
            });
            sim.set_pose(start)?;
            trials.push(converge_trial(
                forward, &run, &mut sim, cfg, offset_m, heading,
            ));
        }
    }
    Ok(ConvergeReport { trials })
}

fn converge_trial(
    forward: &Table,
    run: &StraightRun,
    sim: &mut Sim,
    cfg: &ConvergeConfig,
    offset_m: f32,
    heading: f32,
) -> ConvergeTrial {
    let c0 = sim.collisions();
    let mut path = 0f32;
    let mut last: Pose = sim.pose();
    let along0 = run.frame.local(last).along;
    let mut since: Option<(f32, f32)> = None;
    let (mut off_sum, mut off_n) = (0f64, 0u32);
    let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
    let mut result = None;
    for _ in 0..steps {
        let s = discretize::state(sim.readings());
        let (l, r) = Action::from_index(forward.best_action(s)).wheel_speeds();
        sim.step(l, r);
        let p = sim.pose();
        path += libm::hypotf(p.x - last.x, p.y - last.y);
        last = p;
        let loc = run.frame.local(p);
        let travel = loc.along - along0;
        let inside = loc.x.abs() <= cfg.tolerance_m && loc.theta.abs() <= cfg.tolerance_heading;
        if inside {
            if since.is_none() {
                since = Some((travel, path));
                (off_sum, off_n) = (0.0, 0);
            }
            off_sum += loc.x.abs() as f64;
            off_n += 1;
        } else {
            since = None;
        }
        if let Some(start) = since.filter(|&(t0, _)| travel - t0 >= cfg.hold_m) {
            result = Some(start);
            break;
        }
        if since.is_none() && travel > cfg.within_m {
            break;
        }
        if sim.collisions() > c0 {
            break;
        }
    }
    let collisions = sim.collisions() - c0;
    let result = result.filter(|&(t, _)| t <= cfg.within_m && collisions == 0);
    ConvergeTrial {
        offset_m,
        heading,
        travel_m: result.map(|r| r.0),
        path_m: result.map(|r| r.1),
        mean_abs_offset_m: if off_n > 0 {
            (off_sum / off_n as f64) as f32
        } else {
            f32::NAN
        },
        collisions,
    }
}

/// A validation score for checkpoint selection: converged trials, minus the mean
/// offset after convergence in centimetres / 10 as a tie-break, summed over four seeds
/// of its own (`seed`, `seed + 1000`, …): with one seed the simulator's noise decided
/// the last trial as often as the table did (measured: 47/48 on the evaluation seeds,
/// the failing start changing with the run).
pub fn converge_score(forward: &Table, maze: &Maze, seed: u64) -> f32 {
    let mut total = 0.0;
    for k in 0..4u64 {
        match converge(
            forward,
            maze,
            &ConvergeConfig::default(),
            seed.wrapping_add(1000 * k),
        ) {
            Ok(r) => {
                let off = r.mean_abs_offset_m();
                total += r.converged() as f32 - if off.is_finite() { off * 10.0 } else { 1.0 };
            }
            Err(_) => return f32::NEG_INFINITY,
        }
    }
    total
}

/// Door-trial settings (§3.5, Table 3.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoorsConfig {
    /// Trials per action.
    pub laps: usize,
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
            laps: 500,
            max_offset_m: 0.03,
            max_heading: 10f32.to_radians(),
            cap_s: 60.0,
            driver: DriverConfig::default(),
        }
    }
}

/// How one door trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DoorOutcome {
    /// Back in corridor mode in the chosen exit's corridor, heading away from the
    /// junction, without collision.
    Success,
    /// A collision.
    Collision,
    /// Entered a corridor of the junction other than the exit (or left the route).
    WrongWay,
    /// The time cap passed.
    Timeout,
}

/// The `"doors"` figures of one action.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DoorStats {
    /// Trials run.
    pub trials: usize,
    /// Trials that did not succeed.
    pub fails: usize,
    /// Of the fails: collisions.
    pub collisions: usize,
    /// Of the fails: wrong corridor.
    pub wrong_way: usize,
    /// Of the fails: time cap.
    pub timeouts: usize,
    /// Mean simulated seconds of the successful trials.
    pub mean_time_s: f32,
}

impl DoorStats {
    /// `fails / trials`.
    pub fn fail_rate(&self) -> f32 {
        fail_rate(self.fails, self.trials)
    }

    /// Adds another batch.
    pub fn merge(&mut self, o: &DoorStats) {
        self.mean_time_s = pooled_mean(
            self.mean_time_s,
            self.trials - self.fails,
            o.mean_time_s,
            o.trials - o.fails,
        );
        self.trials += o.trials;
        self.fails += o.fails;
        self.collisions += o.collisions;
        self.wrong_way += o.wrong_way;
        self.timeouts += o.timeouts;
    }
}

/// The doors of `maze` that offer `exit`.
pub fn doors_offering(maze: &Maze, exit: Exit) -> Vec<usize> {
    let topo = maze.topology();
    (0..topo.doors().len())
        .filter(|&d| topo.exits(d).contains(&exit))
        .collect()
}

/// The route of a door action: the approach cell, the junction, then the exit
/// corridor's cells up to (not including) the next corner, junction or dead-end, each
/// with the heading of travel.
pub fn door_route(maze: &Maze, door: usize, exit: Exit) -> Vec<(Cell, Heading)> {
    let topo = maze.topology();
    let Some(d) = topo.doors().get(door) else {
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
) -> Result<DoorStats, SkillsError> {
    let offering = doors_offering(maze, exit);
    if offering.is_empty() {
        return Err(SkillsError::NoDoor {
            maze: maze.source().to_string(),
            action: exit.name(),
        });
    }
    let mut stats = DoorStats::default();
    let mut time_sum = 0f64;
    for i in range {
        let door = offering[i % offering.len()];
        let s = seed.wrapping_add(i as u64);
        let (outcome, t) = door_trial(skills, maze, door, exit, cfg, s)?;
        stats.trials += 1;
        match outcome {
            DoorOutcome::Success => time_sum += t as f64,
            DoorOutcome::Collision => stats.collisions += 1,
            DoorOutcome::WrongWay => stats.wrong_way += 1,
            DoorOutcome::Timeout => stats.timeouts += 1,
        }
        if outcome != DoorOutcome::Success {
            stats.fails += 1;
        }
    }
    let ok = stats.trials - stats.fails;
    stats.mean_time_s = if ok > 0 {
        (time_sum / ok as f64) as f32
    } else {
        0.0
    };
    Ok(stats)
}

/// A random start in the approach cell of `door`: lateral offset and heading error
/// uniform within the limits.
pub fn door_start(
    maze: &Maze,
    door: usize,
    max_offset: f32,
    max_heading: f32,
    rng: &mut Pcg32,
) -> Option<Pose> {
    let d = maze.topology().doors().get(door)?;
    let f = Frame::through(maze, d.approach, d.heading);
    let x = if max_offset > 0.0 {
        rng.random_range(-max_offset..=max_offset)
    } else {
        0.0
    };
    let t = if max_heading > 0.0 {
        rng.random_range(-max_heading..=max_heading)
    } else {
        0.0
    };
    Some(f.world(Local {
        x,
        along: 0.0,
        theta: t,
    }))
}

/// One door trial (see [`DoorsConfig`]); returns the outcome and the seconds taken.
pub fn door_trial(
    skills: &Skills,
    maze: &Maze,
    door: usize,
    exit: Exit,
    cfg: &DoorsConfig,
    seed: u64,
) -> Result<(DoorOutcome, f32), SkillsError> {
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(maze, SimConfig::default(), seed ^ 0x5851_f42d_4c95_7f2d);
    let start =
        door_start(maze, door, cfg.max_offset_m, cfg.max_heading, &mut rng).ok_or_else(|| {
            SkillsError::NoDoor {
                maze: maze.source().to_string(),
                action: exit.name(),
            }
        })?;
    sim.set_pose(start)?;
    let route = door_route(maze, door, exit);
    let mut driver = Driver::with_config(skills, maze, cfg.driver);
    driver.begin(&sim, exit);
    let c0 = sim.collisions();
    let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
    for _ in 0..steps {
        driver.tick(&mut sim);
        if sim.collisions() > c0 {
            return Ok((DoorOutcome::Collision, sim.time_s() as f32));
        }
        let p = sim.pose();
        let Some(cell) = maze.cell_at(p.x, p.y) else {
            return Ok((DoorOutcome::WrongWay, sim.time_s() as f32));
        };
        let Some(k) = route.iter().position(|&(c, _)| c == cell) else {
            return Ok((DoorOutcome::WrongWay, sim.time_s() as f32));
        };
        if k >= 2 && driver.mode() == Mode::Corridor {
            let h = route[k].1;
            if wrap_angle(p.theta - h.angle()).abs() < 60f32.to_radians() {
                return Ok((DoorOutcome::Success, sim.time_s() as f32));
            }
        }
    }
    Ok((DoorOutcome::Timeout, sim.time_s() as f32))
}

/// A validation score for fine-tuning checkpoints: successful door trials (all three
/// actions, `laps` each) in the given training mazes, seeds of its own.
pub fn doors_score(
    skills: &Skills,
    mazes: &[Maze],
    laps: usize,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let cfg = DoorsConfig {
        laps,
        driver,
        ..DoorsConfig::default()
    };
    let mut ok = 0usize;
    for m in mazes {
        for e in [Exit::Forward, Exit::Left, Exit::Right] {
            if let Ok(s) = doors(skills, m, e, &cfg, 0..laps, seed) {
                ok += s.trials - s.fails;
            }
        }
    }
    ok as f32
}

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
    pub door: usize,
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
    for (door, d) in topo.doors().iter().enumerate() {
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

/// How one leg trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegOutcome {
    /// Arrived at the expected landmark without collision.
    Success,
    /// A collision on the way (the driver does not stop for it; the leg is failed).
    Collision,
    /// Arrived at another landmark (a wrong turn, or a dead-end turnaround missed).
    WrongLandmark,
    /// No landmark within the time cap (stalled in a corner, a junction or a dead-end).
    Timeout,
}

/// The `"legs"` figures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegStats {
    /// Trials run.
    pub trials: usize,
    /// Trials that did not succeed.
    pub fails: usize,
    /// Of the fails: collisions.
    pub collisions: usize,
    /// Of the fails: arrived at a wrong landmark.
    pub wrong_landmark: usize,
    /// Of the fails: time cap.
    pub timeouts: usize,
    /// Trials whose route turns around in a dead-end.
    pub dead_end_trials: usize,
    /// Of those, the failed ones.
    pub dead_end_fails: usize,
    /// Mean simulated seconds of the successful trials.
    pub mean_time_s: f32,
}

impl LegStats {
    /// `fails / trials`.
    pub fn fail_rate(&self) -> f32 {
        fail_rate(self.fails, self.trials)
    }

    /// Adds another batch.
    pub fn merge(&mut self, o: &LegStats) {
        self.mean_time_s = pooled_mean(
            self.mean_time_s,
            self.trials - self.fails,
            o.mean_time_s,
            o.trials - o.fails,
        );
        self.trials += o.trials;
        self.fails += o.fails;
        self.collisions += o.collisions;
        self.wrong_landmark += o.wrong_landmark;
        self.timeouts += o.timeouts;
        self.dead_end_trials += o.dead_end_trials;
        self.dead_end_fails += o.dead_end_fails;
    }
}

/// Runs leg trials `range` in `maze`: trial `i` drives leg `i mod n` of
/// [`leg_specs`] with seed `seed + i`. An empty statistic if the maze has no leg.
pub fn legs(
    skills: &Skills,
    maze: &Maze,
    cfg: &LegsConfig,
    range: std::ops::Range<usize>,
    seed: u64,
) -> Result<LegStats, SkillsError> {
    let specs = leg_specs(maze);
    let mut stats = LegStats::default();
    if specs.is_empty() {
        return Ok(stats);
    }
    let mut time_sum = 0f64;
    for i in range {
        let spec = specs[i % specs.len()];
        let (outcome, t) = leg_trial(skills, maze, &spec, cfg, seed.wrapping_add(i as u64))?;
        stats.trials += 1;
        stats.dead_end_trials += usize::from(spec.dead_end);
        match outcome {
            LegOutcome::Success => time_sum += t as f64,
            LegOutcome::Collision => stats.collisions += 1,
            LegOutcome::WrongLandmark => stats.wrong_landmark += 1,
            LegOutcome::Timeout => stats.timeouts += 1,
        }
        if outcome != LegOutcome::Success {
            stats.fails += 1;
            stats.dead_end_fails += usize::from(spec.dead_end);
        }
    }
    let ok = stats.trials - stats.fails;
    stats.mean_time_s = if ok > 0 {
        (time_sum / ok as f64) as f32
    } else {
        0.0
    };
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
) -> Result<(LegOutcome, f32), SkillsError> {
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(maze, SimConfig::default(), seed ^ 0x2545_f491_4f6c_dd1d);
    let no_door = || SkillsError::NoDoor {
        maze: maze.source().to_string(),
        action: spec.exit.name(),
    };
    let d = *maze.topology().doors().get(spec.door).ok_or_else(no_door)?;
    let f = Frame::through(maze, d.approach, d.heading);
    let x = if cfg.max_offset_m > 0.0 {
        rng.random_range(-cfg.max_offset_m..=cfg.max_offset_m)
    } else {
        0.0
    };
    let theta = if cfg.max_heading > 0.0 {
        rng.random_range(-cfg.max_heading..=cfg.max_heading)
    } else {
        0.0
    };
    let along = if cfg.max_back_m > 0.0 {
        -rng.random_range(0.0..=cfg.max_back_m)
    } else {
        0.0
    };
    // Approached from a one-cell dead-end (a stub next to the junction), nothing lies
    // behind the cell: the robot starts no further back than its centre.
    let along = if maze.is_open(d.approach.step(d.heading.opposite())) {
        along
    } else {
        0.0
    };
    sim.set_pose(f.world(Local { x, along, theta }))?;
    let mut driver = Driver::with_config(skills, maze, cfg.driver);
    let cap = cfg.cap_base_s + cfg.cap_per_m_s * spec.length_m;
    let leg = driver.take(&mut sim, spec.exit, cap);
    let outcome = if leg.collisions > 0 {
        LegOutcome::Collision
    } else {
        match (leg.arrived, spec.expect) {
            (None, _) => LegOutcome::Timeout,
            (Some(Landmark::Goal(g, _)), Landmark::Goal(e, _)) if g == e => LegOutcome::Success,
            (Some(a), e) if a == e => LegOutcome::Success,
            _ => LegOutcome::WrongLandmark,
        }
    };
    Ok((outcome, leg.time_s))
}

/// A validation score from the leg trials: successful legs over `mazes`, `laps`
/// trials each (at least every leg once), seeds of its own.
pub fn legs_score(
    skills: &Skills,
    mazes: &[Maze],
    laps: usize,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let cfg = LegsConfig {
        driver,
        ..LegsConfig::default()
    };
    let mut ok = 0usize;
    for m in mazes {
        let n = laps.max(leg_specs(m).len());
        if let Ok(s) = legs(skills, m, &cfg, 0..n, seed) {
            ok += s.trials - s.fails;
        }
    }
    ok as f32
}

/// The `"dead_ends"` figures: turnaround trials in the dead-ends of a maze.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurnStats {
    /// Trials run.
    pub trials: usize,
    /// Trials that did not turn around in time.
    pub fails: usize,
    /// Of the fails: collisions.
    pub collisions: usize,
    /// Mean simulated seconds of the successful trials.
    pub mean_time_s: f32,
}

impl TurnStats {
    /// `fails / trials`.
    pub fn fail_rate(&self) -> f32 {
        fail_rate(self.fails, self.trials)
    }

    /// Adds another batch.
    pub fn merge(&mut self, o: &TurnStats) {
        self.mean_time_s = pooled_mean(
            self.mean_time_s,
            self.trials - self.fails,
            o.mean_time_s,
            o.trials - o.fails,
        );
        self.trials += o.trials;
        self.fails += o.fails;
        self.collisions += o.collisions;
    }
}

/// `fails / trials`, 0 without trials (shared by the trial statistics).
fn fail_rate(fails: usize, trials: usize) -> f32 {
    if trials == 0 {
        0.0
    } else {
        fails as f32 / trials as f32
    }
}

/// The mean of two batches' means weighted by their successful trials, 0 without any.
fn pooled_mean(mean_a: f32, ok_a: usize, mean_b: f32, ok_b: usize) -> f32 {
    let (a, b) = (ok_a as f32, ok_b as f32);
    if a + b > 0.0 {
        (mean_a * a + mean_b * b) / (a + b)
    } else {
        0.0
    }
}

/// The dead-end cells of `maze` and the heading out of each.
pub fn dead_end_cells(maze: &Maze) -> Vec<(Cell, Heading)> {
    maze.cells()
        .filter(|&c| maze.class(c) == maze::CellClass::DeadEnd)
        .filter_map(|c| {
            Heading::ALL
                .into_iter()
                .find(|&h| maze.is_open(c.step(h)))
                .map(|h| (c, h))
        })
        .collect()
}

/// How a robot arrives at a dead end, as a leg would: from the nearest straight
/// corridor cell on the way in, through any corners, in corridor mode; or, for a stub
/// off a junction with no straight cell before it, from a door of that junction with
/// the exit into the stub.
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEndApproach {
    /// The dead-end cell.
    pub dead_end: Cell,
    /// The heading out of the dead end.
    pub out: Heading,
    /// The cells from the start to the dead end, each with the heading of travel in.
    pub path: Vec<(Cell, Heading)>,
    /// The door action to command at the start (a stub off a junction), or `None`.
    pub door_exit: Option<Exit>,
}

impl DeadEndApproach {
    /// The start cell and heading.
    pub fn start(&self) -> (Cell, Heading) {
        self.path[0]
    }

    /// The cell before the dead end (origin of the turnaround's frame, which points out).
    pub fn before(&self) -> Cell {
        self.dead_end.step(self.out)
    }
}

/// The approach of the dead end `dead_end` whose way out is `out` (see
/// [`DeadEndApproach`]); `None` when no straight corridor cell or door leads in.
pub fn dead_end_approach(maze: &Maze, dead_end: Cell, out: Heading) -> Option<DeadEndApproach> {
    use maze::CellClass;
    let mut path = vec![(dead_end, out.opposite())];
    let (mut prev, mut c) = (dead_end, dead_end.step(out));
    for _ in 0..(maze.cols() * maze.rows()).max(0) as usize {
        let inward = Heading::ALL.into_iter().find(|&h| c.step(h) == prev)?;
        match maze.class(c) {
            CellClass::Corridor => {
                path.push((c, inward));
                path.reverse();
                return Some(DeadEndApproach {
                    dead_end,
                    out,
                    path,
                    door_exit: None,
                });
            }
            CellClass::Corner => {
                path.push((c, inward));
                let next = Heading::ALL
                    .into_iter()
                    .map(|h| c.step(h))
                    .find(|&n| n != prev && maze.is_open(n))?;
                (prev, c) = (c, next);
            }
            CellClass::Junction => {
                let topo = maze.topology();
                let (d, e) = topo
                    .doors()
                    .iter()
                    .filter(|d| d.junction == c && d.approach != prev)
                    .find_map(|d| {
                        d.label
                            .kind
                            .exits()
                            .into_iter()
                            .find(|e| e.heading(d.heading) == inward)
                            .map(|e| (d, e))
                    })?;
                path.push((c, inward));
                path.push((d.approach, d.heading));
                path.reverse();
                return Some(DeadEndApproach {
                    dead_end,
                    out,
                    path,
                    door_exit: Some(e),
                });
            }
            _ => return None,
        }
    }
    None
}

/// The approaches of every dead end of `maze` (see [`dead_end_approach`]).
pub fn dead_end_approaches(maze: &Maze) -> Vec<DeadEndApproach> {
    dead_end_cells(maze)
        .into_iter()
        .filter_map(|(c, out)| dead_end_approach(maze, c, out))
        .collect()
}

/// The start of the dead-end trial with seed `s` at approach `a`: the simulator with the
/// robot placed (±`max_offset_m`, ±`max_heading` from the start cell's centre line) and
/// the frame of the way in, origin at the centre of the cell before the dead end.
pub fn dead_end_trial(
    maze: &Maze,
    a: &DeadEndApproach,
    cfg: &DoorsConfig,
    s: u64,
) -> Result<(Sim, Frame), SkillsError> {
    let mut rng = Pcg32::seed_from_u64(s);
    let mut sim = Sim::new(maze, SimConfig::default(), s ^ 0x7a3d_1b4f_9e21_c5a3);
    let (c0, h0) = a.start();
    let x = if cfg.max_offset_m > 0.0 {
        rng.random_range(-cfg.max_offset_m..=cfg.max_offset_m)
    } else {
        0.0
    };
    let t = if cfg.max_heading > 0.0 {
        rng.random_range(-cfg.max_heading..=cfg.max_heading)
    } else {
        0.0
    };
    sim.set_pose(Frame::through(maze, c0, h0).world(Local {
        x,
        along: 0.0,
        theta: t,
    }))?;
    Ok((sim, Frame::through(maze, a.before(), a.out.opposite())))
}

/// Dead-end turnaround trials `range`: trial `i` uses the `i`-th dead-end of `maze`
/// (cyclically) and seed `seed + i`. The robot starts where [`dead_end_approach`] says
/// (±3 cm, ±10°, as the door trials) and drives with the skill switching of the driver;
/// it succeeds when, within 60 simulated seconds and without collision, it has gone
/// into the dead end (5 cm past the centre of the cell before it), has handed the
/// turnaround over to another skill, and is either back at the centre of the cell
/// before the dead end heading out (within 30°) or in a cell farther out. An empty
/// statistic if the maze has no dead-end.
pub fn dead_ends(
    skills: &Skills,
    maze: &Maze,
    cfg: &DoorsConfig,
    range: std::ops::Range<usize>,
    seed: u64,
) -> Result<TurnStats, SkillsError> {
    let approaches = dead_end_approaches(maze);
    let mut stats = TurnStats::default();
    if approaches.is_empty() {
        return Ok(stats);
    }
    let mut time_sum = 0f64;
    for i in range {
        let a = &approaches[i % approaches.len()];
        let (mut sim, f) = dead_end_trial(maze, a, cfg, seed.wrapping_add(i as u64))?;
        let mut driver = Driver::with_config(skills, maze, cfg.driver);
        driver.begin(&sim, a.door_exit.unwrap_or(Exit::Forward));
        let c0 = sim.collisions();
        let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
        let mut ok = false;
        let mut left_start = false;
        for _ in 0..steps {
            driver.tick(&mut sim);
            if sim.collisions() > c0 {
                break;
            }
            let p = sim.pose();
            let l = f.local(p);
            left_start |= l.along > 0.05;
            if !left_start || driver.mode() == Mode::DeadEnd {
                continue;
            }
            let farther = maze
                .cell_at(p.x, p.y)
                .is_some_and(|c| c != a.dead_end && c != a.before());
            if farther || (l.along <= 0.0 && wrap_angle(l.theta - PI).abs() < 30f32.to_radians()) {
                ok = true;
                break;
            }
        }
        stats.trials += 1;
        if ok {
            time_sum += sim.time_s();
        } else {
            stats.fails += 1;
            stats.collisions += usize::from(sim.collisions() > c0);
        }
    }
    let ok = stats.trials - stats.fails;
    stats.mean_time_s = if ok > 0 {
        (time_sum / ok as f64) as f32
    } else {
        0.0
    };
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn check_legs(rows: &[&str], expect: &[(usize, Exit, Landmark, bool)]) {
        let maze = Maze::from_rows("legs-test", rows).expect("valid maze");
        let got: Vec<(usize, Exit, Landmark, bool)> = leg_specs(&maze)
            .iter()
            .map(|l| (l.door, l.exit, l.expect, l.dead_end))
            .collect();
        assert_eq!(got, expect);
    }

    #[test]
    fn leg_specs_follow_the_topology_through_dead_ends() {
        // One T-junction whose three arms end in dead-ends: every leg turns round in a
        // dead-end and comes back to the door of the arm it drove into.
        let tee = [
            "#############",
            "#...........#",
            "######.######",
            "######.######",
            "######.######",
            "#############",
        ];
        let maze = Maze::from_rows("legs-test", &tee).expect("valid maze");
        let topo = maze.topology();
        let door_from = |h: Heading| {
            (0..topo.doors().len())
                .find(|&d| topo.doors()[d].heading == h)
                .expect("door")
        };
        let (from_w, from_e, from_s) = (
            door_from(Heading::E),
            door_from(Heading::W),
            door_from(Heading::N),
        );
        check_legs(
            &tee,
            &[
                // fr (arriving from the west): forward into the east arm, back to the
                // door met arriving from the east; right into the stem.
                (from_w, Exit::Forward, Landmark::Door(from_e), true),
                (from_w, Exit::Right, Landmark::Door(from_s), true),
                (from_e, Exit::Forward, Landmark::Door(from_w), true),
                (from_e, Exit::Left, Landmark::Door(from_s), true),
                (from_s, Exit::Left, Landmark::Door(from_w), true),
                (from_s, Exit::Right, Landmark::Door(from_e), true),
            ],
        );
    }

    #[test]
    fn dead_ends_are_approached_as_a_leg_would() {
        // Stubs of one and two cells off the top corridor, and a dead end one cell past
        // the corner at (12, 3).
        let rows = [
            "#################",
            "#...............#",
            "#.##.####.##.##.#",
            "#..#.######..##.#",
            "#.############..#",
            "#.##...########.#",
            "#.####.######.#.#",
            "#...............#",
            "#################",
        ];
        let maze = Maze::from_rows("approaches", &rows).expect("valid maze");
        let approach = |col, row| {
            let (c, out) = dead_end_cells(&maze)
                .into_iter()
                .find(|&(c, _)| c == Cell::new(col, row))
                .expect("a dead end");
            dead_end_approach(&maze, c, out).expect("an approach")
        };
        // Two cells deep: from the straight cell before it, in corridor mode.
        let two = approach(4, 3);
        assert_eq!(
            (two.path.clone(), two.door_exit, two.before()),
            (
                vec![(Cell::new(4, 2), Heading::S), (Cell::new(4, 3), Heading::S)],
                None,
                Cell::new(4, 2)
            )
        );
        // One cell past a corner: from the straight cell before the corner.
        let corner = approach(11, 3);
        assert_eq!(
            (corner.path.clone(), corner.door_exit),
            (
                vec![
                    (Cell::new(12, 2), Heading::S),
                    (Cell::new(12, 3), Heading::W),
                    (Cell::new(11, 3), Heading::W)
                ],
                None
            )
        );
        // One cell off the junction at (9, 1): from a door of the junction, turning into
        // the stub (right when arriving eastwards, left westwards).
        let stub = approach(9, 2);
        let expected_exit = match stub.start() {
            (c, Heading::E) if c == Cell::new(8, 1) => Exit::Right,
            (c, Heading::W) if c == Cell::new(10, 1) => Exit::Left,
            other => panic!("the stub is approached from {other:?}"),
        };
        assert_eq!(stub.door_exit, Some(expected_exit));
        assert_eq!(
            &stub.path[1..],
            &[(Cell::new(9, 1), Heading::S), (Cell::new(9, 2), Heading::S)]
        );
        assert_eq!(dead_end_approaches(&maze).len(), 7);
    }

    #[test]
    fn dead_end_cells_face_out() {
        let tee = [
            "#############",
            "#...........#",
            "######.######",
            "######.######",
            "######.######",
            "#############",
        ];
        let maze = Maze::from_rows("dead-ends", &tee).expect("valid maze");
        let mut got = dead_end_cells(&maze);
        got.sort_by_key(|(c, _)| (c.col, c.row));
        assert_eq!(
            got,
            vec![
                (Cell::new(1, 1), Heading::E),
                (Cell::new(6, 4), Heading::N),
                (Cell::new(11, 1), Heading::W)
            ]
        );
    }
}
