//! Convergence to the centre line (§3.5, Fig. 3.11): the forward table alone, from 6
//! offsets × 8 headings.

use maze::Maze;
use serde::{Deserialize, Serialize};
use sim::{EpuckConfig, Platform, Pose, Sim};
use tabular::Table;

use crate::SkillsError;
use crate::action::Action;
use crate::discretize;
use crate::frame::Local;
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
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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
    /// Mean |offset| over the hold stretch after convergence, metres (NaN without any).
    #[serde(deserialize_with = "super::stats::nan_if_null")]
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
    let run = trial_run(maze, cfg)?;
    let mut trials = Vec::new();
    let mut i = 0;
    for &offset_m in &cfg.offsets_m {
        for &heading in &cfg.headings {
            let mut sim = Sim::new(maze, EpuckConfig::default(), seed.wrapping_add(i))
                .expect("the built-in configuration passes its check");
            i += 1;
            sim.set_pose(start_pose(&run, cfg, offset_m, heading))?;
            trials.push(converge_trial(
                forward, &run, &mut sim, cfg, offset_m, heading,
            ));
        }
    }
    Ok(ConvergeReport { trials })
}

/// The straight run the trials drive in: `maze`'s longest, refused when it has none or
/// one too short for a trial.
fn trial_run(maze: &Maze, cfg: &ConvergeConfig) -> Result<StraightRun, SkillsError> {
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
    Ok(run)
}

/// A trial's start: `offset_m` off the centre line, `cfg.start_from_wall_m` from the
/// run's starting wall, `heading` off the run's direction.
fn start_pose(run: &StraightRun, cfg: &ConvergeConfig, offset_m: f32, heading: f32) -> Pose {
    run.frame.world(Local {
        x: offset_m,
        along: run.start_wall() + cfg.start_from_wall_m,
        theta: heading,
    })
}

/// The 48 start poses of Fig. 3.11 (6 offsets × 8 headings of `cfg`, offset-major, the
/// order of [`converge`]'s trials), refused where [`converge`] refuses.
pub fn converge_starts(maze: &Maze, cfg: &ConvergeConfig) -> Result<Vec<Pose>, SkillsError> {
    let run = trial_run(maze, cfg)?;
    let run = &run;
    Ok(cfg
        .offsets_m
        .iter()
        .flat_map(|&x| {
            cfg.headings
                .iter()
                .map(move |&h| start_pose(run, cfg, x, h))
        })
        .collect())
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
/// of its own (`seed`, `seed + 1000`, …): with one seed the simulator's noise decides
/// the last trial as often as the table does (the failing start changes with the
/// run).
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
