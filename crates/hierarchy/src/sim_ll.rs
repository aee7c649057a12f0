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

use maze::{Cell, Exit, Heading, Maze};
use sim::{Pose, Sim, SimConfig};
use skills::{Driver, DriverConfig, Skills};

use crate::HierError;
use crate::lowlevel::{Arrival, Landmark, LowLevel};

/// The simulator + skills low level (see the module docs).
pub struct SimLowLevel {
    maze: Maze,
    skills: Skills,
    sim: Sim,
    cfg: DriverConfig,
    at_door: Option<usize>,
    collisions: u64,
    trail: Option<Vec<(f32, f32)>>,
    trail_every: u32,
}

impl SimLowLevel {
    /// A simulator of `maze` (its own blocked cells in place) with `skills`, random draws
    /// seeded with `seed`.
    pub fn new(
        maze: &Maze,
        skills: Skills,
        sim_cfg: SimConfig,
        driver_cfg: DriverConfig,
        seed: u64,
    ) -> SimLowLevel {
        let sim = Sim::new(maze, sim_cfg, seed);
        let topo_maze = maze
            .with_blocked(Vec::new())
            .unwrap_or_else(|_| maze.clone());
        SimLowLevel {
            maze: topo_maze,
            skills,
            sim,
            cfg: driver_cfg,
            at_door: None,
            collisions: 0,
            trail: None,
            trail_every: 4,
        }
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
        self.sim
            .set_pose(Pose::new(x, y, heading.angle()))
            .map_err(|e| HierError::Pose {
                cell,
                heading,
                why: e.to_string(),
            })?;
        if let Some(t) = self.trail.as_mut() {
            t.push((f32::NAN, f32::NAN));
            t.push((x, y));
        }
        Ok(())
    }
}

impl LowLevel for SimLowLevel {
    fn reset(&mut self, cell: Cell, heading: Heading) -> Result<(), HierError> {
        // A goal is where a leg ends: the robot stands at its entry edge, as on arrival.
        let at_goal = self.maze.topology().goal_at(cell).is_some();
        self.place(cell, heading, at_goal)?;
        self.at_door = None;
        Ok(())
    }

    fn reset_at_door(&mut self, door: usize) -> Result<(), HierError> {
        let d = *self
            .maze
            .topology()
            .doors()
            .get(door)
            .ok_or_else(|| HierError::LowLevel(format!("no door {door}")))?;
        self.place(d.approach, d.heading, true)?;
        self.at_door = Some(door);
        Ok(())
    }

    fn take(&mut self, exit: Exit, cap_s: f32) -> Arrival {
        let mut driver = Driver::with_config(&self.skills, &self.maze, self.cfg);
        if self.at_door.is_none()
            && let Some(d) = driver.door_here(self.sim.pose())
        {
            self.at_door = Some(d);
            return Arrival {
                landmark: Some(Landmark::Door(d)),
                time_s: 0.0,
            };
        }
        driver.begin(&self.sim, exit);
        let (t0, c0) = (self.sim.time_s(), self.sim.collisions());
        let mut landmark = None;
        let mut k = 0u32;
        while ((self.sim.time_s() - t0) as f32) < cap_s {
            let seen = driver.tick(&mut self.sim);
            k += 1;
            if let Some(t) = self.trail.as_mut()
                && (k.is_multiple_of(self.trail_every) || seen.is_some())
            {
                let p = self.sim.pose();
                t.push((p.x, p.y));
            }
            if let Some(l) = seen {
                landmark = Some(match l {
                    skills::Landmark::Door(d) => Landmark::Door(d),
                    skills::Landmark::Goal(g, h) => Landmark::Goal(g, h),
                });
                break;
            }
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

    fn invert(&mut self) -> Result<f32, HierError> {
        let mut driver = Driver::with_config(&self.skills, &self.maze, self.cfg);
        let t = driver
            .invert_direction(&mut self.sim)
            .map_err(|e| HierError::LowLevel(e.to_string()))?;
        self.at_door = None;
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

    fn record_trail(&mut self, on: bool) {
        self.trail = on.then(Vec::new);
    }

    fn take_trail(&mut self) -> Option<Vec<(f32, f32)>> {
        self.trail.as_mut().map(std::mem::take)
    }
}
