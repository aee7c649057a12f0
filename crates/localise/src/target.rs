//! How a pose becomes the network's four outputs and back, and how far an estimate is
//! from the truth.
//!
//! **Heading.** θ is encoded as `(cos kθ, sin kθ)`: no jump at ±π, and the loss sees the
//! angle on the unit circle. **Symmetry.** `k` is the arena's rotational symmetry
//! ([`crate::Arena::symmetry`]): in the square arena (k = 4) the readings at `(x, y, θ)`
//! and at that pose turned by 90° about the centre are the same, so no estimator can tell
//! them apart and a network trained on absolute poses learns their average (the centre).
//! The targets are therefore chosen invariant under those rotations: the heading as
//! `(cos 4θ, sin 4θ)` and the position as the arena centre seen from the robot, in the
//! robot's frame, `(u, v) = R(−θ)·(c − p)`. Both are continuous, and together they fix the
//! pose up to the symmetry: `θ̂ = atan2(sin, cos)/k`, `p̂ = c − R(θ̂)·(u, v)`. With k = 1
//! this is simply `(u, v, cos θ, sin θ)`.
//!
//! **Error.** Position and heading errors are measured against the one of the `k`
//! symmetric images of the true pose whose heading is nearest the estimate's
//! ([`pose_error`]); for k = 1 they are the plain errors. The thesis reported neither (only an "accuracy").

use core::f32::consts::TAU;

use sim::{Pose, wrap_angle};

use crate::OUTPUTS;

/// The pose ↔ output map of one arena (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoding {
    /// The symmetry centre, metres.
    pub centre: (f32, f32),
    /// The rotational symmetry order k ≥ 1.
    pub symmetry: u32,
}

impl Encoding {
    /// The encoding for `arena`.
    pub fn of(arena: &crate::Arena) -> Encoding {
        Encoding {
            centre: arena.centre,
            symmetry: arena.symmetry.max(1),
        }
    }

    /// The four targets of a pose.
    pub fn encode(&self, p: Pose) -> [f32; OUTPUTS] {
        let (s, c) = libm::sincosf(p.theta);
        let (dx, dy) = (self.centre.0 - p.x, self.centre.1 - p.y);
        let k = self.symmetry as f32;
        let (sk, ck) = libm::sincosf(k * p.theta);
        [c * dx + s * dy, -s * dx + c * dy, ck, sk]
    }

    /// The pose (one of its `k` symmetric images) that four outputs stand for.
    pub fn decode(&self, out: &[f32]) -> Pose {
        let (u, v, ck, sk) = (out[0], out[1], out[2], out[3]);
        let theta = libm::atan2f(sk, ck) / self.symmetry as f32;
        let (s, c) = libm::sincosf(theta);
        Pose::new(
            self.centre.0 - (c * u - s * v),
            self.centre.1 - (s * u + c * v),
            wrap_angle(theta),
        )
    }
}

/// `(position error m, heading error rad)` of `estimate` against the one of the `k`
/// images of `truth` (under the rotations about `enc.centre`) whose heading is nearest the
/// estimate's: the heading tells the images apart (they differ by 360°/k), so the heading
/// error lies in `[0, 180°/k]` and the position error is that of the same image. On a
/// heading tie the nearer position wins. For k = 1 these are the plain errors.
pub fn pose_error(enc: &Encoding, estimate: Pose, truth: Pose) -> (f32, f32) {
    let (cx, cy) = enc.centre;
    let k = enc.symmetry.max(1);
    let mut best = (f32::INFINITY, f32::INFINITY);
    for j in 0..k {
        let a = TAU * j as f32 / k as f32;
        let (s, c) = libm::sincosf(a);
        let (dx, dy) = (truth.x - cx, truth.y - cy);
        let (x, y) = (cx + c * dx - s * dy, cy + s * dx + c * dy);
        let d = libm::hypotf(estimate.x - x, estimate.y - y);
        let h = wrap_angle(estimate.theta - (truth.theta + a)).abs();
        if h < best.1 - 1e-6 || (h <= best.1 + 1e-6 && d < best.0) {
            best = (d, h);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::{FRAC_PI_2, PI};

    #[track_caller]
    fn check_roundtrip(enc: Encoding, p: Pose) {
        let back = enc.decode(&enc.encode(p));
        let (d, h) = pose_error(&enc, back, p);
        assert!(d < 1e-5 && h < 1e-5, "{p:?} → {back:?}: {d} m, {h} rad");
    }

    #[test]
    fn decode_inverts_encode_up_to_the_symmetry() {
        for k in [1, 2, 4] {
            let enc = Encoding {
                centre: (1.5, 1.5),
                symmetry: k,
            };
            for p in [
                (1.2, 1.3, 0.3),
                (1.9, 1.1, -2.9),
                (1.5, 1.5, PI),
                (1.1, 1.8, 1.6),
                (1.3, 1.7, -0.78),
            ] {
                check_roundtrip(enc, Pose::new(p.0, p.1, p.2));
            }
        }
    }

    #[test]
    fn symmetric_poses_have_the_same_targets() {
        let enc = Encoding {
            centre: (1.5, 1.5),
            symmetry: 4,
        };
        let p = Pose::new(1.2, 1.3, 0.3);
        // Turned by 90° about the centre: (dx, dy) = (−0.3, −0.2) → (0.2, −0.3).
        let q = Pose::new(1.7, 1.2, 0.3 + FRAC_PI_2);
        let (a, b) = (enc.encode(p), enc.encode(q));
        for i in 0..4 {
            assert!((a[i] - b[i]).abs() < 1e-5, "{a:?} vs {b:?}");
        }
        let (d, h) = pose_error(&enc, p, q);
        assert!(d < 1e-5 && h < 1e-5, "{d} {h}");
    }

    #[test]
    fn errors_are_against_the_image_of_the_nearest_heading() {
        let enc1 = Encoding {
            centre: (1.5, 1.5),
            symmetry: 1,
        };
        let (d, h) = pose_error(&enc1, Pose::new(1.0, 1.0, 0.1), Pose::new(1.3, 1.4, -0.1));
        assert!((d - 0.5).abs() < 1e-6 && (h - 0.2).abs() < 1e-6);
        let (_, h) = pose_error(&enc1, Pose::new(1.0, 1.0, 3.1), Pose::new(1.0, 1.0, -3.1));
        assert!(
            (h - (2.0 * PI - 6.2)).abs() < 1e-5,
            "the heading error wraps: {h}"
        );
        let enc4 = Encoding {
            centre: (1.5, 1.5),
            symmetry: 4,
        };
        let (d, h) = pose_error(
            &enc4,
            Pose::new(1.7, 1.2, 0.3 + FRAC_PI_2),
            Pose::new(1.2, 1.3, 0.3),
        );
        assert!(d < 1e-5 && h < 1e-5, "{d} {h}");
        // Near the centre the heading, not the nearest position, picks the image: the
        // estimate is 1 cm off the true image and 10° off its heading.
        let (d, h) = pose_error(
            &enc4,
            Pose::new(1.51, 1.5, 0.1745),
            Pose::new(1.5, 1.5, 0.0),
        );
        assert!(
            (d - 0.01).abs() < 1e-5 && (h - 0.1745).abs() < 1e-5,
            "{d} {h}"
        );
        let (d, h) = pose_error(&enc4, Pose::new(1.5, 1.52, 1.0), Pose::new(1.5, 1.51, 0.0));
        // Heading 1.0 rad is nearest the truth turned by 90°: position (1.49, 1.5).
        assert!(
            (d - (0.01f32.powi(2) + 0.02f32.powi(2)).sqrt()).abs() < 1e-5,
            "{d}"
        );
        assert!((h - (FRAC_PI_2 - 1.0)).abs() < 1e-5, "{h}");
    }
}
