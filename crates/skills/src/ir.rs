//! The IR-state predicates of skill switching (§4.1): what the six Table 3.2 levels say
//! about the robot's surroundings — a corridor, an open side, a corner ahead, a dead end,
//! the way out of one. The sensors are named by their index (ARCHITECTURE: counter-
//! clockwise from the front) and the levels by what they mean.

use maze::Exit;

/// The front sensor (0°).
pub const FRONT: usize = 0;
/// The front-left sensor (+45°).
pub const FRONT_LEFT: usize = 1;
/// The left sensor (+90°).
pub const LEFT: usize = 2;
/// The back sensor (180°).
pub const BACK: usize = 3;
/// The right sensor (−90°).
pub const RIGHT: usize = 4;
/// The front-right sensor (−45°).
pub const FRONT_RIGHT: usize = 5;

/// Table 3.2's level 3, `10 ≤ d < 15 cm`: at or below it, a wall within 15 cm.
pub const WITHIN_15_CM: u8 = 3;
/// Table 3.2's level 4, `15 ≤ d < 20 cm`: at or below it, a wall within 20 cm.
pub const WITHIN_20_CM: u8 = 4;

/// Table 3.2's last level, `d ≥ 25 cm`: nothing seen near.
pub const OPEN: u8 = 6;
/// The highest level that still means a wall near: 5, `20 ≤ d < 25 cm`.
pub const NEAR: u8 = 5;

/// A level that sees a wall within 25 cm.
#[inline]
pub fn wall(level: u8) -> bool {
    level <= NEAR
}

/// A level that sees nothing within 25 cm.
#[inline]
pub fn open(level: u8) -> bool {
    level >= OPEN
}

/// Nothing within 20 cm ahead (the front level [`NEAR`] or more): a control step forward,
/// under 3 mm at full speed, is safe. The dither break's test
/// ([`crate::DriverConfig::dither_break`]).
#[inline]
pub fn clear_ahead(lv: &[u8; 6]) -> bool {
    lv[FRONT] >= NEAR
}

/// The IR state of a corridor: the side sensors (±90°) and the diagonal ones (±45°) all
/// see a wall within 25 cm. (With the side sensors alone, a robot half-way through a
/// turn in a junction, its side rays on the junction's corners, looks like a corridor
/// and would hand over to the forward table too early.)
#[inline]
pub fn is_corridor(lv: &[u8; 6]) -> bool {
    wall(lv[FRONT_LEFT]) && wall(lv[LEFT]) && wall(lv[RIGHT]) && wall(lv[FRONT_RIGHT])
}

/// The IR state of a junction (or corner) around the robot: a side sensor (±90°) open,
/// nothing within 25 cm. A robot merely turned 10° in a corridor has a diagonal ray
/// open but both side rays on the walls, so this does not fire there (the negation of
/// [`is_corridor`] would, and a door skill would end in the approach cell).
#[inline]
pub fn is_side_open(lv: &[u8; 6]) -> bool {
    open(lv[LEFT]) || open(lv[RIGHT])
}

/// The IR state of a corner ahead turning to `side` (Left or Right): a wall ahead at or
/// below `front_level`, the `side` sensor open (level 6), the other side a wall, and the
/// corridor the robot came along open behind it (level 6). Without the last condition a
/// robot turning round in a dead-end looks like a corner half-way (one side looking out
/// of the dead-end, the other at its end wall) and the corner table would take over and
/// drive it into the side wall.
#[inline]
pub fn is_corner(lv: &[u8; 6], side: Exit, front_level: u8) -> bool {
    let (open, wall) = match side {
        Exit::Right => (lv[RIGHT], lv[LEFT]),
        _ => (lv[LEFT], lv[RIGHT]),
    };
    lv[FRONT] <= front_level && self::open(open) && self::wall(wall) && self::open(lv[BACK])
}

/// The IR state of a dead end ahead: the front, both diagonal (±45°) and both side
/// (±90°) sensors see a wall within 25 cm. A straight corridor never gives it (a heading
/// that brings the front ray within 25 cm of a side wall leaves a diagonal or a side ray
/// looking along the corridor), nor does a corner or a junction (a side open).
#[inline]
pub fn is_dead_end(lv: &[u8; 6]) -> bool {
    wall(lv[FRONT]) && is_corridor(lv)
}

/// The IR state of the end of a short stub met at an angle: a wall ahead within 15 cm,
/// both diagonals on walls within 20 cm and a side on a wall (the other side may look
/// back out of the stub). A door skill that has turned into a one-cell stub meets it
/// before [`is_dead_end`], which asks for both sides.
#[inline]
pub fn is_stub_end(lv: &[u8; 6]) -> bool {
    lv[FRONT] <= WITHIN_15_CM
        && lv[FRONT_LEFT] <= WITHIN_20_CM
        && lv[FRONT_RIGHT] <= WITHIN_20_CM
        && (wall(lv[LEFT]) || wall(lv[RIGHT]))
}

/// The IR state that ends a turnaround: nothing ahead within 25 cm, and either a
/// corridor around ([`is_corridor`]: the robot faces down the corridor out of a long
/// dead end) or both diagonals open (it looks out of a short stub into the junction
/// beyond; in a corridor both diagonals are never open at once). A stub that ends at
/// a corner hands over to the corner skill instead ([`is_corner`]).
#[inline]
pub fn is_way_out(lv: &[u8; 6]) -> bool {
    open(lv[FRONT]) && (is_corridor(lv) || (open(lv[FRONT_LEFT]) && open(lv[FRONT_RIGHT])))
}

/// The IR state of a robot facing out of a dead end: nothing ahead, walls on both sides.
#[inline]
pub fn is_facing_out(lv: &[u8; 6]) -> bool {
    open(lv[FRONT]) && wall(lv[LEFT]) && wall(lv[RIGHT])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn check_corridor(lv: [u8; 6], expect: bool) {
        assert_eq!(is_corridor(&lv), expect, "{lv:?}");
    }

    /// Table 3.2: a wall 20–25 cm ahead (level 5) still leaves room for a step forward,
    /// one at 15–20 cm (level 4) does not; the other sensors do not matter.
    #[test]
    fn clear_ahead_from_20_cm() {
        let at = |front_m: f32| [crate::discretize::level(front_m), 3, 3, 3, 3, 3];
        assert!(clear_ahead(&at(0.30)));
        assert!(clear_ahead(&at(0.21)));
        assert!(!clear_ahead(&at(0.19)));
        assert!(!clear_ahead(&at(0.05)));
    }

    #[test]
    fn corridor_ir_state() {
        check_corridor([6, 5, 4, 6, 3, 5], true);
        check_corridor([6, 5, 4, 6, 6, 6], false);
        check_corridor([6, 6, 6, 6, 3, 5], false);
        check_corridor([3, 5, 5, 4, 5, 5], true);
        // Half-way through a right turn in a junction: side rays on its corners.
        check_corridor([6, 6, 5, 6, 3, 6], false);
    }

    #[track_caller]
    fn check_corner(lv: [u8; 6], side: Exit, expect: bool) {
        assert_eq!(is_corner(&lv, side, 5), expect, "{lv:?} {side:?}");
    }

    #[test]
    fn corner_ir_state() {
        // Wall ahead at 20–25 cm, right open, left wall: a right corner.
        check_corner([5, 5, 4, 6, 6, 6], Exit::Right, true);
        check_corner([5, 5, 4, 6, 6, 6], Exit::Left, false);
        check_corner([5, 6, 6, 6, 4, 5], Exit::Left, true);
        // Nothing ahead: not a corner yet.
        check_corner([6, 5, 4, 6, 6, 6], Exit::Right, false);
        // Both sides open (a Left-Right door): not a corner.
        check_corner([4, 6, 6, 6, 6, 6], Exit::Right, false);
        // Turned 90° in a dead-end: a wall behind too, not a corner.
        check_corner([3, 3, 2, 3, 6, 5], Exit::Right, false);
    }

    #[track_caller]
    fn check_dead_end(lv: [u8; 6], dead_end: bool, way_out: bool) {
        assert_eq!(
            (is_dead_end(&lv), is_way_out(&lv)),
            (dead_end, way_out),
            "{lv:?}"
        );
    }

    #[test]
    fn dead_end_and_way_out_ir_states() {
        // Walls ahead, on both diagonals and both sides: a dead end.
        check_dead_end([5, 5, 4, 6, 4, 5], true, false);
        check_dead_end([3, 4, 4, 5, 4, 4], true, false);
        // A corner (one side open) and the end of a T-junction's stem (both open).
        check_dead_end([5, 5, 4, 6, 6, 6], false, false);
        check_dead_end([4, 6, 6, 6, 6, 6], false, false);
        // Down a corridor: the way out of a long dead end, not a dead end.
        check_dead_end([6, 5, 4, 5, 4, 5], false, true);
        // Looking out of a one-cell stub into the junction: both diagonals open.
        check_dead_end([6, 6, 5, 4, 6, 6], false, true);
        // Half-way round, one diagonal on the side wall: neither.
        check_dead_end([6, 6, 6, 6, 3, 3], false, false);
    }

    #[test]
    fn stub_end_ir_state() {
        // Turned into a one-cell stub at an angle (traced: `doorfails` on stubs.json's
        // door fl4): the end wall and both diagonals near, the left looking back out.
        assert!(is_stub_end(&[3, 3, 6, 4, 4, 4]));
        // A dead end straight ahead is one too.
        assert!(is_stub_end(&[3, 4, 4, 6, 4, 4]));
        // The top wall of a T-junction met from its stem: both sides open.
        assert!(!is_stub_end(&[3, 4, 6, 6, 6, 4]));
        // The end wall still 15 cm away or more, or a diagonal looking along a corridor.
        assert!(!is_stub_end(&[4, 3, 6, 4, 4, 4]));
        assert!(!is_stub_end(&[3, 3, 6, 4, 4, 5]));
    }
}
