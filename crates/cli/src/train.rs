//! `hrlnav train`: high-level Q-learning towards one goal (§4.2) and its evaluation —
//! greedy runs from every start against the oracle, visits, steps and reward sums per
//! episode (Fig. 4.3–4.6). Also the shared helpers of `tour` and `dynamic`: maze
//! loading, low-level choice and hyper-parameter flags.

use std::path::{Path, PathBuf};
use std::time::Instant;

use hierarchy::{HlConfig, LowLevel, Oracle, TopoConfig, TopologicalLowLevel, Trainer, World};
use serde_json::{Value, json};

use crate::output::{CmdResult, Report};

/// Which low level drives the high-level actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum LowLevelKind {
    /// The fast topological stand-in (a model: corridor length / speed + turn penalties).
    Topo,
    /// The simulated E-puck with the learned skills.
    Sim,
}

/// Flags shared by `train`, `tour` and `dynamic`.
#[derive(clap::Args, Clone, Debug)]
pub struct Common {
    /// The maze file.
    #[arg(long)]
    pub maze: PathBuf,
    /// Random seed (episodes' starts, ε-greedy draws).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Which low level: the topological stand-in or the simulator with skills.
    #[arg(long = "low-level", value_enum, default_value_t = LowLevelKind::Topo)]
    pub low_level: LowLevelKind,
    /// Learning rate α (§4.2.1).
    #[arg(long, default_value_t = HlConfig::default().alpha)]
    pub alpha: f32,
    /// Discount γ (§4.2.1).
    #[arg(long, default_value_t = HlConfig::default().gamma)]
    pub gamma: f32,
    /// Exploration ε (§4.2.1).
    #[arg(long, default_value_t = HlConfig::default().epsilon)]
    pub epsilon: f32,
    /// Eq. 4.1 read literally: +100 at the goal whatever the last action's time.
    #[arg(long)]
    pub literal_reward: bool,
    /// Initial Q value (Alg. 6: 0; default: the goal reward, optimistic).
    #[arg(long, default_value_t = HlConfig::default().q_init)]
    pub q_init: f32,
    /// §4.4: repeat the backup at a detected block until another action is preferred
    /// (at most this many times; 0 = plain Q-learning).
    #[arg(long, default_value_t = HlConfig::default().block_replays)]
    pub block_replays: usize,
    /// No invert-direction action (§4.2's robot, Alg. 7 for reversed paths).
    #[arg(long)]
    pub no_invert: bool,
}

impl Common {
    /// The hyper-parameters these flags give.
    pub fn config(&self) -> HlConfig {
        HlConfig {
            alpha: self.alpha,
            gamma: self.gamma,
            epsilon: self.epsilon,
            charge_final_leg: !self.literal_reward,
            invert: !self.no_invert,
            q_init: self.q_init,
            block_replays: self.block_replays,
            ..HlConfig::default()
        }
    }
}

/// Loads a maze file.
pub fn load_maze(path: &Path) -> Result<maze::Maze, String> {
    maze::Maze::load(path).map_err(|e| e.to_string())
}

/// Builds the chosen low level for `maze`.
pub fn low_level(kind: LowLevelKind, maze: &maze::Maze) -> Result<Box<dyn LowLevel>, String> {
    match kind {
        LowLevelKind::Topo => Ok(Box::new(TopologicalLowLevel::new(maze, TopoConfig::default()))),
        LowLevelKind::Sim => Err("--low-level sim: the skills driver is not integrated yet; use --low-level topo".into()),
    }
}

/// The goal index: `--goal NAME`, or the maze's only goal.
pub fn pick_goal(maze: &maze::Maze, name: Option<&str>) -> Result<usize, String> {
    match name {
        Some(n) => hierarchy::goal_index(maze, n).map_err(|e| e.to_string()),
        None if maze.goals.len() == 1 => Ok(0),
        None => Err(format!(
            "maze {:?} has {} goals; pick one with --goal ({})",
            maze.name,
            maze.goals.len(),
            maze.goals.iter().map(|g| g.name.as_str()).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// Measures the oracle with a fresh low level of the same kind.
pub fn oracle(kind: LowLevelKind, maze: &maze::Maze, world: &World) -> Result<Oracle, String> {
    let mut ll = low_level(kind, maze)?;
    Ok(Oracle::measure(world, ll.as_mut(), 600.0))
}

/// Arguments of `hrlnav train`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// The goal to learn (may be left out when the maze has one goal).
    #[arg(long)]
    goal: Option<String>,
    /// Training episodes (thesis: 300 for maze 1, 500 for maze 2).
    #[arg(long, default_value_t = 300)]
    episodes: usize,
    /// Save the learned Q table here (tabular file format).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the Fig. 4.3–4.6 pictures into this folder.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Trains `episodes` episodes; returns the trainer and the wall-clock seconds.
pub fn train(trainer: &mut Trainer, ll: &mut dyn LowLevel, episodes: usize) -> Result<f64, String> {
    let t0 = Instant::now();
    for _ in 0..episodes {
        trainer.run_episode(ll).map_err(|e| e.to_string())?;
    }
    Ok(t0.elapsed().as_secs_f64())
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    let maze = load_maze(&args.common.maze)?;
    let goal = pick_goal(&maze, args.goal.as_deref())?;
    let world = World::new(&maze);
    let mut ll = low_level(args.common.low_level, &maze)?;
    let starts = world.start_states().to_vec();
    let mut trainer =
        Trainer::new(world.clone(), goal, starts, args.common.config(), args.common.seed).map_err(|e| e.to_string())?;
    let wall_s = train(&mut trainer, ll.as_mut(), args.episodes)?;
    let oracle = oracle(args.common.low_level, &maze, &world)?;

    let mut greedy = Vec::new();
    let mut text = String::new();
    let mut all_ok = true;
    for &s in trainer.starts() {
        let run = trainer.greedy(ll.as_mut(), s);
        let o = oracle.time(&world, s, goal);
        let within = o.map(|o| run.reached && run.time_s <= o * 1.05);
        all_ok &= within == Some(true);
        text.push_str(&format!(
            "  {:<12} reached {:<5} time {:7.1} s  oracle {:>7} s  path {}\n",
            run.start,
            run.reached,
            run.time_s,
            o.map_or("-".into(), |o| format!("{o:.1}")),
            run.path.join(" ")
        ));
        greedy.push(json!({
            "start": run.start, "reached": run.reached, "time_s": run.time_s,
            "oracle_time_s": o, "within_5pct": within, "path": run.path,
            "oracle_path": oracle.route(&world, s, goal), "failure": run.failure,
        }));
    }
    let eps = trainer.episodes();
    let visits: serde_json::Map<String, Value> =
        world.states().iter().zip(trainer.visits()).map(|(st, &v)| (st.label.clone(), json!(v))).collect();
    let capped = eps.iter().filter(|e| e.capped).count();
    if let Some(path) = &args.out {
        save_table(trainer.q(), path)?;
    }
    if let Some(dir) = &args.svg {
        let runs = greedy_runs(&trainer, ll.as_mut());
        crate::hl_svg::train_figures(dir, &trainer, &runs, ll.name())?;
    }
    let json = json!({
        "maze": maze.name, "goal": maze.goals[goal].name, "low_level": ll.name(),
        "states": world.len(),
        "door_states": maze.topology().doors().len(),
        "state_labels": world.states().iter().map(|s| s.label.clone()).collect::<Vec<_>>(),
        "episodes": eps.len(),
        "steps_per_episode": eps.iter().map(|e| e.steps).collect::<Vec<_>>(),
        "reward_per_episode": eps.iter().map(|e| e.reward_sum).collect::<Vec<_>>(),
        "time_per_episode_s": eps.iter().map(|e| e.time_s).collect::<Vec<_>>(),
        "start_per_episode": eps.iter().map(|e| e.start.clone()).collect::<Vec<_>>(),
        "visits": visits,
        "q": world.states().iter().enumerate().map(|(i, st)| (st.label.clone(), json!({
            world.actions(i)[0].name(): trainer.q().get(i, 0), world.actions(i)[1].name(): trainer.q().get(i, 1)
        }))).collect::<serde_json::Map<String, Value>>(),
        "capped_episodes": capped,
        "greedy": greedy,
        "all_within_5pct_of_oracle": all_ok,
        "oracle_mismatches": oracle.mismatches,
        "train_wall_s": wall_s,
        "config": config_json(trainer.config()),
    });
    let text = format!(
        "{} → {} ({} states, {} episodes, {} capped, {:.3} s wall, low level {})\n{text}",
        maze.name,
        maze.goals[goal].name,
        world.len(),
        eps.len(),
        capped,
        wall_s,
        ll.name()
    );
    Ok(Report { json, text, status: 0 })
}

/// The greedy runs from every start (for the pictures).
pub fn greedy_runs(trainer: &Trainer, ll: &mut dyn LowLevel) -> Vec<hierarchy::GreedyRun> {
    trainer.starts().iter().map(|&s| trainer.greedy(ll, s)).collect()
}

/// The hyper-parameters as JSON.
pub fn config_json(c: &HlConfig) -> Value {
    json!({
        "alpha": c.alpha, "gamma": c.gamma, "epsilon": c.epsilon,
        "goal_reward": c.goal_reward, "time_penalty": c.time_penalty,
        "charge_final_leg": c.charge_final_leg, "episode_cap_s": c.episode_cap_s,
        "max_decisions": c.max_decisions, "invert": c.invert, "q_init": c.q_init, "block_replays": c.block_replays, "blocked_epsilon": c.blocked_epsilon,
    })
}

/// Saves a Q table in the tabular file format.
pub fn save_table(q: &tabular::Table, path: &Path) -> Result<(), String> {
    q.write_file(path, tabular::Format::Dense).map_err(|e| format!("{}: {e}", path.display()))
}
