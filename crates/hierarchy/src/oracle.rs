//! The oracle: the shortest-time route between any two places over the *true*
//! topology, each edge's time measured once by driving it with the low level (a
//! supervisor reset at the edge's start pose, then the action). It exists to judge the
//! learner, never to drive it.

use std::collections::BTreeSet;

use maze::GoalId;
use rayon::prelude::*;

use crate::graph::{GraphEdge, best_action, time_to};
use crate::lowlevel::LowLevel;
use crate::world::{Action, World};

/// Measured true graph and shortest times (see the module docs).
#[derive(Clone, Debug)]
pub struct Oracle {
    edges: Vec<[Option<GraphEdge>; 2]>,
    /// Drives that did not end where the topology says (blocks, failures), summed over repeats.
    pub mismatches: usize,
}

/// Simulated seconds after which the oracle gives up on one drive of an edge.
pub const ORACLE_CAP_S: f32 = 600.0;

impl Oracle {
    /// The oracle every report judges by: each edge driven
    /// [`LowLevel::oracle_repeats`] times, each drive capped at [`ORACLE_CAP_S`] (or
    /// longer on a maze whose longest corridor needs it, as the learner's leg cap).
    /// With more than one repeat and a low level that forks ([`LowLevel::fork`]),
    /// repeat `k` runs on fork `k` of `ll`, the repeats in parallel (rayon) and gathered
    /// in order, so the result is one per seed whatever the thread count; otherwise
    /// every repeat drives `ll` in turn.
    pub fn judge(world: &World, ll: &mut dyn LowLevel) -> Oracle {
        let repeats = ll.oracle_repeats().max(1);
        let cap = ORACLE_CAP_S.max(world.longest_action_m() / crate::LOST_SLOWEST_M_PER_S);
        if repeats > 1
            && let Some(forks) = (0..repeats as u64)
                .map(|k| ll.fork(k))
                .collect::<Option<Vec<_>>>()
        {
            let runs: Vec<Oracle> = forks
                .into_par_iter()
                .map(|mut f| Oracle::measure_once(world, f.as_mut(), cap))
                .collect();
            return Oracle::combine(world, &runs);
        }
        Oracle::measure_repeated(world, ll, cap, repeats)
    }

    /// Drives every state-action of `world` once with `ll` (each capped at `cap_s`).
    pub fn measure(world: &World, ll: &mut dyn LowLevel, cap_s: f32) -> Oracle {
        Oracle::measure_repeated(world, ll, cap_s, 1)
    }

    /// Drives every state-action `repeats` times and keeps the mean time of the drives
    /// that ended at the most frequent landmark (a noisy low level needs a few).
    pub fn measure_repeated(
        world: &World,
        ll: &mut dyn LowLevel,
        cap_s: f32,
        repeats: usize,
    ) -> Oracle {
        let repeats = repeats.max(1);
        let mut runs: Vec<Oracle> = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            runs.push(Oracle::measure_once(world, ll, cap_s));
        }
        Oracle::combine(world, &runs)
    }

    /// One oracle from repeated measurements: per state-action the mean time of the
    /// drives that ended at the most frequent landmark.
    fn combine(world: &World, runs: &[Oracle]) -> Oracle {
        let mut edges: Vec<[Option<GraphEdge>; 2]> = vec![[None, None]; world.len()];
        for (s, row) in edges.iter_mut().enumerate() {
            for (a, slot) in row.iter_mut().enumerate() {
                let drives: Vec<GraphEdge> = runs.iter().filter_map(|o| o.edges[s][a]).collect();
                let Some(next) = drives
                    .iter()
                    .map(|e| e.next)
                    .max_by_key(|&n| drives.iter().filter(|e| e.next == n).count())
                else {
                    continue;
                };
                let same: Vec<f32> = drives
                    .iter()
                    .filter(|e| e.next == next)
                    .map(|e| e.time_s)
                    .collect();
                let time_s = same.iter().sum::<f32>() / same.len() as f32;
                *slot = Some(GraphEdge {
                    next,
                    time_s,
                    count: same.len() as u32,
                });
            }
        }
        let mismatches = runs.iter().map(|o| o.mismatches).sum();
        Oracle { edges, mismatches }
    }

    fn measure_once(world: &World, ll: &mut dyn LowLevel, cap_s: f32) -> Oracle {
        let mut edges: Vec<[Option<GraphEdge>; 2]> = vec![[None, None]; world.len()];
        let mut mismatches = 0;
        for (s, row) in edges.iter_mut().enumerate() {
            for (a, slot) in row.iter_mut().enumerate() {
                let Some(truth) = world.truth(s, a) else {
                    continue;
                };
                if world.place(ll, s).is_err() {
                    mismatches += 1;
                    continue;
                }
                let (arrived, time_s) = match world.actions(s)[a] {
                    Action::Invert => match ll.invert() {
                        Ok(t) => (Some(truth.next), t),
                        Err(_) => (None, 0.0),
                    },
                    Action::Exit(e) => {
                        let arr = ll.take(e, cap_s);
                        (arr.landmark.and_then(|l| world.state_of(l)), arr.time_s)
                    }
                };
                // A drive that ends elsewhere (a blocked corridor) is an edge to where it
                // ended; one that ends nowhere is no edge.
                let Some(next) = arrived else {
                    mismatches += 1;
                    continue;
                };
                if next != truth.next {
                    mismatches += 1;
                }
                *slot = Some(GraphEdge {
                    next,
                    time_s,
                    count: 1,
                });
            }
        }
        Oracle { edges, mismatches }
    }

    /// Forgets the invert-direction edges: the oracle of a robot without that action
    /// (§4.2's, Alg. 7).
    pub fn drop_inverts(&mut self, world: &World) {
        for (s, row) in self.edges.iter_mut().enumerate() {
            for (a, e) in row.iter_mut().enumerate() {
                if world.actions(s)[a] == Action::Invert {
                    *e = None;
                }
            }
        }
    }

    /// The measured edges.
    pub fn edges(&self) -> &[[Option<GraphEdge>; 2]] {
        &self.edges
    }

    /// Shortest time from every state to goal `g` (`∞` if unreachable).
    pub fn times_to(&self, world: &World, g: GoalId) -> Vec<f32> {
        let targets = world.goal_states(g).map(|t| t.to_vec()).unwrap_or_default();
        time_to(world.len(), &self.edges, &targets, &BTreeSet::new())
    }

    /// Shortest time from state `from` to goal `g`.
    pub fn time(&self, world: &World, from: usize, g: GoalId) -> Option<f32> {
        self.times_to(world, g)
            .get(from)
            .copied()
            .filter(|t| t.is_finite())
    }

    /// The shortest route from `from` to goal `g` as state labels.
    pub fn route(&self, world: &World, from: usize, g: GoalId) -> Vec<String> {
        let dist = self.times_to(world, g);
        let none = BTreeSet::new();
        let mut s = from;
        let mut out = vec![world.label(s).to_string()];
        for _ in 0..world.len() {
            if world.goal_of(s) == Some(g) && s != from || dist.get(s) == Some(&0.0) {
                break;
            }
            let Some(a) = best_action(&self.edges, &dist, s, &none) else {
                break;
            };
            let Some(e) = self.edges[s][a] else { break };
            s = e.next;
            out.push(world.label(s).to_string());
        }
        out
    }
}
