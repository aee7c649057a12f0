//! The three temporal-difference learners: Q-learning (Eq. 2.4), SARSA (Eq. 2.5) and
//! R-learning (Alg. 4, Schwartz 1993). Each `update` performs one backup in place,
//! allocation-free, accumulating in `f64` and storing `f32`, and returns the TD error.

use crate::table::Table;

/// Q-learning, Eq. 2.4: `Q(s,a) ← Q(s,a) + α [r + γ max_a' Q(s',a') − Q(s,a)]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QLearning {
    /// Learning rate α ∈ (0, 1].
    pub alpha: f32,
    /// Discount factor γ ∈ [0, 1].
    pub gamma: f32,
}

impl QLearning {
    /// One backup of `(s, a)` after reward `r`; `next` is the next state, or `None` when
    /// the transition ended the episode (no bootstrap term). Returns the TD error
    /// `r + γ max Q(s',·) − Q(s,a)` before the update.
    #[inline]
    pub fn update(&self, t: &mut Table, s: usize, a: usize, r: f32, next: Option<usize>) -> f32 {
        let next_value = next.map(|y| t.max(y));
        self.update_to(t, s, a, r, next_value)
    }

    /// The same backup with the next state's value given: `r + γ v − Q(s,a)`, for a
    /// learner whose next decision is constrained (`v` = the value of the one action
    /// allowed there instead of the max). `None` ends the episode.
    #[inline]
    pub fn update_to(
        &self,
        t: &mut Table,
        s: usize,
        a: usize,
        r: f32,
        next_value: Option<f32>,
    ) -> f32 {
        let future = next_value.map_or(0.0, |v| self.gamma as f64 * v as f64);
        let q = t.get(s, a) as f64;
        let td = r as f64 + future - q;
        t.set(s, a, (q + self.alpha as f64 * td) as f32);
        td as f32
    }
}

/// SARSA, Eq. 2.5: `Q(s,a) ← Q(s,a) + α [r + γ Q(s',a') − Q(s,a)]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sarsa {
    /// Learning rate α ∈ (0, 1].
    pub alpha: f32,
    /// Discount factor γ ∈ [0, 1].
    pub gamma: f32,
}

impl Sarsa {
    /// One backup of `(s, a)` after reward `r`; `next` is the next state and the action
    /// already chosen there, or `None` at the end of an episode. Returns the TD error.
    #[inline]
    pub fn update(
        &self,
        t: &mut Table,
        s: usize,
        a: usize,
        r: f32,
        next: Option<(usize, usize)>,
    ) -> f32 {
        let future = match next {
            Some((y, b)) => self.gamma as f64 * t.get(y, b) as f64,
            None => 0.0,
        };
        let q = t.get(s, a) as f64;
        let td = r as f64 + future - q;
        t.set(s, a, (q + self.alpha as f64 * td) as f32);
        td as f32
    }
}

/// R-learning (Schwartz 1993), Alg. 4 of §3.3, for undiscounted continuing tasks:
///
/// ```text
/// R(x,a) ← R(x,a)(1 − α) + α [r − ρ + max_a' R(y,a')]
/// if the action was not exploratory:
///     ρ ← ρ(1 − β) + β [r + max_a' R(y,a') − max_a' R(x,a')]
/// ```
///
/// Both maxima are taken *before* this step's update of `R(x,a)`, as in Schwartz's
/// paper; the thesis' line 7 typesets `R_t` where it means `ρ_t`. α is the rate for
/// R values, β the rate for the average reward ρ (the thesis swaps Schwartz's names,
/// §3.3). ρ starts at zero like the table (Alg. 4, line 2) unless set otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RLearning {
    /// Learning rate of the R values.
    pub alpha: f32,
    /// Learning rate of the average reward ρ.
    pub beta: f32,
    /// The current estimate of the average reward per step.
    pub rho: f32,
}

impl RLearning {
    /// One step from state `x` by action `a` with reward `r` to state `y`;
    /// `exploratory` is [`crate::Choice::exploratory`] of the action taken (ρ moves
    /// on non-exploratory steps only). Returns the TD error
    /// `r − ρ + max R(y,·) − R(x,a)` (with ρ before this step).
    #[inline]
    pub fn update(
        &mut self,
        t: &mut Table,
        x: usize,
        a: usize,
        r: f32,
        y: usize,
        exploratory: bool,
    ) -> f32 {
        let max_y = t.max(y) as f64;
        let max_x = t.max(x) as f64;
        let rho = self.rho as f64;
        let r = r as f64;
        let q = t.get(x, a) as f64;
        let alpha = self.alpha as f64;
        let td = r - rho + max_y - q;
        t.set(x, a, (q * (1.0 - alpha) + alpha * (r - rho + max_y)) as f32);
        if !exploratory {
            let beta = self.beta as f64;
            self.rho = (rho * (1.0 - beta) + beta * (r + max_y - max_x)) as f32;
        }
        td as f32
    }
}
