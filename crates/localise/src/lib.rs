//! Appendix B of the thesis: a fully connected network that estimates the pose of a
//! Khepera IV in a 1 m × 1 m arena from its 8 infrared and 5 ultrasonic readings.
//!
//! The pipeline, one module per stage: [`arena`] (the square arena and its symmetry),
//! [`collect`](mod@collect) (a hand-written random wander that logs readings and the supervisor's pose,
//! §B.1), [`data`] (the CSV file, the 64/16/20 split and the scaler fitted on the training
//! part only, §B.1.1), [`target`] (how a pose becomes the network's four outputs and back,
//! and the pose error), [`model`] (the 13 → 250 … 100 → 4 ReLU network, He-uniform
//! initialisation, Adam, MSE, reduce-on-plateau learning rate, §B.2, on candle's CPU
//! backend), [`baseline`] (mean pose and k-nearest neighbours) and [`eval`] (mean and
//! 95th-percentile position and heading errors, §B.3 and beyond).
//!
//! Only this crate (and the CLI above it) depends on the deep-learning crate; `sim` knows
//! nothing of it. Everything random is drawn from `Pcg32::seed_from_u64(seed)`: the wander,
//! the split, the initial weights and the batch order. Candle's CPU matrix products may
//! reorder sums across thread counts, so a seed gives one run per machine, not
//! necessarily bit for bit on another one.

pub mod arena;
pub mod baseline;
pub mod collect;
pub mod data;
pub mod eval;
pub mod model;
pub mod report;
pub mod target;

pub use arena::Arena;
pub use baseline::{Knn, MeanPose};
pub use collect::{WanderConfig, collect};
pub use data::{Dataset, Scaler, Split, split};
pub use eval::{Errors, Evaluation, evaluate_set};
pub use model::{Epoch, Model, TrainConfig, TrainReport, train};
pub use target::{Encoding, pose_error};

/// Number of inputs: the Khepera IV's 8 infrared and 5 ultrasonic readings (§B.2).
pub const INPUTS: usize = sim::KHEPERA_SENSOR_COUNT;

/// Number of network outputs: the arena centre in the robot's frame (2) and the heading
/// as a cosine and a sine (2); see [`target`].
pub const OUTPUTS: usize = 4;

/// Everything that can go wrong in this crate, naming the place.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The system's reason.
        source: std::io::Error,
    },
    /// A file that is not a regular file, over its size limit, or could not be read
    /// or written (the error names it).
    #[error(transparent)]
    File(#[from] files::FileError),
    /// A configuration field out of range (`TrainConfig::check`, `WanderConfig::check`).
    #[error(transparent)]
    Config(#[from] bounds::RangeError),
    /// A CSV data file is malformed.
    #[error("{path}, line {line}: {message}")]
    Csv {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// The arena file is malformed or the arena unusable.
    #[error("{0}")]
    Arena(String),
    /// A model file is malformed or does not fit the data.
    #[error("{path}: {message}")]
    Model {
        /// The file (or "model" for one in memory).
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A data set is too small or inconsistent for the asked operation.
    #[error("{0}")]
    Data(String),
    /// The deep-learning crate failed.
    #[error("candle: {0}")]
    Candle(#[from] candle_core::Error),
}

/// This crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
