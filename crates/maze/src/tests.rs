//! Tests of the maze crate: one data-driven case per validation rule, door labels and
//! graph edges on a hand-checked maze, walls, frames, and a never-panic sweep.

use crate::*;

/// Wraps rows (and extra JSON fields) into a maze file.
fn file(rows: &[&str], extra: &str) -> String {
    let rows: Vec<String> = rows.iter().map(|r| format!("{r:?}")).collect();
    format!(
        "{{\"name\": \"t\", \"rows\": [{}]{extra}}}",
        rows.join(", ")
    )
}

#[track_caller]
fn check(rows: &[&str], expect: &str) {
    check_json(&file(rows, ""), expect);
}

#[track_caller]
fn check_json(text: &str, expect: &str) {
    match Maze::from_json("t.json", text.as_bytes()) {
        Ok(_) if expect.is_empty() => {}
        Ok(_) => panic!("accepted, expected an error containing {expect:?}"),
        Err(e) if expect.is_empty() => panic!("refused: {e}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("t.json: "),
                "error does not name the file: {msg}"
            );
            assert!(
                msg.contains(expect),
                "error {msg:?} does not contain {expect:?}"
            );
        }
    }
}

const RING: [&str; 6] = [
    "##########",
    "#........#",
    "#.##.###.#",
    "#.##.###.#",
    "#........#",
    "##########",
];

#[test]
fn rule_1_json() {
    check_json("", "rule 1 (JSON");
    check_json("{", "rule 1");
    check_json("[1, 2]", "rule 1");
    check_json("{\"rows\": [\"#..#\"]}", "missing field `name`");
    check_json(
        &file(&["#..#"], ", \"colour\": 3"),
        "unknown field `colour`",
    );
    check_json(
        &file(&["#..#"], ", \"cell_size_m\": -1"),
        "cell_size_m is -1",
    );
    check_json(&file(&["#..#"], ", \"cell_size_m\": 0"), "rule 1");
    // 1e-40 is positive in f64 but 0 in f32: refused, like anything under 1 mm.
    check_json(
        &file(&["#..#"], ", \"cell_size_m\": 1e-40"),
        "cell_size_m is 0.0000000000000000000000000000000000000001; it must be in [0.001, 10] metres",
    );
    check_json(&file(&["#..#"], ", \"cell_size_m\": 0.0009"), "rule 1");
    check_json(&file(&["#..#"], ", \"cell_size_m\": 10.5"), "rule 1");
    check_json(
        &file(
            &["#...#"],
            ", \"starts\": [{\"cell\": [2, 0], \"heading\": \"X\"}]",
        ),
        "heading \"X\"",
    );
    check_json(
        &file(
            &["#...#"],
            ", \"starts\": [{\"cell\": [2, 0], \"heading\": \"E\", \"speed\": 1}]",
        ),
        "unknown field `speed`",
    );
    check_json(
        &file(&["#...#"], ", \"goals\": {\"a\": [2, 0], \"a\": [3, 0]}"),
        "goal `a` is listed twice",
    );
    check_json(
        &file(&["#...#"], ", \"goals\": {\"a\": [2.5, 0]}"),
        "rule 1",
    );
    check_json(&file(&["#...#"], ", \"goals\": {\"a\": [2]}"), "rule 1");
    assert_eq!(
        Maze::from_json("t.json", b"{\"name\": \"\xff\", \"rows\": [\"..\"]}")
            .err()
            .map(|e| e.rule),
        Some(Rule::Json)
    );
    check(&["#..#"], "");
}

#[test]
fn rule_2_grid() {
    check(
        &[],
        "rule 2 (rectangular grid of '#' and '.'): `rows` is empty",
    );
    check(&[""], "row 0 is empty");
    check(
        &["#...#", "#.#"],
        "row 1 has 3 cells but row 0 has 5; the grid must be rectangular (at (col 3, row 1))",
    );
    check(&["#...#", "#.#.#.#"], "row 1 has 7 cells but row 0 has 5");
    check(&["#...#", "#.x.#"], "(col 2, row 1) is 'x'");
    check(&["#. .#"], "(col 2, row 0) is ' '");
    check(&["#..é#"], "(col 3, row 0) is 'é'");
    let wide = format!("#{}#", ".".repeat(99));
    check(&[&wide], "row 0 is longer than 100 cells");
    let ok = format!("#{}#", ".".repeat(98));
    check(&[&ok], "");
    let tall: Vec<&str> = std::iter::repeat_n("#", 101).collect();
    check(&tall, "101 rows; at most 100");
}

#[test]
fn rule_3_connected() {
    check(
        &["####", "####"],
        "rule 3 (one connected region): the maze has no open cell",
    );
    check(
        &["###", "#.#", "###"],
        "(col 1, row 1) is the only open cell",
    );
    check(
        &["#..#", "####", "#..#"],
        "(col 1, row 2) is not connected to (col 1, row 0)",
    );
}

#[test]
fn rule_4_one_cell_wide() {
    check(
        &["#####", "#...#", "#.#.#", "#...#", "##..#", "#####"],
        "2×2 block of open cells with its top-left at (col 2, row 3)",
    );
    check(
        &["#####", "#...#", "#..##", "#####"],
        "rule 4 (corridors one cell wide): 2×2 block of open cells with its top-left at (col 1, row 1)",
    );
}

#[test]
fn rule_5_no_crossing() {
    check(
        &["#.#", "...", "#.#"],
        "rule 5 (no 4-way crossing): 4-way crossing at (col 1, row 1)",
    );
}

#[test]
fn rule_6_turn_spacing() {
    // Two corners in a row (an S-bend without a straight cell between).
    check(
        &["######", "#..###", "##...#", "######"],
        "rule 6 (a corridor cell between turns): (col 2, row 1) (a corner) is next to (col 2, row 2) (a corner)",
    );
    // A junction next to a corner.
    check(
        &["######", "##.###", "#...##", "###.##", "######"],
        "(col 2, row 2) (a junction) is next to (col 3, row 2) (a corner)",
    );
    // Two junctions in a row.
    check(
        &["#######", "##.####", "#....##", "###.###", "#######"],
        "(col 2, row 2) (a junction) is next to (col 3, row 2) (a junction)",
    );
    // One straight cell between is enough.
    check(&["#######", "##...##", "##.#.##", "#..#..#", "#######"], "");
}

#[test]
fn rule_7_placement() {
    let with = |extra: &str| file(&RING, extra);
    check_json(&with(", \"goals\": {\"home\": [2, 1]}"), "");
    check_json(
        &with(", \"goals\": {\"home\": [1, 1]}"),
        "rule 7 (goals, starts and blocks on straight corridor cells): goal `home` at (col 1, row 1) is on a corner cell",
    );
    check_json(
        &with(", \"goals\": {\"home\": [4, 1]}"),
        "goal `home` at (col 4, row 1) is on a junction cell",
    );
    check_json(
        &with(", \"goals\": {\"home\": [0, 0]}"),
        "goal `home` at (col 0, row 0) is on solid cell",
    );
    check_json(
        &with(", \"goals\": {\"home\": [10, 1]}"),
        "goal `home` at (col 10, row 1) is outside the 10×6 grid",
    );
    check_json(
        &with(", \"goals\": {\"home\": [-1, 1]}"),
        "(col -1, row 1) is outside",
    );
    check_json(
        &with(", \"goals\": {\"home\": [99999999999, 1]}"),
        "(col 99999999999, row 1) is outside",
    );
    check_json(
        &with(", \"goals\": {\"\": [2, 1]}"),
        "goal name \"\" must be 1–32 characters",
    );
    check_json(
        &with(", \"goals\": {\"my home\": [2, 1]}"),
        "goal name \"my home\"",
    );
    check_json(
        &with(&format!(", \"goals\": {{\"{}\": [2, 1]}}", "a".repeat(33))),
        "must be 1–32",
    );
    check_json(
        &with(&format!(", \"goals\": {{\"{}\": [2, 1]}}", "a".repeat(32))),
        "",
    );
    check_json(
        &with(", \"goals\": {\"a\": [2, 1], \"b\": [2, 1]}"),
        "goals `a` and `b` are both at (col 2, row 1)",
    );
    check_json(
        &with(", \"starts\": [{\"cell\": [2, 1], \"heading\": \"E\"}]"),
        "",
    );
    check_json(
        &with(", \"starts\": [{\"cell\": [2, 1], \"heading\": \"N\"}]"),
        "start 0 at (col 2, row 1) heads N, into a wall",
    );
    check_json(
        &with(
            ", \"starts\": [{\"cell\": [1, 2], \"heading\": \"S\"}, {\"cell\": [8, 4], \"heading\": \"W\"}]",
        ),
        "start 1 at (col 8, row 4) is on a corner cell",
    );
    check_json(&with(", \"blocked\": [[6, 1]]"), "");
    check_json(
        &with(", \"blocked\": [[4, 4]]"),
        "blocked cell at (col 4, row 4) is on a junction cell",
    );
    check_json(
        &with(", \"goals\": {\"g\": [6, 1]}, \"blocked\": [[6, 1]]"),
        "blocked cell (col 6, row 1) is on goal `g`",
    );
    check_json(
        &with(", \"starts\": [{\"cell\": [6, 1], \"heading\": \"W\"}], \"blocked\": [[6, 1]]"),
        "blocked cell (col 6, row 1) is on start 0",
    );
    check_json(
        &with(", \"blocked\": [[6, 1], [6, 1]]"),
        "blocked cell (col 6, row 1) is listed twice",
    );
}

#[test]
fn error_carries_rule_and_cell() {
    let e = Maze::from_rows("x.json", &["#.#", "...", "#.#"]).err();
    assert_eq!(
        e.as_ref().map(|e| (e.rule, e.cell)),
        Some((Rule::NoCrossing, Some(Cell::new(1, 1))))
    );
    assert_eq!(e.map(|e| e.file), Some("x.json".to_string()));
}

#[test]
fn classes() {
    let m = Maze::from_rows("ring", &RING).expect("valid");
    let cases = [
        ((0, 0), CellClass::Solid),
        ((-1, 3), CellClass::Solid),
        ((1, 1), CellClass::Corner),
        ((2, 1), CellClass::Corridor),
        ((1, 2), CellClass::Corridor),
        ((4, 1), CellClass::Junction),
        ((4, 4), CellClass::Junction),
        ((8, 4), CellClass::Corner),
    ];
    for ((col, row), class) in cases {
        assert_eq!(
            m.class(Cell::new(col, row)),
            class,
            "(col {col}, row {row})"
        );
    }
    let stub = Maze::from_rows("stub", &["#####", "#...#", "#####"]).expect("valid");
    assert_eq!(stub.class(Cell::new(1, 1)), CellClass::DeadEnd);
}

/// The RING maze with goal `g` at (col 2, row 4); every value below was worked out by
/// hand from the drawing (junction 1 at (4, 1), junction 2 at (4, 4)).
#[test]
fn door_labels_and_graph() {
    let m = Maze::from_json(
        "ring.json",
        file(&RING, ", \"goals\": {\"g\": [2, 4]}").as_bytes(),
    )
    .expect("valid");
    let t = m.topology();
    assert_eq!(t.junctions(), &[Cell::new(4, 1), Cell::new(4, 4)]);
    let doors: Vec<(String, Cell, Heading)> = t
        .doors()
        .iter()
        .map(|d| (d.label.to_string(), d.approach, d.heading))
        .collect();
    let expect = [
        ("fr1", Cell::new(3, 1), Heading::E),
        ("fl1", Cell::new(5, 1), Heading::W),
        ("lr1", Cell::new(4, 2), Heading::N),
        ("fr2", Cell::new(5, 4), Heading::W),
        ("fl2", Cell::new(3, 4), Heading::E),
        ("lr2", Cell::new(4, 3), Heading::S),
    ];
    let expect: Vec<(String, Cell, Heading)> = expect
        .iter()
        .map(|&(l, c, h)| (l.to_string(), c, h))
        .collect();
    assert_eq!(doors, expect);

    let door = |s: &str| t.door(s.parse().expect("label")).expect("door exists");
    let goal_e = "goal g E".to_string();
    let goal_w = "goal g W".to_string();
    let cases: [(&str, Exit, &str, u32); 12] = [
        ("fr1", Exit::Forward, "fr2", 11),
        ("fr1", Exit::Right, "lr2", 3),
        ("fl1", Exit::Forward, &goal_e, 7),
        ("fl1", Exit::Left, "lr2", 3),
        ("lr1", Exit::Left, &goal_e, 7),
        ("lr1", Exit::Right, "fr2", 11),
        ("fl2", Exit::Forward, "fl1", 11),
        ("fl2", Exit::Left, "lr1", 3),
        ("fr2", Exit::Forward, &goal_w, 2),
        ("fr2", Exit::Right, "lr1", 3),
        ("lr2", Exit::Left, "fl1", 11),
        ("lr2", Exit::Right, &goal_w, 2),
    ];
    for (from, exit, to, moves) in cases {
        let e = t.follow(door(from), exit);
        let got = match e.to {
            Place::Door(d) => t.doors()[d].label.to_string(),
            Place::Goal(g, h) => format!("goal {} {h}", m.goals[g].name),
            Place::DeadEnd(c) => format!("dead-end {c}"),
        };
        assert_eq!(got, to, "{from} {exit:?}");
        assert!(
            (e.length_m - moves as f32 * 0.3).abs() < 1e-5,
            "{from} {exit:?}: {}",
            e.length_m
        );
        assert_eq!(e.cells.len() as u32, moves + 1, "{from} {exit:?}");
        assert_eq!(e.cells[0], t.doors()[door(from)].junction);
    }
    assert_eq!(t.exits(door("fr1")), [Exit::Forward, Exit::Right]);
    assert_eq!(t.exits(door("lr2")), [Exit::Left, Exit::Right]);
    // An exit the door does not offer stays put.
    assert_eq!(
        t.follow(door("fr1"), Exit::Left).to,
        Place::Door(door("fr1"))
    );
    assert_eq!(t.follow(DoorId(999), Exit::Left).cells, Vec::<Cell>::new());
    assert_eq!(
        t.door_approached(Cell::new(4, 2), Heading::N),
        Some(door("lr1"))
    );
    assert_eq!(
        t.door_approached(Cell::new(3, 1), Heading::E),
        Some(door("fr1"))
    );
    assert_eq!(t.door_approached(Cell::new(2, 1), Heading::E), None);
    // Alg. 7's example: fl + left reverses to lr + right.
    assert_eq!(
        t.reverse(door("fl1"), Exit::Left),
        Some((door("lr1"), Exit::Right))
    );
    assert_eq!(
        t.reverse(door("fr1"), Exit::Forward),
        Some((door("fl1"), Exit::Forward))
    );
    assert_eq!(t.reverse(door("fr1"), Exit::Left), None);
    assert_eq!(t.goal_at(Cell::new(2, 4)), Some(GoalId(0)));
    assert_eq!(t.goal_at(Cell::new(3, 4)), None);
    // From a corridor cell: east along the top to junction 1's west door, 2 moves.
    let e = t.follow_from(Cell::new(2, 1), Heading::E);
    assert_eq!((e.to, e.cells.len()), (Place::Door(door("fr1")), 3));
    // From the goal itself (not a stop at the start): west, round two corners, north,
    // then east into junction 1 from the west: 7 moves.
    let e = t.follow_from(Cell::new(2, 4), Heading::W);
    assert_eq!((e.to, e.cells.len()), (Place::Door(door("fr1")), 8));
}

#[test]
fn dead_ends_and_loops() {
    let m = Maze::from_rows("c", &["#######", "#.....#", "#######"]).expect("valid");
    let e = m.topology().follow_from(Cell::new(3, 1), Heading::E);
    assert_eq!((e.to, e.length_m), (Place::DeadEnd(Cell::new(5, 1)), 0.6));
    let e = m.topology().follow_from(Cell::new(5, 1), Heading::E);
    assert_eq!((e.to, e.cells.len()), (Place::DeadEnd(Cell::new(5, 1)), 1));
    // A ring without junction or goal: one lap back to the start.
    let ring = Maze::from_rows("r", &["#####", "#...#", "#.#.#", "#...#", "#####"]).expect("valid");
    let e = ring.topology().follow_from(Cell::new(2, 1), Heading::E);
    assert_eq!((e.to, e.cells.len()), (Place::DeadEnd(Cell::new(2, 1)), 9));
    assert!(ring.topology().doors().is_empty());
}

#[test]
fn door_label_text() {
    for (text, ok) in [
        ("fr4", true),
        ("fl12", true),
        ("LR1", true),
        ("fr0", false),
        ("fr", false),
        ("rf1", false),
        ("fr-1", false),
        ("fr1x", false),
        ("", false),
        ("é", false),
        ("fr99999999999", false),
    ] {
        let parsed = text.parse::<DoorLabel>();
        assert_eq!(parsed.is_ok(), ok, "{text}");
        if let Ok(l) = parsed {
            assert_eq!(l.to_string(), text.to_ascii_lowercase());
        }
    }
}

#[test]
fn frame_and_cells() {
    let m = Maze::from_rows("ring", &RING).expect("valid");
    assert_eq!((m.cols(), m.rows()), (10, 6));
    let (x, y) = m.cell_center(Cell::new(0, 0));
    assert!(
        (x - 0.15).abs() < 1e-6 && (y - 1.65).abs() < 1e-6,
        "top-left cell is at the north-west"
    );
    for c in m.cells() {
        let (x, y) = m.cell_center(c);
        assert_eq!(m.cell_at(x, y), Some(c));
    }
    assert_eq!(m.cell_at(-0.01, 0.1), None);
    assert_eq!(m.cell_at(0.1, 1.81), None);
    assert_eq!(m.cell_at(0.31, 1.79), Some(Cell::new(1, 0)));
    assert_eq!(m.cell_at(f32::NAN, 0.1), None);
}

#[test]
fn walls() {
    // A 3-cell corridor: two long walls and two end caps.
    let m = Maze::from_rows("c", &["#####", "#...#", "#####"]).expect("valid");
    let mut segs: Vec<((i32, i32), (i32, i32))> = m
        .wall_segments()
        .iter()
        .map(|s| {
            let a = ((s.a.0 / 0.3).round() as i32, (s.a.1 / 0.3).round() as i32);
            let b = ((s.b.0 / 0.3).round() as i32, (s.b.1 / 0.3).round() as i32);
            (a.min(b), a.max(b))
        })
        .collect();
    segs.sort();
    assert_eq!(
        segs,
        vec![
            ((1, 1), (1, 2)),
            ((1, 1), (4, 1)),
            ((1, 2), (4, 2)),
            ((4, 1), (4, 2))
        ]
    );
    // A block in the middle leaves two one-cell boxes of four walls each.
    let b = m
        .with_blocked(vec![Cell::new(2, 1)])
        .expect("block on a straight cell");
    assert!(b.is_solid(Cell::new(2, 1)) && b.is_open(Cell::new(2, 1)));
    assert_eq!(b.class(Cell::new(2, 1)), CellClass::Corridor);
    assert_eq!(b.wall_segments().len(), 8);
    // Open edges inside a grid whose open cells touch the border: the outside is solid.
    let edge = Maze::from_rows("e", &["...", "#.#"]).expect("valid");
    let total: f32 = edge
        .wall_segments()
        .iter()
        .map(|s| (s.a.0 - s.b.0).abs() + (s.a.1 - s.b.1).abs())
        .sum();
    // Perimeter of the T of four cells: 10 cell edges.
    assert!((total - 10.0 * 0.3).abs() < 1e-5, "{total}");
}

#[test]
fn editing_revalidates() {
    let m = Maze::from_rows("ring", &RING).expect("valid");
    assert_eq!(
        m.set_open(Cell::new(2, 2), true).map_err(|e| e.rule).err(),
        Some(Rule::OneCellWide)
    );
    assert_eq!(
        m.set_open(Cell::new(20, 2), true).map_err(|e| e.rule).err(),
        Some(Rule::Grid)
    );
    // Walling up the top of the middle bar turns junction 1 into a corridor cell.
    let cut = m.set_open(Cell::new(4, 2), false).expect("still valid");
    assert_eq!(cut.topology().junctions(), &[Cell::new(4, 4)]);
    assert_eq!(
        m.with_blocked(vec![Cell::new(1, 1)])
            .map_err(|e| e.cell)
            .err(),
        Some(Some(Cell::new(1, 1)))
    );
    let g = m
        .with_goals(vec![Goal {
            name: "a".into(),
            cell: Cell::new(6, 1),
        }])
        .expect("valid goal");
    assert_eq!(g.topology().goal_at(Cell::new(6, 1)), Some(GoalId(0)));
    assert!(
        m.with_starts(vec![Start {
            cell: Cell::new(6, 1),
            heading: Heading::N
        }])
        .is_err()
    );
}

#[test]
fn json_round_trip() {
    let text = file(
        &RING,
        ", \"description\": \"d \\\"q\\\"\", \"cell_size_m\": 0.25, \"goals\": {\"zeta\": [2, 4], \"alpha\": [6, 1]}, \"starts\": [{\"cell\": [8, 2], \"heading\": \"S\"}], \"blocked\": [[1, 3]]",
    );
    let m = Maze::from_json("a.json", text.as_bytes()).expect("valid");
    let again = Maze::from_json("b.json", m.to_json().as_bytes()).expect("round trip");
    assert_eq!(again.to_json(), m.to_json());
    assert_eq!(again.goals, m.goals);
    assert_eq!(again.goals[0].name, "zeta", "goal order is file order");
    assert_eq!(
        (again.starts.clone(), again.blocked.clone(), again.cell_size),
        (m.starts.clone(), m.blocked.clone(), 0.25)
    );
    assert_eq!(again.description, "d \"q\"");
}

#[test]
fn huge_inputs_are_refused_cleanly() {
    let big = format!(
        "{{\"name\": \"x\", \"rows\": [\"{}\"]}}",
        ".".repeat(10 * 1024 * 1024)
    );
    let e = Maze::from_json("big.json", big.as_bytes()).err();
    assert_eq!(e.map(|e| e.rule), Some(Rule::InputSize));
    let long = format!(
        "{{\"name\": \"x\", \"rows\": [\"{}\"]}}",
        ".".repeat(3 * 1024 * 1024)
    );
    check_json(&long, "row 0 is longer than 100 cells");
    let many = format!(
        "{{\"name\": \"x\", \"rows\": [{}\"..\"]}}",
        "\"..\", ".repeat(200_000)
    );
    check_json(&many, "200001 rows; at most 100");
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    check_json(&deep, "rule 1");
    let deep_rows = format!("{{\"name\": \"x\", \"rows\": {}}}", "[".repeat(100_000));
    check_json(&deep_rows, "rule 1");
}

/// The shipped mazes, compiled in so the wasm test run sees them too.
pub(crate) const SHIPPED: [(&str, &str); 6] = [
    (
        "corridor.json",
        include_str!("../../../mazes/corridor.json"),
    ),
    ("tmaze.json", include_str!("../../../mazes/tmaze.json")),
    (
        "lowlevel.json",
        include_str!("../../../mazes/lowlevel.json"),
    ),
    ("maze1.json", include_str!("../../../mazes/maze1.json")),
    ("maze2.json", include_str!("../../../mazes/maze2.json")),
    ("city.json", include_str!("../../../mazes/city.json")),
];

#[test]
fn every_prefix_of_every_shipped_maze_is_handled() {
    for (name, text) in SHIPPED {
        let bytes = text.as_bytes();
        assert!(Maze::from_json(name, bytes).is_ok(), "{name}");
        for n in 0..bytes.len() {
            let cut = &bytes[..n];
            // A prefix may still be a valid maze only if just trailing whitespace was cut.
            if let Ok(m) = Maze::from_json(name, cut) {
                assert!(
                    text[n..].trim().is_empty(),
                    "{name}: prefix of {n} bytes accepted as {}",
                    m.name
                );
            }
        }
        // Flip each byte to a non-UTF-8 one.
        for n in (0..bytes.len()).step_by(7) {
            let mut b = bytes.to_vec();
            b[n] = 0xff;
            let _ = Maze::from_json(name, &b);
        }
    }
}

#[test]
fn shipped_mazes() {
    let junctions = |name: &str| {
        let text = SHIPPED
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .unwrap_or("");
        let m = Maze::from_json(name, text.as_bytes()).expect("valid");
        assert!(!m.description.is_empty(), "{name} has a description");
        assert!(
            m.description.contains("Fig") || m.description.contains('§'),
            "{name} names its figure"
        );
        (
            m.topology().junctions().len(),
            m.topology().doors().len(),
            m,
        )
    };
    let (j, d, m) = junctions("maze1.json");
    assert_eq!((j, d, m.goals.len(), m.starts.len()), (4, 12, 1, 4));
    let (j, d, m) = junctions("maze2.json");
    assert_eq!((j, d, m.goals.len(), m.starts.len()), (11, 33, 1, 4));
    assert!(m.cells().any(|c| m.class(c) == CellClass::DeadEnd));
    let (_, _, m) = junctions("city.json");
    let names: Vec<&str> = m.goals.iter().map(|g| g.name.as_str()).collect();
    for g in ["home", "library", "college", "restaurant", "gym"] {
        assert!(names.contains(&g), "city has {g}");
    }
    assert!(!m.starts.is_empty());
    let (j, _, m) = junctions("corridor.json");
    assert_eq!(j, 0);
    assert!(m.cols().max(m.rows()) >= 10, "at least 8 open cells long");
    let (j, _, m) = junctions("tmaze.json");
    assert_eq!(j, 1);
    let _ = m;
    let (_, _, m) = junctions("lowlevel.json");
    let kinds: std::collections::HashSet<DoorKind> =
        m.topology().doors().iter().map(|d| d.label.kind).collect();
    assert_eq!(kinds.len(), 3);
    let corners: Vec<Cell> = m
        .cells()
        .filter(|&c| m.class(c) == CellClass::Corner)
        .collect();
    assert!(!corners.is_empty());
}

/// Checks the invariants of a maze that was accepted.
fn invariants(m: &Maze) {
    let t = m.topology();
    assert_eq!(t.doors().len(), 3 * t.junctions().len());
    for (i, d) in t.doors().iter().enumerate() {
        let i = DoorId(i);
        assert_eq!(t.door(d.label), Some(i));
        assert_eq!(t.door_approached(d.approach, d.heading), Some(i));
        assert_eq!(d.approach.step(d.heading), d.junction);
        for exit in t.exits(i) {
            let e = t.follow(i, exit);
            assert!(e.cells.len() >= 2);
            assert!((e.length_m - (e.cells.len() - 1) as f32 * m.cell_size).abs() < 1e-3);
            match e.to {
                Place::Door(k) => assert!(k.0 < t.doors().len()),
                Place::Goal(g, _) => assert!(m.goal(g).is_some()),
                Place::DeadEnd(c) => assert_eq!(m.class(c), CellClass::DeadEnd),
            }
            let (back, back_exit) = t.reverse(i, exit).expect("every offered exit reverses");
            assert_eq!(t.reverse(back, back_exit), Some((i, exit)));
        }
    }
}

#[test]
fn duplicate_goal_names_are_found_in_linear_time() {
    // 200 000 distinct names, then the first again: a pairwise check makes 2·10¹⁰
    // comparisons (minutes); a hash set takes milliseconds.
    let mut goals: Vec<String> = (0..200_000).map(|i| format!("\"g{i}\": [1, 0]")).collect();
    goals.push("\"g0\": [1, 0]".into());
    let text = file(
        &["#...#"],
        &format!(", \"goals\": {{{}}}", goals.join(", ")),
    );
    let t0 = std::time::Instant::now();
    check_json(&text, "goal `g0` is listed twice");
    let took = t0.elapsed();
    assert!(took.as_secs_f32() < 5.0, "took {took:?}");
}

#[test]
fn lattice_sizes_parse_one_way() {
    #[track_caller]
    fn check(s: &str, expect: Result<(i32, i32), ()>) {
        assert_eq!(random::parse_nodes(s).map_err(|_| ()), expect, "{s}");
    }
    check("5x4", Ok((5, 4)));
    check("5X4", Ok((5, 4)));
    check("5×4", Ok((5, 4)));
    check(" 2 x 3 ", Ok((2, 3)));
    check("10x33", Ok((10, 33)));
    check("2x2", Err(()));
    check("1x5", Err(()));
    check(&format!("{}x5", random::NODES.end() + 1), Err(()));
    check("5", Err(()));
    check("5x", Err(()));
    check("axb", Err(()));
    // Every accepted size gives a maze within the seeds `generate_from` tries.
    for (w, h) in [(2, 3), (3, 2), (2, 10), (10, 2), (3, 3)] {
        assert!(random::generate_from(1, w, h, 3).is_some(), "{w}x{h}");
    }
    assert!(random::generate_from(1, 2, 2, 3).is_none());
}

#[cfg(unix)]
#[test]
fn maze_files_must_be_regular_files() {
    let err = Maze::load(std::path::Path::new("/dev/zero")).expect_err("a device");
    assert_eq!(err.rule, Rule::Read);
    assert!(
        err.to_string()
            .starts_with("/dev/zero: cannot read file: not a regular file (a character device)"),
        "{err}"
    );
    let dir = std::env::temp_dir().join(format!("maze-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let big = dir.join("big.json");
    std::fs::write(&big, vec![b' '; MAX_INPUT_BYTES + 1]).expect("write");
    let err = Maze::load(&big).expect_err("too large");
    assert_eq!(err.rule, Rule::InputSize);
    assert!(err.to_string().contains("limit for a maze file"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(not(target_arch = "wasm32"))]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = Maze::from_json("r.json", &bytes);
        }

        #[test]
        fn random_text_never_panics(s in "[{}\\[\\]\",:. #a-z0-9\\-]{0,200}") {
            let _ = Maze::from_json("r.json", s.as_bytes());
        }

        /// A shipped maze with a few bytes changed, inserted or removed: either a clean
        /// error naming the file, or a maze whose file form loads back to the same maze.
        #[test]
        fn mutated_maze_files_refuse_or_round_trip(
            which in 0..SHIPPED.len(),
            edits in proptest::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..6),
        ) {
            let mut bytes = SHIPPED[which].1.as_bytes().to_vec();
            for (at, byte, kind) in edits {
                let i = at as usize % (bytes.len() + 1);
                match kind {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i, byte),
                    _ if i < bytes.len() => { bytes.remove(i); }
                    _ => {}
                }
            }
            match Maze::from_json("m.json", &bytes) {
                Err(e) => prop_assert!(e.to_string().starts_with("m.json: "), "{e}"),
                Ok(m) => {
                    let again = Maze::from_json("again.json", m.to_json().as_bytes());
                    prop_assert!(again.is_ok(), "{:?}", again.err());
                    let again = again.expect("checked");
                    prop_assert_eq!(again.to_json(), m.to_json());
                }
            }
        }

        #[test]
        fn random_grids_validate_or_refuse(cells in proptest::collection::vec(any::<bool>(), 1..64), w in 1usize..9) {
            let rows: Vec<String> = cells.chunks(w).filter(|c| c.len() == w)
                .map(|c| c.iter().map(|&o| if o { '.' } else { '#' }).collect()).collect();
            let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
            match Maze::from_rows("g", &refs) {
                Ok(m) => invariants(&m),
                Err(e) => prop_assert!(e.to_string().starts_with("g: ")),
            }
        }
    }
}

#[test]
fn shipped_mazes_hold_invariants() {
    for (name, text) in SHIPPED {
        let m = Maze::from_json(name, text.as_bytes()).expect("valid");
        invariants(&m);
        let wasm = m.wall_segments();
        assert!(!wasm.is_empty());
    }
}

#[test]
fn random_mazes_are_valid_and_reproducible() {
    let mut made = 0;
    for seed in 0..30u64 {
        let Some(m) = crate::random::generate(seed, 5, 4) else {
            continue;
        };
        made += 1;
        // Valid by construction, and the file round-trips through the validator.
        let again =
            Maze::from_json("again", m.to_json().as_bytes()).expect("a generated maze reloads");
        assert_eq!(again.row_strings(), m.row_strings(), "seed {seed}");
        assert_eq!(
            crate::random::generate(seed, 5, 4).map(|x| x.to_json()),
            Some(m.to_json()),
            "seed {seed}"
        );
        assert!(m.topology().junctions().len() >= 2, "seed {seed}");
        assert_eq!(m.starts.len(), 4, "seed {seed}");
        let goal = m.goals[0].cell;
        assert!(
            m.starts
                .iter()
                .all(|s| s.cell != goal && m.class(s.cell) == CellClass::Corridor),
            "seed {seed}"
        );
    }
    assert!(made >= 20, "only {made} of 30 seeds gave a maze");
    assert!(
        crate::random::generate(0, 1, 4).is_none() && crate::random::generate(0, 40, 4).is_none()
    );
}
