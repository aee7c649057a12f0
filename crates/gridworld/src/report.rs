//! The reports of `hrlnav gridworld --json`: plain structs deriving `Serialize`, built
//! from an [`Experiment`] and its [`Evaluation`] so that the CLI prints its text from the
//! same fields it prints as JSON.

use serde::Serialize;

use crate::{Difficulty, Evaluation, Experiment, Grid};

/// The grid's difficulty figures ([`crate::difficulty`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DifficultyReport {
    /// Free cells that are not the goal.
    pub free_cells: usize,
    /// Mean breadth-first distance to the goal (moves).
    pub mean_distance: f64,
    /// The longest breadth-first distance to the goal (moves).
    pub longest_path: u32,
    /// Free non-goal cells with one free neighbour.
    pub dead_ends: usize,
    /// Independent loops of the free cells' graph.
    pub loops: usize,
}

impl From<&Difficulty> for DifficultyReport {
    fn from(d: &Difficulty) -> DifficultyReport {
        DifficultyReport {
            free_cells: d.free_cells,
            mean_distance: d.mean_distance,
            longest_path: d.longest_path,
            dead_ends: d.dead_ends,
            loops: d.loops,
        }
    }
}

/// One finished run: its configuration, curves, visits, greedy policy and evaluation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunReport {
    /// Learning rate α.
    pub alpha: f64,
    /// Discount γ.
    pub gamma: f64,
    /// Exploration ε.
    pub epsilon: f64,
    /// Episodes run.
    pub episodes: usize,
    /// The run's seed.
    pub seed: u64,
    /// The step cap of an episode.
    pub max_steps_per_episode: usize,
    /// The initial Q value.
    pub initial_q: f64,
    /// `"row"` or `"terminal"` ([`crate::GoalUpdate::name`]).
    pub goal_update: &'static str,
    /// Steps of each episode (Fig. 2.3).
    pub steps_per_episode: Vec<u32>,
    /// Reward sum of each episode.
    pub reward_per_episode: Vec<f32>,
    /// Visits per cell, one row of the grid per line.
    pub visits: Vec<Vec<u32>>,
    /// The greedy action per cell as a one-character string, one row per line.
    pub policy: Vec<Vec<String>>,
    /// Whether every free cell's greedy path reaches the goal.
    pub reached_all: bool,
    /// Cells whose greedy path reaches the goal.
    pub reached: usize,
    /// Free non-goal cells.
    pub free_cells: usize,
    /// Share of cells whose greedy path is a shortest path.
    pub optimal_ratio: f64,
    /// Mean excess length of the greedy paths that arrive.
    pub mean_excess_steps: f64,
    /// Episodes ended by the step cap.
    pub capped_episodes: usize,
    /// Steps of the whole run.
    pub total_steps: u64,
    /// Mean steps of the last 50 episodes.
    pub mean_steps_last_50: f64,
    /// Wall-clock milliseconds of the run (measured by the caller).
    pub elapsed_ms: f64,
}

impl RunReport {
    /// The report of `experiment` (finished) on `grid`, evaluated as `eval`, which took
    /// `elapsed_ms` milliseconds.
    pub fn new(
        grid: &Grid,
        experiment: &Experiment,
        eval: &Evaluation,
        elapsed_ms: f64,
    ) -> RunReport {
        let c = experiment.config();
        let cols = grid.cols().max(1);
        let policy: Vec<String> = experiment.policy().iter().map(|c| c.to_string()).collect();
        RunReport {
            alpha: dec(c.alpha),
            gamma: dec(c.gamma),
            epsilon: dec(c.epsilon),
            episodes: c.episodes,
            seed: c.seed,
            max_steps_per_episode: c.max_steps_per_episode,
            initial_q: dec(c.initial_q),
            goal_update: c.goal_update.name(),
            steps_per_episode: experiment.steps_per_episode().to_vec(),
            reward_per_episode: experiment.reward_per_episode().to_vec(),
            visits: experiment
                .visits()
                .chunks(cols)
                .map(<[u32]>::to_vec)
                .collect(),
            policy: policy.chunks(cols).map(<[String]>::to_vec).collect(),
            reached_all: eval.reached_all,
            reached: eval.reached,
            free_cells: eval.cells,
            optimal_ratio: eval.optimal_ratio,
            mean_excess_steps: eval.mean_excess_steps,
            capped_episodes: experiment.capped_episodes(),
            total_steps: experiment.total_steps(),
            mean_steps_last_50: mean_last(experiment.steps_per_episode(), 50),
            elapsed_ms,
        }
    }
}

/// `hrlnav gridworld` without `--sweep`: one run on one grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SingleReport {
    /// Always true (an error is reported otherwise).
    pub ok: bool,
    /// The grid's name.
    pub maze: String,
    /// Its difficulty figures.
    pub difficulty: DifficultyReport,
    /// The run.
    #[serde(flatten)]
    pub run: RunReport,
    /// The figures written.
    pub svg: Vec<String>,
}

/// `hrlnav gridworld --sweep`: the 27 configurations of §2.1.3 on one grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepReport {
    /// Always true (an error is reported otherwise).
    pub ok: bool,
    /// The grid's name.
    pub maze: String,
    /// Its difficulty figures.
    pub difficulty: DifficultyReport,
    /// Episodes per run.
    pub episodes: usize,
    /// The runs' seed.
    pub seed: u64,
    /// Wall-clock milliseconds of the sweep.
    pub wall_clock_ms: f64,
    /// The runs' milliseconds summed.
    pub sum_of_runs_ms: f64,
    /// Worker threads.
    pub threads: usize,
    /// One report per configuration.
    pub runs: Vec<RunReport>,
    /// The figures written.
    pub svg: Vec<String>,
}

/// The mean of the last `n` values (0 for none).
pub fn mean_last(values: &[u32], n: usize) -> f64 {
    let tail = &values[values.len().saturating_sub(n)..];
    if tail.is_empty() {
        0.0
    } else {
        tail.iter().map(|&v| f64::from(v)).sum::<f64>() / tail.len() as f64
    }
}

/// An `f32` as the `f64` with the same shortest decimal spelling (0.3, not
/// 0.30000001192092896), so a report shows the value as it was typed.
fn dec(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}
