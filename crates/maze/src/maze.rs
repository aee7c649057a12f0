//! The validated [`Maze`]: its grid, cell classes, wall segments and the seven
//! validation rules (`docs/design.md`), checked in a fixed order (rule by rule, cells in
//! row-major order) so that a broken maze always gets the same error.

use std::collections::VecDeque;
use std::path::Path;

use crate::file::{self, Parts};
use crate::topology::Topology;
use crate::{Cell, Heading, MazeError, Rule, Segment};

/// The largest grid side, in cells (rule 2).
pub const MAX_SIDE: usize = 100;

/// What a cell is, by its open 4-neighbours; blocked cells count as open.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellClass {
    /// A wall cell, or outside the grid.
    Solid,
    /// One open neighbour.
    DeadEnd,
    /// Two opposite open neighbours: a straight corridor cell.
    Corridor,
    /// Two adjacent open neighbours: a 90° corner.
    Corner,
    /// Three open neighbours: a T-junction.
    Junction,
}

/// A goal, by its index in [`Maze::goals`] (file order): the one way every crate names
/// a goal (its name is for people and files).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GoalId(pub usize);

impl std::ops::Index<GoalId> for Vec<Goal> {
    type Output = Goal;
    fn index(&self, id: GoalId) -> &Goal {
        &self[id.0]
    }
}

/// A named goal location (§4.3).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Goal {
    /// 1–32 characters of `[A-Za-z0-9_-]`.
    pub name: String,
    /// A straight corridor cell.
    pub cell: Cell,
}

/// A start pose for episodes (§4.2.1): a straight corridor cell and a heading along it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start {
    /// A straight corridor cell.
    pub cell: Cell,
    /// Along the corridor.
    pub heading: Heading,
}

/// The open/solid grid, without blocks.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Grid {
    pub cols: i32,
    pub rows: i32,
    open: Vec<bool>,
}

impl Grid {
    pub fn index(&self, c: Cell) -> Option<usize> {
        if c.col < 0 || c.row < 0 || c.col >= self.cols || c.row >= self.rows {
            None
        } else {
            Some((c.row * self.cols + c.col) as usize)
        }
    }

    pub fn is_open(&self, c: Cell) -> bool {
        self.index(c).is_some_and(|i| self.open[i])
    }

    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        let cols = self.cols;
        (0..self.rows).flat_map(move |row| (0..cols).map(move |col| Cell { col, row }))
    }

    pub fn class(&self, c: Cell) -> CellClass {
        if !self.is_open(c) {
            return CellClass::Solid;
        }
        let open = |h: Heading| self.is_open(c.step(h));
        let n = Heading::ALL.iter().filter(|&&h| open(h)).count();
        match n {
            0 | 1 => CellClass::DeadEnd,
            2 if open(Heading::E) == open(Heading::W) => CellClass::Corridor,
            2 => CellClass::Corner,
            _ => CellClass::Junction,
        }
    }
}

/// A validated maze. Every value of this type passed all seven rules.
///
/// The public fields are for reading; change a maze through [`Maze::with_blocked`],
/// [`Maze::set_open`] and friends, which revalidate.
#[derive(Clone, Debug)]
pub struct Maze {
    source: String,
    grid: Grid,
    blocked_mask: Vec<bool>,
    topology: Topology,
    /// The maze's name.
    pub name: String,
    /// What it is, which thesis figure it follows.
    pub description: String,
    /// Side of a cell in metres (the corridor width, 0.30 m by default).
    pub cell_size: f32,
    /// Goals, in file order.
    pub goals: Vec<Goal>,
    /// Start poses, in file order.
    pub starts: Vec<Start>,
    /// Obstacles (§4.4): solid for the simulator, not part of the topology.
    pub blocked: Vec<Cell>,
}

impl Maze {
    /// Parses and validates maze-file bytes; `source` names the file in errors.
    pub fn from_json(source: &str, text: &[u8]) -> Result<Maze, MazeError> {
        let parts = file::parse(source, text)?;
        validate(source, parts)
    }

    /// Reads, parses and validates a maze file. Files over
    /// [`crate::MAX_INPUT_BYTES`] are refused without being read whole.
    pub fn load(path: &Path) -> Result<Maze, MazeError> {
        let source = path.display().to_string();
        let bytes = files::read(path, file::MAX_INPUT_BYTES as u64, "a maze file")
            .map_err(|e| MazeError::read(&source, e))?;
        Maze::from_json(&source, &bytes)
    }

    /// A maze from rows of `#`/`.` alone (no goals, starts or blocks), named `source`.
    pub fn from_rows(source: &str, rows: &[&str]) -> Result<Maze, MazeError> {
        validate(
            source,
            Parts {
                name: source.to_string(),
                description: String::new(),
                cell_size: file::DEFAULT_CELL_SIZE_M,
                rows: rows.iter().map(|r| r.to_string()).collect(),
                goals: Vec::new(),
                starts: Vec::new(),
                blocked: Vec::new(),
            },
        )
    }

    /// The maze in the file format, pretty-printed; [`Maze::from_json`] reads it back.
    pub fn to_json(&self) -> String {
        file::write(&self.parts())
    }

    /// The source name used in errors (the file path for loaded mazes).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Number of columns.
    pub fn cols(&self) -> i32 {
        self.grid.cols
    }

    /// Number of rows.
    pub fn rows(&self) -> i32 {
        self.grid.rows
    }

    /// All grid cells in row-major order.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        self.grid.cells()
    }

    /// Topology: is the cell open (`.`)? Blocked cells count as open; outside is not.
    pub fn is_open(&self, c: Cell) -> bool {
        self.grid.is_open(c)
    }

    /// Is the cell blocked by an obstacle?
    pub fn is_blocked(&self, c: Cell) -> bool {
        self.grid.index(c).is_some_and(|i| self.blocked_mask[i])
    }

    /// Physics: is the cell solid? Walls, blocked cells and everything outside are.
    pub fn is_solid(&self, c: Cell) -> bool {
        !self.is_open(c) || self.is_blocked(c)
    }

    /// The topological class of a cell (blocks ignored); outside the grid is `Solid`.
    pub fn class(&self, c: Cell) -> CellClass {
        self.grid.class(c)
    }

    /// The world position `(x, y)` in metres of a cell's centre.
    pub fn cell_center(&self, c: Cell) -> (f32, f32) {
        let s = self.cell_size;
        (
            (c.col as f32 + 0.5) * s,
            (self.grid.rows as f32 - c.row as f32 - 0.5) * s,
        )
    }

    /// The grid cell containing the world point `(x, y)`, or `None` outside the grid.
    /// Points on a cell boundary belong to the cell east / south of it.
    pub fn cell_at(&self, x: f32, y: f32) -> Option<Cell> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        let s = self.cell_size;
        let col = (x / s).floor();
        let row_from_bottom = (y / s).floor();
        let (cols, rows) = (self.grid.cols as f32, self.grid.rows as f32);
        if col < 0.0 || col >= cols || row_from_bottom < 0.0 || row_from_bottom >= rows {
            return None;
        }
        Some(Cell {
            col: col as i32,
            row: self.grid.rows - 1 - row_from_bottom as i32,
        })
    }

    /// The physical walls: every edge between a cell the robot can be in (open, not
    /// blocked) and a solid one (wall, blocked, outside), in metres, collinear
    /// neighbouring edges merged into one segment. Horizontal lines first, north to
    /// south, then vertical lines, west to east.
    pub fn wall_segments(&self) -> Vec<Segment> {
        let s = self.cell_size;
        let (cols, rows) = (self.grid.cols, self.grid.rows);
        let free = |c: Cell| !self.is_solid(c);
        let y_of = |line: i32| (rows - line) as f32 * s;
        let mut out = Vec::new();
        // Horizontal line k lies between row k-1 and row k.
        for k in 0..=rows {
            let mut run: Option<i32> = None;
            for col in 0..=cols {
                let wall = col < cols && free(Cell::new(col, k - 1)) != free(Cell::new(col, k));
                match (wall, run) {
                    (true, None) => run = Some(col),
                    (false, Some(start)) => {
                        out.push(Segment {
                            a: (start as f32 * s, y_of(k)),
                            b: (col as f32 * s, y_of(k)),
                        });
                        run = None;
                    }
                    _ => {}
                }
            }
        }
        // Vertical line k lies between column k-1 and column k.
        for k in 0..=cols {
            let mut run: Option<i32> = None;
            for row in 0..=rows {
                let wall = row < rows && free(Cell::new(k - 1, row)) != free(Cell::new(k, row));
                match (wall, run) {
                    (true, None) => run = Some(row),
                    (false, Some(start)) => {
                        out.push(Segment {
                            a: (k as f32 * s, y_of(start)),
                            b: (k as f32 * s, y_of(row)),
                        });
                        run = None;
                    }
                    _ => {}
                }
            }
        }
        out
    }

    /// The same maze with these obstacles instead (rule 7 checked for them).
    pub fn with_blocked(&self, blocked: Vec<Cell>) -> Result<Maze, MazeError> {
        let mut p = self.parts();
        p.blocked = blocked
            .iter()
            .map(|c| [c.col as i64, c.row as i64])
            .collect();
        validate(&self.source, p)
    }

    /// The same maze with these goals instead, revalidated.
    pub fn with_goals(&self, goals: Vec<Goal>) -> Result<Maze, MazeError> {
        let mut p = self.parts();
        p.goals = goals
            .into_iter()
            .map(|g| (g.name, [g.cell.col as i64, g.cell.row as i64]))
            .collect();
        validate(&self.source, p)
    }

    /// The same maze with these starts instead, revalidated.
    pub fn with_starts(&self, starts: Vec<Start>) -> Result<Maze, MazeError> {
        let mut p = self.parts();
        p.starts = starts
            .iter()
            .map(|s| ([s.cell.col as i64, s.cell.row as i64], s.heading))
            .collect();
        validate(&self.source, p)
    }

    /// A new maze with one cell opened or walled up, fully revalidated (editor use).
    /// A cell outside the grid is refused under rule 2.
    pub fn set_open(&self, c: Cell, open: bool) -> Result<Maze, MazeError> {
        if self.grid.index(c).is_none() {
            return Err(MazeError::new(
                &self.source,
                Rule::Grid,
                Some(c),
                format!(
                    "{c} is outside the {}×{} grid",
                    self.grid.cols, self.grid.rows
                ),
            ));
        }
        let mut p = self.parts();
        let ch = if open { '.' } else { '#' };
        p.rows[c.row as usize] = p.rows[c.row as usize]
            .chars()
            .enumerate()
            .map(|(i, x)| if i == c.col as usize { ch } else { x })
            .collect();
        validate(&self.source, p)
    }

    /// Junctions, doors and the door graph, computed once at load.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The goal named `name`.
    pub fn goal_index(&self, name: &str) -> Option<GoalId> {
        self.goals.iter().position(|g| g.name == name).map(GoalId)
    }

    /// Goal `id` (`None` for an id of another maze).
    pub fn goal(&self, id: GoalId) -> Option<&Goal> {
        self.goals.get(id.0)
    }

    /// Every goal's id, in file order.
    pub fn goal_ids(&self) -> impl Iterator<Item = GoalId> + use<> {
        (0..self.goals.len()).map(GoalId)
    }

    /// The rows of the grid as `#`/`.` strings (blocks not shown).
    pub fn row_strings(&self) -> Vec<String> {
        (0..self.grid.rows)
            .map(|row| {
                (0..self.grid.cols)
                    .map(|col| {
                        if self.is_open(Cell::new(col, row)) {
                            '.'
                        } else {
                            '#'
                        }
                    })
                    .collect()
            })
            .collect()
    }

    fn parts(&self) -> Parts {
        let pair = |c: Cell| [c.col as i64, c.row as i64];
        Parts {
            name: self.name.clone(),
            description: self.description.clone(),
            cell_size: self.cell_size,
            rows: self.row_strings(),
            goals: self
                .goals
                .iter()
                .map(|g| (g.name.clone(), pair(g.cell)))
                .collect(),
            starts: self
                .starts
                .iter()
                .map(|s| (pair(s.cell), s.heading))
                .collect(),
            blocked: self.blocked.iter().map(|&c| pair(c)).collect(),
        }
    }
}

fn is_turn(class: CellClass) -> bool {
    matches!(class, CellClass::Corner | CellClass::Junction)
}

fn class_name(class: CellClass) -> &'static str {
    match class {
        CellClass::Solid => "solid",
        CellClass::DeadEnd => "a dead-end",
        CellClass::Corridor => "a straight corridor",
        CellClass::Corner => "a corner",
        CellClass::Junction => "a junction",
    }
}

fn valid_goal_name(name: &str) -> bool {
    (1..=32).contains(&name.len())
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

/// Runs rules 2–7 on parsed parts and builds the maze and its topology.
pub(crate) fn validate(source: &str, p: Parts) -> Result<Maze, MazeError> {
    let err = |rule: Rule, cell: Option<Cell>, message: String| {
        Err(MazeError::new(source, rule, cell, message))
    };

    // Rule 2: non-empty, rectangular, only '#' and '.', at most 100×100.
    if p.rows.is_empty() {
        return err(Rule::Grid, None, "`rows` is empty".into());
    }
    if p.rows.len() > MAX_SIDE {
        return err(
            Rule::Grid,
            None,
            format!("{} rows; at most {MAX_SIDE} are allowed", p.rows.len()),
        );
    }
    let mut width = 0usize;
    let mut open = Vec::new();
    for (r, line) in p.rows.iter().enumerate() {
        let mut len = 0usize;
        for (c, ch) in line.chars().enumerate() {
            let cell = Cell::new(c as i32, r as i32);
            if c >= MAX_SIDE {
                return err(
                    Rule::Grid,
                    Some(cell),
                    format!("row {r} is longer than {MAX_SIDE} cells"),
                );
            }
            match ch {
                '#' => open.push(false),
                '.' => open.push(true),
                other => {
                    return err(
                        Rule::Grid,
                        Some(cell),
                        format!("{cell} is {other:?}; only '#' (solid) and '.' (open) are allowed"),
                    );
                }
            }
            len += 1;
        }
        if r == 0 {
            if len == 0 {
                return err(Rule::Grid, Some(Cell::new(0, 0)), "row 0 is empty".into());
            }
            width = len;
        } else if len != width {
            let cell = Cell::new(len.min(width) as i32, r as i32);
            return err(
                Rule::Grid,
                Some(cell),
                format!(
                    "row {r} has {len} cells but row 0 has {width}; the grid must be rectangular (at {cell})"
                ),
            );
        }
    }
    let grid = Grid {
        cols: width as i32,
        rows: p.rows.len() as i32,
        open,
    };

    // Rule 3: one connected open region of at least two cells.
    let open_cells: Vec<Cell> = grid.cells().filter(|&c| grid.is_open(c)).collect();
    let Some(&first) = open_cells.first() else {
        return err(Rule::Connected, None, "the maze has no open cell".into());
    };
    if open_cells.len() == 1 {
        return err(
            Rule::Connected,
            Some(first),
            format!("{first} is the only open cell"),
        );
    }
    let mut seen = vec![false; grid.open.len()];
    let mut queue = VecDeque::from([first]);
    if let Some(i) = grid.index(first) {
        seen[i] = true;
    }
    while let Some(c) = queue.pop_front() {
        for h in Heading::ALL {
            let n = c.step(h);
            if let Some(i) = grid.index(n).filter(|&i| grid.open[i] && !seen[i]) {
                seen[i] = true;
                queue.push_back(n);
            }
        }
    }
    if let Some(&cut) = open_cells
        .iter()
        .find(|&&c| grid.index(c).is_some_and(|i| !seen[i]))
    {
        return err(
            Rule::Connected,
            Some(cut),
            format!("{cut} is not connected to {first}"),
        );
    }

    // Rule 4: no 2×2 block of open cells.
    for c in grid.cells() {
        let quad = [
            c,
            Cell::new(c.col + 1, c.row),
            Cell::new(c.col, c.row + 1),
            Cell::new(c.col + 1, c.row + 1),
        ];
        if quad.iter().all(|&q| grid.is_open(q)) {
            return err(
                Rule::OneCellWide,
                Some(c),
                format!(
                    "2×2 block of open cells with its top-left at {c}; corridors are one cell wide"
                ),
            );
        }
    }

    // Rule 5: no 4-way crossing.
    for &c in &open_cells {
        if Heading::ALL.iter().all(|&h| grid.is_open(c.step(h))) {
            return err(
                Rule::NoCrossing,
                Some(c),
                format!("4-way crossing at {c}; only T-junctions are allowed"),
            );
        }
    }

    // Rule 6: no two corner/junction cells next to each other.
    for &c in &open_cells {
        let class = grid.class(c);
        if !is_turn(class) {
            continue;
        }
        for h in [Heading::E, Heading::S] {
            let n = c.step(h);
            let other = grid.class(n);
            if is_turn(other) {
                return err(
                    Rule::TurnSpacing,
                    Some(c),
                    format!(
                        "{c} ({}) is next to {n} ({}); a straight corridor cell must lie between them",
                        class_name(class),
                        class_name(other)
                    ),
                );
            }
        }
    }

    // Rule 7: goals, starts and blocked cells.
    let place = |what: &str, xy: [i64; 2]| -> Result<Cell, MazeError> {
        let named = format!("(col {}, row {})", xy[0], xy[1]);
        let cell = match (i32::try_from(xy[0]), i32::try_from(xy[1])) {
            (Ok(col), Ok(row)) => Some(Cell::new(col, row)),
            _ => None,
        };
        let Some(cell) = cell.filter(|&c| grid.index(c).is_some()) else {
            return Err(MazeError::new(
                source,
                Rule::Placement,
                cell,
                format!(
                    "{what} at {named} is outside the {}×{} grid",
                    grid.cols, grid.rows
                ),
            ));
        };
        let class = grid.class(cell);
        if class != CellClass::Corridor {
            return Err(MazeError::new(
                source,
                Rule::Placement,
                Some(cell),
                format!(
                    "{what} at {cell} is on {} cell; it must be on a straight corridor cell",
                    class_name(class)
                ),
            ));
        }
        Ok(cell)
    };
    // Per-cell indices keep the placement checks linear in the file (a hostile file can
    // list hundreds of thousands of entries).
    let mut goal_at: Vec<Option<usize>> = vec![None; grid.open.len()];
    let mut start_at: Vec<Option<usize>> = vec![None; grid.open.len()];
    let mut goals: Vec<Goal> = Vec::with_capacity(p.goals.len());
    for (name, xy) in &p.goals {
        if !valid_goal_name(name) {
            return err(
                Rule::Placement,
                None,
                format!("goal name {name:?} must be 1–32 characters of A-Z, a-z, 0-9, '_' or '-'"),
            );
        }
        let cell = place(&format!("goal `{name}`"), *xy)?;
        let at = grid.index(cell).expect("placed cells are in the grid");
        if let Some(g) = goal_at[at] {
            return err(
                Rule::Placement,
                Some(cell),
                format!("goals `{}` and `{name}` are both at {cell}", goals[g].name),
            );
        }
        goal_at[at] = Some(goals.len());
        goals.push(Goal {
            name: name.clone(),
            cell,
        });
    }
    let mut starts = Vec::with_capacity(p.starts.len());
    for (i, (xy, heading)) in p.starts.iter().enumerate() {
        let cell = place(&format!("start {i}"), *xy)?;
        if !grid.is_open(cell.step(*heading)) {
            return err(
                Rule::Placement,
                Some(cell),
                format!(
                    "start {i} at {cell} heads {heading}, into a wall; it must head along the corridor"
                ),
            );
        }
        let at = grid.index(cell).expect("placed cells are in the grid");
        start_at[at].get_or_insert(i);
        starts.push(Start {
            cell,
            heading: *heading,
        });
    }
    let mut blocked: Vec<Cell> = Vec::with_capacity(p.blocked.len());
    let mut blocked_mask = vec![false; grid.open.len()];
    for xy in &p.blocked {
        let cell = place("blocked cell", *xy)?;
        let at = grid.index(cell).expect("placed cells are in the grid");
        if let Some(g) = goal_at[at] {
            return err(
                Rule::Placement,
                Some(cell),
                format!("blocked cell {cell} is on goal `{}`", goals[g].name),
            );
        }
        if let Some(i) = start_at[at] {
            return err(
                Rule::Placement,
                Some(cell),
                format!("blocked cell {cell} is on start {i}"),
            );
        }
        if blocked_mask[at] {
            return err(
                Rule::Placement,
                Some(cell),
                format!("blocked cell {cell} is listed twice"),
            );
        }
        blocked_mask[at] = true;
        blocked.push(cell);
    }

    let topology = Topology::build(&grid, p.cell_size, &goals);
    Ok(Maze {
        source: source.to_string(),
        grid,
        blocked_mask,
        topology,
        name: p.name,
        description: p.description,
        cell_size: p.cell_size,
        goals,
        starts,
        blocked,
    })
}
