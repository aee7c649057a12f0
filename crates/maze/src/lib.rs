//! The maze crate: the maze file format (`docs/design.md`), its seven validation rules, cell
//! classes, physical walls as segments, and the topology the high level plans over —
//! junctions numbered in row-major order, doors labelled `fr4`/`fl4`/`lr4` (§4.4), and
//! the graph from each door exit to the next door, goal or dead-end (§4.2.1, §4.3).
//!
//! A [`Maze`] value is always valid: [`Maze::from_json`] and [`Maze::load`] refuse a
//! broken maze with a [`MazeError`] naming the file, the rule and the cell, and never
//! panic whatever the bytes. Nothing here knows robots or learning.

mod error;
mod file;
mod geom;
mod maze;
pub mod random;
mod topology;

pub use error::{MazeError, Rule};
pub use file::{DEFAULT_CELL_SIZE_M, MAX_INPUT_BYTES};
pub use geom::{Cell, Heading, Segment};
pub use maze::{CellClass, Goal, GoalId, MAX_SIDE, Maze, Start};
pub use topology::{
    Door, DoorId, DoorKind, DoorLabel, Edge, Exit, ParseDoorLabelError, Place, Topology,
};

#[cfg(test)]
mod tests;
