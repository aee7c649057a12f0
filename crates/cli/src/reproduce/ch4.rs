//! Chapter 4, the high level on the simulated E-puck with the shipped tables: learning on
//! maze 1 and maze 2 (Figs. 4.3–4.6), the multi-goal tour with and without the invert
//! action (Fig. 4.7) and the blocked path (§4.4, Fig. 4.9), by `hierarchy`'s `Trainer`,
//! `Oracle`, `Tour` and `run_dynamic`.

use hierarchy::session;
use hierarchy::{
    DynamicConfig, LowLevel, Oracle, Planner, Preset, SimLowLevel, StateId, Task, Tour, TourConfig,
    TourEvent, Trainer, TrainerConfig, World, run_dynamic,
};
use maze::Maze;
use rayon::prelude::*;

use super::{Ctx, Item, Table};
use crate::hl_svg::{self, TrailedRun};
use crate::train::greedy_runs;

fn train(trainer: &mut Trainer, ll: &mut dyn LowLevel, episodes: usize) -> Result<(), String> {
    crate::train::train(trainer, ll, episodes).map(|_| ())
}

const SECTION: &str = "Chapter 4: the high level";

/// A trainer towards the maze's first goal from every start, trained for `episodes` on
/// the simulated robot of `seed` (and that low level, for the greedy runs that follow).
fn trained_towards_first_goal(
    ctx: &Ctx,
    maze: &Maze,
    world: &World,
    seed: u64,
    cfg: TrainerConfig,
    paths: Option<hierarchy::paths::PathConfig>,
    episodes: usize,
) -> Result<(Trainer, SimLowLevel), String> {
    let mut ll = low_level(ctx, maze, seed)?;
    let mut trainer = Trainer::new(
        world.clone(),
        maze::GoalId(0),
        world.start_states().to_vec(),
        cfg,
        seed,
    )
    .map_err(|e| e.to_string())?;
    if let Some(p) = paths {
        trainer.set_path_config(p);
    }
    train(&mut trainer, &mut ll, episodes)?;
    Ok((trainer, ll))
}

fn low_level(ctx: &Ctx, maze: &Maze, seed: u64) -> Result<SimLowLevel, String> {
    SimLowLevel::new(
        maze,
        ctx.skills()?,
        sim::EpuckConfig::default(),
        skills::DriverConfig::default(),
        seed,
    )
    .map_err(|e| e.to_string())
}

/// One start's greedy runs judged: `(runs reaching the goal, runs, mean time, oracle)`.
fn judge_start(
    world: &World,
    oracle: &Oracle,
    runs: &[TrailedRun],
    s: StateId,
) -> (usize, usize, f32, Option<f32>) {
    let label = world.label(s);
    let mine: Vec<_> = runs.iter().filter(|(r, _)| r.start == label).collect();
    let reached = mine.iter().filter(|(r, _)| r.reached).count();
    let mean = mine.iter().map(|(r, _)| r.time_s).sum::<f32>() / mine.len().max(1) as f32;
    (
        reached,
        mine.len(),
        mean,
        oracle.time(world, s, maze::GoalId(0)),
    )
}

/// `(starts whose every run reaches the goal, of those within 5 % of the oracle)`.
fn score(world: &World, oracle: &Oracle, trainer: &Trainer, runs: &[TrailedRun]) -> (usize, usize) {
    let (mut all, mut near) = (0, 0);
    for &s in trainer.starts() {
        let (reached, n, mean, o) = judge_start(world, oracle, runs, s);
        if reached == n {
            all += 1;
            if o.is_some_and(|o| mean <= 1.05 * o) {
                near += 1;
            }
        }
    }
    (all, near)
}

/// Trains one goal on `name` with `Budget::hl_seeds` seeds (in parallel) and writes
/// Figs. 4.3–4.6 of the first into `DIR/name/`; returns the item and the first seed's
/// trainer with its low level (maze 2 goes on to §4.4).
fn single_goal(
    ctx: &Ctx,
    name: &str,
    episodes: usize,
    thesis: &str,
) -> Result<(Item, Trainer, SimLowLevel), String> {
    let maze = ctx.maze(name)?;
    let world = World::new(&maze);
    let seeds: Vec<u64> = (0..ctx.budget.hl_seeds.max(1))
        .map(|k| ctx.seed + k)
        .collect();
    let trained: Vec<Result<(Trainer, SimLowLevel), String>> = seeds
        .par_iter()
        .map(|&seed| {
            trained_towards_first_goal(
                ctx,
                &maze,
                &world,
                seed,
                TrainerConfig::default(),
                None,
                episodes,
            )
        })
        .collect();
    let mut trained = trained.into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut oll = low_level(ctx, &maze, session::oracle_seed(ctx.seed))?;
    let oracle = Oracle::judge(&world, &mut oll);
    let mut scores = Vec::new();
    let mut first_runs = Vec::new();
    for (k, (trainer, ll)) in trained.iter_mut().enumerate() {
        let runs = greedy_runs(trainer, ll, ctx.budget.greedy_runs);
        scores.push(score(&world, &oracle, trainer, &runs));
        if k == 0 {
            first_runs = runs;
        }
    }
    let (trainer, mut ll) = trained.swap_remove(0);
    let runs = first_runs;
    let dir = ctx.dir(name)?;
    hl_svg::train_figures(&dir, &trainer, &runs, ll.name())?;
    let mut table = Table::new(&[
        "start",
        "greedy runs reaching the goal",
        "mean time (s)",
        "oracle (s)",
        "path of the first run",
    ]);
    for &s in trainer.starts() {
        let (reached, n, mean, o) = judge_start(&world, &oracle, &runs, s);
        table.row(vec![
            world.label(s).to_string(),
            format!("{reached} of {n}"),
            format!("{mean:.1}"),
            o.map_or("-".into(), |o| format!("{o:.1}")),
            runs.iter()
                .find(|(r, _)| r.start == world.label(s))
                .map_or(String::new(), |(r, _)| r.path.join(" ")),
        ]);
    }
    let mut seeds_table = Table::new(&[
        "seed",
        "starts whose every greedy run reaches the goal",
        "of them within 5 % of the oracle",
    ]);
    for (s, (all, near)) in seeds.iter().zip(&scores) {
        seeds_table.row(vec![s.to_string(), all.to_string(), near.to_string()]);
    }
    let nears: Vec<f64> = scores.iter().map(|&(_, n)| n as f64).collect();
    let (mean_near, worst_near) = super::mean_worst(&nears, true);
    let unvisited = trainer.visits().iter().filter(|&&v| v == 0).count();
    let capped = trainer.episodes().iter().filter(|e| e.capped).count();
    let starts = trainer.starts().len();
    let (reached_all, near) = scores[0];
    let mut it = Item::new(
        &format!("fig-4.3-4.6-{name}"),
        SECTION,
        &format!("Figs. 4.3–4.6, {}", maze_title(name)),
        "Most visited states / Steps per episode / Reward sum per episode / Superposition of the robot's trajectories to four different starting positions.",
    );
    it.thesis = thesis.into();
    it.ours = format!(
        "After {episodes} episodes (seed {}) every greedy run reaches the goal from {reached_all} of {starts} starts, {near} of them within 5 % of the oracle; over seeds {}–{}: {mean_near:.1} of {starts} within 5 % on average, {worst_near:.0} at worst; {unvisited} of {} states never visited, {capped} episodes capped (seed {}).",
        ctx.seed,
        seeds[0],
        seeds[seeds.len() - 1],
        world.len(),
        ctx.seed
    );
    it.differs = "The oracle (Dijkstra over driven corridor times) is ours; the thesis judges the paths by eye, from one training.".into();
    it.command = format!(
        "`{}` (one seed: `hrlnav train --maze mazes/{name}.json --episodes {episodes} --seed S --svg DIR`)",
        ctx.command(&format!("ch4-{name}"))
    );
    for f in ["visits", "steps", "rewards", "greedy"] {
        it.figures.push(format!("{name}/{f}.svg"));
    }
    it.tables.push(table);
    it.tables.push(seeds_table);
    ll.record_trail(false);
    Ok((it, trainer, ll))
}

fn maze_title(name: &str) -> &'static str {
    match name {
        "maze1" => "maze 1",
        "maze2" => "maze 2",
        _ => "maze",
    }
}

/// Figs. 4.3–4.6 on maze 1 (§4.2.1: 300 episodes).
pub fn maze1(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let (it, ..) = single_goal(
        ctx,
        "maze1",
        ctx.budget.maze1_episodes,
        "300 episodes reach optimal paths from all four starts; every state visited, the goal most.",
    )?;
    Ok(vec![it])
}

/// Figs. 4.3–4.6 on maze 2 (§4.2.1: 500 episodes), then §4.4's block on it (Fig. 4.9).
pub fn maze2(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let (it, mut trainer, mut ll) = single_goal(
        ctx,
        "maze2",
        ctx.budget.maze2_episodes,
        "500 episodes to perform the best path; the start facing away from the goal turns back in a dead end.",
    )?;
    // §4.4, Fig. 4.8: the top-right corner of maze 2 blocked.
    let block = vec![maze::Cell::new(13, 1)];
    let world = trainer.world().clone();
    let starts = trainer.starts().to_vec();
    let start = starts
        .iter()
        .copied()
        .find(|&s| {
            hierarchy::dynamic::route_crosses(&world, &trainer.greedy(&mut ll, s).states, &block)
        })
        .unwrap_or(starts[0]);
    let rep = run_dynamic(
        &mut trainer,
        &mut ll,
        start,
        &block,
        &DynamicConfig::default(),
    )
    .map_err(|e| e.to_string())?;
    let runs = [
        ("before", &rep.before, None),
        ("blocked, adapted", &rep.blocked.greedy, None),
        ("reopened", &rep.reopened.greedy, None),
    ];
    hl_svg::dynamic_figure(
        &ctx.out.join("fig-4.9.svg"),
        &world,
        &runs,
        ll.name(),
        &block,
    )?;
    let mut d = Item::new(
        "fig-4.9",
        SECTION,
        "Fig. 4.9 (block of Fig. 4.8), §4.4",
        "Robot normal trajectories (top) and adaptation to blocked path (bottom).",
    );
    d.thesis = "With the top corner blocked the robot keeps its trajectories and adapts the action only in the state that led to the block, reaching the goal by another path.".into();
    d.ours = format!(
        "From {}: before {:.0} s; block on the route {}, detected {}, reached {} after {} decisions to adapt, greedy after {}: {:.0} s; reopened: shorter route rediscovered {} ({:.0} s).",
        world.label(start),
        rep.before.time_s,
        rep.block_on_route,
        rep.blocked.detected,
        rep.blocked.reached,
        rep.blocked.decisions_to_adapt,
        rep.blocked
            .episodes_to_adapt
            .map_or("no adaptation".into(), |e| format!("{e} episodes")),
        rep.blocked.greedy.time_s,
        rep.reopened.rediscovered,
        rep.reopened.greedy.time_s
    );
    d.differs = "The thesis does not reopen the block; ours also shows the route after reopening, and draws the routes as corridor centre lines of the states passed.".into();
    d.command = format!(
        "`{}` (the same run: `hrlnav dynamic --maze mazes/maze2.json --block 13,1 --episodes {} --svg FILE`)",
        ctx.command("ch4-maze2"),
        ctx.budget.maze2_episodes
    );
    d.figures.push("fig-4.9.svg".into());
    Ok(vec![it, d])
}

/// One multi-goal training (Alg. 6) and tour of the route; returns the report row and
/// writes the figure.
fn one_tour(
    ctx: &Ctx,
    maze: &Maze,
    invert: bool,
    file: &str,
) -> Result<hierarchy::TourReport, String> {
    let world = World::new(maze);
    let gym = maze.goal_index("gym").ok_or("city.json has no gym")?;
    let route: Vec<maze::GoalId> = ["home", "library", "gym", "restaurant", "home"]
        .iter()
        .map(|n| {
            maze.goal_index(n)
                .ok_or_else(|| format!("city.json has no {n}"))
        })
        .collect::<Result<_, _>>()?;
    let starts = session::tour_starts(&world, gym);
    let cfg = TrainerConfig {
        invert,
        ..TrainerConfig::default()
    };
    let mut trainer =
        Trainer::new(world.clone(), gym, starts, cfg, ctx.seed).map_err(|e| e.to_string())?;
    let mut ll = low_level(ctx, maze, ctx.seed)?;
    train(&mut trainer, &mut ll, ctx.budget.tour_episodes)?;
    let mut oll = low_level(ctx, maze, session::oracle_seed(ctx.seed))?;
    let mut oracle = Oracle::judge(&world, &mut oll);
    if !invert {
        oracle.drop_inverts(&world);
    }
    let mut tll = low_level(ctx, maze, session::tour_seed(ctx.seed))?;
    let tcfg = TourConfig {
        planner: Planner::Memorised,
        invert,
        ..TourConfig::default()
    };
    let mut tour = Tour::new(&trainer, route, tcfg, Some(oracle)).map_err(|e| e.to_string())?;
    let mut trails = Vec::new();
    tll.record_trail(true);
    loop {
        match tour.step(&mut tll).map_err(|e| e.to_string())? {
            TourEvent::Moved | TourEvent::Blocked { .. } => {}
            TourEvent::LegDone(_) => trails.push(hl_svg::positions(&tll.take_trail())),
            TourEvent::Finished => break,
        }
    }
    let report = tour.report();
    hl_svg::tour_figure(
        &ctx.out.join(file),
        &world,
        &report,
        &trails,
        tll.name(),
        if invert {
            "memorised, with invert"
        } else {
            "memorised, without invert"
        },
        &[],
    )?;
    Ok(report)
}

/// Fig. 4.7: the multi-goal tour without and with the invert action.
pub fn tour(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let maze = ctx.maze("city")?;
    let (a, b) = rayon::join(
        || one_tour(ctx, &maze, false, "fig-4.7a.svg"),
        || one_tour(ctx, &maze, true, "fig-4.7b.svg"),
    );
    let (a, b) = (a?, b?);
    let mut table = Table::new(&[
        "leg",
        "without invert (s)",
        "oracle without (s)",
        "with invert (s)",
        "oracle with (s)",
    ]);
    for (x, y) in a.legs.iter().zip(&b.legs) {
        let t = |l: &hierarchy::LegResult| {
            if l.reached {
                format!("{:.0}", l.time_s)
            } else {
                format!("not reached ({:.0})", l.time_s)
            }
        };
        let o =
            |l: &hierarchy::LegResult| l.oracle_time_s.map_or("-".into(), |o| format!("{o:.0}"));
        table.row(vec![
            format!("{} → {}", x.from, x.to),
            t(x),
            o(x),
            t(y),
            o(y),
        ]);
    }
    let total = |r: &hierarchy::TourReport| {
        format!(
            "{:.0} s (oracle {})",
            r.total_time_s,
            r.oracle_total_s.map_or("-".into(), |o| format!("{o:.0} s"))
        )
    };
    let mut it = Item::new(
        "fig-4.7",
        SECTION,
        "Fig. 4.7, §4.3",
        "Multi-goal trajectories w/o action to invert direction (top) and with (bottom).",
    );
    it.thesis = "Without inverting, some legs (restaurant → home, library → gym) take longer ways; with the invert action (Alg. 8) both turn back and get shorter.".into();
    it.ours = format!(
        "Tour home, library, gym, restaurant, home after {} episodes: {} without invert (all reached {}), {} with (all reached {}).",
        ctx.budget.tour_episodes,
        total(&a),
        a.all_reached,
        total(&b),
        b.all_reached
    );
    it.differs = "The thesis gives no times; ours are simulated seconds beside the oracle's, each variant trained anew with its own action set. Without the invert action a reversed path (Alg. 7) starts by driving forward, away from the path; §4.3 does not say what the robot does once off its path, and ours replans the rest of such a leg on its experience graph (beyond the thesis; `hrlnav tour --off-path-stop` ends the leg instead), which is how its legs take the longer ways Fig. 4.7a shows.".into();
    it.command = format!(
        "`{}` (the same runs: `hrlnav tour --maze mazes/city.json --route home,library,gym,restaurant,home --episodes {} [--no-invert] --svg FILE`)",
        ctx.command("ch4-tour"),
        ctx.budget.tour_episodes
    );
    it.figures.push("fig-4.7a.svg".into());
    it.figures.push("fig-4.7b.svg".into());
    it.tables.push(table);
    Ok(vec![it])
}

/// A seed and its `(starts all reached, starts within 5 % of the oracle)`.
type SeedScore = (u64, (usize, usize));

/// Per seed, `(starts whose every greedy run reaches the goal, of them within 5 % of the
/// oracle)` after `episodes` episodes on `name` with `preset`.
fn preset_scores(
    ctx: &Ctx,
    name: &str,
    episodes: usize,
    preset: Preset,
) -> Result<Vec<SeedScore>, String> {
    let maze = ctx.maze(name)?;
    let world = World::new(&maze);
    let seeds: Vec<u64> = (0..ctx.budget.hl_seeds.max(1))
        .map(|k| ctx.seed + k)
        .collect();
    let mut oll = low_level(ctx, &maze, session::oracle_seed(ctx.seed))?;
    let mut oracle = Oracle::judge(&world, &mut oll);
    if !preset.config(Task::SingleGoal).invert {
        // As `hrlnav train --preset thesis`: judged by the actions the robot has.
        oracle.drop_inverts(&world);
    }
    seeds
        .par_iter()
        .map(|&seed| {
            let (trainer, mut ll) = trained_towards_first_goal(
                ctx,
                &maze,
                &world,
                seed,
                preset.config(Task::SingleGoal),
                Some(preset.path_config()),
                episodes,
            )?;
            let runs = greedy_runs(&trainer, &mut ll, ctx.budget.greedy_runs);
            Ok((seed, score(&world, &oracle, &trainer, &runs)))
        })
        .collect()
}

/// The thesis preset (chapter 4 as written, `hierarchy::Preset::Thesis`) beside the
/// defaults on maze 1 and maze 2, several seeds each.
pub fn presets(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let b = ctx.budget;
    let mut table = Table::new(&[
        "maze, preset",
        "episodes",
        "seed: starts all reached / within 5 % of the oracle",
        "within 5 %: mean / worst",
    ]);
    let mut summary = Vec::new();
    for (name, episodes) in [("maze1", b.maze1_episodes), ("maze2", b.maze2_episodes)] {
        for preset in [Preset::Ours, Preset::Thesis] {
            let scores = preset_scores(ctx, name, episodes, preset)?;
            let starts = World::new(&ctx.maze(name)?).start_states().len();
            let nears: Vec<f64> = scores.iter().map(|(_, (_, n))| *n as f64).collect();
            let (mean, worst) = super::mean_worst(&nears, true);
            table.row(vec![
                format!("{}, {}", maze_title(name), preset.name()),
                episodes.to_string(),
                scores
                    .iter()
                    .map(|(s, (a, n))| format!("{s}: {a} / {n}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("{mean:.1} / {worst:.0} of {starts}"),
            ]);
            summary.push(format!(
                "{} {}: {mean:.1} of {starts} starts within 5 % (worst seed {worst:.0})",
                maze_title(name),
                preset.name()
            ));
        }
    }
    let mut it = Item::new(
        "table-4-presets",
        SECTION,
        "§4.2 settings: thesis preset beside ours",
        "Optimal paths are achieved after 300 episodes in maze 1 and 500 in maze 2.",
    );
    it.thesis = "Q starts at 0, Eq. 4.1 pays +100 at the goal, no invert action, Alg. 6 keeps the shorter state list: 300 episodes (maze 1) and 500 (maze 2) reach the best paths.".into();
    it.ours = summary.join("; ") + ".";
    it.differs = "Ours (`--preset ours`) differs in four named settings (Q starts at the goal reward, the last decision's time is charged, invert is available, the faster loop-free path is kept; `hierarchy::preset`); both are judged against the oracle over several seeds, where the thesis judges one training by eye.".into();
    it.command = format!(
        "`{}` (one run: `hrlnav train --maze mazes/maze1.json --episodes {} --preset thesis --seed S`; all seeds and the tour: `scripts/presets.sh`)",
        ctx.command("ch4-presets"),
        b.maze1_episodes
    );
    it.tables.push(table);
    Ok(vec![it])
}

/// Parses `hrlnav growth`'s arguments (its own defaults for everything not given).
#[derive(clap::Parser)]
struct GrowthCli {
    #[command(flatten)]
    args: crate::compare_flat::GrowthArgs,
}

/// Parses `hrlnav compare-flat`'s learner and stopping options.
#[derive(clap::Parser)]
struct CompareCli {
    #[command(flatten)]
    common: crate::train::Common,
    #[command(flatten)]
    budget: crate::compare_flat::Budget,
}

/// Flat against hierarchical (beyond the thesis, §5.2): `compare-flat` on maze 1 and
/// maze 2, and `growth` over mazes of growing size with its log-log plot, both learners
/// on the budget's low level.
pub fn flat(ctx: &Ctx) -> Result<Vec<Item>, String> {
    use clap::Parser as _;
    let b = ctx.budget;
    let skills = ctx.root.join("web/tables");
    let skills = skills.to_string_lossy();
    let seed = ctx.seed.to_string();
    let cli = CompareCli::try_parse_from([
        "compare-flat",
        "--low-level",
        b.compare_low_level,
        "--skills",
        &skills,
        "--seed",
        &seed,
    ])
    .map_err(|e| e.to_string())?;
    let mut table = Table::new(&[
        "maze",
        "learner",
        "episodes",
        "decisions",
        "simulated h",
        "worst ratio",
    ]);
    let mut ours = Vec::new();
    for name in ["maze1", "maze2"] {
        let maze = ctx.maze(name)?;
        let v = crate::compare_flat::compare(&cli.common, &maze, maze::GoalId(0), &cli.budget)?;
        for learner in ["hierarchical", "flat"] {
            let x = &v[learner];
            let capped = if x["reached_target"] == serde_json::Value::Bool(true) {
                ""
            } else {
                " (cap)"
            };
            table.row(vec![
                maze_title(name).to_string(),
                format!(
                    "{learner} ({})",
                    x["low_level"].as_str().unwrap_or_default()
                ),
                format!("{}{capped}", x["episodes"]),
                x["decisions"].to_string(),
                format!("{:.2}", x["sim_hours"].as_f64().unwrap_or(0.0)),
                x["worst_ratio"]
                    .as_f64()
                    .map_or("-".into(), |r| format!("{r:.3}")),
            ]);
        }
        ours.push(format!(
            "{}: hierarchical {} episodes / {} decisions, flat {} / {}",
            maze_title(name),
            v["hierarchical"]["episodes"],
            v["hierarchical"]["decisions"],
            v["flat"]["episodes"],
            v["flat"]["decisions"]
        ));
    }
    let svg = ctx.out.join("growth.svg");
    let svg_s = svg.to_string_lossy();
    let g = GrowthCli::try_parse_from([
        "growth",
        "--low-level",
        b.compare_low_level,
        "--nodes",
        b.growth_nodes,
        "--seeds",
        b.growth_seeds,
        "--seed",
        &seed,
        "--svg",
        &svg_s,
    ])
    .map_err(|e| e.to_string())?;
    let report = crate::compare_flat::growth(g.args)?;
    let rows = report.json["rows"].as_array().cloned().unwrap_or_default();
    let mut growth = Table::new(&[
        "maze (growth)",
        "junctions",
        "seed",
        "hierarchical decisions",
        "flat decisions",
        "flat / hierarchical",
    ]);
    for r in &rows {
        let d = |k: &str| r[k]["decisions"].as_f64().unwrap_or(0.0);
        growth.row(vec![
            r["maze"].as_str().unwrap_or_default().to_string(),
            r["junctions"].to_string(),
            r["seed"].to_string(),
            format!("{:.0}", d("hierarchical")),
            format!("{:.0}", d("flat")),
            format!("{:.1}", d("flat") / d("hierarchical").max(1.0)),
        ]);
    }
    let mut it = Item::new(
        "table-flat",
        SECTION,
        "§5.2 (beyond the thesis): flat against hierarchical, growth plot",
        "The hierarchical learner against a flat one on the same task.",
    );
    it.thesis = "The thesis names comparing the approach to others as future work (§5.2) and gives no number.".into();
    it.ours = format!(
        "Decisions until every start is within 5 % of its optimum — {}; over {} growth runs the flat learner needs more decisions than the hierarchical one in {}.",
        ours.join("; "),
        rows.len(),
        rows.iter()
            .filter(|r| {
                r["flat"]["decisions"].as_f64().unwrap_or(0.0)
                    > r["hierarchical"]["decisions"].as_f64().unwrap_or(0.0)
            })
            .count()
    );
    it.differs = format!(
        "Not in the thesis. Both learners drive the same low level, `{}` (on `sim` the flat learner's every cell runs the learned skills on the simulated E-puck, `hierarchy::flat_sim`). {}",
        b.compare_low_level,
        report.text.lines().last().unwrap_or_default()
    );
    it.command = format!(
        "`{}` (the same runs: `hrlnav compare-flat --maze mazes/maze1.json --low-level {}` and `hrlnav growth --low-level {} --nodes {} --seeds {} --svg FILE`)",
        ctx.command("ch4-flat"),
        b.compare_low_level,
        b.compare_low_level,
        b.growth_nodes,
        b.growth_seeds
    );
    it.tables.push(table);
    it.tables.push(growth);
    it.figures.push("growth.svg".into());
    Ok(vec![it])
}
