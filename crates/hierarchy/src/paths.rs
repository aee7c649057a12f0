//! Multi-goal paths (§4.3). [`PathMemory`] is Alg. 6's bookkeeping: while the high level
//! trains towards one goal from starts at the other goals, it keeps the state-action
//! list since the last goal it stood at, and when it reaches a different goal it keeps
//! that list as the path between the two goals if it is new or better than the one
//! memorised. [`reverse_path`] is Alg. 7 (without) and Alg. 8 (with the invert-direction
//! action): a path from A to B read backwards, each door's state and exit converted by
//! `invertedStateAction` ([`crate::World::reverse`]), gives a way from B to A.
//!
//! Two refinements, both switchable in [`PathConfig`]: loops are erased from the list
//! as it grows (a state seen again cuts the list back to it, so a memorised path never
//! visits a state twice and reads as a policy), and "better" compares simulated time
//! instead of the thesis's list length.

use std::collections::BTreeMap;

use maze::GoalId;

use crate::world::{Action, StateId, StateKind, World};

/// How Alg. 6 decides that a new path is better than the memorised one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathCriterion {
    /// Fewer high-level decisions (the thesis: `len(pathsList[…]) > len(statesList)`).
    Decisions,
    /// Less simulated time.
    Time,
}

/// Settings of the path memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathConfig {
    /// What makes a path better; default [`PathCriterion::Time`].
    pub criterion: PathCriterion,
    /// Erase loops from the state list as it grows; default true.
    pub erase_loops: bool,
}

impl Default for PathConfig {
    fn default() -> PathConfig {
        PathConfig {
            criterion: PathCriterion::Time,
            erase_loops: true,
        }
    }
}

/// One decision of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathStep {
    /// The state the decision was taken in.
    pub state: StateId,
    /// The action index taken.
    pub action: usize,
    /// Simulated seconds until the next state.
    pub time_s: f32,
}

/// A memorised path between two goals (Alg. 6's `pathsList[(startGoal, finishGoal)]`).
#[derive(Clone, Debug, PartialEq)]
pub struct MemorisedPath {
    /// The goal it starts from.
    pub from: GoalId,
    /// The goal it reaches.
    pub to: GoalId,
    /// The decisions, in order.
    pub steps: Vec<PathStep>,
    /// The goal-facing state it arrived in.
    pub arrival: StateId,
}

impl MemorisedPath {
    /// Total simulated seconds.
    pub fn time_s(&self) -> f32 {
        self.steps.iter().map(|s| s.time_s).sum()
    }
}

/// Alg. 6's path bookkeeping (see the module docs).
#[derive(Clone, Debug, Default)]
pub struct PathMemory {
    cfg: PathConfig,
    paths: BTreeMap<(GoalId, GoalId), MemorisedPath>,
    current: Vec<PathStep>,
    from_goal: Option<GoalId>,
}

impl PathMemory {
    /// An empty memory.
    pub fn new(cfg: PathConfig) -> PathMemory {
        PathMemory {
            cfg,
            ..PathMemory::default()
        }
    }

    /// A new episode starts in `state` (Alg. 6 line 16: clear `statesList`).
    pub fn begin(&mut self, world: &World, state: StateId) {
        self.current.clear();
        self.from_goal = world.goal_of(state);
    }

    /// One decision: `action` in `state` took `time_s` and led to `next` (`None`: the
    /// episode was cut, the list is dropped).
    pub fn observe(
        &mut self,
        world: &World,
        state: StateId,
        action: usize,
        time_s: f32,
        next: Option<StateId>,
    ) {
        let Some(next) = next else {
            self.current.clear();
            self.from_goal = None;
            return;
        };
        if self.from_goal.is_some() {
            if self.cfg.erase_loops
                && let Some(p) = self.current.iter().position(|x| x.state == state)
            {
                self.current.truncate(p);
            }
            self.current.push(PathStep {
                state,
                action,
                time_s,
            });
        }
        let Some(g) = world.goal_of(next) else { return };
        if let Some(from) = self.from_goal.filter(|&f| f != g) {
            let candidate = MemorisedPath {
                from,
                to: g,
                steps: std::mem::take(&mut self.current),
                arrival: next,
            };
            let better = match self.paths.get(&(from, g)) {
                None => true,
                Some(old) => match self.cfg.criterion {
                    PathCriterion::Decisions => old.steps.len() > candidate.steps.len(),
                    PathCriterion::Time => old.time_s() > candidate.time_s(),
                },
            };
            if better {
                self.paths.insert((from, g), candidate);
            }
        }
        self.from_goal = Some(g);
        self.current.clear();
    }

    /// The memorised path from goal `from` to goal `to`.
    pub fn get(&self, from: GoalId, to: GoalId) -> Option<&MemorisedPath> {
        self.paths.get(&(from, to))
    }

    /// Puts a path into the memory as is (loading a saved memory).
    pub fn insert(&mut self, path: MemorisedPath) {
        self.paths.insert((path.from, path.to), path);
    }

    /// All memorised paths.
    pub fn paths(&self) -> impl Iterator<Item = &MemorisedPath> {
        self.paths.values()
    }
}

/// A path read as a policy: the action to take in each state on it, until `target`.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPolicy {
    /// The goal it leads to.
    pub target: GoalId,
    /// State → action index.
    pub actions: BTreeMap<StateId, usize>,
    /// The memorised time of the path it comes from, s.
    pub estimate_s: f32,
    /// Whether it is a reversed path (Alg. 7/8).
    pub reversed: bool,
}

fn forward_index(world: &World, s: StateId) -> usize {
    world
        .action_index(s, Action::Exit(maze::Exit::Forward))
        .unwrap_or(0)
}

fn invert_index(world: &World, s: StateId) -> usize {
    world.action_index(s, Action::Invert).unwrap_or(1)
}

/// A memorised path as a policy in its own direction. With `invert`, the start goal's
/// other facing gets the invert-direction action; without, it drives forward.
pub fn forward_policy(world: &World, path: &MemorisedPath, invert: bool) -> PathPolicy {
    let mut actions = BTreeMap::new();
    for st in &path.steps {
        actions.insert(st.state, st.action);
    }
    if let Some(first) = path
        .steps
        .iter()
        .find(|st| world.goal_of(st.state) == Some(path.from))
        && let Some(other) = world.flip(first.state)
    {
        let a = if invert {
            invert_index(world, other)
        } else {
            forward_index(world, other)
        };
        actions.entry(other).or_insert(a);
    }
    PathPolicy {
        target: path.to,
        actions,
        estimate_s: path.time_s(),
        reversed: false,
    }
}

/// Alg. 7 (`invert` false) and Alg. 8 (`invert` true): the path from `path.to` back to
/// `path.from`. The finish goal facing away from where the path arrived gets *forward*;
/// the other facing gets *invert direction* (Alg. 8) or also *forward* (Alg. 7, which
/// cannot turn); every door on the path gets its `invertedStateAction`.
pub fn reverse_path(world: &World, path: &MemorisedPath, invert: bool) -> PathPolicy {
    let mut actions = BTreeMap::new();
    let arrival = path.arrival;
    if let Some(away) = world.flip(arrival) {
        actions.insert(away, forward_index(world, away));
        let a = if invert {
            invert_index(world, arrival)
        } else {
            forward_index(world, arrival)
        };
        actions.insert(arrival, a);
    }
    let mut estimate_s = 0.0;
    for st in &path.steps {
        if world.actions(st.state)[st.action] != Action::Invert {
            estimate_s += st.time_s;
        }
        if !matches!(world.state(st.state).kind, StateKind::Door(_)) {
            continue;
        }
        if let Some((s2, a2)) = world.reverse(st.state, st.action) {
            actions.entry(s2).or_insert(a2);
        }
    }
    PathPolicy {
        target: path.from,
        actions,
        estimate_s,
        reversed: true,
    }
}

/// The thesis's choice for a leg (§4.3): the shorter of the memorised path `from → to`
/// and the reversed memorised path `to → from`; `None` when neither was memorised.
pub fn best_policy(
    world: &World,
    memory: &PathMemory,
    from: GoalId,
    to: GoalId,
    invert: bool,
) -> Option<PathPolicy> {
    let fwd = memory
        .get(from, to)
        .map(|p| forward_policy(world, p, invert));
    let rev = memory.get(to, from).map(|p| reverse_path(world, p, invert));
    match (fwd, rev) {
        (Some(f), Some(r)) => Some(if r.estimate_s < f.estimate_s { r } else { f }),
        (f, r) => f.or(r),
    }
}
