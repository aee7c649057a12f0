//! `hrlnav dynamic`: §4.4's experiment. Trains towards a goal, takes the greedy route
//! from one start, blocks a cell, lets the robot detect the block (back at the junction
//! last left), update the state that led there and find another way, then removes the
//! block and runs episodes until the shorter route is found again. The blocked-door
//! memory is read from and written to `--memory FILE` (atomically) so a next run keeps
//! re-checking the blocked path.

use std::path::PathBuf;

use hierarchy::report::{DynamicContext, dynamic_report};
use hierarchy::{BlockedMemory, DynamicConfig, Task, Trainer, World, run_dynamic};

use crate::output::{CmdResult, Report};
use crate::tour::parse_cell;
use crate::train::{Common, load_maze, low_level, pick_goal, train};

/// Arguments of `hrlnav dynamic`.
#[derive(clap::Args)]
pub struct Args {
    /// The maze file.
    #[arg(long)]
    maze: PathBuf,
    #[command(flatten)]
    common: Common,
    /// The goal (may be left out when the maze has one goal).
    #[arg(long)]
    goal: Option<String>,
    /// The cell to block, COL,ROW; repeatable.
    #[arg(long, value_parser = parse_cell, required = true)]
    block: Vec<maze::Cell>,
    /// Training episodes before the block (thesis: 500 for maze 2). At most 100 000.
    #[arg(long, default_value_t = 500, value_parser = crate::limits::count(1, crate::limits::EPISODES))]
    episodes: usize,
    /// The start (1-based, in file order); default the first whose greedy route crosses the block.
    #[arg(long)]
    start: Option<usize>,
    /// The blocked-door memory file: honoured if it exists, written after the run.
    #[arg(long)]
    memory: Option<PathBuf>,
    /// Write the before / blocked / reopened routes here (Fig. 4.9; corridor centre
    /// lines of the states passed).
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    crate::output::check_outputs(&[args.memory.as_deref(), args.svg.as_deref()], &[])?;
    let dynamic_cfg = DynamicConfig::default();
    dynamic_cfg.check().map_err(|e| e.to_string())?;
    let maze = load_maze(&args.maze)?;
    let goal = pick_goal(&maze, args.goal.as_deref())?;
    maze.with_blocked(args.block.clone())
        .map_err(|e| e.to_string())?;
    let world = World::new(&maze);
    let mut ll = low_level(&args.common, &maze, args.common.seed)?;
    let mut trainer = Trainer::new(
        world.clone(),
        goal,
        world.start_states().to_vec(),
        args.common.config(Task::SingleGoal),
        args.common.seed,
    )
    .map_err(|e| e.to_string())?;
    trainer.set_path_config(args.common.preset().path_config());
    let wall = train(&mut trainer, ll.as_mut(), args.episodes)?;
    let loaded_memory = match &args.memory {
        Some(p) => BlockedMemory::load(&world, p).map_err(|e| e.to_string())?,
        None => BlockedMemory::default(),
    };
    let memory_in = loaded_memory.labelled(&world);
    trainer.blocked = loaded_memory;
    let start = match args.start {
        Some(i) => *world.start_states().get(i.wrapping_sub(1)).ok_or_else(|| {
            format!(
                "--start {i}: the maze has {} starts",
                world.start_states().len()
            )
        })?,
        None => {
            let starts = trainer.starts().to_vec();
            starts
                .iter()
                .copied()
                .find(|&s| {
                    hierarchy::dynamic::route_crosses(
                        &world,
                        &trainer.greedy(ll.as_mut(), s).states,
                        &args.block,
                    )
                })
                .unwrap_or(starts[0])
        }
    };
    let report = run_dynamic(&mut trainer, ll.as_mut(), start, &args.block, &dynamic_cfg)
        .map_err(|e| e.to_string())?;
    // Both are written together at the end, or neither (`output::write_file`).
    if let Some(p) = &args.svg {
        let runs = [
            ("before", &report.before, None),
            ("blocked, adapted", &report.blocked.greedy, None),
            ("reopened", &report.reopened.greedy, None),
        ];
        crate::hl_svg::dynamic_figure(p, &world, &runs, ll.name(), &args.block)?;
    }
    if let Some(p) = &args.memory {
        crate::output::write_file(p, trainer.blocked.to_json(&world).as_bytes())?;
    }
    let text = format!(
        "{} dynamic (low level {}, preset {}), start {}, block {:?}\n  before:   {:.1} s  {}\n  blocked:  detected {} reached {} {:.1} s, {} decisions to adapt, greedy after {:?} episodes: {:.1} s {}\n  reopened: rediscovered {} after {:?} episodes: {:.1} s {}\n",
        maze.name,
        ll.name(),
        args.common.preset().name(),
        world.label(start),
        args.block
            .iter()
            .map(|c| (c.col, c.row))
            .collect::<Vec<_>>(),
        report.before.time_s,
        report.before.path.join(" "),
        report.blocked.detected,
        report.blocked.reached,
        report.blocked.time_s,
        report.blocked.decisions_to_adapt,
        report.blocked.episodes_to_adapt,
        report.blocked.greedy.time_s,
        report.blocked.greedy.path.join(" "),
        report.reopened.rediscovered,
        report.reopened.episodes,
        report.reopened.greedy.time_s,
        report.reopened.greedy.path.join(" "),
    );
    let ctx = DynamicContext {
        start,
        block: &args.block,
        episodes: args.episodes,
        train_wall_s: wall,
        memory_loaded: memory_in,
        memory_written: args.memory.as_ref().map(|p| p.display().to_string()),
        preset: args.common.preset(),
    };
    Report::new(&dynamic_report(&trainer, ll.as_ref(), report, ctx), text)
}
