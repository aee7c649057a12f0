//! The one random start of every trial family: a pose in the frame of a corridor cell,
//! its lateral offset, heading error and distance behind the cell's centre drawn
//! uniformly within limits.

use rand::Rng;
use rand_pcg::Pcg32;
use sim::Pose;

use crate::frame::{Frame, Local};

/// Limits of a random start (each 0: exactly on the centre line / heading / centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartLimits {
    /// Largest |lateral offset|, metres.
    pub max_offset_m: f32,
    /// Largest |heading error|, radians.
    pub max_heading: f32,
    /// Largest distance behind the cell's centre, metres.
    pub max_back_m: f32,
}

/// A uniformly random pose in `frame` within `limits`. The draws are made in the order
/// offset, heading, distance back, each only if its limit is positive, so a start that
/// ignores one of them consumes no random number for it.
pub fn random_start(frame: &Frame, limits: StartLimits, rng: &mut Pcg32) -> Pose {
    let draw = |rng: &mut Pcg32, max: f32| {
        if max > 0.0 {
            rng.random_range(-max..=max)
        } else {
            0.0
        }
    };
    let x = draw(rng, limits.max_offset_m);
    let theta = draw(rng, limits.max_heading);
    let along = if limits.max_back_m > 0.0 {
        -rng.random_range(0.0..=limits.max_back_m)
    } else {
        0.0
    };
    frame.world(Local { x, along, theta })
}
