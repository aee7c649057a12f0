//! Grid cells, compass headings and wall segments: the small value types every other
//! part of the crate (and the simulator) speaks in. Cells are `(col, row)` with row 0
//! the north line; headings follow the world frame (E = 0, N = π/2,
//! counter-clockwise).

use std::fmt;

/// A grid cell, `rows[row][col]` in the maze file. Row 0 is the top (north) line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, 0-based, growing east.
    pub col: i32,
    /// Row, 0-based, growing south.
    pub row: i32,
}

impl Cell {
    /// The cell at `(col, row)`.
    pub const fn new(col: i32, row: i32) -> Cell {
        Cell { col, row }
    }

    /// The neighbouring cell one step along `heading`.
    pub fn step(self, heading: Heading) -> Cell {
        let (dc, dr) = heading.delta();
        Cell {
            col: self.col + dc,
            row: self.row + dr,
        }
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(col {}, row {})", self.col, self.row)
    }
}

/// A compass heading of the robot in the world frame (x east, y north).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Heading {
    /// East, θ = 0.
    E,
    /// North, θ = π/2.
    N,
    /// West, θ = π.
    W,
    /// South, θ = −π/2.
    S,
}

impl Heading {
    /// All four headings, counter-clockwise from east.
    pub const ALL: [Heading; 4] = [Heading::E, Heading::N, Heading::W, Heading::S];

    /// The world-frame angle θ in radians: E = 0, N = π/2, W = π, S = −π/2.
    pub fn angle(self) -> f32 {
        use std::f32::consts::{FRAC_PI_2, PI};
        match self {
            Heading::E => 0.0,
            Heading::N => FRAC_PI_2,
            Heading::W => PI,
            Heading::S => -FRAC_PI_2,
        }
    }

    /// The heading pointing the other way.
    pub fn opposite(self) -> Heading {
        match self {
            Heading::E => Heading::W,
            Heading::N => Heading::S,
            Heading::W => Heading::E,
            Heading::S => Heading::N,
        }
    }

    /// The heading after a 90° turn to the left (counter-clockwise).
    pub fn left(self) -> Heading {
        match self {
            Heading::E => Heading::N,
            Heading::N => Heading::W,
            Heading::W => Heading::S,
            Heading::S => Heading::E,
        }
    }

    /// The heading after a 90° turn to the right (clockwise).
    pub fn right(self) -> Heading {
        self.left().opposite()
    }

    /// One step along the heading as `(dcol, drow)`; north is `drow = −1`.
    pub fn delta(self) -> (i32, i32) {
        match self {
            Heading::E => (1, 0),
            Heading::N => (0, -1),
            Heading::W => (-1, 0),
            Heading::S => (0, 1),
        }
    }

    /// The one-letter name used in maze files: `"E"`, `"N"`, `"W"`, `"S"`.
    pub fn letter(self) -> &'static str {
        match self {
            Heading::E => "E",
            Heading::N => "N",
            Heading::W => "W",
            Heading::S => "S",
        }
    }

    /// Parses a one-letter heading name (`"E"`, `"N"`, `"W"`, `"S"`).
    pub fn from_letter(s: &str) -> Option<Heading> {
        match s {
            "E" => Some(Heading::E),
            "N" => Some(Heading::N),
            "W" => Some(Heading::W),
            "S" => Some(Heading::S),
            _ => None,
        }
    }
}

impl fmt::Display for Heading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.letter())
    }
}

/// A straight piece of wall in world metres, from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// One end `(x, y)`.
    pub a: (f32, f32),
    /// The other end `(x, y)`.
    pub b: (f32, f32),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_compose() {
        for h in Heading::ALL {
            assert_eq!(h.left().right(), h);
            assert_eq!(h.left().left(), h.opposite());
            assert_eq!(h.opposite().opposite(), h);
            let (dc, dr) = h.delta();
            let (oc, or) = h.opposite().delta();
            assert_eq!((dc + oc, dr + or), (0, 0));
            assert_eq!(Heading::from_letter(h.letter()), Some(h));
        }
        // North is up the page (row − 1), and left of east is north.
        assert_eq!(Heading::N.delta(), (0, -1));
        assert_eq!(Heading::E.left(), Heading::N);
        assert_eq!(Cell::new(3, 4).to_string(), "(col 3, row 4)");
    }

    #[test]
    fn angles_match_world_frame() {
        for h in Heading::ALL {
            let (dc, dr) = h.delta();
            // World y grows north, i.e. against the row index.
            let (x, y) = (dc as f32, -dr as f32);
            let a = h.angle();
            assert!(
                (a.cos() - x).abs() < 1e-6 && (a.sin() - y).abs() < 1e-6,
                "{h}"
            );
        }
    }
}
