//! The high-level state space (§4.2.1, §4.3) built from a maze's topology: one state per
//! door (three per junction, the door's index is its state index), two per goal (one per
//! facing, §4.3) and two per start pose that is not a goal (so that the robot may invert
//! its direction before it leaves, Alg. 8). Every state has exactly two actions: a door's
//! two exits in [`maze::DoorKind::exits`] order, or [`Action::Exit`]`(Forward)` and
//! [`Action::Invert`] in a corridor.
//!
//! The world also holds the *true* transition of every state-action over the maze
//! without blocks (the oracle's graph and the corridor-time model); the learner
//! never reads it. Its only other use is the evaluation's blocked-path test
//! ([`World::is_blocked_return`]); the learner's own (§4.4) uses what it recognised and
//! learned ([`World::returned_same_side`], [`crate::ExperienceGraph::knows_through`]).

use maze::{Cell, DoorId, Exit, GoalId, Heading, Maze, Place};
use serde::Serialize;

use crate::lowlevel::Landmark;

/// A high-level state: its index in [`World::states`] (door states first, so door `d` is
/// state `d.0`). A type of its own so that a state cannot be passed where an action slot
/// (0 or 1, a plain `usize`), a door, a goal or a start is meant; serialised as the bare
/// index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
pub struct StateId(pub usize);

// Per-state tables (edges, distances, visit counts) are indexed by state id.
impl<T> std::ops::Index<StateId> for [T] {
    type Output = T;
    fn index(&self, s: StateId) -> &T {
        &self[s.0]
    }
}

impl<T> std::ops::IndexMut<StateId> for [T] {
    fn index_mut(&mut self, s: StateId) -> &mut T {
        &mut self[s.0]
    }
}

impl<T> std::ops::Index<StateId> for Vec<T> {
    type Output = T;
    fn index(&self, s: StateId) -> &T {
        &self[s.0]
    }
}

impl<T> std::ops::IndexMut<StateId> for Vec<T> {
    fn index_mut(&mut self, s: StateId) -> &mut T {
        &mut self[s.0]
    }
}

/// What a high-level state stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateKind {
    /// A door.
    Door(DoorId),
    /// A goal facing.
    Goal(GoalId),
    /// A start pose facing (a start that is not a goal), by start index.
    Start(usize),
}

/// One high-level state.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// What it is.
    pub kind: StateKind,
    /// The robot's cell when it is in this state (a door's approach cell).
    pub cell: Cell,
    /// The robot's heading in this state.
    pub heading: Heading,
    /// `fr4`, `home:E`, `start1:W`.
    pub label: String,
}

/// A high-level action.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Leave through this exit (forward in a corridor) and drive to the next landmark.
    Exit(Exit),
    /// The atomic 180° turn (Eq. 4.4), in a corridor only.
    Invert,
}

impl Action {
    /// `"forward"`, `"left"`, `"right"`, `"invert"`.
    pub fn name(self) -> &'static str {
        match self {
            Action::Exit(e) => e.name(),
            Action::Invert => "invert",
        }
    }
}

/// A state-action's true outcome over the maze without blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// The state reached.
    pub next: StateId,
    /// Corridor metres driven (0 for an invert).
    pub length_m: f32,
    /// The cells driven through, first to last (for drawing and the corridor-time model).
    pub cells: Vec<Cell>,
    /// Whether the corridor ends in a dead-end the robot turns around in.
    pub dead_end: bool,
}

/// A speed below any the learned skills drive at along a corridor (they drive a few
/// cm/s): an action slower than this over the longest corridor of the maze is lost, not
/// slow ([`World::leg_cap_s`]).
pub const LOST_SLOWEST_M_PER_S: f32 = 0.01;

/// The high-level state space of one maze.
#[derive(Clone, Debug)]
pub struct World {
    maze: Maze,
    states: Vec<State>,
    actions: Vec<[Action; 2]>,
    goal_states: Vec<[StateId; 2]>,
    start_states: Vec<StateId>,
    flip: Vec<Option<StateId>>,
    truth: Vec<[Option<Transition>; 2]>,
    /// [`World::same_corridor`] of every state-action, computed once: the learner asks
    /// it at every decision.
    corridor: Vec<[Vec<(StateId, usize)>; 2]>,
    /// [`World::exits_back`] of every state.
    back: Vec<Vec<(StateId, usize)>>,
    longest_m: f32,
}

impl World {
    /// Builds the state space of `maze` (its blocks are ignored: they are physical only).
    pub fn new(maze: &Maze) -> World {
        let topo = maze.topology();
        let mut states = Vec::new();
        let mut actions = Vec::new();
        // Door states come first, in door order: door `d` is state `d.0` (World::door_state).
        for (i, d) in topo.door_ids().zip(topo.doors()) {
            states.push(State {
                kind: StateKind::Door(i),
                cell: d.approach,
                heading: d.heading,
                label: d.label.to_string(),
            });
            let [a, b] = topo.exits(i);
            actions.push([Action::Exit(a), Action::Exit(b)]);
        }
        let corridor = [Action::Exit(Exit::Forward), Action::Invert];
        let axis = |c: Cell| {
            if maze.is_open(c.step(Heading::E)) || maze.is_open(c.step(Heading::W)) {
                [Heading::E, Heading::W]
            } else {
                [Heading::N, Heading::S]
            }
        };
        let mut flip = vec![None; states.len()];
        let mut goal_states = Vec::new();
        for (g, goal) in maze.goal_ids().zip(&maze.goals) {
            let base = states.len();
            for h in axis(goal.cell) {
                states.push(State {
                    kind: StateKind::Goal(g),
                    cell: goal.cell,
                    heading: h,
                    label: format!("{}:{h}", goal.name),
                });
                actions.push(corridor);
            }
            flip.extend([Some(StateId(base + 1)), Some(StateId(base))]);
            goal_states.push([StateId(base), StateId(base + 1)]);
        }
        let mut start_states = Vec::new();
        for (i, s) in maze.starts.iter().enumerate() {
            let found = states.iter().position(|x| {
                x.cell == s.cell
                    && x.heading == s.heading
                    && matches!(x.kind, StateKind::Goal(_) | StateKind::Start(_))
            });
            let index = match found {
                Some(k) => StateId(k),
                None => {
                    let base = states.len();
                    for h in [s.heading, s.heading.opposite()] {
                        let label = format!("start{}:{h}", i + 1);
                        states.push(State {
                            kind: StateKind::Start(i),
                            cell: s.cell,
                            heading: h,
                            label,
                        });
                        actions.push(corridor);
                    }
                    flip.extend([Some(StateId(base + 1)), Some(StateId(base))]);
                    StateId(base)
                }
            };
            start_states.push(index);
        }
        let mut world = World {
            maze: maze.clone(),
            states,
            actions,
            goal_states,
            start_states,
            flip,
            truth: Vec::new(),
            corridor: Vec::new(),
            back: Vec::new(),
            longest_m: 0.0,
        };
        world.truth = world
            .state_ids()
            .map(|s| [0, 1].map(|a| world.compute_truth(s, a)))
            .collect();
        world.corridor = world
            .state_ids()
            .map(|s| [0, 1].map(|a| world.compute_same_corridor(s, a)))
            .collect();
        world.back = world
            .state_ids()
            .map(|s| world.compute_exits_back(s))
            .collect();
        world.longest_m = world
            .truth
            .iter()
            .flatten()
            .flatten()
            .map(|t| t.length_m)
            .fold(0.0, f32::max);
        world
    }

    fn compute_truth(&self, s: StateId, a: usize) -> Option<Transition> {
        let topo = self.maze.topology();
        let st = self.state(s);
        let edge = match (st.kind, self.actions(s)[a]) {
            (_, Action::Invert) => {
                return Some(Transition {
                    next: self.flip(s)?,
                    length_m: 0.0,
                    cells: vec![st.cell],
                    dead_end: false,
                });
            }
            (StateKind::Door(d), Action::Exit(e)) => topo.follow(d, e).clone(),
            (_, Action::Exit(_)) => topo.follow_from(st.cell, st.heading),
        };
        let mut cells = edge.cells.clone();
        let mut length_m = edge.length_m;
        let mut dead_end = false;
        let mut to = edge.to;
        if let Place::DeadEnd(c) = to {
            // The physical robot turns around in the dead-end and drives back.
            let n = cells.len();
            if n < 2 {
                return None;
            }
            let back = heading_between(cells[n - 1], cells[n - 2])?;
            let ret = topo.follow_from(c, back);
            if matches!(ret.to, Place::DeadEnd(_)) {
                return None;
            }
            cells.extend_from_slice(ret.cells.get(1..).unwrap_or(&[]));
            length_m += ret.length_m;
            dead_end = true;
            to = ret.to;
        }
        let next = match to {
            Place::Door(d) => self.state_of(Landmark::Door(d))?,
            Place::Goal(g, h) => self.state_of(Landmark::Goal(g, h))?,
            Place::DeadEnd(_) => return None,
        };
        Some(Transition {
            next,
            length_m,
            cells,
            dead_end,
        })
    }

    /// The maze this world was built from.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether there are no states at all.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// All states, by index.
    pub fn states(&self) -> &[State] {
        &self.states
    }

    /// Every state id, in index order.
    pub fn state_ids(&self) -> impl Iterator<Item = StateId> + use<> {
        (0..self.states.len()).map(StateId)
    }

    /// State `s` (a [`StateId`] of this world).
    pub fn state(&self, s: StateId) -> &State {
        &self.states[s.0]
    }

    /// The label of state `s` (`fr4`, `home:E`).
    pub fn label(&self, s: StateId) -> &str {
        &self.state(s).label
    }

    /// The two actions of state `s`.
    pub fn actions(&self, s: StateId) -> [Action; 2] {
        self.actions[s.0]
    }

    /// The state of a recognised landmark (emulated vision, §4.1).
    pub fn state_of(&self, landmark: Landmark) -> Option<StateId> {
        match landmark {
            Landmark::Door(d) => self.door_state(d),
            Landmark::Goal(g, h) => self
                .goal_states
                .get(g.0)?
                .iter()
                .copied()
                .find(|&s| self.state(s).heading == h),
        }
    }

    /// The state of door `d`: door states come first, in the order of
    /// [`maze::Topology::doors`].
    pub fn door_state(&self, d: DoorId) -> Option<StateId> {
        (d.0 < self.maze.topology().doors().len()).then_some(StateId(d.0))
    }

    /// The two facing states of goal `g`.
    pub fn goal_states(&self, g: GoalId) -> Option<[StateId; 2]> {
        self.goal_states.get(g.0).copied()
    }

    /// The goal a state is a facing of.
    pub fn goal_of(&self, s: StateId) -> Option<GoalId> {
        match self.states.get(s.0)?.kind {
            StateKind::Goal(g) => Some(g),
            _ => None,
        }
    }

    /// The state of each maze start pose (a goal facing if the start lies on a goal).
    pub fn start_states(&self) -> &[StateId] {
        &self.start_states
    }

    /// The same place facing the other way (corridor states only).
    pub fn flip(&self, s: StateId) -> Option<StateId> {
        self.flip.get(s.0).copied().flatten()
    }

    /// Runs action `a` of state `s` on the low level — an exit driven to the next
    /// landmark within `cap_s` simulated seconds, or the atomic invert (Eq. 4.4) — and
    /// returns the state it ends in (`None`: lost, out of time, or the invert refused)
    /// and the simulated seconds it took: one SMDP transition (§4.2).
    pub fn execute(
        &self,
        ll: &mut dyn crate::LowLevel,
        s: StateId,
        a: usize,
        cap_s: f32,
    ) -> (Option<StateId>, f32) {
        self.execute_changing(ll, s, a, cap_s, &[])
    }

    /// [`World::execute`] while the obstacles change ([`crate::LowLevel::take_changing`];
    /// an invert, in place, applies them all at once).
    pub fn execute_changing(
        &self,
        ll: &mut dyn crate::LowLevel,
        s: StateId,
        a: usize,
        cap_s: f32,
        changes: &[crate::BlockChange],
    ) -> (Option<StateId>, f32) {
        match self.actions(s)[a] {
            Action::Invert => {
                if let Some(last) = changes.last() {
                    ll.set_blocked(&last.cells);
                }
                match ll.invert() {
                    Ok(t) => (self.flip(s), t),
                    Err(_) => (None, 0.0),
                }
            }
            Action::Exit(e) => {
                let arr = if changes.is_empty() {
                    ll.take(e, cap_s)
                } else {
                    ll.take_changing(e, cap_s, changes)
                };
                (arr.landmark.and_then(|l| self.state_of(l)), arr.time_s)
            }
        }
    }

    /// The longest single action over the true topology, in metres (a dead-end round
    /// trip counts both ways).
    pub fn longest_action_m(&self) -> f32 {
        self.longest_m
    }

    /// The seconds after which one action that recognises no landmark counts as lost:
    /// `cfg.leg_cap_s`, or more on a maze whose longest action would take the robot
    /// longer at [`LOST_SLOWEST_M_PER_S`].
    pub fn leg_cap_s(&self, cfg: &crate::TrainerConfig) -> f32 {
        cfg.leg_cap_s
            .max(self.longest_action_m() / LOST_SLOWEST_M_PER_S)
    }

    /// The true outcome of action `a` in state `s` over the maze without blocks.
    pub fn truth(&self, s: StateId, a: usize) -> Option<&Transition> {
        self.truth.get(s.0)?.get(a)?.as_ref()
    }

    /// Puts the robot of `ll` in state `s` (supervisor reset).
    pub fn place(&self, ll: &mut dyn crate::LowLevel, s: StateId) -> Result<(), crate::HierError> {
        let st = self.state(s);
        match st.kind {
            StateKind::Door(d) => ll.reset_at_door(d),
            _ => ll.reset(st.cell, st.heading),
        }
    }

    /// The junction cell of a door state.
    pub fn junction_of(&self, s: StateId) -> Option<Cell> {
        match self.states.get(s.0)?.kind {
            StateKind::Door(d) => Some(self.maze.topology().door_at(d)?.junction),
            _ => None,
        }
    }

    /// The one action allowed after action `a` of state `s` led to `n`, if constrained:
    /// after an invert, forward (a second invert would only undo the first, and with
    /// γ = 1 and optimistic values the two facings' inverts could chase each other).
    /// The learner bootstraps on that action and the policies follow it.
    pub fn after(&self, s: StateId, a: usize, n: StateId) -> Option<usize> {
        (self.actions(s).get(a) == Some(&Action::Invert))
            .then(|| self.action_index(n, Action::Exit(Exit::Forward)))
            .flatten()
    }

    /// The action index of `action` in state `s`.
    pub fn action_index(&self, s: StateId, action: Action) -> Option<usize> {
        self.actions.get(s.0)?.iter().position(|&x| x == action)
    }

    /// What the robot recognises of a turned-round drive: having taken action `a` in
    /// state `s`, it arrived in `next`, back at the junction it just left (the number of
    /// the door label, §4.4) entering through the side it left by, or back at the goal or
    /// start it left facing the other way. A corridor cannot lead back to the side it
    /// left by, so the robot turned round in it: at a dead end, or at a block. Uses no
    /// map, only the two landmarks and the action.
    pub fn returned_same_side(&self, s: StateId, a: usize, next: StateId) -> bool {
        let (Some(st), Some(nx)) = (self.states.get(s.0), self.states.get(next.0)) else {
            return false;
        };
        let Some(Action::Exit(exit)) = self.actions[s.0].get(a).copied() else {
            return false;
        };
        match (st.kind, nx.kind) {
            (StateKind::Door(_), StateKind::Door(_)) => {
                let left_by = exit.heading(st.heading);
                self.junction_of(s) == self.junction_of(next) && nx.heading == left_by.opposite()
            }
            (StateKind::Goal(_) | StateKind::Start(_), _) => {
                nx.cell == st.cell && nx.heading == st.heading.opposite()
            }
            _ => false,
        }
    }

    /// The evaluation's blocked-path test, with the true map: a
    /// [`World::returned_same_side`] drive where the true corridor is no dead end. The
    /// learner never calls it (its test is [`crate::ExperienceGraph::knows_through`]);
    /// reports and pictures judge routes with it.
    pub fn is_blocked_return(&self, s: StateId, a: usize, next: StateId) -> bool {
        self.returned_same_side(s, a, next) && self.truth(s, a).is_none_or(|t| t.next != next)
    }

    /// Every state-action that leaves into the same corridor as `(s, a)`: at a door, the
    /// exits of the junction's doors that leave through the same side; in a corridor,
    /// `(s, a)` itself. A corridor found blocked from one door is blocked from them all.
    pub fn same_corridor(&self, s: StateId, a: usize) -> &[(StateId, usize)] {
        self.corridor
            .get(s.0)
            .and_then(|r| r.get(a))
            .map_or(&[], Vec::as_slice)
    }

    /// At door state `s`, every exit of its junction's doors that leaves through the side
    /// the robot arrived by (the drives back along the corridor it came from); empty for
    /// other states.
    pub fn exits_back(&self, s: StateId) -> &[(StateId, usize)] {
        self.back.get(s.0).map_or(&[], Vec::as_slice)
    }

    fn compute_exits_back(&self, s: StateId) -> Vec<(StateId, usize)> {
        let st = self.state(s);
        if !matches!(st.kind, StateKind::Door(_)) {
            return Vec::new();
        }
        self.exits_through(s, st.heading.opposite())
    }

    fn compute_same_corridor(&self, s: StateId, a: usize) -> Vec<(StateId, usize)> {
        let (StateKind::Door(_), Action::Exit(e)) = (self.state(s).kind, self.actions(s)[a]) else {
            return vec![(s, a)];
        };
        self.exits_through(s, e.heading(self.state(s).heading))
    }

    /// Every exit of the doors of door state `s`'s junction that leaves through `side`.
    fn exits_through(&self, s: StateId, side: Heading) -> Vec<(StateId, usize)> {
        let j = self.junction_of(s);
        let mut out = Vec::new();
        for (x, st) in self.state_ids().zip(&self.states) {
            if !matches!(st.kind, StateKind::Door(_)) || self.junction_of(x) != j {
                continue;
            }
            for (k, act) in self.actions(x).iter().enumerate() {
                if matches!(act, Action::Exit(e) if e.heading(st.heading) == side) {
                    out.push((x, k));
                }
            }
        }
        out
    }

    /// The door state and action that reverse door state `s`'s action `a` (Alg. 7's
    /// `invertedStateAction`): arriving through the side left by, leaving through the
    /// side arrived from.
    pub fn reverse(&self, s: StateId, a: usize) -> Option<(StateId, usize)> {
        let StateKind::Door(d) = self.states.get(s.0)?.kind else {
            return None;
        };
        let Action::Exit(e) = self.actions[s.0][a] else {
            return None;
        };
        let (d2, e2) = self.maze.topology().reverse(d, e)?;
        let s2 = self.door_state(d2)?;
        Some((s2, self.action_index(s2, Action::Exit(e2))?))
    }
}

/// The heading of one step from `a` to the neighbouring cell `b`.
pub fn heading_between(a: Cell, b: Cell) -> Option<Heading> {
    Heading::ALL.into_iter().find(|&h| a.step(h) == b)
}
