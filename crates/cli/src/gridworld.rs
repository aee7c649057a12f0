//! `hrlnav gridworld`: the §2.1.3 GridWorld experiment — one Q-learning run on a maze,
//! or the 27-configuration hyper-parameter sweep (Fig. 2.3–2.5) in parallel.

use crate::output::{CmdResult, Report};
use crate::svg::{self, ArrowGrid, HeatMap, LineChart, Series, Svg};
use gridworld::report::{DifficultyReport, RunReport, SingleReport, SweepReport, mean_last};
use gridworld::{
    Config, ConfigError, Evaluation, Experiment, GoalUpdate, Grid, builtin, difficulty, evaluate,
};
use rayon::prelude::*;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `hrlnav gridworld`.
#[derive(clap::Args)]
pub struct Args {
    /// A built-in maze of Fig. 2.2: A, B, C or D (the default is A).
    #[arg(long, conflicts_with = "grid")]
    maze: Option<String>,
    /// A grid file: JSON {"name", "rows"} with `#` obstacle, `.` free, one `G` goal.
    #[arg(long)]
    grid: Option<PathBuf>,
    /// Number of episodes (Algorithm 3: 500); at most 1 000 000.
    #[arg(long)]
    episodes: Option<usize>,
    /// Learning rate α (§2.1.3: 0.3).
    #[arg(long)]
    alpha: Option<f32>,
    /// Discount factor γ (§2.1.3: 0.99).
    #[arg(long)]
    gamma: Option<f32>,
    /// Exploration probability ε (§2.1.3: 0.1).
    #[arg(long)]
    epsilon: Option<f32>,
    /// Steps after which an episode that has not reached the goal ends (10 000); at most
    /// 1 000 000.
    #[arg(long)]
    max_steps: Option<usize>,
    /// Initial Q value of every entry (Algorithm 3: 0).
    #[arg(long)]
    initial_q: Option<f32>,
    /// How the goal is backed up: `row` (Algorithm 3 as written: the goal's row of the
    /// Q table is written with the reward on arrival, the move into the goal bootstraps
    /// from it) or `terminal` (the goal ends the backup, target r alone).
    #[arg(long, default_value = "row")]
    goal_update: String,
    /// Seed of the run.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the figures (curves, visit heat map, policy arrows) into this directory.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Run the 27 configurations α ∈ {0.1, 0.2, 0.3} × γ ∈ {0.8, 0.9, 0.99} ×
    /// ε ∈ {0.1, 0.2, 0.3} in parallel instead of one run.
    #[arg(long)]
    sweep: bool,
}

/// One finished run with its figures.
struct Run {
    experiment: Experiment,
    eval: Evaluation,
    elapsed_ms: f64,
}

fn run_one(grid: &Grid, config: Config) -> Run {
    let start = Instant::now();
    let mut experiment = Experiment::new(grid.clone(), config);
    experiment.run();
    let elapsed_ms = start.elapsed().as_secs_f64() * 1e3;
    let eval = evaluate(grid, experiment.table());
    Run {
        experiment,
        eval,
        elapsed_ms,
    }
}

fn load_grid(args: &Args) -> Result<Grid, String> {
    match (&args.grid, &args.maze) {
        (Some(path), _) => Grid::load(path).map_err(|e| e.to_string()),
        (None, name) => {
            let name = name.as_deref().unwrap_or("A");
            builtin(name)
                .ok_or_else(|| format!("unknown maze {name:?}: use A, B, C or D, or --grid FILE"))
        }
    }
}

fn config(args: &Args) -> Result<Config, String> {
    let d = Config::default();
    let c = Config {
        alpha: args.alpha.unwrap_or(d.alpha),
        gamma: args.gamma.unwrap_or(d.gamma),
        epsilon: args.epsilon.unwrap_or(d.epsilon),
        episodes: args.episodes.unwrap_or(d.episodes),
        max_steps_per_episode: args.max_steps.unwrap_or(d.max_steps_per_episode),
        initial_q: args.initial_q.unwrap_or(d.initial_q),
        goal_update: GoalUpdate::parse(&args.goal_update)
            .ok_or_else(|| format!("--goal-update {:?}: use row or terminal", args.goal_update))?,
        seed: args.seed,
        ..d
    };
    c.check().map_err(|e| match e {
        // The CLI names its flags: --alpha, --max-steps, --initial-q.
        ConfigError::OutOfRange { name, .. }
        | ConfigError::Zero { name }
        | ConfigError::TooMany { name, .. } => {
            let flag = if name == "max_steps_per_episode" {
                "max-steps".to_owned()
            } else {
                name.replace('_', "-")
            };
            format!("--{flag}: {e}")
        }
    })?;
    Ok(c)
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    let grid = load_grid(&args)?;
    let config = config(&args)?;
    crate::output::check_outputs(&[], &[args.svg.as_deref()])?;
    if args.sweep {
        sweep(&grid, config, args.svg.as_deref())
    } else {
        single(&grid, config, args.svg.as_deref())
    }
}

fn policy_rows(grid: &Grid, policy: &[char]) -> Vec<String> {
    policy
        .chunks(grid.cols())
        .map(|r| r.iter().collect())
        .collect()
}

fn label(c: &Config) -> String {
    format!("α {} γ {} ε {}", c.alpha, c.gamma, c.epsilon)
}

fn curves(run: &Run, what: &str) -> LineChart {
    let e = &run.experiment;
    let (values, y): (Vec<f64>, &str) = if what == "steps" {
        (
            e.steps_per_episode().iter().map(|&v| v as f64).collect(),
            "steps",
        )
    } else {
        (
            e.reward_per_episode().iter().map(|&v| v as f64).collect(),
            "reward sum",
        )
    };
    let title = format!(
        "{} per episode — {}",
        if what == "steps" {
            "Steps"
        } else {
            "Reward sum"
        },
        label(e.config())
    );
    svg::episode_curve(&title, y, &values)
}

fn heat_map(grid: &Grid, run: &Run, title: &str) -> HeatMap {
    let mut map = svg::gridworld_visits(grid, run.experiment.visits(), title);
    map.show_values = true;
    map
}

fn arrows(grid: &Grid, run: &Run, title: &str) -> ArrowGrid {
    svg::gridworld_policy(grid, &run.experiment.policy(), &run.eval, title)
}

fn write_svg(
    dir: &Path,
    name: &str,
    text: String,
    written: &mut Vec<String>,
) -> Result<(), String> {
    let path = dir.join(name);
    crate::output::write_file(&path, text.as_bytes())?;
    written.push(path.display().to_string());
    Ok(())
}

fn single(grid: &Grid, config: Config, svg_dir: Option<&Path>) -> CmdResult {
    let run = run_one(grid, config);
    let dif = difficulty(grid);
    let mut written = Vec::new();
    if let Some(dir) = svg_dir {
        let tag = format!("gridworld_{}", grid.name());
        let steps = curves(&run, "steps");
        let reward = curves(&run, "reward");
        write_svg(
            dir,
            &format!("{tag}_curves.svg"),
            Svg::grid(None, &[&steps, &reward], 1, 720.0, 320.0),
            &mut written,
        )?;
        write_svg(
            dir,
            &format!("{tag}_visits.svg"),
            Svg::single(
                &heat_map(grid, &run, &format!("Visits — {}", label(&config))),
                520.0,
                540.0,
            ),
            &mut written,
        )?;
        write_svg(
            dir,
            &format!("{tag}_policy.svg"),
            Svg::single(
                &arrows(
                    grid,
                    &run,
                    &format!("Greedy policy — {} (tinted: not shortest)", label(&config)),
                ),
                520.0,
                540.0,
            ),
            &mut written,
        )?;
    }
    let e = &run.experiment;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "maze {} ({} free cells), {}, {} episodes, seed {}",
        grid.name(),
        run.eval.cells,
        label(e.config()),
        e.config().episodes,
        e.config().seed
    );
    let _ = writeln!(
        text,
        "  difficulty: mean distance to the goal {:.2}, longest {}, {} dead ends, {} loops",
        dif.mean_distance, dif.longest_path, dif.dead_ends, dif.loops
    );
    let _ = writeln!(
        text,
        "  {} steps in {:.2} ms; {} capped episodes; mean steps of the last 50 episodes {:.1}",
        e.total_steps(),
        run.elapsed_ms,
        e.capped_episodes(),
        mean_last(e.steps_per_episode(), 50)
    );
    let _ = writeln!(
        text,
        "  reached_all {} ({} of {}), optimal_ratio {:.3}, mean_excess_steps {:.3}",
        run.eval.reached_all,
        run.eval.reached,
        run.eval.cells,
        run.eval.optimal_ratio,
        run.eval.mean_excess_steps
    );
    for row in policy_rows(grid, &e.policy()) {
        let _ = writeln!(text, "    {row}");
    }
    for path in &written {
        let _ = writeln!(text, "  wrote {path}");
    }
    let report = SingleReport {
        ok: true,
        maze: grid.name().to_string(),
        difficulty: DifficultyReport::from(&dif),
        run: run_report(grid, &run),
        svg: written,
    };
    Report::new(&report, text)
}

fn run_report(grid: &Grid, run: &Run) -> RunReport {
    RunReport::new(grid, &run.experiment, &run.eval, run.elapsed_ms)
}

/// The hyper-parameter values of §2.1.3.
const ALPHAS: [f32; 3] = [0.1, 0.2, 0.3];
const GAMMAS: [f32; 3] = [0.8, 0.9, 0.99];
const EPSILONS: [f32; 3] = [0.1, 0.2, 0.3];

fn sweep(grid: &Grid, base: Config, svg_dir: Option<&Path>) -> CmdResult {
    let configs: Vec<Config> = ALPHAS
        .iter()
        .flat_map(|&alpha| {
            GAMMAS.iter().flat_map(move |&gamma| {
                EPSILONS.iter().map(move |&epsilon| Config {
                    alpha,
                    gamma,
                    epsilon,
                    ..base
                })
            })
        })
        .collect();
    let start = Instant::now();
    let runs: Vec<Run> = configs.par_iter().map(|&c| run_one(grid, c)).collect();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let cpu_ms: f64 = runs.iter().map(|r| r.elapsed_ms).sum();
    let mut written = Vec::new();
    if let Some(dir) = svg_dir {
        let name = grid.name();
        for (what, title) in [
            ("steps", "Steps per episode (mean of 20)"),
            ("reward", "Reward sum per episode (mean of 20)"),
        ] {
            // One panel per (α, γ), one line per ε.
            let mut panels = Vec::new();
            for &alpha in &ALPHAS {
                for &gamma in &GAMMAS {
                    let mut chart = LineChart::new(
                        &format!("α {alpha} γ {gamma}"),
                        "episode",
                        if what == "steps" {
                            "steps"
                        } else {
                            "reward sum"
                        },
                    );
                    for run in runs.iter().filter(|r| {
                        r.experiment.config().alpha == alpha && r.experiment.config().gamma == gamma
                    }) {
                        let e = &run.experiment;
                        let values: Vec<f64> = if what == "steps" {
                            e.steps_per_episode().iter().map(|&v| v as f64).collect()
                        } else {
                            e.reward_per_episode().iter().map(|&v| v as f64).collect()
                        };
                        chart.add(Series::new(
                            format!("ε {}", e.config().epsilon),
                            svg::moving_average(&values, 20),
                        ));
                    }
                    panels.push(chart);
                }
            }
            let refs: Vec<&dyn svg::Panel> = panels.iter().map(|p| p as &dyn svg::Panel).collect();
            write_svg(
                dir,
                &format!("gridworld_{name}_sweep_{what}.svg"),
                Svg::grid(
                    Some(&format!("Maze {name}: {title}")),
                    &refs,
                    3,
                    420.0,
                    280.0,
                ),
                &mut written,
            )?;
        }
        let maps: Vec<HeatMap> = runs
            .iter()
            .map(|r| heat_map(grid, r, &label(r.experiment.config())))
            .collect();
        let refs: Vec<&dyn svg::Panel> = maps.iter().map(|p| p as &dyn svg::Panel).collect();
        write_svg(
            dir,
            &format!("gridworld_{name}_sweep_visits.svg"),
            Svg::grid(
                Some(&format!("Maze {name}: visits per cell")),
                &refs,
                9,
                300.0,
                320.0,
            ),
            &mut written,
        )?;
        let grids: Vec<ArrowGrid> = runs
            .iter()
            .map(|r| arrows(grid, r, &label(r.experiment.config())))
            .collect();
        let refs: Vec<&dyn svg::Panel> = grids.iter().map(|p| p as &dyn svg::Panel).collect();
        write_svg(
            dir,
            &format!("gridworld_{name}_sweep_policy.svg"),
            Svg::grid(
                Some(&format!(
                    "Maze {name}: greedy policies (tinted: not shortest)"
                )),
                &refs,
                9,
                300.0,
                320.0,
            ),
            &mut written,
        )?;
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "maze {}: 27 configurations × {} episodes, seed {}, wall clock {:.1} ms (sum of runs {:.1} ms, {} threads)",
        grid.name(),
        base.episodes,
        base.seed,
        wall_ms,
        cpu_ms,
        rayon::current_num_threads()
    );
    let _ = writeln!(
        text,
        "    α     γ     ε  total steps  last-50 mean  reached_all  optimal_ratio  excess  capped     ms"
    );
    for r in &runs {
        let c = r.experiment.config();
        let _ = writeln!(
            text,
            "  {:>4} {:>5} {:>5} {:>12} {:>13.1} {:>12} {:>14.3} {:>7.3} {:>7} {:>6.2}",
            c.alpha,
            c.gamma,
            c.epsilon,
            r.experiment.total_steps(),
            mean_last(r.experiment.steps_per_episode(), 50),
            r.eval.reached_all,
            r.eval.optimal_ratio,
            r.eval.mean_excess_steps,
            r.experiment.capped_episodes(),
            r.elapsed_ms
        );
    }
    for path in &written {
        let _ = writeln!(text, "  wrote {path}");
    }
    let report = SweepReport {
        ok: true,
        maze: grid.name().to_string(),
        difficulty: DifficultyReport::from(&difficulty(grid)),
        episodes: base.episodes,
        seed: base.seed,
        wall_clock_ms: wall_ms,
        sum_of_runs_ms: cpu_ms,
        threads: rayon::current_num_threads(),
        runs: runs.iter().map(|r| run_report(grid, r)).collect(),
        svg: written,
    };
    Report::new(&report, text)
}
