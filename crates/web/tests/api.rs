//! The JS-facing API, compiled to wasm32 and run under node (`wasm-pack test --node
//! crates/web`): a `World` loads the shipped maze, exposes its walls as flat segments,
//! moves under a wheel command exactly as the core simulator does, and a refused maze
//! becomes a JS exception carrying the maze crate's message.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;
use web::World;

const MAZE1: &str = include_str!("../../../mazes/maze1.json");

fn world(seed: u64) -> World {
    match World::new("mazes/maze1.json", MAZE1, seed) {
        Ok(w) => w,
        Err(e) => panic!("maze1 refused: {}", message(e.into())),
    }
}

/// The `message` of a thrown JS `Error`.
fn message(v: JsValue) -> String {
    v.dyn_into::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_else(|v| format!("{v:?}"))
}

#[wasm_bindgen_test]
fn world_mirrors_the_core_maze() {
    let w = world(1);
    let m = maze::Maze::from_json("m", MAZE1.as_bytes()).expect("maze1 is valid");
    assert_eq!((w.cols(), w.rows(), w.cell_size()), (m.cols(), m.rows(), m.cell_size));
    let flat: Vec<f32> = m.wall_segments().iter().flat_map(|s| [s.a.0, s.a.1, s.b.0, s.b.1]).collect();
    assert_eq!(w.walls(), flat);
    for cell in m.cells() {
        assert_eq!(w.is_solid(cell.col, cell.row), m.is_solid(cell), "{cell}");
    }
    assert!(w.is_solid(-1, 0), "outside the grid is solid");
    assert_eq!(w.sensor_angles(), sim::SENSOR_ANGLES.to_vec());
    assert_eq!(w.readings().len(), 6);
}

#[wasm_bindgen_test]
fn stepping_matches_the_core_simulator() {
    let m = maze::Maze::from_json("m", MAZE1.as_bytes()).expect("maze1 is valid");
    let mut core = sim::Sim::new(&m, sim::SimConfig::default(), 42);
    let mut w = world(42);
    let p0 = w.pose();
    for i in 0..200 {
        let collided = w.step(2.0, 2.0);
        assert_eq!(collided, core.step(2.0, 2.0).collided, "step {i}");
        let p = core.pose();
        assert_eq!(w.pose(), vec![p.x, p.y, p.theta], "step {i}");
        assert_eq!(w.readings(), core.readings().to_vec(), "step {i}");
    }
    assert_ne!(w.pose(), p0, "the robot did not move");
    assert_eq!(w.time_s(), core.time_s());
    w.reset().map_err(|e| message(e.into())).expect("reset to the start");
    assert_eq!(w.pose(), p0);
}

#[track_caller]
fn check_refused(text: &str, wanted: &[&str]) {
    let Err(e) = World::new("bad.json", text, 1) else { panic!("accepted {text:?}") };
    let msg = message(e.into());
    for w in wanted {
        assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
    }
}

#[wasm_bindgen_test]
fn refused_mazes_throw_the_core_message() {
    check_refused("", &["bad.json"]);
    check_refused("{\"name\": \"x\", \"rows\": [\"#x#\"]}", &["bad.json", "rule 2"]);
    let rows = ["######", "#....#", "#..#.#", "#....#", "######"].map(|r| format!("\"{r}\""));
    let two_by_two = format!("{{\"name\":\"b\",\"rows\":[{}]}}", rows.join(","));
    check_refused(&two_by_two, &["bad.json", "rule 4", "(col "]);
}
