//! [`SimFlat`]: the flat learner's low level on the simulated E-puck (beyond the thesis,
//! like [`crate::flat`]). One flat action, from a `(cell, heading)` state, runs the same
//! learned skills as the hierarchy's low level ([`skills::Driver`]: the forward table
//! in corridors, corners taken by the IR switch, the turnaround in dead ends, the door
//! skills at junctions, the Eq. 4.4 invert) until the robot's supervisor pose enters
//! another cell; it returns that cell, with the direction it was entered by, and the
//! simulated seconds. Recognising cells from the supervisor pose is an emulation, as the
//! door recognition of §4.1 is in the thesis.
//!
//! What is the thesis's: the skills, the switch between them, the invert action, the
//! emulated recognition. What is ours:
//!
//! * One [`skills::Driver`] runs for a whole episode, so a corner or a door skill that
//!   spans several cells goes on across flat actions (a driver restarted at every cell
//!   would drop back to the forward table mid-corner).
//! * A door skill starts in the junction's approach cell, where it was trained (and
//!   where [`crate::SimLowLevel`] puts a robot at a door); the driver cannot start one
//!   later. So when the robot, taking an action that leads into a junction, stands in
//!   that junction's approach cell facing it, the learner's decision for the junction
//!   state is taken then, one cell early ([`FlatRun::step`]'s `plan`), the door skill of
//!   that exit begins, and on arrival in the junction the learner takes that decision
//!   ([`FlatRun::forced`]). The time splits where the robot enters the junction cell.
//! * Invert: in a straight corridor cell it is Eq. 4.4's atomic turn; in a dead end the
//!   driver's turnaround does it, the action ending once the robot faces the way out
//!   (nearest compass heading). Inverting again while facing out of a dead end is not
//!   offered (the robot could only drive out).
//! * An action that enters no other cell within [`STEP_CAP_S`] (a stall, or lost) ends
//!   the episode with no update, as a lost leg ends the hierarchical learner's; one that
//!   enters another cell than the flat world's (a door skill that took another exit) is
//!   counted and the learner goes on from where the robot is. Touching a wall is counted,
//!   not a failure (the hierarchical trainer's legs go on after a contact too).
//! * A cell is entered once the robot's centre is [`ENTRY_MARGIN_M`] inside it, and an
//!   action starts from the cell of its state even if the centre has wavered back over
//!   the edge since.
//! * Episodes start at the start cell's centre facing the start heading, as
//!   [`crate::LowLevel::reset`] puts the hierarchical learner's robot.

use maze::{Cell, CellClass, DoorId, Exit, GoalId, Heading, Maze};
use sim::{EpuckConfig, Sim};
use skills::{Driver, DriverConfig, Skills, driver::compass};

use crate::HierError;
use crate::flat::{FORWARD, FlatDynamics, FlatRun, FlatStep, FlatWorld, INVERT, LEFT, RIGHT};
use crate::topo::CorridorTimeConfig;

/// The most simulated seconds one flat action may take: a cell at the robot's slowest
/// seen pace (about 2 cm/s over 30 cm, 15 s) plus a dead end's turnaround, with room to
/// spare. An action longer than this has stalled.
pub const STEP_CAP_S: f32 = 60.0;

/// How far inside a cell the robot's centre must be to have entered it, m: the 1 cm at
/// which [`crate::SimLowLevel`] puts a robot at a door, inside the entry edge.
pub const ENTRY_MARGIN_M: f32 = 0.01;

/// The simulated E-puck as a flat low level (see the module docs).
#[derive(Clone)]
pub struct SimFlat {
    maze: Maze,
    skills: Skills,
    sim: Sim,
    cfg: DriverConfig,
    graph: FlatWorld,
}

impl SimFlat {
    /// The flat low level of `maze` towards goal `goal` with `skills`, the simulator's
    /// noise and slip seeded with `seed`. The state graph is [`FlatWorld`]'s (its cell
    /// clock unused) less what the robot cannot do. Errors: no such goal, no start off
    /// the goal, a simulator configuration out of range.
    pub fn new(
        maze: &Maze,
        goal: GoalId,
        skills: Skills,
        sim_cfg: EpuckConfig,
        driver_cfg: DriverConfig,
        seed: u64,
    ) -> Result<SimFlat, HierError> {
        let topo_maze = maze
            .with_blocked(Vec::new())
            .unwrap_or_else(|_| maze.clone());
        let mut graph = FlatWorld::new(&topo_maze, goal, CorridorTimeConfig::default())?;
        for s in 0..graph.len() {
            let (c, h) = graph.pose(s);
            // Facing out of a dead end, only driving out is left.
            if topo_maze.class(c) == CellClass::DeadEnd && topo_maze.is_open(c.step(h)) {
                graph.forbid(s, INVERT);
            }
        }
        let sim = Sim::new(maze, sim_cfg, seed)?;
        Ok(SimFlat {
            maze: topo_maze,
            skills,
            sim,
            cfg: driver_cfg,
            graph,
        })
    }

    /// The simulator (read-only).
    pub fn sim(&self) -> &Sim {
        &self.sim
    }
}

/// One episode on the simulator: one driver for all its actions.
pub struct SimRun<'r> {
    driver: Driver<'r>,
    sim: &'r mut Sim,
    maze: &'r Maze,
    graph: &'r FlatWorld,
    /// The junction state whose decision the door skill under way carries out, and it.
    planned: Option<(usize, usize)>,
    /// The door whose skill was started in the current cell (not started again there).
    begun: Option<DoorId>,
}

fn exit_of(a: usize) -> Option<Exit> {
    match a {
        FORWARD => Some(Exit::Forward),
        LEFT => Some(Exit::Left),
        RIGHT => Some(Exit::Right),
        _ => None,
    }
}

/// The heading from `from` to its neighbour `to`, if they are neighbours.
fn crossing(from: Cell, to: Cell) -> Option<Heading> {
    Heading::ALL.into_iter().find(|&h| from.step(h) == to)
}

impl SimRun<'_> {
    fn cell(&self) -> Option<Cell> {
        let p = self.sim.pose();
        self.maze.cell_at(p.x, p.y)
    }

    /// Whether the robot's centre is at least [`ENTRY_MARGIN_M`] inside `cell`: a cell is
    /// entered only then, so that a centre that wavers on an edge (an invert just inside
    /// it, a wobble) does not enter and leave it at every step.
    fn deep_in(&self, cell: Cell) -> bool {
        let p = self.sim.pose();
        let m = ENTRY_MARGIN_M;
        [(m, 0.0), (-m, 0.0), (0.0, m), (0.0, -m)]
            .iter()
            .all(|&(dx, dy)| self.maze.cell_at(p.x + dx, p.y + dy) == Some(cell))
    }

    /// At a junction's approach cell, facing it, while the action leads into it: the
    /// junction's decision now, and its door skill begins.
    fn door_ahead(
        &mut self,
        expected: Option<usize>,
        plan: &mut dyn FnMut(usize) -> Option<usize>,
    ) {
        let Some(d) = self.driver.door_here(self.sim.pose()) else {
            return;
        };
        if self.begun == Some(d) {
            return;
        }
        let Some(door) = self.maze.topology().door_at(d).copied() else {
            return;
        };
        let Some(j) = self.graph.state_of(door.junction, door.heading) else {
            return;
        };
        if expected != Some(j) {
            return;
        }
        self.begun = Some(d);
        if let Some(aj) = plan(j)
            && let Some(exit) = exit_of(aj)
        {
            self.driver.begin(self.sim, exit);
            self.planned = Some((j, aj));
        }
    }
}

impl FlatRun for SimRun<'_> {
    fn forced(&mut self, s: usize) -> Option<usize> {
        match self.planned.take() {
            Some((j, a)) if j == s => Some(a),
            _ => None,
        }
    }

    fn step(
        &mut self,
        s: usize,
        a: usize,
        plan: &mut dyn FnMut(usize) -> Option<usize>,
    ) -> FlatStep {
        let (cell, h) = self.graph.pose(s);
        let expected = self.graph.step(s, a).map(|(n, _)| n);
        let (t0, c0) = (self.sim.time_s(), self.sim.collisions());
        let done = |run: &Self, to: Option<usize>| FlatStep {
            to,
            time_s: (run.sim.time_s() - t0) as f32,
            wrong: to.is_some() && to != expected,
            collided: run.sim.collisions() > c0,
        };
        if a == INVERT && self.maze.class(cell) == CellClass::Corridor {
            self.begun = None;
            return match self.driver.invert_direction(self.sim) {
                Ok(_) => {
                    let to = self.graph.state_of(cell, h.opposite());
                    done(self, to)
                }
                Err(_) => done(self, None),
            };
        }
        let at = cell;
        while ((self.sim.time_s() - t0) as f32) < STEP_CAP_S {
            if a != INVERT {
                self.door_ahead(expected, plan);
            }
            self.driver.tick(self.sim);
            let Some(now) = self.cell() else {
                return done(self, None);
            };
            if now != at && self.deep_in(now) {
                self.begun = None;
                let dir = crossing(at, now).unwrap_or_else(|| compass(self.sim.pose().theta));
                let to = self.graph.state_of(now, dir);
                return done(self, to);
            }
            if a == INVERT && compass(self.sim.pose().theta) == h.opposite() {
                let to = self.graph.state_of(now, h.opposite());
                return done(self, to);
            }
        }
        done(self, None)
    }
}

impl FlatDynamics for SimFlat {
    type Run<'r> = SimRun<'r>;

    fn graph(&self) -> &FlatWorld {
        &self.graph
    }

    fn begin(&mut self, start: usize) -> Result<SimRun<'_>, HierError> {
        if start >= self.graph.len() {
            return Err(HierError::LowLevel(format!("no flat state {start}")));
        }
        let (cell, heading) = self.graph.pose(start);
        let (x, y) = self.maze.cell_center(cell);
        crate::sim_ll::set_pose(&mut self.sim, cell, heading, x, y)?;
        let SimFlat {
            maze,
            skills,
            sim,
            cfg,
            graph,
        } = self;
        Ok(SimRun {
            driver: Driver::with_config(skills, maze, *cfg),
            sim,
            maze,
            graph,
            planned: None,
            begun: None,
        })
    }

    fn name(&self) -> &'static str {
        "sim"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flat::{FlatEpisode, FlatLearner};
    use crate::train::TrainerConfig;
    use crate::{LowLevel, Oracle, SimLowLevel, World};

    fn root() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    fn maze1() -> Maze {
        match Maze::load(&root().join("mazes/maze1.json")) {
            Ok(m) => m,
            Err(e) => panic!("{e}"),
        }
    }

    fn skills() -> Skills {
        Skills::load(&root().join("web/tables")).expect("shipped tables")
    }

    fn sim_flat(m: &Maze, seed: u64) -> SimFlat {
        SimFlat::new(
            m,
            GoalId(0),
            skills(),
            EpuckConfig::default(),
            DriverConfig::default(),
            seed,
        )
        .expect("sim flat")
    }

    #[test]
    fn the_flat_learner_on_the_simulator_learns_maze1() {
        let m = maze1();
        let mut l = FlatLearner::new(sim_flat(&m, 1), TrainerConfig::default(), 1);
        let mut reached = 0;
        for _ in 0..400 {
            reached += usize::from(l.run_episode().expect("episode").reached);
        }
        assert!(reached > 200, "{reached} of 400 episodes reached the goal");
        // The hierarchical oracle's time on the same simulator, for scale.
        let w = World::new(&m);
        let mut ll = SimLowLevel::new(
            &m,
            skills(),
            EpuckConfig::default(),
            DriverConfig::default(),
            9,
        )
        .expect("sim");
        let oracle = Oracle::judge(&w, &mut ll as &mut dyn LowLevel);
        let starts = l.world().starts().to_vec();
        for s in starts {
            let (c, h) = l.world().pose(s);
            let hs = *w
                .start_states()
                .iter()
                .find(|&&x| w.state(x).cell == c && w.state(x).heading == h)
                .expect("the same start");
            let o = oracle.time(&w, hs, GoalId(0)).expect("oracle route");
            let g = l.greedy(s).expect("greedy");
            assert!(
                g.reached && g.time_s <= 1.2 * o,
                "start {c} {h:?}: {g:?}, oracle {o} s"
            );
        }
    }

    #[test]
    fn one_seed_gives_one_run_on_the_simulator() {
        let m = maze1();
        let run = |seed| {
            let mut l = FlatLearner::new(sim_flat(&m, seed), TrainerConfig::default(), seed);
            (0..20)
                .map(|_| l.run_episode().expect("episode"))
                .collect::<Vec<FlatEpisode>>()
        };
        let a = run(4);
        assert_eq!(a, run(4), "one seed, one run");
        assert_ne!(a, run(5), "another seed, another run");
    }

    #[test]
    fn bad_mazes_and_goals_are_errors() {
        let m = maze1();
        let new = |m: &Maze, g| {
            SimFlat::new(
                m,
                g,
                skills(),
                EpuckConfig::default(),
                DriverConfig::default(),
                1,
            )
        };
        assert!(matches!(
            new(&m, GoalId(m.goals.len())),
            Err(HierError::NoGoal { .. })
        ));
        let mut none = m.clone();
        none.starts.clear();
        assert!(matches!(
            new(&none, GoalId(0)),
            Err(HierError::NoStarts { .. })
        ));
        let mut sf = new(&m, GoalId(0)).expect("sim flat");
        let n = sf.graph().len();
        assert!(sf.begin(n).is_err());
    }

    #[test]
    fn the_sim_graph_has_no_second_invert_facing_out_of_a_dead_end() {
        let mut dead_ends = 0;
        for file in ["maze1.json", "maze2.json", "city.json"] {
            let m = Maze::load(&root().join("mazes").join(file)).expect("maze");
            let sf = sim_flat(&m, 1);
            let topo = FlatWorld::new(&m, GoalId(0), CorridorTimeConfig::default()).expect("world");
            for s in 0..topo.len() {
                let (c, h) = topo.pose(s);
                let out = m.class(c) == CellClass::DeadEnd && m.is_open(c.step(h));
                dead_ends += usize::from(out);
                for a in 0..crate::flat::ACTIONS {
                    let expect = if out && a == INVERT {
                        None
                    } else {
                        topo.step(s, a)
                    };
                    assert_eq!(sf.graph().step(s, a), expect, "{file} {c} {h:?} action {a}");
                }
            }
        }
        assert!(dead_ends > 0, "the mazes have dead ends");
    }
}
