//! The JS-facing API, compiled to wasm32 and run under node (`wasm-pack test --node
//! crates/web`): the maze check, the high level's binding `Nav` against the core it wraps,
//! and a refused maze becoming a JS exception carrying the maze crate's message.
#![cfg(target_arch = "wasm32")]

mod common;

use common::{json, message};

use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

const MAZE1: &str = include_str!("../../../mazes/maze1.json");

#[track_caller]
fn check_refused(text: &str, wanted: &[&str]) {
    let Err(e) = web::Nav::new("bad.json", text) else {
        panic!("accepted {text:?}")
    };
    let msg = message(e.into());
    for w in wanted {
        assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
    }
}

#[wasm_bindgen_test]
fn refused_mazes_throw_the_core_message() {
    check_refused("", &["bad.json"]);
    check_refused(
        "{\"name\": \"x\", \"rows\": [\"#x#\"]}",
        &["bad.json", "rule 2"],
    );
    let rows = ["######", "#....#", "#..#.#", "#....#", "######"].map(|r| format!("\"{r}\""));
    let two_by_two = format!("{{\"name\":\"b\",\"rows\":[{}]}}", rows.join(","));
    check_refused(&two_by_two, &["bad.json", "rule 4", "(col "]);
}

const CITY: &str = include_str!("../../../mazes/city.json");

/// The value of a binding call that must not throw.
#[track_caller]
fn returned(r: Result<JsValue, wasm_bindgen::JsError>) -> JsValue {
    r.map_err(|e| message(e.into())).expect("the binding threw")
}

/// A core value as the binding hands it to JS (serde-wasm-bindgen, JSON-compatible).
fn as_js<T: serde::Serialize>(v: &T) -> JsValue {
    serde::Serialize::serialize(v, &serde_wasm_bindgen::Serializer::json_compatible())
        .expect("serializable")
}

#[track_caller]
fn check_maze_result(text: &str, ok: bool, wanted: &[&str], cells: &[[i32; 2]]) {
    let v = json(&returned(web::check_maze("m.json", text)));
    assert_eq!(v["ok"], ok, "{v}");
    let msg = v["error"].as_str().unwrap_or("");
    for w in wanted {
        assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
    }
    if !ok && !cells.is_empty() {
        assert!(
            cells.iter().any(|c| v["cell"] == serde_json::json!(c)),
            "cell {} not one of {cells:?}",
            v["cell"]
        );
    }
}

#[wasm_bindgen_test]
fn check_maze_returns_the_summary_or_the_error_with_its_cell() {
    check_maze_result(MAZE1, true, &[], &[]);
    check_maze_result("{", false, &["m.json", "rule 1"], &[]);
    let rows = ["######", "#....#", "#..#.#", "#....#", "######"].map(|r| format!("\"{r}\""));
    check_maze_result(
        &format!("{{\"name\":\"b\",\"rows\":[{}]}}", rows.join(",")),
        false,
        &["rule 4"],
        &[[1, 1], [2, 1], [1, 2], [2, 2]],
    );
    let v = json(&returned(web::check_maze("mazes/city.json", CITY)));
    let m = maze::Maze::from_json("c", CITY.as_bytes()).expect("city is valid");
    let s = &v["maze"];
    assert_eq!(
        s["doors"].as_array().map(Vec::len),
        Some(m.topology().doors().len())
    );
    assert_eq!(
        s["junctions"].as_array().map(Vec::len),
        Some(m.topology().junctions().len())
    );
    assert_eq!(s["goals"].as_array().map(Vec::len), Some(m.goals.len()));
    assert_eq!(
        s["classes"].as_array().map(Vec::len),
        Some((m.cols() * m.rows()) as usize)
    );
    assert_eq!(s["file"].as_str(), Some(m.to_json().as_str()));
}

/// The page's training report is hierarchy::report's for the same trainer and seed.
#[wasm_bindgen_test]
fn nav_training_matches_the_core_trainer() {
    let mut nav = web::Nav::new("mazes/maze1.json", MAZE1)
        .map_err(|e| message(e.into()))
        .expect("maze1");
    nav.train_begin("", 300, 3, false, "topo", "ours")
        .map_err(|e| message(e.into()))
        .expect("train_begin");
    let mut guard = 0;
    while !nav.train_done() {
        nav.train_run(17)
            .map_err(|e| message(e.into()))
            .expect("train_run");
        guard += 1;
        assert!(guard < 100_000, "training never ends");
    }
    let page = json(
        &nav.train_report(0.0)
            .map_err(|e| message(e.into()))
            .expect("report"),
    );

    let m = maze::Maze::from_json("mazes/maze1.json", MAZE1.as_bytes()).expect("maze1");
    let world = hierarchy::World::new(&m);
    let mut ll = hierarchy::CorridorTimeModel::new(&m, hierarchy::CorridorTimeConfig::default());
    let mut t = hierarchy::Trainer::new(
        world.clone(),
        maze::GoalId(0),
        world.start_states().to_vec(),
        hierarchy::TrainerConfig::default(),
        3,
    )
    .expect("trainer");
    for _ in 0..300 {
        t.run_episode(&mut ll).expect("episode");
    }
    let mut oll = hierarchy::CorridorTimeModel::new(&m, hierarchy::CorridorTimeConfig::default());
    let oracle = hierarchy::Oracle::measure(&world, &mut oll, 600.0);
    // Both through the same path to JS and back (serde_json's parser is not exactly round-trip for floats).
    // The page trains with the `ours` preset unless told otherwise, and its report says so.
    let core = json(&as_js(&hierarchy::report::train_report(
        &t,
        &mut ll,
        &oracle,
        0.0,
        hierarchy::Preset::Ours,
    )));
    for (k, v) in core.as_object().into_iter().flatten() {
        assert_eq!(
            &page[k], v,
            "field {k} differs: page {} core {}",
            page[k], v
        );
    }
    assert_eq!(page, core);
    // The Q values the page draws are the trainer's table, in the states' action order.
    assert_eq!(nav.q_values(), t.q().values().to_vec());
    let states = json(&returned(nav.states()));
    for (i, st) in states.as_array().into_iter().flatten().enumerate() {
        let names: Vec<&str> = world
            .actions(hierarchy::StateId(i))
            .iter()
            .map(|a| a.name())
            .collect();
        assert_eq!(st["actions"], serde_json::json!(names), "state {i}");
    }
    assert!(
        page["greedy"]
            .as_array()
            .is_some_and(|g| g.iter().all(|r| r["reached"] == true)),
        "{}",
        page["greedy"]
    );
}

/// Trains `nav` for a tour (Alg. 6, the corridor-time model, 600 episodes, seed 1).
fn train_for_a_tour(nav: &mut web::Nav) {
    nav.train_begin("", 600, 1, true, "topo", "ours")
        .map_err(|e| message(e.into()))
        .expect("train_begin");
    while !nav.train_done() {
        nav.train_run(1000)
            .map_err(|e| message(e.into()))
            .expect("train_run");
    }
}

/// The city with a tour's training done.
fn city_trained_for_a_tour() -> web::Nav {
    let mut nav = web::Nav::new("mazes/city.json", CITY)
        .map_err(|e| message(e.into()))
        .expect("city");
    train_for_a_tour(&mut nav);
    nav
}

#[wasm_bindgen_test]
fn nav_tours_city_and_refuses_bad_blocks() {
    let mut nav = city_trained_for_a_tour();
    nav.tour_begin("home,library,gym,restaurant,home", "memorised")
        .map_err(|e| message(e.into()))
        .expect("tour");
    let states = json(&returned(nav.states()));
    let mut legs = 0;
    for _ in 0..1000 {
        let step = json(
            &nav.tour_step()
                .map_err(|e| message(e.into()))
                .expect("step"),
        );
        let trail = step["trail"].as_array().map_or(0, Vec::len);
        assert_eq!(trail % 3, 0, "trail is x, y, t triples");
        if step["event"] != "finished" {
            // Every drive ends in the cell of the state it arrives at.
            let t: Vec<f64> = step["trail"]
                .as_array()
                .into_iter()
                .flatten()
                // A supervisor jump is a point without a position (null x, y).
                .map(|v| v.as_f64().unwrap_or(f64::NAN))
                .collect();
            let last = t
                .chunks(3)
                .rfind(|p| p[0].is_finite())
                .expect("a trail point");
            let end = [
                (last[0] / 0.3).floor() as i64,
                (16.0 - 1.0 - (last[1] / 0.3).floor()) as i64,
            ];
            let to = states
                .as_array()
                .and_then(|a| a.iter().find(|x| x["label"] == step["to"]))
                .expect("arrival state");
            assert_eq!(to["cell"], serde_json::json!(end), "{step}");
        }
        if step["event"] == "leg" {
            legs += 1;
            assert_eq!(step["leg"]["reached"], true, "{step}");
        }
        if step["event"] == "finished" {
            break;
        }
    }
    assert_eq!(legs, 4);
    let report = json(
        &nav.tour_report(0.0)
            .map_err(|e| message(e.into()))
            .expect("report"),
    );
    assert_eq!(report["all_reached"], true);
    // A junction is not a straight corridor cell: refused with the maze crate's message.
    let Err(e) = nav.set_blocked(&[1, 7]) else {
        panic!("blocked a junction")
    };
    assert!(message(e.into()).contains("rule 7"));
    assert!(nav.set_blocked(&[1, 5]).is_ok());
    assert_eq!(
        nav.sense_at(-1.0, -1.0, 0.0).len(),
        0,
        "a pose outside the maze senses nothing"
    );
    assert_eq!(nav.sense_at(0.45, 1.65, 1.57).len(), 12);
}

#[wasm_bindgen_test]
fn gridview_learns_grid_a() {
    let [alpha, gamma, epsilon] = web::GridView::defaults()[..] else {
        panic!("three defaults")
    };
    let mut g = web::GridView::new("A", "", 500, alpha, gamma, epsilon, 1)
        .map_err(|e| message(e.into()))
        .expect("grid A");
    assert_eq!((g.cols(), g.rows()), (10, 10));
    while !g.is_done() {
        g.run_steps(10_000);
    }
    assert_eq!(g.episodes_done(), 500);
    assert_eq!(g.q_len(), 400);
    let e = json(&returned(g.evaluation()));
    assert_eq!(e["reached_all"], true, "{e}");
    assert!(web::GridView::new("Z", "", 1, alpha, gamma, epsilon, 1).is_err());
    assert!(
        web::GridView::new(
            "hand",
            "{\"name\":\"x\",\"rows\":[\"..\",\"..\"]}",
            1,
            alpha,
            gamma,
            epsilon,
            1
        )
        .is_err(),
        "a grid without a goal"
    );
    // Parameters out of range are refused with the gridworld crate's message.
    let Err(e) = web::GridView::new("A", "", 1, 1.5, gamma, epsilon, 1) else {
        panic!("alpha 1.5 accepted")
    };
    assert!(message(e.into()).contains("alpha must be a number in (0, 1], got 1.5"));
    assert!(
        web::GridView::new("A", "", 1, alpha, f32::NAN, epsilon, 1).is_err(),
        "gamma NaN accepted"
    );
}

/// The corridor-time model's trail of a decision that meets a block goes up to it and back.
#[wasm_bindgen_test]
fn a_blocked_decision_drives_up_to_the_block_and_back() {
    let mut nav = city_trained_for_a_tour();
    nav.set_blocked(&[1, 5])
        .map_err(|e| message(e.into()))
        .expect("(1, 5) is a corridor cell");
    nav.tour_begin("home,library", "memorised")
        .map_err(|e| message(e.into()))
        .expect("tour");
    let rows = 16.0;
    for _ in 0..20 {
        let step = json(
            &nav.tour_step()
                .map_err(|e| message(e.into()))
                .expect("step"),
        );
        if step["from"] != "fr4" {
            continue;
        }
        assert!(step["action"].is_string(), "no action named for {step}");
        let t: Vec<f64> = step["trail"]
            .as_array()
            .expect("trail")
            .iter()
            .filter_map(|v| v.as_f64())
            .collect();
        let cell_rows: Vec<i32> = t
            .chunks(3)
            .map(|p| (rows - 1.0 - (p[1] / 0.3).floor()) as i32)
            .collect();
        assert!(
            cell_rows.iter().all(|&r| r > 5),
            "the trail enters the blocked row: {cell_rows:?}"
        );
        assert!(
            cell_rows.contains(&6),
            "the trail does not reach the block: {cell_rows:?}"
        );
        // It ends where the arrival door is (here the door of the same junction facing back).
        let states = json(&returned(nav.states()));
        let to = states
            .as_array()
            .and_then(|a| a.iter().find(|x| x["label"] == step["to"]))
            .expect("arrival state");
        let last = t.chunks(3).last().expect("points");
        let end = [
            (last[0] / 0.3).floor() as i64,
            (rows - 1.0 - (last[1] / 0.3).floor()) as i64,
        ];
        assert_eq!(
            to["cell"],
            serde_json::json!(end),
            "the trail ends elsewhere than {}",
            step["to"]
        );
        assert!(
            cell_rows.windows(2).all(|w| (w[0] - w[1]).abs() <= 1),
            "the trail jumps: {cell_rows:?}"
        );
        return;
    }
    panic!("the tour never left fr4");
}

/// A block placed while a decision is under way re-drives it (`tour_redrive`): the same
/// decision, now blocked, its trail up to the block and back.
#[wasm_bindgen_test]
fn a_block_placed_during_a_decision_redrives_it() {
    let mut nav = web::Nav::new("mazes/city.json", CITY)
        .map_err(|e| message(e.into()))
        .expect("city");
    assert!(nav.tour_redrive(0.0).is_err(), "a re-drive with no tour");
    train_for_a_tour(&mut nav);
    nav.tour_begin("home,library", "memorised")
        .map_err(|e| message(e.into()))
        .expect("tour");
    let rows = 16.0;
    let trail_rows = |step: &serde_json::Value| -> Vec<i32> {
        let t: Vec<f64> = step["trail"]
            .as_array()
            .expect("trail")
            .iter()
            .filter_map(|v| v.as_f64())
            .collect();
        t.chunks(3)
            .map(|p| (rows - 1.0 - (p[1] / 0.3).floor()) as i32)
            .collect()
    };
    for _ in 0..20 {
        let step = json(
            &nav.tour_step()
                .map_err(|e| message(e.into()))
                .expect("step"),
        );
        if step["from"] != "fr4" {
            continue;
        }
        assert!(
            trail_rows(&step).contains(&5),
            "the free drive passes (1, 5)"
        );
        nav.set_blocked(&[1, 5])
            .map_err(|e| message(e.into()))
            .expect("(1, 5) is a corridor cell");
        let again = json(
            &nav.tour_redrive(1.0)
                .map_err(|e| message(e.into()))
                .expect("re-drive"),
        );
        assert_eq!(again["from"], "fr4");
        assert_eq!(again["action"], step["action"]);
        assert_eq!(again["blocked"], true, "{again}");
        let r = trail_rows(&again);
        assert!(
            r.iter().all(|&r| r > 5) && r.contains(&6),
            "the re-driven trail does not stop at the block: {r:?}"
        );
        return;
    }
    panic!("the tour never left fr4");
}

/// A training towards one goal drives in the maze with the page's blocks (as `hrlnav
/// train` on the maze file with those cells blocked); a tour's training does not (the
/// tour finds them, as `hrlnav tour --block`).
#[wasm_bindgen_test]
fn training_towards_a_goal_sees_the_blocked_cells() {
    let train = |nav: &mut web::Nav, multi: bool| {
        nav.train_begin("library", 500, 1, multi, "topo", "ours")
            .map_err(|e| message(e.into()))
            .expect("train_begin");
        while !nav.train_done() {
            nav.train_run(1000)
                .map_err(|e| message(e.into()))
                .expect("train_run");
        }
        json(
            &nav.train_report(0.0)
                .map_err(|e| message(e.into()))
                .expect("report"),
        )
    };
    let mut nav = web::Nav::new("mazes/city.json", CITY)
        .map_err(|e| message(e.into()))
        .expect("city");
    let open = train(&mut nav, false);
    nav.set_blocked(&[1, 5])
        .map_err(|e| message(e.into()))
        .expect("(1, 5) is a corridor cell");
    let blocked = train(&mut nav, false);
    assert_eq!(nav.train_blocked(), vec![1, 5]);

    let m = maze::Maze::from_json("mazes/city.json", CITY.as_bytes()).expect("city");
    let mb = m
        .with_blocked(vec![maze::Cell::new(1, 5)])
        .expect("a valid block");
    let world = hierarchy::World::new(&m);
    let g = hierarchy::goal_index(&m, "library").expect("library");
    let mut ll = hierarchy::CorridorTimeModel::new(&mb, hierarchy::CorridorTimeConfig::default());
    let mut t = hierarchy::Trainer::new(
        world.clone(),
        g,
        world.start_states().to_vec(),
        hierarchy::TrainerConfig::default(),
        1,
    )
    .expect("trainer");
    for _ in 0..500 {
        t.run_episode(&mut ll).expect("episode");
    }
    let core: Vec<Vec<String>> = t
        .starts()
        .iter()
        .map(|&s| t.greedy(&mut ll, s).path)
        .collect();
    let page: Vec<Vec<String>> = blocked["greedy"]
        .as_array()
        .expect("greedy")
        .iter()
        .map(|g| {
            g["path"]
                .as_array()
                .expect("path")
                .iter()
                .map(|x| x.as_str().unwrap_or("").to_string())
                .collect()
        })
        .collect();
    assert_eq!(
        page, core,
        "the page's greedy paths are not those of the core trained with the block"
    );
    assert_ne!(
        blocked["greedy"], open["greedy"],
        "the block changed nothing"
    );
    assert_ne!(
        blocked["steps_per_episode"], open["steps_per_episode"],
        "the block changed no episode"
    );

    // A tour's training leaves the page's blocks to the tour.
    train(&mut nav, true);
    assert_eq!(nav.train_blocked(), Vec::<i32>::new());
}

/// A route is checked before any training: an unknown goal, a single goal or a leg from a
/// goal to itself is refused with the message `tour_begin` gives.
#[wasm_bindgen_test]
fn routes_are_checked_before_training() {
    let nav = web::Nav::new("mazes/city.json", CITY)
        .map_err(|e| message(e.into()))
        .expect("city");
    assert!(nav.check_route("home, library,gym").is_ok());
    for (route, wanted) in [
        ("home,nowhere", "nowhere"),
        ("home", "at least two goals"),
        ("home,home", "from home to home"),
        ("home,library,library,gym", "from library to library"),
        ("", ""),
    ] {
        let Err(e) = nav.check_route(route) else {
            panic!("route {route:?} accepted")
        };
        let m = message(e.into());
        assert!(m.contains(wanted), "route {route:?}: {m}");
    }
}

/// The page draws each IR ray from its mount to `mount + reading` from the body centre
/// (`robot_geometry`): that end point must lie on a wall, within the sensor noise, for every
/// reading well short of the sensor's range (near 30 cm the noisy curve is flat and a
/// reading there only says "far"). Drawn from the centre it would fall 3.55 cm short.
#[wasm_bindgen_test]
fn drawn_rays_end_on_the_walls() {
    let m = maze::Maze::from_json("m", MAZE1.as_bytes()).expect("maze1 is valid");
    let geo = web::robot_geometry();
    assert_eq!(geo.len(), 8, "6 directions, the body radius, the mount");
    let (angles, mount) = (&geo[..6], geo[7]);
    let config = sim::EpuckConfig::default();
    let sim = sim::Sim::new(&m, config, 3).expect("the default configuration passes its check");
    let p = sim.pose();
    let mut checked = 0;
    for (i, (&a, &r)) in angles.iter().zip(sim.readings()).enumerate() {
        if r >= config.sensor.max_range - 0.03 {
            continue;
        }
        let (x, y) = (
            p.x + (mount + r) * (p.theta + a).cos(),
            p.y + (mount + r) * (p.theta + a).sin(),
        );
        let nearest = m
            .wall_segments()
            .iter()
            .map(|s| segment_distance((x, y), s.a, s.b))
            .fold(f32::INFINITY, f32::min);
        assert!(
            nearest < 0.006,
            "sensor {i}: the ray ends {nearest} m from any wall"
        );
        checked += 1;
    }
    assert!(
        checked >= 2,
        "the start pose has walls in range of at least two sensors"
    );
}

fn segment_distance(p: (f32, f32), a: (f32, f32), b: (f32, f32)) -> f32 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    ((p.0 - a.0 - t * dx).powi(2) + (p.1 - a.1 - t * dy).powi(2)).sqrt()
}
