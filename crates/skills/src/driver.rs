//! The one driver the high level calls: skill switching (§4.1) over the table bundle
//! ([`crate::tables`]), decided by the switch state machine ([`crate::switch`]) from the
//! IR predicates ([`crate::ir`]); landmark recognition; the invert-direction action
//! (Eq. 4.4).
//!
//! In a corridor the `forward` table runs. A corner is taken automatically when the IR
//! state says so ([`is_corner`]: a wall ahead within 25 cm, one side open, the other
//! side a wall); its table (`right` or `left`) runs until the IR state says corridor
//! again ([`is_corridor`]: both side walls within 25 cm, for
//! [`DriverConfig::corridor_hold`] steps). A dead end is taken automatically too
//! ([`is_dead_end`]: walls ahead, on both diagonals and on both sides): by default the
//! invert-direction action turns the robot round there, or the `turnaround` table runs
//! until the IR state says corridor with nothing ahead ([`is_way_out`]). A door action
//! is commanded from above; its table runs until the IR state has left the corridor
//! (entered the junction) and then says corridor again, or until it meets a dead end.
//!
//! The thesis's switching is [`DriverConfig::thesis`]; the default adds four rules
//! beyond it, each of which [`Driving`] switches off on its own: the turnaround by the
//! invert action, the door skill's hand-over at a dead end, breaking a dither between
//! left and right turns, and starting a door skill at the approach cell's centre line
//! (`docs/low-level.md`, "The driver's rules").
//!
//! Landmarks are the "emulated vision" of §4.1, from the supervisor pose and the maze
//! topology: a door is recognised when the robot's cell becomes the approach cell of a
//! door while it heads (within 45°) into the junction; a goal when its cell becomes a
//! goal cell. The landmark the robot starts a leg on is not announced again until it
//! has left that cell.

use core::f32::consts::{FRAC_PI_4, PI};
use maze::{Cell, CellClass, DoorId, Exit, GoalId, Heading, Maze};
use sim::{Platform, Pose, Sim};

use crate::SkillsError;
use crate::action::Action;
use crate::discretize;
use crate::ir;

pub use crate::ir::{is_corner, is_corridor, is_dead_end, is_side_open, is_way_out};
pub use crate::switch::{DriverConfig, Driving, Mode, Switch};
pub use crate::tables::{Skill, Skills};

/// A landmark recognised by emulated vision (§4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// A door.
    Door(DoorId),
    /// A goal, and the heading the robot faces there.
    Goal(GoalId, Heading),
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
    /// Reversals of the turn direction, for [`DriverConfig::dither_break`].
    dither: Dither,
    /// Control steps left of an invert-direction turn at a dead end
    /// ([`DriverConfig::invert_at_dead_end`]).
    spin: u32,
    /// A door action waiting for the approach cell's centre line
    /// ([`DriverConfig::door_from_centre`]).
    pending: Option<PendingDoor>,
}

/// A commanded door action not started yet: the exit, and the approach cell's centre
/// line as a point and the unit heading into the junction.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PendingDoor {
    exit: Exit,
    centre: (f32, f32),
    dir: (f32, f32),
}

impl PendingDoor {
    /// Has `pose` reached the centre line?
    fn reached(&self, pose: Pose) -> bool {
        (pose.x - self.centre.0) * self.dir.0 + (pose.y - self.centre.1) * self.dir.1 >= 0.0
    }
}

/// Counts consecutive reversals of the turn direction (the sign of `right − left`
/// wheel speed; a straight action neither breaks nor extends a run).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dither {
    last_turn: i8,
    reversals: u32,
}

impl Dither {
    /// Observes the next action; returns the length of the run of reversals it ends
    /// (0 when it turns the same way as the last turn, or not at all: then the run is
    /// kept).
    pub fn observe(&mut self, action: Action) -> u32 {
        let (l, r) = action.wheel_speeds();
        let turn: i8 = if r > l {
            1
        } else if r < l {
            -1
        } else {
            return self.reversals;
        };
        if self.last_turn == -turn {
            self.reversals += 1;
        } else {
            self.reversals = 0;
        }
        self.last_turn = turn;
        self.reversals
    }

    /// Starts a new count (after a break, or a new leg).
    pub fn reset(&mut self) {
        *self = Dither::default();
    }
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
            dither: Dither::default(),
            spin: 0,
            pending: None,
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
    pub fn door_here(&self, pose: Pose) -> Option<DoorId> {
        let cell = self.maze.cell_at(pose.x, pose.y)?;
        self.maze
            .topology()
            .door_approached(cell, compass(pose.theta))
    }

    /// Begins a leg: if the robot is at a door, the door skill of `exit` starts there, or
    /// with [`DriverConfig::door_from_centre`] once the robot reaches the approach cell's
    /// centre line (an exit the door does not offer, or no door, leaves the robot in
    /// corridor mode); the landmark under the robot is not announced again until it
    /// leaves the cell.
    pub fn begin(&mut self, sim: &Sim, exit: Exit) {
        let pose = sim.pose();
        self.quiet_cell = self.maze.cell_at(pose.x, pose.y);
        self.switch = Switch::new();
        self.dither.reset();
        self.spin = 0;
        self.pending = None;
        let topo = self.maze.topology();
        let Some(door) = self
            .door_here(pose)
            .filter(|&d| topo.exits(d).contains(&exit))
            .and_then(|d| topo.door_at(d))
        else {
            return;
        };
        let (s, c) = libm::sincosf(door.heading.angle());
        let pending = PendingDoor {
            exit,
            centre: self.maze.cell_center(door.approach),
            dir: (c, s),
        };
        if self.cfg.door_from_centre && !pending.reached(pose) {
            self.pending = Some(pending);
        } else {
            self.switch.door(exit);
        }
    }

    /// One control step: update the skill from the IR state, act greedily with its
    /// table (or go on with the half turn of [`DriverConfig::invert_at_dead_end`]), then
    /// look for a landmark (emulated vision).
    pub fn tick(&mut self, sim: &mut Sim) -> Option<Landmark> {
        if self.spin > 0 {
            self.spin -= 1;
            let w = self.cfg.invert_wheel_speed;
            sim.step(-w, w);
            // The half turn is atomic, as Eq. 4.4's action is: the robot recognises a
            // landmark only once it is done (mid-turn it would take a one-cell stub's
            // own door for one it faces at 45°, and start that door's skill turning).
            if self.spin > 0 {
                return None;
            }
            self.switch = Switch::new();
            return self.landmark(sim.pose());
        }
        if let Some(p) = self.pending.filter(|p| p.reached(sim.pose())) {
            self.switch.door(p.exit);
            self.pending = None;
        }
        let lv = discretize::levels(sim.readings());
        self.switch.update(&lv, &self.cfg);
        if self.cfg.invert_at_dead_end && self.switch.mode == Mode::DeadEnd {
            // Eq. 4.4's half turn in whole control steps (31 of 64 ms for 1.99 s: 179°);
            // the mode stays `DeadEnd` until it is done, then the corridor takes over.
            let robot = sim.config().robot;
            let w = self.cfg.invert_wheel_speed;
            let dt = invert_duration(PI, robot.axle, robot.wheel_radius, w);
            self.spin = ((dt / sim.config().control_dt()).round() as u32).max(1);
            self.dither.reset();
            return self.tick(sim);
        }
        let s = discretize::state_of_levels(&lv);
        let mut a = Action::from_index(self.skills.table(self.switch.skill()).best_action(s));
        if self.cfg.dither_break > 0
            && self.dither.observe(a) >= self.cfg.dither_break
            && self.switch.mode != Mode::DeadEnd
            && ir::clear_ahead(&lv)
        {
            a = Action::F;
            self.dither.reset();
        }
        let (l, r) = a.wheel_speeds();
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
        self.spin = 0;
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
    use core::f32::consts::FRAC_PI_2;

    #[test]
    fn eq_4_4_half_turn() {
        // π · 0.052 / (0.0205 · 2 · 2) ≈ 1.992 s.
        let dt = invert_duration(PI, 0.052, 0.0205, 2.0);
        assert!((dt - 1.9923).abs() < 1e-3, "{dt}");
    }

    /// A run of reversals counts each turn the other way from the last turn; a straight
    /// action keeps the run, a turn the same way ends it.
    #[test]
    fn dither_counts_reversals_of_the_turn() {
        let mut d = Dither::default();
        let seq = [
            (Action::ML, 0),
            (Action::LR, 1),
            (Action::HL, 2),
            (Action::F, 2),
            (Action::R, 3),
            (Action::MR, 0),
            (Action::LL, 1),
        ];
        for (i, (a, want)) in seq.into_iter().enumerate() {
            assert_eq!(d.observe(a), want, "step {i}: {a:?}");
        }
        d.reset();
        assert_eq!(d.observe(Action::LR), 0);
    }

    /// Facing the end wall of a corridor, the default driver turns round in place by the
    /// invert action (Eq. 4.4's 1.99 s at ±2 rad/s in 31 steps of 64 ms), whatever the
    /// tables say, and hands back to the corridor facing out; the thesis's driver leaves
    /// the dead end to the turnaround table.
    #[test]
    fn the_default_driver_turns_round_in_a_dead_end_by_the_invert_action() {
        let maze = Maze::from_rows("end", &["#########", "#.......#", "#########"]).expect("valid");
        let zero = tabular::Table::new(crate::STATES, Action::ALL.len());
        let skills = Skills::from_forward_right(zero.clone(), zero);
        let start = Pose {
            x: 7.5 * maze.cell_size,
            y: 1.5 * maze.cell_size,
            theta: 0.05,
        };
        // Every tick's mode and the pose after it, from the start.
        let run = |cfg: DriverConfig| {
            let mut sim = Sim::new(&maze, sim::EpuckConfig::default(), 3).expect("config");
            sim.set_pose(start).expect("fits");
            let mut d = Driver::with_config(&skills, &maze, cfg);
            d.begin(&sim, Exit::Forward);
            let mut ticks = vec![(d.mode(), start)];
            for _ in 0..40 {
                d.tick(&mut sim);
                ticks.push((d.mode(), sim.pose()));
            }
            (ticks, sim.collisions())
        };
        let (ticks, collisions) = run(DriverConfig::default());
        let turning: Vec<usize> = (0..ticks.len())
            .filter(|&k| ticks[k].0 == Mode::DeadEnd)
            .collect();
        let (first, last) = (turning[0], turning[turning.len() - 1]);
        assert_eq!(turning.len(), last - first + 1, "one turn: {ticks:?}");
        assert!(
            (30..=32).contains(&turning.len()),
            "{} steps turning",
            turning.len()
        );
        // The tick of the last turning step already hands back to the corridor.
        let (before, after) = (ticks[first - 1].1, ticks[last + 1].1);
        let turned = sim::wrap_angle(after.theta - before.theta - PI).abs();
        assert!(
            turned < 5f32.to_radians(),
            "{:.1}° off a half turn",
            turned.to_degrees()
        );
        let moved = (after.x - before.x).hypot(after.y - before.y);
        assert!(moved < 0.005, "moved {moved} m while turning in place");
        assert_eq!(collisions, 0);
        assert_eq!(ticks.last().map(|t| t.0), Some(Mode::Corridor));
        // The thesis's driver: the all-zero turnaround table's first action, no turn.
        let (ticks, _) = run(DriverConfig::thesis());
        assert!(ticks.iter().any(|t| t.0 == Mode::DeadEnd), "{ticks:?}");
        let p = ticks[ticks.len() - 1].1;
        assert!(
            sim::wrap_angle(p.theta - start.theta).abs() < FRAC_PI_4,
            "{p:?}"
        );
    }

    /// A one-cell stub off a T-junction is its own door's approach cell: turning round in
    /// it, the robot faces the junction half-way through the turn. The half turn is
    /// atomic, so the door is recognised only once it is done, facing the junction
    /// squarely, not mid-turn at 45° (where a door skill would start from a robot still
    /// turning).
    #[test]
    fn a_door_is_recognised_only_after_the_invert_half_turn() {
        let maze =
            Maze::from_rows("stub", &["#######", "#.....#", "###.###", "#######"]).expect("valid");
        let stub = Cell { col: 3, row: 2 };
        let door = maze
            .topology()
            .door_approached(stub, Heading::N)
            .expect("the stub is the approach of the junction's door");
        let zero = tabular::Table::new(crate::STATES, Action::ALL.len());
        let skills = Skills::from_forward_right(zero.clone(), zero);
        // In the junction, heading down into the stub: the corridor table's first action
        // (forward) drives in, the dead end turns the robot round.
        let start = Pose {
            x: 3.5 * maze.cell_size,
            y: 2.6 * maze.cell_size,
            theta: -FRAC_PI_2,
        };
        let mut sim = Sim::new(&maze, sim::EpuckConfig::default(), 5).expect("config");
        sim.set_pose(start).expect("fits");
        let mut d = Driver::new(&skills, &maze);
        d.begin(&sim, Exit::Forward);
        let mut turned = false;
        let mut seen = None;
        for _ in 0..200 {
            turned |= d.mode() == Mode::DeadEnd;
            if let Some(l) = d.tick(&mut sim) {
                seen = Some((l, sim.pose()));
                break;
            }
        }
        assert!(turned, "the robot never turned round in the stub");
        let (l, pose) = seen.expect("no landmark after the turn");
        assert_eq!(l, Landmark::Door(door));
        let off = sim::wrap_angle(pose.theta - FRAC_PI_2).abs();
        assert!(
            off < 5f32.to_radians(),
            "door recognised {:.1}° off the junction's heading",
            off.to_degrees()
        );
        assert_eq!(sim.collisions(), 0);
    }

    #[test]
    fn driver_names_round_trip_and_each_ablation_switches_one_rule_off() {
        for d in Driving::ALL {
            assert_eq!(Driving::parse(d.name()), Some(d));
        }
        let rules = |c: DriverConfig| {
            [
                c.dither_break > 0,
                c.invert_at_dead_end,
                c.door_dead_end,
                c.door_from_centre,
            ]
        };
        assert_eq!(rules(DriverConfig::default()), [true; 4]);
        assert_eq!(rules(DriverConfig::thesis()), [false; 4]);
        for (k, d) in Driving::ABLATIONS.into_iter().enumerate() {
            let mut want = [true; 4];
            want[k] = false;
            assert_eq!(rules(d.config()), want, "{}", d.name());
        }
    }

    /// A door action commanded as the robot enters the approach cell: by default the
    /// corridor skill drives on to the cell's centre line and the door skill starts
    /// there; the thesis's driver starts it at once.
    #[test]
    fn the_default_driver_starts_a_door_skill_at_the_approach_centre() {
        // A T-junction at (3, 1) met from the stem, the approach cell (3, 2) below it.
        let maze = Maze::from_rows(
            "t",
            &["#######", "#.....#", "###.###", "###.###", "#######"],
        )
        .expect("valid");
        let approach = Cell { col: 3, row: 2 };
        let (cx, cy) = maze.cell_center(approach);
        let zero = tabular::Table::new(crate::STATES, Action::ALL.len());
        let skills = Skills::from_forward_right(zero.clone(), zero);
        // 13 cm before the centre line, heading north into the junction.
        let start = Pose {
            x: cx,
            y: cy - 0.13,
            theta: FRAC_PI_2,
        };
        let run = |cfg: DriverConfig| {
            let mut sim = Sim::new(&maze, sim::EpuckConfig::default(), 9).expect("config");
            sim.set_pose(start).expect("fits");
            let mut d = Driver::with_config(&skills, &maze, cfg);
            assert!(d.door_here(start).is_some(), "the start is at the door");
            d.begin(&sim, Exit::Left);
            let mut first_door = None;
            for k in 0..120 {
                if first_door.is_none() && d.mode() == Mode::Door(Exit::Left) {
                    first_door = Some((k, sim.pose().y - cy));
                }
                d.tick(&mut sim);
            }
            first_door
        };
        let (k, along) = run(DriverConfig::default()).expect("the door skill never started");
        assert!(k > 0, "the door skill started at once");
        assert!(
            (0.0..0.01).contains(&along),
            "started {along} m from the centre line"
        );
        assert_eq!(run(DriverConfig::thesis()).map(|d| d.0), Some(0));
    }

    #[test]
    fn compass_rounds_to_the_nearest_heading() {
        assert_eq!(compass(0.3), Heading::E);
        assert_eq!(compass(1.4), Heading::N);
        assert_eq!(compass(-3.0), Heading::W);
        assert_eq!(compass(-1.7), Heading::S);
    }
}
