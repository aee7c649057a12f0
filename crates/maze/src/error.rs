//! Why a maze was refused: one error type that names the file, the validation rule of
//! `docs/design.md` and, for rules about a cell, the cell as `(col C, row R)`.

use std::fmt;

use crate::Cell;

/// The validation rule a maze broke (`docs/design.md`, "Validation").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The file could not be read.
    Read,
    /// The input is larger than [`crate::MAX_INPUT_BYTES`].
    InputSize,
    /// Rule 1: JSON syntax and schema; unknown fields are refused.
    Json,
    /// Rule 2: `rows` non-empty and rectangular, only `#` and `.`, at most 100×100.
    Grid,
    /// Rule 3: the open cells form one connected region.
    Connected,
    /// Rule 4: no 2×2 block of open cells (corridors are one cell wide).
    OneCellWide,
    /// Rule 5: no 4-way crossing (§3.4.3 drops the Front-Left-Right door).
    NoCrossing,
    /// Rule 6: a straight corridor cell between any two corner/junction cells (§4.2.1).
    TurnSpacing,
    /// Rule 7: goals, starts and blocked cells on straight corridor cells, starts along
    /// the corridor, goal names of 1–32 `[A-Za-z0-9_-]`.
    Placement,
}

impl Rule {
    /// The rule's number in `docs/design.md` (0 for reading and size problems).
    pub fn number(self) -> u32 {
        match self {
            Rule::Read | Rule::InputSize => 0,
            Rule::Json => 1,
            Rule::Grid => 2,
            Rule::Connected => 3,
            Rule::OneCellWide => 4,
            Rule::NoCrossing => 5,
            Rule::TurnSpacing => 6,
            Rule::Placement => 7,
        }
    }

    /// A short name of the rule.
    pub fn name(self) -> &'static str {
        match self {
            Rule::Read => "cannot read file",
            Rule::InputSize => "input too large",
            Rule::Json => "JSON syntax and schema",
            Rule::Grid => "rectangular grid of '#' and '.'",
            Rule::Connected => "one connected region",
            Rule::OneCellWide => "corridors one cell wide",
            Rule::NoCrossing => "no 4-way crossing",
            Rule::TurnSpacing => "a corridor cell between turns",
            Rule::Placement => "goals, starts and blocks on straight corridor cells",
        }
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.number() {
            0 => f.write_str(self.name()),
            n => write!(f, "rule {n} ({})", self.name()),
        }
    }
}

/// A refused maze: `FILE: rule N (name): what is wrong at (col C, row R)`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {rule}: {message}")]
pub struct MazeError {
    /// The file (or other source name) the maze came from.
    pub file: String,
    /// The rule it broke.
    pub rule: Rule,
    /// The cell the rule is about, if any (its `(col C, row R)` is also in `message`).
    pub cell: Option<Cell>,
    /// What is wrong, as a sentence fragment.
    pub message: String,
}

impl MazeError {
    /// A file that could not be read (missing, not a regular file, over the size limit).
    pub(crate) fn read(file: &str, e: files::FileError) -> MazeError {
        let rule = match e {
            files::FileError::TooLarge { .. } => Rule::InputSize,
            _ => Rule::Read,
        };
        MazeError::new(file, rule, None, e.reason())
    }

    pub(crate) fn new(file: &str, rule: Rule, cell: Option<Cell>, message: String) -> MazeError {
        MazeError {
            file: file.to_string(),
            rule,
            cell,
            message,
        }
    }
}
