//! Local corridor frames: the lateral offset `x` (metres, positive toward the
//! right-hand wall), the distance `along` the corridor axis and the heading error `θ`
//! (radians, positive = turned left) that Eq. 3.1 is written in (§3.4.1), and the
//! symmetric fold of §3.4.1 (Fig. 3.6b).

use core::f32::consts::{FRAC_PI_2, PI};
use maze::{Cell, Heading, Maze};
use sim::{Pose, wrap_angle};

/// A corridor's centre line through a point, directed along an axis heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// A point of the centre line, world metres.
    pub origin: (f32, f32),
    /// The axis direction, world radians.
    pub axis: f32,
}

/// A pose expressed in a [`Frame`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// Lateral offset from the centre line, metres, positive toward the right-hand wall.
    pub x: f32,
    /// Distance along the axis from the origin, metres.
    pub along: f32,
    /// Heading relative to the axis in (−π, π], positive = turned left.
    pub theta: f32,
}

impl Frame {
    /// The frame whose centre line passes through the centre of `cell`, directed along
    /// `heading`.
    pub fn through(maze: &Maze, cell: Cell, heading: Heading) -> Frame {
        Frame {
            origin: maze.cell_center(cell),
            axis: heading.angle(),
        }
    }

    /// `pose` in this frame.
    #[inline]
    pub fn local(&self, pose: Pose) -> Local {
        let (c, s) = (libm::cosf(self.axis), libm::sinf(self.axis));
        let (dx, dy) = (pose.x - self.origin.0, pose.y - self.origin.1);
        Local {
            x: dx * s - dy * c,
            along: dx * c + dy * s,
            theta: wrap_angle(pose.theta - self.axis),
        }
    }

    /// The world pose of a local pose.
    #[inline]
    pub fn world(&self, l: Local) -> Pose {
        let (c, s) = (libm::cosf(self.axis), libm::sinf(self.axis));
        // along·u + x·r with u = (c, s), r = (s, −c).
        Pose::new(
            self.origin.0 + l.along * c + l.x * s,
            self.origin.1 + l.along * s - l.x * c,
            wrap_angle(self.axis + l.theta),
        )
    }

    /// The same centre line directed the other way.
    pub fn reversed(&self) -> Frame {
        Frame {
            origin: self.origin,
            axis: wrap_angle(self.axis + PI),
        }
    }
}

/// Corridor symmetry (§3.4.1, Fig. 3.6b): a pose turned more than 90° from the axis is
/// the pose facing the other way, so θ is folded into [−90°, 90°] — and the lateral
/// offset changes sign, because the right-hand wall becomes the left-hand one (the
/// mirror convention of docs/design.md, Units and frames).
#[inline]
pub fn fold(x: f32, theta: f32) -> (f32, f32) {
    if theta > FRAC_PI_2 {
        (-x, theta - PI)
    } else if theta < -FRAC_PI_2 {
        (-x, theta + PI)
    } else {
        (x, theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn check_local(axis: f32, pose: (f32, f32, f32), expect: (f32, f32, f32)) {
        let f = Frame {
            origin: (1.0, 2.0),
            axis,
        };
        let l = f.local(Pose::new(pose.0, pose.1, pose.2));
        assert!(
            (l.x - expect.0).abs() < 1e-5 && (l.along - expect.1).abs() < 1e-5,
            "{l:?}"
        );
        assert!((l.theta - expect.2).abs() < 1e-5, "{l:?}");
        let back = f.world(l);
        assert!((back.x - pose.0).abs() < 1e-5 && (back.y - pose.1).abs() < 1e-5);
    }

    #[test]
    fn local_coordinates() {
        // Heading east: the right-hand wall is south, so 5 cm south is x = +0.05.
        check_local(0.0, (1.2, 1.95, 0.1), (0.05, 0.2, 0.1));
        // Heading north: the right-hand wall is east.
        check_local(FRAC_PI_2, (1.05, 2.3, FRAC_PI_2), (0.05, 0.3, 0.0));
        // Heading west: the right-hand wall is north.
        check_local(PI, (0.9, 2.05, PI - 0.2), (0.05, 0.1, -0.2));
    }

    #[test]
    fn fold_flips_the_lateral_sign() {
        // Fig. 3.6b's pair, done by the geometry: 7 cm left of the centre heading 160° is,
        // seen facing the other way, 7 cm right of it turned 20° to the right (the
        // figure's caption prints the heading as +20°; rotating the pose by 180° gives
        // −20°, and both poses move away from the centre).
        let (x, t) = fold(-0.07, 160f32.to_radians());
        assert!(
            (x - 0.07).abs() < 1e-6 && (t + 20f32.to_radians()).abs() < 1e-5,
            "{x} {t}"
        );
        let (x, t) = fold(0.03, -170f32.to_radians());
        assert!((x + 0.03).abs() < 1e-6 && (t - 10f32.to_radians()).abs() < 1e-5);
        assert_eq!(fold(0.02, 0.5), (0.02, 0.5));
    }
}
