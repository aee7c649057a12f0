//! [`CorridorTimeModel`], the *corridor-time model*: a fast model of the low level, not
//! the robot. It moves over the maze topology's corridors (`maze::Topology::follow`,
//! `follow_from`) with time = length / nominal speed + fixed penalties per corner,
//! per turn at a junction and per 180° turn, and honours blocked cells: a blocked
//! corridor sends the robot back (it turns around in front of the block and drives back
//! to the junction it left, where §4.4's "back at the junction last left" test fires).
//!
//! It exists so that the high level can be built, tested and tuned in milliseconds; the
//! real low level is [`crate::SimLowLevel`] (simulator + learned skills). Reports say
//! which one produced a number. Its trail is the cell centres it walks, each at the
//! model's time (corner and turn penalties included), so a drawing replays what the
//! high level was charged.

use maze::{Cell, DoorId, Exit, Heading, Maze, Place};

use crate::HierError;
use crate::lowlevel::{Arrival, BlockChange, Checkpoint, Landmark, LowLevel, TrailPoint};
use crate::world::heading_between;

/// Timing of the corridor-time model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorridorTimeConfig {
    /// Nominal corridor speed, m/s (below the E-puck's top speed, 6.14 rad/s × 2.05 cm ≈ 0.126 m/s).
    pub speed_mps: f32,
    /// Extra seconds per 90° corner.
    pub corner_s: f32,
    /// Extra seconds for a left or right exit at a junction.
    pub junction_turn_s: f32,
    /// Seconds of an in-place 180° turn (Eq. 4.4 at the skills driver's 2 rad/s: π·0.052 / (0.0205·2·2) ≈ 1.99 s).
    pub uturn_s: f32,
}

impl Default for CorridorTimeConfig {
    fn default() -> CorridorTimeConfig {
        CorridorTimeConfig {
            speed_mps: 0.1,
            corner_s: 1.0,
            junction_turn_s: 1.0,
            uturn_s: 2.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Pos {
    Door(DoorId),
    Corridor(Cell, Heading),
}

/// The corridor-time model over the maze topology (see the module docs).
#[derive(Clone, Debug)]
pub struct CorridorTimeModel {
    maze: Maze,
    cfg: CorridorTimeConfig,
    pos: Pos,
    blocked: Vec<Cell>,
    /// The obstacle changes of the action under way ([`LowLevel::take_changing`]).
    changes: Vec<BlockChange>,
    /// The cells of the walk under way, kept between actions so that a decision at a door
    /// copies its edge's cells into this buffer instead of cloning the edge (the page's
    /// training runs this per decision, and wasm's allocator is slow). A walk that turns
    /// round or starts mid-corridor takes the new edge's own cells.
    walk: Vec<Cell>,
    rec: Recorder,
}

/// The cells driven, each at the model's time, when recording.
#[derive(Clone, Debug, Default)]
struct Recorder {
    trail: Option<Vec<TrailPoint>>,
    /// Seconds on the trail's clock at the start of the current action.
    clock_s: f32,
}

impl Recorder {
    /// Records the centre of `cell` at `t_s` seconds into the current action.
    fn mark(&mut self, maze: &Maze, cell: Cell, t_s: f32) {
        let (x, y) = maze.cell_center(cell);
        let t_s = self.clock_s + t_s;
        if let Some(t) = self.trail.as_mut() {
            if t.last()
                .is_some_and(|p| p.x == x && p.y == y && p.t_s == t_s)
            {
                return;
            }
            t.push(TrailPoint { x, y, t_s });
        }
    }
}

impl CorridorTimeModel {
    /// The model over `maze`, with the maze's own blocked cells in place.
    pub fn new(maze: &Maze, cfg: CorridorTimeConfig) -> CorridorTimeModel {
        let start = maze
            .starts
            .first()
            .map_or(Pos::Corridor(Cell::new(0, 0), Heading::E), |s| {
                Pos::Corridor(s.cell, s.heading)
            });
        CorridorTimeModel {
            maze: maze.clone(),
            cfg,
            pos: start,
            blocked: maze.blocked.clone(),
            changes: Vec::new(),
            walk: Vec::new(),
            rec: Recorder::default(),
        }
    }

    /// The cell the robot stands in.
    fn here(&self) -> Cell {
        match self.pos {
            Pos::Door(d) => self
                .maze
                .topology()
                .doors()
                .get(d.0)
                .map_or(Cell::new(0, 0), |d| d.approach),
            Pos::Corridor(c, _) => c,
        }
    }

    /// Records a supervisor jump to the robot's new place.
    fn mark_jump(&mut self) {
        let t_s = self.rec.clock_s;
        if let Some(t) = self.rec.trail.as_mut() {
            t.push(TrailPoint::jump(t_s));
        }
        let here = self.here();
        self.rec.mark(&self.maze, here, 0.0);
    }

    /// Ends an action of `time_s` seconds: the trail's clock moves on. A door is
    /// recognised in its approach cell, before the junction the walk ends in, so a trail
    /// that ends at a door is cut back to that cell, reached at the arrival time.
    fn finish(&mut self, first_point: usize, arrival: Arrival) -> Arrival {
        if let (Some(Landmark::Door(d)), Some(trail)) = (arrival.landmark, self.rec.trail.as_mut())
            && let Some(door) = self.maze.topology().door_at(d)
        {
            let (ax, ay) = self.maze.cell_center(door.approach);
            let t_end = self.rec.clock_s + arrival.time_s;
            let found = trail[first_point.min(trail.len())..]
                .iter()
                .rposition(|p| p.x == ax && p.y == ay);
            match found {
                Some(k) => trail.truncate(first_point + k + 1),
                None => trail.push(TrailPoint {
                    x: ax,
                    y: ay,
                    t_s: t_end,
                }),
            }
            if let Some(last) = trail.last_mut() {
                last.t_s = t_end;
            }
        }
        self.rec.clock_s += arrival.time_s;
        arrival
    }

    /// Whether `cell` is blocked when the robot would enter it, `t_s` seconds into the
    /// action: the last change due by then decides, else the obstacles the action began
    /// with.
    fn blocked_at(&self, cell: Cell, t_s: f32) -> bool {
        self.changes
            .iter()
            .rev()
            .find(|c| c.at_s <= t_s)
            .map_or(&self.blocked, |c| &c.cells)
            .contains(&cell)
    }

    fn cell_s(&self) -> f32 {
        self.maze.cell_size / self.cfg.speed_mps
    }

    /// Drives `cells` (a walk of the topology) from `cells[0]`, turning at blocks and
    /// dead-ends; returns the landmark reached and adds to `t`.
    fn drive(&mut self, cells: &mut Vec<Cell>, to: Place, t: f32, cap_s: f32) -> Arrival {
        let first_point = self.rec.trail.as_ref().map_or(0, Vec::len);
        let here = self.here();
        self.rec.mark(&self.maze, here, 0.0);
        let arrival = self.drive_walk(cells, to, t, cap_s);
        self.finish(first_point, arrival)
    }

    fn drive_walk(
        &mut self,
        cells: &mut Vec<Cell>,
        mut to: Place,
        mut t: f32,
        cap_s: f32,
    ) -> Arrival {
        let topo = self.maze.topology();
        let mut origin_is_junction = matches!(self.pos, Pos::Door(_));
        for _ in 0..64 {
            if let Some(&first) = cells.first() {
                self.rec.mark(&self.maze, first, t);
            }
            let mut prev_h: Option<Heading> = None;
            let mut stop: Option<usize> = None;
            for i in 1..cells.len() {
                let h = heading_between(cells[i - 1], cells[i]);
                let corner = if prev_h.is_some() && h != prev_h {
                    self.cfg.corner_s
                } else {
                    0.0
                };
                if self.blocked_at(cells[i], t + corner + self.cell_s()) {
                    stop = Some(i);
                    break;
                }
                t += corner;
                prev_h = h;
                t += self.cell_s();
                self.rec.mark(&self.maze, cells[i], t);
            }
            if t > cap_s {
                return Arrival {
                    landmark: None,
                    time_s: cap_s,
                };
            }
            let Some(i) = stop else {
                match to {
                    Place::Door(d) => {
                        self.pos = Pos::Door(d);
                        return Arrival {
                            landmark: Some(Landmark::Door(d)),
                            time_s: t,
                        };
                    }
                    Place::Goal(g, h) => {
                        self.pos = Pos::Corridor(self.maze.goals[g].cell, h);
                        return Arrival {
                            landmark: Some(Landmark::Goal(g, h)),
                            time_s: t,
                        };
                    }
                    Place::DeadEnd(c) => {
                        // Turn around in the dead-end and drive back.
                        let n = cells.len();
                        let Some(back) = (n >= 2)
                            .then(|| heading_between(cells[n - 1], cells[n - 2]))
                            .flatten()
                        else {
                            return Arrival {
                                landmark: None,
                                time_s: t,
                            };
                        };
                        t += self.cfg.uturn_s;
                        self.rec.mark(&self.maze, c, t);
                        let e = topo.follow_from(c, back);
                        *cells = e.cells;
                        to = e.to;
                        origin_is_junction = false;
                        continue;
                    }
                }
            };
            // Blocked at cells[i]: turn around in cells[i-1] and drive back.
            t += self.cfg.uturn_s;
            let here = cells[i - 1];
            self.rec.mark(&self.maze, here, t);
            let back: Vec<Cell> = cells[..i].iter().rev().copied().collect();
            // Goals passed on the way back stop the robot (§4.3).
            for k in 1..back.len() {
                self.rec
                    .mark(&self.maze, back[k], t + k as f32 * self.cell_s());
                if let Some(g) = topo.goal_at(back[k]) {
                    t += k as f32 * self.cell_s();
                    let h = heading_between(back[k - 1], back[k]).unwrap_or(Heading::E);
                    self.pos = Pos::Corridor(back[k], h);
                    return Arrival {
                        landmark: Some(Landmark::Goal(g, h)),
                        time_s: t,
                    };
                }
            }
            t += (back.len() - 1) as f32 * self.cell_s();
            if back.len() < 2 && origin_is_junction {
                // Blocked right at the junction's exit: the robot turns back in the
                // junction and faces it again from the blocked side.
                let h = heading_between(cells[1], cells[0]).unwrap_or(Heading::E);
                if let Some(d) = topo.door_approached(cells[1], h) {
                    self.pos = Pos::Door(d);
                    return Arrival {
                        landmark: Some(Landmark::Door(d)),
                        time_s: t,
                    };
                }
            }
            if back.len() < 2 {
                // Blocked right in front of the start cell: stay there, turned around.
                let h = heading_between(cells[1], cells[0]).unwrap_or(Heading::E);
                if let Some(g) = topo.goal_at(here) {
                    self.pos = Pos::Corridor(here, h);
                    return Arrival {
                        landmark: Some(Landmark::Goal(g, h)),
                        time_s: t,
                    };
                }
                let e = topo.follow_from(here, h);
                *cells = e.cells;
                to = e.to;
                origin_is_junction = false;
                continue;
            }
            let n = back.len();
            let arrive_h = heading_between(back[n - 2], back[n - 1]).unwrap_or(Heading::E);
            if origin_is_junction && let Some(d) = topo.door_approached(back[n - 2], arrive_h) {
                self.pos = Pos::Door(d);
                return Arrival {
                    landmark: Some(Landmark::Door(d)),
                    time_s: t,
                };
            }
            let start = back[n - 1];
            if let Some(g) = topo.goal_at(start) {
                self.pos = Pos::Corridor(start, arrive_h);
                return Arrival {
                    landmark: Some(Landmark::Goal(g, arrive_h)),
                    time_s: t,
                };
            }
            // Back past a start cell: keep driving the other way.
            let e = topo.follow_from(start, arrive_h);
            *cells = e.cells;
            to = e.to;
            origin_is_junction = false;
        }
        Arrival {
            landmark: None,
            time_s: t.min(cap_s),
        }
    }
}

impl CorridorTimeModel {
    /// [`LowLevel::take`] under the changes in `self.changes`.
    fn take_now(&mut self, exit: Exit, cap_s: f32) -> Arrival {
        let topo = self.maze.topology();
        let mut cells = std::mem::take(&mut self.walk);
        let (to, t0) = match self.pos {
            Pos::Door(d) => {
                let turn = if exit == Exit::Forward {
                    0.0
                } else {
                    self.cfg.junction_turn_s
                };
                let edge = topo.follow(d, exit);
                cells.clone_from(&edge.cells);
                (edge.to, turn)
            }
            Pos::Corridor(c, h) => {
                let edge = topo.follow_from(c, h);
                cells = edge.cells;
                (edge.to, 0.0)
            }
        };
        let arrival = self.drive(&mut cells, to, t0, cap_s);
        self.walk = cells;
        arrival
    }
}

impl LowLevel for CorridorTimeModel {
    fn reset(&mut self, cell: Cell, heading: Heading) -> Result<(), HierError> {
        if !self.maze.is_open(cell) {
            return Err(HierError::Pose {
                cell,
                heading,
                why: "the cell is not open".into(),
            });
        }
        self.pos = Pos::Corridor(cell, heading);
        self.mark_jump();
        Ok(())
    }

    fn reset_at_door(&mut self, door: DoorId) -> Result<(), HierError> {
        if self.maze.topology().door_at(door).is_none() {
            return Err(HierError::LowLevel(format!("no door index {}", door.0)));
        }
        self.pos = Pos::Door(door);
        self.mark_jump();
        Ok(())
    }

    fn take(&mut self, exit: Exit, cap_s: f32) -> Arrival {
        self.take_changing(exit, cap_s, &[])
    }

    /// A cell ahead counts as blocked if it is at the time the robot would enter it; the
    /// cell the robot is in is never checked, so a block dropped on it counts only when
    /// the robot comes back to it.
    fn take_changing(&mut self, exit: Exit, cap_s: f32, changes: &[BlockChange]) -> Arrival {
        self.changes = changes.to_vec();
        let arrival = self.take_now(exit, cap_s);
        if let Some(last) = self.changes.last() {
            self.blocked = last.cells.clone();
        }
        self.changes.clear();
        arrival
    }

    fn checkpoint(&self) -> Option<Checkpoint> {
        Some(Checkpoint::new(self.clone()))
    }

    fn restore(&mut self, checkpoint: &Checkpoint) -> bool {
        let Some(m) = checkpoint.get::<CorridorTimeModel>() else {
            return false;
        };
        *self = m.clone();
        true
    }

    fn invert(&mut self) -> Result<f32, HierError> {
        match self.pos {
            Pos::Corridor(c, h) => {
                self.pos = Pos::Corridor(c, h.opposite());
                self.rec.mark(&self.maze, c, 0.0);
                self.rec.mark(&self.maze, c, self.cfg.uturn_s);
                self.rec.clock_s += self.cfg.uturn_s;
                Ok(self.cfg.uturn_s)
            }
            Pos::Door(d) => Err(HierError::InvertAtDoor { door: d }),
        }
    }

    fn set_blocked(&mut self, blocked: &[Cell]) {
        self.blocked = blocked.to_vec();
    }

    fn name(&self) -> &'static str {
        "topo"
    }

    fn record_trail(&mut self, on: bool) {
        self.rec.trail = on.then(Vec::new);
        self.rec.clock_s = 0.0;
    }

    fn take_trail(&mut self) -> Vec<TrailPoint> {
        self.rec.clock_s = 0.0;
        self.rec
            .trail
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }
}
