//! Action selection: greedy, ε-greedy and softmax (Boltzmann, Eq. 2.6), §2.1.3.

use crate::table::Table;
use rand::Rng;

/// How an action is chosen from a row of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Selection {
    /// Always the greedy action ([`Table::best_action`]: arg-max, lowest index on ties).
    Greedy,
    /// With probability `epsilon` a uniformly random action (which may happen to be the
    /// greedy one), otherwise the greedy action (§2.1.3).
    EpsilonGreedy {
        /// Exploration probability in `[0, 1]`.
        epsilon: f32,
    },
    /// Action `a` with probability `exp(Q(s,a)/τ) / Σ_b exp(Q(s,b)/τ)` (Eq. 2.6). A
    /// temperature that is not positive and finite selects greedily.
    Softmax {
        /// The temperature τ > 0.
        temperature: f32,
    },
}

/// A selected action.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Choice {
    /// The action index.
    pub action: usize,
    /// True when the action's value is below the row's maximum, i.e. the choice was
    /// *not* greedy. An action tied with the maximum counts as greedy, so a random draw
    /// that lands on a best action is not exploratory (this is what R-learning's
    /// "non-exploratory action" test of Alg. 4 needs on a zero-initialised table).
    pub exploratory: bool,
}

/// Chooses an action in state `s` of `table` (which must have at least one action).
/// Allocation-free.
pub fn select(table: &Table, s: usize, how: Selection, rng: &mut impl Rng) -> Choice {
    let row = table.row(s);
    let n = row.len();
    let greedy = table.best_action(s);
    let action = match how {
        Selection::Greedy => greedy,
        Selection::EpsilonGreedy { epsilon } => {
            if n > 1 && rng.random::<f32>() < epsilon {
                // Drawn as u32: a usize range samples differently on 32-bit wasm than on
                // 64-bit hosts, and one seed must give one run on both.
                rng.random_range(0..n as u32) as usize
            } else {
                greedy
            }
        }
        Selection::Softmax { temperature } => {
            if !(temperature > 0.0 && temperature.is_finite()) || n <= 1 {
                greedy
            } else {
                let max = row[greedy] as f64;
                let t = temperature as f64;
                let total: f64 = row.iter().map(|&q| libm::exp((q as f64 - max) / t)).sum();
                let mut u = rng.random::<f64>() * total;
                let mut chosen = n - 1;
                for (a, &q) in row.iter().enumerate() {
                    u -= libm::exp((q as f64 - max) / t);
                    if u < 0.0 {
                        chosen = a;
                        break;
                    }
                }
                chosen
            }
        }
    };
    Choice {
        action,
        exploratory: row[action] < row[greedy],
    }
}

/// The Eq. 2.6 probabilities of every action of state `s` at temperature `temperature`,
/// written into `out` (length = number of actions). Computed with the row maximum
/// subtracted, so large values (R-learning's ~10⁴) do not overflow.
pub fn softmax_probabilities(table: &Table, s: usize, temperature: f32, out: &mut [f32]) {
    let row = table.row(s);
    let max = table.max(s) as f64;
    let t = temperature as f64;
    let mut total = 0.0f64;
    for (o, &q) in out.iter_mut().zip(row) {
        let e = libm::exp((q as f64 - max) / t);
        *o = e as f32;
        total += e;
    }
    for o in out.iter_mut() {
        *o = (*o as f64 / total) as f32;
    }
}
