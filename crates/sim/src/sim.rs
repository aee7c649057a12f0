//! The simulator proper: one robot (the E-puck by default, or any [`Platform`] such as
//! the Khepera IV) in one maze, stepped by wheel-speed commands.
//!
//! A control step (64 ms by default) draws the wheel slip, integrates the exact
//! differential-drive arc over each physics sub-step (16 ms), stops a sub-step's move at
//! contact when the body would overlap a wall (the rotation still applies; the step
//! counts as a collision), and finally senses: one ray per sensor from the body centre,
//! its true distance beyond the sensor's mount turned into the raw signal (for the
//! E-puck: a voltage by the inverse of Eq. A.6), noise added, and converted into what
//! the robot reads (Eq. A.6 back to a distance). Nothing here allocates.

use parry2d::math::Vector;
use rand::SeedableRng;
use rand_pcg::Pcg32;

use crate::noise::Gaussian;
use crate::robot::{EpuckConfig, Platform, Pose, wrap_angle};
use crate::walls::{Located, Walls};

/// Bisection iterations that locate the contact point of a blocked sub-step move
/// (2 mm / 2¹² ≈ 0.5 µm).
const CONTACT_ITERATIONS: u32 = 12;

/// Extra reach added to the per-cell segment lists, metres, so rounding never drops a
/// wall that matters.
const REACH_MARGIN: f32 = 1e-3;

/// Why the supervisor refused a pose.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A coordinate or the heading is NaN or infinite.
    #[error("pose ({x}, {y}, {theta}) is not finite")]
    NotFinite {
        /// Requested x, metres.
        x: f32,
        /// Requested y, metres.
        y: f32,
        /// Requested heading, radians.
        theta: f32,
    },
    /// The centre lies outside the grid or inside a solid cell.
    #[error("pose centre ({x:.4} m, {y:.4} m) is not inside an open cell")]
    NotInOpenCell {
        /// Requested x, metres.
        x: f32,
        /// Requested y, metres.
        y: f32,
    },
    /// The body disk would overlap a wall.
    #[error(
        "the body at ({x:.4} m, {y:.4} m) would overlap a wall: clearance {clearance:.4} m < radius {radius:.4} m"
    )]
    Overlap {
        /// Requested x, metres.
        x: f32,
        /// Requested y, metres.
        y: f32,
        /// Distance from the centre to the nearest wall, metres.
        clearance: f32,
        /// Body radius, metres.
        radius: f32,
    },
}

/// What happened during a control step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepOutcome {
    /// A sub-step's move was stopped at contact with a wall.
    pub collided: bool,
}

/// One simulated robot in one maze (see the module doc): `Sim` alone is the E-puck,
/// `Sim<KheperaConfig>` the Khepera IV.
#[derive(Clone, Debug)]
pub struct Sim<C: Platform = EpuckConfig> {
    config: C,
    walls: Walls,
    pose: Pose,
    readings: C::Values,
    voltages: C::Values,
    true_distances: C::Values,
    rng: Pcg32,
    gauss: Gaussian,
    /// The cell of the last lookup in the current walls and its box
    /// ([`Walls::relocate`]); rebuilt with the walls.
    at: Located,
    physics_steps: u64,
    steps: u64,
    collisions: u64,
}

/// `sin(x) / x` given `sin(x)`, accurate near 0.
#[inline]
fn sinc(x: f32, sin_x: f32) -> f32 {
    if x.abs() < 1e-3 {
        1.0 - x * x / 6.0
    } else {
        sin_x / x
    }
}

/// The unit vector `(c, s)` rotated counter-clockwise by the angle whose cosine and sine
/// are `(rc, rs)`.
#[inline]
fn rotate((c, s): (f32, f32), (rc, rs): (f32, f32)) -> (f32, f32) {
    (c * rc - s * rs, s * rc + c * rs)
}

/// Sanitises a wheel command: NaN means stop; clamped to `±max`.
#[inline]
fn clamp_speed(w: f32, max: f32) -> f32 {
    if w.is_nan() { 0.0 } else { w.clamp(-max, max) }
}

impl<C: Platform> Sim<C> {
    /// A simulator over `walls` with the robot at `pose`. A pose `set_pose` would refuse
    /// is kept anyway (the robot then cannot translate until teleported).
    pub(crate) fn from_walls(walls: Walls, config: C, seed: u64, pose: Pose) -> Sim<C> {
        let at = walls.locate(pose.x, pose.y);
        let mut sim = Sim {
            readings: C::values(config.max_range(0)),
            voltages: C::values(0.0),
            true_distances: C::values(config.max_range(0)),
            config,
            walls,
            pose,
            rng: Pcg32::seed_from_u64(seed),
            gauss: Gaussian::new(),
            at,
            physics_steps: 0,
            steps: 0,
            collisions: 0,
        };
        if sim.set_pose(pose).is_err() {
            sim.pose = Pose::new(pose.x, pose.y, wrap_angle(pose.theta));
            sim.sense();
        }
        sim
    }

    /// The per-cell reaches a configuration needs: `(ray, body)` in metres.
    pub(crate) fn reaches(config: &C) -> (f32, f32) {
        let ray = config.ray_reach() + REACH_MARGIN;
        let body = config.body().body_radius + config.max_substep_travel() + REACH_MARGIN;
        (ray, body)
    }

    /// Replaces the world geometry, keeping pose, counters and random state.
    pub(crate) fn set_walls(&mut self, walls: Walls) {
        self.replace_walls(walls);
        self.sense();
    }

    /// Puts `walls` in place without sensing.
    pub(crate) fn replace_walls(&mut self, walls: Walls) {
        // The located cell belongs to the walls it was found in (their grid, their lists).
        self.at = walls.locate(self.pose.x, self.pose.y);
        self.walls = walls;
    }

    /// Restarts the random draws (sensor noise, wheel slip) from `seed`, as a fresh
    /// simulator built with it would make them; pose, walls and counters stay.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = Pcg32::seed_from_u64(seed);
        self.gauss = Gaussian::new();
    }

    /// The true pose (the supervisor's view; the policy must not use it).
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Supervisor teleport: puts the robot at `pose` and senses there. Refuses a pose
    /// that is not finite, whose centre is not in an open cell, or whose body would
    /// overlap a wall; the robot then stays where it was.
    pub fn set_pose(&mut self, pose: Pose) -> Result<(), SimError> {
        let Pose { x, y, theta } = pose;
        if !(x.is_finite() && y.is_finite() && theta.is_finite()) {
            return Err(SimError::NotFinite { x, y, theta });
        }
        let clearance = self
            .walls
            .clearance(x, y)
            .ok_or(SimError::NotInOpenCell { x, y })?;
        let radius = self.config.body().body_radius;
        if clearance < radius {
            return Err(SimError::Overlap {
                x,
                y,
                clearance,
                radius,
            });
        }
        self.pose = Pose::new(x, y, wrap_angle(theta));
        self.sense();
        Ok(())
    }

    /// Would the body fit with its centre at `(x, y)`? (Same test as [`Sim::set_pose`].)
    pub fn fits(&self, x: f32, y: f32) -> bool {
        x.is_finite()
            && y.is_finite()
            && self
                .walls
                .clearance(x, y)
                .is_some_and(|c| c >= self.config.body().body_radius)
    }

    /// One control step: wheel speeds `left`, `right` in rad/s (clamped to the motor
    /// limit; NaN means 0), slip drawn once, `substeps` physics sub-steps, then sensing.
    pub fn step(&mut self, left: f32, right: f32) -> StepOutcome {
        let (l, r) = self.command(left, right);
        let (heading, collided) = self.integrate(l, r, self.config.substeps());
        self.sense_along(heading);
        self.steps += 1;
        if collided {
            self.collisions += 1;
        }
        StepOutcome { collided }
    }

    /// Holds the wheel speeds for `seconds` (rounded to whole physics sub-steps; used by
    /// the invert-direction action, Eq. 4.4), slip drawn once, then senses. Counts as one
    /// collision if any sub-step was stopped, but not as a control step.
    pub fn run_for(&mut self, left: f32, right: f32, seconds: f32) -> StepOutcome {
        let n = self.substeps_for(seconds);
        let (l, r) = self.command(left, right);
        let (heading, collided) = self.integrate(l, r, n);
        self.sense_along(heading);
        if collided {
            self.collisions += 1;
        }
        StepOutcome { collided }
    }

    /// The whole physics sub-steps [`Sim::run_for`] takes for `seconds`.
    pub fn substeps_for(&self, seconds: f32) -> u32 {
        let n = libm::roundf(seconds / self.config.physics_dt());
        if n.is_finite() && n > 0.0 {
            n.min(u32::MAX as f32) as u32
        } else {
            0
        }
    }

    /// What the robot sees, per sensor in the platform's index order. The E-puck
    /// ([`crate::SENSOR_ANGLES`]): the distance in metres that Eq. A.6 gives for the noisy
    /// voltage, clipped to the range. The Khepera IV ([`crate::KHEPERA_SENSOR_ANGLES`]):
    /// the raw device values (infrared counts, ultrasonic metres).
    pub fn readings(&self) -> &C::Values {
        &self.readings
    }

    /// The noisy raw signals the readings were converted from (the E-puck's voltages).
    pub fn voltages(&self) -> &C::Values {
        &self.voltages
    }

    /// The noiseless geometric ranges beyond each sensor's mount, clipped to the sensor
    /// range (supervisor and evaluation use only).
    pub fn true_distances(&self) -> C::Values {
        self.true_distances
    }

    /// World-frame end points `(x, y)` of the rays at the robot's true distances for a
    /// platform whose readings are not distances, at its readings otherwise (the E-puck;
    /// for drawing; they start at the body centre, [`Sim::pose`]).
    pub fn ray_ends(&self) -> C::Points {
        let Pose { x, y, theta } = self.pose;
        let (s, c) = libm::sincosf(theta);
        let mut out = C::points((x, y));
        let readings = self.readings.as_ref();
        for (i, end) in out.as_mut().iter_mut().enumerate() {
            let m = self.config.mount(i);
            let (dc, ds) = m.dir;
            let d = m.offset
                + if C::READINGS_ARE_DISTANCES {
                    readings[i]
                } else {
                    self.true_distances.as_ref()[i]
                };
            *end = (x + d * (c * dc - s * ds), y + d * (s * dc + c * ds));
        }
        out
    }

    /// Simulated time since construction, seconds.
    pub fn time_s(&self) -> f64 {
        self.physics_steps as f64 * self.config.physics_dt() as f64
    }

    /// Control steps (or `run_for` calls) in which a move was stopped at a wall.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Control steps taken by [`Sim::step`].
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Physics sub-steps taken (by `step` and `run_for`).
    pub fn physics_steps(&self) -> u64 {
        self.physics_steps
    }

    /// The configuration.
    pub fn config(&self) -> &C {
        &self.config
    }

    /// Every wall segment of the current world, `((ax, ay), (bx, by))` in metres.
    pub fn wall_segments(&self) -> impl Iterator<Item = ((f32, f32), (f32, f32))> + '_ {
        self.walls
            .segments()
            .iter()
            .map(|s| ((s.a.x, s.a.y), (s.b.x, s.b.y)))
    }

    /// Clamps the command and applies this step's slip.
    fn command(&mut self, left: f32, right: f32) -> (f32, f32) {
        let max = self.config.body().max_wheel_speed;
        let (mut l, mut r) = (clamp_speed(left, max), clamp_speed(right, max));
        let sigma = self.config.slip_sigma();
        if sigma != 0.0 {
            l = clamp_speed(l * (1.0 + sigma * self.gauss.sample(&mut self.rng)), max);
            r = clamp_speed(r * (1.0 + sigma * self.gauss.sample(&mut self.rng)), max);
        }
        (l, r)
    }

    /// `n` physics sub-steps at constant wheel speeds; returns the final heading as
    /// `(cos, sin)` and whether a move was stopped at contact.
    ///
    /// The turn per sub-step is constant, so the headings are carried by rotation: one
    /// `sincosf` of the start heading and one of the half turn per call, instead of one
    /// per sub-step. The carried vector stays a unit vector to f32 rounding (a few ulps
    /// per sub-step, restarted from `sincosf(θ)` every call); `θ` itself is summed as
    /// before and stays the pose's heading.
    fn integrate(&mut self, left: f32, right: f32, n: u32) -> ((f32, f32), bool) {
        let (v, w) = self.config.body().body_velocity(left, right);
        let dt = self.config.physics_dt();
        let radius = self.config.body().body_radius;
        // Exact arc: the chord of length v·dt·sinc(ω·dt/2), along the mid-step heading.
        let half = 0.5 * w * dt;
        let (sh, ch) = libm::sincosf(half);
        let chord = v * dt * sinc(half, sh);
        let dtheta = w * dt;
        // (cos, sin) of the whole turn per sub-step, by the double-angle formulas.
        let turn = (ch * ch - sh * sh, 2.0 * sh * ch);
        let mut collided = false;
        let Pose {
            mut x,
            mut y,
            mut theta,
        } = self.pose;
        // The cell the pose was last located in (kept by every move, teleport and
        // change of walls): `relocate` checks it and finds the new one only on leaving it.
        let mut at = self.at;
        let (s0, c0) = libm::sincosf(theta);
        // The heading in the middle of the current sub-step, as (cos, sin).
        let mut along = rotate((c0, s0), (ch, sh));
        for _ in 0..n {
            // A centre outside every open cell (only after `set_maze` put a block on the
            // robot) has no wall list: it may turn but not move.
            self.walls.relocate(&mut at, x, y);
            if let (true, Some(near)) = (chord != 0.0, self.walls.near_walls_at(&at)) {
                let (c, s) = along;
                let p0 = Vector::new(x, y);
                let p1 = p0 + Vector::new(c, s) * chord;
                if Walls::overlaps(near, p1, radius) {
                    // Largest free fraction of the (straight) chord, by bisection.
                    let (mut lo, mut hi) = (0.0f32, 1.0f32);
                    for _ in 0..CONTACT_ITERATIONS {
                        let mid = 0.5 * (lo + hi);
                        if Walls::overlaps(near, p0 + (p1 - p0) * mid, radius) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    let p = p0 + (p1 - p0) * lo;
                    (x, y) = (p.x, p.y);
                    collided = true;
                } else {
                    (x, y) = (p1.x, p1.y);
                }
            }
            theta = wrap_angle(theta + dtheta);
            along = rotate(along, turn);
            self.physics_steps += 1;
        }
        self.pose = Pose { x, y, theta };
        self.walls.relocate(&mut at, x, y);
        self.at = at;
        // `along` is half a turn past the final heading.
        (rotate(along, (ch, -sh)), collided)
    }

    /// [`Sim::sense_along`] the pose's heading.
    fn sense(&mut self) {
        let (s, c) = libm::sincosf(self.pose.theta);
        self.sense_along((c, s));
    }

    /// Casts one ray per sensor and fills true distances, signals and readings; `(c, s)`
    /// is the heading's cosine and sine.
    fn sense_along(&mut self, (c, s): (f32, f32)) {
        let Pose { x, y, .. } = self.pose;
        let origin = Vector::new(x, y);
        self.walls.relocate(&mut self.at, x, y);
        let walls = self.walls.ray_walls_at(&self.at);
        let n = self.readings.as_ref().len();
        for i in 0..n {
            let m = self.config.mount(i);
            let (dx, dy) = rotate((c, s), m.dir);
            let dir = Vector::new(dx, dy);
            let reach = m.offset + self.config.max_range(i);
            let (hit, incidence) = walls.cast(origin, dir, reach);
            let (d, v, r) =
                self.config
                    .measure(i, hit - m.offset, incidence, &mut self.gauss, &mut self.rng);
            self.true_distances.as_mut()[i] = d;
            self.voltages.as_mut()[i] = v;
            self.readings.as_mut()[i] = r;
        }
    }
}
