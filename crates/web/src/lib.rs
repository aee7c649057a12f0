//! web: the wasm-bindgen layer between the page and the core crates (ARCHITECTURE.md,
//! `crates/web`). It wraps `maze::Maze` and `sim::Sim` in a `World` the page can drive:
//! load a maze file, read its walls as flat `f32` segments, step the E-puck with two wheel
//! speeds, and read the pose and the six IR readings. No logic of its own lives here:
//! every number comes from the core, every core error becomes a JS exception carrying the
//! core's message, and nothing panics across the boundary.

use maze::Maze;
use sim::{Pose, Sim, SimConfig};

use wasm_bindgen::prelude::*;

/// Installs `console_error_panic_hook` once the module is instantiated, so that a bug
/// that still panics shows its message in the browser console instead of "unreachable".
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version, so that the page can show which build it runs.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// A maze and one simulated E-puck in it, seen from JavaScript.
///
/// Lengths are metres, angles radians, in the world frame of DESIGN §3 (x east, y north,
/// origin at the grid's south-west corner); the page flips y when it draws.
#[wasm_bindgen]
pub struct World {
    maze: Maze,
    sim: Sim,
    start: Pose,
    walls: Vec<f32>,
}

#[wasm_bindgen]
impl World {
    /// Parses and validates a maze file (`maze_json`, the text of `mazes/*.json`; `source`
    /// names it in errors) and puts an E-puck where `sim` puts a fresh robot (the first
    /// start), seeded with `seed` (a JS `BigInt`). Throws the maze crate's message (file,
    /// rule, cell) when the maze is refused.
    #[wasm_bindgen(constructor)]
    pub fn new(source: &str, maze_json: &str, seed: u64) -> Result<World, JsError> {
        let maze = Maze::from_json(source, maze_json.as_bytes()).map_err(|e| JsError::new(&e.to_string()))?;
        let sim = Sim::new(&maze, SimConfig::default(), seed);
        let start = sim.pose();
        let walls = maze
            .wall_segments()
            .iter()
            .flat_map(|s| [s.a.0, s.a.1, s.b.0, s.b.1])
            .collect();
        Ok(World { maze, sim, start, walls })
    }

    /// Grid width in cells.
    pub fn cols(&self) -> i32 {
        self.maze.cols()
    }

    /// Grid height in cells.
    pub fn rows(&self) -> i32 {
        self.maze.rows()
    }

    /// Edge length of one cell in metres.
    pub fn cell_size(&self) -> f32 {
        self.maze.cell_size
    }

    /// Whether the cell `(col, row)` is solid for the robot (walls, blocked cells and
    /// everything outside the grid).
    pub fn is_solid(&self, col: i32, row: i32) -> bool {
        self.maze.is_solid(maze::Cell { col, row })
    }

    /// The walls as flat segments `[ax, ay, bx, by, …]` in metres.
    pub fn walls(&self) -> Vec<f32> {
        self.walls.clone()
    }

    /// The E-puck body radius in metres.
    pub fn body_radius(&self) -> f32 {
        self.sim.config().robot.body_radius
    }

    /// The six sensor directions relative to the heading, radians, in sensor index order
    /// (front, front-left, left, back, right, front-right).
    pub fn sensor_angles(&self) -> Vec<f32> {
        sim::SENSOR_ANGLES.to_vec()
    }

    /// One control step with wheel speeds `left`, `right` in rad/s; returns whether the
    /// robot hit a wall during it.
    pub fn step(&mut self, left: f32, right: f32) -> bool {
        self.sim.step(left, right).collided
    }

    /// Puts the robot back where the world started it.
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.sim.set_pose(self.start).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The supervisor's true pose `[x, y, θ]` (metres, radians).
    pub fn pose(&self) -> Vec<f32> {
        let p = self.sim.pose();
        vec![p.x, p.y, p.theta]
    }

    /// The six IR distances in metres, sensor index order, clipped to the sensor range.
    pub fn readings(&self) -> Vec<f32> {
        self.sim.readings().to_vec()
    }

    /// Simulated seconds since the world was made.
    pub fn time_s(&self) -> f64 {
        self.sim.time_s()
    }

    /// Collisions counted so far (saturating at 2³² − 1).
    pub fn collisions(&self) -> u32 {
        u32::try_from(self.sim.collisions()).unwrap_or(u32::MAX)
    }
}
