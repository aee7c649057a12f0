//! The JSON reports of training and tours, built in one place so that `hrlnav train`,
//! `hrlnav tour --json` and the page's `hrlnav.train()` / `hrlnav.tour()` return the
//! very same objects (field names, order of arrays, numbers).
//!
//! [`train_json`] evaluates the greedy policy from every start against the oracle
//! (Fig. 4.6) and adds the per-episode curves (Fig. 4.4–4.5) and visits (Fig. 4.3);
//! [`tour_json`] wraps a [`TourReport`] with the route's context. Wall-clock times are
//! measured by the caller (natively with `Instant`, in the page with `performance.now`).

use maze::Cell;
use serde_json::{Map, Value, json};

use crate::lowlevel::LowLevel;
use crate::oracle::Oracle;
use crate::tour::{Planner, TourReport};
use crate::train::{GreedyRun, HlConfig, Trainer};

/// The hyper-parameters as JSON.
pub fn config_json(c: &HlConfig) -> Value {
    json!({
        "alpha": c.alpha, "gamma": c.gamma, "epsilon": c.epsilon,
        "goal_reward": c.goal_reward, "time_penalty": c.time_penalty,
        "charge_final_leg": c.charge_final_leg, "episode_cap_s": c.episode_cap_s,
        "max_decisions": c.max_decisions, "leg_cap_s": c.leg_cap_s, "invert": c.invert, "q_init": c.q_init, "block_replays": c.block_replays, "block_siblings": c.block_siblings, "penalize_lost": c.penalize_lost, "blocked_epsilon": c.blocked_epsilon,
    })
}

/// One greedy run judged against the oracle: the run and the row of the report.
pub fn greedy_row(
    trainer: &Trainer,
    ll: &mut dyn LowLevel,
    oracle: &Oracle,
    start: usize,
) -> (GreedyRun, Value) {
    let world = trainer.world();
    let goal = trainer.goal();
    let run = trainer.greedy(ll, start);
    let o = oracle.time(world, start, goal);
    let within = o.map(|o| run.reached && run.time_s <= o * 1.05);
    let oracle_path = oracle.route(world, start, goal);
    // Whether the high level chose the oracle's route (whatever the low level then did).
    let same_route = run.path.len() <= oracle_path.len() && oracle_path.starts_with(&run.path)
        || run.path == oracle_path;
    let row = json!({
        "start": run.start, "reached": run.reached, "time_s": run.time_s,
        "oracle_time_s": o, "within_5pct": within, "path": run.path,
        "oracle_path": oracle_path, "on_oracle_route": same_route, "failure": run.failure,
    });
    (run, row)
}

/// The report of a training run: maze, goal, state space, per-episode steps, rewards,
/// times and starts, visits per state, the Q table, and the greedy run from every start
/// next to the oracle. `low_level` names the layer below (`"topo"`, `"sim"`).
pub fn train_json(trainer: &Trainer, ll: &mut dyn LowLevel, oracle: &Oracle, wall_s: f64) -> Value {
    let world = trainer.world();
    let maze = world.maze();
    let goal = trainer.goal();
    let mut greedy = Vec::new();
    let mut all_ok = true;
    for &s in trainer.starts() {
        let (_, row) = greedy_row(trainer, ll, oracle, s);
        all_ok &= row["within_5pct"] == Value::Bool(true);
        greedy.push(row);
    }
    let eps = trainer.episodes();
    let visits: Map<String, Value> = world
        .states()
        .iter()
        .zip(trainer.visits())
        .map(|(st, &v)| (st.label.clone(), json!(v)))
        .collect();
    let q: Map<String, Value> = world
        .states()
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let [a, b] = world.actions(i);
            (
                st.label.clone(),
                json!({ a.name(): trainer.q().get(i, 0), b.name(): trainer.q().get(i, 1) }),
            )
        })
        .collect();
    json!({
        "maze": maze.name, "goal": maze.goals.get(goal).map(|g| g.name.clone()), "low_level": ll.name(),
        "states": world.len(),
        "door_states": maze.topology().doors().len(),
        "state_labels": world.states().iter().map(|s| s.label.clone()).collect::<Vec<_>>(),
        "episodes": eps.len(),
        "steps_per_episode": eps.iter().map(|e| e.steps).collect::<Vec<_>>(),
        "reward_per_episode": eps.iter().map(|e| e.reward_sum).collect::<Vec<_>>(),
        "time_per_episode_s": eps.iter().map(|e| e.time_s).collect::<Vec<_>>(),
        "start_per_episode": eps.iter().map(|e| e.start.clone()).collect::<Vec<_>>(),
        "visits": visits,
        "q": q,
        "capped_episodes": eps.iter().filter(|e| e.capped).count(),
        "greedy": greedy,
        "all_within_5pct_of_oracle": all_ok,
        "oracle_mismatches": oracle.mismatches,
        "train_wall_s": wall_s,
        "config": config_json(trainer.config()),
    })
}

/// What a tour report needs besides the legs.
#[derive(Clone, Debug)]
pub struct TourContext<'a> {
    /// How legs were planned.
    pub planner: Planner,
    /// The layer below (`"topo"`, `"sim"`).
    pub low_level: &'a str,
    /// Training episodes, `None` when the high level was loaded.
    pub episodes: Option<usize>,
    /// Whether the high level was loaded from a file.
    pub loaded: bool,
    /// Wall-clock seconds of training, if trained.
    pub train_wall_s: Option<f64>,
    /// Obstacles placed for the tour.
    pub blocked: &'a [Cell],
}

/// The name of a planner in reports.
pub fn planner_name(p: Planner) -> &'static str {
    match p {
        Planner::Memorised => "memorised",
        Planner::Graph => "graph",
    }
}

/// The report of a tour: its legs next to the oracle, the memorised paths Alg. 6 found,
/// and the context (planner, training, blocks).
pub fn tour_json(trainer: &Trainer, report: &TourReport, ctx: &TourContext<'_>) -> Value {
    let world = trainer.world();
    let maze = world.maze();
    let name = |g: usize| maze.goals.get(g).map_or(String::new(), |x| x.name.clone());
    let ratio = report.oracle_total_s.map(|o| report.total_time_s / o);
    let paths: Vec<Value> = trainer
        .paths()
        .paths()
        .map(|p| {
            json!({
                "from": name(p.from), "to": name(p.to), "time_s": p.time_s(),
                "states": p.steps.iter().map(|s| world.label(s.state).to_string()).chain([world.label(p.arrival).to_string()]).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "maze": maze.name, "low_level": ctx.low_level, "planner": planner_name(ctx.planner),
        "train_goal": name(trainer.goal()), "episodes": ctx.episodes,
        "loaded": ctx.loaded, "train_wall_s": ctx.train_wall_s,
        "blocked": ctx.blocked.iter().map(|c| [c.col, c.row]).collect::<Vec<_>>(),
        "legs": report.legs, "total_time_s": report.total_time_s, "oracle_total_s": report.oracle_total_s,
        "ratio_to_oracle": ratio, "all_reached": report.all_reached,
        "memorised_paths": paths,
        "config": config_json(trainer.config()),
    })
}
