//! The reports of `hrlnav localise collect | train | eval --json`: plain structs deriving
//! `Serialize`, so that the CLI prints its text from the fields it prints as JSON (and
//! `train` writes the same object to `train.json`).

use serde::Serialize;

use crate::data::Split;
use crate::eval::{Errors, Evaluation};
use crate::model::{Epoch, TrainReport};

/// `hrlnav localise collect`: the wander and the file it wrote.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CollectReport {
    /// Always true (an error is reported otherwise).
    pub ok: bool,
    /// The CSV file written.
    pub out: String,
    /// The arena file.
    pub arena: String,
    /// Rows logged.
    pub rows: usize,
    /// The wander's seed.
    pub seed: u64,
    /// Control steps between two logged rows.
    pub log_every: u32,
    /// Control steps driven.
    pub steps: u64,
    /// Control steps stopped at a wall.
    pub collisions: u64,
    /// In-place turns taken.
    pub turns: u64,
    /// Simulated seconds.
    pub sim_time_s: f64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// The data set's fingerprint, 16 hex digits.
    pub fingerprint: String,
}

/// The sizes of the 64/16/20 split and its seed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SplitSizes {
    /// Training rows.
    pub train: usize,
    /// Validation rows.
    pub validation: usize,
    /// Test rows.
    pub test: usize,
    /// The split's seed.
    pub seed: u64,
}

impl SplitSizes {
    /// The sizes of `split`, drawn with `seed`.
    pub fn of(split: &Split, seed: u64) -> SplitSizes {
        SplitSizes {
            train: split.train.len(),
            validation: split.validation.len(),
            test: split.test.len(),
            seed,
        }
    }
}

/// `hrlnav localise train`: the data, the network and how training went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrainRunReport {
    /// Always true (an error is reported otherwise).
    pub ok: bool,
    /// The data file.
    pub data: String,
    /// Its rows.
    pub rows: usize,
    /// The split.
    pub split: SplitSizes,
    /// The model file written.
    pub model: String,
    /// The curves figure written.
    pub curves: String,
    /// Layer widths, input first.
    pub layers: Vec<usize>,
    /// Trainable parameters.
    pub parameters: usize,
    /// The training's seed.
    pub seed: u64,
    /// Batch size.
    pub batch: usize,
    /// Epochs run.
    pub epochs_run: usize,
    /// The epoch whose weights were kept.
    pub best_epoch: usize,
    /// That epoch's figures.
    pub best: Option<Epoch>,
    /// Why training stopped.
    pub stopped_by: String,
    /// Wall-clock seconds of the training.
    pub wall_s: f64,
    /// Every epoch.
    pub epochs: Vec<Epoch>,
}

impl TrainRunReport {
    /// The best epoch of `report` (`best_epoch` is 1-based).
    pub fn best_of(report: &TrainReport) -> Option<Epoch> {
        report
            .epochs
            .get(report.best_epoch.saturating_sub(1))
            .copied()
    }
}

/// One test set's errors, next to the baselines'.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SetReport {
    /// Which set.
    pub name: String,
    /// Its rows.
    pub rows: usize,
    /// The network's errors.
    pub network: Errors,
    /// The mean pose's errors.
    pub mean_pose: Errors,
    /// k-NN's errors.
    pub knn: Errors,
    /// The network's mean position error over k-NN's.
    pub network_vs_knn_position_ratio: f64,
    /// The network's mean position error over the mean pose's.
    pub network_vs_mean_position_ratio: f64,
}

impl From<&Evaluation> for SetReport {
    fn from(e: &Evaluation) -> SetReport {
        SetReport {
            name: e.name.clone(),
            rows: e.rows,
            network: e.network,
            mean_pose: e.mean_pose,
            knn: e.knn,
            network_vs_knn_position_ratio: e.network.position_mean_cm / e.knn.position_mean_cm,
            network_vs_mean_position_ratio: e.network.position_mean_cm
                / e.mean_pose.position_mean_cm,
        }
    }
}

/// `hrlnav localise eval`: every test set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalReport {
    /// Always true (an error is reported otherwise).
    pub ok: bool,
    /// The model file.
    pub model: String,
    /// The data file.
    pub data: String,
    /// The arena's rotational symmetry order.
    pub symmetry: u32,
    /// Neighbours of the k-NN baseline.
    pub knn_k: usize,
    /// One report per test set.
    pub sets: Vec<SetReport>,
}
