//! [`GridView`]: the §2.1.3 GridWorld experiment (`gridworld::Experiment`) seen from the
//! page — advanced a few steps per frame so that learning can be watched: the agent, the
//! visits heat map (Fig. 2.4), the greedy arrows (Fig. 2.5) and the steps and reward
//! curves (Fig. 2.3). The Q values are read straight out of wasm memory
//! ([`GridView::q_ptr`]).

use gridworld::{Config, Experiment, Grid, evaluate};
use serde_json::json;
use wasm_bindgen::prelude::*;

use crate::{err, to_js};

/// A GridWorld experiment (see the module docs).
#[wasm_bindgen]
pub struct GridView {
    exp: Experiment,
}

#[wasm_bindgen]
impl GridView {
    /// A fresh experiment on the built-in grid `name` (`A`–`D`) or, when `rows_json` is
    /// not empty, on that grid file text (`{"name", "rows"}`, `#` `.` `G`); thesis
    /// parameters (§2.1.3) but `episodes`, `alpha`, `gamma`, `epsilon` and `seed`. Throws
    /// the gridworld crate's message for a refused grid or a parameter out of range
    /// (`gridworld::Config::check`, e.g. "alpha must be a number in (0, 1], got 1.5").
    #[wasm_bindgen(constructor)]
    pub fn new(
        name: &str,
        rows_json: &str,
        episodes: usize,
        alpha: f32,
        gamma: f32,
        epsilon: f32,
        seed: u64,
    ) -> Result<GridView, JsError> {
        let grid = if rows_json.is_empty() {
            gridworld::builtin(name)
                .ok_or_else(|| JsError::new(&format!("no built-in grid {name:?} (A, B, C or D)")))?
        } else {
            Grid::from_json(name, rows_json).map_err(err)?
        };
        let config = Config {
            episodes,
            alpha,
            gamma,
            epsilon,
            seed,
            ..Config::default()
        };
        config.check().map_err(err)?;
        Ok(GridView {
            exp: Experiment::new(grid, config),
        })
    }

    /// The thesis's α, γ and ε (§2.1.3), `[0.3, 0.99, 0.1]`, for the page's defaults.
    pub fn defaults() -> Vec<f32> {
        let d = Config::default();
        vec![d.alpha, d.gamma, d.epsilon]
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.exp.grid().cols()
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.exp.grid().rows()
    }

    /// The grid as one character per cell, row-major (`#`, `.`, `G`).
    pub fn cells(&self) -> String {
        self.exp.grid().to_rows().concat()
    }

    /// Runs `n` steps (fewer once all episodes are done); returns the steps run.
    pub fn run_steps(&mut self, n: usize) -> usize {
        let mut k = 0;
        while k < n && !self.exp.is_done() {
            self.exp.step();
            k += 1;
        }
        k
    }

    /// Whether all episodes are done.
    pub fn is_done(&self) -> bool {
        self.exp.is_done()
    }

    /// The agent's cell index (`row · cols + col`).
    pub fn agent(&self) -> usize {
        self.exp.agent()
    }

    /// Episodes finished.
    pub fn episodes_done(&self) -> usize {
        self.exp.episodes_done()
    }

    /// Visits per cell (Fig. 2.4).
    pub fn visits(&self) -> Vec<u32> {
        self.exp.visits().to_vec()
    }

    /// Where the Q table (`cells × 4`, actions N, E, S, W) starts in wasm memory; valid
    /// until the next call that steps.
    pub fn q_ptr(&self) -> *const f32 {
        self.exp.table().values().as_ptr()
    }

    /// The Q table's length in `f32`s.
    pub fn q_len(&self) -> usize {
        self.exp.table().values().len()
    }

    /// The greedy action per cell (`N`/`E`/`S`/`W`, `#`, `G`), Fig. 2.5.
    pub fn policy(&self) -> String {
        self.exp.policy().into_iter().collect()
    }

    /// Steps of each finished episode from `from` on (Fig. 2.3).
    pub fn steps_since(&self, from: usize) -> Vec<u32> {
        self.exp
            .steps_per_episode()
            .get(from..)
            .unwrap_or(&[])
            .to_vec()
    }

    /// Reward sum of each finished episode from `from` on (Fig. 2.3).
    pub fn rewards_since(&self, from: usize) -> Vec<f32> {
        self.exp
            .reward_per_episode()
            .get(from..)
            .unwrap_or(&[])
            .to_vec()
    }

    /// Per cell, how many moves longer than the shortest path the greedy path is: 0 for
    /// a shortest path, `-1` for an obstacle or the goal, `-2` where the greedy path
    /// bumps or loops (row-major; what the page marks on the arrows).
    pub fn excess(&self) -> Vec<i32> {
        let e = evaluate(self.exp.grid(), self.exp.table());
        (0..self.exp.grid().states())
            .map(|s| {
                if !self.exp.grid().is_free(s) || s == self.exp.grid().goal() {
                    return -1;
                }
                match (e.greedy_lengths[s], e.shortest_lengths[s]) {
                    (Some(g), Some(b)) => g.saturating_sub(b) as i32,
                    _ => -2,
                }
            })
            .collect()
    }

    /// The greedy policy against breadth-first shortest paths: `{cells, reached,
    /// reached_all, optimal, optimal_ratio, mean_excess_steps, episodes, capped,
    /// total_steps}`.
    pub fn evaluation(&self) -> Result<JsValue, JsError> {
        let e = evaluate(self.exp.grid(), self.exp.table());
        to_js(&json!({
            "cells": e.cells, "reached": e.reached, "reached_all": e.reached_all, "optimal": e.optimal,
            "optimal_ratio": e.optimal_ratio, "mean_excess_steps": e.mean_excess_steps,
            "episodes": self.exp.episodes_done(), "capped": self.exp.capped_episodes(), "total_steps": self.exp.total_steps(),
        }))
    }
}
