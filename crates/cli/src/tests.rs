//! The objects `--json` prints: each command's report keeps the fields the page, the
//! browser tests and scripts read. A key renamed or dropped in a core report struct fails
//! here, with the command and the key.

use std::collections::BTreeSet;

use clap::Parser;
use serde_json::Value;

use crate::{Cli, run};

fn maze(name: &str) -> String {
    format!("{}/../../mazes/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The JSON report of `hrlnav ARGS…`.
#[track_caller]
fn report(args: &[&str]) -> Value {
    let cli = Cli::try_parse_from(std::iter::once("hrlnav").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("{args:?} does not parse: {e}"));
    match run(cli.command) {
        Ok(r) => r.json,
        Err(e) => panic!("{args:?} failed: {e}"),
    }
}

/// Checks that `v` (at `path` in the report) is an object with exactly the keys `keys`.
#[track_caller]
fn check_keys(v: &Value, path: &str, keys: &str) {
    let got: BTreeSet<&str> = v
        .as_object()
        .unwrap_or_else(|| panic!("{path} is not an object: {v}"))
        .keys()
        .map(String::as_str)
        .collect();
    let want: BTreeSet<&str> = keys.split_whitespace().collect();
    let missing: Vec<_> = want.difference(&got).collect();
    let extra: Vec<_> = got.difference(&want).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "{path}: missing keys {missing:?}, unexpected keys {extra:?}"
    );
}

const CONFIG: &str = "alpha gamma epsilon goal_reward time_penalty charge_final_leg \
    episode_cap_s max_decisions leg_cap_s invert q_init block_replays block_siblings \
    penalize_lost blocked_epsilon";
const GREEDY_ROW: &str = "start reached time_s oracle_time_s oracle_sd_s within_5pct path oracle_path on_oracle_route \
     failure";
const GREEDY_RUN: &str = "start reached time_s path failure";

#[test]
fn train_report_keeps_its_fields() {
    let m = maze("maze1.json");
    let v = report(&[
        "train",
        "--maze",
        &m,
        "--low-level",
        "topo",
        "--episodes",
        "30",
    ]);
    check_keys(
        &v,
        "train",
        "maze goal low_level states door_states state_labels episodes steps_per_episode \
         reward_per_episode time_per_episode_s start_per_episode visits q capped_episodes \
         greedy all_within_5pct_of_oracle oracle_mismatches oracle_outliers train_wall_s preset config",
    );
    check_keys(&v["config"], "train.config", CONFIG);
    check_keys(&v["greedy"][0], "train.greedy[0]", GREEDY_ROW);
    let label = v["state_labels"][0].as_str().unwrap_or_default();
    assert!(
        v["visits"][label].is_u64(),
        "visits are keyed by state label"
    );
    assert_eq!(v["q"][label].as_object().map(|q| q.len()), Some(2));
    assert_eq!(v["episodes"], 30);
    assert_eq!(v["low_level"], "topo");
    assert_eq!(v["preset"], "ours");
    assert_eq!(v["config"]["q_init"], 100.0);
    let t = report(&[
        "train",
        "--maze",
        &m,
        "--low-level",
        "topo",
        "--episodes",
        "30",
        "--preset",
        "thesis",
    ]);
    assert_eq!(t["preset"], "thesis");
    assert_eq!(t["config"]["q_init"], 0.0);
    assert_eq!(t["config"]["invert"], false);
}

#[test]
fn tour_report_keeps_its_fields() {
    let m = maze("city.json");
    let v = report(&[
        "tour",
        "--maze",
        &m,
        "--low-level",
        "topo",
        "--episodes",
        "200",
        "--route",
        "home,library,home",
    ]);
    check_keys(
        &v,
        "tour",
        "maze low_level planner train_goal episodes loaded train_wall_s blocked legs \
         total_time_s oracle_total_s oracle_total_sd_s ratio_to_oracle all_reached \
         memorised_paths preset config",
    );
    check_keys(
        &v["legs"][0],
        "tour.legs[0]",
        "from to reached time_s oracle_time_s oracle_sd_s path plan blocked_detections note",
    );
    check_keys(&v["config"], "tour.config", CONFIG);
    if let Some(p) = v["memorised_paths"].get(0) {
        check_keys(p, "tour.memorised_paths[0]", "from to time_s states");
    }
    assert_eq!(v["planner"], "memorised");
    assert_eq!(v["train_goal"], "gym");
    assert_eq!(v["legs"].as_array().map(Vec::len), Some(2));
}

#[test]
fn dynamic_report_keeps_its_fields() {
    let m = maze("maze2.json");
    let v = report(&[
        "dynamic",
        "--maze",
        &m,
        "--low-level",
        "topo",
        "--episodes",
        "200",
        "--block",
        "13,1",
    ]);
    check_keys(
        &v,
        "dynamic",
        "maze goal low_level start block episodes train_wall_s memory_loaded block_on_route \
         before blocked reopened memory_written preset config",
    );
    check_keys(&v["before"], "dynamic.before", GREEDY_RUN);
    check_keys(
        &v["blocked"],
        "dynamic.blocked",
        "detected reached path time_s decisions_to_adapt episodes_to_adapt greedy memory",
    );
    check_keys(
        &v["reopened"],
        "dynamic.reopened",
        "rediscovered episodes greedy memory",
    );
    assert_eq!(v["block"], serde_json::json!([[13, 1]]));
}

#[test]
fn unseen_report_keeps_its_fields() {
    let v = report(&["unseen", "--mazes", "1", "--low-level", "topo"]);
    check_keys(
        &v,
        "unseen",
        "nodes pitch mazes all_reached all_within_5pct wall_s results",
    );
    check_keys(
        &v["results"][0],
        "unseen.results[0]",
        "maze seed learner_seed doors episodes wall_s capped_episodes all_reached \
         all_within_5pct worst_ratio greedy",
    );
    check_keys(
        &v["results"][0]["greedy"][0],
        "unseen.results[0].greedy[0]",
        GREEDY_ROW,
    );
    assert_eq!(v["nodes"], serde_json::json!([5, 4]));
}

#[test]
fn unseen_first_maze_keeps_the_mazes_across_learner_seeds() {
    // Without --first-maze a seed draws its own mazes; with it two learner seeds meet the
    // same mazes, each named with the seed it was drawn with and the learner's.
    let run = |extra: &[&str]| {
        let mut args = vec!["unseen", "--mazes", "2", "--low-level", "topo"];
        args.extend_from_slice(extra);
        let v = report(&args);
        v["results"]
            .as_array()
            .map(|rows| {
                rows.iter()
                    .map(|r| (r["seed"].clone(), r["learner_seed"].clone()))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default()
    };
    let a = run(&["--first-maze", "4", "--seed", "1"]);
    let b = run(&["--first-maze", "4", "--seed", "2"]);
    assert_eq!(a.len(), 2, "{a:?}");
    let mazes = |r: &[(serde_json::Value, serde_json::Value)]| {
        r.iter().map(|x| x.0.clone()).collect::<Vec<_>>()
    };
    assert_eq!(mazes(&a), mazes(&b), "the learner seed changed the mazes");
    assert!(
        a.iter().all(|x| x.1 == 1) && b.iter().all(|x| x.1 == 2),
        "{a:?} {b:?}"
    );
    let c = run(&["--seed", "7"]);
    assert!(
        c.iter().all(|x| x.0 == x.1 && x.0.as_u64() >= Some(7)),
        "{c:?}"
    );
}

const DIFFICULTY: &str = "free_cells mean_distance longest_path dead_ends loops";
const GRID_RUN: &str = "alpha gamma epsilon episodes seed max_steps_per_episode initial_q \
    goal_update steps_per_episode reward_per_episode visits policy reached_all reached \
    free_cells optimal_ratio mean_excess_steps capped_episodes total_steps \
    mean_steps_last_50 elapsed_ms";

#[test]
fn gridworld_reports_keep_their_fields() {
    let v = report(&["gridworld", "--maze", "B", "--episodes", "50"]);
    check_keys(
        &v,
        "gridworld",
        &format!("ok maze difficulty svg {GRID_RUN}"),
    );
    check_keys(&v["difficulty"], "gridworld.difficulty", DIFFICULTY);
    // Thesis values as typed, not as their f32 spelling.
    assert_eq!(v["alpha"], serde_json::json!(0.3));
    assert_eq!(v["visits"].as_array().map(Vec::len), Some(10));
    assert_eq!(v["policy"][0].as_array().map(Vec::len), Some(10));
    let v = report(&["gridworld", "--maze", "A", "--episodes", "20", "--sweep"]);
    check_keys(
        &v,
        "gridworld --sweep",
        "ok maze difficulty episodes seed wall_clock_ms sum_of_runs_ms threads runs svg",
    );
    check_keys(&v["runs"][0], "gridworld --sweep runs[0]", GRID_RUN);
    assert_eq!(v["runs"].as_array().map(Vec::len), Some(27));
}
