//! `tabular`: the tabular reinforcement-learning core shared by the low level (ch. 3),
//! the high level (ch. 4) and the GridWorld (§2.1.3).
//!
//! * [`Table`] — a dense state × action table of `f32` that remembers which states
//!   were touched, with a metadata list of key/value strings;
//! * [`select`] — greedy, ε-greedy and softmax (Eq. 2.6) action selection;
//! * [`QLearning`] (Eq. 2.4), [`Sarsa`] (Eq. 2.5) and [`RLearning`] (Alg. 4);
//! * the table file format ([`Format::Dense`] / [`Format::Sparse`], see [`format`](mod@format)),
//!   with magic number, version, dimensions and a CRC-32, whose loader refuses a
//!   truncated, corrupted or mismatched file with a [`TableError`] naming the byte
//!   offset or the field.
//!
//! The crate knows nothing of robots or mazes. Nothing here allocates per step.

pub mod format;
mod learn;
mod select;
mod table;

pub use format::{Format, TableError};
pub use learn::{QLearning, RLearning, Sarsa};
pub use select::{Choice, Selection, select, softmax_probabilities};
pub use table::Table;

#[cfg(test)]
mod tests;
