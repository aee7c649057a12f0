//! SVG pictures of the high level (Fig. 4.3–4.7, 4.9): visits per state, steps and
//! reward sums per episode, and superposed trajectories on the maze.

use std::path::Path;

use hierarchy::{GreedyRun, Trainer};

/// Writes `visits.svg`, `steps.svg`, `rewards.svg` and `greedy.svg` into `dir`.
pub fn train_figures(dir: &Path, _trainer: &Trainer, _runs: &[GreedyRun], _low_level: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    Err("--svg is not written yet".into())
}

/// Writes the superposed leg trajectories of a tour to `path` (Fig. 4.7).
pub fn tour_figure(
    _path: &Path,
    _world: &hierarchy::World,
    _report: &hierarchy::TourReport,
    _low_level: &str,
    _block: &[maze::Cell],
) -> Result<(), String> {
    Err("--svg is not written yet".into())
}
