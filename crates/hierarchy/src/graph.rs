//! Shortest-time planning over a state graph: the reverse Dijkstra both the oracle and
//! the experience planner use, and [`ExperienceGraph`], the thesis's own future work
//! (§5.2): a topological graph built from experience — every transition the robot made,
//! with its measured mean time, plus the reverse of each corridor it drove (same time,
//! marked as an estimate until driven) — on which every leg of a tour is planned, so that
//! any connected pair of goals is reachable and the shortest known route is chosen.

use std::collections::BTreeSet;

use maze::GoalId;

use crate::world::{Action, StateId, StateKind, World};

/// One directed edge `(state, action) → next` with its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraphEdge {
    /// The state reached.
    pub next: StateId,
    /// Mean simulated seconds.
    pub time_s: f32,
    /// How often it was driven (0: inferred by reversal only).
    pub count: u32,
}

/// Seconds to reach any of `targets` from every state (indexed by [`StateId`]`.0`), over
/// `edges[s][a]`; `∞` where no route exists. Small graphs: O(n²) without a heap.
pub fn time_to(
    n: usize,
    edges: &[[Option<GraphEdge>; 2]],
    targets: &[StateId],
    blocked: &BTreeSet<(StateId, usize)>,
) -> Vec<f32> {
    let mut dist = vec![f32::INFINITY; n];
    let mut done = vec![false; n];
    for &t in targets {
        if t.0 < n {
            dist[t.0] = 0.0;
        }
    }
    // Reverse adjacency is implicit: relax every edge into the settled state.
    for _ in 0..n {
        let mut best = None;
        for s in 0..n {
            if !done[s] && dist[s].is_finite() && best.is_none_or(|b: usize| dist[s] < dist[b]) {
                best = Some(s);
            }
        }
        let Some(u) = best else { break };
        done[u] = true;
        for (s, row) in edges.iter().enumerate().take(n) {
            if targets.contains(&StateId(s)) {
                continue;
            }
            for (a, e) in row.iter().enumerate() {
                if let Some(e) = e
                    && e.next.0 == u
                    && !blocked.contains(&(StateId(s), a))
                {
                    let d = dist[u] + e.time_s;
                    if d < dist[s] {
                        dist[s] = d;
                    }
                }
            }
        }
    }
    dist
}

/// The best action in `s` given the times-to-go `dist` (`None` if no route).
pub fn best_action(
    edges: &[[Option<GraphEdge>; 2]],
    dist: &[f32],
    s: StateId,
    blocked: &BTreeSet<(StateId, usize)>,
) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (a, e) in edges.get(s.0)?.iter().enumerate() {
        if let Some(e) = e {
            if blocked.contains(&(s, a)) {
                continue;
            }
            let d = e.time_s + dist.get(e.next.0).copied().unwrap_or(f32::INFINITY);
            if d.is_finite() && best.is_none_or(|(_, b)| d < b) {
                best = Some((a, d));
            }
        }
    }
    best.map(|(a, _)| a)
}

/// The topological graph built from experience (see the module docs).
#[derive(Clone, Debug)]
pub struct ExperienceGraph {
    edges: Vec<[Option<GraphEdge>; 2]>,
    invert_s: f32,
    inverts: u32,
    /// Edges found blocked (§4.4), left out of plans.
    pub blocked: BTreeSet<(StateId, usize)>,
}

impl ExperienceGraph {
    /// An empty graph over `world`'s states; `invert_s` estimates the 180° turn until one
    /// is measured.
    pub fn new(world: &World, invert_s: f32) -> ExperienceGraph {
        ExperienceGraph {
            edges: vec![[None, None]; world.len()],
            invert_s,
            inverts: 0,
            blocked: BTreeSet::new(),
        }
    }

    /// The edges, per state (indexed by [`StateId`]`.0`) and action.
    pub fn edges(&self) -> &[[Option<GraphEdge>; 2]] {
        &self.edges
    }

    /// Sets an edge as is (loading a saved graph).
    pub fn set_edge(&mut self, s: StateId, a: usize, edge: GraphEdge) {
        if let Some(slot) = self.edges.get_mut(s.0).and_then(|r| r.get_mut(a)) {
            *slot = Some(edge);
        }
    }

    /// Records a driven transition and infers its reverse.
    pub fn observe(&mut self, world: &World, s: StateId, a: usize, next: StateId, time_s: f32) {
        if world.actions(s)[a] == Action::Invert {
            self.inverts += 1;
            self.invert_s += (time_s - self.invert_s) / self.inverts as f32;
            self.record(s, a, next, time_s, true);
            return;
        }
        self.record(s, a, next, time_s, true);
        for (s2, a2, n2) in reverse_edges(world, s, a, next) {
            self.record(s2, a2, n2, time_s, false);
        }
    }

    fn record(&mut self, s: StateId, a: usize, next: StateId, time_s: f32, driven: bool) {
        let Some(slot) = self.edges.get_mut(s.0).and_then(|r| r.get_mut(a)) else {
            return;
        };
        match slot {
            Some(e) if driven && e.count > 0 => {
                if e.next == next {
                    e.count += 1;
                    e.time_s += (time_s - e.time_s) / e.count as f32;
                }
            }
            Some(_) if !driven => {}
            _ => {
                *slot = Some(GraphEdge {
                    next,
                    time_s,
                    count: u32::from(driven),
                })
            }
        }
    }

    /// Whether experience says the corridor that action `a` of state `s` leaves into
    /// leads on: some state-action into it ([`World::same_corridor`]) has an edge here
    /// that did not turn round ([`World::returned_same_side`]). A drive into such a
    /// corridor that comes back the same side has met a block (§4.4); one into a
    /// corridor never driven through, or one known to return, is taken for a dead end.
    pub fn knows_through(&self, world: &World, s: StateId, a: usize) -> bool {
        world.same_corridor(s, a).iter().any(|&(x, b)| {
            self.edges
                .get(x.0)
                .and_then(|r| r.get(b))
                .and_then(|e| e.as_ref())
                .is_some_and(|e| !world.returned_same_side(x, b, e.next))
        })
    }

    /// The edges without any invert edge.
    fn without_inverts(&self, world: &World) -> Vec<[Option<GraphEdge>; 2]> {
        let mut edges = self.edges.clone();
        for (s, row) in world.state_ids().zip(edges.iter_mut()) {
            if let Some(a) = world.action_index(s, Action::Invert) {
                row[a] = None;
            }
        }
        edges
    }

    /// Adds the invert edges of every corridor state not yet driven, at the estimate.
    fn with_inverts(&self, world: &World) -> Vec<[Option<GraphEdge>; 2]> {
        let mut edges = self.edges.clone();
        for (s, row) in world.state_ids().zip(edges.iter_mut()) {
            if let (Some(a), Some(f)) = (world.action_index(s, Action::Invert), world.flip(s))
                && row[a].is_none()
            {
                row[a] = Some(GraphEdge {
                    next: f,
                    time_s: self.invert_s,
                    count: 0,
                });
            }
        }
        edges
    }

    /// A policy to goal `g`: per state, the first action of the shortest known route
    /// (`None` where no route is known), and the times-to-go. `invert`: whether routes
    /// may use the invert action (its estimated edges added where none was driven);
    /// without it no invert edge is used.
    pub fn plan(&self, world: &World, g: GoalId, invert: bool) -> (Vec<Option<usize>>, Vec<f32>) {
        let edges = if invert {
            self.with_inverts(world)
        } else {
            self.without_inverts(world)
        };
        let targets = world.goal_states(g).map(|t| t.to_vec()).unwrap_or_default();
        let dist = time_to(world.len(), &edges, &targets, &self.blocked);
        let policy = world
            .state_ids()
            .map(|s| best_action(&edges, &dist, s, &self.blocked))
            .collect();
        (policy, dist)
    }
}

/// The state-actions that drive back along the corridor `(s, a) → next`, and where they
/// arrive. Returns to the same place (dead-ends, blocks) have no reverse.
pub fn reverse_edges(
    world: &World,
    s: StateId,
    a: usize,
    next: StateId,
) -> Vec<(StateId, usize, StateId)> {
    let mut out = Vec::new();
    let st = world.state(s);
    let nx = world.state(next);
    if world.junction_of(s).is_some() && world.junction_of(s) == world.junction_of(next) {
        return out;
    }
    if nx.cell == st.cell {
        return out;
    }
    // Where the reverse drive arrives: the door entering s's junction through the side
    // the robot left by, or s's goal facing the other way.
    let arrive = match st.kind {
        StateKind::Door(_) => world.reverse(s, a).map(|(d, _)| d),
        StateKind::Goal(_) => world.flip(s),
        StateKind::Start(_) => None,
    };
    let Some(arrive) = arrive else { return out };
    // Who drives it: at a door of next's junction, any exit leaving through the side
    // the robot arrived by; at a goal, the opposite facing going forward.
    match nx.kind {
        StateKind::Door(_) => {
            out.extend(world.exits_back(next).iter().map(|&(x, k)| (x, k, arrive)));
        }
        StateKind::Goal(_) => {
            if let (Some(f), Some(k)) = (
                world.flip(next),
                world.action_index(next, Action::Exit(maze::Exit::Forward)),
            ) {
                out.push((f, k, arrive));
            }
        }
        StateKind::Start(_) => {}
    }
    out
}
