//! The skill-switching state machine of §4.1: which table drives, from the IR state
//! (corridor, corner, dead end) and the high level's door commands. Shared by the driver
//! and fine-tuning.

use maze::Exit;

use crate::ir::{
    is_corner, is_corridor, is_dead_end, is_facing_out, is_side_open, is_stub_end, is_way_out,
};
use crate::tables::Skill;

/// The active skill, for display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Corridor following with the forward table.
    Corridor,
    /// An automatic corner turn ([`crate::driver::Driver::corner_side`] says which way).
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
    /// Beyond the thesis, on by default: a door skill that meets a dead end (the IR
    /// state of [`is_dead_end`], or of [`is_stub_end`] — a stub entered at an angle, one
    /// side ray looking back out —, for `dead_end_hold` steps) hands over to the
    /// turnaround.
    /// The door skill otherwise runs until it has seen the junction (a side open for
    /// `junction_hold` steps) and then a corridor; a door action into a one-cell stub
    /// turns into the stub before a side has been open that long and never sees the
    /// junction, and the door table, never trained facing a dead-end wall, stalls there
    /// (the thesis's door skills meet no stubs). A door trial into a one-cell stub ends
    /// when the turnaround has taken over in the stub ([`crate::eval::door_trial`]).
    pub door_dead_end: bool,
    /// Beyond the thesis, on (2) by default; 0 is off: after this many consecutive
    /// control steps each turning the other way from the one before (a dither between
    /// left and right turns, the greedy policy caught in a cycle of two IR states), the
    /// driver takes F for one step instead of the table's action when nothing is within
    /// 20 cm ahead ([`crate::ir::clear_ahead`]: the step moves the robot under 3 mm),
    /// outside the turnaround. A door table caught so in a one-cell stub, its end wall
    /// 20–25 cm ahead, creeps on until the stub's end hands over to the turnaround. Uses
    /// only the robot's own actions and sensors.
    pub dither_break: u32,
    /// Beyond the thesis, on by default: at a dead end the driver turns round with the
    /// invert-direction action (Eq. 4.4, a timed in-place 180° turn at
    /// ±[`DriverConfig::invert_wheel_speed`]) instead of the turnaround table, then
    /// follows the corridor out with the forward table. The robot's own IR state starts
    /// it, as it starts the table's turnaround.
    pub invert_at_dead_end: bool,
    /// Beyond the thesis, on by default: a door action commanded as the robot recognises
    /// the door (on entering its approach cell) starts the door skill only once the robot
    /// has reached the approach cell's centre line (the supervisor's pose, which emulates
    /// the door's recognition too); until then the corridor skill drives on. The door
    /// tables are trained and tried from there: phase 1 starts its door episodes between
    /// 10 cm before and 5 cm past that line, the teleported door trials on it. Started
    /// 15 cm before it, straight out of a corner or a stub, a door skill met states it had
    /// never trained in and left by the wrong exit.
    pub door_from_centre: bool,
}

impl DriverConfig {
    /// Whether driving so ever runs the turnaround table: not when the half turn of
    /// [`DriverConfig::invert_at_dead_end`] turns round, nor when no dead end starts a
    /// turnaround. Tables that differ only in it drive the same under such a driver.
    pub fn runs_turnaround_table(&self) -> bool {
        !self.invert_at_dead_end && self.dead_end_hold != u32::MAX
    }

    /// §4.1's switching alone, every beyond-thesis rule off: the tables decide every
    /// action. Training and its validation drive so (`skills::pipeline`): the rules act
    /// on learned tables when they are driven, not on what a training learns.
    pub fn thesis() -> DriverConfig {
        DriverConfig {
            door_dead_end: false,
            dither_break: 0,
            invert_at_dead_end: false,
            door_from_centre: false,
            ..DriverConfig::default()
        }
    }
}

/// A named driver: this project's default, the thesis's switching, or the default with
/// one of its beyond-thesis rules off (the driver ablations of `hrlnav skills study`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Driving {
    /// [`DriverConfig::default`].
    Default,
    /// [`DriverConfig::thesis`].
    Thesis,
    /// The default without [`DriverConfig::dither_break`].
    NoDitherBreak,
    /// The default with the turnaround table instead of
    /// [`DriverConfig::invert_at_dead_end`].
    NoInvertTurnaround,
    /// The default without [`DriverConfig::door_dead_end`].
    NoDoorDeadEnd,
    /// The default without [`DriverConfig::door_from_centre`]: the door skill starts as
    /// the door is recognised, as in the thesis.
    NoDoorFromCentre,
}

impl Driving {
    /// Every driver, the default first.
    pub const ALL: [Driving; 6] = [
        Driving::Default,
        Driving::Thesis,
        Driving::NoDitherBreak,
        Driving::NoInvertTurnaround,
        Driving::NoDoorDeadEnd,
        Driving::NoDoorFromCentre,
    ];

    /// The ablations: the default with one beyond-thesis rule off each.
    pub const ABLATIONS: [Driving; 4] = [
        Driving::NoDitherBreak,
        Driving::NoInvertTurnaround,
        Driving::NoDoorDeadEnd,
        Driving::NoDoorFromCentre,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Driving::Default => "default",
            Driving::Thesis => "thesis",
            Driving::NoDitherBreak => "no-dither-break",
            Driving::NoInvertTurnaround => "no-invert-turnaround",
            Driving::NoDoorDeadEnd => "no-door-dead-end",
            Driving::NoDoorFromCentre => "no-door-from-centre",
        }
    }

    /// The inverse of [`Driving::name`].
    pub fn parse(name: &str) -> Option<Driving> {
        Driving::ALL.into_iter().find(|d| d.name() == name)
    }

    /// The driver's configuration.
    pub fn config(self) -> DriverConfig {
        let d = DriverConfig::default();
        match self {
            Driving::Default => d,
            Driving::Thesis => DriverConfig::thesis(),
            Driving::NoDitherBreak => DriverConfig {
                dither_break: 0,
                ..d
            },
            Driving::NoInvertTurnaround => DriverConfig {
                invert_at_dead_end: false,
                ..d
            },
            Driving::NoDoorDeadEnd => DriverConfig {
                door_dead_end: false,
                ..d
            },
            Driving::NoDoorFromCentre => DriverConfig {
                door_from_centre: false,
                ..d
            },
        }
    }
}

impl Default for DriverConfig {
    fn default() -> Self {
        DriverConfig {
            corridor_hold: 5,
            junction_hold: 5,
            corner_front_level: 5,
            invert_wheel_speed: 2.0,
            dead_end_hold: 2,
            door_dead_end: true,
            dither_break: 2,
            invert_at_dead_end: true,
            door_from_centre: true,
        }
    }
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
    /// Consecutive dead-end IR states in corridor or door mode, or consecutive way-out IR
    /// states in a turnaround.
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

    /// Counts the consecutive dead-end states; once they have lasted
    /// `cfg.dead_end_hold` control steps, starts the turnaround and says so.
    fn held_dead_end(&mut self, dead_end: bool, cfg: &DriverConfig) -> bool {
        self.dead_end_run = if dead_end { self.dead_end_run + 1 } else { 0 };
        let held = self.dead_end_run >= cfg.dead_end_hold;
        if held {
            self.dead_end();
        }
        held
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
                if self.held_dead_end(is_dead_end(lv), cfg) {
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
                // look out of it and the IR state is a corner's, and a corner table
                // handed over there can drive into the stub's wall.
                self.faced_out |= is_facing_out(lv);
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
                if cfg.door_dead_end && self.held_dead_end(is_dead_end(lv) || is_stub_end(lv), cfg)
                {
                    return;
                }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_drivers_without_the_half_turn_run_the_turnaround_table() {
        assert!(!Driving::Default.config().runs_turnaround_table());
        assert!(Driving::Thesis.config().runs_turnaround_table());
        assert!(Driving::NoInvertTurnaround.config().runs_turnaround_table());
        let no_dead_ends = DriverConfig {
            dead_end_hold: u32::MAX,
            ..DriverConfig::thesis()
        };
        assert!(!no_dead_ends.runs_turnaround_table());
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
    fn a_door_skill_facing_a_dead_end_hands_over_to_the_turnaround() {
        let cfg = DriverConfig {
            door_dead_end: true,
            ..DriverConfig::default()
        };
        // Turned into a one-cell stub: walls ahead, on the diagonals and the sides, the
        // junction open behind; no side was open for the junction hold on the way.
        let stub = [5, 3, 3, 6, 3, 5];
        let run = |cfg: &DriverConfig| {
            let mut sw = Switch::new();
            sw.door(Exit::Right);
            sw.update(&[6, 5, 4, 6, 6, 6], cfg);
            for _ in 0..cfg.dead_end_hold.min(50) {
                sw.update(&stub, cfg);
            }
            sw.skill()
        };
        assert_eq!(run(&cfg), Skill::Turnaround);
        let off = DriverConfig {
            door_dead_end: false,
            ..cfg
        };
        assert_eq!(run(&off), Skill::Right);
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
}
