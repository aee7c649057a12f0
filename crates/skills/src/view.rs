//! One skill driven a control step at a time, for watching it (the page's low-level view,
//! `docs/page.md`): the trajectories of Fig. 3.11 (convergence to the corridor's centre
//! line), Fig. 3.14 (corners), Fig. 3.17 (door actions) and the dead-end turnaround, with
//! the IR state each action was chosen on.
//!
//! A [`SkillRun`] drives as the rest of the crate does, so that what the page draws is what
//! the evaluation measures: the `corridor` skill is the forward table alone (as
//! [`crate::eval::converge`] runs it, no switching); every other skill is the §4.1 driver —
//! the [`Switch`] over the four tables, corners and dead ends taken automatically from the
//! IR state — and a door skill is commanded, as the high level commands it, each time the
//! robot arrives at a door offering its exit (the landmark rule of
//! [`crate::driver::Driver`]). Start `k` of [`converge_starts`] with seed `seed + k` is
//! trial `k` of [`crate::eval::converge`] with seed `seed`, step for step.

use maze::{Cell, CellClass, Exit, Heading, Maze};
use serde::Serialize;
use sim::{EpuckConfig, Pose, SENSOR_COUNT, Sim};

use crate::SkillsError;
use crate::action::Action;
use crate::discretize;
use crate::driver::compass;
use crate::eval::ConvergeConfig;
use crate::frame::Local;
use crate::run::StraightRun;
use crate::switch::{DriverConfig, Mode, Switch};
use crate::tables::{Skill, Skills};

/// A skill the view can show on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewSkill {
    /// Corridor following: the forward table alone (Fig. 3.11, 3.12).
    Corridor,
    /// Corners, taken automatically from the IR state (Fig. 3.14).
    Corner,
    /// A door action, commanded at every door that offers it (Fig. 3.17).
    Door(Exit),
    /// The dead-end turnaround, taken automatically from the IR state.
    Turnaround,
}

impl ViewSkill {
    /// Every skill, in the order the page offers them.
    pub const ALL: [ViewSkill; 6] = [
        ViewSkill::Corridor,
        ViewSkill::Corner,
        ViewSkill::Door(Exit::Forward),
        ViewSkill::Door(Exit::Left),
        ViewSkill::Door(Exit::Right),
        ViewSkill::Turnaround,
    ];

    /// `"corridor"`, `"corner"`, `"door-forward"`, `"door-left"`, `"door-right"` or
    /// `"turnaround"`.
    pub fn name(self) -> &'static str {
        match self {
            ViewSkill::Corridor => "corridor",
            ViewSkill::Corner => "corner",
            ViewSkill::Door(Exit::Forward) => "door-forward",
            ViewSkill::Door(Exit::Left) => "door-left",
            ViewSkill::Door(Exit::Right) => "door-right",
            ViewSkill::Turnaround => "turnaround",
        }
    }

    /// The skill of a [`ViewSkill::name`].
    pub fn from_name(name: &str) -> Result<ViewSkill, ViewError> {
        ViewSkill::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| ViewError::UnknownSkill(name.to_string()))
    }
}

/// Why the view refused a request.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// A skill name that is not one of [`ViewSkill::name`]'s.
    #[error(
        "unknown skill {0:?}: one of corridor, corner, door-forward, door-left, door-right, turnaround"
    )]
    UnknownSkill(String),
    /// The maze has no place where the skill can be shown.
    #[error("maze {maze} has no {place} to show the {skill} skill at")]
    NoPlace {
        /// The maze.
        maze: String,
        /// What is missing (e.g. "door offering left").
        place: String,
        /// The skill.
        skill: &'static str,
    },
    /// A start index past the last start.
    #[error("start {k} does not exist: there are {n} starts")]
    NoStart {
        /// The index asked for.
        k: usize,
        /// How many there are.
        n: usize,
    },
    /// A pose, a table or a maze refused by the skills crate.
    #[error(transparent)]
    Skills(#[from] SkillsError),
}

pub use crate::eval::converge_starts;

/// Where the view puts the robot for `skill` until the visitor places it: on the centre of
/// a cell, heading along the corridor towards the first place (row-major) where the skill
/// acts — the centre line of Fig. 3.11's start for the corridor; two cells before a
/// corner or a dead end, heading into it; one cell before a door offering the exit (in its
/// approach cell when the cell behind is no corridor), heading into the junction.
pub fn default_pose(maze: &Maze, skill: ViewSkill) -> Result<Pose, ViewError> {
    let free = |c: Cell| !maze.is_solid(c);
    let corridor = |c: Cell| free(c) && maze.class(c) == CellClass::Corridor;
    let at = |c: Cell, h: Heading| {
        let (x, y) = maze.cell_center(c);
        Pose::new(x, y, h.angle())
    };
    // Two cells back from `c` along `out` (one where the second is no corridor), facing `c`.
    let before = |c: Cell, out: Heading| {
        let one = c.step(out);
        let two = one.step(out);
        at(
            if corridor(one) && corridor(two) {
                two
            } else {
                one
            },
            out.opposite(),
        )
    };
    let none = |place: String| ViewError::NoPlace {
        maze: maze.source().to_string(),
        place,
        skill: skill.name(),
    };
    // The first cell of class `class` and its first open side (a dead end has one).
    let first_of = |class: CellClass| {
        maze.cells()
            .filter(|&c| free(c) && maze.class(c) == class)
            .find_map(|c| {
                Heading::ALL
                    .into_iter()
                    .find(|&h| corridor(c.step(h)))
                    .map(|h| before(c, h))
            })
    };
    match skill {
        ViewSkill::Corridor => {
            let run =
                StraightRun::longest(maze).ok_or_else(|| none("straight corridor".to_string()))?;
            let along = run.start_wall()
                + ConvergeConfig::default()
                    .start_from_wall_m
                    .min(run.length_m() / 2.0);
            Ok(run.frame.world(Local {
                x: 0.0,
                along,
                theta: 0.0,
            }))
        }
        ViewSkill::Corner => first_of(CellClass::Corner).ok_or_else(|| none("corner".to_string())),
        ViewSkill::Turnaround => {
            first_of(CellClass::DeadEnd).ok_or_else(|| none("dead end".to_string()))
        }
        ViewSkill::Door(exit) => {
            let topo = maze.topology();
            topo.doors()
                .iter()
                .find(|d| d.label.kind.exits().contains(&exit) && free(d.approach))
                .map(|d| {
                    let behind = d.approach.step(d.heading.opposite());
                    at(
                        if corridor(behind) { behind } else { d.approach },
                        d.heading,
                    )
                })
                .ok_or_else(|| none(format!("door offering {}", exit.name())))
        }
    }
}

/// The name of a driver mode as the view shows it: `"corridor"`, `"corner left"`,
/// `"corner right"`, `"door forward"`, `"door left"`, `"door right"`, `"dead end"` or
/// `"invert"`.
pub fn mode_name(mode: Mode, corner_side: Exit) -> &'static str {
    match (mode, corner_side) {
        (Mode::Corridor, _) => "corridor",
        (Mode::Corner, Exit::Left) => "corner left",
        (Mode::Corner, _) => "corner right",
        (Mode::Door(Exit::Forward), _) => "door forward",
        (Mode::Door(Exit::Left), _) => "door left",
        (Mode::Door(Exit::Right), _) => "door right",
        (Mode::DeadEnd, _) => "dead end",
        (Mode::Invert, _) => "invert",
    }
}

/// What the robot senses where it stands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sensed {
    /// The true pose `[x, y, θ]` (m, rad).
    pub pose: [f32; 3],
    /// The six IR readings (m, sensor index order), noise included.
    pub readings: [f32; SENSOR_COUNT],
    /// Their Table 3.2 levels, 1 (closest) to 6 (≥ 25 cm).
    pub levels: [u8; SENSOR_COUNT],
}

/// One control step of a [`SkillRun`]: the IR state the action was chosen on, the action,
/// the table and mode that chose it, and where the step took the robot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Decision {
    /// The Table 3.2 levels (1–6, sensor index order) the action was chosen on.
    pub levels: [u8; SENSOR_COUNT],
    /// Their state index (§3.2).
    pub state: usize,
    /// The chosen action's table column (Table 3.3).
    pub action: usize,
    /// Its short name (`"F"`, `"LL"`, …).
    pub action_name: &'static str,
    /// Its wheel speeds `[left, right]`, rad/s.
    pub wheels: [f32; 2],
    /// The table that chose it (`"forward"`, `"left"`, `"right"`, `"turnaround"`).
    pub table: &'static str,
    /// The driver's mode ([`mode_name`]).
    pub mode: &'static str,
    /// The step was stopped by a wall.
    pub collided: bool,
    /// The pose after the step `[x, y, θ]` (m, rad).
    pub pose: [f32; 3],
}

/// One skill driving the simulated E-puck in one maze, a control step at a time (see the
/// module doc). The maze and the tables are the caller's, passed to each step.
#[derive(Clone, Debug)]
pub struct SkillRun {
    skill: ViewSkill,
    sim: Sim,
    switch: Switch,
    cfg: DriverConfig,
    /// The cell whose door is not commanded again until the robot leaves it (the
    /// driver's rule for announcing a landmark once).
    quiet_cell: Option<Cell>,
}

fn pose_array(p: Pose) -> [f32; 3] {
    [p.x, p.y, p.theta]
}

impl SkillRun {
    /// A run of `skill` from `pose` in `maze`: a fresh E-puck with the default (noisy)
    /// configuration and `seed`, teleported to `pose` (refused, naming the reason, if the
    /// pose does not fit). At a door offering a door skill's exit the door skill starts at
    /// once, as [`crate::driver::Driver::begin`] starts it.
    pub fn new(
        maze: &Maze,
        skill: ViewSkill,
        pose: Pose,
        seed: u64,
    ) -> Result<SkillRun, SkillsError> {
        let mut sim = Sim::new(maze, EpuckConfig::default(), seed)?;
        sim.set_pose(pose)?;
        let mut run = SkillRun {
            skill,
            sim,
            switch: Switch::new(),
            // The tables' own actions: the thesis's switching, without the driver's
            // beyond-thesis rules (the invert turn at a dead end, the dither break),
            // which are not any table's.
            cfg: DriverConfig::thesis(),
            quiet_cell: None,
        };
        run.look_for_door(maze);
        let p = run.sim.pose();
        run.quiet_cell = maze.cell_at(p.x, p.y);
        Ok(run)
    }

    /// The skill.
    pub fn skill(&self) -> ViewSkill {
        self.skill
    }

    /// One control step: the IR levels, the driver's mode updated from them (not for the
    /// corridor skill), the greedy action of the mode's table, the step; then, for a door
    /// skill, the door command if the robot has arrived at a door offering its exit.
    pub fn step(&mut self, skills: &Skills, maze: &Maze) -> Decision {
        let levels = discretize::levels(self.sim.readings());
        let table = if self.skill == ViewSkill::Corridor {
            Skill::Forward
        } else {
            self.switch.update(&levels, &self.cfg);
            self.switch.skill()
        };
        let state = discretize::state_of_levels(&levels);
        let action = Action::from_index(skills.table(table).best_action(state));
        let (l, r) = action.wheel_speeds();
        let outcome = self.sim.step(l, r);
        let mode = self.mode();
        self.look_for_door(maze);
        Decision {
            levels,
            state,
            action: action.index(),
            action_name: action.name(),
            wheels: [l, r],
            table: table.name(),
            mode,
            collided: outcome.collided,
            pose: pose_array(self.sim.pose()),
        }
    }

    /// The mode the last step drove in ([`mode_name`]; always `"corridor"` for the
    /// corridor skill).
    pub fn mode(&self) -> &'static str {
        if self.skill == ViewSkill::Corridor {
            "corridor"
        } else {
            mode_name(self.switch.mode, self.switch.corner_side)
        }
    }

    /// What the robot senses where it stands now.
    pub fn sensed(&self) -> Sensed {
        let readings = *self.sim.readings();
        Sensed {
            pose: pose_array(self.sim.pose()),
            readings,
            levels: discretize::levels(&readings),
        }
    }

    /// Control steps driven.
    pub fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// Simulated seconds driven.
    pub fn time_s(&self) -> f64 {
        self.sim.time_s()
    }

    /// Steps stopped by a wall.
    pub fn collisions(&self) -> u64 {
        self.sim.collisions()
    }

    /// The door command of a door skill: on arriving at a door (its approach cell, heading
    /// into the junction; once per stay in the cell) that offers the exit, the door skill
    /// starts from a fresh switch, as the driver's next leg would start it.
    fn look_for_door(&mut self, maze: &Maze) {
        let ViewSkill::Door(exit) = self.skill else {
            return;
        };
        let pose = self.sim.pose();
        let Some(cell) = maze.cell_at(pose.x, pose.y) else {
            return;
        };
        if self.quiet_cell == Some(cell) {
            return;
        }
        self.quiet_cell = None;
        let topo = maze.topology();
        let Some(door) = topo.door_approached(cell, compass(pose.theta)) else {
            return;
        };
        self.quiet_cell = Some(cell);
        if topo.exits(door).contains(&exit) {
            self.switch = Switch::new();
            self.switch.door(exit);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn maze(name: &str) -> Maze {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../mazes")
            .join(format!("{name}.json"));
        Maze::load(&path).expect("a shipped maze")
    }

    fn shipped() -> Skills {
        Skills::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web/tables"))
            .expect("the shipped tables")
    }

    #[test]
    fn skill_names_round_trip_and_an_unknown_one_is_refused() {
        for s in ViewSkill::ALL {
            assert_eq!(ViewSkill::from_name(s.name()).ok(), Some(s));
        }
        let e = ViewSkill::from_name("door-back").expect_err("no such skill");
        assert!(e.to_string().contains("\"door-back\""), "{e}");
    }

    #[test]
    fn fig_3_11_starts_are_converge_s_offsets_and_headings_in_its_order() {
        let m = maze("corridor");
        let cfg = ConvergeConfig::default();
        let starts = converge_starts(&m, &cfg).expect("corridor.json has the corridor");
        assert_eq!(starts.len(), cfg.offsets_m.len() * cfg.headings.len());
        let run = StraightRun::longest(&m).expect("a run");
        let sim = Sim::new(&m, EpuckConfig::default(), 1).expect("config");
        for (k, &p) in starts.iter().enumerate() {
            let l = run.frame.local(p);
            let (x, theta) = (
                cfg.offsets_m[k / cfg.headings.len()],
                cfg.headings[k % cfg.headings.len()],
            );
            assert!(
                (l.x - x).abs() < 1e-5 && (l.theta - theta).abs() < 1e-5,
                "{k}: {l:?}"
            );
            let along = run.start_wall() + cfg.start_from_wall_m;
            assert!((l.along - along).abs() < 1e-5, "{k}: {l:?}");
            assert!(sim.fits(p.x, p.y), "start {k} does not fit");
        }
        // A corridor too short for the trial is refused as converge refuses it.
        let short = Maze::from_rows("short", &["#####", "#...#", "#####"]).expect("valid");
        assert!(matches!(
            converge_starts(&short, &cfg),
            Err(SkillsError::CorridorTooShort { .. })
        ));
    }

    /// The corridor skill drives with the forward table alone; the same seed gives the same
    /// run, another seed (other sensor noise) another.
    #[test]
    fn corridor_runs_the_forward_table_alone_and_one_seed_gives_one_run() {
        let (m, skills) = (maze("corridor"), shipped());
        let start = converge_starts(&m, &ConvergeConfig::default()).expect("starts")[0];
        let drive = |seed| {
            let mut run = SkillRun::new(&m, ViewSkill::Corridor, start, seed).expect("fits");
            (0..300).map(|_| run.step(&skills, &m)).collect::<Vec<_>>()
        };
        let a = drive(7);
        assert!(
            a.iter()
                .all(|d| d.table == "forward" && d.mode == "corridor")
        );
        assert!(
            a.iter()
                .all(|d| d.levels.iter().all(|l| (1..=6).contains(l)))
        );
        assert_eq!(a, drive(7));
        assert_ne!(a, drive(8));
        // Fig. 3.11: from 9 cm off and turned 60°, the robot ends near the centre line.
        let last = a.last().expect("steps").pose;
        let run = StraightRun::longest(&m).expect("a run");
        let l = run.frame.local(Pose::new(last[0], last[1], last[2]));
        assert!(
            l.x.abs() < 0.03,
            "{} m off the centre line after 300 steps",
            l.x
        );
    }

    /// A door skill is commanded at the door: from its default pose in the T maze, the left
    /// action at `fl1` (arriving westward) turns the robot south into the stem.
    #[test]
    fn door_left_in_the_t_maze_is_taken_at_the_door_into_the_stem() {
        let (m, skills) = (maze("tmaze"), shipped());
        let skill = ViewSkill::Door(Exit::Left);
        let pose = default_pose(&m, skill).expect("tmaze has fl1");
        let mut run = SkillRun::new(&m, skill, pose, 1).expect("fits");
        let mut door_mode = false;
        let mut in_stem = false;
        for _ in 0..1500 {
            let d = run.step(&skills, &m);
            door_mode |= d.mode == "door left" && d.table == "left";
            let cell = m.cell_at(d.pose[0], d.pose[1]);
            in_stem |= cell.is_some_and(|c| c.col == 6 && c.row >= 3);
            if in_stem {
                break;
            }
        }
        assert!(door_mode, "the left door skill never ran");
        assert!(in_stem, "the robot never reached the stem");
        assert_eq!(run.collisions(), 0);
    }

    /// The turnaround is the driver's own: from its default pose in deadends.json the robot
    /// meets the dead end, turns round with the turnaround table and drives out.
    #[test]
    fn turnaround_is_taken_automatically_at_the_dead_end() {
        let (m, skills) = (maze("deadends"), shipped());
        let pose = default_pose(&m, ViewSkill::Turnaround).expect("dead ends");
        let mut run = SkillRun::new(&m, ViewSkill::Turnaround, pose, 3).expect("fits");
        let path: Vec<Decision> = (0..1500).map(|_| run.step(&skills, &m)).collect();
        let turned = path
            .iter()
            .position(|d| d.mode == "dead end" && d.table == "turnaround");
        let turned = turned.expect("the turnaround never ran");
        let back = compass(pose.theta).opposite();
        assert!(
            path[turned..]
                .iter()
                .any(|d| d.mode == "corridor" && compass(d.pose[2]) == back),
            "the robot never drove out of the dead end"
        );
        assert_eq!(run.collisions(), 0);
    }

    #[test]
    fn default_poses_fit_and_a_missing_place_is_named() {
        for name in ["corridor", "lowlevel", "tmaze", "deadends"] {
            let m = maze(name);
            let sim = Sim::new(&m, EpuckConfig::default(), 1).expect("config");
            for s in ViewSkill::ALL {
                match default_pose(&m, s) {
                    Ok(p) => assert!(sim.fits(p.x, p.y), "{name} {}: {p:?}", s.name()),
                    Err(e) => assert!(e.to_string().contains(name), "{e}"),
                }
            }
        }
        let e = default_pose(&maze("corridor"), ViewSkill::Door(Exit::Left)).expect_err("no door");
        assert!(e.to_string().contains("door offering left"), "{e}");
        assert!(default_pose(&maze("lowlevel"), ViewSkill::Corner).is_ok());
    }

    #[test]
    fn a_pose_in_a_wall_is_refused() {
        let m = maze("corridor");
        let r = SkillRun::new(&m, ViewSkill::Corridor, Pose::new(0.01, 0.01, 0.0), 1);
        assert!(matches!(r, Err(SkillsError::Pose(_))));
        let r = SkillRun::new(&m, ViewSkill::Corridor, Pose::new(f32::NAN, 0.45, 0.0), 1);
        assert!(matches!(r, Err(SkillsError::Pose(_))));
    }
}
