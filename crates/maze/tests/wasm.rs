//! The maze crate compiled to wasm32 and run under node (`wasm-pack test --node
//! crates/maze`): a shipped maze parses to the same maze as natively, and broken mazes
//! are refused with an error naming the rule and the cell — never a panic, since a panic
//! in wasm aborts the whole page.
#![cfg(target_arch = "wasm32")]

use maze::{Cell, Maze, Rule};
use wasm_bindgen_test::wasm_bindgen_test;

const MAZE1: &str = include_str!("../../../mazes/maze1.json");

#[wasm_bindgen_test]
fn shipped_maze1_parses_and_has_a_topology() {
    let maze = Maze::from_json("mazes/maze1.json", MAZE1.as_bytes()).expect("maze1 is valid");
    assert!(maze.cols() > 0 && maze.rows() > 0);
    assert!(!maze.wall_segments().is_empty(), "a maze has walls");
    for s in &maze.starts {
        assert!(maze.is_open(s.cell), "start {} on a solid cell", s.cell);
    }
    let topo = maze.topology();
    assert_eq!(
        topo.doors().len(),
        3 * topo.junctions().len(),
        "three doors per junction"
    );
    for door in topo.doors() {
        let label = door.label.to_string();
        let ok = ["fr", "fl", "lr"].iter().any(|p| {
            label
                .strip_prefix(p)
                .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        });
        assert!(ok, "door label {label:?} is not fr/fl/lr + junction number");
    }
    // Writing and reading back gives the same maze.
    let again =
        Maze::from_json("again", maze.to_json().as_bytes()).expect("written maze reads back");
    assert_eq!(again.row_strings(), maze.row_strings());
    assert_eq!(again.wall_segments(), maze.wall_segments());
}

#[track_caller]
fn check_refused(rows: &[&str], rule: Rule, cells: &[Cell]) {
    let text = format!("{{\"name\":\"bad\",\"rows\":{}}}", serde_json_rows(rows));
    let err = Maze::from_json("bad.json", text.as_bytes()).expect_err("maze must be refused");
    assert_eq!(err.rule, rule, "{err}");
    let msg = err.to_string();
    assert!(
        msg.starts_with("bad.json: "),
        "error does not name the file: {msg}"
    );
    let cell = err
        .cell
        .unwrap_or_else(|| panic!("error names no cell: {msg}"));
    assert!(
        cells.contains(&cell),
        "error names {cell}, expected one of {cells:?}: {msg}"
    );
    assert!(
        msg.contains(&cell.to_string()),
        "message does not show the cell: {msg}"
    );
}

fn serde_json_rows(rows: &[&str]) -> String {
    let quoted: Vec<String> = rows.iter().map(|r| format!("\"{r}\"")).collect();
    format!("[{}]", quoted.join(","))
}

#[wasm_bindgen_test]
fn broken_mazes_are_refused_with_the_cell() {
    // A 2×2 open block at columns 1–2 (rule 4).
    // Two overlapping blocks: rows 1–2 and rows 2–3.
    let block = [
        Cell::new(1, 1),
        Cell::new(2, 1),
        Cell::new(1, 2),
        Cell::new(2, 2),
        Cell::new(1, 3),
        Cell::new(2, 3),
    ];
    check_refused(
        &["######", "#....#", "#..#.#", "#....#", "######"],
        Rule::OneCellWide,
        &block,
    );
    // An open cell cut off from the rest (rule 3): the ring, and (col 5, row 5) alone.
    let ring = [
        "#######", "#.....#", "#.###.#", "#.....#", "#######", "#####.#", "#######",
    ];
    check_refused(&ring, Rule::Connected, &[Cell::new(5, 5), Cell::new(1, 1)]);
}

#[wasm_bindgen_test]
fn garbage_bytes_are_an_error_not_a_panic() {
    for text in [
        &b""[..],
        b"{",
        b"\xff\xfe",
        b"{\"rows\":[]}",
        b"{\"rows\":[\"#x#\"]}",
        b"[1,2,3]",
    ] {
        assert!(Maze::from_json("junk", text).is_err(), "accepted {text:?}");
    }
}
