//! `hrlnav skills …`: train the low-level tables (reward table, corridor R-learning,
//! Alg. 5, fine-tuning), evaluate them (§3.5: convergence, door fail rates), and compare
//! R-learning with Q-learning and SARSA (§5.2). All computing happens in the `skills`
//! crate; this module parses, runs batches in parallel with rayon, prints and draws the
//! learning curve.

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use maze::{Exit, Maze};
use rayon::prelude::*;
use serde_json::{Value, json};
use skills::corridor::{CorridorConfig, CorridorRun, Learner, RewardSource, train_corridor};
use skills::eval::{ConvergeConfig, ConvergeReport, DoorStats, DoorsConfig, LegStats, LegsConfig, TurnStats, converge, converge_score, dead_end_cells, dead_ends, doors, leg_specs, legs};
use skills::finetune::{FinetuneConfig, finetune};
use skills::transform::{TransformConfig, transform};
use skills::driver::{DriverConfig, Skill};
use skills::{RewardTable, RewardTableConfig, Skills};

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
    /// Corridor training steps (64 ms each).
    #[arg(long, default_value_t = 10_000_000)]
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
    /// the forward door trials; the default keeps the run that gives the best whole.)
    #[arg(long, default_value_t = 1)]
    corridor_restarts: usize,
    /// Validation checkpoints during corridor training (0: keep the final table).
    #[arg(long, default_value_t = 20)]
    checkpoints: u32,
    /// Fine-tuning steps after Alg. 5 (0: the pure transform).
    #[arg(long, default_value_t = 2_000_000)]
    finetune_steps: u64,
    /// Independent fine-tuning restarts (run in parallel); the best on validation wins.
    #[arg(long, default_value_t = 4)]
    finetune_restarts: usize,
    /// Fine-tune the forward table at Front-Right/Front-Left doors: `off`, `door-rows`
    /// (states no corridor pose produces) or `all` (every state met there).
    #[arg(long, default_value = "door-rows")]
    finetune_forward: String,
    /// Dead-end fine-tuning steps (phase 2, after the corner and door fine-tuning; 0: none).
    #[arg(long, default_value_t = 8_000_000)]
    deadend_steps: u64,
    /// Independent dead-end fine-tuning restarts (in parallel); the best on validation wins.
    #[arg(long, default_value_t = 4)]
    deadend_restarts: usize,
    /// α of the dead-end fine-tuning.
    #[arg(long, default_value_t = 0.2)]
    deadend_alpha: f32,
    /// ε at the start of the dead-end fine-tuning (decaying to 0).
    #[arg(long, default_value_t = 0.3)]
    deadend_epsilon: f32,
    /// Dead-end turnaround trials per maze at each validation checkpoint of phase 2.
    #[arg(long, default_value_t = 30)]
    deadend_validation_laps: usize,
    /// Mazes for the dead-end fine-tuning, comma-separated.
    #[arg(long, default_value = "mazes/corridor.json,mazes/tmaze.json,mazes/deadends.json")]
    deadend_mazes: String,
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
    /// Trials per door action (and at least this many legs and dead-end turnarounds), per maze.
    #[arg(long, default_value_t = 100)]
    laps: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Instead of `--maze`, this many random valid mazes never tuned on (`maze::random`,
    /// lattice pitch 3, 30 cm corridors); the figures are summed over them.
    #[arg(long, default_value_t = 0)]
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
    /// Trials per door action.
    #[arg(long, default_value_t = 100)]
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

/// Everything one training produced.
struct Trained {
    skills: Skills,
    rewards: RewardTable,
    run: CorridorRun,
    report: Value,
}

fn train_all(opts: &TrainOpts, learner: Learner, seed: u64, bar: Option<&ProgressBar>) -> Result<Trained, String> {
    let t0 = Instant::now();
    let corridor = load(&opts.corridor)?;
    let rewards = RewardTable::fill(&RewardTableConfig::default());
    let cfg = CorridorConfig {
        steps: opts.steps,
        alpha: opts.alpha,
        beta: opts.beta,
        epsilon: opts.epsilon,
        learner,
        reward: reward_source(&opts.reward)?,
        checkpoints: opts.checkpoints,
        ..CorridorConfig::default()
    };
    let validation_seed = seed.wrapping_mul(7919).wrapping_add(100_000);
    // Independent corridor trainings on seeds S, S+1000, … in parallel; run 0 drives the
    // progress bar. The run whose best checkpoint scores highest on fresh validation
    // trials wins.
    let n = opts.corridor_restarts.max(1);
    let mut runs: Vec<Result<CorridorRun, String>> = (0..n)
        .into_par_iter()
        .map(|r| {
            let s = seed.wrapping_add(1000 * r as u64);
            let mut quiet = |_: u64| {};
            let mut shown = |k: u64| {
                if let Some(b) = bar {
                    b.set_position(k);
                }
            };
            let progress: &mut dyn FnMut(u64) = if r == 0 { &mut shown } else { &mut quiet };
            train_corridor(&corridor, &rewards, &cfg, s, progress, &|t| converge_score(t, &corridor, validation_seed))
                .map_err(|e| e.to_string())
        })
        .collect();
    let corridor_scores: Vec<f32> = runs
        .iter()
        .map(|r| r.as_ref().ok().map_or(f32::NEG_INFINITY, |run| converge_score(&run.table, &corridor, validation_seed ^ 0x5eed)))
        .collect();
    let chosen = (0..n).fold(0, |b, i| if corridor_scores[i] > corridor_scores[b] { i } else { b });
    let run = runs.swap_remove(chosen)?;
    let corridor_s = t0.elapsed().as_secs_f32();
    let is_corridor = |s: usize| rewards.filled.get(s).copied().unwrap_or(false);
    let tr = transform(&run.table, &is_corridor, &TransformConfig::default());
    let mut skills = Skills::from_forward_right(tr.forward, tr.right);
    let mut ft = json!(null);
    let mut de = json!(null);
    if opts.finetune_steps > 0 {
        let mazes = opts.finetune_mazes.split(',').map(|p| load(Path::new(p.trim()))).collect::<Result<Vec<_>, _>>()?;
        let (forward, forward_all) = match opts.finetune_forward.as_str() {
            "off" => (false, false),
            "door-rows" => (true, false),
            "all" => (true, true),
            other => return Err(format!("--finetune-forward {other}: expected off, door-rows or all")),
        };
        // The turnaround table is tuned only in phase 2; until then the forward table
        // turns round in dead ends, as in the thesis. (With an untuned turnaround in
        // place, this phase's choice of tables followed that table's quirks: measured,
        // a restart with 2.8 % forward door failures won.)
        let driver = DriverConfig { dead_end_hold: u32::MAX, ..DriverConfig::default() };
        let fcfg = FinetuneConfig { steps: opts.finetune_steps, forward, forward_all, dead_ends: false, driver, ..FinetuneConfig::default() };
        let vseed = seed.wrapping_mul(104_729).wrapping_add(7);
        // Independent restarts from the same transformed tables, in parallel; each keeps
        // its best validation checkpoint, the best restart (re-scored on more trials)
        // wins. Validation uses the fine-tuning mazes only, never the evaluation mazes.
        let initial = skills.clone();
        let restarts: Vec<(Skills, skills::finetune::FinetuneReport)> = (0..opts.finetune_restarts.max(1))
            .into_par_iter()
            .map(|r| {
                let mut s = initial.clone();
                let rep = finetune(&mut s, &mazes, &is_corridor, &fcfg, run.rho_median, seed.wrapping_add(4 + r as u64), &mut |_| {}, &|t| {
                    validation_score(t, &mazes, &corridor, 30, vseed, driver)
                });
                (s, rep)
            })
            .collect();
        let final_seed = vseed.wrapping_add(1);
        let scored: Vec<(f32, usize)> = restarts
            .par_iter()
            .enumerate()
            .map(|(i, (s, _))| (validation_score(s, &mazes, &corridor, 100, final_seed, driver), i))
            .collect();
        let (best_score, best_i) = scored.iter().copied().fold((f32::NEG_INFINITY, 0), |b, x| if x.0 > b.0 { x } else { b });
        let initial_score = validation_score(&initial, &mazes, &corridor, 100, final_seed, driver);
        let reports: Vec<Value> = restarts
            .iter()
            .zip(&scored)
            .map(|((_, rep), (score, _))| {
                json!({"steps": rep.steps, "episodes": rep.episodes, "successes": rep.successes,
                       "collisions": rep.collisions, "wrong_way": rep.wrong_way,
                       "best_checkpoint": rep.best_checkpoint.map(|(s, v)| json!({"step": s, "score": v})),
                       "final_score": score})
            })
            .collect();
        if best_score > initial_score
            && let Some((s, _)) = restarts.into_iter().nth(best_i)
        {
            skills = s;
        }
        ft = json!({"mazes": opts.finetune_mazes, "restarts": reports, "chosen": best_i,
                    "validation_trials": 100 * 3 * mazes.len(), "initial_score": initial_score, "best_score": best_score});
    }
    if opts.deadend_steps > 0 {
        // Phase 2: dead-end turnarounds, tuning the turnaround table alone; restarts in
        // parallel, the best on turnaround and convergence trials wins.
        let mazes = opts.deadend_mazes.split(',').map(|p| load(Path::new(p.trim()))).collect::<Result<Vec<_>, _>>()?;
        let fcfg = FinetuneConfig {
            steps: opts.deadend_steps,
            alpha: opts.deadend_alpha,
            dead_end_epsilon: opts.deadend_epsilon,
            junctions: false,
            dead_ends: true,
            ..FinetuneConfig::default()
        };
        let vseed = seed.wrapping_mul(15_485_863).wrapping_add(11);
        let score = |t: &Skills, laps: usize, vs: u64| -> f32 {
            let turns: usize = mazes
                .iter()
                .filter_map(|m| dead_ends(t, m, &DoorsConfig::default(), 0..laps, vs).ok())
                .map(|t| t.trials - t.fails)
                .sum();
            let conv = converge(&t.forward, &corridor, &ConvergeConfig::default(), vs).map_or(0, |r| r.converged());
            turns as f32 + conv as f32 * laps as f32 / 48.0
        };
        // The turnaround table starts as the forward table after the door fine-tuning.
        skills.turnaround = skills.forward.clone();
        let initial = skills.clone();
        let restarts: Vec<(Skills, skills::finetune::FinetuneReport)> = (0..opts.deadend_restarts.max(1))
            .into_par_iter()
            .map(|r| {
                let mut s = initial.clone();
                let rep = finetune(&mut s, &mazes, &is_corridor, &fcfg, run.rho_median, seed.wrapping_add(40 + r as u64), &mut |_| {}, &|t| {
                    score(t, opts.deadend_validation_laps, vseed)
                });
                (s, rep)
            })
            .collect();
        let scored: Vec<f32> = restarts.par_iter().map(|(s, _)| score(s, 100, vseed.wrapping_add(1))).collect();
        let (best_score, best_i) = scored.iter().copied().zip(0..).fold((f32::NEG_INFINITY, 0), |b, x| if x.0 > b.0 { x } else { b });
        let initial_score = score(&initial, 100, vseed.wrapping_add(1));
        let reports: Vec<Value> = restarts
            .iter()
            .zip(&scored)
            .map(|((_, rep), score)| {
                json!({"steps": rep.steps, "episodes": rep.episodes, "successes": rep.successes, "collisions": rep.collisions,
                       "best_checkpoint": rep.best_checkpoint.map(|(s, v)| json!({"step": s, "score": v})), "final_score": score})
            })
            .collect();
        if best_score > initial_score
            && let Some((s, _)) = restarts.into_iter().nth(best_i) {
                skills = s;
            }
        de = json!({"mazes": opts.deadend_mazes, "restarts": reports, "chosen": best_i, "initial_score": initial_score, "best_score": best_score});
    }
    for skill in Skill::ALL {
        let t = skills.table_mut(skill);
        t.set_meta("name", skill.name());
        t.set_meta("rho", format!("{}", run.rho_median));
        t.set_meta("learner", learner.name());
        t.set_meta("seed", format!("{seed}"));
        t.set_meta("discretizer", "table-3.2");
    }
    let report = json!({
        "seed": seed,
        "learner": learner.name(),
        "reward_source": cfg.reward.name(),
        "steps": cfg.steps,
        "alpha": cfg.alpha, "beta": cfg.beta, "epsilon": cfg.epsilon,
        "reward_table": {
            "filled_states": rewards.filled_count(),
            "corridor_states": rewards.corridor_states,
            "dead_end_states": rewards.dead_end_states,
            "dead_end_poses_skipped": rewards.dead_end_poses_skipped,
            "of": skills::STATES,
        },
        "corridor_restarts": {"chosen": chosen, "validation_scores": corridor_scores},
        "rho": run.rho,
        "rho_median": run.rho_median,
        "resets": {"centre": run.centre_resets, "collision": run.collision_resets, "timeout": run.timeout_resets},
        "best_checkpoint": run.best_checkpoint.map(|(s, v)| json!({"step": s, "score": v})),
        "alg5": {"poses": tr.poses, "right_rows": tr.right_rows, "forward_rows": tr.forward_rows},
        "dead_end_finetune": de,
        "finetune": ft,
        "corridor_seconds": corridor_s,
        "train_seconds": t0.elapsed().as_secs_f32(),
        "touched": {"forward": skills.forward.touched_count(), "left": skills.left.touched_count(), "right": skills.right.touched_count(),
                    "turnaround": skills.turnaround.touched_count()},
    });
    Ok(Trained { skills, rewards, run, report })
}

/// Fine-tuning validation: successful door trials, whole legs (through every corner and
/// dead-end to the next landmark) and dead-end turnarounds in the fine-tuning mazes plus,
/// so that door rows are not bought with corridor quality, the convergence trials
/// (weighted as one door trial per door action and maze each).
fn validation_score(s: &Skills, mazes: &[Maze], corridor: &Maze, laps: usize, seed: u64, driver: DriverConfig) -> f32 {
    let doors = skills::eval::doors_score(s, mazes, laps, seed, driver);
    let legs = skills::eval::legs_score(s, mazes, laps, seed, driver);
    let turns: usize = mazes
        .iter()
        .filter_map(|m| dead_ends(s, m, &DoorsConfig { driver, ..DoorsConfig::default() }, 0..laps, seed).ok())
        .map(|t| t.trials - t.fails)
        .sum();
    let conv = converge(&s.forward, corridor, &ConvergeConfig::default(), seed).map_or(0, |r| r.converged());
    doors + legs + turns as f32 + (conv * 3 * mazes.len()) as f32 * laps as f32 / 48.0
}

fn curve_svg(run: &CorridorRun) -> String {
    let mut rho = LineChart::new("Average reward ρ (R-learning)", "steps (millions)", "ρ");
    rho.add(Series::new("ρ", run.curve.iter().map(|p| (p.step as f64 / 1e6, p.rho as f64)).collect()));
    rho.add(Series::new("mean Eq. 3.1 reward", run.curve.iter().map(|p| (p.step as f64 / 1e6, p.mean_reward as f64)).collect()));
    let mut off = LineChart::new("Mean |lateral offset|", "steps (millions)", "cm");
    off.add(Series::new("|offset|", run.curve.iter().map(|p| (p.step as f64 / 1e6, p.mean_abs_offset_m as f64 * 100.0)).collect()));
    let mut svg = Svg::new(720.0, 640.0);
    svg.panel(&rho, Rect::new(0.0, 0.0, 720.0, 320.0));
    svg.panel(&off, Rect::new(0.0, 320.0, 720.0, 320.0));
    svg.finish()
}

fn train(a: TrainArgs) -> CmdResult {
    let bar = ProgressBar::new(a.opts.steps);
    bar.set_style(
        ProgressStyle::with_template("corridor {bar:40} {pos}/{len} steps {per_sec} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let learner = match a.learner.as_str() {
        "r" | "r-learning" => Learner::R,
        "q" | "q-learning" => Learner::Q { gamma: a.gamma },
        "sarsa" => Learner::Sarsa { gamma: a.gamma },
        other => return Err(format!("--learner {other}: expected r, q or sarsa")),
    };
    let t = train_all(&a.opts, learner, a.seed, Some(&bar))?;
    bar.finish_and_clear();
    t.skills.save(&a.out).map_err(|e| e.to_string())?;
    if a.save_corridor {
        let p = a.out.join("corridor.table");
        t.run.table.write_file(&p, tabular::Format::Sparse).map_err(|e| e.to_string())?;
    }
    let svg_path = a.out.join("curve.svg");
    std::fs::write(&svg_path, curve_svg(&t.run)).map_err(|e| format!("{}: {e}", svg_path.display()))?;
    let mut report = t.report;
    report["out"] = json!(a.out.display().to_string());
    let report_path = a.out.join("report.json");
    let pretty = serde_json::to_string_pretty(&report).unwrap_or_default();
    std::fs::write(&report_path, &pretty).map_err(|e| format!("{}: {e}", report_path.display()))?;
    let text = format!(
        "trained in {:.1} s: reward table {} of {} states filled; ρ {:.2}; tables in {}\n",
        report["train_seconds"].as_f64().unwrap_or(0.0),
        t.rewards.filled_count(),
        skills::STATES,
        t.run.rho,
        a.out.display()
    );
    Ok(Report { json: report, text, status: 0 })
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
fn evaluate(skills: &Skills, corridor: &Maze, mazes: &[Maze], laps: usize, seed: u64) -> Result<Value, String> {
    let cfg = DoorsConfig { laps, ..DoorsConfig::default() };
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
            Job::Conv => converge(&skills.forward, corridor, &ConvergeConfig::default(), seed).map(Out::Conv).map_err(|e| e.to_string()),
            Job::Door(m, e, range) => doors(skills, &mazes[m], e, &cfg, range, seed).map(|s| Out::Door(e, s)).map_err(|e| e.to_string()),
            Job::Legs(m, range) => legs(skills, &mazes[m], &lcfg, range, seed).map(Out::Legs).map_err(|e| e.to_string()),
            Job::Turn(m, range) => dead_ends(skills, &mazes[m], &cfg, range, seed).map(Out::Turn).map_err(|e| e.to_string()),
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
    let door_collisions: usize = stats.iter().map(|s| s.collisions).sum::<usize>() + leg_stats.collisions + turn_stats.collisions;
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
    let (w, h) = size
        .split_once(['x', '×'])
        .and_then(|(w, h)| Some((w.trim().parse::<i32>().ok()?, h.trim().parse::<i32>().ok()?)))
        .ok_or_else(|| format!("--random-size {size}: expected W×H lattice nodes, e.g. 5x4"))?;
    (0..n as u64)
        .map(|k| {
            let s = seed.wrapping_mul(1_000_003).wrapping_add(7_919 * k);
            maze::random::generate_from(s, w, h, 3).map(|(_, m)| m).ok_or_else(|| format!("no random {w}×{h} maze from seed {s}"))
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
        v["converge"]["converged"], v["converge"]["trials"],
        v["converge"]["max_travel_m"].as_f64().unwrap_or(0.0),
        v["converge"]["mean_abs_offset_m"].as_f64().unwrap_or(f64::NAN),
        if mazes.len() == 1 { mazes[0].source().to_string() } else { format!("{} random mazes", mazes.len()) },
        d["forward"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        d["left"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        d["right"]["fail_rate"].as_f64().unwrap_or(0.0) * 100.0,
        v["collisions"],
        v["legs"]["fails"], v["legs"]["trials"], v["legs"]["dead_end"]["trials"], v["legs"]["dead_end"]["fails"],
        v["dead_ends"]["fails"], v["dead_ends"]["trials"],
    );
    Ok(Report { json: v, text, status: 0 })
}

fn compare(a: CompareArgs) -> CmdResult {
    let corridor = load(&a.opts.corridor)?;
    let maze = load(&a.maze)?;
    let learners = [Learner::R, Learner::Q { gamma: a.gamma }, Learner::Sarsa { gamma: a.gamma }];
    let rows: Vec<Result<Value, String>> = learners
        .par_iter()
        .map(|&l| {
            let t = train_all(&a.opts, l, a.seed, None)?;
            let mut v = evaluate(&t.skills, &corridor, std::slice::from_ref(&maze), a.laps, a.seed)?;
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
    Ok(Report { json: json!({"steps": a.opts.steps, "seed": a.seed, "learners": rows}), text, status: 0 })
}
