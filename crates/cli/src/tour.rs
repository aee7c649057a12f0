//! `hrlnav tour`: multi-goal navigation (§4.3). Trains the high level towards one goal
//! from starts at the other goals (Alg. 6, memorising the best path between every pair of
//! goals it passes), then drives a route leg by leg with the memorised paths (Alg. 7/8
//! reversal included) or, with `--planner graph`, on the experience graph (§5.2), each
//! leg judged against the oracle. `--block` puts obstacles in the world for the tour.

use std::path::PathBuf;

use hierarchy::session;
use hierarchy::{Planner, Preset, Task, Tour, TourConfig, TourEvent, Trainer, World};

use crate::output::{CmdResult, Report};
use crate::train::{Common, load_maze, low_level, oracle, oracle_text, train};

/// The leg planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PlannerArg {
    /// The thesis's memorised paths (Alg. 6–8).
    Memorised,
    /// The experience graph (beyond the thesis, §5.2).
    Graph,
}

/// Arguments of `hrlnav tour`.
#[derive(clap::Args)]
pub struct Args {
    /// The maze file.
    #[arg(long)]
    maze: PathBuf,
    #[command(flatten)]
    common: Common,
    /// The goals to visit, comma-separated, e.g. home,library,gym,restaurant,home.
    #[arg(long, value_delimiter = ',', required = true)]
    route: Vec<String>,
    /// The goal trained towards (Alg. 6); default `gym` if the maze has one, else the
    /// last goal of the maze.
    #[arg(long)]
    train_goal: Option<String>,
    /// Training episodes (Alg. 6 line 1: 600). At most 100 000.
    #[arg(long, default_value_t = 600, value_parser = crate::limits::count(1, crate::limits::EPISODES))]
    episodes: usize,
    /// How each leg is planned.
    #[arg(long, value_enum, default_value_t = PlannerArg::Memorised)]
    planner: PlannerArg,
    /// Obstacles placed for the tour (not for training), as COL,ROW; repeatable.
    #[arg(long, value_parser = parse_cell)]
    block: Vec<maze::Cell>,
    /// Load the learned high level (Q table with its paths and graph) from this file if
    /// it exists, else train and save it there.
    #[arg(long)]
    q: Option<PathBuf>,
    /// Alg. 6 as written: keep the path with fewer decisions, loops included (the
    /// thesis preset's choice; default of `--preset ours`: less time, loops erased).
    #[arg(long)]
    thesis_paths: bool,
    /// End a leg whose robot left its memorised path (§4.3 does not say what it does
    /// there); default: replan the rest of the leg on the experience graph, beyond the
    /// thesis.
    #[arg(long)]
    off_path_stop: bool,
    /// Write the superposed leg trajectories here (Fig. 4.7).
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Parses `COL,ROW`.
pub fn parse_cell(s: &str) -> Result<maze::Cell, String> {
    let (c, r) = s
        .split_once(',')
        .ok_or_else(|| format!("{s:?} is not COL,ROW"))?;
    let p = |x: &str| {
        x.trim()
            .parse::<i32>()
            .map_err(|_| format!("{s:?} is not COL,ROW"))
    };
    Ok(maze::Cell::new(p(c)?, p(r)?))
}

/// Builds (or loads) the multi-goal trainer of Alg. 6.
pub fn multi_goal_trainer(
    common: &Common,
    maze: &maze::Maze,
    world: &World,
    train_goal: maze::GoalId,
    episodes: usize,
    q: Option<&std::path::Path>,
    thesis_paths: bool,
) -> Result<(Trainer, Option<f64>, bool), String> {
    let starts = session::tour_starts(world, train_goal);
    let mut trainer = Trainer::new(
        world.clone(),
        train_goal,
        starts,
        common.config(Task::MultiGoal),
        common.seed,
    )
    .map_err(|e| e.to_string())?;
    trainer.set_path_config(if thesis_paths {
        Preset::Thesis.path_config()
    } else {
        common.preset().path_config()
    });
    if let Some(path) = q.filter(|p| p.exists()) {
        let table = tabular::Table::read_file(path).map_err(|e| e.to_string())?;
        trainer
            .load_knowledge(table)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok((trainer, None, true));
    }
    let mut ll = low_level(common, maze, common.seed)?;
    let wall = train(&mut trainer, ll.as_mut(), episodes)?;
    if let Some(path) = q {
        crate::train::save_table(&trainer.knowledge_table(), path)?;
    }
    Ok((trainer, Some(wall), false))
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    crate::output::check_outputs(&[args.q.as_deref(), args.svg.as_deref()], &[])?;
    let planner = match args.planner {
        PlannerArg::Memorised => Planner::Memorised,
        PlannerArg::Graph => Planner::Graph,
    };
    // Checked before the training, as every configuration is; `invert` follows the
    // trainer's configuration below.
    let tour_cfg = TourConfig {
        planner,
        replan_off_path: !args.off_path_stop,
        ..TourConfig::default()
    };
    tour_cfg.check().map_err(|e| e.to_string())?;
    let maze = load_maze(&args.maze)?;
    let world = World::new(&maze);
    let route = session::route(&maze, args.route.iter().map(String::as_str))
        .map_err(|e| format!("--route: {e}"))?;
    let train_goal = session::tour_training_goal(&maze, args.train_goal.as_deref())
        .map_err(|e| e.to_string())?;
    let (trainer, wall, loaded) = multi_goal_trainer(
        &args.common,
        &maze,
        &world,
        train_goal,
        args.episodes,
        args.q.as_deref(),
        args.thesis_paths,
    )?;
    let blocked_maze = maze
        .with_blocked(args.block.clone())
        .map_err(|e| e.to_string())?;
    let mut ll = low_level(
        &args.common,
        &blocked_maze,
        session::tour_seed(args.common.seed),
    )?;
    ll.set_blocked(&args.block);
    let oracle = oracle(&args.common, trainer.config(), &blocked_maze, &world)?;
    let cfg = TourConfig {
        invert: trainer.config().invert,
        ..tour_cfg
    };
    let mut tour = Tour::new(&trainer, route, cfg, Some(oracle)).map_err(|e| e.to_string())?;
    let mut trails = Vec::new();
    ll.record_trail(args.svg.is_some());
    loop {
        match tour.step(ll.as_mut()).map_err(|e| e.to_string())? {
            TourEvent::Moved | TourEvent::Blocked { .. } => {}
            TourEvent::LegDone(_) => trails.push(crate::hl_svg::positions(&ll.take_trail())),
            TourEvent::Finished => break,
        }
    }
    let report = tour.report();
    let planner_name = planner.name();
    if let Some(path) = &args.svg {
        crate::hl_svg::tour_figure(
            path,
            &world,
            &report,
            &trails,
            ll.name(),
            planner_name,
            &args.block,
        )?;
    }
    // One report builder for the CLI and the page (hierarchy::report).
    let ctx = hierarchy::report::TourContext {
        planner,
        low_level: ll.name(),
        episodes: if loaded { None } else { Some(args.episodes) },
        loaded,
        train_wall_s: wall,
        blocked: &args.block,
        preset: args.common.preset(),
    };
    let full = hierarchy::report::tour_report(&trainer, &report, &ctx);
    let mut text = format!(
        "{} tour ({} planner, low level {}, preset {}, {} training episodes towards {}{})\n",
        full.maze,
        full.planner,
        full.low_level,
        full.preset.name(),
        args.episodes,
        full.train_goal,
        if full.loaded { ", loaded" } else { "" }
    );
    for l in &full.legs {
        text.push_str(&format!(
            "  {:>10} → {:<10} reached {:<5} {:7.1} s  oracle {:>13} s  [{}] {}{}\n",
            l.from,
            l.to,
            l.reached,
            l.time_s,
            oracle_text(l.oracle_time_s, l.oracle_sd_s),
            l.plan,
            l.path.join(" "),
            if l.note.is_empty() {
                String::new()
            } else {
                format!("  ({})", l.note)
            }
        ));
    }
    text.push_str(&format!(
        "  total {:.1} s, oracle {}, ratio {}\n",
        full.total_time_s,
        match full.oracle_total_s {
            Some(_) => format!(
                "{} s",
                oracle_text(full.oracle_total_s, full.oracle_total_sd_s)
            ),
            None => "-".into(),
        },
        full.ratio_to_oracle
            .map_or("-".into(), |r| format!("{r:.3}"))
    ));
    Report::new(&full, text)
}
