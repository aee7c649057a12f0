//! `hrlnav unseen`: the high level on mazes nobody tuned it on. Generates `N`
//! random valid mazes (`maze::random`), trains on each from its starts towards its goal
//! — episodes scaled with the door count as the thesis's 300 for 12 doors and 500 for
//! 33 — and judges every start's greedy run against the oracle. The mazes run in
//! parallel (rayon); each is the same as `hrlnav train` on the file `hrlnav generate`
//! writes for its seed.

use std::time::Instant;

use hierarchy::dynamic::{DynamicConfig, block_for_route, run_dynamic};
use hierarchy::report::{UnseenDynamic, UnseenMazeReport, UnseenReport, unseen_maze_report};
use hierarchy::{Task, Trainer, World};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::output::{CmdResult, Report};
use crate::train::{Common, low_level, oracle, train};

/// Arguments of `hrlnav unseen`.
#[derive(clap::Args)]
pub struct Args {
    /// How many random mazes (their seeds are `--first-maze`, or `--seed`, then the next
    /// ones; a seed whose draw is unusable is skipped for the next). At most 1000.
    #[arg(long, default_value_t = 20, value_parser = crate::limits::count(1, crate::limits::MAZES))]
    mazes: usize,
    /// Lattice nodes per maze, `WxH` (see `hrlnav generate`).
    #[arg(long, default_value = "5x4")]
    nodes: String,
    /// Cells from one lattice node to the next (see `hrlnav generate`).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(i32).range(3..=10))]
    pitch: i32,
    /// Training episodes per door (at least 300 in all, the thesis's maze-1 count). At most 10 000.
    #[arg(long, default_value_t = 15, value_parser = crate::limits::count(1, 10_000))]
    episodes_per_door: usize,
    /// Then run §4.4 on each maze, as `hrlnav dynamic` does: a block on the first start's
    /// greedy route whose route has a straight corridor cell away from the junctions
    /// (`hierarchy::dynamic::block_for_route`), detected, driven around, reopened.
    #[arg(long)]
    dynamic: bool,
    /// The first maze's seed, so that several learner seeds (`--seed`) meet the same
    /// mazes. Left out, the mazes are drawn from `--seed` on and each maze trains with its
    /// own seed.
    #[arg(long)]
    first_maze: Option<u64>,
    /// The learner's and the low level's flags, as for `hrlnav train` (without
    /// `--first-maze`, each maze's seed replaces `--seed`).
    #[command(flatten)]
    common: Common,
}

/// Runs `hrlnav unseen`.
pub fn run(args: Args) -> CmdResult {
    let (w, h) = maze::random::parse_nodes(&args.nodes).map_err(|e| format!("--nodes {e}"))?;
    let mut mazes = Vec::with_capacity(args.mazes);
    let mut seed = args.first_maze.unwrap_or(args.common.seed);
    while mazes.len() < args.mazes {
        let (s, m) = maze::random::generate_from(seed, w, h, args.pitch)
            .ok_or_else(|| format!("no valid {w}x{h} maze from seed {seed}"))?;
        mazes.push((s, m));
        seed = s + 1;
    }
    let bar = ProgressBar::new(mazes.len() as u64).with_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} mazes {elapsed}")
            .map_err(|e| e.to_string())?,
    );
    bar.set_prefix("unseen");
    let t0 = Instant::now();
    let rows: Vec<Result<UnseenMazeReport, String>> = mazes
        .par_iter()
        .map(|(s, m)| {
            let r = one(&args, *s, m);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let rows: Vec<UnseenMazeReport> = rows.into_iter().collect::<Result<_, _>>()?;
    let reached = rows.iter().filter(|r| r.all_reached).count();
    let within = rows.iter().filter(|r| r.all_within_5pct).count();
    let dynamic_passed = args.dynamic.then(|| {
        rows.iter()
            .filter(|r| r.dynamic.as_ref().is_some_and(UnseenDynamic::passed))
            .count()
    });
    let mut text = String::new();
    for r in &rows {
        let dynamic = r.dynamic.as_ref().map_or(String::new(), |d| match d.block {
            Some([c, row]) => format!(
                "  §4.4 from {} block {c},{row}: detected {} reached {} rediscovered {}",
                d.start, d.detected, d.reached, d.rediscovered
            ),
            None => "  §4.4: no block cell on any start's route".into(),
        });
        text.push_str(&format!(
            "  {:<18} {:>3} doors {:>4} episodes  reached {:<5} within 5 % {:<5} worst ratio {}{dynamic}\n",
            r.maze,
            r.doors,
            r.episodes,
            r.all_reached,
            r.all_within_5pct,
            r.worst_ratio.map_or("-".into(), |x| format!("{x:.3}"))
        ));
    }
    if let Some(n) = dynamic_passed {
        text.push_str(&format!(
            "§4.4 passed (block detected, goal reached around it, route rediscovered) on {n} of {} mazes\n",
            rows.len()
        ));
    }
    let wall_s = t0.elapsed().as_secs_f64();
    text.push_str(&format!(
        "{} random {w}x{h} mazes, low level {:?}: every start reached on {reached}, every start within 5 % of the oracle on {within} ({wall_s:.2} s wall)\n",
        rows.len(),
        args.common.low_level,
    ));
    let report = UnseenReport {
        nodes: [w, h],
        pitch: args.pitch,
        mazes: rows.len(),
        all_reached: reached,
        all_within_5pct: within,
        dynamic_passed,
        wall_s,
        results: rows,
    };
    Report::new(&report, text)
}

/// Trains and judges the random maze of seed `maze_seed`; its row of the report.
fn one(args: &Args, maze_seed: u64, m: &maze::Maze) -> Result<UnseenMazeReport, String> {
    let seed = if args.first_maze.is_some() {
        args.common.seed
    } else {
        maze_seed
    };
    let common = Common {
        seed,
        ..args.common.clone()
    };
    let world = World::new(m);
    let doors = m.topology().doors().len();
    let episodes = 300.max(args.episodes_per_door * doors);
    let mut ll = low_level(&common, m, seed)?;
    let starts = world.start_states().to_vec();
    let mut trainer = Trainer::new(
        world.clone(),
        maze::GoalId(0),
        starts,
        common.config(Task::SingleGoal),
        seed,
    )
    .map_err(|e| e.to_string())?;
    let wall_s = train(&mut trainer, ll.as_mut(), episodes)?;
    let oracle = oracle(&common, trainer.config(), m, &world)?;
    let mut row = unseen_maze_report(&trainer, ll.as_mut(), &oracle, maze_seed, seed, wall_s);
    if args.dynamic {
        let goal = trainer.goal();
        let starts = trainer.starts().to_vec();
        let found = starts.iter().find_map(|&s| {
            let route = trainer.greedy(ll.as_mut(), s);
            let block = route
                .reached
                .then(|| block_for_route(&world, &route.states, goal))
                .flatten();
            block.map(|c| (s, c))
        });
        row.dynamic = Some(match found {
            Some((start, cell)) => {
                let r = run_dynamic(
                    &mut trainer,
                    ll.as_mut(),
                    start,
                    &[cell],
                    &DynamicConfig::default(),
                )
                .map_err(|e| e.to_string())?;
                UnseenDynamic::new(&world, start, Some(cell), Some(&r))
            }
            None => UnseenDynamic::new(&world, starts[0], None, None),
        });
    }
    Ok(row)
}
