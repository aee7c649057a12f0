//! The oracle: the shortest-time route between any two places over the *true*
//! topology, each edge's time measured once by driving it with the low level (a
//! supervisor reset at the edge's start pose, then the action). It exists to judge the
//! learner, never to drive it.
//!
//! With a noisy low level each edge is driven several times ([`Oracle::judge`]); the
//! oracle keeps the mean (its edge time) and the spread of those drives, stalls left
//! out ([`STALL_FACTOR`]): per edge the sample standard deviation ([`Oracle::edge_sd`],
//! 0 for a single drive) and the count ([`GraphEdge::count`]); per route the square root
//! of the summed variances of its edges ([`Oracle::time_sd`]), the spread of one drive
//! of the whole route if its edges vary independently. A time within that spread of the
//! oracle's is what the noise alone can make of the same route.

use std::collections::BTreeSet;

use maze::GoalId;
use rayon::prelude::*;

use crate::graph::{GraphEdge, best_action, time_to};
use crate::lowlevel::LowLevel;
use crate::world::{Action, StateId, World};

/// Measured true graph and shortest times (see the module docs).
#[derive(Clone, Debug)]
pub struct Oracle {
    edges: Vec<[Option<GraphEdge>; 2]>,
    /// Per edge the sample standard deviation of the drives averaged, s.
    sd: Vec<[f32; 2]>,
    /// Drives that did not end where the topology says (blocks, failures), summed over repeats.
    pub mismatches: usize,
    /// Drives left out of an edge's mean as stalls ([`STALL_FACTOR`]), summed over edges.
    pub outliers: usize,
}

/// A drive of an edge that takes more than this many times the median of the edge's
/// drives is a stall, left out of the edge's mean and spread. The drives of one edge
/// spread by a few per cent (sensor noise, wheel slip); a drive in which the skills
/// stalled and recovered takes several times as long and, averaged in, would make the
/// oracle route around an edge the robot drives at the median's time nearly always.
pub const STALL_FACTOR: f32 = 2.0;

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
    /// drives that ended at the most frequent landmark, and their sample standard
    /// deviation.
    fn combine(world: &World, runs: &[Oracle]) -> Oracle {
        let mut outliers = 0;
        let mut edges: Vec<[Option<GraphEdge>; 2]> = vec![[None, None]; world.len()];
        let mut sd = vec![[0.0f32; 2]; world.len()];
        for (s, (row, sd_row)) in edges.iter_mut().zip(sd.iter_mut()).enumerate() {
            for (a, (slot, sd_slot)) in row.iter_mut().zip(sd_row.iter_mut()).enumerate() {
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
                let kept = without_stalls(&same);
                outliers += same.len() - kept.len();
                let same = kept;
                let time_s = same.iter().sum::<f32>() / same.len() as f32;
                *sd_slot = sample_sd(&same, time_s);
                *slot = Some(GraphEdge {
                    next,
                    time_s,
                    count: same.len() as u32,
                });
            }
        }
        let mismatches = runs.iter().map(|o| o.mismatches).sum();
        Oracle {
            edges,
            sd,
            mismatches,
            outliers,
        }
    }

    fn measure_once(world: &World, ll: &mut dyn LowLevel, cap_s: f32) -> Oracle {
        let mut edges: Vec<[Option<GraphEdge>; 2]> = vec![[None, None]; world.len()];
        let mut mismatches = 0;
        for (s, row) in world.state_ids().zip(edges.iter_mut()) {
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
        Oracle {
            sd: vec![[0.0; 2]; edges.len()],
            edges,
            mismatches,
            outliers: 0,
        }
    }

    /// Forgets the invert-direction edges: the oracle of a robot without that action
    /// (§4.2's, Alg. 7).
    pub fn drop_inverts(&mut self, world: &World) {
        for (s, row) in world.state_ids().zip(self.edges.iter_mut()) {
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

    /// The sample standard deviation (s) of the drives averaged into edge `(s, a)`
    /// (their number is the edge's [`GraphEdge::count`]); 0 for one drive, `None` for no
    /// edge.
    pub fn edge_sd(&self, s: StateId, a: usize) -> Option<f32> {
        self.edges.get(s.0)?.get(a)?.as_ref()?;
        self.sd.get(s.0)?.get(a).copied()
    }

    /// The spread (s) of the oracle's time from `from` to goal `g`: the square root of the
    /// summed variances of the edges of its route ([`Oracle::route`]), the drives of
    /// different edges taken as independent; `None` when the oracle knows no route.
    pub fn time_sd(&self, world: &World, from: StateId, g: GoalId) -> Option<f32> {
        self.time(world, from, g)?;
        let var: f32 = self
            .route_edges(world, from, g)
            .into_iter()
            .filter_map(|(s, a)| self.edge_sd(s, a))
            .map(|sd| sd * sd)
            .sum();
        Some(var.sqrt())
    }

    /// Shortest time from every state to goal `g` (`∞` if unreachable).
    pub fn times_to(&self, world: &World, g: GoalId) -> Vec<f32> {
        let targets = world.goal_states(g).map(|t| t.to_vec()).unwrap_or_default();
        time_to(world.len(), &self.edges, &targets, &BTreeSet::new())
    }

    /// Shortest time from state `from` to goal `g`.
    pub fn time(&self, world: &World, from: StateId, g: GoalId) -> Option<f32> {
        self.times_to(world, g)
            .get(from.0)
            .copied()
            .filter(|t| t.is_finite())
    }

    /// The shortest route from `from` to goal `g` as state labels.
    pub fn route(&self, world: &World, from: StateId, g: GoalId) -> Vec<String> {
        let mut out = vec![world.label(from).to_string()];
        for (s, a) in self.route_edges(world, from, g) {
            if let Some(e) = self.edges[s][a] {
                out.push(world.label(e.next).to_string());
            }
        }
        out
    }

    /// The state-actions of the shortest route from `from` to goal `g`, in order.
    fn route_edges(&self, world: &World, from: StateId, g: GoalId) -> Vec<(StateId, usize)> {
        let dist = self.times_to(world, g);
        let none = BTreeSet::new();
        let mut s = from;
        let mut out = Vec::new();
        for _ in 0..world.len() {
            if world.goal_of(s) == Some(g) && s != from || dist.get(s.0) == Some(&0.0) {
                break;
            }
            let Some(a) = best_action(&self.edges, &dist, s, &none) else {
                break;
            };
            let Some(e) = self.edges[s][a] else { break };
            out.push((s, a));
            s = e.next;
        }
        out
    }
}

/// The drives of `times` that are no stall: at most [`STALL_FACTOR`] × their median (the
/// upper median of an even count). Never empty for a non-empty `times`.
fn without_stalls(times: &[f32]) -> Vec<f32> {
    let mut sorted = times.to_vec();
    sorted.sort_by(f32::total_cmp);
    let Some(&median) = sorted.get(sorted.len() / 2) else {
        return Vec::new();
    };
    times
        .iter()
        .copied()
        .filter(|&t| t <= STALL_FACTOR * median)
        .collect()
}

/// The sample standard deviation of `xs` around their mean `mean` (`n − 1` in the
/// denominator: the spread of one drive estimated from a few); 0 for fewer than two.
fn sample_sd(xs: &[f32], mean: f32) -> f32 {
    if xs.len() < 2 {
        return 0.0;
    }
    let ss: f32 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
    (ss / (xs.len() - 1) as f32).sqrt()
}

#[cfg(test)]
mod tests {
    use super::{STALL_FACTOR, sample_sd, without_stalls};

    #[test]
    fn a_stalled_drive_is_left_out_of_the_edge() {
        // Four drives near 55 s and one that stalled for minutes: the stall goes, the
        // four stay; drives within the factor of the median all stay.
        let kept = without_stalls(&[55.0, 54.0, 530.0, 56.0, 55.5]);
        assert_eq!(kept, vec![55.0, 54.0, 56.0, 55.5]);
        let near = [10.0, 10.0 * STALL_FACTOR, 12.0];
        assert_eq!(without_stalls(&near), near.to_vec());
        assert_eq!(without_stalls(&[7.0]), vec![7.0]);
        assert!(without_stalls(&[]).is_empty());
    }

    #[test]
    fn the_sample_sd_divides_by_n_minus_one() {
        assert_eq!(sample_sd(&[4.0], 4.0), 0.0);
        assert_eq!(sample_sd(&[], 0.0), 0.0);
        // Squares about the mean 2: 1 + 0 + 1 over 3 − 1.
        assert!((sample_sd(&[1.0, 2.0, 3.0], 2.0) - 1.0).abs() < 1e-6);
    }
}
