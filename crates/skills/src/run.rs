//! Straight corridor runs of a maze: the longest one is where corridor training and the
//! convergence evaluation happen (`corridor.json`, Fig. 3.5), and the supervisor reward
//! there needs to know where its dead-ends are.

use maze::{Cell, CellClass, Heading, Maze};
use sim::Pose;

use crate::frame::{Frame, Local, fold};
use crate::reward::offset_heading_reward;

/// Within this distance of a dead-end wall (robot centre to wall, metres) the
/// supervisor reward is taken in the dead-end's frame, pointing out of it, without the
/// symmetric fold: the sensors reach 30 cm, so from there on the dead-end is seen.
pub const DEAD_END_REACH_M: f32 = 0.30;

/// A maximal straight line of open cells (corridor cells, with dead-ends at its ends).
#[derive(Clone, Debug, PartialEq)]
pub struct StraightRun {
    /// The cells in axis order.
    pub cells: Vec<Cell>,
    /// The axis, from the first cell to the last.
    pub heading: Heading,
    /// The centre line, origin at the centre of the first cell.
    pub frame: Frame,
    /// Cell size, metres.
    pub cell_size: f32,
    /// A dead-end wall closes the run before its first cell.
    pub closed_start: bool,
    /// A dead-end wall closes the run after its last cell.
    pub closed_end: bool,
}

impl StraightRun {
    /// The longest straight run of the maze (ties: the first in row-major order,
    /// horizontal before vertical), or `None` if the maze has no straight cell.
    pub fn longest(maze: &Maze) -> Option<StraightRun> {
        let mut best: Option<StraightRun> = None;
        for heading in [Heading::E, Heading::S] {
            for c in maze.cells() {
                let straight = |c: Cell| {
                    matches!(maze.class(c), CellClass::Corridor | CellClass::DeadEnd)
                        && maze.is_open(c)
                        && (maze.is_open(c.step(heading))
                            || maze.is_open(c.step(heading.opposite())))
                        && !maze.is_open(c.step(heading.left()))
                        && !maze.is_open(c.step(heading.right()))
                };
                if !straight(c) || straight(c.step(heading.opposite())) {
                    continue;
                }
                let mut cells = vec![c];
                let mut cur = c;
                while straight(cur.step(heading)) {
                    cur = cur.step(heading);
                    cells.push(cur);
                }
                if best.as_ref().is_none_or(|b| cells.len() > b.cells.len()) {
                    let first = cells[0];
                    let last = cells[cells.len() - 1];
                    best = Some(StraightRun {
                        frame: Frame::through(maze, first, heading),
                        closed_start: !maze.is_open(first.step(heading.opposite())),
                        closed_end: !maze.is_open(last.step(heading)),
                        cells,
                        heading,
                        cell_size: maze.cell_size,
                    });
                }
            }
        }
        best
    }

    /// Length of the open space along the axis, metres.
    pub fn length_m(&self) -> f32 {
        self.cells.len() as f32 * self.cell_size
    }

    /// The `along` coordinate of the wall before the first cell.
    pub fn start_wall(&self) -> f32 {
        -0.5 * self.cell_size
    }

    /// The `along` coordinate of the wall after the last cell.
    pub fn end_wall(&self) -> f32 {
        self.start_wall() + self.length_m()
    }

    /// The pose's local coordinates in the frame Eq. 3.1 should judge it in: within
    /// [`DEAD_END_REACH_M`] of a dead-end wall, the frame pointing out of that
    /// dead-end (full circle); elsewhere the run's frame folded by corridor symmetry.
    #[inline]
    pub fn reward_local(&self, pose: Pose) -> Local {
        let l = self.frame.local(pose);
        if self.closed_start && l.along - self.start_wall() < DEAD_END_REACH_M {
            return l;
        }
        if self.closed_end && self.end_wall() - l.along < DEAD_END_REACH_M {
            return self.frame.reversed().local(pose);
        }
        let (x, theta) = fold(l.x, l.theta);
        Local {
            x,
            along: l.along,
            theta,
        }
    }

    /// Eq. 3.1 at the true pose, in the frame of [`StraightRun::reward_local`]: the
    /// supervisor reward source (simulation only, like the state table).
    #[inline]
    pub fn pose_reward(&self, pose: Pose) -> f32 {
        let l = self.reward_local(pose);
        offset_heading_reward(l.x, l.theta)
    }
}
