//! [`SimLowLevel`]: the real low level — the simulated E-puck (`sim::Sim`) driven by the
//! learned skills (`skills::Driver`: corridor, corners and door actions by the three
//! tables, the invert-direction action of Eq. 4.4). Landmarks come from the driver's
//! emulated vision (supervisor pose + topology, §4.1) and are mapped onto the high
//! level's [`Landmark`]. Obstacles are physical only: the simulator gets a maze with the
//! blocked cells, the driver and the high level keep the maze without them.
//!
//! One convention is added here: a robot put (or arrived) in the approach cell of a
//! junction while not at a door recognises that door first, at no cost, so a start or a
//! goal next to a junction behaves as the topology says (forward leads to that door).

use maze::{Cell, DoorId, Exit, Heading, Maze};
use sim::{EpuckConfig, Pose, Sim};
use skills::{Driver, DriverConfig, Skills};

use crate::HierError;
use crate::lowlevel::{Arrival, BlockChange, Checkpoint, Landmark, LowLevel, TrailPoint};

/// Control steps between two recorded trail points (a landmark is always recorded): a
/// point every 0.256 s of simulated time draws the path smoothly at a quarter of the
/// memory.
const TRAIL_EVERY: u32 = 4;

/// The simulator + skills low level (see the module docs).
#[derive(Clone)]
pub struct SimLowLevel {
    maze: Maze,
    skills: Skills,
    sim: Sim,
    cfg: DriverConfig,
    at_door: Option<DoorId>,
    collisions: u64,
    trail: Recorder,
    /// The seed the simulator was built with ([`LowLevel::fork`] derives its streams).
    seed: u64,
}

/// The robot's recorded path, when recording.
#[derive(Clone)]
struct Recorder {
    points: Option<Vec<TrailPoint>>,
    /// The simulator's clock at which the trail's clock is 0.
    t0: f64,
}

impl Recorder {
    /// Seconds on the trail's clock at the simulator's time now.
    fn clock(&self, sim: &Sim) -> f32 {
        (sim.time_s() - self.t0) as f32
    }

    /// Records the robot's pose now.
    fn pose(&mut self, sim: &Sim) {
        let t_s = self.clock(sim);
        let p = sim.pose();
        if let Some(t) = self.points.as_mut() {
            t.push(TrailPoint {
                x: p.x,
                y: p.y,
                t_s,
            });
        }
    }

    /// Records the pose an action starts from when the trail holds none yet (a trail
    /// just taken), so that each taken trail begins where the robot stands.
    fn start(&mut self, sim: &Sim) {
        if self.points.as_ref().is_some_and(Vec::is_empty) {
            self.pose(sim);
        }
    }

    /// Records a supervisor jump to `(x, y)`.
    fn jump(&mut self, sim: &Sim, x: f32, y: f32) {
        let t_s = self.clock(sim);
        if let Some(t) = self.points.as_mut() {
            t.push(TrailPoint::jump(t_s));
            t.push(TrailPoint { x, y, t_s });
        }
    }
}

impl SimLowLevel {
    /// A simulator of `maze` (its own blocked cells in place) with `skills`, random draws
    /// seeded with `seed`. A simulator configuration out of range is refused
    /// ([`sim::EpuckConfig::check`]).
    pub fn new(
        maze: &Maze,
        skills: Skills,
        sim_cfg: EpuckConfig,
        driver_cfg: DriverConfig,
        seed: u64,
    ) -> Result<SimLowLevel, bounds::RangeError> {
        let sim = Sim::new(maze, sim_cfg, seed)?;
        let topo_maze = maze
            .with_blocked(Vec::new())
            .unwrap_or_else(|_| maze.clone());
        Ok(SimLowLevel {
            maze: topo_maze,
            skills,
            sim,
            cfg: driver_cfg,
            at_door: None,
            collisions: 0,
            trail: Recorder {
                points: None,
                t0: 0.0,
            },
            seed,
        })
    }

    /// The simulator (read-only).
    pub fn sim(&self) -> &Sim {
        &self.sim
    }

    /// Collisions counted since this low level was built.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Puts the robot in `cell` facing `heading`: at the centre, or with `at_entry` just
    /// inside the cell's entry edge — where the emulated vision recognises a door (its
    /// approach cell) or a goal, i.e. where the robot stands when the high level decides.
    fn place(&mut self, cell: Cell, heading: Heading, at_entry: bool) -> Result<(), HierError> {
        let (cx, cy) = self.maze.cell_center(cell);
        // A dead-end cell has no entry edge behind the robot (a door seen on the way
        // out of a one-cell stub): its centre then.
        let entry_open = self.maze.is_open(cell.step(heading.opposite()));
        let back = if at_entry && entry_open {
            self.maze.cell_size / 2.0 - 0.01
        } else {
            0.0
        };
        let (x, y) = (
            cx - back * libm::cosf(heading.angle()),
            cy - back * libm::sinf(heading.angle()),
        );
        set_pose(&mut self.sim, cell, heading, x, y)?;
        self.trail.jump(&self.sim, x, y);
        Ok(())
    }
}

/// What a [`Checkpoint`] of a [`SimLowLevel`] holds: everything an action changes.
struct SimState {
    sim: Sim,
    at_door: Option<DoorId>,
    collisions: u64,
    trail: Recorder,
}

/// Whether the body of the robot of `sim` reaches into any of `cells` of `maze`: a block
/// placed there now would close over it.
/// Puts the robot at `(x, y)` facing `heading` (a start of `cell`); a pose the simulator
/// refuses (inside a wall) is an error naming the cell and heading.
pub(crate) fn set_pose(
    sim: &mut Sim,
    cell: Cell,
    heading: Heading,
    x: f32,
    y: f32,
) -> Result<(), HierError> {
    sim.set_pose(Pose::new(x, y, heading.angle()))
        .map_err(|e| HierError::Pose {
            cell,
            heading,
            why: e.to_string(),
        })
}

fn touches(maze: &Maze, sim: &Sim, cells: &[Cell]) -> bool {
    let p = sim.pose();
    let s = maze.cell_size;
    let r = sim::Platform::body(sim.config()).body_radius;
    cells.iter().any(|&c| {
        let (cx, cy) = maze.cell_center(c);
        let dx = ((p.x - cx).abs() - s / 2.0).max(0.0);
        let dy = ((p.y - cy).abs() - s / 2.0).max(0.0);
        dx * dx + dy * dy < r * r
    })
}

/// Makes `cells` the physical obstacles of `sim` in `maze` (the maze without blocks),
/// between two control steps: no random draw, so a drive with a change draws the noise a
/// drive without it does.
fn place_blocks(maze: &Maze, sim: &mut Sim, cells: &[Cell]) {
    if let Ok(physical) = maze.with_blocked(cells.to_vec()) {
        sim.set_maze_between_steps(&physical);
    }
}

impl SimLowLevel {
    /// [`LowLevel::take`] with the obstacle changes of [`LowLevel::take_changing`].
    fn drive(&mut self, exit: Exit, cap_s: f32, changes: &[BlockChange]) -> Arrival {
        let mut driver = Driver::with_config(&self.skills, &self.maze, self.cfg);
        let mut pending = changes.iter().peekable();
        // A change due at the action's start (a door recognised at no cost ends it there).
        if self.at_door.is_none()
            && let Some(d) = driver.door_here(self.sim.pose())
        {
            if let Some(last) = changes.last() {
                place_blocks(&self.maze, &mut self.sim, &last.cells);
            }
            self.at_door = Some(d);
            return Arrival {
                landmark: Some(Landmark::Door(d)),
                time_s: 0.0,
            };
        }
        self.trail.start(&self.sim);
        driver.begin(&self.sim, exit);
        let (t0, c0) = (self.sim.time_s(), self.sim.collisions());
        let mut landmark = None;
        let mut k = 0u32;
        while ((self.sim.time_s() - t0) as f32) < cap_s {
            while let Some(c) = pending.peek() {
                if ((self.sim.time_s() - t0) as f32) < c.at_s
                    || touches(&self.maze, &self.sim, &c.cells)
                {
                    break;
                }
                place_blocks(&self.maze, &mut self.sim, &c.cells);
                pending.next();
            }
            let seen = driver.tick(&mut self.sim);
            k += 1;
            if k.is_multiple_of(TRAIL_EVERY) || seen.is_some() {
                self.trail.pose(&self.sim);
            }
            if let Some(l) = seen {
                landmark = Some(match l {
                    skills::Landmark::Door(d) => Landmark::Door(d),
                    skills::Landmark::Goal(g, h) => Landmark::Goal(g, h),
                });
                break;
            }
        }
        // Changes due after the arrival hold from then on.
        if let Some(c) = pending.last() {
            place_blocks(&self.maze, &mut self.sim, &c.cells);
        }
        self.collisions += self.sim.collisions() - c0;
        self.at_door = match landmark {
            Some(Landmark::Door(d)) => Some(d),
            _ => None,
        };
        Arrival {
            landmark,
            time_s: (self.sim.time_s() - t0) as f32,
        }
    }
}

/// SplitMix64's finaliser of `stream + 1`: well-spread seed offsets for streams 0, 1, 2, …
fn stream_offset(stream: u64) -> u64 {
    let mut z = stream.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl LowLevel for SimLowLevel {
    fn reset(&mut self, cell: Cell, heading: Heading) -> Result<(), HierError> {
        // A goal is where a leg ends: the robot stands at its entry edge, as on arrival.
        let at_goal = self.maze.topology().goal_at(cell).is_some();
        self.place(cell, heading, at_goal)?;
        self.at_door = None;
        Ok(())
    }

    fn reset_at_door(&mut self, door: DoorId) -> Result<(), HierError> {
        let d = *self
            .maze
            .topology()
            .doors()
            .get(door.0)
            .ok_or_else(|| HierError::LowLevel(format!("no door index {}", door.0)))?;
        self.place(d.approach, d.heading, true)?;
        self.at_door = Some(door);
        Ok(())
    }

    fn take(&mut self, exit: Exit, cap_s: f32) -> Arrival {
        self.drive(exit, cap_s, &[])
    }

    /// A change is checked before each control step; one that would close a block over
    /// the robot's body waits until the body is clear of the cells.
    fn take_changing(&mut self, exit: Exit, cap_s: f32, changes: &[BlockChange]) -> Arrival {
        self.drive(exit, cap_s, changes)
    }

    fn checkpoint(&self) -> Option<Checkpoint> {
        Some(Checkpoint::new(SimState {
            sim: self.sim.clone(),
            at_door: self.at_door,
            collisions: self.collisions,
            trail: self.trail.clone(),
        }))
    }

    fn restore(&mut self, checkpoint: &Checkpoint) -> bool {
        let Some(s) = checkpoint.get::<SimState>() else {
            return false;
        };
        self.sim = s.sim.clone();
        self.at_door = s.at_door;
        self.collisions = s.collisions;
        self.trail = s.trail.clone();
        true
    }

    fn invert(&mut self) -> Result<f32, HierError> {
        self.trail.start(&self.sim);
        let mut driver = Driver::with_config(&self.skills, &self.maze, self.cfg);
        let t = driver
            .invert_direction(&mut self.sim)
            .map_err(|e| HierError::LowLevel(e.to_string()))?;
        self.at_door = None;
        self.trail.pose(&self.sim);
        Ok(t)
    }

    fn set_blocked(&mut self, blocked: &[Cell]) {
        if let Ok(physical) = self.maze.with_blocked(blocked.to_vec()) {
            self.sim.set_maze(&physical);
        }
    }

    fn name(&self) -> &'static str {
        "sim"
    }

    /// Sensor noise and wheel slip make each drive differ: the mean of five.
    fn oracle_repeats(&self) -> usize {
        5
    }

    /// A clone (the physical maze with its obstacles, the skills, the pose) whose
    /// simulator draws from `seed ^ splitmix(stream)`; no trail is recorded.
    fn fork(&self, stream: u64) -> Option<Box<dyn LowLevel + Send>> {
        let mut copy = self.clone();
        copy.seed = self.seed ^ stream_offset(stream);
        copy.sim.reseed(copy.seed);
        copy.trail.points = None;
        Some(Box::new(copy))
    }

    fn record_trail(&mut self, on: bool) {
        self.trail.points = on.then(Vec::new);
        self.trail.t0 = self.sim.time_s();
    }

    fn take_trail(&mut self) -> Vec<TrailPoint> {
        self.trail.t0 = self.sim.time_s();
        self.trail
            .points
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }
}
