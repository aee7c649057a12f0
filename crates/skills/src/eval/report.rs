//! One evaluation of a set of tables over mazes — convergence, door actions by either
//! protocol, whole legs, dead-end turnarounds — scheduled over rayon's threads, and its
//! typed report.

use maze::{Exit, Maze};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::converge::{ConvergeConfig, ConvergeReport, ConvergeTrial, converge};
use super::dead_ends::{dead_end_cells, dead_ends};
use super::doors::{DoorsConfig, doors, doors_offering};
use super::laps::{LapStats, LapsConfig, laps};
use super::legs::{LegsConfig, leg_specs, legs};
use super::stats::TrialStats;
use crate::SkillsError;
use crate::driver::{DriverConfig, Skills};

/// Which door-action protocol(s) to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Protocol {
    /// Teleported trials near the centre of a door's approach cell.
    Trials,
    /// The thesis's continuous laps (Fig. 3.19).
    Laps,
    /// Both.
    Both,
}

impl Protocol {
    /// The name on the command line: `trials`, `laps` or `both`.
    pub fn name(self) -> &'static str {
        match self {
            Protocol::Trials => "trials",
            Protocol::Laps => "laps",
            Protocol::Both => "both",
        }
    }

    /// The inverse of [`Protocol::name`].
    pub fn parse(name: &str) -> Option<Protocol> {
        [Protocol::Trials, Protocol::Laps, Protocol::Both]
            .into_iter()
            .find(|p| p.name() == name)
    }

    fn trials(self) -> bool {
        self != Protocol::Laps
    }

    fn laps(self) -> bool {
        self != Protocol::Trials
    }
}

/// What to evaluate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalConfig {
    /// Door actions per action and maze (each protocol), and at least this many legs and
    /// dead-end turnarounds per maze.
    pub per_action: usize,
    /// The door-action protocol(s).
    pub protocol: Protocol,
    /// Seed of every trial (trial `i` of a family: `seed + i`).
    pub seed: u64,
    /// The driver of every door, lap, leg and turnaround trial.
    pub driver: DriverConfig,
}

/// The `"converge"` figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergeSummary {
    /// Trials run (48).
    pub trials: usize,
    /// Converged without collision.
    pub converged: usize,
    /// Largest travel to convergence, metres.
    pub max_travel_m: f32,
    /// Largest path length to convergence, metres.
    pub max_path_m: f32,
    /// Mean |offset| after convergence, metres (NaN without any).
    #[serde(deserialize_with = "super::stats::nan_if_null")]
    pub mean_abs_offset_m: f32,
    /// Collisions over all trials.
    pub collisions: u64,
    /// The trials that did not converge or collided.
    pub failed: Vec<ConvergeTrial>,
}

impl From<&ConvergeReport> for ConvergeSummary {
    fn from(r: &ConvergeReport) -> Self {
        ConvergeSummary {
            trials: r.trials.len(),
            converged: r.converged(),
            max_travel_m: r.max_travel_m(),
            max_path_m: r.max_path_m(),
            mean_abs_offset_m: r.mean_abs_offset_m(),
            collisions: r.collisions(),
            failed: r
                .trials
                .iter()
                .filter(|t| t.travel_m.is_none() || t.collisions > 0)
                .copied()
                .collect(),
        }
    }
}

/// One statistic per door action.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DoorFigures {
    /// The forward action.
    pub forward: TrialStats,
    /// The left action.
    pub left: TrialStats,
    /// The right action.
    pub right: TrialStats,
}

impl DoorFigures {
    /// The statistic of `e`.
    pub fn get_mut(&mut self, e: Exit) -> &mut TrialStats {
        match e {
            Exit::Forward => &mut self.forward,
            Exit::Left => &mut self.left,
            Exit::Right => &mut self.right,
        }
    }

    /// The three, in the order forward, left, right.
    pub fn all(&self) -> [&TrialStats; 3] {
        [&self.forward, &self.left, &self.right]
    }

    /// The largest fail rate of the three.
    pub fn worst_rate(&self) -> f32 {
        self.all().iter().map(|s| s.fail_rate).fold(0.0, f32::max)
    }

    /// Collisions of the three.
    pub fn collisions(&self) -> usize {
        self.all().iter().map(|s| s.collisions).sum()
    }
}

/// The laps protocol's figures: per action, and the transfers and resets of all three.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LapFigures {
    /// The door actions under evaluation.
    pub doors: DoorFigures,
    /// Legs through doors without the action and drives on from goals.
    pub transfers: TrialStats,
    /// Times the robot was put back after a failure.
    pub resets: usize,
}

/// Everything one evaluation measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    /// The mazes' sources.
    pub mazes: Vec<String>,
    /// Door actions per action and maze.
    pub per_action: usize,
    /// The seed.
    pub seed: u64,
    /// The protocol(s) run.
    pub protocol: Protocol,
    /// Convergence trials (Fig. 3.11) in the corridor maze.
    pub converge: ConvergeSummary,
    /// Door actions by teleported trials, if run.
    pub trials: Option<DoorFigures>,
    /// Door actions by continuous laps, if run.
    pub laps_protocol: Option<LapFigures>,
    /// Whole legs.
    pub legs: TrialStats,
    /// Dead-end turnarounds.
    pub dead_ends: TrialStats,
    /// Every collision of every trial.
    pub collisions: u64,
}

impl EvalReport {
    /// The largest door fail rate of the protocols run.
    pub fn worst_door_rate(&self) -> f32 {
        let t = self.trials.map_or(0.0, |d| d.worst_rate());
        let l = self.laps_protocol.map_or(0.0, |d| d.doors.worst_rate());
        t.max(l)
    }
}

enum Job {
    Conv,
    Door(usize, Exit, std::ops::Range<usize>),
    Laps(usize, Exit),
    Legs(usize, std::ops::Range<usize>),
    Turn(usize, std::ops::Range<usize>),
}

enum Out {
    Conv(ConvergeReport),
    Door(Exit, TrialStats),
    Laps(Exit, LapStats),
    Legs(TrialStats),
    Turn(TrialStats),
}

/// The seed distance between two mazes of one evaluation (more than any trial count,
/// [`crate::pipeline::MAX_TRIALS`] and the CLI's limits included).
pub const MAZE_SEED_STRIDE: u64 = 1_000_003;

/// Splits `0..n` into ranges of `chunk`.
fn split(n: usize, chunk: usize) -> impl Iterator<Item = std::ops::Range<usize>> {
    let c = chunk.max(1);
    (0..n.div_ceil(c)).map(move |k| k * c..((k + 1) * c).min(n))
}

/// Evaluates `skills`: convergence in `corridor`, then in each of `mazes` the door actions
/// (by `cfg.protocol`), the whole legs and the dead-end turnarounds. Teleported trials are
/// split into batches over rayon's threads; a laps run is one continuous drive per action
/// and maze. The result does not depend on the thread count.
///
/// # Errors
/// A corridor maze too short for the convergence trials; a pose refused.
pub fn evaluate(
    skills: &Skills,
    corridor: &Maze,
    mazes: &[Maze],
    cfg: &EvalConfig,
) -> Result<EvalReport, SkillsError> {
    let n = cfg.per_action;
    let chunk = n.div_ceil(4).max(1);
    let mut jobs = vec![Job::Conv];
    for (m, maze) in mazes.iter().enumerate() {
        for e in [Exit::Forward, Exit::Left, Exit::Right] {
            if doors_offering(maze, e).is_empty() {
                continue;
            }
            if cfg.protocol.laps() {
                jobs.push(Job::Laps(m, e));
            }
            if cfg.protocol.trials() {
                jobs.extend(split(n, chunk).map(|r| Job::Door(m, e, r)));
            }
        }
        let leg_trials = n.max(leg_specs(maze).len());
        jobs.extend(split(leg_trials, leg_trials.div_ceil(8)).map(|r| Job::Legs(m, r)));
        if !dead_end_cells(maze).is_empty() {
            jobs.extend(split(n, chunk).map(|r| Job::Turn(m, r)));
        }
    }
    let dcfg = DoorsConfig {
        trials: n,
        driver: cfg.driver,
        ..DoorsConfig::default()
    };
    let lcfg = LegsConfig {
        driver: cfg.driver,
        ..LegsConfig::default()
    };
    let lapcfg = LapsConfig {
        laps: n,
        driver: cfg.driver,
        ..LapsConfig::default()
    };
    let seed = cfg.seed;
    // Each maze draws its own trials: trial `i` of maze `m` has seed `seed + m·1 000 003 +
    // i`. With one seed for every maze, the trials of the same index in two mazes start
    // at the same offset with the same noise, and doors shaped alike (every T-junction
    // between long corridors) then give the same outcome: twenty mazes would count one
    // maze's trials twenty times.
    let maze_seed = |m: usize| seed.wrapping_add((m as u64).wrapping_mul(MAZE_SEED_STRIDE));
    let results: Vec<Result<Out, SkillsError>> = jobs
        .into_par_iter()
        .map(|job| match job {
            Job::Conv => {
                converge(&skills.forward, corridor, &ConvergeConfig::default(), seed).map(Out::Conv)
            }
            Job::Door(m, e, r) => {
                doors(skills, &mazes[m], e, &dcfg, r, maze_seed(m)).map(|s| Out::Door(e, s))
            }
            Job::Laps(m, e) => {
                laps(skills, &mazes[m], e, &lapcfg, maze_seed(m)).map(|s| Out::Laps(e, s))
            }
            Job::Legs(m, r) => legs(skills, &mazes[m], &lcfg, r, maze_seed(m)).map(Out::Legs),
            Job::Turn(m, r) => dead_ends(skills, &mazes[m], &dcfg, r, maze_seed(m)).map(Out::Turn),
        })
        .collect();
    let mut conv = None;
    let mut trials = DoorFigures::default();
    let mut lap_figs = LapFigures::default();
    let mut leg_stats = TrialStats::default();
    let mut turn_stats = TrialStats::default();
    for r in results {
        match r? {
            Out::Conv(c) => conv = Some(c),
            Out::Door(e, s) => trials.get_mut(e).merge(&s),
            Out::Laps(e, s) => {
                lap_figs.doors.get_mut(e).merge(&s.doors);
                lap_figs.transfers.merge(&s.transfers);
                lap_figs.resets += s.resets;
            }
            Out::Legs(s) => leg_stats.merge(&s),
            Out::Turn(s) => turn_stats.merge(&s),
        }
    }
    let conv = conv
        .map(|c| ConvergeSummary::from(&c))
        .unwrap_or(ConvergeSummary {
            trials: 0,
            converged: 0,
            max_travel_m: 0.0,
            max_path_m: 0.0,
            mean_abs_offset_m: f32::NAN,
            collisions: 0,
            failed: Vec::new(),
        });
    let trials = cfg.protocol.trials().then_some(trials);
    let laps_protocol = cfg.protocol.laps().then_some(lap_figs);
    let collisions = conv.collisions
        + trials.map_or(0, |t| t.collisions()) as u64
        + laps_protocol.map_or(0, |l| l.doors.collisions() + l.transfers.collisions) as u64
        + leg_stats.collisions as u64
        + turn_stats.collisions as u64;
    Ok(EvalReport {
        mazes: mazes.iter().map(|m| m.source().to_string()).collect(),
        per_action: n,
        seed,
        protocol: cfg.protocol,
        converge: conv,
        trials,
        laps_protocol,
        legs: leg_stats,
        dead_ends: turn_stats,
        collisions,
    })
}
