//! The maze as the high level sees it (§4.2.1, §4.4): T-junctions numbered 1, 2, … in
//! row-major order, three doors per junction labelled `frX`, `flX`, `lrX` by the two
//! exits they offer relative to the arrival heading, and the graph: from each door
//! and exit, the first door, goal or dead-end the corridor leads to and its length.
//!
//! Walks follow corridor centre lines; a walk's length is the number of cell-to-cell
//! moves times the cell size (a corner counts as one cell, like a straight one). A goal
//! passed on the way is a stop (the robot recognises goals as it passes, §4.3); so is a
//! dead-end, where the physical robot would turn around. Blocked cells are ignored.

use std::fmt;
use std::str::FromStr;

use crate::maze::{CellClass, Goal, Grid};
use crate::{Cell, GoalId, Heading};

/// The kind of a door: the two exits it offers relative to the arrival heading (§4.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DoorKind {
    /// Forward or right (`fr`).
    Fr,
    /// Forward or left (`fl`).
    Fl,
    /// Left or right (`lr`).
    Lr,
}

impl DoorKind {
    /// The three kinds, in the order doors of a junction are listed.
    pub const ALL: [DoorKind; 3] = [DoorKind::Fr, DoorKind::Fl, DoorKind::Lr];

    /// The two exits, in the order `forward`, `left`, `right` where present.
    pub fn exits(self) -> [Exit; 2] {
        match self {
            DoorKind::Fr => [Exit::Forward, Exit::Right],
            DoorKind::Fl => [Exit::Forward, Exit::Left],
            DoorKind::Lr => [Exit::Left, Exit::Right],
        }
    }

    /// `"fr"`, `"fl"` or `"lr"`.
    pub fn prefix(self) -> &'static str {
        match self {
            DoorKind::Fr => "fr",
            DoorKind::Fl => "fl",
            DoorKind::Lr => "lr",
        }
    }

    fn index(self) -> usize {
        match self {
            DoorKind::Fr => 0,
            DoorKind::Fl => 1,
            DoorKind::Lr => 2,
        }
    }
}

/// A door, by its index in [`Topology::doors`]: the one way every crate names a door
/// (its label is for people). A door id and a goal id ([`crate::GoalId`]) are different
/// types so that one cannot be passed for the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DoorId(pub usize);

impl std::ops::Index<DoorId> for [Door] {
    type Output = Door;
    fn index(&self, id: DoorId) -> &Door {
        &self[id.0]
    }
}

/// A door's name (§4.4): kind and junction number, shown as `fr4`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DoorLabel {
    /// Which two exits the door offers.
    pub kind: DoorKind,
    /// The junction number, 1-based.
    pub junction: u32,
}

impl fmt::Display for DoorLabel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.kind.prefix(), self.junction)
    }
}

/// A string that is not a door label like `fr4`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0:?} is not a door label (fr, fl or lr followed by a junction number from 1, e.g. fr4)")]
pub struct ParseDoorLabelError(pub String);

impl FromStr for DoorLabel {
    type Err = ParseDoorLabelError;
    fn from_str(s: &str) -> Result<DoorLabel, ParseDoorLabelError> {
        let bad = || ParseDoorLabelError(s.to_string());
        let (prefix, number) = (s.get(..2).ok_or_else(bad)?, s.get(2..).ok_or_else(bad)?);
        let kind = DoorKind::ALL
            .into_iter()
            .find(|k| k.prefix().eq_ignore_ascii_case(prefix))
            .ok_or_else(bad)?;
        if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        let junction: u32 = number.parse().map_err(|_| bad())?;
        if junction == 0 {
            return Err(bad());
        }
        Ok(DoorLabel { kind, junction })
    }
}

/// A high-level exit from a door, relative to the arrival heading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Exit {
    /// Straight on.
    Forward,
    /// Turn left.
    Left,
    /// Turn right.
    Right,
}

impl Exit {
    /// The heading the robot leaves with, having arrived with `arrival`.
    pub fn heading(self, arrival: Heading) -> Heading {
        match self {
            Exit::Forward => arrival,
            Exit::Left => arrival.left(),
            Exit::Right => arrival.right(),
        }
    }

    /// `"forward"`, `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Exit::Forward => "forward",
            Exit::Left => "left",
            Exit::Right => "right",
        }
    }
}

/// A door: the place in front of a junction the robot reaches from one open side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Door {
    /// Its label, e.g. `fr4`.
    pub label: DoorLabel,
    /// The junction cell.
    pub junction: Cell,
    /// The open neighbour cell the robot arrives from.
    pub approach: Cell,
    /// The robot's heading on arrival (from `approach` into `junction`).
    pub heading: Heading,
}

/// Where a walk along the corridors stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// A door.
    Door(DoorId),
    /// A goal, and the heading the robot faces there.
    Goal(GoalId, Heading),
    /// A dead-end cell.
    DeadEnd(Cell),
}

/// A walk from a door exit (or a corridor cell) to the next [`Place`].
#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    /// Where it stops.
    pub to: Place,
    /// Corridor length in metres: cell-to-cell moves × cell size.
    pub length_m: f32,
    /// The cells walked, first (the junction or start cell) to last, for drawing.
    pub cells: Vec<Cell>,
}

/// The edge returned for a door index that does not exist.
static NOWHERE: Edge = Edge {
    to: Place::DeadEnd(Cell::new(-1, -1)),
    length_m: 0.0,
    cells: Vec::new(),
};

/// Junctions, doors and the door graph of a maze (blocks ignored).
#[derive(Clone, Debug)]
pub struct Topology {
    grid: Grid,
    cell_size: f32,
    goal_cells: Vec<Cell>,
    junctions: Vec<Cell>,
    /// Junction index (0-based) per grid cell.
    junction_of: Vec<Option<u32>>,
    doors: Vec<Door>,
    /// Per door, the edges of its two exits in [`DoorKind::exits`] order.
    edges: Vec<[Edge; 2]>,
    /// Per door, the zero-length edge for an exit it does not offer.
    stay: Vec<Edge>,
}

impl Topology {
    pub(crate) fn build(grid: &Grid, cell_size: f32, goals: &[Goal]) -> Topology {
        let junctions: Vec<Cell> = grid
            .cells()
            .filter(|&c| grid.class(c) == CellClass::Junction)
            .collect();
        let mut junction_of = vec![None; (grid.cols * grid.rows) as usize];
        let mut doors = Vec::with_capacity(3 * junctions.len());
        for (j, &cell) in junctions.iter().enumerate() {
            if let Some(i) = grid.index(cell) {
                junction_of[i] = Some(j as u32);
            }
            let mut three: [Option<Door>; 3] = [None; 3];
            for side in Heading::ALL {
                let approach = cell.step(side);
                if !grid.is_open(approach) {
                    continue;
                }
                let heading = side.opposite();
                let open = |h: Heading| grid.is_open(cell.step(h));
                let kind = if !open(heading.left()) {
                    DoorKind::Fr
                } else if !open(heading.right()) {
                    DoorKind::Fl
                } else {
                    DoorKind::Lr
                };
                let label = DoorLabel {
                    kind,
                    junction: j as u32 + 1,
                };
                three[kind.index()] = Some(Door {
                    label,
                    junction: cell,
                    approach,
                    heading,
                });
            }
            doors.extend(three.into_iter().flatten());
        }
        let mut topo = Topology {
            grid: grid.clone(),
            cell_size,
            goal_cells: goals.iter().map(|g| g.cell).collect(),
            junctions,
            junction_of,
            doors,
            edges: Vec::new(),
            stay: Vec::new(),
        };
        let mut edges = Vec::with_capacity(topo.doors.len());
        let mut stay = Vec::with_capacity(topo.doors.len());
        for (i, d) in topo.doors.iter().enumerate() {
            let [a, b] = d.label.kind.exits();
            edges.push([
                topo.walk(d.junction, a.heading(d.heading)),
                topo.walk(d.junction, b.heading(d.heading)),
            ]);
            stay.push(Edge {
                to: Place::Door(DoorId(i)),
                length_m: 0.0,
                cells: vec![d.junction],
            });
        }
        topo.edges = edges;
        topo.stay = stay;
        topo
    }

    /// The junction cells, numbered 1, 2, … in row-major order (number = index + 1).
    pub fn junctions(&self) -> &[Cell] {
        &self.junctions
    }

    /// All doors, three per junction, junction by junction, each as `fr`, `fl`, `lr`:
    /// the door labelled `kind` + `j` has index `3·(j − 1) + (0, 1, 2)`.
    pub fn doors(&self) -> &[Door] {
        &self.doors
    }

    /// Every door's id, in the order of [`Topology::doors`].
    pub fn door_ids(&self) -> impl Iterator<Item = DoorId> + use<> {
        (0..self.doors.len()).map(DoorId)
    }

    /// The door with this label.
    pub fn door(&self, label: DoorLabel) -> Option<DoorId> {
        self.doors.iter().position(|d| d.label == label).map(DoorId)
    }

    /// The door `id` (`None` for an id of another maze).
    pub fn door_at(&self, id: DoorId) -> Option<&Door> {
        self.doors.get(id.0)
    }

    /// The door reached when moving from `from` one step along `heading` into a junction.
    pub fn door_approached(&self, from: Cell, heading: Heading) -> Option<DoorId> {
        let junction = from.step(heading);
        let j = self
            .grid
            .index(junction)
            .and_then(|i| self.junction_of[i])? as usize;
        (3 * j..3 * j + 3)
            .find(|&d| self.doors.get(d).is_some_and(|d| d.approach == from))
            .map(DoorId)
    }

    /// The two exits a door offers. A door index that does not exist offers
    /// `[Forward, Forward]`.
    pub fn exits(&self, door: DoorId) -> [Exit; 2] {
        self.doors
            .get(door.0)
            .map_or([Exit::Forward, Exit::Forward], |d| d.label.kind.exits())
    }

    /// Where taking `exit` at `door` leads: the first door, goal or dead-end on the way.
    /// An exit the door does not offer (a wall) gives a zero-length edge back to the
    /// same door; a door index that does not exist gives an empty edge.
    pub fn follow(&self, door: DoorId, exit: Exit) -> &Edge {
        let (Some(d), Some(pair), Some(stay)) = (
            self.doors.get(door.0),
            self.edges.get(door.0),
            self.stay.get(door.0),
        ) else {
            return &NOWHERE;
        };
        let [a, b] = d.label.kind.exits();
        if exit == a {
            &pair[0]
        } else if exit == b {
            &pair[1]
        } else {
            stay
        }
    }

    /// The walk from any open cell (a start, a goal) leaving along `heading`: the first
    /// door, goal or dead-end met. The start cell itself is not a stop. If the cell
    /// ahead is solid the edge is empty and ends at `DeadEnd(cell)`; in a loop without
    /// junction or goal, the walk ends back at `cell` after one lap, as `DeadEnd(cell)`.
    pub fn follow_from(&self, cell: Cell, heading: Heading) -> Edge {
        self.walk(cell, heading)
    }

    /// The index of the goal at `c`.
    pub fn goal_at(&self, c: Cell) -> Option<GoalId> {
        self.goal_cells.iter().position(|&g| g == c).map(GoalId)
    }

    /// The reverse of taking `exit` at `door` (Alg. 7's `invertedStateAction`): the door
    /// met when arriving at the same junction through the side the robot left by, and
    /// the exit that leaves through the side it came from. E.g. `fl1` + left reverses
    /// to `lr1` + right. `None` if the exit is not offered.
    pub fn reverse(&self, door: DoorId, exit: Exit) -> Option<(DoorId, Exit)> {
        let d = self.doors.get(door.0)?;
        if !d.label.kind.exits().contains(&exit) {
            return None;
        }
        let out = exit.heading(d.heading);
        let back_door = self.door_approached(d.junction.step(out), out.opposite())?;
        let arrival = out.opposite();
        let leave = d.heading.opposite();
        let back_exit = [Exit::Forward, Exit::Left, Exit::Right]
            .into_iter()
            .find(|e| e.heading(arrival) == leave)?;
        Some((back_door, back_exit))
    }

    fn walk(&self, start: Cell, heading: Heading) -> Edge {
        let s = self.cell_size;
        let mut cells = vec![start];
        let mut cur = start;
        let mut h = heading;
        let limit = 4 * (self.grid.cols * self.grid.rows) as usize + 4;
        let edge = |to: Place, cells: Vec<Cell>| Edge {
            to,
            length_m: (cells.len() - 1) as f32 * s,
            cells,
        };
        loop {
            let next = cur.step(h);
            if !self.grid.is_open(next) || cells.len() > limit {
                return edge(Place::DeadEnd(cur), cells);
            }
            let prev = cur;
            cur = next;
            cells.push(cur);
            if let Some(g) = self.goal_at(cur) {
                return edge(Place::Goal(g, h), cells);
            }
            match self.grid.class(cur) {
                CellClass::Junction => {
                    return match self.door_approached(prev, h) {
                        Some(d) => edge(Place::Door(d), cells),
                        None => edge(Place::DeadEnd(cur), cells),
                    };
                }
                CellClass::DeadEnd | CellClass::Solid => return edge(Place::DeadEnd(cur), cells),
                CellClass::Corner => {
                    h = if self.grid.is_open(cur.step(h.left())) {
                        h.left()
                    } else {
                        h.right()
                    };
                }
                CellClass::Corridor => {}
            }
            if cur == start {
                return edge(Place::DeadEnd(start), cells);
            }
        }
    }
}
