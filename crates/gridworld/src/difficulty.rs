//! How hard a grid is, measured: the figures behind "four mazes of rising difficulty"
//! (§2.1.3, Fig. 2.2, whose drawings are not in the thesis text), so that the order of
//! the built-in mazes is checked by a test instead of claimed.
//!
//! Two kinds of difficulty pull apart. *Reaching* the goal is harder when the way is
//! long and has traps: the mean and the longest breadth-first distance to the goal and
//! the dead ends. *Choosing the shortest* way is harder when there are many states and
//! many alternative routes: the free cells and the independent loops of the free-cell
//! graph. A corridor labyrinth without loops is hard to reach through but has one simple
//! route from every cell, so any policy that reaches the goal without looping is
//! shortest; an open room is easy to reach through but full of routes a few moves
//! longer than the shortest, which tabular Q-learning with α 0.3 keeps once found.

use crate::eval::bfs_distances;
use crate::grid::{Action, Grid};

/// The difficulty figures of one grid (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difficulty {
    /// Free cells that are not the goal: the possible starts, the states to learn.
    pub free_cells: usize,
    /// Mean breadth-first distance from the free cells to the goal (moves).
    pub mean_distance: f64,
    /// The longest breadth-first distance to the goal (moves).
    pub longest_path: u32,
    /// Free non-goal cells with exactly one free neighbour.
    pub dead_ends: usize,
    /// Independent loops of the graph of free cells (goal included) joined by moves:
    /// its cyclomatic number, edges − cells + 1 (the grid is connected). Zero for a
    /// tree of corridors, one per enclosed obstacle group or 2 × 2 block of free cells.
    pub loops: usize,
}

/// Measures `grid` (see [`Difficulty`]).
pub fn difficulty(grid: &Grid) -> Difficulty {
    let dist = bfs_distances(grid);
    let starts = grid.start_cells();
    let degree = |s: usize| {
        Action::ALL
            .iter()
            .filter(|&&a| grid.neighbour(s, a).is_some())
            .count()
    };
    let total: u64 = starts.iter().map(|&s| dist[s].unwrap_or(0) as u64).sum();
    // Every free cell (the goal too) counts each of its moves once; each edge twice.
    let ends: usize = (0..grid.states())
        .filter(|&s| grid.is_free(s))
        .map(degree)
        .sum();
    let vertices = starts.len() + 1;
    Difficulty {
        free_cells: starts.len(),
        mean_distance: if starts.is_empty() {
            0.0
        } else {
            total as f64 / starts.len() as f64
        },
        longest_path: starts.iter().filter_map(|&s| dist[s]).max().unwrap_or(0),
        dead_ends: starts.iter().filter(|&&s| degree(s) == 1).count(),
        loops: (ends / 2 + 1).saturating_sub(vertices),
    }
}
