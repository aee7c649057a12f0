//! The grid: parsing and validating a GridWorld file, and the deterministic moves.

use serde::Deserialize;
use thiserror::Error;

/// Largest accepted side of a grid (the thesis uses 10 × 10).
pub const MAX_SIDE: usize = 32;

/// The number of actions (N, E, S, W).
pub const ACTIONS: usize = 4;

/// A move of the agent; the discriminant is the action index in the Q table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Up (row − 1).
    N = 0,
    /// Right (column + 1).
    E = 1,
    /// Down (row + 1).
    S = 2,
    /// Left (column − 1).
    W = 3,
}

impl Action {
    /// All actions in index order.
    pub const ALL: [Action; ACTIONS] = [Action::N, Action::E, Action::S, Action::W];

    /// The action with index `i` (taken modulo 4).
    pub fn from_index(i: usize) -> Action {
        Action::ALL[i % ACTIONS]
    }

    /// The letter shown in policy maps: `N`, `E`, `S` or `W`.
    pub fn letter(self) -> char {
        ['N', 'E', 'S', 'W'][self as usize]
    }

    /// `(Δcol, Δrow)` of the move.
    pub fn delta(self) -> (i32, i32) {
        [(0, -1), (1, 0), (0, 1), (-1, 0)][self as usize]
    }
}

/// What a cell holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// `.`: the agent may stand here.
    Free,
    /// `#`: an obstacle; moving into it is a bump.
    Obstacle,
    /// `G`: the goal (also free).
    Goal,
}

/// The outcome of one move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Move {
    /// The state after the move (unchanged after a bump).
    pub to: usize,
    /// The move hit an obstacle or the border.
    pub bumped: bool,
    /// The move entered the goal.
    pub goal: bool,
}

/// Why a grid was refused. Cells are named `(col C, row R)`, 0-based, row 0 on top.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GridError {
    /// The JSON is malformed or does not follow the schema `{"name", "rows"}`.
    #[error("{source_name}: {message}")]
    Json {
        /// The file or source name.
        source_name: String,
        /// serde's message with line and column.
        message: String,
    },
    /// A rule of the grid is broken.
    #[error("{source_name}: {problem}")]
    Invalid {
        /// The file or source name.
        source_name: String,
        /// What is wrong, naming the cell.
        problem: String,
    },
    /// The file cannot be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

/// The largest grid file read: 1 MiB (a 32×32 grid is under 2 kB).
pub const MAX_FILE_BYTES: u64 = files::MIB;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    rows: Vec<String>,
}

/// A validated GridWorld: rectangular, at most `MAX_SIDE` (32) per side, only `#`, `.` and
/// exactly one `G`, and every free cell connected to the goal.
///
/// States are cell indices `row · cols + col`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    name: String,
    rows: usize,
    cols: usize,
    cells: Vec<Cell>,
    goal: usize,
}

impl Grid {
    /// Parses a grid file (`{"name": …, "rows": [ten strings of ten characters]}`, an
    /// optional `"description"`); `source_name` names it in errors.
    pub fn from_json(source_name: &str, text: &str) -> Result<Grid, GridError> {
        let file: GridFile = serde_json::from_str(text).map_err(|e| GridError::Json {
            source_name: source_name.to_owned(),
            message: e.to_string(),
        })?;
        let rows: Vec<&str> = file.rows.iter().map(String::as_str).collect();
        Grid::from_rows(source_name, &file.name, &rows)
    }

    /// Reads and parses a grid file.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Grid, GridError> {
        let path = path.as_ref();
        let text =
            files::read_string(path, MAX_FILE_BYTES, "a grid file").map_err(|e| GridError::Io {
                path: path.display().to_string(),
                message: e.reason(),
            })?;
        Grid::from_json(&path.display().to_string(), &text)
    }

    /// Builds a grid from its rows (`#` obstacle, `.` free, `G` goal).
    pub fn from_rows(source_name: &str, name: &str, rows: &[&str]) -> Result<Grid, GridError> {
        let invalid = |problem: String| GridError::Invalid {
            source_name: source_name.to_owned(),
            problem,
        };
        if rows.is_empty() {
            return Err(invalid("\"rows\" is empty".into()));
        }
        let cols = rows[0].chars().count();
        if cols == 0 {
            return Err(invalid("row 0 is empty".into()));
        }
        if rows.len() > MAX_SIDE || cols > MAX_SIDE {
            return Err(invalid(format!(
                "the grid is {cols}×{} cells, at most {MAX_SIDE}×{MAX_SIDE} are allowed",
                rows.len()
            )));
        }
        let mut cells = Vec::with_capacity(rows.len() * cols);
        let mut goal: Option<(usize, usize)> = None;
        for (r, line) in rows.iter().enumerate() {
            let n = line.chars().count();
            if n != cols {
                return Err(invalid(format!(
                    "row {r} has {n} characters, row 0 has {cols} (rows must form a rectangle)"
                )));
            }
            for (c, ch) in line.chars().enumerate() {
                cells.push(match ch {
                    '.' => Cell::Free,
                    '#' => Cell::Obstacle,
                    'G' => {
                        if let Some((gc, gr)) = goal {
                            return Err(invalid(format!(
                                "second goal at (col {c}, row {r}); the first is at (col {gc}, row {gr}) and exactly one is allowed"
                            )));
                        }
                        goal = Some((c, r));
                        Cell::Goal
                    }
                    other => {
                        return Err(invalid(format!(
                            "unexpected character {other:?} at (col {c}, row {r}); use '#' (obstacle), '.' (free) or 'G' (goal)"
                        )));
                    }
                });
            }
        }
        let Some((gc, gr)) = goal else {
            return Err(invalid("no goal: exactly one cell must be 'G'".into()));
        };
        if !cells.contains(&Cell::Free) {
            return Err(invalid(
                "no free cell besides the goal: an episode needs a start".into(),
            ));
        }
        let grid = Grid {
            name: name.to_owned(),
            rows: rows.len(),
            cols,
            cells,
            goal: gr * cols + gc,
        };
        let dist = crate::eval::bfs_distances(&grid);
        if let Some(s) = (0..grid.cells.len()).find(|&s| grid.is_free(s) && dist[s].is_none()) {
            let (c, r) = grid.cell_of(s);
            return Err(invalid(format!(
                "free cell (col {c}, row {r}) cannot reach the goal at (col {gc}, row {gr})"
            )));
        }
        Ok(grid)
    }

    /// The grid's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of states (cells), `rows · cols`.
    pub fn states(&self) -> usize {
        self.cells.len()
    }

    /// The goal's state.
    pub fn goal(&self) -> usize {
        self.goal
    }

    /// The state of `(col, row)`.
    pub fn state(&self, col: usize, row: usize) -> usize {
        row * self.cols + col
    }

    /// `(col, row)` of state `s`.
    pub fn cell_of(&self, s: usize) -> (usize, usize) {
        (s % self.cols, s / self.cols)
    }

    /// What state `s` holds.
    pub fn cell(&self, s: usize) -> Cell {
        self.cells[s]
    }

    /// Whether the agent can stand on `s` (free or goal).
    pub fn is_free(&self, s: usize) -> bool {
        self.cells[s] != Cell::Obstacle
    }

    /// The free cells that are not the goal, in row-major order: the possible starts.
    pub fn start_cells(&self) -> Vec<usize> {
        (0..self.states())
            .filter(|&s| self.cells[s] == Cell::Free)
            .collect()
    }

    /// The neighbour of `s` in direction `a`, if it is inside the grid and free.
    pub fn neighbour(&self, s: usize, a: Action) -> Option<usize> {
        let (c, r) = self.cell_of(s);
        let (dc, dr) = a.delta();
        let c = c as i32 + dc;
        let r = r as i32 + dr;
        if c < 0 || r < 0 || c >= self.cols as i32 || r >= self.rows as i32 {
            return None;
        }
        let n = self.state(c as usize, r as usize);
        self.is_free(n).then_some(n)
    }

    /// The deterministic move from `s` by action index `a`: into a free neighbour, or a
    /// bump that stays in place.
    pub fn step(&self, s: usize, a: usize) -> Move {
        match self.neighbour(s, Action::from_index(a)) {
            Some(to) => Move {
                to,
                bumped: false,
                goal: to == self.goal,
            },
            None => Move {
                to: s,
                bumped: true,
                goal: false,
            },
        }
    }

    /// The rows as text (`#`, `.`, `G`).
    pub fn to_rows(&self) -> Vec<String> {
        (0..self.rows)
            .map(|r| {
                (0..self.cols)
                    .map(|c| match self.cells[self.state(c, r)] {
                        Cell::Free => '.',
                        Cell::Obstacle => '#',
                        Cell::Goal => 'G',
                    })
                    .collect()
            })
            .collect()
    }
}

const BUILTIN: [(&str, &str); 4] = [
    ("A", include_str!("../../../mazes/gridworld/A.json")),
    ("B", include_str!("../../../mazes/gridworld/B.json")),
    ("C", include_str!("../../../mazes/gridworld/C.json")),
    ("D", include_str!("../../../mazes/gridworld/D.json")),
];

/// The names of the built-in mazes of Fig. 2.2, in order of rising difficulty.
pub fn builtin_names() -> [&'static str; 4] {
    ["A", "B", "C", "D"]
}

/// One of the built-in mazes `A`–`D` (case-insensitive), embedded from
/// `mazes/gridworld/*.json`; `None` for another name.
pub fn builtin(name: &str) -> Option<Grid> {
    let (key, text) = BUILTIN.iter().find(|(k, _)| k.eq_ignore_ascii_case(name))?;
    Grid::from_json(&format!("mazes/gridworld/{key}.json"), text).ok()
}
