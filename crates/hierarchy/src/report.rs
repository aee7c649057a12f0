//! The reports of training, tours, §4.4's experiment and runs on unseen mazes: plain
//! structs deriving `Serialize`, built here in one place so that `hrlnav train`, `hrlnav
//! tour --json` and the page's `hrlnav.train()` / `hrlnav.tour()` return the very same
//! objects (field names, order of arrays, numbers), and a front end that prints text
//! reads the fields the compiler checks.
//!
//! [`train_report`] evaluates the greedy policy from every start against the oracle
//! (Fig. 4.6) and adds the per-episode curves (Fig. 4.4–4.5) and visits (Fig. 4.3);
//! [`tour_report`] wraps a [`TourReport`] with the route's context; [`dynamic_report`]
//! wraps a [`DynamicReport`]; [`unseen_maze_report`] judges one random maze. Wall-clock
//! times are measured by the caller (natively with `Instant`, in the page with
//! `performance.now`).

use std::collections::BTreeMap;

use maze::Cell;
use serde::Serialize;

use crate::dynamic::{BlockedEntry, BlockedPhase, DynamicReport, ReopenedPhase};
use crate::lowlevel::LowLevel;
use crate::oracle::Oracle;
use crate::preset::Preset;
use crate::tour::{LegResult, Planner, TourReport};
use crate::train::{GreedyRun, Trainer, TrainerConfig};
use crate::world::StateId;

/// One greedy run judged against the oracle (a row of [`TrainReport::greedy`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GreedyRow {
    /// The start state's label.
    pub start: String,
    /// Whether the goal was reached.
    pub reached: bool,
    /// Simulated seconds.
    pub time_s: f32,
    /// The oracle's shortest time from the start.
    pub oracle_time_s: Option<f32>,
    /// The spread of that time over the drives the oracle averaged
    /// ([`Oracle::time_sd`]): 0 for a deterministic low level.
    pub oracle_sd_s: Option<f32>,
    /// Reached within 5 % of the oracle's time (`None` when the oracle knows no route).
    pub within_5pct: Option<bool>,
    /// The labels of the states passed.
    pub path: Vec<String>,
    /// The oracle's route.
    pub oracle_path: Vec<String>,
    /// Whether the high level chose the oracle's route (whatever the low level then did).
    pub on_oracle_route: bool,
    /// Why the run stopped short (`GreedyRun::failure`).
    pub failure: String,
}

/// One greedy run judged against the oracle: the run and its row of the report.
pub fn greedy_row(
    trainer: &Trainer,
    ll: &mut dyn LowLevel,
    oracle: &Oracle,
    start: StateId,
) -> (GreedyRun, GreedyRow) {
    let world = trainer.world();
    let goal = trainer.goal();
    let run = trainer.greedy(ll, start);
    let o = oracle.time(world, start, goal);
    let within = o.map(|o| run.reached && run.time_s <= o * 1.05);
    let oracle_path = oracle.route(world, start, goal);
    let on_oracle_route = run.path.len() <= oracle_path.len() && oracle_path.starts_with(&run.path)
        || run.path == oracle_path;
    let row = GreedyRow {
        start: run.start.clone(),
        reached: run.reached,
        time_s: run.time_s,
        oracle_time_s: o,
        oracle_sd_s: oracle.time_sd(world, start, goal),
        within_5pct: within,
        path: run.path.clone(),
        oracle_path,
        on_oracle_route,
        failure: run.failure.clone(),
    };
    (run, row)
}

/// The report of a training run (`hrlnav train --json`, the page's `hrlnav.train()`).
#[derive(Clone, Debug, Serialize)]
pub struct TrainReport {
    /// The maze's name.
    pub maze: String,
    /// The goal trained towards.
    pub goal: Option<String>,
    /// The layer below (`"topo"`, `"sim"`).
    pub low_level: &'static str,
    /// High-level states.
    pub states: usize,
    /// Of which doors.
    pub door_states: usize,
    /// The states' labels, in state order.
    pub state_labels: Vec<String>,
    /// Episodes trained.
    pub episodes: usize,
    /// Decisions of each episode (Fig. 4.4).
    pub steps_per_episode: Vec<usize>,
    /// Reward sum of each episode (Fig. 4.5).
    pub reward_per_episode: Vec<f32>,
    /// Simulated seconds of each episode.
    pub time_per_episode_s: Vec<f32>,
    /// The start label of each episode.
    pub start_per_episode: Vec<String>,
    /// Visits per state label (Fig. 4.3).
    pub visits: BTreeMap<String, u64>,
    /// The Q table: per state label, the value of each action by name.
    pub q: BTreeMap<String, BTreeMap<&'static str, f32>>,
    /// Episodes ended by a cap.
    pub capped_episodes: usize,
    /// The greedy run from every start next to the oracle (Fig. 4.6).
    pub greedy: Vec<GreedyRow>,
    /// Whether every start's run is within 5 % of the oracle.
    pub all_within_5pct_of_oracle: bool,
    /// Drives of the oracle's measurement that ended elsewhere than the map says.
    pub oracle_mismatches: usize,
    /// Drives of the oracle's measurement left out of their edge as stalls
    /// ([`crate::oracle::STALL_FACTOR`]).
    pub oracle_outliers: usize,
    /// Wall-clock seconds of the training.
    pub train_wall_s: f64,
    /// The preset the hyper-parameters started from (flags may override its settings;
    /// `config` holds what was used).
    pub preset: Preset,
    /// The hyper-parameters.
    pub config: TrainerConfig,
}

/// The report of a training run: maze, goal, state space, per-episode steps, rewards,
/// times and starts, visits per state, the Q table, and the greedy run from every start
/// next to the oracle; `ll` drives the greedy runs; `preset` is the one the trainer's
/// configuration started from.
pub fn train_report(
    trainer: &Trainer,
    ll: &mut dyn LowLevel,
    oracle: &Oracle,
    wall_s: f64,
    preset: Preset,
) -> TrainReport {
    let world = trainer.world();
    let maze = world.maze();
    let greedy: Vec<GreedyRow> = trainer
        .starts()
        .iter()
        .map(|&s| greedy_row(trainer, ll, oracle, s).1)
        .collect();
    let eps = trainer.episodes();
    let visits = world
        .states()
        .iter()
        .zip(trainer.visits())
        .map(|(st, &v)| (st.label.clone(), v))
        .collect();
    let q = world
        .state_ids()
        .zip(world.states())
        .map(|(i, st)| {
            let [a, b] = world.actions(i);
            let values = BTreeMap::from([
                (a.name(), trainer.q().get(i.0, 0)),
                (b.name(), trainer.q().get(i.0, 1)),
            ]);
            (st.label.clone(), values)
        })
        .collect();
    TrainReport {
        maze: maze.name.clone(),
        goal: maze.goal(trainer.goal()).map(|g| g.name.clone()),
        low_level: ll.name(),
        states: world.len(),
        door_states: maze.topology().doors().len(),
        state_labels: world.states().iter().map(|s| s.label.clone()).collect(),
        episodes: eps.len(),
        steps_per_episode: eps.iter().map(|e| e.steps).collect(),
        reward_per_episode: eps.iter().map(|e| e.reward_sum).collect(),
        time_per_episode_s: eps.iter().map(|e| e.time_s).collect(),
        start_per_episode: eps.iter().map(|e| e.start.clone()).collect(),
        visits,
        q,
        capped_episodes: eps.iter().filter(|e| e.capped).count(),
        all_within_5pct_of_oracle: greedy.iter().all(|r| r.within_5pct == Some(true)),
        greedy,
        oracle_mismatches: oracle.mismatches,
        oracle_outliers: oracle.outliers,
        train_wall_s: wall_s,
        preset,
        config: *trainer.config(),
    }
}

/// What a tour report needs besides the legs.
#[derive(Clone, Debug)]
pub struct TourContext<'a> {
    /// How legs were planned.
    pub planner: Planner,
    /// The layer below (`"topo"`, `"sim"`).
    pub low_level: &'static str,
    /// Training episodes, `None` when the high level was loaded.
    pub episodes: Option<usize>,
    /// Whether the high level was loaded from a file.
    pub loaded: bool,
    /// Wall-clock seconds of training, if trained.
    pub train_wall_s: Option<f64>,
    /// Obstacles placed for the tour.
    pub blocked: &'a [Cell],
    /// The preset the training's configuration started from.
    pub preset: Preset,
}

/// A path Alg. 6 memorised between two goals.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathRow {
    /// The goal it starts at.
    pub from: String,
    /// The goal it reaches.
    pub to: String,
    /// Its simulated seconds.
    pub time_s: f32,
    /// The state labels passed, arrival included.
    pub states: Vec<String>,
}

/// The report of a tour (`hrlnav tour --json`, the page's `hrlnav.tour()`).
#[derive(Clone, Debug, Serialize)]
pub struct TourRunReport {
    /// The maze's name.
    pub maze: String,
    /// The layer below.
    pub low_level: &'static str,
    /// `"memorised"` or `"graph"`.
    pub planner: &'static str,
    /// The goal the high level was trained towards.
    pub train_goal: String,
    /// Training episodes, `None` when loaded.
    pub episodes: Option<usize>,
    /// Whether the high level was loaded from a file.
    pub loaded: bool,
    /// Wall-clock seconds of training.
    pub train_wall_s: Option<f64>,
    /// Obstacles placed for the tour, `[col, row]`.
    pub blocked: Vec<[i32; 2]>,
    /// The legs, in order.
    pub legs: Vec<LegResult>,
    /// Sum of the legs' times.
    pub total_time_s: f32,
    /// Sum of the legs' oracle times.
    pub oracle_total_s: Option<f32>,
    /// The spread of that sum: the square root of the legs' summed `oracle_sd_s²`.
    pub oracle_total_sd_s: Option<f32>,
    /// `total_time_s / oracle_total_s`.
    pub ratio_to_oracle: Option<f32>,
    /// Whether every leg arrived.
    pub all_reached: bool,
    /// The paths Alg. 6 memorised.
    pub memorised_paths: Vec<PathRow>,
    /// The preset the hyper-parameters started from.
    pub preset: Preset,
    /// The hyper-parameters.
    pub config: TrainerConfig,
}

/// The report of a tour: its legs next to the oracle, the memorised paths Alg. 6 found,
/// and the context (planner, training, blocks).
pub fn tour_report(trainer: &Trainer, report: &TourReport, ctx: &TourContext<'_>) -> TourRunReport {
    let world = trainer.world();
    let maze = world.maze();
    let name = |g: maze::GoalId| maze.goal(g).map_or(String::new(), |x| x.name.clone());
    let memorised_paths = trainer
        .paths()
        .paths()
        .map(|p| PathRow {
            from: name(p.from),
            to: name(p.to),
            time_s: p.time_s(),
            states: p
                .steps
                .iter()
                .map(|s| world.label(s.state).to_string())
                .chain([world.label(p.arrival).to_string()])
                .collect(),
        })
        .collect();
    TourRunReport {
        maze: maze.name.clone(),
        low_level: ctx.low_level,
        planner: ctx.planner.name(),
        train_goal: name(trainer.goal()),
        episodes: ctx.episodes,
        loaded: ctx.loaded,
        train_wall_s: ctx.train_wall_s,
        blocked: cells(ctx.blocked),
        legs: report.legs.clone(),
        total_time_s: report.total_time_s,
        oracle_total_s: report.oracle_total_s,
        oracle_total_sd_s: report.oracle_total_sd_s,
        ratio_to_oracle: report.oracle_total_s.map(|o| report.total_time_s / o),
        all_reached: report.all_reached,
        memorised_paths,
        preset: ctx.preset,
        config: *trainer.config(),
    }
}

fn cells(cells: &[Cell]) -> Vec<[i32; 2]> {
    cells.iter().map(|c| [c.col, c.row]).collect()
}

/// The report of §4.4's experiment (`hrlnav dynamic --json`).
#[derive(Clone, Debug, Serialize)]
pub struct DynamicRunReport {
    /// The maze's name.
    pub maze: String,
    /// The goal.
    pub goal: String,
    /// The layer below.
    pub low_level: &'static str,
    /// The start's label.
    pub start: String,
    /// The blocked cells, `[col, row]`.
    pub block: Vec<[i32; 2]>,
    /// Training episodes before the block.
    pub episodes: usize,
    /// Wall-clock seconds of that training.
    pub train_wall_s: f64,
    /// The blocked-door memory the run started from.
    pub memory_loaded: Vec<BlockedEntry>,
    /// Whether the block lies on the greedy route before it.
    pub block_on_route: bool,
    /// The greedy route before the block.
    pub before: GreedyRun,
    /// With the block.
    pub blocked: BlockedPhase,
    /// After removing it.
    pub reopened: ReopenedPhase,
    /// The memory file written, if any.
    pub memory_written: Option<String>,
    /// The preset the hyper-parameters started from.
    pub preset: Preset,
    /// The hyper-parameters.
    pub config: TrainerConfig,
}

/// What a §4.4 report needs besides the experiment's outcome.
#[derive(Clone, Debug)]
pub struct DynamicContext<'a> {
    /// The start state.
    pub start: StateId,
    /// The blocked cells.
    pub block: &'a [Cell],
    /// Training episodes before the block.
    pub episodes: usize,
    /// Wall-clock seconds of that training.
    pub train_wall_s: f64,
    /// The memory the run started from.
    pub memory_loaded: Vec<BlockedEntry>,
    /// The memory file written.
    pub memory_written: Option<String>,
    /// The preset the training's configuration started from.
    pub preset: Preset,
}

/// The report of §4.4's experiment run by `trainer` on `ll`.
pub fn dynamic_report(
    trainer: &Trainer,
    ll: &dyn LowLevel,
    report: DynamicReport,
    ctx: DynamicContext<'_>,
) -> DynamicRunReport {
    let world = trainer.world();
    let maze = world.maze();
    DynamicRunReport {
        maze: maze.name.clone(),
        goal: maze
            .goal(trainer.goal())
            .map_or(String::new(), |g| g.name.clone()),
        low_level: ll.name(),
        start: world.label(ctx.start).to_string(),
        block: cells(ctx.block),
        episodes: ctx.episodes,
        train_wall_s: ctx.train_wall_s,
        memory_loaded: ctx.memory_loaded,
        block_on_route: report.block_on_route,
        before: report.before,
        blocked: report.blocked,
        reopened: report.reopened,
        memory_written: ctx.memory_written,
        preset: ctx.preset,
        config: *trainer.config(),
    }
}

/// One random maze trained on and judged (a row of `hrlnav unseen --json`).
#[derive(Clone, Debug, Serialize)]
pub struct UnseenMazeReport {
    /// The maze's name.
    pub maze: String,
    /// The seed it was drawn with.
    pub seed: u64,
    /// The seed the learner and the low level were seeded with.
    pub learner_seed: u64,
    /// Its doors.
    pub doors: usize,
    /// Training episodes.
    pub episodes: usize,
    /// Wall-clock seconds of the training.
    pub wall_s: f64,
    /// Episodes ended by a cap.
    pub capped_episodes: usize,
    /// Whether every start's greedy run reached the goal.
    pub all_reached: bool,
    /// Whether every start's run is within 5 % of the oracle.
    pub all_within_5pct: bool,
    /// The worst time ratio to the oracle over the runs that arrived.
    pub worst_ratio: Option<f64>,
    /// The greedy run from every start.
    pub greedy: Vec<GreedyRow>,
    /// §4.4 on this maze (`hrlnav unseen --dynamic`), after the judging above.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamic: Option<UnseenDynamic>,
}

/// §4.4's experiment on a random maze: a block chosen on a start's greedy route
/// ([`crate::dynamic::block_for_route`]), detected from what the robot recognised, the goal
/// reached around it, and the route rediscovered once it is gone.
#[derive(Clone, Debug, Serialize)]
pub struct UnseenDynamic {
    /// The start state's label (the first start whose greedy route has a block cell).
    pub start: String,
    /// The blocked cell, `[col, row]`; `None` when no start's route had one (nothing run).
    pub block: Option<[i32; 2]>,
    /// Whether the robot detected the block (§4.4).
    pub detected: bool,
    /// Whether it reached the goal with the block in place.
    pub reached: bool,
    /// Whether, the block removed, the greedy route was as fast as before again.
    pub rediscovered: bool,
}

impl UnseenDynamic {
    /// The row of a run on `world` from `start` with `block` (`None`: no block found).
    pub fn new(
        world: &crate::World,
        start: StateId,
        block: Option<Cell>,
        report: Option<&DynamicReport>,
    ) -> UnseenDynamic {
        UnseenDynamic {
            start: world.label(start).to_string(),
            block: block.map(|c| [c.col, c.row]),
            detected: report.is_some_and(|r| r.blocked.detected),
            reached: report.is_some_and(|r| r.blocked.reached),
            rediscovered: report.is_some_and(|r| r.reopened.rediscovered),
        }
    }

    /// Detected, reached and rediscovered: §4.4 passed on this maze.
    pub fn passed(&self) -> bool {
        self.detected && self.reached && self.rediscovered
    }
}

/// Judges the greedy runs of `trainer` from every start against `oracle`: the maze drawn
/// with `seed`, the learner seeded with `learner_seed`, trained in `wall_s` seconds.
pub fn unseen_maze_report(
    trainer: &Trainer,
    ll: &mut dyn LowLevel,
    oracle: &Oracle,
    seed: u64,
    learner_seed: u64,
    wall_s: f64,
) -> UnseenMazeReport {
    let maze = trainer.world().maze();
    let mut greedy = Vec::new();
    let (mut all_reached, mut all_within, mut worst) = (true, true, None::<f64>);
    for &s in trainer.starts() {
        let (run, row) = greedy_row(trainer, ll, oracle, s);
        all_reached &= run.reached;
        all_within &= row.within_5pct == Some(true);
        if let (true, Some(o)) = (run.reached, row.oracle_time_s) {
            let ratio = f64::from(run.time_s) / f64::from(o);
            worst = Some(worst.map_or(ratio, |w: f64| w.max(ratio)));
        }
        greedy.push(row);
    }
    UnseenMazeReport {
        maze: maze.name.clone(),
        seed,
        learner_seed,
        doors: maze.topology().doors().len(),
        episodes: trainer.episodes().len(),
        wall_s,
        capped_episodes: trainer.episodes().iter().filter(|e| e.capped).count(),
        all_reached,
        all_within_5pct: all_within,
        worst_ratio: worst,
        greedy,
        dynamic: None,
    }
}

/// The report of `hrlnav unseen --json`: every random maze's row and the counts.
#[derive(Clone, Debug, Serialize)]
pub struct UnseenReport {
    /// Lattice nodes, `[w, h]`.
    pub nodes: [i32; 2],
    /// Cells between lattice nodes.
    pub pitch: i32,
    /// Mazes run.
    pub mazes: usize,
    /// Mazes where every start reached the goal.
    pub all_reached: usize,
    /// Mazes where every start was within 5 % of the oracle.
    pub all_within_5pct: usize,
    /// With `--dynamic`: mazes where §4.4 passed (block detected, goal reached around it,
    /// route rediscovered).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamic_passed: Option<usize>,
    /// Wall-clock seconds of the whole run.
    pub wall_s: f64,
    /// One row per maze.
    pub results: Vec<UnseenMazeReport>,
}
