//! The low level of the thesis (ch. 3): what the robot must do reliably before any
//! planning makes sense — follow a corridor, turn a corner, take a door.
//!
//! * [`discretize`]: Table 3.2 levels per sensor, 6⁶ = 46 656 states, and the mirror
//!   map; [`action`]: the nine wheel-speed actions of Table 3.3;
//! * [`reward`]: Eq. 3.1 and the state reward table of §3.4.1;
//! * [`corridor`]: R-learning (Alg. 4) in the corridor with supervisor resets (§3.5);
//! * [`transform`]: Alg. 5, the corner and door tables derived from the corridor table,
//!   and mirror symmetry for the left ones;
//! * [`driver`]: skill switching (§4.1) and the invert-direction action (Eq. 4.4), the
//!   one driver the high level calls;
//! * [`eval`]: the evaluation of §3.5 (convergence, Fig. 3.11; door fail rates,
//!   Table 3.4);
//! * [`finetune`]: R-learning of the transformed tables at corners, doors and dead ends;
//! * [`pipeline`]: all of the above in order, from a seed to the four shipped tables;
//! * [`view`]: one skill driven a step at a time with its IR state and action, for the
//!   page's low-level view.
//!
//! Invariant: the policy sees only discretized sensor readings; the supervisor pose is
//! used for reward tables, resets, landmark recognition and evaluation only.

pub mod action;
pub mod corridor;
pub mod discretize;
pub mod driver;
pub mod eval;
pub mod finetune;
pub mod frame;
pub mod ir;
pub mod pipeline;
pub mod reward;
pub mod run;
pub mod study;
pub mod switch;
pub mod tables;
pub mod transform;
pub mod view;

pub use action::{ACTIONS, Action};
pub use corridor::{
    CorridorConfig, CorridorRun, CurvePoint, Learner, RewardSource, train_corridor,
};
pub use discretize::STATES;
pub use driver::{Driver, DriverConfig, Driving, Landmark, Leg, Mode, Skills};
pub use reward::{RewardTable, RewardTableConfig, offset_heading_reward};
pub use run::StraightRun;

/// Why a low-level operation failed.
#[derive(Debug, thiserror::Error)]
pub enum SkillsError {
    /// The maze has no straight corridor to train or evaluate in.
    #[error("maze {0} has no straight corridor cell to train or evaluate in")]
    NoCorridor(String),
    /// The corridor of the maze is too short for the evaluation.
    #[error(
        "maze {maze}: the longest straight corridor is {length_m:.2} m, the evaluation needs {needed_m:.2} m"
    )]
    CorridorTooShort {
        /// The maze.
        maze: String,
        /// Its longest straight run.
        length_m: f32,
        /// What is needed.
        needed_m: f32,
    },
    /// The maze offers no door with the wanted action.
    #[error("maze {maze} has no door offering {action}")]
    NoDoor {
        /// The maze.
        maze: String,
        /// The action.
        action: &'static str,
    },
    /// A table file could not be read or written (the table error names the file).
    #[error("{source}")]
    Table {
        /// The file.
        path: String,
        /// What went wrong.
        source: tabular::TableError,
    },
    /// A table file holds another skill than the one it is loaded as (its `name`
    /// metadata), e.g. two files swapped.
    #[error("table {path} holds the {found:?} skill, not {expected:?}")]
    WrongSkill {
        /// The file.
        path: String,
        /// The skill it is loaded as.
        expected: &'static str,
        /// The skill its metadata names.
        found: String,
    },
    /// A configuration field out of range (`PipelineConfig::check` and the others).
    #[error(transparent)]
    Config(#[from] bounds::RangeError),
    /// A table has the wrong dimensions.
    #[error("table {path} is {states} × {actions}, a low-level table is 46656 × 9")]
    Dimensions {
        /// The file.
        path: String,
        /// Its states.
        states: usize,
        /// Its actions.
        actions: usize,
    },
    /// The invert-direction action was asked for outside a straight corridor (Eq. 4.4
    /// is only safe there, §4.2.3).
    #[error(
        "invert direction refused: the robot is in cell {cell}, which is not a straight corridor cell"
    )]
    NotInCorridor {
        /// The robot's cell.
        cell: String,
    },
    /// The supervisor refused a pose.
    #[error("pose refused: {0}")]
    Pose(#[from] sim::SimError),
}
