//! web: the wasm-bindgen layer between the page and the core crates (ARCHITECTURE.md,
//! `crates/web`). It translates, nothing more: [`check_maze`] runs the maze crate's
//! validator and returns the maze as the page draws it (or the error with its rule and
//! cell); [`Nav`] wraps the high level (training in slices, the CLI's reports, tours
//! one decision at a time with the robot's trail, dynamic obstacles); [`SkillsView`] the
//! low level of ch. 3 (one skill driving step by step with its IR state and action, the
//! Fig. 3.11 starts); [`GridView`] the §2.1.3 GridWorld experiment.
//! Every number comes from the core, every core error becomes a JS exception (or an
//! `{ok: false, error}` object) carrying the core's message, and nothing panics across
//! the boundary.

mod grid;
mod nav;
mod skills_view;

pub use grid::GridView;
pub use nav::Nav;
pub use skills_view::{MAX_STEPS_PER_CALL, SkillsView};

use serde_json::{Value, json};

use maze::Maze;
use sim::EpuckConfig;

use wasm_bindgen::prelude::*;

/// Installs `console_error_panic_hook` once the module is instantiated, so that a bug
/// that still panics shows its message in the browser console instead of "unreachable".
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version, so that the page can show which build it runs.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// A core error as a JS exception carrying its message.
pub(crate) fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// A serializable value handed to JS as the plain value `JSON.parse` of its JSON text
/// would give (objects, arrays, numbers, strings, null): typed, with no text to parse.
pub(crate) fn to_js<T: serde::Serialize + ?Sized>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(err)
}

/// The maze as the page draws and edits it: size, rows, the class of every cell
/// (0 solid, 1 dead-end, 2 corridor, 3 corner, 4 junction, row-major), walls as flat
/// segments in metres, junctions (numbered from 1), doors with their labels, goals,
/// starts, blocks, and the file text ([`Maze::to_json`]).
pub(crate) fn maze_summary(m: &Maze) -> Value {
    let class = |c: maze::Cell| match m.class(c) {
        maze::CellClass::Solid => 0,
        maze::CellClass::DeadEnd => 1,
        maze::CellClass::Corridor => 2,
        maze::CellClass::Corner => 3,
        maze::CellClass::Junction => 4,
    };
    let mut classes = Vec::new();
    for row in 0..m.rows() {
        for col in 0..m.cols() {
            classes.push(class(maze::Cell::new(col, row)));
        }
    }
    let topo = m.topology();
    let cell = |c: maze::Cell| json!([c.col, c.row]);
    json!({
        "name": m.name, "description": m.description, "source": m.source(),
        "cols": m.cols(), "rows": m.rows(), "cell_size": m.cell_size,
        "grid": m.row_strings(), "classes": classes,
        "walls": m.wall_segments().iter().flat_map(|s| [s.a.0, s.a.1, s.b.0, s.b.1]).collect::<Vec<f32>>(),
        "junctions": topo.junctions().iter().enumerate().map(|(i, &c)| json!({"number": i + 1, "cell": cell(c)})).collect::<Vec<_>>(),
        "doors": topo.doors().iter().map(|d| json!({
            "label": d.label.to_string(), "junction": cell(d.junction), "approach": cell(d.approach), "heading": d.heading.to_string(),
        })).collect::<Vec<_>>(),
        "goals": m.goals.iter().map(|g| json!({"name": g.name, "cell": cell(g.cell)})).collect::<Vec<_>>(),
        "starts": m.starts.iter().map(|s| json!({"cell": cell(s.cell), "heading": s.heading.to_string()})).collect::<Vec<_>>(),
        "blocked": m.blocked.iter().map(|&c| cell(c)).collect::<Vec<_>>(),
        "file": m.to_json(),
    })
}

/// Runs the maze crate's validator on a maze file text. A refused maze is not an
/// exception: returns `{ok: true, maze: <summary>}` or `{ok: false, error: <message>,
/// rule: N, cell: [col, row] | null}`, the message naming `source`, the rule and the cell.
#[wasm_bindgen]
pub fn check_maze(source: &str, maze_json: &str) -> Result<JsValue, JsError> {
    let v = match Maze::from_json(source, maze_json.as_bytes()) {
        Ok(m) => json!({"ok": true, "maze": maze_summary(&m)}),
        Err(e) => json!({
            "ok": false, "error": e.to_string(), "rule": e.rule.number(),
            "cell": e.cell.map(|c| [c.col, c.row]),
        }),
    };
    to_js(&v)
}

/// The five distances (m) between the six IR levels of Table 3.2, nearest first: level 1
/// reads closer than the first, level 6 at least the last. The page's legends are drawn
/// from them.
#[wasm_bindgen]
pub fn level_edges() -> Vec<f32> {
    skills::discretize::LEVEL_EDGES_M.to_vec()
}

/// The six sensor directions relative to the heading (radians, sensor index order), the
/// body radius (m) and the distance from the body centre to each sensor's mount on the belt
/// (m), for drawing: 8 numbers. A reading is the distance beyond the mount, so a ray is drawn
/// from the mount, not from the centre.
#[wasm_bindgen]
pub fn robot_geometry() -> Vec<f32> {
    let config = EpuckConfig::default();
    let mut v = sim::SENSOR_ANGLES.to_vec();
    v.push(config.robot.body_radius);
    v.push(config.sensor_mount);
    v
}
