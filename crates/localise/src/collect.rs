//! Data collection (§B.1): the Khepera IV wanders at random through the arena, keeping
//! away from the walls with its front and side sensors, and every few control steps the
//! thirteen readings are logged with the supervisor's true pose.
//!
//! The controller is hand-written (it only gathers data): cruise forward with a slowly
//! drifting random curvature; when a front sensor sees a wall near, stop and turn in
//! place, away from the nearer side (a coin decides a tie), by a random angle; then cruise
//! again. The wall test uses the infrared sensors (which see a wall at any incidence)
//! and the front ultrasonic sensor.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{KheperaConfig, Platform, Pose};

use crate::arena::Arena;
use crate::data::Dataset;

/// The wander's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WanderConfig {
    /// Rows to log (§B.1.1: 59 000 in the thesis' final data set).
    pub rows: usize,
    /// Control steps (64 ms each) between two logged rows.
    pub log_every: u32,
    /// Cruise speed of the body, m/s.
    pub cruise_speed: f32,
    /// Largest cruise curvature, 1/m (the random drift stays within ±this).
    pub max_curvature: f32,
    /// Wheel speed of the in-place turn, rad/s.
    pub turn_speed: f32,
    /// A front infrared reading at or above this (counts) means "wall near": 200 ≈ 12 cm.
    pub ir_near: f32,
    /// A front ultrasonic reading at or below this (metres) means "wall near".
    pub us_near: f32,
    /// The simulator (noise, slip).
    pub sim: KheperaConfig,
}

impl WanderConfig {
    /// Checks every field's range: 1 ..= 10⁷ rows, 1 ..= 1000 steps between rows,
    /// speeds and curvature positive and finite, thresholds finite and positive. The
    /// error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        bounds::count("rows", self.rows as u64, 1, 10_000_000)?;
        bounds::count("log_every", self.log_every.into(), 1, 1000)?;
        bounds::above("cruise_speed", self.cruise_speed, 0.0, 10.0)?;
        bounds::within("max_curvature", self.max_curvature, 0.0, 1000.0)?;
        bounds::above("turn_speed", self.turn_speed, 0.0, 100.0)?;
        bounds::above("ir_near", self.ir_near, 0.0, 1e6)?;
        bounds::above("us_near", self.us_near, 0.0, 100.0)?;
        Ok(())
    }
}

impl Default for WanderConfig {
    /// 60 000 rows (≥ the thesis' 59 000), one every 5 control steps (0.32 s), cruising at
    /// 0.15 m/s.
    fn default() -> Self {
        WanderConfig {
            rows: 60_000,
            log_every: 5,
            cruise_speed: 0.15,
            max_curvature: 4.0,
            turn_speed: 6.0,
            ir_near: 200.0,
            us_near: 0.30,
            sim: KheperaConfig::default(),
        }
    }
}

/// What the wander did besides logging.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WanderStats {
    /// Control steps driven.
    pub steps: u64,
    /// Control steps stopped at a wall (the controller should avoid them all).
    pub collisions: u64,
    /// In-place turns taken.
    pub turns: u64,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
}

/// Drives the wander in `arena` with `seed` until `cfg.rows` rows are logged; `progress`
/// gets the row count now and then. Returns the data set and the wander's statistics.
pub fn collect(
    arena: &Arena,
    cfg: &WanderConfig,
    seed: u64,
    progress: &mut dyn FnMut(usize),
) -> crate::Result<(Dataset, WanderStats)> {
    cfg.check()?;
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = arena.sim(cfg.sim, seed ^ 0x6b68_6570_6572_6134)?;
    let start = Pose::new(
        arena.centre.0,
        arena.centre.1,
        rng.random_range(-core::f32::consts::PI..core::f32::consts::PI),
    );
    sim.set_pose(start)
        .map_err(|e| crate::Error::Arena(format!("{}: cannot place the robot: {e}", arena.name)))?;
    let robot = cfg.sim.robot;
    let r = robot.wheel_radius;
    let mut data = Dataset::with_capacity(cfg.rows);
    let mut stats = WanderStats::default();
    let mut curvature = 0.0f32;
    let mut turn_left = 0u32; // control steps of in-place turning still to do
    let mut turn_sign = 1.0f32;
    let mut step = 0u64;
    while data.len() < cfg.rows {
        let read = *sim.readings();
        if turn_left == 0 && wall_near(&read, cfg) {
            // Away from the nearer side: compare left (1, 2, 3) and right (7, 6, 5) IR.
            let left = read[1] + read[2] + read[3];
            let right = read[5] + read[6] + read[7];
            turn_sign = if (left - right).abs() < 1.0 {
                if rng.random_bool(0.5) { 1.0 } else { -1.0 }
            } else if left > right {
                -1.0
            } else {
                1.0
            };
            let angle = rng.random_range(0.35..1.0) * core::f32::consts::PI;
            let rate = 2.0 * r * cfg.turn_speed / robot.axle; // body turn rate, rad/s
            turn_left = ((angle / rate) / cfg.sim.control_dt()).ceil().max(1.0) as u32;
            stats.turns += 1;
        }
        let (left, right) = if turn_left > 0 {
            turn_left -= 1;
            (-turn_sign * cfg.turn_speed, turn_sign * cfg.turn_speed)
        } else {
            curvature += rng.random_range(-0.5..0.5);
            curvature = curvature.clamp(-cfg.max_curvature, cfg.max_curvature);
            // v ± ω·axle/2 at the body speed, ω = v·κ.
            let v = cfg.cruise_speed;
            let w = v * curvature;
            (
                (v - w * robot.axle / 2.0) / r,
                (v + w * robot.axle / 2.0) / r,
            )
        };
        if sim.step(left, right).collided {
            stats.collisions += 1;
        }
        step += 1;
        if step.is_multiple_of(cfg.log_every as u64) {
            data.push(*sim.readings(), sim.pose());
            if data.len().is_multiple_of(1000) {
                progress(data.len());
            }
        }
    }
    stats.steps = sim.steps();
    stats.sim_time_s = sim.time_s();
    progress(data.len());
    Ok((data, stats))
}

/// Is a wall near in front? Front, front-left and front-right infrared, or the front
/// ultrasonic sensor.
fn wall_near(read: &[f32; sim::KHEPERA_SENSOR_COUNT], cfg: &WanderConfig) -> bool {
    read[0] >= cfg.ir_near
        || read[1] >= cfg.ir_near
        || read[7] >= cfg.ir_near
        || read[8] <= cfg.us_near
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wander_covers_the_arena_without_hitting_a_wall() {
        let arena = Arena::thesis();
        let cfg = WanderConfig {
            rows: 3000,
            ..WanderConfig::default()
        };
        let (data, stats) = collect(&arena, &cfg, 1, &mut |_| {}).expect("collect");
        assert_eq!(data.len(), 3000);
        assert_eq!(stats.collisions, 0, "{stats:?}");
        assert!(stats.turns > 20, "{stats:?}");
        // All four quadrants of the arena are visited.
        let mut quadrants = [0usize; 4];
        for p in data.poses() {
            let q = (p.x > arena.centre.0) as usize + 2 * (p.y > arena.centre.1) as usize;
            quadrants[q] += 1;
        }
        assert!(quadrants.iter().all(|&n| n > 300), "{quadrants:?}");
        // Same seed, same data; another seed, other data.
        let (again, _) = collect(&arena, &cfg, 1, &mut |_| {}).expect("collect");
        assert_eq!(again, data);
        let (other, _) = collect(&arena, &cfg, 2, &mut |_| {}).expect("collect");
        assert_ne!(other, data);
    }
}
