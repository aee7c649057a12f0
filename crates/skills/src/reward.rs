//! The corridor reward of §3.4.1: Eq. 3.1 over the robot's lateral offset and heading,
//! and the state reward table filled from it by sweeping the robot over corridor and
//! dead-end poses with the supervisor (§3.4, "a state's reward is the mean over the
//! poses that produce it; states never produced get a low constant").

use core::f32::consts::PI;

use maze::Maze;
use sim::{EpuckConfig, Pose, Sim};

use crate::discretize::{self, STATES};
use crate::frame::{Frame, Local, fold};

/// Eq. 3.1: the corridor reward at lateral offset `x` (metres, positive toward the
/// right-hand wall) and heading error `theta` (radians, positive = turned left).
/// Heading toward the centre (or centred) earns `−400(4x² + 0.02θ²) + 15`, heading
/// away `−400(4x² + 0.03θ²) − 10`.
#[inline]
pub fn offset_heading_reward(x: f32, theta: f32) -> f32 {
    if (x >= 0.0 && theta >= 0.0) || (x <= 0.0 && theta <= 0.0) {
        -400.0 * (4.0 * x * x + 0.02 * theta * theta) + 15.0
    } else {
        -400.0 * (4.0 * x * x + 0.03 * theta * theta) - 10.0
    }
}

/// Eq. 3.1 with a centre band (beyond the thesis): within `band` metres of the centre
/// line the robot counts as centred and earns the first branch whatever the sign of its
/// heading; outside, Eq. 3.1 as written. The sensors cannot tell such offsets apart
/// (§3.5: the centre and up to 1 cm off it give one state), so Eq. 3.1's switch between
/// +15 and −10 there is noise to the learner, and it pays weaving (always turned toward
/// the centre line) above driving straight along it. `band == 0` is Eq. 3.1.
#[inline]
pub fn banded_offset_heading_reward(x: f32, theta: f32, band: f32) -> f32 {
    if x.abs() < band {
        -400.0 * (4.0 * x * x + 0.02 * theta * theta) + 15.0
    } else {
        offset_heading_reward(x, theta)
    }
}

/// Eq. 3.1 of a local pose in a plain corridor, folded by symmetry (§3.4.1).
#[inline]
pub fn corridor_reward(l: Local) -> f32 {
    let (x, t) = fold(l.x, l.theta);
    offset_heading_reward(x, t)
}

/// How the reward table is filled (§3.4.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewardTableConfig {
    /// Lateral offsets swept, metres: `−max..=max` (11 cm, §3.4.1).
    pub max_offset_m: f32,
    /// Offset step, metres (1 cm).
    pub offset_step_m: f32,
    /// Heading step, degrees (1°, over −180…180°).
    pub heading_step_deg: f32,
    /// Distances of the robot centre from the dead-end wall behind it, metres, swept
    /// `min..=max` (Fig. 3.6a).
    pub dead_end_min_m: f32,
    /// See `dead_end_min_m`.
    pub dead_end_max_m: f32,
    /// Step of the dead-end distances, metres.
    pub dead_end_step_m: f32,
    /// The reward of states no pose produced ("a very low reward", §3.4.1): below the
    /// minimum of Eq. 3.1 over the swept poses (≈ −148).
    pub unseen: f32,
}

impl Default for RewardTableConfig {
    fn default() -> Self {
        RewardTableConfig {
            max_offset_m: 0.11,
            offset_step_m: 0.01,
            heading_step_deg: 1.0,
            dead_end_min_m: 0.04,
            dead_end_max_m: 0.40,
            dead_end_step_m: 0.01,
            unseen: -150.0,
        }
    }
}

/// The state reward table (§3.4): one reward per state.
#[derive(Clone, Debug, PartialEq)]
pub struct RewardTable {
    /// Reward per state.
    pub rewards: Vec<f32>,
    /// Whether some swept pose produced the state.
    pub filled: Vec<bool>,
    /// States produced by corridor poses.
    pub corridor_states: usize,
    /// States produced only by dead-end poses.
    pub dead_end_states: usize,
    /// Dead-end poses left out because they give a state a corridor pose gives too.
    pub dead_end_poses_skipped: usize,
}

/// The synthetic corridor the table is filled in: 11 cells between two dead-ends.
const SWEEP_ROWS: [&str; 3] = ["#############", "#...........#", "#############"];

impl RewardTable {
    /// Fills the table with the noiseless simulator (§3.4.1).
    pub fn fill(cfg: &RewardTableConfig) -> RewardTable {
        // The rows are a valid maze by construction; an error here is a bug in this file.
        let maze = Maze::from_rows("reward-sweep", &SWEEP_ROWS)
            .expect("the reward sweep corridor is a valid maze");
        let mut sim = Sim::new(&maze, EpuckConfig::noiseless(), 0)
            .expect("the built-in configuration passes its check");
        let s = maze.cell_size;
        let (cx, cy) = maze.cell_center(maze::Cell::new(6, 1));
        let mut sum = vec![0f64; STATES];
        let mut count = vec![0u32; STATES];
        let offsets = steps(-cfg.max_offset_m, cfg.max_offset_m, cfg.offset_step_m);
        let headings = steps(-180.0, 180.0, cfg.heading_step_deg);
        // Corridor poses, in the middle of the corridor, far from both dead-ends.
        let mid = Frame {
            origin: (cx, cy),
            axis: 0.0,
        };
        for &x in &offsets {
            for &deg in &headings {
                let l = Local {
                    x,
                    along: 0.0,
                    theta: deg.to_radians(),
                };
                if let Some(st) = state_at(&mut sim, mid.world(l)) {
                    sum[st] += corridor_reward(l) as f64;
                    count[st] += 1;
                }
            }
        }
        let corridor_states = count.iter().filter(|&&c| c > 0).count();
        let in_corridor: Vec<bool> = count.iter().map(|&c| c > 0).collect();
        // Dead-end poses: the west dead-end wall behind, the frame pointing east (out of
        // the dead-end); no symmetry, the full circle counts (Fig. 3.6a).
        let wall_x = s; // west wall of cell (1, 1)
        let de = Frame {
            origin: (wall_x, cy),
            axis: 0.0,
        };
        let mut skipped = 0;
        for &d in &steps(cfg.dead_end_min_m, cfg.dead_end_max_m, cfg.dead_end_step_m) {
            for &x in &offsets {
                for &deg in &headings {
                    let l = Local {
                        x,
                        along: d,
                        theta: deg.to_radians(),
                    };
                    if let Some(st) = state_at(&mut sim, de.world(l)) {
                        if in_corridor[st] {
                            skipped += 1;
                            continue;
                        }
                        sum[st] += offset_heading_reward(l.x, l.theta) as f64;
                        count[st] += 1;
                    }
                }
            }
        }
        let filled: Vec<bool> = count.iter().map(|&c| c > 0).collect();
        let rewards = sum
            .iter()
            .zip(&count)
            .map(|(&s, &c)| {
                if c > 0 {
                    (s / c as f64) as f32
                } else {
                    cfg.unseen
                }
            })
            .collect();
        let total = filled.iter().filter(|&&f| f).count();
        RewardTable {
            rewards,
            filled,
            corridor_states,
            dead_end_states: total - corridor_states,
            dead_end_poses_skipped: skipped,
        }
    }

    /// The reward of a state.
    #[inline]
    pub fn get(&self, state: usize) -> f32 {
        self.rewards.get(state).copied().unwrap_or(f32::MIN)
    }

    /// How many states some pose produced (the thesis: about 3 700 of 46 656).
    pub fn filled_count(&self) -> usize {
        self.filled.iter().filter(|&&f| f).count()
    }
}

/// The discretized state the noiseless robot sees at `pose`, or `None` if it does not
/// fit there.
pub(crate) fn state_at(sim: &mut Sim, pose: Pose) -> Option<usize> {
    sim.set_pose(pose).ok()?;
    Some(discretize::state(sim.readings()))
}

/// `from..=to` by `step`, computed by index so rounding does not drift.
pub(crate) fn steps(from: f32, to: f32, step: f32) -> Vec<f32> {
    if step.is_nan() || step <= 0.0 || to < from {
        return vec![from];
    }
    let n = libm::roundf((to - from) / step) as usize;
    (0..=n).map(|i| from + i as f32 * step).collect()
}

/// The largest heading error the sweep reaches, for documentation: ±π.
pub const HEADING_RANGE: f32 = PI;

#[cfg(test)]
mod tests {
    use super::*;

    /// Within the band the sign of the heading no longer decides the branch: a robot
    /// 5 mm off the line and turned 0.05 rad away earns what it earns turned toward it;
    /// outside the band, and with no band, Eq. 3.1 as written.
    #[test]
    fn the_centre_band_pays_the_centred_branch_inside_it_only() {
        let (x, t) = (0.005, 0.05);
        assert!(offset_heading_reward(x, -t) < 0.0 && offset_heading_reward(x, t) > 0.0);
        assert_eq!(
            banded_offset_heading_reward(x, -t, 0.01),
            offset_heading_reward(x, t)
        );
        for (x, t) in [(0.005, -0.05), (0.02, -0.05), (-0.03, 0.1), (0.0, 0.2)] {
            assert_eq!(
                banded_offset_heading_reward(x, t, 0.0),
                offset_heading_reward(x, t)
            );
        }
        assert_eq!(
            banded_offset_heading_reward(0.02, -0.05, 0.01),
            offset_heading_reward(0.02, -0.05)
        );
    }

    #[test]
    fn offset_heading_reward_shape() {
        // Centred and aligned is the best reward.
        assert_eq!(offset_heading_reward(0.0, 0.0), 15.0);
        // Heading toward the centre beats heading away at the same offset.
        assert!(offset_heading_reward(0.05, 0.2) > offset_heading_reward(0.05, -0.2));
        assert!(offset_heading_reward(-0.05, -0.2) > offset_heading_reward(-0.05, 0.2));
        // The offset matters more than the heading.
        assert!(offset_heading_reward(0.10, 0.0) < offset_heading_reward(0.0, 0.3));
        // Symmetric under (x, θ) → (−x, −θ).
        assert_eq!(
            offset_heading_reward(0.03, -0.1),
            offset_heading_reward(-0.03, 0.1)
        );
    }

    #[test]
    fn steps_are_inclusive() {
        assert_eq!(steps(-0.11, 0.11, 0.01).len(), 23);
        assert_eq!(steps(-180.0, 180.0, 1.0).len(), 361);
    }
}
