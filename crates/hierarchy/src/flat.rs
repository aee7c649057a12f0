//! A flat learner for the hierarchy's task, for the comparison the thesis leaves to
//! future work (§5.2: "evaluate the performance and advantages of the HRL approach when
//! compared to other approaches"). Beyond the thesis.
//!
//! Q-learning over `(cell, heading)` states — every open cell, four headings — with one
//! decision at every cell: drive on to the next cell, turn left or right where the cell
//! has an opening on that side, or invert direction (Eq. 4.4's 180° turn, in corridor
//! cells and dead ends only, as §4.2.3 allows it). Only the actions a cell allows are
//! chosen or bootstrapped on. The reward is the high level's Eq. 4.1 ([`TrainerConfig::reward`],
//! the same preset), the exploration its ε-greedy, the starts the maze's start poses.
//!
//! Each decision is timed by the corridor-time model at cell scale ([`CorridorTimeConfig`]): a
//! cell driven takes `cell size / speed`, a turn adds the corner time (at a junction,
//! the junction-turn time instead), an invert the 180° time. A route therefore costs
//! the flat learner exactly what it costs [`crate::CorridorTimeModel`], so both are
//! judged on one clock. It does not drive the simulated E-puck: the learned skills run
//! from landmark to landmark, and stopping them at every cell centre is another low
//! level, not built here.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use maze::{Cell, CellClass, GoalId, Heading, Maze};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;

use crate::HierError;
use crate::topo::CorridorTimeConfig;
use crate::train::TrainerConfig;

/// Drive on to the next cell.
pub const FORWARD: usize = 0;
/// Turn left into the cell on the left.
pub const LEFT: usize = 1;
/// Turn right into the cell on the right.
pub const RIGHT: usize = 2;
/// The 180° turn in place.
pub const INVERT: usize = 3;
/// The flat learner's action count.
pub const ACTIONS: usize = 4;

/// The flat state space of one maze towards one goal: per state and action, the state
/// reached and its seconds (`None`: not allowed there).
#[derive(Clone, Debug)]
pub struct FlatWorld {
    cols: i32,
    cells: Vec<Cell>,
    /// Grid index → dense cell index.
    index: Vec<Option<u32>>,
    moves: Vec<[Option<(u32, f32)>; ACTIONS]>,
    goal: Vec<bool>,
    starts: Vec<usize>,
}

fn heading_index(h: Heading) -> usize {
    match h {
        Heading::E => 0,
        Heading::N => 1,
        Heading::W => 2,
        Heading::S => 3,
    }
}

impl FlatWorld {
    /// The flat world of `maze` towards goal `goal`, timed by `timing`.
    pub fn new(
        maze: &Maze,
        goal: GoalId,
        timing: CorridorTimeConfig,
    ) -> Result<FlatWorld, HierError> {
        let Some(g) = maze.goal(goal) else {
            return Err(HierError::NoGoal {
                index: goal,
                goals: maze.goals.len(),
            });
        };
        let cols = maze.cols();
        let cells: Vec<Cell> = maze.cells().filter(|&c| maze.is_open(c)).collect();
        let mut index = vec![None; (cols * maze.rows()) as usize];
        for (i, c) in cells.iter().enumerate() {
            index[(c.row * cols + c.col) as usize] = Some(i as u32);
        }
        let cell_s = maze.cell_size / timing.speed_mps;
        let state = |c: Cell, h: Heading| -> Option<u32> {
            let i = index
                .get((c.row * cols + c.col) as usize)
                .copied()
                .flatten()?;
            Some(i * 4 + heading_index(h) as u32)
        };
        let mut moves = Vec::with_capacity(cells.len() * 4);
        let mut goal_flags = Vec::with_capacity(cells.len() * 4);
        for &c in &cells {
            let class = maze.class(c);
            for h in Heading::ALL {
                let go = |to: Heading, extra: f32| {
                    let n = c.step(to);
                    (maze.is_open(n) && n.col >= 0 && n.row >= 0)
                        .then(|| state(n, to).map(|s| (s, cell_s + extra)))
                        .flatten()
                };
                // As the corridor-time model charges them: a turn at a junction costs the
                // junction-turn time, one at a corner the corner time.
                let turn = if class == CellClass::Junction {
                    timing.junction_turn_s
                } else {
                    timing.corner_s
                };
                let invert = matches!(class, CellClass::Corridor | CellClass::DeadEnd)
                    .then(|| state(c, h.opposite()).map(|s| (s, timing.uturn_s)))
                    .flatten();
                moves.push([go(h, 0.0), go(h.left(), turn), go(h.right(), turn), invert]);
                goal_flags.push(c == g.cell);
            }
        }
        let starts = maze
            .starts
            .iter()
            .filter(|s| s.cell != g.cell)
            .filter_map(|s| state(s.cell, s.heading).map(|x| x as usize))
            .collect::<Vec<_>>();
        if starts.is_empty() {
            return Err(HierError::NoStarts {
                maze: maze.name.clone(),
            });
        }
        Ok(FlatWorld {
            cols,
            cells,
            index,
            moves,
            goal: goal_flags,
            starts,
        })
    }

    /// Number of states (open cells × 4 headings).
    pub fn len(&self) -> usize {
        self.moves.len()
    }

    /// Whether there are no states.
    pub fn is_empty(&self) -> bool {
        self.moves.is_empty()
    }

    /// The start states (the maze's start poses not on the goal).
    pub fn starts(&self) -> &[usize] {
        &self.starts
    }

    /// Whether state `s` is at the goal.
    pub fn is_goal(&self, s: usize) -> bool {
        self.goal.get(s).copied().unwrap_or(false)
    }

    /// The cell and heading of state `s`.
    pub fn pose(&self, s: usize) -> (Cell, Heading) {
        (self.cells[s / 4], Heading::ALL[s % 4])
    }

    /// The state of a pose, if its cell is open.
    pub fn state_of(&self, c: Cell, h: Heading) -> Option<usize> {
        if c.col < 0 || c.row < 0 || c.col >= self.cols {
            return None;
        }
        let i = self
            .index
            .get((c.row * self.cols + c.col) as usize)
            .copied()
            .flatten()?;
        Some(i as usize * 4 + heading_index(h))
    }

    /// Action `a` of state `s`: the state reached and its seconds, if allowed.
    pub fn step(&self, s: usize, a: usize) -> Option<(usize, f32)> {
        self.moves
            .get(s)?
            .get(a)
            .copied()
            .flatten()
            .map(|(n, t)| (n as usize, t))
    }

    /// The shortest time from state `from` to the goal over this action set (Dijkstra),
    /// the flat learner's own optimum.
    pub fn optimum(&self, from: usize) -> Option<f32> {
        #[derive(PartialEq)]
        struct Item(f32, usize);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Item) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Item) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let mut dist = vec![f32::INFINITY; self.len()];
        let mut heap = BinaryHeap::new();
        dist[from] = 0.0;
        heap.push(Item(0.0, from));
        while let Some(Item(d, s)) = heap.pop() {
            if d > dist[s] {
                continue;
            }
            if self.is_goal(s) && s != from {
                return Some(d);
            }
            for a in 0..ACTIONS {
                if let Some((n, t)) = self.step(s, a)
                    && d + t < dist[n]
                {
                    dist[n] = d + t;
                    heap.push(Item(d + t, n));
                }
            }
        }
        None
    }
}

/// What one flat action did ([`FlatRun::step`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatStep {
    /// The state reached; `None` when the action ended nowhere (the robot stalled or ran
    /// out of time, or the low level refused the action): the episode ends there.
    pub to: Option<usize>,
    /// Seconds the action took.
    pub time_s: f32,
    /// The state reached is not the one the action leads to in the [`FlatWorld`] (the
    /// robot took another way); the learner goes on from where the robot is.
    pub wrong: bool,
    /// The robot touched a wall during the action.
    pub collided: bool,
}

/// One episode of a [`FlatDynamics`]: the robot placed at a start, driven action after
/// action.
pub trait FlatRun {
    /// The action this low level has already committed to at state `s` (a door skill
    /// started one cell early, see [`crate::flat_sim`]); the learner takes it there.
    /// Taken once: a second call for the same arrival returns `None`.
    fn forced(&mut self, s: usize) -> Option<usize>;
    /// Takes action `a` at state `s`. `plan` gives the decision at a later state that
    /// the low level needs before the robot gets there (the junction's exit, chosen when
    /// the robot enters the junction's approach cell): the learner's choice there,
    /// returned by [`FlatRun::forced`] on arrival.
    fn step(
        &mut self,
        s: usize,
        a: usize,
        plan: &mut dyn FnMut(usize) -> Option<usize>,
    ) -> FlatStep;
}

/// What a flat learner runs on: the state graph ([`FlatWorld`]: states, the actions
/// each allows, goal, starts) and a low level that carries the actions out — the
/// corridor-time model at cell scale ([`FlatWorld`] itself) or the simulated E-puck
/// ([`crate::flat_sim::SimFlat`]).
pub trait FlatDynamics {
    /// One episode's driving state.
    type Run<'r>: FlatRun
    where
        Self: 'r;
    /// The state graph: what the learner may choose at each state.
    fn graph(&self) -> &FlatWorld;
    /// Puts the robot at start state `start` (a supervisor reset) for a new episode.
    fn begin(&mut self, start: usize) -> Result<Self::Run<'_>, HierError>;
    /// A short name for reports (`"topo-cells"`, `"sim"`).
    fn name(&self) -> &'static str;
}

/// The corridor-time model's episode: the world's own moves.
pub struct TopoRun<'r>(&'r FlatWorld);

impl FlatRun for TopoRun<'_> {
    fn forced(&mut self, _s: usize) -> Option<usize> {
        None
    }

    fn step(
        &mut self,
        s: usize,
        a: usize,
        _plan: &mut dyn FnMut(usize) -> Option<usize>,
    ) -> FlatStep {
        let m = self.0.step(s, a);
        FlatStep {
            to: m.map(|(n, _)| n),
            time_s: m.map_or(0.0, |(_, t)| t),
            wrong: false,
            collided: false,
        }
    }
}

impl FlatDynamics for FlatWorld {
    type Run<'r> = TopoRun<'r>;

    fn graph(&self) -> &FlatWorld {
        self
    }

    fn begin(&mut self, start: usize) -> Result<TopoRun<'_>, HierError> {
        if start >= self.len() {
            return Err(HierError::LowLevel(format!("no flat state {start}")));
        }
        Ok(TopoRun(self))
    }

    fn name(&self) -> &'static str {
        "topo-cells"
    }
}

/// What one flat episode did.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FlatEpisode {
    /// Decisions taken.
    pub decisions: usize,
    /// Simulated seconds.
    pub time_s: f32,
    /// Whether the goal was reached.
    pub reached: bool,
    /// Actions that ended nowhere (stall, time-out, refused): at most one, it ends the
    /// episode.
    pub lost: usize,
    /// Actions that reached another state than the flat world's.
    pub wrong: usize,
    /// Actions during which the robot touched a wall.
    pub collided: usize,
}

/// A greedy run of the flat policy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatGreedy {
    /// Whether the goal was reached.
    pub reached: bool,
    /// Simulated seconds.
    pub time_s: f32,
    /// Decisions taken.
    pub decisions: usize,
}

/// The flat Q-learner (see the module docs), on a [`FlatDynamics`].
#[derive(Clone, Debug)]
pub struct FlatLearner<D: FlatDynamics = FlatWorld> {
    dynamics: D,
    /// The dynamics' state graph, kept beside it: an episode borrows the dynamics.
    graph: FlatWorld,
    cfg: TrainerConfig,
    q: Vec<[f32; ACTIONS]>,
    rng: Pcg32,
    /// The decision cap of one episode (besides [`TrainerConfig::episode_cap_s`]).
    pub max_decisions: usize,
}

/// The allowed action of `s` with the highest Q value (the first of equals).
fn best_of(graph: &FlatWorld, q: &[[f32; ACTIONS]], s: usize) -> Option<(usize, f32)> {
    let mut best: Option<(usize, f32)> = None;
    for (a, &qa) in q[s].iter().enumerate() {
        if graph.step(s, a).is_some() && best.is_none_or(|(_, v)| qa > v) {
            best = Some((a, qa));
        }
    }
    best
}

/// ε-greedy over the allowed actions of `s`.
fn choose_of(
    graph: &FlatWorld,
    q: &[[f32; ACTIONS]],
    epsilon: f32,
    rng: &mut Pcg32,
    s: usize,
) -> Option<usize> {
    if rng.random::<f32>() < epsilon {
        let allowed = (0..ACTIONS).filter(|&a| graph.step(s, a).is_some()).count() as u32;
        if allowed == 0 {
            return None;
        }
        // Drawn as u32: one seed, one run on 32- and 64-bit targets.
        let k = rng.random_range(0..allowed) as usize;
        (0..ACTIONS).filter(|&a| graph.step(s, a).is_some()).nth(k)
    } else {
        best_of(graph, q, s).map(|(a, _)| a)
    }
}

impl<D: FlatDynamics> FlatLearner<D> {
    /// A learner over `dynamics` with `cfg`'s α, γ, ε, initial Q and Eq. 4.1 reward; its
    /// generator seeded with `seed`. An episode is capped at `cfg.episode_cap_s` and at
    /// ten decisions per state (enough to cross any maze several times).
    pub fn new(dynamics: D, cfg: TrainerConfig, seed: u64) -> FlatLearner<D> {
        let graph = dynamics.graph().clone();
        let n = graph.len();
        FlatLearner {
            q: vec![[cfg.q_init; ACTIONS]; n],
            rng: Pcg32::seed_from_u64(seed),
            max_decisions: 10 * n,
            dynamics,
            graph,
            cfg,
        }
    }

    /// The state graph.
    pub fn world(&self) -> &FlatWorld {
        &self.graph
    }

    /// The low level the actions run on.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// One episode from a start drawn uniformly from the world's starts. A failed
    /// action (the robot stalled or ran out of time) ends it, as a lost leg ends the
    /// hierarchical learner's, with no update.
    pub fn run_episode(&mut self) -> Result<FlatEpisode, HierError> {
        let FlatLearner {
            dynamics,
            graph,
            cfg,
            q,
            rng,
            max_decisions,
        } = self;
        let starts = graph.starts.len() as u32;
        let mut s = graph.starts[rng.random_range(0..starts) as usize];
        let mut run = dynamics.begin(s)?;
        let mut ep = FlatEpisode::default();
        while ep.decisions < *max_decisions && ep.time_s < cfg.episode_cap_s {
            let a = match run.forced(s) {
                Some(a) => a,
                None => match choose_of(graph, q, cfg.epsilon, rng, s) {
                    Some(a) => a,
                    None => break,
                },
            };
            let out = run.step(s, a, &mut |j| choose_of(graph, q, cfg.epsilon, rng, j));
            ep.decisions += 1;
            ep.time_s += out.time_s;
            ep.wrong += usize::from(out.wrong);
            ep.collided += usize::from(out.collided);
            let Some(n) = out.to else {
                ep.lost += 1;
                break;
            };
            let at_goal = graph.is_goal(n);
            let r = cfg.reward(out.time_s, at_goal);
            let target = if at_goal {
                r
            } else {
                r + cfg.gamma * best_of(graph, q, n).map_or(0.0, |(_, v)| v)
            };
            let qa = &mut q[s][a];
            *qa += cfg.alpha * (target - *qa);
            if at_goal {
                ep.reached = true;
                break;
            }
            s = n;
        }
        Ok(ep)
    }

    /// The greedy policy from `start` (no learning, no exploration); a state seen twice
    /// is a loop (the policy is deterministic), reported as not reached.
    pub fn greedy(&mut self, start: usize) -> Result<FlatGreedy, HierError> {
        let (graph, q) = (&self.graph, &self.q);
        self.dynamics
            .drive(start, &mut |s| best_of(graph, q, s).map(|(a, _)| a))
    }
}

/// Driving a fixed policy (a greedy one, or the flat optimum's route).
pub trait FlatDrive {
    /// Drives `policy` from `start` until the goal, a state seen twice (a loop: not
    /// reached), a state without an action or a failed action (not reached).
    fn drive(
        &mut self,
        start: usize,
        policy: &mut dyn FnMut(usize) -> Option<usize>,
    ) -> Result<FlatGreedy, HierError>;
}

impl<D: FlatDynamics> FlatDrive for D {
    fn drive(
        &mut self,
        start: usize,
        policy: &mut dyn FnMut(usize) -> Option<usize>,
    ) -> Result<FlatGreedy, HierError> {
        let len = self.graph().len();
        let goal: Vec<bool> = (0..len).map(|s| self.graph().is_goal(s)).collect();
        let mut seen = vec![false; len];
        let mut out = FlatGreedy {
            reached: false,
            time_s: 0.0,
            decisions: 0,
        };
        let mut run = self.begin(start)?;
        let mut s = start;
        while !seen[s] {
            seen[s] = true;
            let a = match run.forced(s) {
                Some(a) => a,
                None => match policy(s) {
                    Some(a) => a,
                    None => return Ok(out),
                },
            };
            let step = run.step(s, a, policy);
            out.decisions += 1;
            out.time_s += step.time_s;
            let Some(n) = step.to else { return Ok(out) };
            if goal[n] {
                out.reached = true;
                return Ok(out);
            }
            s = n;
        }
        Ok(out)
    }
}

impl FlatWorld {
    /// The policy of this world's optimum (Dijkstra on its clock): at each state the
    /// allowed action whose time plus the optimum from where it leads is least; `None`
    /// where the goal cannot be reached. One Dijkstra per state: for mazes of some
    /// hundred cells.
    pub fn optimum_policy(&self) -> Vec<Option<usize>> {
        let to_goal: Vec<Option<f32>> = (0..self.len())
            .map(|s| {
                if self.is_goal(s) {
                    Some(0.0)
                } else {
                    self.optimum(s)
                }
            })
            .collect();
        (0..self.len())
            .map(|s| {
                (0..ACTIONS)
                    .filter_map(|a| {
                        let (n, t) = self.step(s, a)?;
                        Some((a, t + to_goal[n]?))
                    })
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .map(|(a, _)| a)
            })
            .collect()
    }

    /// Takes move `a` away from state `s` (a move this world's cell model allows but
    /// another low level cannot carry out).
    pub(crate) fn forbid(&mut self, s: usize, a: usize) {
        if let Some(m) = self.moves.get_mut(s).and_then(|m| m.get_mut(a)) {
            *m = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CorridorTimeModel, LowLevel, Oracle, World};

    fn maze(name: &str) -> Maze {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../mazes")
            .join(name);
        match Maze::load(&path) {
            Ok(m) => m,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn the_flat_clock_is_the_corridor_time_models() {
        // A robot without the invert action drives the same routes in both: the flat
        // optimum from each start equals the hierarchical oracle's (invert only where the
        // flat world allows it is never used by the oracle's routes on maze 1).
        for file in ["maze1.json", "maze2.json"] {
            let m = maze(file);
            let fw =
                FlatWorld::new(&m, GoalId(0), CorridorTimeConfig::default()).expect("flat world");
            let w = World::new(&m);
            let mut ll = CorridorTimeModel::new(&m, CorridorTimeConfig::default());
            let oracle = Oracle::judge(&w, &mut ll as &mut dyn LowLevel);
            for (&hs, &fs) in w.start_states().iter().zip(fw.starts()) {
                let o = oracle.time(&w, hs, GoalId(0)).expect("oracle route");
                let f = fw.optimum(fs).expect("flat route");
                // The flat robot may invert anywhere in a corridor, the hierarchical one
                // only at starts and goals: never slower, and on these mazes within a turn.
                assert!(f <= o + 1e-3, "{file}: flat {f} > oracle {o}");
                assert!(
                    f >= o - 2.0 * CorridorTimeConfig::default().uturn_s - 1e-3,
                    "{file}: flat {f} ≪ oracle {o}"
                );
            }
        }
    }

    #[test]
    fn flat_learner_learns_maze1_and_repeats_per_seed() {
        let m = maze("maze1.json");
        let fw = FlatWorld::new(&m, GoalId(0), CorridorTimeConfig::default()).expect("flat world");
        let run = |seed| {
            let mut l = FlatLearner::new(fw.clone(), TrainerConfig::default(), seed);
            let eps: Vec<FlatEpisode> = (0..3000)
                .map(|_| l.run_episode().expect("episode"))
                .collect();
            (l, eps)
        };
        let (mut l, eps) = run(3);
        assert_eq!(eps, run(3).1, "one seed, one run");
        for &s in fw.starts() {
            let g = l.greedy(s).expect("greedy");
            let o = fw.optimum(s).expect("route");
            assert!(
                g.reached && g.time_s <= o * 1.05,
                "start {s}: {g:?}, optimum {o}"
            );
        }
    }

    #[test]
    fn moves_respect_the_walls() {
        let m = maze("maze1.json");
        let fw = FlatWorld::new(&m, GoalId(0), CorridorTimeConfig::default()).expect("flat world");
        for s in 0..fw.len() {
            let (c, h) = fw.pose(s);
            assert_eq!(fw.state_of(c, h), Some(s));
            for a in 0..ACTIONS {
                if let Some((n, _)) = fw.step(s, a) {
                    let (nc, _) = fw.pose(n);
                    assert!(m.is_open(nc));
                    let junction = m.class(c) == CellClass::Junction;
                    assert!(a != INVERT || !junction && m.class(c) != CellClass::Corner);
                }
            }
        }
    }
}
