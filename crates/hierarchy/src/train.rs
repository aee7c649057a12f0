//! High-level SMDP Q-learning (§4.2): [`Trainer`] runs episodes from start states to one
//! goal, one decision at a time (so a page can run it in time slices), with ε-greedy
//! selection, Eq. 4.1's time-based reward and Q-learning (Eq. 2.4) from `tabular`.
//! Alongside it keeps the visit counts (Fig. 4.3), the per-episode steps and reward sums
//! (Fig. 4.4, 4.5), Alg. 6's path memory (§4.3), the experience graph (§5.2) and, when
//! asked to, §4.4's blocked-path detection with per-state exploration.

use maze::GoalId;
use rand::SeedableRng;
use rand_pcg::Pcg32;
use serde::Serialize;
use tabular::{QLearning, Selection, Table, select};

use crate::HierError;
use crate::dynamic::BlockedMemory;
use crate::graph::ExperienceGraph;
use crate::lowlevel::LowLevel;
use crate::paths::{PathConfig, PathMemory};
use crate::world::{Action, StateId, World};

/// The `hl.format` metadata value of a saved high level.
pub const KNOWLEDGE_FORMAT: &str = "hrlnav-high-level 1";

/// Hyper-parameters of the high level (thesis defaults, §4.2.1); reports list them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrainerConfig {
    /// Learning rate α = 0.3 (§2.1.3, kept in §4.2.1).
    pub alpha: f32,
    /// Discount γ = 0.99 (§2.1.3).
    pub gamma: f32,
    /// Exploration ε = 0.3 (§4.2.1, raised from 0.1).
    pub epsilon: f32,
    /// Eq. 4.1's reward at the goal, 100.
    pub goal_reward: f32,
    /// Eq. 4.1's time penalty: `−penalty · t / 3600` with `penalty` = 500.
    pub time_penalty: f32,
    /// Charge the time of the last action (the one that reaches the goal) too:
    /// `r = 100 − 500 t / 3600`. Eq. 4.1 read literally gives 100 whatever the time,
    /// which makes the learner blind to the length of the final corridor; default true.
    pub charge_final_leg: bool,
    /// An episode is cut after this many simulated seconds (reported as capped).
    pub episode_cap_s: f32,
    /// … or after this many decisions.
    pub max_decisions: usize,
    /// One high-level action that recognises no landmark within this many simulated
    /// seconds ends the episode (the robot is lost or stuck); raised on mazes with
    /// longer corridors ([`crate::World::leg_cap_s`]).
    pub leg_cap_s: f32,
    /// Whether a corridor state may invert direction (Alg. 8); false gives §4.2's
    /// robot that drives forward until the first door.
    pub invert: bool,
    /// Per-state exploration kept at states with a blocked exit (§4.4).
    pub blocked_epsilon: f32,
    /// The initial Q value of every state-action. Alg. 6 starts from zeros; with Eq. 4.1
    /// the true values are positive (≈ 100 less the time to go), so zeros are
    /// pessimistic and an action tried a few times early stays under-valued. Starting
    /// at the goal reward (optimistic) makes the greedy choice try what it has not
    /// learned yet.
    pub q_init: f32,
    /// On a detected block, the backup of the state that led there is repeated (same
    /// sample) until another action is greedy there, at most this many times (§4.4:
    /// "updated … so that the robot prioritizes another action"); 0 leaves plain
    /// Q-learning, which needs many round trips.
    pub block_replays: usize,
    /// Apply that update to the other doors that enter the same corridor too (they
    /// are other states of the same junction, §4.4 finds the block from each); default
    /// false — on maze 2 it did not shorten the adaptation.
    pub block_siblings: bool,
    /// A decision after which no landmark is recognised (lost, stuck, out of time) gets
    /// a terminal backup with its time penalty. Default false: with the simulator it
    /// cut maze 2's lost episodes by two thirds but one unlucky loss of a good action
    /// then drove maze 1's routes off the oracle's (13 of 20 seeds within 5 %, not 20).
    pub penalize_lost: bool,
}

impl Default for TrainerConfig {
    fn default() -> TrainerConfig {
        TrainerConfig {
            alpha: 0.3,
            gamma: 0.99,
            epsilon: 0.3,
            goal_reward: 100.0,
            time_penalty: 500.0,
            charge_final_leg: true,
            episode_cap_s: 3600.0,
            max_decisions: 400,
            leg_cap_s: 300.0,
            invert: true,
            blocked_epsilon: 0.3,
            q_init: 100.0,
            block_replays: 50,
            block_siblings: false,
            penalize_lost: false,
        }
    }
}

/// The most training episodes a command runs: 100 000 (each keeps its statistics, some
/// hundred bytes, and the thesis trains 300–600).
pub const MAX_EPISODES: usize = 100_000;

/// The largest magnitude of a reward or initial Q value: far above Eq. 4.1's +100 and
/// −500 per hour, small enough that sums over 10⁵ episodes stay exact to a unit in `f32`.
pub const MAX_VALUE: f32 = 1e6;

impl TrainerConfig {
    /// Checks every field's range before training: α ∈ (0, 1], γ, ε and the blocked ε
    /// ∈ [0, 1], rewards and the initial Q value finite and within ±[`MAX_VALUE`], caps
    /// positive (at most a simulated day), 1 ..= 100 000 decisions per episode and at
    /// most 10 000 block replays. The error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        const DAY_S: f32 = 86_400.0;
        bounds::rate("alpha", self.alpha)?;
        bounds::unit("gamma", self.gamma)?;
        bounds::unit("epsilon", self.epsilon)?;
        bounds::unit("blocked_epsilon", self.blocked_epsilon)?;
        bounds::finite("goal_reward", self.goal_reward, MAX_VALUE)?;
        bounds::within("time_penalty", self.time_penalty, 0.0, MAX_VALUE)?;
        bounds::finite("q_init", self.q_init, MAX_VALUE)?;
        bounds::above("episode_cap_s", self.episode_cap_s, 0.0, DAY_S)?;
        bounds::above("leg_cap_s", self.leg_cap_s, 0.0, DAY_S)?;
        bounds::count("max_decisions", self.max_decisions as u64, 1, 100_000)?;
        bounds::count("block_replays", self.block_replays as u64, 0, 10_000)?;
        Ok(())
    }

    /// Eq. 4.1: the reward of a decision that took `t` simulated seconds.
    pub fn reward(&self, t: f32, at_goal: bool) -> f32 {
        let penalty = -self.time_penalty * t / 3600.0;
        match (at_goal, self.charge_final_leg) {
            (true, true) => self.goal_reward + penalty,
            (true, false) => self.goal_reward,
            (false, _) => penalty,
        }
    }
}

/// What one episode did (Fig. 4.4, 4.5).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EpisodeStats {
    /// Episode number, from 0.
    pub episode: usize,
    /// The start state's label.
    pub start: String,
    /// High-level decisions taken.
    pub steps: usize,
    /// Sum of rewards.
    pub reward_sum: f32,
    /// Simulated seconds.
    pub time_s: f32,
    /// Whether the goal was reached.
    pub reached: bool,
    /// Whether the time or decision cap ended it.
    pub capped: bool,
    /// Blocked paths detected in it (§4.4).
    pub blocked_detections: usize,
}

/// One decision, as the trainer took it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// The state.
    pub state: StateId,
    /// The action index.
    pub action: usize,
    /// Whether it was an exploratory choice.
    pub exploratory: bool,
    /// The state reached (`None`: lost or out of time).
    pub next: Option<StateId>,
    /// Simulated seconds it took.
    pub time_s: f32,
    /// Eq. 4.1's reward.
    pub reward: f32,
    /// Whether §4.4's blocked-path test fired.
    pub blocked: bool,
}

#[derive(Clone, Debug)]
struct Running {
    start: StateId,
    state: StateId,
    steps: usize,
    reward_sum: f32,
    time_s: f32,
    detections: usize,
    trace: Vec<(StateId, usize)>,
}

/// The high-level learner for one goal (see the module docs).
#[derive(Clone, Debug)]
pub struct Trainer {
    world: World,
    goal: GoalId,
    cfg: TrainerConfig,
    q: Table,
    rng: Pcg32,
    starts: Vec<StateId>,
    visits: Vec<u64>,
    episodes: Vec<EpisodeStats>,
    paths: PathMemory,
    graph: ExperienceGraph,
    /// §4.4's blocked-door memory; detection runs when `detect_blocks` is on.
    pub blocked: BlockedMemory,
    /// Run §4.4's blocked-path test on every decision.
    pub detect_blocks: bool,
    running: Option<Running>,
}

impl Trainer {
    /// A learner for goal `goal` with episodes from `starts` (states of `world`), a
    /// zero Q table and a generator seeded with `seed`.
    pub fn new(
        world: World,
        goal: GoalId,
        starts: Vec<StateId>,
        cfg: TrainerConfig,
        seed: u64,
    ) -> Result<Trainer, HierError> {
        cfg.check()?;
        if world.goal_states(goal).is_none() {
            return Err(HierError::NoGoal {
                index: goal,
                goals: world.maze().goals.len(),
            });
        }
        let starts: Vec<StateId> = starts
            .into_iter()
            .filter(|&s| s.0 < world.len() && world.goal_of(s) != Some(goal))
            .collect();
        if starts.is_empty() {
            return Err(HierError::NoStarts {
                maze: world.maze().name.clone(),
            });
        }
        let n = world.len();
        Ok(Trainer {
            q: Table::filled(n, 2, cfg.q_init),
            rng: Pcg32::seed_from_u64(seed),
            starts,
            visits: vec![0; n],
            episodes: Vec::new(),
            paths: PathMemory::new(PathConfig::default()),
            graph: ExperienceGraph::new(&world, 1.3),
            blocked: BlockedMemory::default(),
            detect_blocks: false,
            running: None,
            world,
            goal,
            cfg,
        })
    }

    /// Replaces Alg. 6's path memory settings (before training; the memory is emptied).
    pub fn set_path_config(&mut self, cfg: PathConfig) {
        self.paths = PathMemory::new(cfg);
    }

    /// The state space.
    pub fn world(&self) -> &World {
        &self.world
    }
    /// The goal index trained for.
    pub fn goal(&self) -> GoalId {
        self.goal
    }
    /// The settings.
    pub fn config(&self) -> &TrainerConfig {
        &self.cfg
    }
    /// The settings, writable (e.g. ε = 0 for §4.4's adaptation runs).
    pub fn config_mut(&mut self) -> &mut TrainerConfig {
        &mut self.cfg
    }
    /// The Q table (states × 2).
    pub fn q(&self) -> &Table {
        &self.q
    }
    /// Replaces the Q table (a loaded one); must be `world.len() × 2`.
    pub fn set_q(&mut self, q: Table) -> Result<(), HierError> {
        if q.states() != self.world.len() || q.actions() != 2 {
            return Err(HierError::TableShape {
                states: q.states(),
                actions: q.actions(),
                want: self.world.len(),
            });
        }
        self.q = q;
        Ok(())
    }
    /// The start states episodes are drawn from.
    pub fn starts(&self) -> &[StateId] {
        &self.starts
    }
    /// Visits per state (Fig. 4.3).
    pub fn visits(&self) -> &[u64] {
        &self.visits
    }
    /// All finished episodes.
    pub fn episodes(&self) -> &[EpisodeStats] {
        &self.episodes
    }
    /// Alg. 6's memorised paths.
    pub fn paths(&self) -> &PathMemory {
        &self.paths
    }
    /// The experience graph.
    pub fn graph(&self) -> &ExperienceGraph {
        &self.graph
    }
    /// The experience graph, writable (blocked edges).
    pub fn graph_mut(&mut self) -> &mut ExperienceGraph {
        &mut self.graph
    }
    /// Whether an episode is under way.
    pub fn in_episode(&self) -> bool {
        self.running.is_some()
    }

    /// Starts an episode at a start drawn uniformly from [`Trainer::starts`] (a supervisor reset).
    pub fn begin_episode(&mut self, ll: &mut dyn LowLevel) -> Result<StateId, HierError> {
        use rand::Rng;
        // Drawn as u32: a usize range samples differently on 32-bit wasm than on 64-bit hosts.
        let start = self.starts[self.rng.random_range(0..self.starts.len() as u32) as usize];
        self.begin_at(ll, start)?;
        Ok(start)
    }

    /// Starts an episode at state `start`.
    pub fn begin_at(&mut self, ll: &mut dyn LowLevel, start: StateId) -> Result<(), HierError> {
        self.world.place(ll, start)?;
        self.visits[start] += 1;
        self.paths.begin(&self.world, start);
        self.running = Some(Running {
            start,
            state: start,
            steps: 0,
            reward_sum: 0.0,
            time_s: 0.0,
            detections: 0,
            trace: Vec::new(),
        });
        Ok(())
    }

    fn epsilon_at(&self, s: StateId) -> f32 {
        if self.blocked.contains_state(s) {
            self.cfg.epsilon.max(self.cfg.blocked_epsilon)
        } else {
            self.cfg.epsilon
        }
    }

    /// One decision of the running episode. Returns the decision and, when it ended the
    /// episode, the episode's statistics. Calling it outside an episode starts one.
    pub fn step(
        &mut self,
        ll: &mut dyn LowLevel,
    ) -> Result<(StepInfo, Option<EpisodeStats>), HierError> {
        if self.running.is_none() {
            self.begin_episode(ll)?;
        }
        let Some(mut run) = self.running.take() else {
            return Err(HierError::NoStarts {
                maze: String::new(),
            });
        };
        let s = run.state;
        let eps = self.epsilon_at(s);
        let mut choice = select(
            &self.q,
            s.0,
            Selection::EpsilonGreedy { epsilon: eps },
            &mut self.rng,
        );
        if !self.cfg.invert && self.world.actions(s)[choice.action] == Action::Invert {
            choice.action = 1 - choice.action;
        }
        if let Some(f) = run
            .trace
            .last()
            .and_then(|&(ps, pa)| self.world.after(ps, pa, s))
        {
            choice.action = f;
        }
        let a = choice.action;
        let remaining =
            (self.cfg.episode_cap_s - run.time_s).clamp(0.0, self.world.leg_cap_s(&self.cfg));
        let (next, dt) = self.world.execute(ll, s, a, remaining);
        run.steps += 1;
        run.time_s += dt;
        let at_goal = next.is_some_and(|n| self.world.goal_of(n) == Some(self.goal));
        let reward = self.cfg.reward(dt, at_goal);
        run.reward_sum += reward;
        let learner = QLearning {
            alpha: self.cfg.alpha,
            gamma: self.cfg.gamma,
        };
        let mut blocked = false;
        if next.is_none() && self.cfg.penalize_lost {
            // No landmark within the leg cap: the robot is lost or stuck. The decision
            // is charged its time and ends there (a terminal backup), so that actions
            // the low level cannot carry out lose value.
            learner.update(&mut self.q, s.0, a, reward, None);
        }
        if let Some(n) = next {
            self.visits[n] += 1;
            let next_value = (!at_goal).then(|| match self.world.after(s, a, n) {
                Some(f) => self.q.get(n.0, f),
                None => self.q.max(n.0),
            });
            learner.update_to(&mut self.q, s.0, a, reward, next_value);
            // §4.4 from what the robot recognised: back at the junction (or goal) it left,
            // through the side it left by, from a corridor its own experience says leads on.
            blocked = self.detect_blocks
                && self.world.returned_same_side(s, a, n)
                && self.graph.knows_through(&self.world, s, a);
            if blocked {
                run.detections += 1;
                self.blocked.insert(&self.world, s, a, &run.trace);
                // §4.4: update the state that led there until another action is preferred.
                // With `block_siblings`, the other doors of the junction whose exit
                // enters the same corridor get the same sample (they would come back to
                // the same door after the same round trip).
                let one = [(s, a)];
                let siblings = if self.cfg.block_siblings {
                    self.world.same_corridor(s, a)
                } else {
                    &one
                };
                for &(x, b) in siblings {
                    for _ in 0..self.cfg.block_replays {
                        if self.q.best_action(x.0) != b {
                            break;
                        }
                        learner.update(&mut self.q, x.0, b, reward, Some(n.0));
                    }
                }
                for &sa in self.world.same_corridor(s, a) {
                    self.graph.blocked.insert(sa);
                }
            } else {
                self.graph.observe(&self.world, s, a, n, dt);
                if !self.world.returned_same_side(s, a, n) {
                    // Driven through: the corridor is open again (§4.4's re-check).
                    if !self.graph.blocked.is_empty() {
                        for sa in self.world.same_corridor(s, a) {
                            self.graph.blocked.remove(sa);
                        }
                    }
                    self.blocked.reopened(&self.world, &self.q, s, a);
                }
            }
        }
        self.paths.observe(&self.world, s, a, dt, next);
        let info = StepInfo {
            state: s,
            action: a,
            exploratory: choice.exploratory,
            next,
            time_s: dt,
            reward,
            blocked,
        };
        let capped = next.is_none()
            || run.time_s >= self.cfg.episode_cap_s
            || run.steps >= self.cfg.max_decisions;
        if at_goal || capped {
            self.blocked.prune(&self.world, &self.q);
            let stats = EpisodeStats {
                episode: self.episodes.len(),
                start: self.world.label(run.start).to_string(),
                steps: run.steps,
                reward_sum: run.reward_sum,
                time_s: run.time_s,
                reached: at_goal,
                capped: !at_goal,
                blocked_detections: run.detections,
            };
            self.episodes.push(stats.clone());
            return Ok((info, Some(stats)));
        }
        if let Some(n) = next {
            run.state = n;
            run.trace.push((s, a));
        }
        self.running = Some(run);
        Ok((info, None))
    }

    /// Runs one whole episode from a random start.
    pub fn run_episode(&mut self, ll: &mut dyn LowLevel) -> Result<EpisodeStats, HierError> {
        self.begin_episode(ll)?;
        self.finish_episode(ll)
    }

    /// Runs the current episode to its end.
    pub fn finish_episode(&mut self, ll: &mut dyn LowLevel) -> Result<EpisodeStats, HierError> {
        loop {
            if let (_, Some(stats)) = self.step(ll)? {
                return Ok(stats);
            }
        }
    }

    /// The Q table with what else was learned in its metadata (the memorised paths,
    /// the experience graph, the blocked memory), for saving in the table file format.
    pub fn knowledge_table(&self) -> Table {
        let mut t = self.q.clone();
        t.set_meta("hl.format", KNOWLEDGE_FORMAT);
        t.set_meta("hl.maze", self.world.maze().name.clone());
        t.set_meta(
            "hl.goal",
            self.world
                .maze()
                .goal(self.goal)
                .map_or(String::new(), |g| g.name.clone()),
        );
        let paths: Vec<String> = self
            .paths
            .paths()
            .map(|p| {
                let steps: Vec<String> = p
                    .steps
                    .iter()
                    .map(|x| format!("{},{},{}", x.state.0, x.action, x.time_s))
                    .collect();
                format!(
                    "{}>{}>{}:{}",
                    p.from.0,
                    p.to.0,
                    p.arrival.0,
                    steps.join(";")
                )
            })
            .collect();
        t.set_meta("hl.paths", paths.join("|"));
        let mut edges = Vec::new();
        for (s, row) in self.graph.edges().iter().enumerate() {
            for (a, e) in row.iter().enumerate() {
                if let Some(e) = e {
                    edges.push(format!("{s},{a},{},{},{}", e.next.0, e.time_s, e.count));
                }
            }
        }
        t.set_meta("hl.graph", edges.join(";"));
        let blocked: Vec<String> = self
            .blocked
            .entries()
            .iter()
            .map(|e| {
                let via: Vec<String> = e.via.iter().map(|(x, b)| format!("{}/{b}", x.0)).collect();
                format!("{},{},{}", e.state.0, e.action, via.join(" "))
            })
            .collect();
        t.set_meta("hl.blocked", blocked.join(";"));
        t
    }

    /// Takes back a table written by [`Trainer::knowledge_table`] for the same maze.
    pub fn load_knowledge(&mut self, table: Table) -> Result<(), HierError> {
        let bad = |why: &str| HierError::Knowledge(why.to_string());
        if table.meta_value("hl.format") != Some(KNOWLEDGE_FORMAT) {
            return Err(bad("not a high-level table (no hl.format metadata)"));
        }
        if table.meta_value("hl.maze") != Some(self.world.maze().name.as_str()) {
            return Err(bad("the table was learned on another maze"));
        }
        let goal = self
            .world
            .maze()
            .goal(self.goal)
            .map_or("", |g| g.name.as_str());
        match table.meta_value("hl.goal") {
            Some(found) if found == goal => {}
            found => {
                return Err(HierError::Knowledge(format!(
                    "the table was trained for goal {:?}, not {goal:?}",
                    found.unwrap_or("")
                )));
            }
        }
        let n = self.world.len();
        let num = |x: &str| {
            x.parse::<f32>()
                .map_err(|_| bad("bad number in the metadata"))
        };
        let idx = |x: &str| {
            x.parse::<usize>()
                .ok()
                .filter(|&i| i < n.max(2))
                .ok_or_else(|| bad("bad index in the metadata"))
        };
        let state = |x: &str| idx(x).map(StateId);
        let mut paths = PathMemory::new(PathConfig::default());
        for p in table
            .meta_value("hl.paths")
            .unwrap_or("")
            .split('|')
            .filter(|x| !x.is_empty())
        {
            let (head, steps) = p.split_once(':').ok_or_else(|| bad("bad path"))?;
            let h: Vec<&str> = head.split('>').collect();
            if h.len() != 3 {
                return Err(bad("bad path head"));
            }
            let mut list = Vec::new();
            for st in steps.split(';').filter(|x| !x.is_empty()) {
                let f: Vec<&str> = st.split(',').collect();
                if f.len() != 3 {
                    return Err(bad("bad path step"));
                }
                list.push(crate::paths::PathStep {
                    state: state(f[0])?,
                    action: idx(f[1])? & 1,
                    time_s: num(f[2])?,
                });
            }
            paths.insert(crate::paths::MemorisedPath {
                from: GoalId(idx(h[0])?),
                to: GoalId(idx(h[1])?),
                arrival: state(h[2])?,
                steps: list,
            });
        }
        let mut graph = ExperienceGraph::new(&self.world, 1.3);
        for e in table
            .meta_value("hl.graph")
            .unwrap_or("")
            .split(';')
            .filter(|x| !x.is_empty())
        {
            let f: Vec<&str> = e.split(',').collect();
            if f.len() != 5 {
                return Err(bad("bad graph edge"));
            }
            let count = f[4].parse::<u32>().map_err(|_| bad("bad count"))?;
            graph.set_edge(
                state(f[0])?,
                idx(f[1])? & 1,
                crate::graph::GraphEdge {
                    next: state(f[2])?,
                    time_s: num(f[3])?,
                    count,
                },
            );
        }
        let mut blocked = BlockedMemory::default();
        for e in table
            .meta_value("hl.blocked")
            .unwrap_or("")
            .split(';')
            .filter(|x| !x.is_empty())
        {
            let f: Vec<&str> = e.split(',').collect();
            if f.len() != 3 {
                return Err(bad("bad blocked entry"));
            }
            let via = f[2]
                .split(' ')
                .filter(|x| !x.is_empty())
                .map(|x| {
                    let (v, b) = x.split_once('/').ok_or_else(|| bad("bad blocked way"))?;
                    Ok((state(v)?, idx(b)? & 1))
                })
                .collect::<Result<Vec<_>, HierError>>()?;
            blocked.insert(&self.world, state(f[0])?, idx(f[1])? & 1, &via);
        }
        self.set_q(table)?;
        self.paths = paths;
        self.graph = graph;
        self.blocked = blocked;
        Ok(())
    }

    /// The greedy policy from `start`, driven with `ll` (no learning, no exploration).
    pub fn greedy(&self, ll: &mut dyn LowLevel, start: StateId) -> GreedyRun {
        greedy_run(&self.world, &self.q, self.goal, ll, start, &self.cfg)
    }
}

/// A greedy run from one start (Fig. 4.6).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GreedyRun {
    /// The start state's label.
    pub start: String,
    /// Whether the goal was reached.
    pub reached: bool,
    /// Simulated seconds.
    pub time_s: f32,
    /// The labels of the states passed, start and arrival included.
    pub path: Vec<String>,
    /// The state indices passed.
    #[serde(skip)]
    pub states: Vec<StateId>,
    /// Why it stopped short: `"loop"`, `"cap"`, `"lost"`; empty when reached.
    pub failure: String,
}

/// Drives the greedy policy of `q` from `start` towards `goal`, capped in time and
/// decisions; a state reached a third time is a loop (reported, `reached` false).
pub fn greedy_run(
    world: &World,
    q: &Table,
    goal: GoalId,
    ll: &mut dyn LowLevel,
    start: StateId,
    cfg: &TrainerConfig,
) -> GreedyRun {
    let st = world.state(start);
    let mut run = GreedyRun {
        start: st.label.clone(),
        reached: false,
        time_s: 0.0,
        path: vec![st.label.clone()],
        states: vec![start],
        failure: String::new(),
    };
    if world.place(ll, start).is_err() {
        run.failure = "lost".into();
        return run;
    }
    let mut seen = vec![0u8; world.len()];
    let mut s = start;
    seen[s] = 1;
    let mut prev: Option<(StateId, usize)> = None;
    for _ in 0..cfg.max_decisions {
        let mut a = q.best_action(s.0);
        if !cfg.invert && world.actions(s)[a] == Action::Invert {
            a = 1 - a;
        }
        if let Some(f) = prev.and_then(|(ps, pa)| world.after(ps, pa, s)) {
            a = f;
        }
        prev = Some((s, a));
        let remaining = (cfg.episode_cap_s - run.time_s).clamp(0.0, world.leg_cap_s(cfg));
        let (next, dt) = world.execute(ll, s, a, remaining);
        run.time_s += dt;
        let Some(n) = next else {
            run.failure = if run.time_s >= cfg.episode_cap_s {
                "cap"
            } else {
                "lost"
            }
            .into();
            return run;
        };
        run.path.push(world.label(n).to_string());
        run.states.push(n);
        if world.goal_of(n) == Some(goal) {
            run.reached = true;
            return run;
        }
        seen[n] += 1;
        if seen[n] >= 3 {
            run.failure = "loop".into();
            return run;
        }
        s = n;
    }
    run.failure = "cap".into();
    run
}
