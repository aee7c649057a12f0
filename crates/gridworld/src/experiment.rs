//! The experiment of Algorithm 3: Q-learning with ε-greedy exploration over episodes
//! from rotating start cells, recording steps, reward sums and visits.

use crate::grid::{ACTIONS, Grid, Move};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use tabular::{QLearning, Selection, Table, select};
use thiserror::Error;

/// The reward of a move (§2.1.3). The three cases are exclusive: entering the goal
/// pays `goal` (no step cost on top), a bump pays `bump` (no step cost on top), any
/// other move pays `step`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rewards {
    /// Reaching the goal: +100.
    pub goal: f32,
    /// Bumping into an obstacle or the border (the agent stays): −10.
    pub bump: f32,
    /// Any other move: −1.
    pub step: f32,
}

impl Default for Rewards {
    /// The values of §2.1.3.
    fn default() -> Self {
        Rewards {
            goal: 100.0,
            bump: -10.0,
            step: -1.0,
        }
    }
}

impl Rewards {
    /// The reward of `m`.
    pub fn of(&self, m: Move) -> f32 {
        if m.goal {
            self.goal
        } else if m.bumped {
            self.bump
        } else {
            self.step
        }
    }
}

/// How the goal enters the Q-learning backup (Algorithm 3, lines 9 and 19).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GoalUpdate {
    /// Algorithm 3 as written: the move into the goal is backed up like any other,
    /// `r + γ max Q(goal, ·)` (line 19 makes no exception for the goal), and on arrival
    /// the goal's row is written with the reward, `Q(goal, a) = r` for all four `a`
    /// (line 9, "update Q-table in goal position and all actions with reward r", read as
    /// line 20's "update … with" = write). So the first arrival backs up 100 and later
    /// ones 100 + γ · 100.
    #[default]
    Row,
    /// The textbook episodic reading: the goal is terminal, the move into it has the
    /// target `r` alone and the goal's row is never written.
    Terminal,
}

impl GoalUpdate {
    /// Parses `row` or `terminal` (the CLI's and the page's spelling).
    pub fn parse(text: &str) -> Option<GoalUpdate> {
        match text {
            "row" => Some(GoalUpdate::Row),
            "terminal" => Some(GoalUpdate::Terminal),
            _ => None,
        }
    }

    /// `row` or `terminal`.
    pub fn name(self) -> &'static str {
        match self {
            GoalUpdate::Row => "row",
            GoalUpdate::Terminal => "terminal",
        }
    }
}

/// Parameters of the experiment; `Default` is the thesis' final choice (§2.1.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Learning rate α (§2.1.3: 0.3).
    pub alpha: f32,
    /// Discount factor γ (§2.1.3: 0.99).
    pub gamma: f32,
    /// Exploration probability ε of ε-greedy selection (§2.1.3: 0.1).
    pub epsilon: f32,
    /// Number of episodes (Algorithm 3, line 1: 500).
    pub episodes: usize,
    /// An episode that has not reached the goal after this many steps ends anyway and
    /// is counted as *capped* (not in the thesis, which has no cap; 10 000 steps is
    /// more than 100 times the longest shortest path of a 10 × 10 grid).
    pub max_steps_per_episode: usize,
    /// The value every Q entry starts with (Algorithm 3, line 3: zeros). With the
    /// §2.1.3 rewards the learned values are near +100, so zeros are *pessimistic*: an
    /// action that looked bad early is retried only by ε-exploration. A value at or
    /// above the goal reward makes every untried action look best (optimistic
    /// initialisation) — not the thesis, offered to study that effect.
    pub initial_q: f32,
    /// The reward function.
    pub rewards: Rewards,
    /// How the goal is backed up (Algorithm 3, line 9).
    pub goal_update: GoalUpdate,
    /// Seed of the experiment's `Pcg32` (exploration and start order).
    pub seed: u64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            alpha: 0.3,
            gamma: 0.99,
            epsilon: 0.1,
            episodes: 500,
            max_steps_per_episode: 10_000,
            initial_q: 0.0,
            rewards: Rewards::default(),
            goal_update: GoalUpdate::default(),
            seed: 1,
        }
    }
}

/// Why a [`Config`] was refused by [`Config::check`]; `name` is the field (`alpha`,
/// `gamma`, `epsilon`, `episodes`, `max_steps_per_episode`, `initial_q`).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// A number outside its range, or not a number at all.
    #[error("{name} must be a number in {range}, got {value}")]
    OutOfRange {
        /// The field.
        name: &'static str,
        /// The range, e.g. `(0, 1]`.
        range: &'static str,
        /// The value given.
        value: f32,
    },
    /// A count that must be at least 1.
    #[error("{name} must be at least 1")]
    Zero {
        /// The field.
        name: &'static str,
    },
    /// A count above its bound.
    #[error("{name} must be at most {max}, got {value}")]
    TooMany {
        /// The field.
        name: &'static str,
        /// The bound.
        max: usize,
        /// The value given.
        value: usize,
    },
}

/// The most episodes of one experiment: 10⁶ (each keeps its statistics; §2.1.3 runs 500).
pub const MAX_EPISODES: usize = 1_000_000;
/// The most steps of one episode: 10⁶ (a 32×32 grid is crossed in about a thousand).
pub const MAX_STEPS_PER_EPISODE: usize = 1_000_000;

impl Config {
    /// Checks the ranges: α ∈ (0, 1], γ ∈ [0, 1], ε ∈ [0, 1], 1 ..= [`MAX_EPISODES`]
    /// episodes and 1 ..= [`MAX_STEPS_PER_EPISODE`] steps per episode, a finite initial
    /// Q value. The first field out of range is
    /// named in the error.
    pub fn check(&self) -> Result<(), ConfigError> {
        let unit = |name, value: f32, open_low: bool| {
            let ok = value.is_finite()
                && value <= 1.0
                && if open_low { value > 0.0 } else { value >= 0.0 };
            let range = if open_low { "(0, 1]" } else { "[0, 1]" };
            if ok {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange { name, range, value })
            }
        };
        unit("alpha", self.alpha, true)?;
        unit("gamma", self.gamma, false)?;
        unit("epsilon", self.epsilon, false)?;
        if self.episodes == 0 {
            return Err(ConfigError::Zero { name: "episodes" });
        }
        if self.max_steps_per_episode == 0 {
            return Err(ConfigError::Zero {
                name: "max_steps_per_episode",
            });
        }
        for (name, value, max) in [
            ("episodes", self.episodes, MAX_EPISODES),
            (
                "max_steps_per_episode",
                self.max_steps_per_episode,
                MAX_STEPS_PER_EPISODE,
            ),
        ] {
            if value > max {
                return Err(ConfigError::TooMany { name, max, value });
            }
        }
        if !self.initial_q.is_finite() {
            return Err(ConfigError::OutOfRange {
                name: "initial_q",
                range: "(−∞, ∞)",
                value: self.initial_q,
            });
        }
        Ok(())
    }
}

/// The start cells of successive episodes (§2.1.3): a random order of all free
/// non-goal cells, taken one per episode; when every cell has been a start, a new
/// random order begins. So any run of consecutive episodes aligned on a round starts
/// from every cell exactly once.
#[derive(Clone, Debug)]
pub struct StartRotation {
    order: Vec<usize>,
    next: usize,
}

impl StartRotation {
    /// A rotation over `cells` (must not be empty for [`StartRotation::next`] to be
    /// meaningful; an empty rotation always answers `fallback`).
    pub fn new(cells: Vec<usize>) -> StartRotation {
        let next = cells.len();
        StartRotation { order: cells, next }
    }

    /// The start of the next episode, or `fallback` if there are no cells.
    pub fn next(&mut self, rng: &mut impl Rng, fallback: usize) -> usize {
        if self.order.is_empty() {
            return fallback;
        }
        if self.next == self.order.len() {
            // Fisher–Yates shuffle for a fresh round.
            for i in (1..self.order.len()).rev() {
                // Drawn as u32: a usize range samples differently on 32-bit wasm than
                // on 64-bit hosts.
                let j = rng.random_range(0..=i as u32) as usize;
                self.order.swap(i, j);
            }
            self.next = 0;
        }
        let s = self.order[self.next];
        self.next += 1;
        s
    }

    /// Number of cells in a round.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether there are no start cells.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }
}

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EpisodeEnd {
    /// The agent reached the goal.
    Goal,
    /// The episode hit [`Config::max_steps_per_episode`].
    Capped,
}

/// One step of the experiment, for animation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEvent {
    /// The state the action was taken in.
    pub from: usize,
    /// The action index (see [`crate::Action`]).
    pub action: usize,
    /// The state after the move.
    pub to: usize,
    /// The reward received.
    pub reward: f32,
    /// Whether the action was exploratory.
    pub exploratory: bool,
    /// `Some` when this step ended an episode.
    pub ended: Option<EpisodeEnd>,
}

/// A running GridWorld experiment (Algorithm 3) that can be advanced step by step.
#[derive(Clone, Debug)]
pub struct Experiment {
    grid: Grid,
    config: Config,
    table: Table,
    rng: Pcg32,
    starts: StartRotation,
    learner: QLearning,
    state: usize,
    episode_start: usize,
    episode_steps: usize,
    episode_reward: f64,
    visits: Vec<u32>,
    steps_per_episode: Vec<u32>,
    reward_per_episode: Vec<f32>,
    episode_starts: Vec<usize>,
    capped: usize,
    total_steps: u64,
}

impl Experiment {
    /// A fresh experiment: Q table of zeros (Algorithm 3, line 3), the agent on the
    /// first start cell.
    pub fn new(grid: Grid, config: Config) -> Experiment {
        let mut rng = Pcg32::seed_from_u64(config.seed);
        let mut starts = StartRotation::new(grid.start_cells());
        let state = starts.next(&mut rng, grid.goal());
        Experiment {
            table: Table::filled(grid.states(), ACTIONS, config.initial_q),
            visits: vec![0; grid.states()],
            learner: QLearning {
                alpha: config.alpha,
                gamma: config.gamma,
            },
            grid,
            config,
            rng,
            starts,
            state,
            episode_start: state,
            episode_steps: 0,
            episode_reward: 0.0,
            steps_per_episode: Vec::with_capacity(config.episodes),
            reward_per_episode: Vec::with_capacity(config.episodes),
            episode_starts: Vec::with_capacity(config.episodes),
            capped: 0,
            total_steps: 0,
        }
    }

    /// Whether all [`Config::episodes`] have been run.
    pub fn is_done(&self) -> bool {
        self.steps_per_episode.len() >= self.config.episodes
    }

    /// One action of the agent (Algorithm 3, lines 14–20, and lines 5–12 when the goal
    /// is reached). Keeps going after [`Experiment::is_done`] if called.
    pub fn step(&mut self) -> StepEvent {
        let s = self.state;
        self.visits[s] += 1;
        let how = Selection::EpsilonGreedy {
            epsilon: self.config.epsilon,
        };
        let choice = select(&self.table, s, how, &mut self.rng);
        let m = self.grid.step(s, choice.action);
        let reward = self.config.rewards.of(m);
        let terminal = m.goal && self.config.goal_update == GoalUpdate::Terminal;
        let next = (!terminal).then_some(m.to);
        self.learner
            .update(&mut self.table, s, choice.action, reward, next);
        if m.goal && self.config.goal_update == GoalUpdate::Row {
            // Algorithm 3, line 9: the goal's row for all actions, with the reward.
            self.table.row_mut(m.to).fill(reward);
        }
        self.episode_steps += 1;
        self.episode_reward += reward as f64;
        self.total_steps += 1;
        let ended = if m.goal {
            self.visits[m.to] += 1;
            Some(EpisodeEnd::Goal)
        } else if self.episode_steps >= self.config.max_steps_per_episode {
            self.capped += 1;
            Some(EpisodeEnd::Capped)
        } else {
            None
        };
        if ended.is_some() {
            self.steps_per_episode.push(self.episode_steps as u32);
            self.reward_per_episode.push(self.episode_reward as f32);
            self.episode_starts.push(self.episode_start);
            self.episode_steps = 0;
            self.episode_reward = 0.0;
            self.state = self.starts.next(&mut self.rng, self.grid.goal());
            self.episode_start = self.state;
        } else {
            self.state = m.to;
        }
        StepEvent {
            from: s,
            action: choice.action,
            to: m.to,
            reward,
            exploratory: choice.exploratory,
            ended,
        }
    }

    /// Up to `n` steps, stopping early when the last episode ends; returns the steps
    /// taken.
    pub fn run_steps(&mut self, n: usize) -> usize {
        let mut taken = 0;
        while taken < n && !self.is_done() {
            self.step();
            taken += 1;
        }
        taken
    }

    /// Runs until the current episode ends (if any are left); returns how it ended.
    pub fn run_episode(&mut self) -> Option<EpisodeEnd> {
        while !self.is_done() {
            if let Some(end) = self.step().ended {
                return Some(end);
            }
        }
        None
    }

    /// Runs up to `n` more episodes; returns how many ended.
    pub fn run_episodes(&mut self, n: usize) -> usize {
        (0..n).take_while(|_| self.run_episode().is_some()).count()
    }

    /// Runs all remaining episodes.
    pub fn run(&mut self) {
        while self.run_episode().is_some() {}
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The Q table (states × 4).
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// The agent's current state.
    pub fn agent(&self) -> usize {
        self.state
    }

    /// Completed episodes.
    pub fn episodes_done(&self) -> usize {
        self.steps_per_episode.len()
    }

    /// Steps of every completed episode (Fig. 2.3, top).
    pub fn steps_per_episode(&self) -> &[u32] {
        &self.steps_per_episode
    }

    /// Reward sum of every completed episode (Fig. 2.3, bottom). The goal's reward is
    /// counted once: Algorithm 3 adds `r` on the move into the goal (line 18) and again
    /// at line 8, read here as the same reward named twice (it would shift every sum by
    /// +100, nothing else).
    pub fn reward_per_episode(&self) -> &[f32] {
        &self.reward_per_episode
    }

    /// The start cell of every completed episode.
    pub fn episode_starts(&self) -> &[usize] {
        &self.episode_starts
    }

    /// Visits per state over the whole run (Fig. 2.4): every state an action was taken
    /// in, plus the goal on every arrival (Algorithm 3, lines 6 and 16).
    pub fn visits(&self) -> &[u32] {
        &self.visits
    }

    /// Episodes that ended by the step cap.
    pub fn capped_episodes(&self) -> usize {
        self.capped
    }

    /// Steps taken in all.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// The greedy policy as one character per cell, row-major: `N`/`E`/`S`/`W`, `#` for
    /// obstacles, `G` for the goal (Fig. 2.5).
    pub fn policy(&self) -> Vec<char> {
        (0..self.grid.states())
            .map(|s| match self.grid.cell(s) {
                crate::Cell::Obstacle => '#',
                crate::Cell::Goal => 'G',
                crate::Cell::Free => crate::Action::from_index(self.table.best_action(s)).letter(),
            })
            .collect()
    }
}
