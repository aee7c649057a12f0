//! Multi-goal tours (§4.3): drive a route of goals leg by leg, one decision at a time
//! ([`Tour::step`]), planning each leg either with the thesis's memorised paths (Alg. 6
//! forward, Alg. 7/8 reversed, the shorter of the two) or on the experience graph
//! (§5.2's future work, replanned after every decision). A leg with no memorised path is
//! reported as such and not guessed; the robot is then put at the leg's goal by the
//! supervisor so the tour can go on, and the report says so.
//!
//! Blocked corridors (§4.4) are detected on the way like in training; the blocked
//! state-action leaves the experience graph and the leg is replanned on it (with the
//! memorised planner too: its paths know no way around a block). The tour says so
//! ([`TourEvent::Blocked`]) and adds the blocked door, with the leg's way to it, to the
//! blocked-door memory it carries ([`Tour::blocked_memory`]), which the next training
//! starts from.

use maze::{Cell, GoalId};
use serde::Serialize;

use crate::HierError;
use crate::dynamic::BlockedMemory;
use crate::graph::ExperienceGraph;
use crate::lowlevel::{BlockChange, Checkpoint, LowLevel};
use crate::oracle::Oracle;
use crate::paths::{PathMemory, PathPolicy, best_policy, forward_policy, reverse_path};
use crate::train::Trainer;
use crate::world::{Action, StateId, World};

/// How legs are planned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planner {
    /// The thesis: memorised paths, forward or reversed (§4.3).
    Memorised,
    /// The experience graph (§5.2).
    Graph,
}

/// Settings of a tour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TourConfig {
    /// How legs are planned.
    pub planner: Planner,
    /// Whether the invert-direction action is available (Alg. 8 rather than Alg. 7).
    pub invert: bool,
    /// Beyond the thesis: a robot that leaves its memorised path (no memorised path knows
    /// the state it is in) replans the rest of the leg on the experience graph instead of
    /// giving the leg up. §4.3 does not say what the robot does there; without the invert
    /// action it happens at the first door of every reversed path that starts facing away
    /// (Alg. 7 drives forward from the goal), and Fig. 4.7a shows those legs reached by
    /// longer ways. `false`: the leg ends there, reported.
    pub replan_off_path: bool,
    /// A leg is given up after this many simulated seconds.
    pub leg_cap_s: f32,
    /// … or this many decisions.
    pub max_decisions: usize,
}

impl TourConfig {
    /// Checks every field's range before a tour: the leg cap in (0, 86 400] s (at most
    /// a simulated day, as [`crate::TrainerConfig::check`]'s caps) and 1 ..= 100 000
    /// decisions per leg. The error names the field, its range and the value.
    /// [`Tour::new`] calls it.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        bounds::above("tour.leg_cap_s", self.leg_cap_s, 0.0, 86_400.0)?;
        bounds::count("tour.max_decisions", self.max_decisions as u64, 1, 100_000)?;
        Ok(())
    }
}

impl Default for TourConfig {
    fn default() -> TourConfig {
        TourConfig {
            planner: Planner::Memorised,
            invert: true,
            replan_off_path: true,
            leg_cap_s: 1800.0,
            max_decisions: 200,
        }
    }
}

/// One leg's outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LegResult {
    /// The goal it starts at.
    pub from: String,
    /// The goal it heads to.
    pub to: String,
    /// Whether it arrived.
    pub reached: bool,
    /// Simulated seconds.
    pub time_s: f32,
    /// The oracle's shortest time from the state the leg started in, over the map as it
    /// was when the oracle was measured (with the blocks placed before the tour).
    pub oracle_time_s: Option<f32>,
    /// The spread of that time over the drives the oracle averaged
    /// ([`Oracle::time_sd`]).
    pub oracle_sd_s: Option<f32>,
    /// The state labels passed, start and arrival included.
    pub path: Vec<String>,
    /// The states passed (indices into the world).
    #[serde(skip)]
    pub states: Vec<StateId>,
    /// `"memorised"`, `"memorised-reversed"`, `"graph"`, or `"none"`.
    pub plan: String,
    /// Blocked corridors detected on the leg.
    pub blocked_detections: usize,
    /// What went wrong or was done out of the ordinary; empty when nothing.
    pub note: String,
}

/// The whole tour.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TourReport {
    /// Legs, in order.
    pub legs: Vec<LegResult>,
    /// Sum of the legs' times.
    pub total_time_s: f32,
    /// Sum of the legs' oracle times.
    pub oracle_total_s: Option<f32>,
    /// The spread of that sum: the square root of the legs' summed `oracle_sd_s²` (legs
    /// driven independently).
    pub oracle_total_sd_s: Option<f32>,
    /// Whether every leg arrived.
    pub all_reached: bool,
}

#[derive(Clone)]
enum LegPolicy {
    Path(PathPolicy),
    Graph,
}

#[derive(Clone)]
struct LegRun {
    to: GoalId,
    policy: LegPolicy,
    result: LegResult,
    decisions: usize,
    seen: Vec<u8>,
    /// The decisions `(state, action)` of the leg so far that drove where the map says or
    /// into a block: the way to a blocked door the memory keeps.
    trace: Vec<(StateId, usize)>,
}

/// One decision of a tour: where the robot was, what it did, where it arrived.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision {
    /// The state it decided in.
    pub from: StateId,
    /// The action index taken in `from`.
    pub action: usize,
    /// The state it arrived in (`None`: lost or out of time between landmarks).
    pub to: Option<StateId>,
    /// Whether the robot took the arrival for §4.4's blocked return (back where it left,
    /// from a corridor its experience graph knows leads on).
    pub blocked: bool,
}

/// What [`Tour::step`] did.
#[derive(Clone, Debug, PartialEq)]
pub enum TourEvent {
    /// A decision was taken; the leg goes on.
    Moved,
    /// A decision ran into a block and came back (§4.4): the corridor left the experience
    /// graph, the door entered the blocked-door memory, and the leg, replanned, goes on.
    Blocked {
        /// The state the blocked action was taken in.
        state: StateId,
        /// The blocked action's index.
        action: usize,
    },
    /// A leg ended.
    LegDone(LegResult),
    /// The route is done.
    Finished,
}

/// What the last [`Tour::step`] found, to take its decision again ([`Tour::redrive`]):
/// the tour's progress and the low level's state before it, and the obstacle changes
/// the decision was driven with.
struct Undo {
    started: bool,
    state: StateId,
    current: Option<LegRun>,
    leg: usize,
    legs: Vec<LegResult>,
    blocked: BlockedMemory,
    graph: ExperienceGraph,
    ll: Checkpoint,
    changes: Vec<BlockChange>,
}

/// A tour being driven (see the module docs).
pub struct Tour {
    world: World,
    memory: PathMemory,
    graph: ExperienceGraph,
    oracle: Option<Oracle>,
    cfg: TourConfig,
    route: Vec<GoalId>,
    leg: usize,
    state: StateId,
    started: bool,
    current: Option<LegRun>,
    legs: Vec<LegResult>,
    blocked: BlockedMemory,
    last: Option<Decision>,
    undo: Option<Undo>,
}

impl Tour {
    /// A tour over `route` with what `trainer` learned (its paths, its
    /// experience graph, its blocked-door memory); `oracle` (if given) judges each leg.
    pub fn new(
        trainer: &Trainer,
        route: Vec<GoalId>,
        cfg: TourConfig,
        oracle: Option<Oracle>,
    ) -> Result<Tour, HierError> {
        cfg.check()?;
        let world = trainer.world().clone();
        for &g in &route {
            if world.goal_states(g).is_none() {
                return Err(HierError::NoGoal {
                    index: g,
                    goals: world.maze().goals.len(),
                });
            }
        }
        let state = route
            .first()
            .and_then(|&g| world.goal_states(g))
            .map_or(StateId(0), |s| s[0]);
        Ok(Tour {
            memory: trainer.paths().clone(),
            graph: trainer.graph().clone(),
            world,
            oracle,
            cfg,
            route,
            leg: 0,
            state,
            started: false,
            current: None,
            legs: Vec::new(),
            blocked: trainer.blocked.clone(),
            last: None,
            undo: None,
        })
    }

    /// The blocked-door memory: the trainer's, with every block this tour detected.
    pub fn blocked_memory(&self) -> &BlockedMemory {
        &self.blocked
    }

    /// Replaces the blocked-door memory the tour adds its detections to.
    pub fn set_blocked_memory(&mut self, memory: BlockedMemory) {
        self.blocked = memory;
    }

    /// The decision the last [`Tour::step`] took (`None` if it took none: a leg with no
    /// plan, or the end of the route).
    pub fn last_decision(&self) -> Option<Decision> {
        self.last
    }

    /// The legs done so far.
    pub fn legs(&self) -> &[LegResult] {
        &self.legs
    }

    /// The state the robot is in.
    pub fn state(&self) -> StateId {
        self.state
    }

    /// The state space.
    pub fn world(&self) -> &World {
        &self.world
    }

    fn put_at_goal(&mut self, ll: &mut dyn LowLevel, g: GoalId) -> Result<(), HierError> {
        if let Some([s, _]) = self.world.goal_states(g) {
            self.world.place(ll, s)?;
            self.state = s;
        }
        Ok(())
    }

    /// The first action of the shortest route the experience graph knows from `s` to
    /// goal `to`, with the inverts only when the tour has that action.
    fn graph_action(&self, s: StateId, to: GoalId) -> Option<usize> {
        let (policy, _) = self.graph.plan(&self.world, to, self.cfg.invert);
        policy.get(s.0).copied().flatten()
    }

    /// Every memorised path, forward or reversed, that leads to goal `to`.
    fn other_paths(&self, to: GoalId) -> Vec<PathPolicy> {
        let mut out = Vec::new();
        for p in self.memory.paths() {
            if p.to == to {
                out.push(forward_policy(&self.world, p, self.cfg.invert));
            }
            if p.from == to {
                out.push(reverse_path(&self.world, p, self.cfg.invert));
            }
        }
        out
    }

    fn begin_leg(&mut self) -> Option<LegRun> {
        let from = *self.route.get(self.leg)?;
        let to = *self.route.get(self.leg + 1)?;
        let name = |g: GoalId| {
            self.world
                .maze()
                .goal(g)
                .map_or(String::new(), |x| x.name.clone())
        };
        let oracle_time_s = self
            .oracle
            .as_ref()
            .and_then(|o| o.time(&self.world, self.state, to));
        let oracle_sd_s = self
            .oracle
            .as_ref()
            .and_then(|o| o.time_sd(&self.world, self.state, to));
        let mut result = LegResult {
            from: name(from),
            to: name(to),
            reached: false,
            time_s: 0.0,
            oracle_time_s,
            oracle_sd_s,
            path: vec![self.world.label(self.state).to_string()],
            states: vec![self.state],
            plan: "none".into(),
            blocked_detections: 0,
            note: String::new(),
        };
        let policy = match self.cfg.planner {
            Planner::Memorised => {
                match best_policy(&self.world, &self.memory, from, to, self.cfg.invert) {
                    Some(p) => {
                        result.plan = if p.reversed {
                            "memorised-reversed"
                        } else {
                            "memorised"
                        }
                        .into();
                        LegPolicy::Path(p)
                    }
                    None => {
                        result.note = "no memorised path between these goals".into();
                        LegPolicy::Graph
                    }
                }
            }
            Planner::Graph => {
                result.plan = "graph".into();
                LegPolicy::Graph
            }
        };
        Some(LegRun {
            to,
            policy,
            result,
            decisions: 0,
            seen: vec![0; self.world.len()],
            trace: Vec::new(),
        })
    }

    fn end_leg(
        &mut self,
        ll: &mut dyn LowLevel,
        mut run: LegRun,
        reached: bool,
        note: &str,
    ) -> Result<TourEvent, HierError> {
        run.result.reached = reached;
        if !note.is_empty() {
            if !run.result.note.is_empty() {
                run.result.note.push_str("; ");
            }
            run.result.note.push_str(note);
        }
        if !reached {
            self.put_at_goal(ll, run.to)?;
            run.result
                .note
                .push_str("; the supervisor put the robot at the leg's goal");
        }
        self.leg += 1;
        self.legs.push(run.result.clone());
        Ok(TourEvent::LegDone(run.result))
    }

    /// One decision of the tour (or the end of a leg, or of the route).
    pub fn step(&mut self, ll: &mut dyn LowLevel) -> Result<TourEvent, HierError> {
        self.step_with(ll, Vec::new())
    }

    /// Takes the last decision again with the obstacles changed to `cells` from `at_s`
    /// seconds into it (a block placed, or taken away, while the robot drives it): the
    /// tour and the low level go back to where they stood before the decision
    /// ([`LowLevel::checkpoint`]), and the same action is driven again with the change
    /// ([`LowLevel::take_changing`]). Up to `at_s` the robot drives exactly as it did (the
    /// same random draws), so it meets the block from where it was at that moment; what
    /// follows (a blocked return, the memory, the replanning, the leg's end) is then that
    /// of any block. Changes accumulate over re-drives of one decision; a change replaces
    /// those due at or after its time. The event is the decision's new one, and the low
    /// level's trail is the whole decision's again.
    ///
    /// Returns `None` and only places the obstacles when there is nothing to re-drive:
    /// no decision taken yet or since the last leg or route end without one, an invert
    /// (in place, it passes no cell), or a low level that keeps no checkpoint.
    pub fn redrive(
        &mut self,
        ll: &mut dyn LowLevel,
        at_s: f32,
        cells: &[Cell],
    ) -> Result<Option<TourEvent>, HierError> {
        let Some(undo) = self.undo.take() else {
            ll.set_blocked(cells);
            return Ok(None);
        };
        if !ll.restore(&undo.ll) {
            ll.set_blocked(cells);
            return Ok(None);
        }
        // NaN or negative: from the decision's start.
        let at_s = at_s.max(0.0);
        let mut changes = undo.changes;
        changes.retain(|c| c.at_s < at_s);
        changes.push(BlockChange {
            at_s,
            cells: cells.to_vec(),
        });
        self.started = undo.started;
        self.state = undo.state;
        self.current = undo.current;
        self.leg = undo.leg;
        self.legs = undo.legs;
        self.blocked = undo.blocked;
        self.graph = undo.graph;
        self.step_with(ll, changes).map(Some)
    }

    fn step_with(
        &mut self,
        ll: &mut dyn LowLevel,
        changes: Vec<BlockChange>,
    ) -> Result<TourEvent, HierError> {
        self.undo = ll.checkpoint().map(|cp| Undo {
            started: self.started,
            state: self.state,
            current: self.current.clone(),
            leg: self.leg,
            legs: self.legs.clone(),
            blocked: self.blocked.clone(),
            graph: self.graph.clone(),
            ll: cp,
            changes: Vec::new(),
        });
        let event = self.decide(ll, &changes);
        // Only a drive along corridors can be re-driven.
        let drove = self
            .last
            .is_some_and(|d| self.world.actions(d.from)[d.action] != Action::Invert);
        match (drove, self.undo.as_mut()) {
            (true, Some(u)) => u.changes = changes,
            _ => self.undo = None,
        }
        event
    }

    fn decide(
        &mut self,
        ll: &mut dyn LowLevel,
        changes: &[BlockChange],
    ) -> Result<TourEvent, HierError> {
        self.last = None;
        if !self.started {
            self.started = true;
            if let Some(&g) = self.route.first() {
                self.put_at_goal(ll, g)?;
            }
        }
        let mut run = match self.current.take() {
            Some(run) => run,
            None => match self.begin_leg() {
                Some(run) => {
                    if matches!(run.policy, LegPolicy::Graph)
                        && self.cfg.planner == Planner::Memorised
                    {
                        // No memorised path: reported, not guessed.
                        return self.end_leg(ll, run, false, "");
                    }
                    run
                }
                None => return Ok(TourEvent::Finished),
            },
        };
        let s = self.state;
        let a = match &run.policy {
            LegPolicy::Path(p) => match p.actions.get(&s) {
                Some(&a) => Some(a),
                None => {
                    // Off the chosen path: any other memorised path to the same goal
                    // that knows this state (forward or reversed) carries on.
                    let other = self
                        .other_paths(run.to)
                        .into_iter()
                        .find_map(|q| q.actions.get(&s).copied());
                    let graph = if other.is_none() && self.cfg.replan_off_path {
                        self.graph_action(s, run.to)
                    } else {
                        None
                    };
                    let note = if other.is_some() {
                        "continued on another memorised path at"
                    } else if graph.is_some() {
                        run.policy = LegPolicy::Graph;
                        "off the memorised path, replanned on the experience graph at"
                    } else {
                        ""
                    };
                    if !note.is_empty() && !run.result.note.contains(note) {
                        if !run.result.note.is_empty() {
                            run.result.note.push_str("; ");
                        }
                        run.result
                            .note
                            .push_str(&format!("{note} {}", self.world.label(s)));
                    }
                    other.or(graph)
                }
            },
            LegPolicy::Graph => self.graph_action(s, run.to),
        };
        let Some(mut a) = a else {
            let why = match run.policy {
                LegPolicy::Path(_) => format!("off the memorised path at {}", self.world.label(s)),
                LegPolicy::Graph => format!("no known route from {}", self.world.label(s)),
            };
            return self.end_leg(ll, run, false, &why);
        };
        if !self.cfg.invert && self.world.actions(s)[a] == Action::Invert {
            a = 1 - a;
        }
        let remaining = (self.cfg.leg_cap_s - run.result.time_s).max(0.0);
        let (next, dt) = self.world.execute_changing(ll, s, a, remaining, changes);
        run.result.time_s += dt;
        run.decisions += 1;
        let Some(n) = next else {
            self.last = Some(Decision {
                from: s,
                action: a,
                to: None,
                blocked: false,
            });
            return self.end_leg(ll, run, false, "lost or out of time between landmarks");
        };
        run.result.path.push(self.world.label(n).to_string());
        run.result.states.push(n);
        self.state = n;
        // §4.4 from what the robot recognised (as in training): back at the junction or
        // goal it left, through the side it left by, from a corridor its own experience
        // says leads on.
        let blocked =
            self.world.returned_same_side(s, a, n) && self.graph.knows_through(&self.world, s, a);
        self.last = Some(Decision {
            from: s,
            action: a,
            to: Some(n),
            blocked,
        });
        if blocked {
            // The blocked door enters the memory, with the leg's way to it.
            self.blocked.insert(&self.world, s, a, &run.trace);
        }
        run.trace.push((s, a));
        if blocked {
            run.result.blocked_detections += 1;
            for &sa in self.world.same_corridor(s, a) {
                self.graph.blocked.insert(sa);
            }
            if !matches!(run.policy, LegPolicy::Graph) {
                run.result.note = format!(
                    "blocked after {}: replanned on the experience graph",
                    self.world.label(s)
                );
            }
            run.policy = LegPolicy::Graph;
        } else {
            self.graph.observe(&self.world, s, a, n, dt);
        }
        if self.world.goal_of(n) == Some(run.to) {
            return self.end_leg(ll, run, true, "");
        }
        run.seen[n] = run.seen[n].saturating_add(1);
        if run.seen[n] >= 3 {
            return self.end_leg(ll, run, false, "loop");
        }
        if run.result.time_s >= self.cfg.leg_cap_s || run.decisions >= self.cfg.max_decisions {
            return self.end_leg(ll, run, false, "leg cap");
        }
        self.current = Some(run);
        Ok(if blocked {
            TourEvent::Blocked {
                state: s,
                action: a,
            }
        } else {
            TourEvent::Moved
        })
    }

    /// Drives the whole route and sums it up.
    pub fn run(&mut self, ll: &mut dyn LowLevel) -> Result<TourReport, HierError> {
        while self.step(ll)? != TourEvent::Finished {}
        Ok(self.report())
    }

    /// The report of the legs done so far.
    pub fn report(&self) -> TourReport {
        let total_time_s = self.legs.iter().map(|l| l.time_s).sum();
        let oracle_total_s = self
            .legs
            .iter()
            .map(|l| l.oracle_time_s)
            .sum::<Option<f32>>();
        let oracle_total_sd_s = self
            .legs
            .iter()
            .map(|l| l.oracle_sd_s.map(|sd| sd * sd))
            .sum::<Option<f32>>()
            .map(f32::sqrt);
        TourReport {
            legs: self.legs.clone(),
            total_time_s,
            oracle_total_s,
            oracle_total_sd_s,
            all_reached: self.legs.iter().all(|l| l.reached),
        }
    }
}
