//! The low-level view's binding, `SkillsView`, compiled to wasm32 and run under node
//! (`wasm-pack test --node crates/web`): placing the robot, stepping a skill (six IR levels
//! of Table 3.2, an action of Table 3.3 with its wheel speeds), one run per seed, the same
//! run as the core's `skills::view::SkillRun`, and every bad input an exception carrying
//! the core's message.
#![cfg(target_arch = "wasm32")]

mod common;

use common::{json, message};

use wasm_bindgen_test::wasm_bindgen_test;

const CORRIDOR: &str = include_str!("../../../mazes/corridor.json");
const TMAZE: &str = include_str!("../../../mazes/tmaze.json");
const FORWARD: &[u8] = include_bytes!("../../../web/tables/forward.table");
const LEFT: &[u8] = include_bytes!("../../../web/tables/left.table");
const RIGHT: &[u8] = include_bytes!("../../../web/tables/right.table");
const TURNAROUND: &[u8] = include_bytes!("../../../web/tables/turnaround.table");

#[track_caller]
fn ok<T>(r: Result<T, wasm_bindgen::JsError>) -> T {
    r.map_err(|e| message(e.into())).expect("the binding threw")
}

#[track_caller]
fn refused<T>(r: Result<T, wasm_bindgen::JsError>, wanted: &str) {
    let Err(e) = r else {
        panic!("accepted, wanted an error with {wanted:?}")
    };
    let msg = message(e.into());
    assert!(msg.contains(wanted), "message {msg:?} lacks {wanted:?}");
}

fn view(source: &str, text: &str) -> web::SkillsView {
    let mut v = ok(web::SkillsView::new(source, text));
    ok(v.set_tables(FORWARD, LEFT, RIGHT, TURNAROUND));
    v
}

#[track_caller]
fn check_levels(levels: &serde_json::Value) {
    let l = levels.as_array().expect("an array of levels");
    assert_eq!(l.len(), 6, "{levels}");
    assert!(
        l.iter()
            .all(|x| x.as_u64().is_some_and(|x| (1..=6).contains(&x))),
        "{levels}: a level outside Table 3.2's 1–6"
    );
}

#[wasm_bindgen_test]
fn a_placed_robot_steps_with_six_ir_levels_and_a_table_3_3_action() {
    let mut v = view("mazes/corridor.json", CORRIDOR);
    let sensed = json(&ok(v.place_start(5)));
    check_levels(&sensed["levels"]);
    assert_eq!(sensed["readings"].as_array().map(Vec::len), Some(6));
    let r = json(&ok(v.step(40)));
    assert_eq!(
        r["trail"].as_array().map(Vec::len),
        Some(80),
        "{}",
        r["trail"]
    );
    assert_eq!(r["steps"], 40);
    let d = &r["decision"];
    check_levels(&d["levels"]);
    check_levels(&r["robot"]["levels"]);
    let a = d["action"].as_u64().expect("an action index") as usize;
    assert!(a < skills::ACTIONS, "{d}");
    let action = skills::Action::from_index(a);
    assert_eq!(d["action_name"], action.name());
    let (l, rw) = action.wheel_speeds();
    let wheels: Vec<f64> = d["wheels"]
        .as_array()
        .expect("wheel speeds")
        .iter()
        .filter_map(serde_json::Value::as_f64)
        .collect();
    assert_eq!(wheels, [f64::from(l), f64::from(rw)]);
    assert_eq!(
        (d["table"].as_str(), d["mode"].as_str()),
        (Some("forward"), Some("corridor"))
    );
    // The trail's last point is where the robot now is.
    let trail = r["trail"].as_array().expect("trail");
    assert_eq!(trail[78], r["robot"]["pose"][0]);
    assert_eq!(trail[79], r["robot"]["pose"][1]);
    // Zero steps drive nothing and still say where the robot is.
    let r0 = json(&ok(v.step(0)));
    assert_eq!(
        (r0["steps"].as_u64(), r0["decision"].is_null()),
        (Some(40), true)
    );
}

/// The binding drives exactly the core's run: Fig. 3.11's start `k` with seed `seed + k`.
#[wasm_bindgen_test]
fn the_view_is_the_core_run_and_one_seed_gives_one_run() {
    let drive = |seed: u64, k: usize| {
        let mut v = view("mazes/corridor.json", CORRIDOR);
        v.set_seed(seed);
        ok(v.place_start(k));
        json(&ok(v.step(150)))
    };
    let a = drive(11, 3);
    assert_eq!(a, drive(11, 3), "one seed, two runs");
    assert_ne!(
        a["trail"],
        drive(12, 3)["trail"],
        "another seed drew the same noise"
    );

    let m = maze::Maze::from_json("c", CORRIDOR.as_bytes()).expect("valid");
    let skills = skills::Skills::from_bytes(FORWARD, LEFT, RIGHT, TURNAROUND).expect("tables");
    let starts = skills::view::converge_starts(&m, &skills::eval::ConvergeConfig::default())
        .expect("starts");
    let mut run =
        skills::view::SkillRun::new(&m, skills::view::ViewSkill::Corridor, starts[3], 11 + 3)
            .expect("fits");
    let core: Vec<f32> = (0..150)
        .flat_map(|_| {
            let p = run.step(&skills, &m).pose;
            [p[0], p[1]]
        })
        .collect();
    let page: Vec<f32> = a["trail"]
        .as_array()
        .expect("trail")
        .iter()
        .map(|x| x.as_f64().expect("a number") as f32)
        .collect();
    assert_eq!(page, core);
}

#[wasm_bindgen_test]
fn a_door_skill_places_by_default_and_runs_its_table() {
    let mut v = view("mazes/tmaze.json", TMAZE);
    ok(v.set_skill("door-right"));
    assert_eq!(v.skill(), "door-right");
    let p = ok(v.default_pose());
    ok(v.place(p[0], p[1], p[2]));
    let mut tables = std::collections::BTreeSet::new();
    for _ in 0..40 {
        let r = json(&ok(v.step(20)));
        tables.insert(r["decision"]["table"].as_str().unwrap_or("").to_string());
    }
    assert!(
        tables.contains("right"),
        "the right table never drove: {tables:?}"
    );
}

#[wasm_bindgen_test]
fn bad_input_throws_the_core_message_and_keeps_the_run() {
    refused(web::SkillsView::new("bad.json", "{"), "bad.json");
    let mut bare = ok(web::SkillsView::new("mazes/corridor.json", CORRIDOR));
    refused(
        bare.set_tables(b"not a table", LEFT, RIGHT, TURNAROUND),
        "forward",
    );
    ok(bare.place_start(0));
    refused(bare.step(1), "tables are not loaded");

    let mut v = view("mazes/corridor.json", CORRIDOR);
    refused(v.step(1), "place the robot");
    refused(v.set_skill("fly"), "unknown skill \"fly\"");
    refused(v.place(f32::NAN, 0.45, 0.0), "not finite");
    refused(v.place(0.01, 0.01, 0.0), "not inside an open cell");
    refused(v.place_start(48), "start 48 does not exist: there are 48");
    ok(v.set_skill("door-left"));
    refused(
        v.default_pose(),
        "mazes/corridor.json has no door offering left",
    );
    ok(v.place_start(0));
    refused(v.step(web::MAX_STEPS_PER_CALL + 1), "at most");
    // The run survives a refused placement.
    refused(v.place(0.01, 0.01, 0.0), "not inside an open cell");
    assert!(v.placed());
    let r = json(&ok(v.step(3)));
    assert_eq!(r["steps"], 3);
    v.reset();
    assert!(!v.placed());
    let starts = json(&ok(v.starts()));
    assert_eq!(starts.as_array().map(Vec::len), Some(48));
    let rows = ["#####", "#...#", "#####"].map(|r| format!("\"{r}\""));
    let short = format!("{{\"name\": \"short\", \"rows\": [{}]}}", rows.join(","));
    let s = ok(web::SkillsView::new("short.json", &short));
    refused(
        s.starts(),
        "maze short.json: the longest straight corridor is 0.90 m",
    );
}
