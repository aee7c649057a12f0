//! The robots' constants, their pose, and the simulator configurations (thesis §3.1.1–3.1.2):
//! the E-puck's [`EpuckConfig`] and the Khepera IV's [`KheperaConfig`] (Appendix B),
//! both differential-drive disks ([`DiffDrive`]) that the one simulator drives through the
//! [`Platform`] trait.

use core::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, PI};

use crate::sensor::{
    KHEPERA_IR_TABLE, KHEPERA_US_TABLE, LookupSensor, RangeSensor, SENSOR_DIRS, SharpSensor,
};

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
#[inline]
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

/// A differential-drive disk robot's geometry and motor limit: the E-puck
/// ([`DiffDrive::EPUCK`], its `Default`) or the Khepera IV ([`DiffDrive::KHEPERA_IV`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffDrive {
    /// Body radius, metres (E-puck: diameter 71 mm → 0.0355).
    pub body_radius: f32,
    /// Wheel radius, metres (E-puck: 0.0205, the Webots E-puck model).
    pub wheel_radius: f32,
    /// Distance between the wheels, metres (E-puck: 52 mm → 0.052).
    pub axle: f32,
    /// Wheel speed limit, rad/s (E-puck: 6.14).
    pub max_wheel_speed: f32,
}

impl Default for DiffDrive {
    /// The E-puck ([`DiffDrive::EPUCK`]).
    fn default() -> Self {
        DiffDrive::EPUCK
    }
}

impl DiffDrive {
    /// The GCTronic E-puck, thesis §3.1.2: diameter 71 mm, wheel separation 52 mm,
    /// 6.14 rad/s.
    pub const EPUCK: DiffDrive = DiffDrive {
        body_radius: 0.0355,
        wheel_radius: 0.0205,
        axle: 0.052,
        max_wheel_speed: 6.14,
    };

    /// The K-Team Khepera IV: diameter 140.8 mm and wheel separation 105.4 mm (thesis
    /// §3.1.2); wheel radius 21 mm and wheel speed limit 47.61 rad/s (≈ 1.0 m/s) as in
    /// Webots' `Khepera4.proto`, the model the thesis' Appendix B ran.
    pub const KHEPERA_IV: DiffDrive = DiffDrive {
        body_radius: 0.0704,
        wheel_radius: 0.021,
        axle: 0.1054,
        max_wheel_speed: 47.61,
    };

    /// Forward speed (m/s) and turn rate (rad/s) of the wheel speeds `(left, right)` in
    /// rad/s: `v = r(ωR + ωL)/2`, `ω = r(ωR − ωL)/axle`.
    pub fn body_velocity(&self, left: f32, right: f32) -> (f32, f32) {
        let r = self.wheel_radius;
        (r * (right + left) * 0.5, r * (right - left) / self.axle)
    }
}

/// Everything the simulator needs to know besides the maze and the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpuckConfig {
    /// The robot.
    pub robot: DiffDrive,
    /// The six Sharp sensors (all alike).
    pub sensor: SharpSensor,
    /// Distance from the body centre to each Sharp sensor, metres: the sensors sit on a
    /// belt at the body's edge (§3.1.2, Fig. 3.1b), so the default is the body radius,
    /// 0.0355. Each ray starts at its mount and the sensor reads the distance beyond it.
    /// This is what makes a robot centred in a 30 cm corridor read 11.45 cm to each side,
    /// inside one Table 3.2 level with 1 cm to spare (§3.5: "up to 1 cm away result in
    /// exactly the same state").
    pub sensor_mount: f32,
    /// Physics sub-step, seconds (Webots `basicTimeStep` = 16 ms, §3.1.1). Collisions are
    /// checked at the end of each sub-step, so the travel per sub-step
    /// ([`Platform::max_substep_travel`], 2.0 mm by default) must stay well below the
    /// body radius.
    pub physics_dt: f32,
    /// Physics sub-steps per control step (4 → the controller's 64 ms `TIME_STEP`).
    pub substeps: u32,
    /// Sensor voltage noise, σ as a fraction of the voltage (0.005, Webots' Sharp
    /// lookup table). 0 switches it off.
    pub voltage_noise: f32,
    /// Wheel slip: each commanded wheel speed is multiplied by `1 + N(0, slip_sigma)`
    /// once per control step (0.02). 0 switches it off.
    pub slip_sigma: f32,
}

impl Default for EpuckConfig {
    /// Thesis robot and sensors, 16 ms physics under a 64 ms control step, noise and
    /// slip on.
    fn default() -> Self {
        EpuckConfig {
            robot: DiffDrive::EPUCK,
            sensor: SharpSensor::default(),
            sensor_mount: DiffDrive::EPUCK.body_radius,
            physics_dt: 0.016,
            substeps: 4,
            voltage_noise: 0.005,
            slip_sigma: 0.02,
        }
    }
}

/// The checks every platform shares: a body, wheels and axle between 1 mm and 1 m, a
/// wheel speed limit in (0, 100] rad/s, a physics step in (0, 0.1] s with 1 ..= 100
/// sub-steps and a travel per sub-step under the body radius (the collision check
/// assumes the body cannot jump over a wall in one sub-step).
fn check_motion(p: &impl Platform) -> Result<(), bounds::RangeError> {
    let r = p.body();
    bounds::within("body_radius", r.body_radius, 0.001, 1.0)?;
    bounds::within("wheel_radius", r.wheel_radius, 0.001, 1.0)?;
    bounds::within("axle", r.axle, 0.001, 1.0)?;
    bounds::above("max_wheel_speed", r.max_wheel_speed, 0.0, 100.0)?;
    bounds::above("physics_dt", p.physics_dt(), 0.0, 0.1)?;
    bounds::count("substeps", p.substeps().into(), 1, 100)?;
    let travel = p.max_substep_travel();
    if travel >= r.body_radius {
        return Err(bounds::RangeError {
            name: "max_wheel_speed × wheel_radius × physics_dt",
            range: format!("[0, {}) m (the body radius)", r.body_radius),
            value: travel.to_string(),
        });
    }
    Ok(())
}

impl EpuckConfig {
    /// Checks every field's range: a body, wheels and axle between 1 mm and 1 m, a wheel
    /// speed limit in (0, 100] rad/s, a physics step in (0, 0.1] s with 1 ..= 100
    /// sub-steps per control step and a travel per sub-step under the body radius (the
    /// collision check's assumption), sensor ranges with 0 < min < max ≤ 10 m, noise and
    /// slip σ in [0, 1]. The error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        check_motion(self)?;
        bounds::above("sensor.min_range", self.sensor.min_range, 0.0, 10.0)?;
        bounds::above(
            "sensor.max_range",
            self.sensor.max_range,
            self.sensor.min_range,
            10.0,
        )?;
        bounds::unit("voltage_noise", self.voltage_noise)?;
        bounds::unit("slip_sigma", self.slip_sigma)?;
        Ok(())
    }

    /// The default configuration with sensor noise and wheel slip switched off.
    pub fn noiseless() -> Self {
        EpuckConfig {
            voltage_noise: 0.0,
            slip_sigma: 0.0,
            ..EpuckConfig::default()
        }
    }
}

/// One range sensor as mounted on a robot: its direction relative to the heading, as
/// `(cos, sin)`, and how far from the body centre it sits along that direction, metres.
/// The ray is cast from the centre; the sensor reads the distance beyond its mount.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mount {
    /// `(cos, sin)` of the sensor's angle, counter-clockwise from the heading.
    pub dir: (f32, f32),
    /// Distance from the body centre to the sensor, metres.
    pub offset: f32,
}

impl Mount {
    /// A sensor at `angle` (radians, counter-clockwise from the heading), `offset` metres
    /// out from the centre.
    pub fn at(angle: f32, offset: f32) -> Mount {
        let (s, c) = libm::sincosf(angle);
        Mount {
            dir: (c, s),
            offset,
        }
    }
}

/// What the simulator needs of a robot configuration: the body, the physics step and slip,
/// and a fixed set of range sensors. The E-puck ([`EpuckConfig`]) and the Khepera IV
/// ([`KheperaConfig`]) implement it; [`crate::Sim`] is generic over it, so both robots go
/// through one kinematics, one collision stop, one ray caster and one noise stream.
pub trait Platform: Clone + core::fmt::Debug {
    /// One `f32` per sensor (`[f32; N]`).
    type Values: Copy + core::fmt::Debug + PartialEq + AsRef<[f32]> + AsMut<[f32]>;
    /// One world point per sensor (`[(f32, f32); N]`).
    type Points: Copy + core::fmt::Debug + AsMut<[(f32, f32)]>;
    /// Are the readings distances in metres (then rays are drawn to them)?
    const READINGS_ARE_DISTANCES: bool;
    /// `v` for every sensor.
    fn values(v: f32) -> Self::Values;
    /// `p` for every sensor.
    fn points(p: (f32, f32)) -> Self::Points;
    /// The body.
    fn body(&self) -> &DiffDrive;
    /// Physics sub-step, seconds.
    fn physics_dt(&self) -> f32;
    /// Physics sub-steps per control step.
    fn substeps(&self) -> u32;
    /// Checks every field's range ([`EpuckConfig::check`], [`KheperaConfig::check`]);
    /// [`crate::Sim::new`] calls it, so no simulator runs on an unchecked configuration.
    fn check(&self) -> Result<(), bounds::RangeError>;
    /// Duration of one control step, seconds (`substeps × physics_dt`).
    fn control_dt(&self) -> f32 {
        self.substeps() as f32 * self.physics_dt()
    }
    /// The farthest the body centre can move in one physics sub-step, metres.
    fn max_substep_travel(&self) -> f32 {
        let b = self.body();
        b.max_wheel_speed.abs() * b.wheel_radius.abs() * self.physics_dt().abs()
    }
    /// Wheel slip σ (fraction of the command), 0 = off.
    fn slip_sigma(&self) -> f32;
    /// Where sensor `i` sits.
    fn mount(&self, i: usize) -> Mount;
    /// The longest distance sensor `i` reports, metres beyond its mount.
    fn max_range(&self, i: usize) -> f32;
    /// The reach a ray needs from the body centre: the largest `offset + max_range`.
    fn ray_reach(&self) -> f32 {
        let n = Self::values(0.0).as_ref().len();
        (0..n)
            .map(|i| self.mount(i).offset + self.max_range(i))
            .fold(0.0, f32::max)
    }
    /// Sensor `i`'s measurement of a wall `distance` metres beyond its mount (the ray's
    /// `incidence` cosine with the wall normal, 1 = head-on): `(true distance clipped to
    /// the range, noisy raw signal, reading)`. Noise draws come from `gauss` over `rng`.
    fn measure(
        &self,
        i: usize,
        distance: f32,
        incidence: f32,
        gauss: &mut crate::Gaussian,
        rng: &mut rand_pcg::Pcg32,
    ) -> (f32, f32, f32);
}

impl Platform for EpuckConfig {
    fn check(&self) -> Result<(), bounds::RangeError> {
        EpuckConfig::check(self)
    }
    type Values = [f32; 6];
    type Points = [(f32, f32); 6];
    const READINGS_ARE_DISTANCES: bool = true;
    fn values(v: f32) -> [f32; 6] {
        [v; 6]
    }
    fn points(p: (f32, f32)) -> [(f32, f32); 6] {
        [p; 6]
    }
    fn body(&self) -> &DiffDrive {
        &self.robot
    }
    fn physics_dt(&self) -> f32 {
        self.physics_dt
    }
    fn substeps(&self) -> u32 {
        self.substeps
    }
    fn slip_sigma(&self) -> f32 {
        self.slip_sigma
    }
    fn mount(&self, i: usize) -> Mount {
        Mount {
            dir: SENSOR_DIRS[i],
            offset: self.sensor_mount,
        }
    }
    fn max_range(&self, _: usize) -> f32 {
        self.sensor.max_range
    }
    #[inline]
    fn measure(
        &self,
        _: usize,
        distance: f32,
        incidence: f32,
        gauss: &mut crate::Gaussian,
        rng: &mut rand_pcg::Pcg32,
    ) -> (f32, f32, f32) {
        crate::sensor::measure(
            &self.sensor,
            self.voltage_noise,
            distance,
            incidence,
            gauss,
            rng,
        )
    }
}

/// Number of Khepera IV range sensors used here: 8 infrared + 5 ultrasonic (Appendix B).
pub const KHEPERA_SENSOR_COUNT: usize = 13;

/// Number of Khepera IV infrared proximity sensors around the body.
pub const KHEPERA_IR_COUNT: usize = 8;

/// Khepera IV sensor directions relative to the heading, radians, in index order: the
/// eight infrared sensors every 45° counter-clockwise from the front (front, front-left,
/// left, rear-left, rear, rear-right, right, front-right), then the five ultrasonic
/// sensors over the front half (front, front-left, left, right, front-right). K-Team's
/// Khepera IV user manual places them so (IR every 45° around the body, US at 0°, ±45°,
/// ±90°); the Webots `Khepera4.proto` mounts agree.
pub const KHEPERA_SENSOR_ANGLES: [f32; KHEPERA_SENSOR_COUNT] = [
    0.0,
    FRAC_PI_4,
    FRAC_PI_2,
    3.0 * FRAC_PI_4,
    PI,
    -3.0 * FRAC_PI_4,
    -FRAC_PI_2,
    -FRAC_PI_4,
    0.0,
    FRAC_PI_4,
    FRAC_PI_2,
    -FRAC_PI_2,
    -FRAC_PI_4,
];

/// `(cos, sin)` of [`KHEPERA_SENSOR_ANGLES`], written out so that no trigonometry runs.
const KHEPERA_DIRS: [(f32, f32); KHEPERA_SENSOR_COUNT] = [
    (1.0, 0.0),
    (FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (0.0, 1.0),
    (-FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (-1.0, 0.0),
    (-FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
    (0.0, -1.0),
    (FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
    (1.0, 0.0),
    (FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (0.0, 1.0),
    (0.0, -1.0),
    (FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
];

/// The simulated Khepera IV of Appendix B: the same simulator as the E-puck's (kinematics,
/// collision stop, ray casts, Gaussian noise stream), a bigger body and thirteen range
/// sensors. Readings are the devices' raw values, as a Webots controller gets them:
/// infrared in counts (0–1023, high = near), ultrasonic in metres (0.25–2 m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KheperaConfig {
    /// The robot ([`DiffDrive::KHEPERA_IV`]).
    pub robot: DiffDrive,
    /// The eight infrared proximity sensors (all alike).
    pub ir: LookupSensor,
    /// The five ultrasonic sensors (all alike).
    pub us: LookupSensor,
    /// Distance from the body centre to every sensor, metres (0.07: Webots' mounts at
    /// 70 mm, on the shell of the 140.8 mm body).
    pub sensor_offset: f32,
    /// Physics sub-step, seconds (16 ms as for the E-puck, §3.1.1).
    pub physics_dt: f32,
    /// Physics sub-steps per control step (4 → 64 ms).
    pub substeps: u32,
    /// Scales every sensor's noise σ (1 = the tables' noise, 0 = noiseless).
    pub noise_scale: f32,
    /// Wheel slip σ, as for the E-puck (0.02).
    pub slip_sigma: f32,
}

impl Default for KheperaConfig {
    /// The Khepera IV with the Webots sensor tables, noise and slip on.
    fn default() -> Self {
        KheperaConfig {
            robot: DiffDrive::KHEPERA_IV,
            ir: LookupSensor {
                table: KHEPERA_IR_TABLE,
                max_incidence: None,
            },
            us: LookupSensor {
                table: KHEPERA_US_TABLE,
                max_incidence: Some(libm::cosf(PI / 8.0)),
            },
            sensor_offset: 0.07,
            physics_dt: 0.016,
            substeps: 4,
            noise_scale: 1.0,
            slip_sigma: 0.02,
        }
    }
}

impl KheperaConfig {
    /// Checks every field's range: the body, wheels, speed limit and physics step as for
    /// the E-puck ([`EpuckConfig::check`]), sensors mounted within [0, 1] m of the centre,
    /// the noise scale in [0, 10] and slip σ in [0, 1]. The error names the field, its
    /// range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        check_motion(self)?;
        bounds::within("sensor_offset", self.sensor_offset, 0.0, 1.0)?;
        bounds::within("noise_scale", self.noise_scale, 0.0, 10.0)?;
        bounds::unit("slip_sigma", self.slip_sigma)?;
        Ok(())
    }

    /// The default with sensor noise and wheel slip off.
    pub fn noiseless() -> Self {
        KheperaConfig {
            noise_scale: 0.0,
            slip_sigma: 0.0,
            ..KheperaConfig::default()
        }
    }

    /// Is sensor `i` an infrared one (else ultrasonic)?
    pub fn is_infrared(i: usize) -> bool {
        i < KHEPERA_IR_COUNT
    }

    fn sensor(&self, i: usize) -> &LookupSensor {
        if Self::is_infrared(i) {
            &self.ir
        } else {
            &self.us
        }
    }
}

impl Platform for KheperaConfig {
    fn check(&self) -> Result<(), bounds::RangeError> {
        KheperaConfig::check(self)
    }
    type Values = [f32; KHEPERA_SENSOR_COUNT];
    type Points = [(f32, f32); KHEPERA_SENSOR_COUNT];
    const READINGS_ARE_DISTANCES: bool = false;
    fn values(v: f32) -> Self::Values {
        [v; KHEPERA_SENSOR_COUNT]
    }
    fn points(p: (f32, f32)) -> Self::Points {
        [p; KHEPERA_SENSOR_COUNT]
    }
    fn body(&self) -> &DiffDrive {
        &self.robot
    }
    fn physics_dt(&self) -> f32 {
        self.physics_dt
    }
    fn substeps(&self) -> u32 {
        self.substeps
    }
    fn slip_sigma(&self) -> f32 {
        self.slip_sigma
    }
    fn mount(&self, i: usize) -> Mount {
        Mount {
            dir: KHEPERA_DIRS[i % KHEPERA_SENSOR_COUNT],
            offset: self.sensor_offset,
        }
    }
    fn max_range(&self, i: usize) -> f32 {
        self.sensor(i).max_range()
    }
    fn measure(
        &self,
        i: usize,
        distance: f32,
        incidence: f32,
        gauss: &mut crate::Gaussian,
        rng: &mut rand_pcg::Pcg32,
    ) -> (f32, f32, f32) {
        crate::sensor::measure(
            self.sensor(i),
            self.noise_scale,
            distance,
            incidence,
            gauss,
            rng,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::PI;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
        assert!((EpuckConfig::default().control_dt() - 0.064).abs() < 1e-7);
        let n = EpuckConfig::noiseless();
        assert_eq!((n.voltage_noise, n.slip_sigma), (0.0, 0.0));
    }
}
