//! The state discretization of §3.2: each of the six Sharp readings becomes a level
//! 1–6 by Table 3.2, and the six levels form a base-6 number, 6⁶ = 46 656 states.
//! Also the mirror map of states (swap the ±45° and ±90° sensors) that §3.4.3 and §3.5
//! use to derive the left tables from the right ones.

use sim::SENSOR_COUNT;

/// Number of discretization levels per sensor (Table 3.2).
pub const LEVELS: usize = 6;

/// Number of states, 6⁶ (§3.2).
pub const STATES: usize = 46_656;

/// Upper edges of levels 1–5 in metres (Table 3.2: 4–6, 6–10, 10–15, 15–20, 20–25,
/// ≥ 25 cm). A reading below 4 cm (which the sensor never reports) is level 1.
pub const LEVEL_EDGES_M: [f32; LEVELS - 1] = [0.06, 0.10, 0.15, 0.20, 0.25];

/// The level (1–6) of one reading in metres, Table 3.2.
#[inline]
pub fn level(distance_m: f32) -> u8 {
    let mut l = 1;
    for &edge in &LEVEL_EDGES_M {
        if distance_m >= edge {
            l += 1;
        }
    }
    l
}

/// The six levels of a set of readings (index order of `sim::SENSOR_ANGLES`).
#[inline]
pub fn levels(readings: &[f32; SENSOR_COUNT]) -> [u8; SENSOR_COUNT] {
    let mut out = [1; SENSOR_COUNT];
    for (o, &d) in out.iter_mut().zip(readings) {
        *o = level(d);
    }
    out
}

/// The state index of six levels: `Σ (lᵢ − 1)·6^(5−i)`, sensor 0 (front) the most
/// significant digit.
#[inline]
pub fn state_of_levels(levels: &[u8; SENSOR_COUNT]) -> usize {
    levels
        .iter()
        .fold(0, |s, &l| s * LEVELS + (l.clamp(1, 6) - 1) as usize)
}

/// The state of a set of readings in metres (Table 3.2).
#[inline]
pub fn state(readings: &[f32; SENSOR_COUNT]) -> usize {
    state_of_levels(&levels(readings))
}

/// The six levels of a state index (inverse of [`state_of_levels`]); indices past the
/// last state wrap.
#[inline]
pub fn levels_of_state(state: usize) -> [u8; SENSOR_COUNT] {
    let mut out = [1; SENSOR_COUNT];
    let mut s = state % STATES;
    for o in out.iter_mut().rev() {
        *o = (s % LEVELS) as u8 + 1;
        s /= LEVELS;
    }
    out
}

/// Mirror symmetry about the robot's axis (§3.4.3): the front-left and front-right
/// sensors (1 ↔ 5) and the left and right sensors (2 ↔ 4) swap; front and back stay.
#[inline]
pub fn mirror_levels(l: &[u8; SENSOR_COUNT]) -> [u8; SENSOR_COUNT] {
    [l[0], l[5], l[4], l[3], l[2], l[1]]
}

/// The mirror image of a state (see [`mirror_levels`]).
#[inline]
pub fn mirror_state(state: usize) -> usize {
    state_of_levels(&mirror_levels(&levels_of_state(state)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn check_level(cm: f32, expect: u8) {
        assert_eq!(level(cm / 100.0), expect, "{cm} cm");
    }

    #[test]
    fn table_3_2_levels() {
        check_level(4.0, 1);
        check_level(5.99, 1);
        check_level(6.0, 2);
        check_level(9.99, 2);
        check_level(10.0, 3);
        check_level(14.9, 3);
        check_level(15.0, 4);
        check_level(19.9, 4);
        check_level(20.0, 5);
        check_level(24.9, 5);
        check_level(25.0, 6);
        check_level(30.0, 6);
    }

    #[test]
    fn states_round_trip_and_mirror_is_an_involution() {
        let mut distinct = std::collections::HashSet::new();
        for s in (0..STATES).step_by(7) {
            let l = levels_of_state(s);
            assert_eq!(state_of_levels(&l), s);
            assert_eq!(mirror_state(mirror_state(s)), s);
            distinct.insert(s);
        }
        assert_eq!(state_of_levels(&[6; 6]), STATES - 1);
        assert_eq!(state_of_levels(&[1; 6]), 0);
        // front-left 5, left 3 mirror to front-right 5, right 3.
        let s = state_of_levels(&[6, 5, 3, 6, 4, 2]);
        assert_eq!(levels_of_state(mirror_state(s)), [6, 2, 4, 6, 3, 5]);
    }

    /// The IR state of a noiseless robot in the straight corridor of `corridor.json`'s
    /// shape, `offset_m` to the left of the centre line, heading along it.
    fn corridor_state(offset_m: f32) -> usize {
        let m = maze::Maze::from_rows("corridor", &["###########", "#.........#", "###########"])
            .expect("valid maze");
        let mut sim = sim::Sim::new(&m, sim::EpuckConfig::noiseless(), 1)
            .expect("the built-in configuration passes its check");
        let (x, y) = m.cell_center(maze::Cell::new(5, 1));
        sim.set_pose(sim::Pose::new(x, y + offset_m, 0.0))
            .expect("free");
        state(sim.readings())
    }

    /// §3.5: "the robot in the centre of the corridor and up to 1 cm away result in
    /// exactly the same state" — true with the sensors on the belt at the body's edge
    /// (11.45 ± 1 cm to each side wall, one level), not with rays from the centre (15 cm,
    /// a level edge).
    #[test]
    fn centre_and_1_cm_off_give_one_state_2_cm_another() {
        let centre = corridor_state(0.0);
        for off in [-0.01, 0.01] {
            assert_eq!(corridor_state(off), centre, "{off} m off the centre line");
        }
        for off in [-0.02, 0.02] {
            assert_ne!(corridor_state(off), centre, "{off} m off the centre line");
        }
    }
}
