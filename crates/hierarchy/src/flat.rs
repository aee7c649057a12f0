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

/// What one flat episode did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatEpisode {
    /// Decisions taken.
    pub decisions: usize,
    /// Simulated seconds.
    pub time_s: f32,
    /// Whether the goal was reached.
    pub reached: bool,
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

/// The flat Q-learner (see the module docs).
#[derive(Clone, Debug)]
pub struct FlatLearner {
    world: FlatWorld,
    cfg: TrainerConfig,
    q: Vec<[f32; ACTIONS]>,
    rng: Pcg32,
    /// The decision cap of one episode (besides [`TrainerConfig::episode_cap_s`]).
    pub max_decisions: usize,
}

impl FlatLearner {
    /// A learner over `world` with `cfg`'s α, γ, ε, initial Q and Eq. 4.1 reward; its
    /// generator seeded with `seed`. An episode is capped at `cfg.episode_cap_s` and at
    /// ten decisions per state (enough to cross any maze several times).
    pub fn new(world: FlatWorld, cfg: TrainerConfig, seed: u64) -> FlatLearner {
        let n = world.len();
        FlatLearner {
            q: vec![[cfg.q_init; ACTIONS]; n],
            rng: Pcg32::seed_from_u64(seed),
            max_decisions: 10 * n,
            world,
            cfg,
        }
    }

    /// The state space.
    pub fn world(&self) -> &FlatWorld {
        &self.world
    }

    fn best(&self, s: usize) -> Option<(usize, f32)> {
        let mut best: Option<(usize, f32)> = None;
        for a in 0..ACTIONS {
            if self.world.step(s, a).is_some() && best.is_none_or(|(_, v)| self.q[s][a] > v) {
                best = Some((a, self.q[s][a]));
            }
        }
        best
    }

    fn choose(&mut self, s: usize) -> Option<usize> {
        if self.rng.random::<f32>() < self.cfg.epsilon {
            let allowed = (0..ACTIONS)
                .filter(|&a| self.world.step(s, a).is_some())
                .count() as u32;
            if allowed == 0 {
                return None;
            }
            // Drawn as u32: one seed, one run on 32- and 64-bit targets.
            let k = self.rng.random_range(0..allowed) as usize;
            (0..ACTIONS)
                .filter(|&a| self.world.step(s, a).is_some())
                .nth(k)
        } else {
            self.best(s).map(|(a, _)| a)
        }
    }

    /// One episode from a start drawn uniformly from the world's starts.
    pub fn run_episode(&mut self) -> FlatEpisode {
        let starts = self.world.starts.len() as u32;
        let mut s = self.world.starts[self.rng.random_range(0..starts) as usize];
        let mut ep = FlatEpisode {
            decisions: 0,
            time_s: 0.0,
            reached: false,
        };
        while ep.decisions < self.max_decisions && ep.time_s < self.cfg.episode_cap_s {
            let Some(a) = self.choose(s) else { break };
            let Some((n, dt)) = self.world.step(s, a) else {
                break;
            };
            ep.decisions += 1;
            ep.time_s += dt;
            let at_goal = self.world.is_goal(n);
            let r = self.cfg.reward(dt, at_goal);
            let target = if at_goal {
                r
            } else {
                r + self.cfg.gamma * self.best(n).map_or(0.0, |(_, v)| v)
            };
            let q = &mut self.q[s][a];
            *q += self.cfg.alpha * (target - *q);
            if at_goal {
                ep.reached = true;
                break;
            }
            s = n;
        }
        ep
    }

    /// The greedy policy from `start` (no learning, no exploration); a state seen twice
    /// is a loop (the policy is deterministic), reported as not reached.
    pub fn greedy(&self, start: usize) -> FlatGreedy {
        let mut seen = vec![false; self.world.len()];
        let mut run = FlatGreedy {
            reached: false,
            time_s: 0.0,
            decisions: 0,
        };
        let mut s = start;
        while !seen[s] {
            seen[s] = true;
            let Some((n, dt)) = self.best(s).and_then(|(a, _)| self.world.step(s, a)) else {
                return run;
            };
            run.decisions += 1;
            run.time_s += dt;
            if self.world.is_goal(n) {
                run.reached = true;
                return run;
            }
            s = n;
        }
        run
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
            let eps: Vec<FlatEpisode> = (0..3000).map(|_| l.run_episode()).collect();
            (l, eps)
        };
        let (l, eps) = run(3);
        assert_eq!(eps, run(3).1, "one seed, one run");
        for &s in fw.starts() {
            let g = l.greedy(s);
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
