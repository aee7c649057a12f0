//! Tests of grid validation, the start rotation, the experiment's bookkeeping and the
//! learned policies against breadth-first shortest paths.

use crate::*;
use rand::SeedableRng;
use rand_pcg::Pcg32;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn invalid_grids_are_refused_naming_the_cell() {
    #[track_caller]
    fn check(rows: &[&str], expect: &str) {
        let err = Grid::from_rows("t.json", "t", rows)
            .expect_err(expect)
            .to_string();
        assert!(err.contains(expect), "expected {expect:?} in {err:?}");
        assert!(err.starts_with("t.json: "), "{err}");
    }
    check(&[], "\"rows\" is empty");
    check(&["", ""], "row 0 is empty");
    check(&["..G", "...", ".."], "row 2 has 2 characters, row 0 has 3");
    check(
        &["..G", ".x."],
        "unexpected character 'x' at (col 1, row 1)",
    );
    check(&["...", "..."], "no goal");
    check(
        &["G..", "..G"],
        "second goal at (col 2, row 1); the first is at (col 0, row 0)",
    );
    check(
        &["G.#.", "..#."],
        "free cell (col 3, row 0) cannot reach the goal at (col 0, row 0)",
    );
    let wide = ".".repeat(33) + "G";
    check(&[wide.as_str()], "at most 32×32");
}

#[test]
fn grid_json_is_checked() {
    #[track_caller]
    fn check(text: &str, expect: &str) {
        let err = Grid::from_json("g.json", text)
            .expect_err(expect)
            .to_string();
        assert!(err.contains(expect), "expected {expect:?} in {err:?}");
    }
    check("{", "g.json: EOF while parsing");
    check(
        r#"{"name": "x", "rows": ["G"], "goal": 1}"#,
        "unknown field `goal`",
    );
    check(r#"{"rows": ["G"]}"#, "missing field `name`");
    check(
        r##"{"name": "x", "rows": [".#", "#G"]}"##,
        "free cell (col 0, row 0)",
    );
    check(
        r###"{"name": "x", "rows": ["##", "#G"]}"###,
        "g.json: no free cell besides the goal",
    );
    let ok = Grid::from_json("g.json", r#"{"name": "x", "rows": ["..", ".G"]}"#);
    assert_eq!(
        ok.map(|g| (g.name().to_owned(), g.goal())),
        Ok(("x".to_owned(), 3))
    );
}

#[cfg(unix)]
#[test]
fn grid_files_that_are_not_regular_files_are_refused() {
    let err = Grid::load("/dev/zero").expect_err("a device").to_string();
    assert!(
        err.contains("/dev/zero") && err.contains("character device"),
        "{err}"
    );
}

#[test]
fn difficulty_counts_distances_dead_ends_and_loops() {
    #[track_caller]
    fn check(
        rows: &[&str],
        free: usize,
        total_distance: u32,
        longest: u32,
        dead_ends: usize,
        loops: usize,
    ) {
        let grid = Grid::from_rows("t", "t", rows).expect("valid");
        let d = difficulty(&grid);
        let mean = total_distance as f64 / free as f64;
        assert_eq!(
            (d.free_cells, d.longest_path, d.dead_ends, d.loops),
            (free, longest, dead_ends, loops),
            "{rows:?}"
        );
        assert!(
            (d.mean_distance - mean).abs() < 1e-12,
            "{rows:?}: mean {} ≠ {mean}",
            d.mean_distance
        );
    }
    // A ring of eight cells round one obstacle: distances 1, 1, 2, 2, 3, 3, 4; one loop.
    check(&["...", ".#.", "..G"], 7, 16, 4, 0, 1);
    // A bent corridor: distances 1, 2, 3; (col 2, row 1) is a dead end; no loop.
    check(&["G..", "##."], 3, 6, 3, 1, 0);
    // An open 2 × 3 room: one loop per 2 × 2 block of free cells.
    check(&["...", "..G"], 5, 1 + 1 + 2 + 2 + 3, 3, 0, 2);
    // A single corridor cell next to the goal.
    check(&["G."], 1, 1, 1, 1, 0);
}

#[test]
fn builtin_mazes_are_ten_by_ten_and_rise_in_difficulty() {
    // "Four mazes of rising difficulty" (§2.1.3), measured: from A to D the way to the
    // goal gets strictly longer on average and at its longest, and dead ends do not get
    // fewer. Free cells and loops fall from B to D because walls turn rooms into
    // corridors — that is what makes C and D easy to learn shortest (one simple route
    // per cell) — but the first maze, the introduction, is smaller and has fewer
    // alternative routes than the second: A is no harder than B on any figure.
    let figures: Vec<(&str, Difficulty)> = builtin_names()
        .iter()
        .map(|&name| {
            let grid = builtin(name).unwrap_or_else(|| panic!("maze {name} must parse"));
            assert_eq!((grid.rows(), grid.cols()), (10, 10), "{name}");
            (name, difficulty(&grid))
        })
        .collect();
    for w in figures.windows(2) {
        let ((a, x), (b, y)) = (w[0], w[1]);
        assert!(
            x.mean_distance < y.mean_distance,
            "mean distance {a} {x:?} vs {b} {y:?}"
        );
        assert!(
            x.longest_path < y.longest_path,
            "longest path {a} {x:?} vs {b} {y:?}"
        );
        assert!(
            x.dead_ends <= y.dead_ends,
            "dead ends {a} {x:?} vs {b} {y:?}"
        );
    }
    let (a, b) = (figures[0].1, figures[1].1);
    assert!(
        a.free_cells < b.free_cells && a.loops < b.loops,
        "A {a:?} vs B {b:?}"
    );
    assert!(builtin("a").is_some() && builtin("E").is_none());
}

#[test]
fn moves_bump_on_obstacles_and_borders() {
    let grid = Grid::from_rows("t", "t", &[".#", ".G"]).expect("valid");
    #[track_caller]
    fn check(grid: &Grid, s: usize, a: Action, to: usize, bumped: bool, goal: bool) {
        assert_eq!(
            grid.step(s, a as usize),
            Move { to, bumped, goal },
            "{s} {a:?}"
        );
    }
    check(&grid, 0, Action::N, 0, true, false);
    check(&grid, 0, Action::W, 0, true, false);
    check(&grid, 0, Action::E, 0, true, false); // obstacle
    check(&grid, 0, Action::S, 2, false, false);
    check(&grid, 2, Action::E, 3, false, true);
    let r = Rewards::default();
    assert_eq!(r.of(grid.step(0, 0)), -10.0);
    assert_eq!(r.of(grid.step(0, 2)), -1.0);
    assert_eq!(r.of(grid.step(2, 1)), 100.0);
}

#[test]
fn starts_rotate_through_every_free_cell_before_repeating() {
    let cells: Vec<usize> = vec![3, 5, 8, 13, 21, 34, 55];
    let mut rotation = StartRotation::new(cells.clone());
    let mut rng = Pcg32::seed_from_u64(4);
    let mut rounds = Vec::new();
    for _ in 0..5 {
        let mut round: Vec<usize> = (0..cells.len())
            .map(|_| rotation.next(&mut rng, 0))
            .collect();
        rounds.push(round.clone());
        round.sort_unstable();
        assert_eq!(round, cells);
    }
    // The order is reshuffled between rounds (not a fixed cycle).
    assert!(rounds.windows(2).any(|w| w[0] != w[1]));
    assert_eq!(StartRotation::new(Vec::new()).next(&mut rng, 9), 9);
}

#[test]
fn experiment_starts_follow_the_rotation_and_bookkeeping_adds_up() {
    let grid = builtin("B").expect("maze B");
    let config = Config {
        episodes: 200,
        ..Config::default()
    };
    let mut e = Experiment::new(grid.clone(), config);
    e.run();
    let n = grid.start_cells().len();
    let starts = e.episode_starts();
    assert_eq!(starts.len(), 200);
    for (k, round) in starts.chunks(n).enumerate() {
        let mut seen = round.to_vec();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(
            seen.len(),
            round.len(),
            "round {k} repeats a start before all were used"
        );
    }
    let mut first: Vec<usize> = starts[..n].to_vec();
    first.sort_unstable();
    assert_eq!(first, grid.start_cells());
    // Every step visits one cell; every arrival visits the goal once more.
    let visits: u64 = e.visits().iter().map(|&v| v as u64).sum();
    let arrivals = (200 - e.capped_episodes()) as u64;
    assert_eq!(visits, e.total_steps() + arrivals);
    assert_eq!(e.visits()[grid.goal()] as u64, arrivals);
    let steps: u64 = e.steps_per_episode().iter().map(|&s| s as u64).sum();
    assert_eq!(steps, e.total_steps());
    for s in 0..grid.states() {
        if !grid.is_free(s) {
            assert_eq!(e.visits()[s], 0, "obstacle {s} visited");
        }
    }
}

#[test]
fn stepwise_and_batch_runs_agree() {
    let grid = builtin("A").expect("maze A");
    let config = Config {
        episodes: 50,
        ..Config::default()
    };
    let mut batch = Experiment::new(grid.clone(), config);
    batch.run();
    let mut stepwise = Experiment::new(grid, config);
    while !stepwise.is_done() {
        stepwise.run_steps(7);
    }
    assert_eq!(batch.steps_per_episode(), stepwise.steps_per_episode());
    assert_eq!(batch.visits(), stepwise.visits());
    assert_eq!(batch.table().values(), stepwise.table().values());
}

#[test]
fn capped_episodes_are_counted() {
    let grid = builtin("D").expect("maze D");
    let config = Config {
        episodes: 20,
        max_steps_per_episode: 5,
        ..Config::default()
    };
    let mut e = Experiment::new(grid, config);
    e.run();
    assert!(e.capped_episodes() > 0);
    assert!(e.steps_per_episode().iter().all(|&s| s <= 5));
}

#[test]
fn learned_policy_on_a_small_grid_matches_breadth_first_search() {
    let grid =
        Grid::from_rows("small", "small", &["...#.", ".#...", ".#.#.", "...#G"]).expect("valid");
    let mut e = Experiment::new(
        grid.clone(),
        Config {
            episodes: 300,
            ..Config::default()
        },
    );
    e.run();
    let eval = evaluate(&grid, e.table());
    let shortest = bfs_distances(&grid);
    for s in grid.start_cells() {
        assert_eq!(
            eval.greedy_lengths[s],
            shortest[s],
            "cell {:?}",
            grid.cell_of(s)
        );
    }
    assert!(eval.reached_all);
    assert_eq!(eval.optimal_ratio, 1.0);
    assert_eq!(eval.mean_excess_steps, 0.0);
}

#[test]
fn greedy_paths_detect_bumps_and_loops() {
    let grid = Grid::from_rows("t", "t", &["...", "..G"]).expect("valid");
    let mut t = tabular::Table::new(grid.states(), ACTIONS);
    // (0,0) → E → (1,0) → W → (0,0): a loop. (2,0) → N: a bump. (0,1) → E → (1,1) → E → G.
    t.set(0, Action::E as usize, 1.0);
    t.set(1, Action::W as usize, 1.0);
    t.set(2, Action::N as usize, 1.0);
    t.set(3, Action::E as usize, 1.0);
    t.set(4, Action::E as usize, 1.0);
    assert_eq!(greedy_path(&grid, &t, 0), None);
    assert_eq!(greedy_path(&grid, &t, 2), None);
    assert_eq!(greedy_path(&grid, &t, 3), Some(2));
    let eval = evaluate(&grid, &t);
    assert_eq!((eval.cells, eval.reached, eval.optimal), (5, 2, 2));
    assert!(!eval.reached_all);
}

#[test]
fn any_shortest_path_counts_as_optimal() {
    // (0,0) has two shortest routes to G at (1,1), through (1,0) or (0,1); either choice
    // counts; a move that bumps does not.
    let grid = Grid::from_rows("t", "t", &["...", ".G.", "..."]).expect("valid");
    #[track_caller]
    fn check(grid: &Grid, first: Action, optimal: bool) {
        let mut t = tabular::Table::new(grid.states(), ACTIONS);
        let best = |t: &mut tabular::Table, col, row, a: Action| {
            t.set(grid.state(col, row), a as usize, 1.0)
        };
        best(&mut t, 0, 0, first);
        best(&mut t, 1, 0, Action::S);
        best(&mut t, 0, 1, Action::E);
        // W and N bump at the border: neither optimal nor reached.
        let s = grid.state(0, 0);
        let e = evaluate(grid, &t);
        let (len, shortest) = (e.greedy_lengths[s], e.shortest_lengths[s]);
        assert_eq!(len, greedy_path(grid, &t, s));
        assert_eq!(
            len == shortest,
            optimal,
            "{first:?}: greedy {len:?}, shortest {shortest:?}"
        );
    }
    check(&grid, Action::E, true);
    check(&grid, Action::S, true);
    check(&grid, Action::W, false);
    check(&grid, Action::N, false);
}

/// Over seeds 1–20: whether every run reaches the goal from every cell with no capped
/// episode, the mean optimal ratio and the mean excess steps.
fn over_seeds(grid: &Grid, config: Config) -> (bool, f64, f64) {
    let (mut all, mut ratio, mut excess) = (true, 0.0, 0.0);
    for seed in 1..=20 {
        let mut e = Experiment::new(grid.clone(), Config { seed, ..config });
        e.run();
        let eval = evaluate(grid, e.table());
        all &= eval.reached_all && e.capped_episodes() == 0;
        ratio += eval.optimal_ratio / 20.0;
        excess += eval.mean_excess_steps / 20.0;
    }
    (all, ratio, excess)
}

#[test]
fn defaults_learn_every_builtin_maze_over_seeds() {
    // The issue's bar, over seeds 1–20 rather than one lucky or unlucky seed: with the
    // defaults every greedy path reaches the goal on all four mazes, and on each maze at
    // least 90 % of them are shortest on average over the seeds.
    #[track_caller]
    fn check(grid: &Grid, config: Config, need_all: bool, min_ratio: f64, max_excess: f64) {
        let name = grid.name();
        let (all, ratio, excess) = over_seeds(grid, config);
        assert!(
            all || !need_all,
            "maze {name}: some seed does not reach the goal from every cell"
        );
        assert!(
            ratio >= min_ratio,
            "maze {name}: mean optimal ratio {ratio:.3} < {min_ratio}"
        );
        assert!(
            excess <= max_excess,
            "maze {name}: mean excess {excess:.3} > {max_excess}"
        );
    }
    let d = Config::default();
    for name in builtin_names() {
        check(&builtin(name).expect("builtin"), d, true, 0.9, 0.2);
    }
    // The open room that was maze A (mazes/gridworld/room.json) is the hardest grid to
    // learn shortest, though the easiest to reach through: with α = 0.3 the first route
    // that carries the goal's value to a cell is pulled 30 % of the way to its target on
    // every visit, while the cell's other moves keep the small values they got in the
    // first long episodes (zeros are pessimistic for values near +100), and ε = 0.1
    // retries one given move in 2.5 % of visits. In a corridor a wrong first route ends
    // in a dead end or a loop and is corrected; in a room it is a detour of 2 or 4 moves
    // and stays. Slower learning shows the cause: with α = 0.1 the room's greedy paths
    // are shortest far more often, but after 500 episodes a few far cells of some seeds
    // still loop.
    let room = Grid::from_json(
        "room.json",
        include_str!("../../../mazes/gridworld/room.json"),
    )
    .expect("room");
    check(&room, Config { alpha: 0.1, ..d }, false, 0.9, 0.2);
}

#[test]
fn learning_shortens_episodes() {
    // Fig. 2.3: the last 100 episodes are less than half as long as the first 100.
    for name in builtin_names() {
        let grid = builtin(name).expect("builtin");
        let mut e = Experiment::new(grid, Config::default());
        e.run();
        let s = e.steps_per_episode();
        let first: u32 = s[..100].iter().sum();
        let last: u32 = s[s.len() - 100..].iter().sum();
        assert!(
            last * 2 < first,
            "maze {name}: first 100 episodes {first} steps, last 100 {last}"
        );
    }
}

#[test]
fn the_goal_is_backed_up_as_algorithm_3_line_9_says() {
    // One start cell east of the goal: every episode ends with the move W into it. Under
    // `Row` the goal's row holds the reward after the first arrival and later arrivals
    // back up r + γ · r; under `Terminal` the target is r alone and the row stays zero.
    #[track_caller]
    fn check(goal_update: GoalUpdate, episodes: usize) {
        let grid = Grid::from_rows("t", "t", &["G."]).expect("valid");
        let config = Config {
            episodes,
            goal_update,
            ..Config::default()
        };
        let mut e = Experiment::new(grid, config);
        e.run();
        let (a, g, r) = (
            config.alpha as f64,
            config.gamma as f64,
            config.rewards.goal as f64,
        );
        let mut q = 0.0;
        for k in 0..episodes {
            let future = if goal_update == GoalUpdate::Row && k > 0 {
                g * r
            } else {
                0.0
            };
            q += a * (r + future - q);
        }
        let got = e.table().get(1, Action::W as usize) as f64;
        assert!(
            (got - q).abs() < 1e-3,
            "{goal_update:?} after {episodes}: Q(1, W) {got}, expected {q}"
        );
        let row = e.table().row(0).to_vec();
        let want = if goal_update == GoalUpdate::Row {
            r as f32
        } else {
            0.0
        };
        assert!(
            row.iter().all(|&v| v == want),
            "{goal_update:?}: goal row {row:?}"
        );
    }
    for n in [1, 2, 5, 40] {
        check(GoalUpdate::Row, n);
        check(GoalUpdate::Terminal, n);
    }
    assert_eq!(GoalUpdate::parse("row"), Some(GoalUpdate::Row));
    assert_eq!(
        GoalUpdate::parse(GoalUpdate::Terminal.name()),
        Some(GoalUpdate::Terminal)
    );
    assert_eq!(GoalUpdate::parse("goal"), None);
}

#[test]
fn configs_out_of_range_are_refused_naming_the_field() {
    #[track_caller]
    fn check(config: Config, expect: Option<&str>) {
        let got = config.check().err().map(|e| e.to_string());
        match expect {
            None => assert_eq!(got, None, "{config:?}"),
            Some(want) => {
                let got = got.unwrap_or_else(|| panic!("{config:?} accepted, expected {want:?}"));
                assert!(got.contains(want), "expected {want:?} in {got:?}");
            }
        }
    }
    let d = Config::default();
    check(d, None);
    check(
        Config {
            episodes: usize::MAX,
            ..d
        },
        Some("episodes must be at most 1000000, got 18446744073709551615"),
    );
    check(
        Config {
            max_steps_per_episode: 1_000_001,
            ..d
        },
        Some("max_steps_per_episode must be at most 1000000"),
    );
    check(
        Config {
            alpha: 1.0,
            gamma: 0.0,
            epsilon: 1.0,
            ..d
        },
        None,
    );
    check(
        Config {
            epsilon: 0.0,
            gamma: 1.0,
            ..d
        },
        None,
    );
    check(
        Config { alpha: 0.0, ..d },
        Some("alpha must be a number in (0, 1], got 0"),
    );
    check(
        Config { alpha: 1.5, ..d },
        Some("alpha must be a number in (0, 1], got 1.5"),
    );
    check(
        Config {
            alpha: f32::NAN,
            ..d
        },
        Some("alpha must be a number in (0, 1], got NaN"),
    );
    check(
        Config { gamma: -0.1, ..d },
        Some("gamma must be a number in [0, 1], got -0.1"),
    );
    check(
        Config {
            gamma: f32::INFINITY,
            ..d
        },
        Some("gamma must be a number in [0, 1], got inf"),
    );
    check(
        Config { epsilon: 1.01, ..d },
        Some("epsilon must be a number in [0, 1]"),
    );
    check(
        Config { episodes: 0, ..d },
        Some("episodes must be at least 1"),
    );
    check(
        Config {
            max_steps_per_episode: 0,
            ..d
        },
        Some("max_steps_per_episode must be at least 1"),
    );
    check(
        Config {
            initial_q: f32::NAN,
            ..d
        },
        Some("initial_q must be a number"),
    );
}

#[cfg(not(target_arch = "wasm32"))]
mod props {
    use super::*;
    use proptest::prelude::*;

    const C: &str = include_str!("../../../mazes/gridworld/C.json");

    proptest! {
        /// A grid file with a few bytes changed, inserted or removed: a clean error
        /// naming the file, or a grid whose rows build the same grid again.
        #[test]
        fn mutated_grid_files_refuse_or_round_trip(
            edits in proptest::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..6),
        ) {
            let mut bytes = C.as_bytes().to_vec();
            for (at, byte, kind) in edits {
                let i = at as usize % (bytes.len() + 1);
                match kind {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i, byte),
                    _ if i < bytes.len() => { bytes.remove(i); }
                    _ => {}
                }
            }
            let text = String::from_utf8_lossy(&bytes);
            match Grid::from_json("c.json", &text) {
                Err(e) => prop_assert!(e.to_string().starts_with("c.json: "), "{e}"),
                Ok(g) => {
                    let rows = g.to_rows();
                    let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
                    let again = Grid::from_rows("again", g.name(), &refs);
                    prop_assert!(again.is_ok(), "{:?}", again.err());
                    prop_assert_eq!(again.expect("checked").to_rows(), rows);
                }
            }
        }
    }
}
