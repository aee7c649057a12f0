//! Skill switching (§4.1) and the invert-direction action (Eq. 4.4): the one driver the
//! high level calls.
//!
//! In a corridor the `forward` table runs. A corner is taken automatically when the IR
//! state says so ([`is_corner`]: a wall ahead within 25 cm, one side open, the other
//! side a wall); its table (`right` or `left`) runs until the IR state says corridor
//! again ([`is_corridor`]: both side walls within 25 cm, for
//! [`DriverConfig::corridor_hold`] steps). A dead end is taken automatically too
//! ([`is_dead_end`]: walls ahead, on both diagonals and on both sides); the
//! `turnaround` table runs until the IR state says corridor with nothing ahead
//! ([`is_way_out`]). A door action is commanded from above; its table runs until the
//! IR state has left the corridor (entered the junction) and then says corridor again.
//!
//! Landmarks are the "emulated vision" of §4.1, from the supervisor pose and the maze
//! topology: a door is recognised when the robot's cell becomes the approach cell of a
//! door while it heads (within 45°) into the junction; a goal when its cell becomes a
//! goal cell. The landmark the robot starts a leg on is not announced again until it
//! has left that cell.

use std::path::Path;

use core::f32::consts::{FRAC_PI_4, PI};
use maze::{Cell, CellClass, Exit, Heading, Maze};
use sim::{Pose, Sim};
use tabular::{Format, Table};

use crate::SkillsError;
use crate::action::{ACTIONS, Action};
use crate::discretize::{self, STATES};
use crate::transform::mirror_table;

/// The three final low-level tables of §3.5, and the dead-end turnaround.
///
/// The thesis turns round in dead ends with the forward table (its reward table covers
/// dead-end poses, §3.4.1). Here the turnaround has a table of its own, a copy of the
/// forward table fine-tuned in dead ends only: learning the turnaround in the forward
/// table's rows changed rows that corridor following and doors share, and dead ends
/// next to a junction failed 218 times in 500 (measured, see the README).
#[derive(Clone, Debug, PartialEq)]
pub struct Skills {
    /// Corridors and the forward action at doors.
    pub forward: Table,
    /// Left corners and the left action at doors (the mirror of `right`).
    pub left: Table,
    /// Right corners and the right action at doors.
    pub right: Table,
    /// Turning round in a dead end (every entry fine-tuning writes, it writes in
    /// mirror image too).
    pub turnaround: Table,
}

/// Which of the four tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Skill {
    /// The forward table.
    Forward,
    /// The left table.
    Left,
    /// The right table.
    Right,
    /// The dead-end turnaround table.
    Turnaround,
}

impl Skill {
    /// Every skill, in table-file order.
    pub const ALL: [Skill; 4] = [Skill::Forward, Skill::Left, Skill::Right, Skill::Turnaround];
}

impl Skill {
    /// The skill of a door exit.
    pub fn of_exit(e: Exit) -> Skill {
        match e {
            Exit::Forward => Skill::Forward,
            Exit::Left => Skill::Left,
            Exit::Right => Skill::Right,
        }
    }

    /// `"forward"`, `"left"`, `"right"` or `"turnaround"` (also the table file stem).
    pub fn name(self) -> &'static str {
        match self {
            Skill::Forward => "forward",
            Skill::Left => "left",
            Skill::Right => "right",
            Skill::Turnaround => "turnaround",
        }
    }
}

impl Skills {
    /// The forward and right tables, the left one by mirror symmetry (§3.5), and the
    /// turnaround as a copy of the forward table (to be fine-tuned in dead ends).
    pub fn from_forward_right(forward: Table, right: Table) -> Skills {
        let left = mirror_table(&right);
        let turnaround = forward.clone();
        Skills {
            forward,
            left,
            right,
            turnaround,
        }
    }

    /// The table of a skill.
    pub fn table(&self, s: Skill) -> &Table {
        match s {
            Skill::Forward => &self.forward,
            Skill::Left => &self.left,
            Skill::Right => &self.right,
            Skill::Turnaround => &self.turnaround,
        }
    }

    /// The table of a skill, writable.
    pub fn table_mut(&mut self, s: Skill) -> &mut Table {
        match s {
            Skill::Forward => &mut self.forward,
            Skill::Left => &mut self.left,
            Skill::Right => &mut self.right,
            Skill::Turnaround => &mut self.turnaround,
        }
    }

    /// Loads `forward.table`, `left.table`, `right.table` and `turnaround.table` from
    /// `dir`. Each must be 46 656 × 9 and, if its `name` metadata names a skill, hold
    /// that skill (so swapped files are refused).
    pub fn load(dir: &Path) -> Result<Skills, SkillsError> {
        let read = |name: &'static str| -> Result<Table, SkillsError> {
            let path = dir.join(format!("{name}.table"));
            let t = Table::read_file(&path).map_err(|source| SkillsError::Table {
                path: path.display().to_string(),
                source,
            })?;
            check_skill_table(&t, &path.display().to_string(), name)?;
            Ok(t)
        };
        Ok(Skills {
            forward: read("forward")?,
            left: read("left")?,
            right: read("right")?,
            turnaround: read("turnaround")?,
        })
    }

    /// Loads the four tables from their file bytes (e.g. fetched by the page), in the
    /// order of [`Skill::ALL`].
    pub fn from_bytes(
        forward: &[u8],
        left: &[u8],
        right: &[u8],
        turnaround: &[u8],
    ) -> Result<Skills, SkillsError> {
        let read = |name: &'static str, b: &[u8]| -> Result<Table, SkillsError> {
            let t = Table::from_bytes(b).map_err(|source| SkillsError::Table {
                path: name.to_string(),
                source: source.in_file(Path::new(name)),
            })?;
            check_skill_table(&t, name, name)?;
            Ok(t)
        };
        Ok(Skills {
            forward: read("forward", forward)?,
            left: read("left", left)?,
            right: read("right", right)?,
            turnaround: read("turnaround", turnaround)?,
        })
    }

    /// Writes the four tables to `dir` (sparse format), creating it.
    pub fn save(&self, dir: &Path) -> Result<(), SkillsError> {
        let err = |path: &Path, source| SkillsError::Table {
            path: path.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(|e| {
            err(
                dir,
                tabular::TableError::Io {
                    path: dir.display().to_string(),
                    message: e.to_string(),
                },
            )
        })?;
        // All four are checked before any is written, so that a refused table does not
        // leave a directory of mixed old and new tables.
        for s in Skill::ALL {
            let path = dir.join(format!("{}.table", s.name()));
            if let Some((state, action, value)) = self.table(s).first_non_finite() {
                let e = tabular::TableError::NotFinite {
                    state,
                    action,
                    value,
                };
                return Err(err(&path, e.in_file(&path)));
            }
            files::check_output(&path).map_err(|e| err(&path, e.into()))?;
        }
        for s in Skill::ALL {
            let path = dir.join(format!("{}.table", s.name()));
            self.table(s)
                .write_file(&path, Format::Sparse)
                .map_err(|e| err(&path, e))?;
        }
        Ok(())
    }
}

/// A loaded low-level table is 46 656 × 9 and holds the skill `name` (when its `name`
/// metadata says which).
fn check_skill_table(t: &Table, path: &str, name: &'static str) -> Result<(), SkillsError> {
    if t.states() != STATES || t.actions() != ACTIONS {
        return Err(SkillsError::Dimensions {
            path: path.to_string(),
            states: t.states(),
            actions: t.actions(),
        });
    }
    match t.meta_value("name") {
        Some(found) if found != name => Err(SkillsError::WrongSkill {
            path: path.to_string(),
            expected: name,
            found: found.to_string(),
        }),
        _ => Ok(()),
    }
}

/// The active skill, for display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Corridor following with the forward table.
    Corridor,
    /// An automatic corner turn ([`Driver::corner_side`] says which way).
    Corner,
    /// A door action commanded by the high level.
    Door(Exit),
    /// Turning round in a dead end (automatic, [`is_dead_end`]).
    DeadEnd,
    /// The invert-direction action (atomic).
    Invert,
}

/// Skill-switching and driver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverConfig {
    /// Consecutive corridor-looking IR states that end a corner or door skill.
    pub corridor_hold: u32,
    /// Consecutive side-open IR states that count as having entered the junction (a
    /// side ray grazing the junction's edge flickers for a step or two).
    pub junction_hold: u32,
    /// A corner needs the front reading at or below this level (5: < 25 cm).
    pub corner_front_level: u8,
    /// Wheel speed of the invert-direction turn, rad/s (Table 3.3's hard turn, 2).
    pub invert_wheel_speed: f32,
    /// Consecutive dead-end IR states that start the turnaround; `u32::MAX`: no
    /// turnaround skill, the forward table turns round as in the thesis (§3.4.1) — the
    /// corner and door fine-tuning runs so, before the turnaround table exists.
    pub dead_end_hold: u32,
}

impl Default for DriverConfig {
    fn default() -> Self {
        DriverConfig {
            corridor_hold: 5,
            junction_hold: 5,
            corner_front_level: 5,
            invert_wheel_speed: 2.0,
            dead_end_hold: 2,
        }
    }
}

/// The IR state of a corridor: the side sensors (±90°) and the diagonal ones (±45°) all
/// see a wall within 25 cm. (With the side sensors alone, a robot half-way through a
/// turn in a junction, its side rays on the junction's corners, looked like a corridor
/// and handed over to the forward table too early — measured.)
#[inline]
pub fn is_corridor(lv: &[u8; 6]) -> bool {
    lv[1] <= 5 && lv[2] <= 5 && lv[4] <= 5 && lv[5] <= 5
}

/// The IR state of a junction (or corner) around the robot: a side sensor (±90°) open,
/// nothing within 25 cm. A robot merely turned 10° in a corridor has a diagonal ray
/// open but both side rays on the walls, so this does not fire there (measured: with
/// the negation of [`is_corridor`] instead, a door skill ended in the approach cell).
#[inline]
pub fn is_side_open(lv: &[u8; 6]) -> bool {
    lv[2] == 6 || lv[4] == 6
}

/// The IR state of a corner ahead turning to `side` (Left or Right): a wall ahead at or
/// below `front_level`, the `side` sensor open (level 6), the other side a wall, and the
/// corridor the robot came along open behind it (level 6). Without the last condition a
/// robot turning round in a dead-end looked like a corner half-way (one side looking out
/// of the dead-end, the other at its end wall) and the corner table took over and drove
/// it into the side wall (measured).
#[inline]
pub fn is_corner(lv: &[u8; 6], side: Exit, front_level: u8) -> bool {
    let (open, wall) = match side {
        Exit::Right => (lv[4], lv[2]),
        _ => (lv[2], lv[4]),
    };
    lv[0] <= front_level && open == 6 && wall <= 5 && lv[3] == 6
}

/// The IR state of a dead end ahead: the front, both diagonal (±45°) and both side
/// (±90°) sensors see a wall within 25 cm. A straight corridor never gives it (a heading
/// that brings the front ray within 25 cm of a side wall leaves a diagonal or a side ray
/// looking along the corridor), nor does a corner or a junction (a side open).
#[inline]
pub fn is_dead_end(lv: &[u8; 6]) -> bool {
    lv[0] <= 5 && is_corridor(lv)
}

/// The IR state that ends a turnaround: nothing ahead within 25 cm, and either a
/// corridor around ([`is_corridor`]: the robot faces down the corridor out of a long
/// dead end) or both diagonals open (it looks out of a short stub into the junction
/// beyond; in a corridor both diagonals are never open at once). A stub that ends at
/// a corner hands over to the corner skill instead ([`is_corner`]).
#[inline]
pub fn is_way_out(lv: &[u8; 6]) -> bool {
    lv[0] == 6 && (is_corridor(lv) || (lv[1] == 6 && lv[5] == 6))
}

/// The skill-switching state machine of §4.1, shared by the driver and fine-tuning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    /// The active mode.
    pub mode: Mode,
    /// The side of the current (or last) corner.
    pub corner_side: Exit,
    /// In a door skill: the IR state has left the corridor since the door.
    pub left_corridor: bool,
    /// Consecutive corridor IR states.
    pub corridor_run: u32,
    /// Consecutive IR states with a side open ([`is_side_open`]).
    pub open_run: u32,
    /// Consecutive dead-end IR states in corridor mode, or consecutive way-out IR states
    /// in a turnaround.
    pub dead_end_run: u32,
    /// In a turnaround: the IR state has shown nothing ahead between two side walls.
    pub faced_out: bool,
}

impl Switch {
    /// Corridor mode.
    pub fn new() -> Switch {
        Switch {
            mode: Mode::Corridor,
            corner_side: Exit::Right,
            left_corridor: false,
            corridor_run: 0,
            open_run: 0,
            dead_end_run: 0,
            faced_out: false,
        }
    }

    /// Starts the door skill of `exit`.
    pub fn door(&mut self, exit: Exit) {
        self.mode = Mode::Door(exit);
        self.left_corridor = false;
        self.corridor_run = 0;
        self.open_run = 0;
    }

    /// Starts the turnaround (as if the dead end had just been seen).
    pub fn dead_end(&mut self) {
        self.mode = Mode::DeadEnd;
        self.dead_end_run = 0;
        self.faced_out = false;
    }

    /// Updates the mode from the current IR levels.
    #[inline]
    pub fn update(&mut self, lv: &[u8; 6], cfg: &DriverConfig) {
        let corridor = is_corridor(lv);
        self.corridor_run = if corridor { self.corridor_run + 1 } else { 0 };
        self.open_run = if is_side_open(lv) {
            self.open_run + 1
        } else {
            0
        };
        match self.mode {
            Mode::Corridor | Mode::Invert => {
                self.mode = Mode::Corridor;
                self.dead_end_run = if is_dead_end(lv) {
                    self.dead_end_run + 1
                } else {
                    0
                };
                if self.dead_end_run >= cfg.dead_end_hold {
                    self.dead_end();
                    return;
                }
                for side in [Exit::Right, Exit::Left] {
                    if is_corner(lv, side, cfg.corner_front_level) {
                        self.mode = Mode::Corner;
                        self.corner_side = side;
                        break;
                    }
                }
            }
            Mode::Corner => {
                if self.corridor_run >= cfg.corridor_hold {
                    self.mode = Mode::Corridor;
                }
            }
            Mode::DeadEnd => {
                self.dead_end_run = if is_way_out(lv) {
                    self.dead_end_run + 1
                } else {
                    0
                };
                if self.dead_end_run >= cfg.corridor_hold {
                    self.mode = Mode::Corridor;
                    self.dead_end_run = 0;
                    return;
                }
                // A corner ahead hands over to the corner skill (a dead end one cell past
                // a corner), but only once the robot has faced out (nothing ahead, walls
                // on both sides): half-way round in a stub the back ray and a side ray
                // look out of it and the IR state is a corner's (measured: handed over
                // there, the corner table drove into the stub's wall now and then).
                self.faced_out |= lv[0] == 6 && lv[2] <= 5 && lv[4] <= 5;
                for side in [Exit::Right, Exit::Left] {
                    if self.faced_out && is_corner(lv, side, cfg.corner_front_level) {
                        self.mode = Mode::Corner;
                        self.corner_side = side;
                        self.dead_end_run = 0;
                        break;
                    }
                }
            }
            Mode::Door(_) => {
                if self.open_run >= cfg.junction_hold {
                    self.left_corridor = true;
                } else if self.left_corridor && self.corridor_run >= cfg.corridor_hold {
                    self.mode = Mode::Corridor;
                }
            }
        }
    }

    /// The table the active mode drives with.
    #[inline]
    pub fn skill(&self) -> Skill {
        match self.mode {
            Mode::Corridor | Mode::Invert => Skill::Forward,
            Mode::Corner => Skill::of_exit(self.corner_side),
            Mode::Door(e) => Skill::of_exit(e),
            Mode::DeadEnd => Skill::Turnaround,
        }
    }
}

impl Default for Switch {
    fn default() -> Self {
        Switch::new()
    }
}

/// A landmark recognised by emulated vision (§4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// A door, by index into the maze topology's doors.
    Door(usize),
    /// A goal, by index into the maze's goals, and the heading the robot faces.
    Goal(usize, Heading),
}

/// What one [`Driver::take`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// The landmark that ended the leg, or `None` at the time cap.
    pub arrived: Option<Landmark>,
    /// Simulated seconds the leg took.
    pub time_s: f32,
    /// Collisions during the leg.
    pub collisions: u64,
}

/// The nearest compass heading of an angle.
pub fn compass(theta: f32) -> Heading {
    let t = sim::wrap_angle(theta);
    if t.abs() <= FRAC_PI_4 {
        Heading::E
    } else if t.abs() >= 3.0 * FRAC_PI_4 {
        Heading::W
    } else if t > 0.0 {
        Heading::N
    } else {
        Heading::S
    }
}

/// Drives the robot with the four tables, switching skills (see the module doc).
pub struct Driver<'a> {
    skills: &'a Skills,
    maze: &'a Maze,
    cfg: DriverConfig,
    switch: Switch,
    /// The cell whose landmark is not announced again until the robot leaves it.
    quiet_cell: Option<Cell>,
}

impl<'a> Driver<'a> {
    /// A driver in corridor mode with the default configuration.
    pub fn new(skills: &'a Skills, maze: &'a Maze) -> Driver<'a> {
        Driver::with_config(skills, maze, DriverConfig::default())
    }

    /// A driver with explicit settings.
    pub fn with_config(skills: &'a Skills, maze: &'a Maze, cfg: DriverConfig) -> Driver<'a> {
        Driver {
            skills,
            maze,
            cfg,
            switch: Switch::new(),
            quiet_cell: None,
        }
    }

    /// The active skill.
    pub fn mode(&self) -> Mode {
        self.switch.mode
    }

    /// The side of the current (or last) corner.
    pub fn corner_side(&self) -> Exit {
        self.switch.corner_side
    }

    /// The table in use.
    pub fn skill(&self) -> Skill {
        self.switch.skill()
    }

    /// The door the robot is at: its cell is a door's approach cell and it heads
    /// (nearest compass heading) into the junction.
    pub fn door_here(&self, pose: Pose) -> Option<usize> {
        let cell = self.maze.cell_at(pose.x, pose.y)?;
        self.maze
            .topology()
            .door_approached(cell, compass(pose.theta))
    }

    /// Begins a leg: if the robot is at a door, the door skill of `exit` starts there
    /// (an exit the door does not offer, or no door, leaves the robot in corridor
    /// mode); the landmark under the robot is not announced again until it leaves the
    /// cell.
    pub fn begin(&mut self, sim: &Sim, exit: Exit) {
        let pose = sim.pose();
        self.quiet_cell = self.maze.cell_at(pose.x, pose.y);
        self.switch = Switch::new();
        if self
            .door_here(pose)
            .is_some_and(|d| self.maze.topology().exits(d).contains(&exit))
        {
            self.switch.door(exit);
        }
    }

    /// One control step: update the skill from the IR state, act greedily with its
    /// table, then look for a landmark (emulated vision).
    pub fn tick(&mut self, sim: &mut Sim) -> Option<Landmark> {
        let lv = discretize::levels(sim.readings());
        self.switch.update(&lv, &self.cfg);
        let s = discretize::state_of_levels(&lv);
        let a = self.skills.table(self.switch.skill()).best_action(s);
        let (l, r) = Action::from_index(a).wheel_speeds();
        sim.step(l, r);
        self.landmark(sim.pose())
    }

    fn landmark(&mut self, pose: Pose) -> Option<Landmark> {
        let cell = self.maze.cell_at(pose.x, pose.y)?;
        if self.quiet_cell == Some(cell) {
            return None;
        }
        self.quiet_cell = None;
        let topo = self.maze.topology();
        if let Some(g) = topo.goal_at(cell) {
            self.quiet_cell = Some(cell);
            return Some(Landmark::Goal(g, compass(pose.theta)));
        }
        let d = topo.door_approached(cell, compass(pose.theta))?;
        self.quiet_cell = Some(cell);
        Some(Landmark::Door(d))
    }

    /// From the current pose: at a door, take `exit` there; then drive (corridor,
    /// corners automatically) until the next landmark (door approached, goal reached)
    /// or `cap_s` simulated seconds.
    pub fn take(&mut self, sim: &mut Sim, exit: Exit, cap_s: f32) -> Leg {
        self.begin(sim, exit);
        let (t0, c0) = (sim.time_s(), sim.collisions());
        let mut arrived = None;
        while ((sim.time_s() - t0) as f32) < cap_s {
            if let Some(l) = self.tick(sim) {
                arrived = Some(l);
                break;
            }
        }
        Leg {
            arrived,
            time_s: (sim.time_s() - t0) as f32,
            collisions: sim.collisions() - c0,
        }
    }

    /// The invert-direction action (Eq. 4.4): an atomic in-place 180° turn, the wheels at
    /// ±ω for `Δt = Δθ·axle / (r·2ω)`. Refused outside a straight corridor cell.
    /// Returns the seconds it took.
    pub fn invert_direction(&mut self, sim: &mut Sim) -> Result<f32, SkillsError> {
        let pose = sim.pose();
        let cell = self.maze.cell_at(pose.x, pose.y);
        let ok = cell.is_some_and(|c| self.maze.class(c) == CellClass::Corridor);
        if !ok {
            return Err(SkillsError::NotInCorridor {
                cell: cell.map_or_else(|| "outside the maze".to_string(), |c| c.to_string()),
            });
        }
        self.switch.mode = Mode::Invert;
        let w = self.cfg.invert_wheel_speed;
        let robot = sim.config().robot;
        let dt = invert_duration(PI, robot.axle, robot.wheel_radius, w);
        sim.run_for(-w, w, dt);
        self.switch = Switch::new();
        self.quiet_cell = self.maze.cell_at(sim.pose().x, sim.pose().y);
        Ok(dt)
    }
}

/// Eq. 4.4: the time to turn by `dtheta` with the wheels at `±wheel_speed`:
/// `Δt = Δθ·axle / (r·2·ω)`.
pub fn invert_duration(dtheta: f32, axle: f32, wheel_radius: f32, wheel_speed: f32) -> f32 {
    dtheta * axle / (wheel_radius * 2.0 * wheel_speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn check_corridor(lv: [u8; 6], expect: bool) {
        assert_eq!(is_corridor(&lv), expect, "{lv:?}");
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
    fn switch_turns_round_in_a_dead_end_until_the_way_out() {
        let cfg = DriverConfig::default();
        let mut sw = Switch::new();
        let dead_end = [5, 5, 4, 6, 4, 5];
        for _ in 1..cfg.dead_end_hold {
            sw.update(&dead_end, &cfg);
        }
        assert_eq!(sw.mode, Mode::Corridor, "one step short of the hold");
        sw.update(&dead_end, &cfg);
        assert_eq!((sw.mode, sw.skill()), (Mode::DeadEnd, Skill::Turnaround));
        // Turning, a wall behind or a diagonal on a wall: still turning round.
        for lv in [[3, 3, 2, 3, 6, 5], [3, 3, 5, 5, 6, 5], [6, 6, 6, 6, 3, 3]] {
            for _ in 0..10 {
                sw.update(&lv, &cfg);
            }
            assert_eq!(sw.mode, Mode::DeadEnd, "{lv:?}");
        }
        let out = [6, 5, 4, 5, 4, 5];
        for _ in 1..cfg.corridor_hold {
            sw.update(&out, &cfg);
        }
        assert_eq!(sw.mode, Mode::DeadEnd, "one step short of the hold");
        sw.update(&out, &cfg);
        assert_eq!(sw.mode, Mode::Corridor);
        // Half-way round in a stub, the IR state of a left corner: not before the robot
        // has faced out. Facing out of a dead end that ends at a corner: the corner's
        // far wall coming into range hands over to the corner skill.
        let mut sw = Switch::new();
        sw.dead_end();
        let corner = [5, 6, 6, 6, 4, 5];
        sw.update(&corner, &cfg);
        assert_eq!(sw.mode, Mode::DeadEnd);
        sw.update(&[6, 6, 4, 6, 4, 4], &cfg);
        sw.update(&corner, &cfg);
        assert_eq!((sw.mode, sw.skill()), (Mode::Corner, Skill::Left));
        // Without the turnaround skill the forward table drives on in a dead end.
        let off = DriverConfig {
            dead_end_hold: u32::MAX,
            ..cfg
        };
        let mut sw = Switch::new();
        for _ in 0..20 {
            sw.update(&dead_end, &off);
        }
        assert_eq!(sw.mode, Mode::Corridor);
    }

    #[test]
    fn switch_runs_a_door_skill_until_the_corridor_returns() {
        let cfg = DriverConfig::default();
        let mut sw = Switch::new();
        sw.door(Exit::Right);
        let corridor = [6, 5, 4, 6, 3, 5];
        let junction = [6, 5, 4, 6, 6, 6];
        // Still in the approach corridor: the door skill keeps running.
        for _ in 0..10 {
            sw.update(&corridor, &cfg);
            assert_eq!(sw.mode, Mode::Door(Exit::Right));
        }
        // Turned 10° in the approach corridor (a diagonal open): not the junction.
        for _ in 0..10 {
            sw.update(&[6, 6, 4, 6, 3, 5], &cfg);
        }
        for _ in 0..10 {
            sw.update(&corridor, &cfg);
        }
        assert_eq!(sw.mode, Mode::Door(Exit::Right));
        // A flicker shorter than the junction hold does not count.
        sw.update(&junction, &cfg);
        sw.update(&corridor, &cfg);
        for _ in 0..10 {
            sw.update(&corridor, &cfg);
        }
        assert_eq!(sw.mode, Mode::Door(Exit::Right));
        for _ in 0..cfg.junction_hold {
            sw.update(&junction, &cfg);
        }
        assert_eq!(sw.skill(), Skill::Right);
        for _ in 0..cfg.corridor_hold {
            sw.update(&corridor, &cfg);
        }
        assert_eq!(sw.mode, Mode::Corridor);
        assert_eq!(sw.skill(), Skill::Forward);
    }

    #[test]
    fn eq_4_4_half_turn() {
        // π · 0.052 / (0.0205 · 2 · 2) ≈ 1.992 s.
        let dt = invert_duration(PI, 0.052, 0.0205, 2.0);
        assert!((dt - 1.9923).abs() < 1e-3, "{dt}");
    }

    #[test]
    fn compass_rounds_to_the_nearest_heading() {
        assert_eq!(compass(0.3), Heading::E);
        assert_eq!(compass(1.4), Heading::N);
        assert_eq!(compass(-3.0), Heading::W);
        assert_eq!(compass(-1.7), Heading::S);
    }
}
