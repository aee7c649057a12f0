//! The E-puck's constants, its pose, and the simulator configuration (thesis §3.1.1–3.1.2,
//! DESIGN §4).

use crate::sensor::SharpSensor;

/// A robot pose in the world frame: centre `(x, y)` in metres (x east, y north, origin
/// at the grid's south-west corner) and heading `theta` in radians, counter-clockwise
/// from east, kept in `(−π, π]` by the simulator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// East coordinate of the body centre, metres.
    pub x: f32,
    /// North coordinate of the body centre, metres.
    pub y: f32,
    /// Heading, radians counter-clockwise from east.
    pub theta: f32,
}

impl Pose {
    /// A pose from its parts.
    pub fn new(x: f32, y: f32, theta: f32) -> Pose {
        Pose { x, y, theta }
    }
}

/// Wraps an angle into `(−π, π]`.
pub fn wrap_angle(theta: f32) -> f32 {
    use core::f32::consts::{PI, TAU};
    if theta > -PI && theta <= PI {
        return theta;
    }
    let mut t = theta - TAU * libm::roundf(theta / TAU);
    if t <= -PI {
        t += TAU;
    } else if t > PI {
        t -= TAU;
    }
    t
}

/// The GCTronic E-puck's geometry and motor limit (§3.1.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EPuck {
    /// Body radius, metres (diameter 71 mm → 0.0355).
    pub body_radius: f32,
    /// Wheel radius, metres (0.0205, the Webots E-puck model).
    pub wheel_radius: f32,
    /// Distance between the wheels, metres (52 mm → 0.052).
    pub axle: f32,
    /// Wheel speed limit, rad/s (6.14).
    pub max_wheel_speed: f32,
}

impl Default for EPuck {
    /// Thesis §3.1.2: diameter 71 mm, wheel separation 52 mm, 6.14 rad/s.
    fn default() -> Self {
        EPuck { body_radius: 0.0355, wheel_radius: 0.0205, axle: 0.052, max_wheel_speed: 6.14 }
    }
}

impl EPuck {
    /// Forward speed (m/s) and turn rate (rad/s) of the wheel speeds `(left, right)` in
    /// rad/s: `v = r(ωR + ωL)/2`, `ω = r(ωR − ωL)/axle`.
    pub fn body_velocity(&self, left: f32, right: f32) -> (f32, f32) {
        let r = self.wheel_radius;
        (r * (right + left) * 0.5, r * (right - left) / self.axle)
    }
}

/// Everything the simulator needs to know besides the maze and the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The robot.
    pub robot: EPuck,
    /// The six Sharp sensors (all alike).
    pub sensor: SharpSensor,
    /// Physics sub-step, seconds (Webots `basicTimeStep` = 16 ms, §3.1.1). Collisions are
    /// checked at the end of each sub-step, so the travel per sub-step
    /// ([`SimConfig::max_substep_travel`], 2.0 mm by default) must stay well below the
    /// body radius.
    pub physics_dt: f32,
    /// Physics sub-steps per control step (4 → the controller's 64 ms `TIME_STEP`).
    pub substeps: u32,
    /// Sensor voltage noise, σ as a fraction of the voltage (0.005, Webots' Sharp
    /// lookup table; DESIGN §4). 0 switches it off.
    pub voltage_noise: f32,
    /// Wheel slip: each commanded wheel speed is multiplied by `1 + N(0, slip_sigma)`
    /// once per control step (0.02; DESIGN §4). 0 switches it off.
    pub slip_sigma: f32,
}

impl Default for SimConfig {
    /// Thesis robot and sensors, 16 ms physics under a 64 ms control step, noise and
    /// slip on.
    fn default() -> Self {
        SimConfig {
            robot: EPuck::default(),
            sensor: SharpSensor::default(),
            physics_dt: 0.016,
            substeps: 4,
            voltage_noise: 0.005,
            slip_sigma: 0.02,
        }
    }
}

impl SimConfig {
    /// The default configuration with sensor noise and wheel slip switched off.
    pub fn noiseless() -> Self {
        SimConfig { voltage_noise: 0.0, slip_sigma: 0.0, ..SimConfig::default() }
    }

    /// Duration of one control step, seconds (`substeps × physics_dt`).
    pub fn control_dt(&self) -> f32 {
        self.substeps as f32 * self.physics_dt
    }

    /// The farthest the body centre can move in one physics sub-step, metres.
    pub fn max_substep_travel(&self) -> f32 {
        self.robot.max_wheel_speed.abs() * self.robot.wheel_radius.abs() * self.physics_dt.abs()
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;
    use super::*;
    use core::f32::consts::PI;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        let check = |t: f32, want: f32| {
            let w = wrap_angle(t);
            assert!((w - want).abs() < 1e-5, "wrap({t}) = {w}, want {want}");
            assert!(w > -PI && w <= PI);
        };
        check(0.0, 0.0);
        check(PI, PI);
        check(-PI, PI);
        check(3.0 * PI / 2.0, -PI / 2.0);
        check(-3.0 * PI / 2.0, PI / 2.0);
        check(10.0 * PI + 0.5, 0.5);
        check(-7.0, -7.0 + 2.0 * PI);
    }

    #[test]
    fn control_step_is_64_ms() {
        assert!((SimConfig::default().control_dt() - 0.064).abs() < 1e-7);
        let n = SimConfig::noiseless();
        assert_eq!((n.voltage_noise, n.slip_sigma), (0.0, 0.0));
    }
}
