//! The nine wheel-speed actions of Table 3.3, shared by every low-level table, and
//! their mirror map (left ↔ right).

/// Number of actions (Table 3.3).
pub const ACTIONS: usize = 9;

/// One of the nine actions of Table 3.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Action {
    /// Front (2, 2).
    F,
    /// Light left (1.5, 2).
    LL,
    /// Light right (2, 1.5).
    LR,
    /// Mid left (1, 2).
    ML,
    /// Mid right (2, 1).
    MR,
    /// Left (0, 2).
    L,
    /// Right (2, 0).
    R,
    /// Hard left (−2, 2).
    HL,
    /// Hard right (2, −2).
    HR,
}

impl Action {
    /// All actions in table-column order.
    pub const ALL: [Action; ACTIONS] = [
        Action::F,
        Action::LL,
        Action::LR,
        Action::ML,
        Action::MR,
        Action::L,
        Action::R,
        Action::HL,
        Action::HR,
    ];

    /// The action of a table column (columns past 8 wrap).
    pub fn from_index(a: usize) -> Action {
        Action::ALL[a % ACTIONS]
    }

    /// The table column.
    pub fn index(self) -> usize {
        self as usize
    }

    /// `(left, right)` wheel speeds in rad/s, Table 3.3.
    pub fn wheel_speeds(self) -> (f32, f32) {
        match self {
            Action::F => (2.0, 2.0),
            Action::LL => (1.5, 2.0),
            Action::LR => (2.0, 1.5),
            Action::ML => (1.0, 2.0),
            Action::MR => (2.0, 1.0),
            Action::L => (0.0, 2.0),
            Action::R => (2.0, 0.0),
            Action::HL => (-2.0, 2.0),
            Action::HR => (2.0, -2.0),
        }
    }

    /// The mirror action (wheel speeds swapped), §3.4.3.
    pub fn mirror(self) -> Action {
        match self {
            Action::F => Action::F,
            Action::LL => Action::LR,
            Action::LR => Action::LL,
            Action::ML => Action::MR,
            Action::MR => Action::ML,
            Action::L => Action::R,
            Action::R => Action::L,
            Action::HL => Action::HR,
            Action::HR => Action::HL,
        }
    }

    /// The short name of Table 3.3 (`"F"`, `"LL"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Action::F => "F",
            Action::LL => "LL",
            Action::LR => "LR",
            Action::ML => "ML",
            Action::MR => "MR",
            Action::L => "L",
            Action::R => "R",
            Action::HL => "HL",
            Action::HR => "HR",
        }
    }
}

/// The mirror of a table column.
#[inline]
pub fn mirror_action(a: usize) -> usize {
    Action::from_index(a).mirror().index()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_swaps_wheels() {
        for a in Action::ALL {
            let (l, r) = a.wheel_speeds();
            assert_eq!(a.mirror().wheel_speeds(), (r, l), "{}", a.name());
            assert_eq!(a.mirror().mirror(), a);
            assert_eq!(Action::from_index(a.index()), a);
        }
    }
}
