//! `hrlnav train`: high-level Q-learning towards one goal (§4.2) and its evaluation —
//! greedy runs from every start against the oracle, visits, steps and reward sums per
//! episode (Fig. 4.3–4.6). Also the shared helpers of `tour` and `dynamic`: maze
//! loading, low-level choice and hyper-parameter flags.

use std::path::{Path, PathBuf};
use std::time::Instant;

use hierarchy::session::{self, LowLevelKind as Kind};
use hierarchy::{LowLevel, Oracle, Preset, Task, Trainer, TrainerConfig, World};

use crate::output::{CmdResult, Report};

/// Which low level drives the high-level actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum LowLevelKind {
    /// The corridor-time model: fast, no physics (corridor length / speed + turn penalties).
    Topo,
    /// The simulated E-puck with the learned skills.
    Sim,
}

/// Flags shared by `train`, `tour` and `dynamic`.
#[derive(clap::Args, Clone, Debug)]
pub struct Common {
    /// Random seed (episodes' starts, ε-greedy draws).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Which low level: the simulated E-puck with the learned skills (needs `--skills
    /// DIR`, default web/tables) or `topo`, the corridor-time model (fast, no physics).
    /// Every report names the one used.
    #[arg(long = "low-level", value_enum, default_value_t = LowLevelKind::Sim)]
    pub low_level: LowLevelKind,
    /// The low-level tables (forward/left/right.table) for `--low-level sim`.
    #[arg(long, default_value = "web/tables")]
    pub skills: PathBuf,
    /// Learning rate α (§4.2.1).
    #[arg(long, default_value_t = TrainerConfig::default().alpha)]
    pub alpha: f32,
    /// Discount γ (§4.2.1).
    #[arg(long, default_value_t = TrainerConfig::default().gamma)]
    pub gamma: f32,
    /// Exploration ε (§4.2.1).
    #[arg(long, default_value_t = TrainerConfig::default().epsilon)]
    pub epsilon: f32,
    /// `thesis`: everything as chapter 4 writes it — Q starts at 0, Eq. 4.1 pays +100 at
    /// the goal, no invert action while learning one goal, Alg. 6 keeps the shorter state
    /// list; `ours`: the goal reward as the initial Q, the last decision's time charged,
    /// invert always available, the faster path kept with loops erased. The flags below
    /// override either.
    #[arg(long, value_enum, default_value_t = PresetArg::Ours)]
    pub preset: PresetArg,
    /// Eq. 4.1 read literally: +100 at the goal whatever the last action's time.
    #[arg(long)]
    pub literal_reward: bool,
    /// Initial Q value (the preset's when left out: thesis 0, ours the goal reward 100).
    #[arg(long)]
    pub q_init: Option<f32>,
    /// §4.4: repeat the backup at a detected block until another action is preferred
    /// (at most this many times; 0 = plain Q-learning).
    #[arg(long, default_value_t = TrainerConfig::default().block_replays)]
    pub block_replays: usize,
    /// On a detected block, update the other doors entering the same corridor too.
    #[arg(long)]
    pub block_siblings: bool,
    /// Charge a decision after which the robot got lost (no landmark within the leg cap)
    /// with a terminal backup.
    #[arg(long)]
    pub penalize_lost: bool,
    /// No invert-direction action (§4.2's robot, Alg. 7 for reversed paths).
    #[arg(long)]
    pub no_invert: bool,
}

impl From<LowLevelKind> for Kind {
    fn from(k: LowLevelKind) -> Kind {
        match k {
            LowLevelKind::Topo => Kind::Topo,
            LowLevelKind::Sim => Kind::Sim,
        }
    }
}

/// `--preset`: [`Preset`]'s two values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PresetArg {
    /// This project's defaults.
    Ours,
    /// Chapter 4 as written.
    Thesis,
}

impl Common {
    /// The preset chosen.
    pub fn preset(&self) -> Preset {
        match self.preset {
            PresetArg::Ours => Preset::Ours,
            PresetArg::Thesis => Preset::Thesis,
        }
    }

    /// The hyper-parameters these flags give for `task`: the preset's, then each flag
    /// given on top of it.
    pub fn config(&self, task: Task) -> TrainerConfig {
        let base = self.preset().config(task);
        TrainerConfig {
            alpha: self.alpha,
            gamma: self.gamma,
            epsilon: self.epsilon,
            charge_final_leg: base.charge_final_leg && !self.literal_reward,
            invert: base.invert && !self.no_invert,
            q_init: self.q_init.unwrap_or(base.q_init),
            block_replays: self.block_replays,
            block_siblings: self.block_siblings,
            penalize_lost: self.penalize_lost,
            ..base
        }
    }
}

/// Loads a maze file.
pub fn load_maze(path: &Path) -> Result<maze::Maze, String> {
    maze::Maze::load(path).map_err(|e| e.to_string())
}

/// The low-level tables when the simulated robot is asked for (none for the model).
pub fn skills_for(common: &Common) -> Result<Option<skills::Skills>, String> {
    match common.low_level {
        LowLevelKind::Topo => Ok(None),
        LowLevelKind::Sim => skills::Skills::load(&common.skills)
            .map(Some)
            .map_err(|e| e.to_string()),
    }
}

/// Builds the chosen low level for `maze` (`seed` seeds the simulator's noise and slip).
pub fn low_level(
    common: &Common,
    maze: &maze::Maze,
    seed: u64,
) -> Result<Box<dyn LowLevel>, String> {
    let skills = skills_for(common)?;
    session::low_level(common.low_level.into(), maze, skills.as_ref(), seed)
        .map_err(|e| e.to_string())
}

/// The goal index: `--goal NAME`, or the maze's only goal.
pub fn pick_goal(maze: &maze::Maze, name: Option<&str>) -> Result<maze::GoalId, String> {
    session::training_goal(maze, name).map_err(|e| match e {
        hierarchy::HierError::PickGoal { .. } => format!("{e}: --goal NAME"),
        e => e.to_string(),
    })
}

/// Measures the oracle with a fresh low level of the same kind; without the invert
/// action in `cfg`, the oracle's robot has none either.
pub fn oracle(
    common: &Common,
    cfg: &TrainerConfig,
    maze: &maze::Maze,
    world: &World,
) -> Result<Oracle, String> {
    let skills = skills_for(common)?;
    session::oracle(
        common.low_level.into(),
        maze,
        world,
        skills.as_ref(),
        common.seed,
        cfg.invert,
    )
    .map_err(|e| e.to_string())
}

/// Arguments of `hrlnav train`.
#[derive(clap::Args)]
pub struct Args {
    /// The maze file.
    #[arg(long)]
    maze: PathBuf,
    #[command(flatten)]
    common: Common,
    /// The goal to learn (may be left out when the maze has one goal).
    #[arg(long)]
    goal: Option<String>,
    /// Training episodes (thesis: 300 for maze 1, 500 for maze 2). At most 100 000.
    #[arg(long, default_value_t = 300, value_parser = crate::limits::count(1, crate::limits::EPISODES))]
    episodes: usize,
    /// Save the learned Q table here (tabular file format; the memorised paths, the
    /// experience graph and the blocked memory ride in its metadata).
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
    crate::output::check_outputs(&[args.out.as_deref()], &[args.svg.as_deref()])?;
    let maze = load_maze(&args.maze)?;
    let goal = pick_goal(&maze, args.goal.as_deref())?;
    let world = World::new(&maze);
    let mut ll = low_level(&args.common, &maze, args.common.seed)?;
    let starts = world.start_states().to_vec();
    let mut trainer = Trainer::new(
        world.clone(),
        goal,
        starts,
        args.common.config(Task::SingleGoal),
        args.common.seed,
    )
    .map_err(|e| e.to_string())?;
    trainer.set_path_config(args.common.preset().path_config());
    // The oracle does not depend on what is learned (its own low level and noise), so it
    // is measured on the other cores while the robot trains.
    let cfg = *trainer.config();
    let (wall_s, oracle) = std::thread::scope(|scope| {
        let judged = scope.spawn(|| oracle(&args.common, &cfg, &maze, &world));
        let wall_s = train(&mut trainer, ll.as_mut(), args.episodes);
        let oracle = judged
            .join()
            .unwrap_or_else(|_| Err("the oracle's thread failed".to_string()));
        (wall_s, oracle)
    });
    let (wall_s, oracle) = (wall_s?, oracle?);

    // One report builder for the CLI and the page (hierarchy::report).
    let report = hierarchy::report::train_report(
        &trainer,
        ll.as_mut(),
        &oracle,
        wall_s,
        args.common.preset(),
    );
    if let Some(path) = &args.out {
        // The Q table with the paths, graph and memory in its metadata (`tour --q` reads it).
        save_table(&trainer.knowledge_table(), path)?;
    }
    if let Some(dir) = &args.svg {
        // Fig. 4.6 superposes ten runs per start; the corridor-time model is deterministic: one.
        let per_start = if ll.name() == "sim" { 10 } else { 1 };
        let runs = greedy_runs(&trainer, ll.as_mut(), per_start);
        crate::hl_svg::train_figures(dir, &trainer, &runs, ll.name())?;
    }
    let mut text = format!(
        "{} → {} ({} states, {} episodes, {} capped, {:.3} s wall, low level {}, preset {})\n",
        report.maze,
        report.goal.as_deref().unwrap_or(""),
        report.states,
        report.episodes,
        report.capped_episodes,
        report.train_wall_s,
        report.low_level,
        report.preset.name()
    );
    for row in &report.greedy {
        text.push_str(&format!(
            "  {:<12} reached {:<5} time {:7.1} s  oracle {:>13} s  path {}\n",
            row.start,
            row.reached,
            row.time_s,
            oracle_text(row.oracle_time_s, row.oracle_sd_s),
            row.path.join(" ")
        ));
    }
    Report::new(&report, text)
}

/// An oracle time with the spread of the drives it averaged, `166.2 ± 4.1` (s), or `-`
/// when the oracle knows no route.
pub fn oracle_text(time_s: Option<f32>, sd_s: Option<f32>) -> String {
    match (time_s, sd_s) {
        (Some(t), Some(sd)) => format!("{t:.1} ± {sd:.1}"),
        (Some(t), None) => format!("{t:.1}"),
        (None, _) => "-".into(),
    }
}

/// `per_start` greedy runs from every start with their recorded trails (for the pictures).
pub fn greedy_runs(
    trainer: &Trainer,
    ll: &mut dyn LowLevel,
    per_start: usize,
) -> Vec<crate::hl_svg::TrailedRun> {
    let mut out = Vec::new();
    for &s in trainer.starts() {
        for _ in 0..per_start {
            ll.record_trail(true);
            let run = trainer.greedy(ll, s);
            let trail = crate::hl_svg::positions(&ll.take_trail());
            ll.record_trail(false);
            out.push((run, trail));
        }
    }
    out
}

/// Queues a Q table in the tabular file format as an output (`output::write_file`).
pub fn save_table(q: &tabular::Table, path: &Path) -> Result<(), String> {
    let bytes = q
        .file_bytes(path, tabular::Format::Dense)
        .map_err(|e| e.to_string())?;
    crate::output::write_file(path, &bytes)
}
