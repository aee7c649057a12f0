//! The boundary between the two levels (§4.1): what the high level needs from the layer
//! below. A high-level action is *temporally extended*: it runs low-level skills until
//! the next landmark (a door or a goal) is recognised, and the high level sees only the
//! landmark and the simulated seconds it took (the SMDP view of §4.2).

use std::any::Any;

use maze::{Cell, DoorId, Exit, GoalId, Heading};

use crate::HierError;

/// A landmark recognised by the emulated vision (§4.1, §4.2.1, §4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// A door.
    Door(DoorId),
    /// A goal, and the heading the robot faces there (a goal is two states, one per
    /// facing, §4.3).
    Goal(GoalId, Heading),
}

/// The outcome of one temporally extended action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrival {
    /// The landmark that ended the action; `None` when the time cap ran out (or the
    /// robot got lost) before any landmark was recognised.
    pub landmark: Option<Landmark>,
    /// Simulated seconds the action took.
    pub time_s: f32,
}

/// One point of the robot's recorded path: where it was and when.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TrailPoint {
    /// East, m; NaN with `y` at a supervisor jump (the line breaks there).
    pub x: f32,
    /// North, m.
    pub y: f32,
    /// Simulated seconds since the trail was last taken ([`LowLevel::take_trail`]) or
    /// switched on: the low level's own clock, so that playback runs at the times the
    /// high level was charged.
    pub t_s: f32,
}

impl TrailPoint {
    /// The break at a supervisor jump, at time `t_s`.
    pub fn jump(t_s: f32) -> TrailPoint {
        TrailPoint {
            x: f32::NAN,
            y: f32::NAN,
            t_s,
        }
    }

    /// Whether this point is a break ([`TrailPoint::jump`]).
    pub fn is_jump(&self) -> bool {
        self.x.is_nan()
    }
}

/// A change of the obstacles during an action ([`LowLevel::take_changing`]): from `at_s`
/// seconds into the action on, the blocked cells are `cells` (all of them, not only the
/// new ones).
#[derive(Clone, Debug, PartialEq)]
pub struct BlockChange {
    /// Seconds into the action (the clock of the action's trail, [`TrailPoint::t_s`]).
    pub at_s: f32,
    /// The blocked cells from then on.
    pub cells: Vec<Cell>,
}

/// The whole state of a low level before an action ([`LowLevel::checkpoint`]): pose,
/// obstacles, random generator, trail. Opaque; only the low level that made it reads it.
pub struct Checkpoint(Box<dyn Any + Send>);

impl Checkpoint {
    /// Wraps a low level's own state.
    pub fn new<T: Any + Send>(state: T) -> Checkpoint {
        Checkpoint(Box::new(state))
    }

    /// The state, if it is of type `T`.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.downcast_ref()
    }
}

/// What the high level needs from the layer below (§4.1).
pub trait LowLevel {
    /// Puts the robot in a corridor cell with a heading (the supervisor reset of a new
    /// episode at a start or goal). It has not recognised anything yet: if the pose
    /// faces into a junction, driving forward recognises that door first.
    fn reset(&mut self, cell: Cell, heading: Heading) -> Result<(), HierError>;
    /// Puts the robot at a door, ready to take one of its exits (the oracle measures
    /// edges from there).
    fn reset_at_door(&mut self, door: DoorId) -> Result<(), HierError>;
    /// Takes `exit` at the current door (or drives forward from a corridor, `exit` =
    /// [`Exit::Forward`]) until the next landmark, or until `cap_s` simulated seconds.
    fn take(&mut self, exit: Exit, cap_s: f32) -> Arrival;
    /// [`LowLevel::take`] while the obstacles change: each change takes effect at its time
    /// into the action (in order), so that the robot meets (or no longer meets) a block
    /// placed while it drives. A change that would block the cell the robot occupies
    /// waits until the robot is clear of it. The default applies every change at once,
    /// then takes.
    fn take_changing(&mut self, exit: Exit, cap_s: f32, changes: &[BlockChange]) -> Arrival {
        if let Some(last) = changes.last() {
            self.set_blocked(&last.cells);
        }
        self.take(exit, cap_s)
    }
    /// The state before an action, to drive it again ([`LowLevel::restore`]); `None` when
    /// this low level cannot (a re-drive then does nothing).
    fn checkpoint(&self) -> Option<Checkpoint> {
        None
    }
    /// Puts back the state of a [`LowLevel::checkpoint`] of this low level: the same
    /// action then drives exactly as it did from there (same random draws). False (and
    /// nothing changed) for a checkpoint of another low level.
    fn restore(&mut self, _checkpoint: &Checkpoint) -> bool {
        false
    }
    /// The atomic 180° turn (Eq. 4.4); corridors only. Returns its duration in s.
    fn invert(&mut self) -> Result<f32, HierError>;
    /// Places (or, with an empty slice, removes) dynamic obstacles (§4.4). They are
    /// physical only: the topology the high level knows is unchanged.
    fn set_blocked(&mut self, blocked: &[Cell]);
    /// A short name for reports (`"topo"`, `"sim"`).
    fn name(&self) -> &'static str;
    /// How many drives of each edge the oracle averages ([`crate::Oracle::judge`]): one
    /// for a deterministic low level, more for a noisy one.
    fn oracle_repeats(&self) -> usize {
        1
    }
    /// An independent copy for drives run in parallel: the same maze, obstacles, skills
    /// and configuration, placed where this one is, with its random draws from stream
    /// `stream` of this low level's seed (so a stream gives one run whatever the thread
    /// count). `None` when this low level cannot be copied; the oracle then drives its
    /// repeats one after another on this one.
    fn fork(&self, _stream: u64) -> Option<Box<dyn LowLevel + Send>> {
        None
    }
    /// Starts (or stops) recording the robot's path, each point with its time.
    fn record_trail(&mut self, on: bool);
    /// The points recorded since the last call (or since recording started), and the
    /// clock of the next ones restarts at 0; empty when not recording. A supervisor
    /// reset adds a [`TrailPoint::jump`] and the new position.
    fn take_trail(&mut self) -> Vec<TrailPoint>;
}
