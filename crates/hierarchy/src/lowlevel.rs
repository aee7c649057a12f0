//! The boundary between the two levels (§4.1): what the high level needs from the layer
//! below. A high-level action is *temporally extended*: it runs low-level skills until
//! the next landmark (a door or a goal) is recognised, and the high level sees only the
//! landmark and the simulated seconds it took (the SMDP view of §4.2).

use maze::{Cell, Exit, Heading};

use crate::HierError;

/// A landmark recognised by the emulated vision (§4.1, §4.2.1, §4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// A door, by index into [`maze::Topology::doors`].
    Door(usize),
    /// A goal, by index into the maze's goals, and the heading the robot faces there
    /// (a goal is two states, one per facing, §4.3).
    Goal(usize, Heading),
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

/// What the high level needs from the layer below (§4.1).
pub trait LowLevel {
    /// Puts the robot in a corridor cell with a heading (the supervisor reset of a new
    /// episode at a start or goal). It has not recognised anything yet: if the pose
    /// faces into a junction, driving forward recognises that door first.
    fn reset(&mut self, cell: Cell, heading: Heading) -> Result<(), HierError>;
    /// Puts the robot at a door, ready to take one of its exits (the oracle measures
    /// edges from there).
    fn reset_at_door(&mut self, door: usize) -> Result<(), HierError>;
    /// Takes `exit` at the current door (or drives forward from a corridor, `exit` =
    /// [`Exit::Forward`]) until the next landmark, or until `cap_s` simulated seconds.
    fn take(&mut self, exit: Exit, cap_s: f32) -> Arrival;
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
    /// Starts (or stops) recording the robot's path for drawing, if the low level can.
    fn record_trail(&mut self, _on: bool) {}
    /// The positions (x, y in m) recorded since the last call; a NaN pair separates
    /// resets. `None` if this low level records nothing (draw the topology instead).
    fn take_trail(&mut self) -> Option<Vec<(f32, f32)>> {
        None
    }
}
