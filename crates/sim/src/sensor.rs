//! The range sensors: the E-puck's Sharp GP2Y0A41SK0F infrared sensor (thesis §3.1.2,
//! Appendix A) and the Khepera IV's infrared and ultrasonic sensors (Appendix B) as
//! lookup tables, behind one [`RangeSensor`] trait and one noise model ([`measure`]).
//!
//! The robot carries six of them, at [`SENSOR_ANGLES`] relative to its heading. The
//! simulator knows the true distance to the nearest wall along each ray; it turns that
//! distance into the *voltage* the real sensor would output by inverting the thesis'
//! Eq. A.6 piecewise, adds Gaussian noise proportional to the voltage, and the robot
//! converts the noisy voltage back to a distance with Eq. A.6 itself. Eq. A.6 works in
//! centimetres; the rest of the crate works in metres, so the `_cm` functions are the
//! thesis equations verbatim and [`SharpSensor`] converts at its edge.

use core::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, PI};

/// Sensor directions relative to the heading, in radians, counter-clockwise from the
/// front: front, front-left, left, back, right, front-right (§3.1.2: "one sensor facing
/// backward and five facing forward and sides 45 degree apart"). The index order is the
/// crate-wide sensor order (ARCHITECTURE.md).
pub const SENSOR_ANGLES: [f32; 6] = [0.0, FRAC_PI_4, FRAC_PI_2, PI, -FRAC_PI_2, -FRAC_PI_4];

/// `(cos, sin)` of [`SENSOR_ANGLES`], so ray directions are a rotation of the heading
/// vector, without trigonometry.
pub(crate) const SENSOR_DIRS: [(f32, f32); 6] = [
    (1.0, 0.0),
    (FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (0.0, 1.0),
    (-1.0, 0.0),
    (0.0, -1.0),
    (FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
];

/// Number of range sensors on the robot.
pub const SENSOR_COUNT: usize = 6;

/// Upper voltage of Eq. A.6's first piece (`voltage <= 0.48`).
const V1_MAX: f32 = 0.48;
/// Upper voltage of Eq. A.6's second piece (`0.48 < voltage <= 0.53`).
const V2_MAX: f32 = 0.53;

/// Eq. A.6, first piece (the k = 1.4 fit, Eq. A.5 rounded): `voltage <= 0.48`.
const P1: (f32, f32, f32) = (15.06519, 0.04823, 1.4);
/// Eq. A.6, second piece (the k = 1.2 fit, Eq. A.4 rounded): `0.48 < voltage <= 0.53`.
const P2: (f32, f32, f32) = (14.48367, 0.02682, 1.2);
/// Eq. A.6, third piece (the k = 0.7 fit, Eq. A.3 rounded): `voltage > 0.53`; its offset
/// is subtracted from the voltage, hence the negative sign here.
const P3: (f32, f32, f32) = (13.04578, -0.02830, 0.7);

/// Eq. A.6: the distance in **centimetres** for a sensor voltage, exactly as the thesis
/// writes it. Voltages at or below the first piece's pole (−0.04823 V) give `+∞`
/// ("nothing seen"), so a caller's clip to the sensor range reads the maximum.
pub fn eq_a6_cm(voltage: f32) -> f32 {
    let (num, off, k) = if voltage <= V1_MAX {
        P1
    } else if voltage <= V2_MAX {
        P2
    } else {
        P3
    };
    let denom = voltage + off;
    if denom <= 0.0 || denom.is_nan() {
        return f32::INFINITY;
    }
    num / denom - k
}

/// The inverse of Eq. A.6: the voltage the sensor outputs at `distance_cm` centimetres.
///
/// Eq. A.6's three pieces overlap in distance (about 24.8–25.3 cm and 27.1–27.4 cm), so
/// a distance can have two voltages. The piece chosen is the highest-voltage one whose
/// inverse lands inside that piece's own voltage interval, which makes
/// `eq_a6_cm(inverse_eq_a6_cm(d)) == d` up to `f32` rounding for every positive `d`.
///
/// For a distance of at least 0 the choice is made by comparing it with the distances
/// where that rule switches pieces (`PieceSwitches`) and only the chosen piece is
/// evaluated: one division instead of up to three, the same voltage bit for bit.
pub fn inverse_eq_a6_cm(distance_cm: f32) -> f32 {
    let piece = if distance_cm >= 0.0 && distance_cm.is_finite() {
        SWITCHES.piece(distance_cm)
    } else {
        inverse_piece_by_voltage(distance_cm).0
    };
    piece_inverse(piece, distance_cm)
}

/// One piece's inverse: its voltage at `distance_cm`.
#[inline]
const fn piece_inverse((num, off, k): (f32, f32, f32), distance_cm: f32) -> f32 {
    num / (distance_cm + k) - off
}

/// The rule of [`inverse_eq_a6_cm`] applied by evaluating the pieces' voltages (third,
/// then second, then first): the piece and its voltage. Defines the choice; the fast
/// path must agree with it.
const fn inverse_piece_by_voltage(distance_cm: f32) -> ((f32, f32, f32), f32) {
    let v3 = piece_inverse(P3, distance_cm);
    if v3 > V2_MAX {
        return (P3, v3);
    }
    let v2 = piece_inverse(P2, distance_cm);
    if v2 > V1_MAX && v2 <= V2_MAX {
        return (P2, v2);
    }
    (P1, piece_inverse(P1, distance_cm))
}

/// The distances (cm) at which [`inverse_piece_by_voltage`] switches pieces, for
/// distances of at least 0. Each piece's inverse, `num / (d + k) − off` with `k > 0`,
/// never rises with `d` in `f32` arithmetic (addition, division by a positive number and
/// subtraction all round monotonically), so each voltage test of the rule holds on one
/// side of a single distance, found here by bisection over the ordered bit patterns of
/// non-negative floats: the piece chosen by comparing `d` with these is the rule's piece
/// for every such `d`, not only up to rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PieceSwitches {
    /// The smallest `d` whose third-piece voltage is at most [`V2_MAX`] (below: piece 3).
    third_ends: f32,
    /// The smallest `d` whose second-piece voltage is at most [`V2_MAX`].
    second_starts: f32,
    /// The smallest `d` whose second-piece voltage is at most [`V1_MAX`].
    second_ends: f32,
}

/// [`PieceSwitches`] of Eq. A.6, computed at compile time.
const SWITCHES: PieceSwitches = PieceSwitches {
    third_ends: first_at_most(P3, V2_MAX),
    second_starts: first_at_most(P2, V2_MAX),
    second_ends: first_at_most(P2, V1_MAX),
};

impl PieceSwitches {
    /// The piece [`inverse_piece_by_voltage`] picks at `d >= 0`.
    #[inline]
    fn piece(&self, d: f32) -> (f32, f32, f32) {
        if d < self.third_ends {
            P3
        } else if d >= self.second_starts && d < self.second_ends {
            P2
        } else {
            P1
        }
    }
}

/// The smallest non-negative `f32` `d` with `piece_inverse(piece, d) <= voltage`
/// (`f32::MAX` if none below it is), by bisection: the test is monotone in `d`
/// (see [`PieceSwitches`]).
const fn first_at_most(piece: (f32, f32, f32), voltage: f32) -> f32 {
    const fn at_most(piece: (f32, f32, f32), voltage: f32, bits: u32) -> bool {
        piece_inverse(piece, f32::from_bits(bits)) <= voltage
    }
    let (mut lo, mut hi) = (0u32, f32::MAX.to_bits());
    if at_most(piece, voltage, lo) {
        return 0.0;
    }
    // Invariant: !at_most(lo), and at_most(hi) or hi is f32::MAX.
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if at_most(piece, voltage, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    f32::from_bits(hi)
}

/// The Sharp sensor's range (§3.1.2: "able to measure between 4 and 30 cm").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SharpSensor {
    /// Shortest distance the sensor reports, metres; nearer walls read this (0.04).
    pub min_range: f32,
    /// Longest distance the sensor reports, metres; farther or absent walls read this (0.30).
    pub max_range: f32,
}

impl Default for SharpSensor {
    /// GP2Y0A41SK0F, 4–30 cm (§3.1.2, \[46\]).
    fn default() -> Self {
        SharpSensor {
            min_range: 0.04,
            max_range: 0.30,
        }
    }
}

impl SharpSensor {
    /// Clips a distance in metres to the sensor's range; NaN reads as the maximum.
    #[inline]
    pub fn clip(&self, distance: f32) -> f32 {
        if distance.is_nan() {
            return self.max_range;
        }
        distance.clamp(self.min_range, self.max_range)
    }

    /// The voltage output for a true distance in metres (clipped to the range first),
    /// by the inverse of Eq. A.6.
    #[inline]
    pub fn voltage_at(&self, distance: f32) -> f32 {
        inverse_eq_a6_cm(self.clip(distance) * 100.0)
    }

    /// What the robot makes of a voltage: Eq. A.6, converted to metres and clipped to
    /// the range.
    #[inline]
    pub fn distance_from_voltage(&self, voltage: f32) -> f32 {
        self.clip(eq_a6_cm(voltage) * 0.01)
    }
}

/// A range sensor model: the true distance beyond the sensor's mount becomes the raw
/// signal the device outputs, Gaussian noise proportional to that signal is added, and the
/// robot turns the noisy signal into its reading.
pub trait RangeSensor {
    /// The longest distance the sensor reports, metres.
    fn max_range(&self) -> f32;
    /// A true distance clipped to the sensor's range; NaN reads as the maximum.
    fn clip(&self, distance: f32) -> f32;
    /// The noiseless raw signal at a (clipped) distance.
    fn signal(&self, distance: f32) -> f32;
    /// σ of the signal noise as a fraction of the signal at `distance`, before the
    /// configuration's noise scale (the Sharp sensor: 1, the scale is its 0.5 %).
    fn noise_fraction(&self, distance: f32) -> f32;
    /// What the robot reads from a noisy signal.
    fn reading(&self, signal: f32) -> f32;
    /// Is the echo lost at this incidence (cosine between ray and wall normal)? Only a
    /// sonar loses echoes; it then reports its maximum range.
    fn lost(&self, _incidence: f32) -> bool {
        false
    }
}

impl RangeSensor for SharpSensor {
    #[inline]
    fn max_range(&self) -> f32 {
        self.max_range
    }
    #[inline]
    fn clip(&self, distance: f32) -> f32 {
        SharpSensor::clip(self, distance)
    }
    #[inline]
    fn signal(&self, distance: f32) -> f32 {
        self.voltage_at(distance)
    }
    #[inline]
    fn noise_fraction(&self, _: f32) -> f32 {
        1.0
    }
    #[inline]
    fn reading(&self, signal: f32) -> f32 {
        self.distance_from_voltage(signal)
    }
}

/// One measurement by any sensor model, the one noise model for every robot: clip the
/// distance, take the signal (at the maximum range if the echo is lost), add
/// `N(0, (scale · noise_fraction · signal)²)` unless that σ factor is 0 (then no draw is
/// made), read. Returns `(clipped true distance, noisy signal, reading)`.
#[inline]
pub fn measure<S: RangeSensor + ?Sized>(
    sensor: &S,
    scale: f32,
    distance: f32,
    incidence: f32,
    gauss: &mut crate::Gaussian,
    rng: &mut rand_pcg::Pcg32,
) -> (f32, f32, f32) {
    let d = sensor.clip(distance);
    let at = if sensor.lost(incidence) {
        sensor.max_range()
    } else {
        d
    };
    let mut v = sensor.signal(at);
    let frac = scale * sensor.noise_fraction(at);
    if frac != 0.0 {
        v += frac * v * gauss.sample(rng);
    }
    (d, v, sensor.reading(v))
}

/// A sensor given by a Webots-style lookup table: rows `(distance m, response, noise σ as
/// a fraction of the response)`, distances increasing; linear interpolation between rows,
/// clipped to the first and last distance. The reading is the raw response. With
/// `max_incidence = Some(c)` it is a sonar: a ray meeting the wall with an incidence
/// cosine below `c` is lost and reads the last row (Webots' sonar, π/8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookupSensor {
    /// The table; at least one row, distances strictly increasing.
    pub table: &'static [(f32, f32, f32)],
    /// Sonar echo loss: the smallest incidence cosine that still returns.
    pub max_incidence: Option<f32>,
}

/// The Khepera IV infrared proximity sensor (long-range mode), Webots'
/// `Khepera4InfraredSensor.proto`: 1023 counts touching the wall down to 120 at 20 cm,
/// noise σ 0.5 % at 1 cm rising to 10 % at 20 cm. K-Team's Khepera IV user manual gives
/// the same order of range for these TCRT-type reflective sensors (a few mm to about
/// 20–25 cm).
pub const KHEPERA_IR_TABLE: &[(f32, f32, f32)] = &[
    (0.0, 1023.0, 0.0),
    (0.01, 1010.0, 0.005),
    (0.02, 1000.0, 0.01),
    (0.03, 990.0, 0.015),
    (0.04, 800.0, 0.02),
    (0.05, 500.0, 0.025),
    (0.06, 400.0, 0.03),
    (0.07, 350.0, 0.035),
    (0.08, 280.0, 0.04),
    (0.09, 250.0, 0.055),
    (0.1, 220.0, 0.05),
    (0.15, 180.0, 0.075),
    (0.2, 120.0, 0.1),
];

/// The Khepera IV ultrasonic sensor, Webots' `Khepera4.proto`: the distance itself from
/// 0.25 to 2 m (K-Team's user manual: 25 cm – 2 m), noise σ 8 % at 0.25 m falling to 1 %
/// at 2 m.
pub const KHEPERA_US_TABLE: &[(f32, f32, f32)] = &[(0.25, 0.25, 0.08), (2.0, 2.0, 0.01)];

impl LookupSensor {
    /// The table row pair around `d` and the interpolation weight of the upper one.
    fn locate(&self, d: f32) -> ((f32, f32, f32), (f32, f32, f32), f32) {
        let t = self.table;
        let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
            return ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0);
        };
        if d <= first.0 {
            return (first, first, 0.0);
        }
        for w in t.windows(2) {
            let (a, b) = (w[0], w[1]);
            if d <= b.0 {
                let span = b.0 - a.0;
                let u = if span > 0.0 { (d - a.0) / span } else { 1.0 };
                return (a, b, u);
            }
        }
        (last, last, 0.0)
    }
}

impl RangeSensor for LookupSensor {
    fn max_range(&self) -> f32 {
        self.table.last().map_or(0.0, |r| r.0)
    }
    fn clip(&self, distance: f32) -> f32 {
        let lo = self.table.first().map_or(0.0, |r| r.0);
        let hi = self.max_range();
        if distance.is_nan() {
            hi
        } else {
            distance.clamp(lo, hi)
        }
    }
    fn signal(&self, distance: f32) -> f32 {
        let (a, b, u) = self.locate(distance);
        a.1 + (b.1 - a.1) * u
    }
    fn noise_fraction(&self, distance: f32) -> f32 {
        let (a, b, u) = self.locate(distance);
        a.2 + (b.2 - a.2) * u
    }
    fn reading(&self, signal: f32) -> f32 {
        signal
    }
    fn lost(&self, incidence: f32) -> bool {
        self.max_incidence.is_some_and(|c| incidence < c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[track_caller]
    fn check_roundtrip(d_cm: f32) {
        let v = inverse_eq_a6_cm(d_cm);
        let back = eq_a6_cm(v);
        assert!(
            (back - d_cm).abs() < 0.05,
            "d = {d_cm} cm → {v} V → {back} cm"
        );
    }

    #[test]
    fn inverse_then_eq_a6_gives_the_distance_back_over_the_range() {
        // 0.05 cm = 0.5 mm; every 0.1 mm from 4 to 30 cm, overlaps included.
        let mut i = 0;
        while i <= 260_000 {
            check_roundtrip(4.0 + i as f32 * 1e-4);
            i += 1;
        }
    }

    #[test]
    fn inverse_picks_a_voltage_inside_the_pieces_own_interval() {
        // Spot checks on both sides of the overlaps.
        for d in [24.7f32, 24.9, 25.2, 25.4, 27.0, 27.2, 27.3, 27.5] {
            check_roundtrip(d);
        }
        // Near pieces: 4 cm needs a high voltage (third piece), 30 cm a low one (first).
        assert!(inverse_eq_a6_cm(4.0) > V2_MAX);
        assert!(inverse_eq_a6_cm(30.0) <= V1_MAX);
    }

    /// The one-piece inverse gives the voltage rule's result bit for bit: for every `f32`
    /// in the sensor's 4–30 cm (each distance the simulator converts), and every 101st bit
    /// pattern from 0 to 10⁴ cm, both overlaps and all three switches included.
    #[test]
    fn one_piece_inverse_is_the_voltage_rule_bit_for_bit() {
        let same = |d: f32| {
            let (fast, rule) = (inverse_eq_a6_cm(d), inverse_piece_by_voltage(d).1);
            assert_eq!(
                fast.to_bits(),
                rule.to_bits(),
                "{d} cm: {fast} V, the rule {rule} V"
            );
        };
        for bits in 4.0f32.to_bits()..=30.0f32.to_bits() {
            same(f32::from_bits(bits));
        }
        for bits in (0..=1e4f32.to_bits()).step_by(101) {
            same(f32::from_bits(bits));
        }
        for t in [
            SWITCHES.third_ends,
            SWITCHES.second_starts,
            SWITCHES.second_ends,
        ] {
            assert!(
                (24.0..28.0).contains(&t),
                "a switch at {t} cm, outside the overlaps"
            );
        }
        for d in [-1.0, -0.0, f32::INFINITY, f32::NAN] {
            let (fast, rule) = (inverse_eq_a6_cm(d), inverse_piece_by_voltage(d).1);
            assert!(fast.to_bits() == rule.to_bits() || (fast.is_nan() && rule.is_nan()));
        }
    }

    #[test]
    fn voltage_falls_with_distance() {
        let s = SharpSensor::default();
        assert!(s.voltage_at(0.05) > s.voltage_at(0.10));
        assert!(s.voltage_at(0.10) > s.voltage_at(0.20));
        assert!(s.voltage_at(0.20) > s.voltage_at(0.29));
    }

    #[test]
    fn conversion_clips_to_the_range() {
        let s = SharpSensor::default();
        let check = |v: f32, want: f32| {
            let d = s.distance_from_voltage(v);
            assert!((d - want).abs() < 1e-6, "{v} V → {d} m, want {want}");
        };
        check(5.0, 0.04);
        check(0.1, 0.30);
        check(-1.0, 0.30);
        check(f32::NAN, 0.30);
        assert_eq!(s.clip(0.01), 0.04);
        assert_eq!(s.clip(1.0), 0.30);
    }
}
