//! The Sharp GP2Y0A41SK0F infrared range sensor (thesis §3.1.2, Appendix A).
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
pub fn inverse_eq_a6_cm(distance_cm: f32) -> f32 {
    let inv = |(num, off, k): (f32, f32, f32)| num / (distance_cm + k) - off;
    let v3 = inv(P3);
    if v3 > V2_MAX {
        return v3;
    }
    let v2 = inv(P2);
    if v2 > V1_MAX && v2 <= V2_MAX {
        return v2;
    }
    inv(P1)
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
    /// GP2Y0A41SK0F, 4–30 cm (§3.1.2, [46]).
    fn default() -> Self {
        SharpSensor { min_range: 0.04, max_range: 0.30 }
    }
}

impl SharpSensor {
    /// Clips a distance in metres to the sensor's range; NaN reads as the maximum.
    pub fn clip(&self, distance: f32) -> f32 {
        if distance.is_nan() {
            return self.max_range;
        }
        distance.clamp(self.min_range, self.max_range)
    }

    /// The voltage output for a true distance in metres (clipped to the range first),
    /// by the inverse of Eq. A.6.
    pub fn voltage_at(&self, distance: f32) -> f32 {
        inverse_eq_a6_cm(self.clip(distance) * 100.0)
    }

    /// What the robot makes of a voltage: Eq. A.6, converted to metres and clipped to
    /// the range.
    pub fn distance_from_voltage(&self, voltage: f32) -> f32 {
        self.clip(eq_a6_cm(voltage) * 0.01)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;
    use super::*;

    #[track_caller]
    fn check_roundtrip(d_cm: f32) {
        let v = inverse_eq_a6_cm(d_cm);
        let back = eq_a6_cm(v);
        assert!((back - d_cm).abs() < 0.05, "d = {d_cm} cm → {v} V → {back} cm");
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
