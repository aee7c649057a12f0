//! `gridworld`: the introductory Q-learning experiment of thesis §2.1.3.
//!
//! A [`Grid`] is a small rectangular world of free cells, obstacles and exactly one
//! goal (the four 10×10 mazes A–D of Fig. 2.2 ship with the crate, see [`builtin`]).
//! The agent moves N, E, S or W (no diagonals); it earns +100 on reaching the goal,
//! −10 for bumping into an obstacle or the border (and stays), −1 for any other move
//! ([`Rewards`]). An [`Experiment`] runs Q-learning (Algorithm 3, Eq. 2.7 = Eq. 2.4) with ε-greedy
//! exploration for a number of episodes, the goal backed up as line 9 of the algorithm
//! says ([`GoalUpdate`]); each episode starts in a different free cell
//! until every free cell has been a start, then the starts repeat ([`StartRotation`]).
//! The experiment can be advanced a step, an episode or to the end, so that a page can
//! animate it; it records the steps and reward sum of every episode (Fig. 2.3) and the
//! visits of every cell (Fig. 2.4). [`evaluate`] compares the greedy policy (Fig. 2.5)
//! with breadth-first shortest paths; [`difficulty`] measures a grid (how far and how
//! tortuous the way to the goal is, how many alternative routes there are); [`report`]
//! holds the reports `hrlnav gridworld --json` prints.

mod difficulty;
mod eval;
mod experiment;
mod grid;
pub mod report;

pub use difficulty::{Difficulty, difficulty};
pub use eval::{Evaluation, bfs_distances, evaluate, greedy_path};
pub use experiment::{
    Config, ConfigError, EpisodeEnd, Experiment, GoalUpdate, MAX_EPISODES, MAX_STEPS_PER_EPISODE,
    Rewards, StartRotation, StepEvent,
};
pub use grid::{ACTIONS, Action, Cell, Grid, GridError, Move, builtin, builtin_names};

#[cfg(test)]
mod tests;
