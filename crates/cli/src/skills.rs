//! `hrlnav skills …`: train the low-level tables (reward table, corridor R-learning,
//! Alg. 5, fine-tuning), evaluate them (§3.5: convergence, door fail rates), and compare
//! R-learning with Q-learning and SARSA (§5.2). All computing happens in the `skills`
//! crate (training: `skills::pipeline`); this module parses, runs evaluation batches in
//! parallel with rayon, prints and draws the learning curve.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use maze::{Exit, Maze};
use rayon::prelude::*;
use serde_json::{Value, json};
use skills::Skills;
use skills::corridor::{CorridorConfig, CorridorRun, Learner, RewardSource};
use skills::eval::{
    ConvergeConfig, ConvergeReport, DoorStats, DoorsConfig, LegStats, LegsConfig, TurnStats,
    converge, dead_end_cells, dead_ends, doors, leg_specs, legs,
};
use skills::pipeline::{
    ForwardTuning, PipelineConfig, PipelineMazes, Stage, Trained, train_pipeline,
};

use crate::output::{CmdResult, Report};
use crate::svg::{LineChart, Rect, Series, Svg};

/// Arguments of `hrlnav skills`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(clap::Subcommand)]
enum Cmd {
    /// Train the forward, left, right and turnaround tables and write them with a JSON report.
    Train(TrainArgs),
    /// Evaluate tables: convergence (Fig. 3.11) and door fail rates (Table 3.4).
    Eval(EvalArgs),
    /// Train the corridor with R-learning, Q-learning and SARSA and evaluate each.
    Compare(CompareArgs),
}

#[derive(clap::Args, Clone)]
struct TrainOpts {
    /// Corridor maze (Fig. 3.5).
    #[arg(long, default_value = "mazes/corridor.json")]
    corridor: PathBuf,
    /// Corridor training steps (64 ms each). At most 10⁹.
    #[arg(long, default_value_t = 10_000_000, value_parser = crate::limits::count_u64(1, crate::limits::STEPS))]
    steps: u64,
    /// α of Alg. 4 (learning rate of the table).
    #[arg(long, default_value_t = 0.2)]
    alpha: f32,
    /// β of Alg. 4 (learning rate of ρ; §3.3: 0.05).
    #[arg(long, default_value_t = 0.05)]
    beta: f32,
    /// ε of the ε-greedy selection.
    #[arg(long, default_value_t = 0.1)]
    epsilon: f32,
    /// Reward source: `state-table` (the thesis) or `pose` (Eq. 3.1 at the supervisor pose).
    #[arg(long, default_value = "pose")]
    reward: String,
    /// Independent corridor trainings (seeds S, S+1000, …, in parallel); the best on the
    /// validation convergence trials is kept. (Measured with 3 runs of 20 M steps: 48/48
    /// convergence, but the fine-tuned tables built on that corridor table failed 6.2 % of
    /// the forward door trials; the default keeps the run that gives the best whole.) 1 to 64.
    #[arg(long, default_value_t = 1, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    corridor_restarts: usize,
    /// Validation checkpoints during corridor training (0: keep the final table).
    #[arg(long, default_value_t = 20)]
    checkpoints: u32,
    /// Fine-tuning steps after Alg. 5 (0: the pure transform). At most 10⁹.
    #[arg(long, default_value_t = 2_000_000, value_parser = crate::limits::count_u64(0, crate::limits::STEPS))]
    finetune_steps: u64,
    /// Independent fine-tuning restarts (run in parallel); the best on validation wins. 1 to 64.
    #[arg(long, default_value_t = 4, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    finetune_restarts: usize,
    /// Fine-tune the forward table at Front-Right/Front-Left doors: `off`, `door-rows`
    /// (states no corridor pose produces) or `all` (every state met there).
    #[arg(long, default_value = "door-rows")]
    finetune_forward: String,
    /// Dead-end fine-tuning steps (phase 2, after the corner and door fine-tuning; 0: none). At most 10⁹.
    #[arg(long, default_value_t = 8_000_000, value_parser = crate::limits::count_u64(0, crate::limits::STEPS))]
    deadend_steps: u64,
    /// Independent dead-end fine-tuning restarts (in parallel); the best on validation wins. 1 to 64.
    #[arg(long, default_value_t = 4, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    deadend_restarts: usize,
    /// α of the dead-end fine-tuning.
    #[arg(long, default_value_t = 0.2)]
    deadend_alpha: f32,
    /// ε at the start of the dead-end fine-tuning (decaying to 0).
    #[arg(long, default_value_t = 0.3)]
    deadend_epsilon: f32,
    /// Dead-end turnaround trials per maze at each validation checkpoint of phase 2. 1 to 10 000.
    #[arg(long, default_value_t = 30, value_parser = crate::limits::count(1, crate::limits::LAPS))]
    deadend_validation_laps: usize,
    /// Mazes for the dead-end fine-tuning, comma-separated.
    #[arg(
        long,
        default_value = "mazes/corridor.json,mazes/tmaze.json,mazes/deadends.json"
    )]
    deadend_mazes: String,
    /// Independent whole trainings (seeds S, S+1000003, …, in parallel); the one that
    /// does best on fresh trials in the fine-tuning and dead-end mazes is kept (see
    /// README: 3 rescues seeds whose single run fails doors, but its score does not see
    /// turning back at a blocked corridor). 1 to 64.
    #[arg(long, default_value_t = 1, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    restarts: usize,
    /// Mazes for fine-tuning, comma-separated.
    #[arg(long, default_value = "mazes/maze1.json,mazes/tmaze.json")]
    finetune_mazes: String,
}

#[derive(clap::Args)]
struct TrainArgs {
    /// Output directory for forward.table, left.table, right.table, report.json, curve.svg.
    #[arg(long)]
    out: PathBuf,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Corridor learner: `sarsa` (default: the one `skills compare` measured reaching the
    /// issue's numbers — 48/48 convergence, no door failure on the low-level maze), `r`
    /// (R-learning, Alg. 4, the thesis) or `q` (Q-learning).
    #[arg(long, default_value = "sarsa")]
    learner: String,
    /// Discount of Q-learning and SARSA.
    #[arg(long, default_value_t = 0.99)]
    gamma: f32,
    /// Also write the raw corridor table (before Alg. 5 and fine-tuning) as corridor.table.
    #[arg(long)]
    save_corridor: bool,
    #[command(flatten)]
    opts: TrainOpts,
}

#[derive(clap::Args)]
struct EvalArgs {
    /// Directory holding forward.table, left.table, right.table.
    #[arg(long)]
    tables: PathBuf,
    /// Maze for the door trials.
    #[arg(long, default_value = "mazes/lowlevel.json")]
    maze: PathBuf,
    /// Corridor maze for the convergence trials.
    #[arg(long, default_value = "mazes/corridor.json")]
    corridor: PathBuf,
    /// Trials per door action (and at least this many legs and dead-end turnarounds), per maze. 1 to 10 000.
    #[arg(long, default_value_t = 100, value_parser = crate::limits::count(1, crate::limits::LAPS))]
    laps: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Instead of `--maze`, this many random valid mazes never tuned on (`maze::random`,
    /// lattice pitch 3, 30 cm corridors); the figures are summed over them. At most 1000.
    #[arg(long, default_value_t = 0, value_parser = crate::limits::count(0, crate::limits::MAZES))]
    random: usize,
    /// Size of the random mazes in lattice nodes, `W×H`.
    #[arg(long, default_value = "5x4")]
    random_size: String,
}

#[derive(clap::Args)]
struct CompareArgs {
    /// Seed (the same for every learner).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Maze for the door trials.
    #[arg(long, default_value = "mazes/lowlevel.json")]
    maze: PathBuf,
    /// Trials per door action. 1 to 10 000.
    #[arg(long, default_value_t = 100, value_parser = crate::limits::count(1, crate::limits::LAPS))]
    laps: usize,
    /// Discount of Q-learning and SARSA.
    #[arg(long, default_value_t = 0.99)]
    gamma: f32,
    #[command(flatten)]
    opts: TrainOpts,
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    match args.cmd {
        Cmd::Train(a) => train(a),
        Cmd::Eval(a) => eval(a),
        Cmd::Compare(a) => compare(a),
    }
}

fn load(path: &Path) -> Result<Maze, String> {
    Maze::load(path).map_err(|e| e.to_string())
}

fn reward_source(name: &str) -> Result<RewardSource, String> {
    match name {
        "state-table" | "table" => Ok(RewardSource::StateTable),
        "pose" => Ok(RewardSource::Pose),
        other => Err(format!("--reward {other}: expected state-table or pose")),
    }
}

impl TrainOpts {
    /// The pipeline configuration these options ask for.
    fn config(&self, learner: Learner) -> Result<PipelineConfig, String> {
        let d = PipelineConfig::default();
        Ok(PipelineConfig {
            corridor: CorridorConfig {
                steps: self.steps,
                alpha: self.alpha,
                beta: self.beta,
                epsilon: self.epsilon,
                learner,
                reward: reward_source(&self.reward)?,
                checkpoints: self.checkpoints,
                ..d.corridor
            },
            corridor_restarts: self.corridor_restarts,
            finetune_steps: self.finetune_steps,
            finetune_restarts: self.finetune_restarts,
            finetune_forward: ForwardTuning::parse(&self.finetune_forward).ok_or_else(|| {
                format!(
                    "--finetune-forward {}: expected off, door-rows or all",
                    self.finetune_forward
                )
            })?,
            deadend_steps: self.deadend_steps,
            deadend_restarts: self.deadend_restarts,
            deadend_alpha: self.deadend_alpha,
            deadend_epsilon: self.deadend_epsilon,
            deadend_validation_laps: self.deadend_validation_laps,
            restarts: self.restarts,
        })
    }
}

fn learner(name: &str, gamma: f32) -> Result<Learner, String> {
    match name {
        "r" | "r-learning" => Ok(Learner::R),
        "q" | "q-learning" => Ok(Learner::Q { gamma }),
        "sarsa" => Ok(Learner::Sarsa { gamma }),
        other => Err(format!("--learner {other}: expected r, q or sarsa")),
    }
}

/// Loads a comma-separated list of maze files.
fn load_list(paths: &str) -> Result<Vec<Maze>, String> {
    paths
        .split(',')
        .map(|p| load(Path::new(p.trim())))
        .collect()
}

/// Runs the training pipeline (`skills::pipeline`) with the options' mazes; the report
/// gains the maze paths and the wall-clock timings.
fn train_all(
    opts: &TrainOpts,
    learner: Learner,
    seed: u64,
    bar: Option<&ProgressBar>,
) -> Result<Trained, String> {
    let t0 = Instant::now();
    let cfg = opts.config(learner)?;
    let corridor = load(&opts.corridor)?;
    let finetune = if cfg.finetune_steps > 0 {
        load_list(&opts.finetune_mazes)?
    } else {
        Vec::new()
    };
    let dead_ends = if cfg.deadend_steps > 0 {
        load_list(&opts.deadend_mazes)?
    } else {
        Vec::new()
    };
    let corridor_s = OnceLock::new();
    let progress = |stage: Stage| match stage {
        Stage::Corridor(k) => {
            if let Some(b) = bar {
                b.set_position(k);
            }
        }
        Stage::Finetune => {
            let _ = corridor_s.set(t0.elapsed().as_secs_f32());
            if let Some(b) = bar {
                b.set_message("phase 1: corners and doors");
            }
        }
        Stage::DeadEnds => {
            if let Some(b) = bar {
                b.set_message("phase 2: dead ends");
            }
        }
    };
    let mazes = PipelineMazes {
        corridor: &corridor,
        finetune: &finetune,
        dead_ends: &dead_ends,
    };
    let mut t = train_pipeline(mazes, &cfg, seed, &progress).map_err(|e| e.to_string())?;
    if cfg.finetune_steps > 0 {
        t.report["finetune"]["mazes"] = json!(opts.finetune_mazes);
    }
    if cfg.deadend_steps > 0 {
        t.report["dead_end_finetune"]["mazes"] = json!(opts.deadend_mazes);
    }
    t.report["corridor_seconds"] = json!(corridor_s.get().copied().unwrap_or(0.0));
    t.report["train_seconds"] = json!(t0.elapsed().as_secs_f32());
    Ok(t)
}

fn curve_svg(run: &CorridorRun) -> String {
    let mut rho = LineChart::new("Average reward ρ (R-learning)", "steps (millions)", "ρ");
    rho.add(Series::new(
        "ρ",
        run.curve
            .iter()
            .map(|p| (p.step as f64 / 1e6, p.rho as f64))
            .collect(),
    ));
    rho.add(Series::new(
        "mean Eq. 3.1 reward",
        run.curve
            .iter()
            .map(|p| (p.step as f64 / 1e6, p.mean_reward as f64))
            .collect(),
    ));
    let mut off = LineChart::new("Mean |lateral offset|", "steps (millions)", "cm");
    off.add(Series::new(
        "|offset|",
        run.curve
            .iter()
            .map(|p| (p.step as f64 / 1e6, p.mean_abs_offset_m as f64 * 100.0))
            .collect(),
    ));
    let mut svg = Svg::new(720.0, 640.0);
    svg.panel(&rho, Rect::new(0.0, 0.0, 720.0, 320.0));
    svg.panel(&off, Rect::new(0.0, 320.0, 720.0, 320.0));
    svg.finish()
}

fn train(a: TrainArgs) -> CmdResult {
    crate::output::check_outputs(&[], &[Some(&a.out)])?;
    let bar = ProgressBar::new(a.opts.steps);
    bar.set_style(
        ProgressStyle::with_template(
            "corridor {bar:40} {pos}/{len} steps {per_sec} eta {eta}  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let learner = learner(&a.learner, a.gamma)?;
    let t = train_all(&a.opts, learner, a.seed, Some(&bar))?;
    bar.finish_and_clear();
    t.skills.save(&a.out).map_err(|e| e.to_string())?;
    if a.save_corridor {
        let p = a.out.join("corridor.table");
        t.run
            .table
            .write_file(&p, tabular::Format::Sparse)
            .map_err(|e| e.to_string())?;
    }
    let svg_path = a.out.join("curve.svg");
    crate::output::write_file(&svg_path, curve_svg(&t.run).as_bytes())?;
    let mut report = t.report;
    report["out"] = json!(a.out.display().to_string());
    let report_path = a.out.join("report.json");
    let pretty = serde_json::to_string_pretty(&report).unwrap_or_default();
    crate::output::write_file(&report_path, pretty.as_bytes())?;
    let text = format!(
        "trained in {:.1} s: reward table {} of {} states filled; ρ {:.2}; tables in {}\n",
        report["train_seconds"].as_f64().unwrap_or(0.0),
        t.rewards.filled_count(),
        skills::STATES,
        t.run.rho,
        a.out.display()
    );
    Ok(Report {
        json: report,
        text,
        status: 0,
    })
}

fn converge_json(r: &ConvergeReport) -> Value {
    json!({
        "trials": r.trials.len(),
        "converged": r.converged(),
        "max_travel_m": r.max_travel_m(),
        "max_path_m": r.max_path_m(),
        "mean_abs_offset_m": r.mean_abs_offset_m(),
        "collisions": r.collisions(),
        "failed": r.trials.iter().filter(|t| t.travel_m.is_none() || t.collisions > 0)
            .map(|t| json!({"offset_m": t.offset_m, "heading_deg": t.heading.to_degrees(), "collisions": t.collisions}))
            .collect::<Vec<_>>(),
    })
}

fn door_json(s: &DoorStats) -> Value {
    json!({
        "trials": s.trials, "fails": s.fails, "fail_rate": s.fail_rate(),
        "collisions": s.collisions, "wrong_way": s.wrong_way, "timeouts": s.timeouts,
        "mean_time_s": s.mean_time_s,
    })
}

fn legs_json(s: &LegStats) -> Value {
    json!({
        "trials": s.trials, "fails": s.fails, "fail_rate": s.fail_rate(),
        "collisions": s.collisions, "wrong_landmark": s.wrong_landmark, "timeouts": s.timeouts,
        "dead_end": {"trials": s.dead_end_trials, "fails": s.dead_end_fails},
        "mean_time_s": s.mean_time_s,
    })
}

/// Convergence, the three door actions and the whole legs, trials split over rayon's threads.
fn evaluate(
    skills: &Skills,
    corridor: &Maze,
    mazes: &[Maze],
    laps: usize,
    seed: u64,
) -> Result<Value, String> {
    let cfg = DoorsConfig {
        laps,
        ..DoorsConfig::default()
    };
    let chunk = laps.div_ceil(4).max(1);
    enum Job {
        Conv,
        Door(usize, Exit, std::ops::Range<usize>),
        Legs(usize, std::ops::Range<usize>),
        Turn(usize, std::ops::Range<usize>),
    }
    let split = |n: usize, c: usize| (0..n.div_ceil(c)).map(move |k| k * c..((k + 1) * c).min(n));
    let mut jobs = vec![Job::Conv];
    for (m, maze) in mazes.iter().enumerate() {
        for e in [Exit::Forward, Exit::Left, Exit::Right] {
            if !skills::eval::doors_offering(maze, e).is_empty() {
                jobs.extend(split(laps, chunk).map(|r| Job::Door(m, e, r)));
            }
        }
        let leg_trials = laps.max(leg_specs(maze).len());
        jobs.extend(split(leg_trials, leg_trials.div_ceil(8).max(1)).map(|r| Job::Legs(m, r)));
        if !dead_end_cells(maze).is_empty() {
            jobs.extend(split(laps, chunk).map(|r| Job::Turn(m, r)));
        }
    }
    enum Out {
        Conv(ConvergeReport),
        Door(Exit, DoorStats),
        Legs(LegStats),
        Turn(TurnStats),
    }
    let lcfg = LegsConfig::default();
    let results: Vec<Result<Out, String>> = jobs
        .into_par_iter()
        .map(|job| match job {
            Job::Conv => converge(&skills.forward, corridor, &ConvergeConfig::default(), seed)
                .map(Out::Conv)
                .map_err(|e| e.to_string()),
            Job::Door(m, e, range) => doors(skills, &mazes[m], e, &cfg, range, seed)
                .map(|s| Out::Door(e, s))
                .map_err(|e| e.to_string()),
            Job::Legs(m, range) => legs(skills, &mazes[m], &lcfg, range, seed)
                .map(Out::Legs)
                .map_err(|e| e.to_string()),
            Job::Turn(m, range) => dead_ends(skills, &mazes[m], &cfg, range, seed)
                .map(Out::Turn)
                .map_err(|e| e.to_string()),
        })
        .collect();
    let mut conv = None;
    let mut stats = [DoorStats::default(); 3];
    let mut leg_stats = LegStats::default();
    let mut turn_stats = TurnStats::default();
    for r in results {
        match r? {
            Out::Conv(c) => conv = Some(c),
            Out::Door(e, s) => stats[e as usize].merge(&s),
            Out::Legs(s) => leg_stats.merge(&s),
            Out::Turn(s) => turn_stats.merge(&s),
        }
    }
    let conv = conv.ok_or("no convergence result")?;
    let door_collisions: usize = stats.iter().map(|s| s.collisions).sum::<usize>()
        + leg_stats.collisions
        + turn_stats.collisions;
    let names: Vec<&str> = mazes.iter().map(|m| m.source()).collect();
    Ok(json!({
        "maze": if names.len() == 1 { json!(names[0]) } else { json!(names) },
        "laps": laps,
        "converge": converge_json(&conv),
        "doors": {
            "forward": door_json(&stats[Exit::Forward as usize]),
            "left": door_json(&stats[Exit::Left as usize]),
            "right": door_json(&stats[Exit::Right as usize]),
        },
        "legs": legs_json(&leg_stats),
        "dead_ends": {"trials": turn_stats.trials, "fails": turn_stats.fails, "fail_rate": turn_stats.fail_rate(),
                      "collisions": turn_stats.collisions, "mean_time_s": turn_stats.mean_time_s},
        "collisions": conv.collisions() + door_collisions as u64,
    }))
}

/// `n` random valid mazes (`maze::random`, lattice pitch 3) of `size` = `W×H` lattice
/// nodes, drawn from seeds that no training uses (`1 000 003 · seed + 7 919 · k`).
fn random_mazes(n: usize, seed: u64, size: &str) -> Result<Vec<Maze>, String> {
    let (w, h) = maze::random::parse_nodes(size).map_err(|e| format!("--random-size {e}"))?;
    (0..n as u64)
        .map(|k| {
            let s = seed.wrapping_mul(1_000_003).wrapping_add(7_919 * k);
            maze::random::generate_from(s, w, h, 3)
                .map(|(_, m)| m)
                .ok_or_else(|| format!("no random {w}×{h} maze from seed {s}"))
        })
        .collect()
}

fn eval(a: EvalArgs) -> CmdResult {
    let skills = Skills::load(&a.tables).map_err(|e| e.to_string())?;
    let corridor = load(&a.corridor)?;
    let mazes = if a.random > 0 {
        random_mazes(a.random, a.seed, &a.random_size)?
    } else {
        vec![load(&a.maze)?]
    };
    let t = Instant::now();
    let mut v = evaluate(&skills, &corridor, &mazes, a.laps, a.seed)?;
    v["seconds"] = json!(t.elapsed().as_secs_f32());
    let d = &v["doors"];
    let text = format!(
        "converge {}/{}  (max travel {:.3} m, mean |offset| {:.4} m)\nfail rates on {}: forward {:.1}%  left {:.1}%  right {:.1}%  collisions {}\nlegs: {} of {} failed ({} through a dead-end: {} failed); dead-end turnarounds {} of {} failed\n",
        v["converge"]["converged"],
        v["converge"]["trials"],
        v["converge"]["max_travel_m"].as_f64().unwrap_or(0.0),
        v["converge"]["mean_abs_offset_m"]
            .as_f64()
            .unwrap_or(f64::NAN),
        if mazes.len() == 1 {
            mazes[0].source().to_string()
        } else {
            format!("{} random mazes", mazes.len())
        },
        d["forward"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        d["left"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        d["right"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        v["collisions"],
        v["legs"]["fails"],
        v["legs"]["trials"],
        v["legs"]["dead_end"]["trials"],
        v["legs"]["dead_end"]["fails"],
        v["dead_ends"]["fails"],
        v["dead_ends"]["trials"],
    );
    Ok(Report {
        json: v,
        text,
        status: 0,
    })
}

fn compare(a: CompareArgs) -> CmdResult {
    let corridor = load(&a.opts.corridor)?;
    let maze = load(&a.maze)?;
    let learners = [
        Learner::R,
        Learner::Q { gamma: a.gamma },
        Learner::Sarsa { gamma: a.gamma },
    ];
    let rows: Vec<Result<Value, String>> = learners
        .par_iter()
        .map(|&l| {
            let t = train_all(&a.opts, l, a.seed, None)?;
            let mut v = evaluate(
                &t.skills,
                &corridor,
                std::slice::from_ref(&maze),
                a.laps,
                a.seed,
            )?;
            v["learner"] = json!(l.name());
            v["train_seconds"] = t.report["train_seconds"].clone();
            Ok(v)
        })
        .collect();
    let rows = rows.into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut text = String::from("learner      converged  fwd%   left%  right%  collisions\n");
    for r in &rows {
        text += &format!(
            "{:<12} {:>5}/48  {:>5.1}  {:>5.1}  {:>5.1}   {}\n",
            r["learner"].as_str().unwrap_or(""),
            r["converge"]["converged"],
            r["doors"]["forward"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
            r["doors"]["left"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
            r["doors"]["right"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
            r["collisions"],
        );
    }
    Ok(Report {
        json: json!({"steps": a.opts.steps, "seed": a.seed, "learners": rows}),
        text,
        status: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Train {
        #[command(flatten)]
        a: TrainArgs,
    }

    /// `hrlnav skills train` without options is `make tables`: the pipeline's defaults.
    #[test]
    fn train_defaults_are_the_pipeline_defaults() {
        let t = Train::try_parse_from(["train", "--out", "x"]).expect("parses");
        let got =
            t.a.opts
                .config(learner(&t.a.learner, t.a.gamma).expect("learner"))
                .expect("config");
        assert_eq!(got, PipelineConfig::default());
    }

    #[test]
    fn bad_options_are_named() {
        let t = Train::try_parse_from([
            "train",
            "--out",
            "x",
            "--finetune-forward",
            "rows",
            "--reward",
            "pose",
        ])
        .expect("parses");
        let e = t.a.opts.config(Learner::R).expect_err("refused");
        assert!(e.contains("--finetune-forward rows"), "{e}");
        assert!(
            learner("td", 0.9)
                .expect_err("refused")
                .contains("--learner td")
        );
    }
}
