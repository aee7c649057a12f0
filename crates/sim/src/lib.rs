//! The simulated E-puck (§3.1.2, Appendix A; `docs/design.md`): exact differential-drive kinematics, six Sharp
//! GP2Y0A41SK0F rays cast analytically against the walls near the robot only, the
//! voltage model (Eq. A.6 inverted, Gaussian noise of 0.5 % of the voltage, converted
//! back with Eq. A.6), wheel slip, collision stop and count, 16 ms physics sub-steps
//! under a 64 ms control step, and the supervisor's pose get/set. Beside it, through the
//! same machinery ([`Platform`]), the Khepera IV of Appendix B ([`KheperaConfig`]): a
//! 140.8 mm body, eight infrared and five ultrasonic sensors as Webots lookup tables.
//!
//! Build a [`Sim`] from a validated [`maze::Maze`], drive it with [`Sim::step`] and read
//! [`Sim::readings`]. One seed gives one run, natively and in wasm alike (PCG32, `libm`
//! trigonometry, otherwise IEEE arithmetic only; parry2d supplies the vector and segment types). Invariants: no allocation per step;
//! the body disk never overlaps a wall. Nothing here knows learning.

mod noise;
mod robot;
mod sensor;
mod sim;
mod walls;

pub use noise::Gaussian;
pub use robot::{
    DiffDrive, EpuckConfig, KHEPERA_IR_COUNT, KHEPERA_SENSOR_ANGLES, KHEPERA_SENSOR_COUNT,
    KheperaConfig, Mount, Platform, Pose, wrap_angle,
};
pub use sensor::{
    KHEPERA_IR_TABLE, KHEPERA_US_TABLE, LookupSensor, RangeSensor, SENSOR_ANGLES, SENSOR_COUNT,
    SharpSensor, eq_a6_cm, inverse_eq_a6_cm, measure,
};
pub use sim::{Sim, SimError, StepOutcome};

use parry2d::math::Vector;
use walls::Walls;

/// The simulator's view of a maze: its physical walls (blocked cells included), bucketed
/// per cell for the reaches `config` needs.
fn walls_of<C: Platform>(maze: &maze::Maze, config: &C) -> Walls {
    let (cols, rows) = (maze.cols(), maze.rows());
    let solid = (0..rows)
        .flat_map(|row| (0..cols).map(move |col| maze::Cell::new(col, row)))
        .map(|c| maze.is_solid(c))
        .collect();
    let segments: Vec<(Vector, Vector)> = maze
        .wall_segments()
        .iter()
        .map(|s| (Vector::new(s.a.0, s.a.1), Vector::new(s.b.0, s.b.1)))
        .collect();
    let (ray, body) = Sim::reaches(config);
    Walls::new(cols, rows, maze.cell_size, solid, &segments, ray, body)
}

/// Where a fresh simulator puts the robot: the maze's first start, else the centre of
/// its first open cell heading east.
fn initial_pose(maze: &maze::Maze) -> Pose {
    if let Some(s) = maze.starts.first() {
        let (x, y) = maze.cell_center(s.cell);
        return Pose::new(x, y, s.heading.angle());
    }
    let cell = maze
        .cells()
        .find(|&c| !maze.is_solid(c))
        .unwrap_or(maze::Cell::new(0, 0));
    let (x, y) = maze.cell_center(cell);
    Pose::new(x, y, 0.0)
}

impl<C: Platform> Sim<C> {
    /// A simulator of `maze` with the robot at the maze's first start (or its first open
    /// cell, heading east), random draws from `Pcg32::seed_from_u64(seed)`. The
    /// configuration is checked first ([`Platform::check`]): a field out of range is
    /// refused, naming it, instead of a simulator that would misbehave.
    pub fn new(maze: &maze::Maze, config: C, seed: u64) -> Result<Sim<C>, bounds::RangeError> {
        config.check()?;
        Ok(Sim::from_walls(
            walls_of(maze, &config),
            config,
            seed,
            initial_pose(maze),
        ))
    }

    /// A simulator in an empty square room of `side` metres (Appendix B's arena: no maze
    /// file can hold it, corridors being one cell wide): walls on the four sides of
    /// `[0, side]²`, the robot at the centre heading east. The configuration is checked
    /// first, as by [`Sim::new`].
    pub fn room(side: f32, config: C, seed: u64) -> Result<Sim<C>, bounds::RangeError> {
        config.check()?;
        let side = if side.is_finite() && side > 0.0 {
            side
        } else {
            1.0
        };
        let v = Vector::new;
        let (o, a, b, c) = (v(0.0, 0.0), v(side, 0.0), v(side, side), v(0.0, side));
        let segments = [(o, a), (a, b), (b, c), (c, o)];
        let (ray, body) = Sim::reaches(&config);
        let walls = Walls::new(1, 1, side, vec![false], &segments, ray, body);
        Ok(Sim::from_walls(
            walls,
            config,
            seed,
            Pose::new(side / 2.0, side / 2.0, 0.0),
        ))
    }

    /// Rebuilds the walls from `maze` (e.g. blocked cells changed), keeping the pose,
    /// counters and random state, and senses again. If the body now overlaps a wall the
    /// pose is kept anyway; the next `set_pose` should move it.
    pub fn set_maze(&mut self, maze: &maze::Maze) {
        let walls = walls_of(maze, self.config());
        self.set_walls(walls);
    }

    /// [`Sim::set_maze`] without sensing: the readings stay those of the last control
    /// step until the next one, and no random draw is made, so a run whose walls change
    /// between two steps draws the same noise as one whose walls do not (an obstacle
    /// placed while the robot drives changes what it senses from the next step on).
    pub fn set_maze_between_steps(&mut self, maze: &maze::Maze) {
        let walls = walls_of(maze, self.config());
        self.replace_walls(walls);
    }
}

#[cfg(test)]
mod tests;
