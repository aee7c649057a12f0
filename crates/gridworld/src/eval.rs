//! Judging a learned policy: breadth-first shortest paths, greedy paths, and the
//! figures the experiment reports (`reached_all`, `optimal_ratio`, mean excess steps).

use crate::grid::{Action, Grid};
use std::collections::VecDeque;
use tabular::Table;

/// Shortest number of moves from every state to the goal (`None` for obstacles and
/// cells cut off from it), by breadth-first search from the goal.
pub fn bfs_distances(grid: &Grid) -> Vec<Option<u32>> {
    let mut dist = vec![None; grid.states()];
    let mut queue = VecDeque::new();
    dist[grid.goal()] = Some(0);
    queue.push_back(grid.goal());
    while let Some(s) = queue.pop_front() {
        let d = dist[s].unwrap_or(0);
        for a in Action::ALL {
            if let Some(n) = grid.neighbour(s, a)
                && dist[n].is_none()
            {
                dist[n] = Some(d + 1);
                queue.push_back(n);
            }
        }
    }
    dist
}

/// The number of moves the greedy policy of `table` takes from `start` to the goal, or
/// `None` if it bumps (and so stays forever) or enters a loop.
pub fn greedy_path(grid: &Grid, table: &Table, start: usize) -> Option<u32> {
    let mut seen = vec![false; grid.states()];
    let mut s = start;
    let mut moves = 0;
    while s != grid.goal() {
        if seen[s] {
            return None;
        }
        seen[s] = true;
        let m = grid.step(s, table.best_action(s));
        if m.bumped {
            return None;
        }
        s = m.to;
        moves += 1;
    }
    Some(moves)
}

/// How good a greedy policy is, over all free non-goal cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The number of free non-goal cells.
    pub cells: usize,
    /// Cells whose greedy path reaches the goal without bumping or looping.
    pub reached: usize,
    /// `reached == cells`.
    pub reached_all: bool,
    /// Cells whose greedy path is as short as the shortest path.
    pub optimal: usize,
    /// `optimal / cells`.
    pub optimal_ratio: f64,
    /// Mean of (greedy length − shortest length) over the cells that reach the goal.
    pub mean_excess_steps: f64,
    /// Greedy path length per state (`None` for obstacles, the goal's 0, failures).
    pub greedy_lengths: Vec<Option<u32>>,
    /// Shortest path length per state.
    pub shortest_lengths: Vec<Option<u32>>,
}

/// Compares the greedy policy of `table` with breadth-first shortest paths.
pub fn evaluate(grid: &Grid, table: &Table) -> Evaluation {
    let shortest = bfs_distances(grid);
    let mut greedy = vec![None; grid.states()];
    greedy[grid.goal()] = Some(0);
    let starts = grid.start_cells();
    let (mut reached, mut optimal, mut excess) = (0, 0, 0u64);
    for &s in &starts {
        greedy[s] = greedy_path(grid, table, s);
        if let (Some(g), Some(b)) = (greedy[s], shortest[s]) {
            reached += 1;
            excess += (g - b) as u64;
            if g == b {
                optimal += 1;
            }
        }
    }
    let cells = starts.len();
    Evaluation {
        cells,
        reached,
        reached_all: reached == cells,
        optimal,
        optimal_ratio: if cells == 0 {
            1.0
        } else {
            optimal as f64 / cells as f64
        },
        mean_excess_steps: if reached == 0 {
            0.0
        } else {
            excess as f64 / reached as f64
        },
        greedy_lengths: greedy,
        shortest_lengths: shortest,
    }
}
