//! `hrlnav skills …`: train the low-level tables by a recipe (`skills::pipeline`),
//! evaluate them (`skills::eval`: convergence, door actions by the teleported-trials and
//! the laps protocol, legs, dead ends), study a recipe over seeds (`skills::study`) and
//! compare R-learning with Q-learning and SARSA (§5.2). All computing happens in the
//! `skills` crate; this module parses, shows progress, prints and draws the learning
//! curve.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use maze::Maze;
use rayon::prelude::*;
use serde_json::json;
use skills::corridor::{CorridorRun, Learner, RewardSource};
use skills::eval::{EvalConfig, EvalReport, Protocol, TrialStats, evaluate};
use skills::pipeline::{
    ForwardTuning, PipelineConfig, PipelineMazes, Recipe, Stage, Trained, train_pipeline,
};
use skills::study::{MazeGroup, StudyEval, StudyReport, random_mazes, study};
use skills::{DriverConfig, Driving, Skills};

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
    /// Evaluate tables: convergence (Fig. 3.11), door fail rates (Table 3.4) by the
    /// teleported-trials and the laps protocol, whole legs and dead-end turnarounds.
    Eval(EvalArgs),
    /// Train a recipe from each of several seeds and evaluate every training.
    Study(StudyArgs),
    /// Train the corridor with R-learning, Q-learning and SARSA and evaluate each.
    Compare(CompareArgs),
}

/// The training options. Each one left out takes the recipe's value (`--recipe`, see
/// `skills::pipeline::Recipe`); the values shown are those of the `default` recipe.
#[derive(clap::Args, Clone, serde::Serialize)]
struct TrainOpts {
    /// The recipe: `default` (the thesis's state reward table; beyond the thesis: SARSA,
    /// corner, door and dead-end fine-tuning with restarts), `thesis` (§3.3–3.5 as
    /// written: R-learning on the state reward table for 17 500 simulated hours, Alg. 5,
    /// mirror symmetry, nothing trained beyond the corridor), the default with one
    /// beyond-thesis step off (`no-sarsa`, `no-finetune`, `no-turnaround`,
    /// `no-restarts`), or the default with Eq. 3.1 at the true pose as the corridor's
    /// reward (`pose-reward`).
    #[arg(long, default_value = "default")]
    recipe: String,
    /// Corridor maze (Fig. 3.5).
    #[arg(long, default_value = "mazes/corridor.json")]
    corridor: PathBuf,
    /// Corridor learner: `sarsa`, `r` (R-learning, Alg. 4) or `q` (Q-learning)
    /// [default: sarsa; thesis: r].
    #[arg(long)]
    learner: Option<String>,
    /// Discount of Q-learning and SARSA [default: 0.99].
    #[arg(long)]
    gamma: Option<f32>,
    /// Corridor training steps of 64 ms [default: 10 000 000; thesis: 984 375 000].
    #[arg(long, value_parser = crate::limits::count_u64(1, crate::limits::STEPS))]
    steps: Option<u64>,
    /// α of the corridor learner [default: 0.2].
    #[arg(long)]
    alpha: Option<f32>,
    /// β of Alg. 4, the learning rate of ρ [default: 0.05, §3.3].
    #[arg(long)]
    beta: Option<f32>,
    /// ε of the ε-greedy selection [default: 0.1].
    #[arg(long)]
    epsilon: Option<f32>,
    /// Beyond the thesis: reward added to a corridor step in proportion to how far it
    /// moves the robot forward, this much for a step of action F [default: 0, none].
    #[arg(long)]
    progress_reward: Option<f32>,
    /// Beyond the thesis, with the pose reward: lateral offsets below this many metres
    /// count as centred in Eq. 3.1, whatever the heading's sign [default: 0, Eq. 3.1].
    #[arg(long)]
    centre_band: Option<f32>,
    /// Reward source: `state-table` (the thesis) or `pose` (beyond the thesis: Eq. 3.1 at
    /// the supervisor pose) [default: state-table; pose-reward: pose].
    #[arg(long)]
    reward: Option<String>,
    /// Independent corridor trainings (seeds S, S+1000, …, in parallel); the best on
    /// the validation convergence trials is kept [default: 4; thesis: 1].
    #[arg(long, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    corridor_restarts: Option<usize>,
    /// Validation checkpoints during corridor training (0: keep the final table)
    /// [default: 20; thesis: 0].
    #[arg(long)]
    checkpoints: Option<u32>,
    /// Fine-tuning steps at corners and doors after Alg. 5 (0: the pure transform)
    /// [default: 2 000 000; thesis: 0].
    #[arg(long, value_parser = crate::limits::count_u64(0, crate::limits::STEPS))]
    finetune_steps: Option<u64>,
    /// Independent fine-tuning restarts (in parallel); the best on validation wins
    /// [default: 4].
    #[arg(long, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    finetune_restarts: Option<usize>,
    /// Fine-tune the forward table at Front-Right/Front-Left doors: `off`, `door-rows`
    /// (states no corridor pose produces) or `all` (every state met there)
    /// [default: door-rows].
    #[arg(long)]
    finetune_forward: Option<String>,
    /// Largest heading error, in degrees, of a fine-tuning episode's start (0–90)
    /// [default: 15].
    #[arg(long)]
    finetune_max_heading: Option<f32>,
    /// Dead-end fine-tuning steps (phase 2; 0: the forward table turns round)
    /// [default: 8 000 000; thesis: 0].
    #[arg(long, value_parser = crate::limits::count_u64(0, crate::limits::STEPS))]
    deadend_steps: Option<u64>,
    /// Independent dead-end fine-tuning restarts (in parallel) [default: 4].
    #[arg(long, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    deadend_restarts: Option<usize>,
    /// α of the dead-end fine-tuning [default: 0.2].
    #[arg(long)]
    deadend_alpha: Option<f32>,
    /// ε at the start of the dead-end fine-tuning, decaying to 0 [default: 0.3].
    #[arg(long)]
    deadend_epsilon: Option<f32>,
    /// Dead-end turnaround trials per maze at each validation checkpoint of phase 2
    /// [default: 30].
    #[arg(long, value_parser = crate::limits::count(1, crate::limits::TRIALS))]
    deadend_validation_trials: Option<usize>,
    /// Mazes for the dead-end fine-tuning, comma-separated (the defaults are training
    /// mazes no evaluation uses, `mazes/training/`).
    #[arg(long, default_value = skills::pipeline::DEADEND_MAZES)]
    deadend_mazes: String,
    /// Independent whole trainings (seeds S, S+1000003, …, in parallel); the one that
    /// does best on fresh trials in the fine-tuning and dead-end mazes, driven by the
    /// recipe's driver, is kept [default: 8; thesis: 1].
    #[arg(long, value_parser = crate::limits::count(1, crate::limits::RESTARTS))]
    restarts: Option<usize>,
    /// Beyond the thesis, not adopted: the mean of the whole trainings' tables is a
    /// candidate beside them, judged as they are and kept when it does at least as well
    /// as the best of them; its tables lean on the default driver's dither break
    /// (`true` or `false`) [default: false].
    #[arg(long)]
    ensemble: Option<bool>,
    /// Mazes for fine-tuning, comma-separated (the defaults are training mazes no
    /// evaluation uses, `mazes/training/`).
    #[arg(long, default_value = skills::pipeline::FINETUNE_MAZES)]
    finetune_mazes: String,
}

#[derive(clap::Args)]
struct TrainArgs {
    /// Output directory for forward.table, left.table, right.table, turnaround.table,
    /// report.json, curve.svg.
    #[arg(long)]
    out: PathBuf,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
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
    /// Door actions per action and maze — trials, laps, or each for `both` — and at least
    /// this many legs and dead-end turnarounds, per maze.
    #[arg(long, alias = "laps", default_value_t = 100, value_parser = crate::limits::count(1, crate::limits::TRIALS))]
    per_action: usize,
    /// Door-action protocol: `trials` (teleported near the centre of the approach cell),
    /// `laps` (§3.5: placed once, driving on from door to door, put back only after a
    /// failure) or `both`.
    #[arg(long, default_value = "both")]
    protocol: String,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Instead of `--maze`, this many random valid mazes never tuned on (`maze::random`,
    /// lattice pitch 3, 30 cm corridors); the figures are summed over them.
    #[arg(long, default_value_t = 0, value_parser = crate::limits::count(0, crate::limits::MAZES))]
    random: usize,
    /// Size of the random mazes in lattice nodes, `W×H`.
    #[arg(long, default_value = "5x4")]
    random_size: String,
    #[command(flatten)]
    drive: DriveOpts,
}

/// How the evaluation drives the tables (training always drives with the thesis's
/// switching, `DriverConfig::thesis`).
#[derive(clap::Args)]
struct DriveOpts {
    /// The driver: `default` (beyond the thesis: the turnaround by the invert-direction
    /// action, a door skill's hand-over at a dead end, breaking a dither, a door skill
    /// started at the approach cell's centre line), `thesis` (§4.1's switching, the
    /// tables alone), or the default with one rule off: `no-dither-break`,
    /// `no-invert-turnaround`, `no-door-dead-end`, `no-door-from-centre` [default:
    /// default; with `--recipe thesis`: thesis].
    #[arg(long)]
    driver: Option<String>,
    /// Consecutive reversals of the turn direction after which the driver takes F for
    /// one step when the front is open (0: off) [default: the driver's, 2; thesis: 0].
    #[arg(long, value_parser = crate::limits::count(0, 1000))]
    dither_break: Option<usize>,
}

impl DriveOpts {
    /// The named driver (`--driver`, else `fallback`, the recipe's) with
    /// `--dither-break` on top; the name; and the options given on top of it, as typed,
    /// for a report.
    fn driver(&self, fallback: Driving) -> Result<(DriverConfig, Driving, Vec<String>), String> {
        let driving = match &self.driver {
            None => fallback,
            Some(n) => Driving::parse(n).ok_or_else(|| {
                let names: Vec<&str> = Driving::ALL.iter().map(|d| d.name()).collect();
                format!("--driver {n}: expected one of {}", names.join(", "))
            })?,
        };
        let mut cfg = driving.config();
        let mut options = Vec::new();
        if let Some(n) = self.dither_break {
            // Bounded to 1000 by its parser.
            cfg.dither_break = n as u32;
            options.push(format!("--dither-break {n}"));
        }
        Ok((cfg, driving, options))
    }
}

#[derive(clap::Args)]
struct CompareArgs {
    /// Seed (the same for every learner).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Maze for the door trials.
    #[arg(long, default_value = "mazes/lowlevel.json")]
    maze: PathBuf,
    /// Door actions per action (trials and laps).
    #[arg(long, alias = "laps", default_value_t = 100, value_parser = crate::limits::count(1, crate::limits::TRIALS))]
    per_action: usize,
    #[command(flatten)]
    opts: TrainOpts,
}

#[derive(clap::Args)]
struct StudyArgs {
    /// Seeds: a range `A-B`, a list `1,3,7`, or both (`1-5,9`).
    #[arg(long, default_value = "1-10")]
    seeds: String,
    /// Also run every ablation (`no-sarsa`, `pose-reward`, `no-finetune`,
    /// `no-turnaround`, `no-restarts`) over the same seeds.
    #[arg(long)]
    ablations: bool,
    /// Also evaluate the recipe's trainings with the thesis's driver and with each driver
    /// ablation (`no-dither-break`, `no-invert-turnaround`, `no-door-dead-end`,
    /// `no-door-from-centre`): one table
    /// per driver, from the same trainings.
    #[arg(long)]
    compare_drivers: bool,
    /// Door actions per action and maze (both protocols); legs and turnarounds at least
    /// as many.
    #[arg(long, alias = "laps", default_value_t = 500, value_parser = crate::limits::count(1, crate::limits::TRIALS))]
    per_action: usize,
    /// Random evaluation mazes (`maze::random`, 5×4 lattice nodes, seeds no training uses).
    #[arg(long, default_value_t = 20, value_parser = crate::limits::count(0, crate::limits::MAZES))]
    random: usize,
    /// Evaluation mazes besides the random ones: `name=path[+path…]` groups, comma-separated.
    #[arg(
        long,
        default_value = "lowlevel=mazes/lowlevel.json,maze2=mazes/maze2.json,dead-ends=mazes/stubs.json+mazes/deadends.json"
    )]
    groups: String,
    #[command(flatten)]
    drive: DriveOpts,
    #[command(flatten)]
    opts: TrainOpts,
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    match args.cmd {
        Cmd::Train(a) => train(a),
        Cmd::Eval(a) => eval(a),
        Cmd::Study(a) => study_cmd(a),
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
    /// The options given on top of the recipe, as they would be typed (`--centre-band
    /// 0.01`): every one whose value differs from what the recipe alone takes. A study's
    /// report records them, so that its table says what was trained.
    fn overrides(&self) -> Vec<String> {
        #[derive(clap::Parser)]
        struct Only {
            #[command(flatten)]
            opts: TrainOpts,
        }
        let base = <Only as clap::Parser>::parse_from(["", "--recipe", &self.recipe]).opts;
        // Through text: an f32 prints as typed (0.01), where a JSON value would hold
        // its f64 widening (0.009999999776482582).
        let object = |o: &TrainOpts| {
            serde_json::to_string(o)
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Map<_, _>>(&t).ok())
                .unwrap_or_default()
        };
        let (given, base) = (object(self), object(&base));
        given
            .iter()
            .filter(|&(k, v)| base.get(k) != Some(v))
            .map(|(k, v)| {
                let v = v.as_str().map_or_else(|| v.to_string(), str::to_string);
                format!("--{} {v}", k.replace('_', "-"))
            })
            .collect()
    }

    /// The recipe `--recipe` names.
    fn recipe(&self) -> Result<Recipe, String> {
        Recipe::parse(&self.recipe).ok_or_else(|| {
            let names: Vec<&str> = Recipe::ALL.iter().map(|r| r.name()).collect();
            format!(
                "--recipe {}: expected one of {}",
                self.recipe,
                names.join(", ")
            )
        })
    }

    /// The pipeline configuration these options ask for: the recipe's, with every option
    /// given replacing its value.
    fn config(&self) -> Result<PipelineConfig, String> {
        let mut c = self.recipe()?.config();
        let gamma = self.gamma.unwrap_or(match c.corridor.learner {
            Learner::Q { gamma } | Learner::Sarsa { gamma } => gamma,
            Learner::R => 0.99,
        });
        if let Some(l) = &self.learner {
            c.corridor.learner = learner(l, gamma)?;
        } else if let Learner::Q { gamma: g } | Learner::Sarsa { gamma: g } =
            &mut c.corridor.learner
        {
            *g = gamma;
        }
        if let Some(v) = self.steps {
            c.corridor.steps = v;
        }
        let cc = &mut c.corridor;
        for (dst, v) in [
            (&mut cc.alpha, self.alpha),
            (&mut cc.beta, self.beta),
            (&mut cc.epsilon, self.epsilon),
            (&mut cc.progress_reward, self.progress_reward),
            (&mut cc.centre_band_m, self.centre_band),
        ] {
            if let Some(v) = v {
                *dst = v;
            }
        }
        if let Some(r) = &self.reward {
            c.corridor.reward = reward_source(r)?;
        }
        if let Some(v) = self.checkpoints {
            c.corridor.checkpoints = v;
        }
        if let Some(f) = &self.finetune_forward {
            c.finetune_forward = ForwardTuning::parse(f)
                .ok_or_else(|| format!("--finetune-forward {f}: expected off, door-rows or all"))?;
        }
        for (dst, v) in [
            (&mut c.corridor_restarts, self.corridor_restarts),
            (&mut c.finetune_restarts, self.finetune_restarts),
            (&mut c.deadend_restarts, self.deadend_restarts),
            (
                &mut c.deadend_validation_trials,
                self.deadend_validation_trials,
            ),
            (&mut c.restarts, self.restarts),
        ] {
            if let Some(v) = v {
                *dst = v;
            }
        }
        for (dst, v) in [
            (&mut c.finetune_steps, self.finetune_steps),
            (&mut c.deadend_steps, self.deadend_steps),
        ] {
            if let Some(v) = v {
                *dst = v;
            }
        }
        if let Some(v) = self.ensemble {
            c.ensemble = v;
        }
        if let Some(v) = self.finetune_max_heading {
            c.finetune_max_heading_deg = v;
        }
        for (dst, v) in [
            (&mut c.deadend_alpha, self.deadend_alpha),
            (&mut c.deadend_epsilon, self.deadend_epsilon),
        ] {
            if let Some(v) = v {
                *dst = v;
            }
        }
        Ok(c)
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

/// The mazes of a comma-separated list of paths, each taken from `root` (`""`: from the
/// working directory).
pub fn load_list(root: &Path, paths: &str) -> Result<Vec<Maze>, String> {
    paths
        .split(',')
        .map(|p| load(&root.join(p.trim())))
        .collect()
}

/// The mazes a training needs: the corridor, the fine-tuning mazes and the dead-end mazes.
/// Both lists are loaded whichever phases the configuration runs: the choice among whole
/// trainings (`skills::pipeline::training_score`) judges in all of them, so a recipe that
/// switches a phase off (`no-finetune`, `no-turnaround`) changes that phase and not the
/// judge.
struct TrainMazes {
    corridor: Maze,
    finetune: Vec<Maze>,
    dead_ends: Vec<Maze>,
}

impl TrainMazes {
    fn load(opts: &TrainOpts) -> Result<TrainMazes, String> {
        Ok(TrainMazes {
            corridor: load(&opts.corridor)?,
            finetune: load_list(Path::new(""), &opts.finetune_mazes)?,
            dead_ends: load_list(Path::new(""), &opts.deadend_mazes)?,
        })
    }

    fn pipeline(&self) -> PipelineMazes<'_> {
        PipelineMazes {
            corridor: &self.corridor,
            finetune: &self.finetune,
            dead_ends: &self.dead_ends,
        }
    }
}

/// Runs the training pipeline (`skills::pipeline`) with the options' mazes; the report
/// gains the recipe, the maze paths and the wall-clock timings.
fn train_all(
    opts: &TrainOpts,
    cfg: &PipelineConfig,
    seed: u64,
    bar: Option<&ProgressBar>,
) -> Result<Trained, String> {
    let t0 = Instant::now();
    let mazes = TrainMazes::load(opts)?;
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
    let mut t =
        train_pipeline(mazes.pipeline(), cfg, seed, &progress).map_err(|e| e.to_string())?;
    t.report["recipe"] = json!(opts.recipe);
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

/// The corridor learning curve: the mean Eq. 3.1 reward at the true pose per window
/// (whatever the reward source), R-learning's ρ when that is the learner, and the mean
/// |lateral offset|.
fn curve_svg(run: &CorridorRun, learner: Learner) -> String {
    let title = match learner {
        Learner::R => "Corridor training (R-learning): ρ and the mean Eq. 3.1 reward".to_string(),
        l => format!("Corridor training ({}): mean Eq. 3.1 reward", l.name()),
    };
    let mut rho = LineChart::new(&title, "steps (millions)", "reward per step");
    if learner == Learner::R {
        rho.add(Series::new(
            "ρ",
            run.curve
                .iter()
                .map(|p| (p.step as f64 / 1e6, p.rho as f64))
                .collect(),
        ));
    }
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
    let cfg = a.opts.config()?;
    let bar = ProgressBar::new(cfg.corridor.steps);
    bar.set_style(
        ProgressStyle::with_template(
            "corridor {bar:40} {pos}/{len} steps {per_sec} eta {eta}  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let t = train_all(&a.opts, &cfg, a.seed, Some(&bar))?;
    bar.finish_and_clear();
    for (path, bytes) in t.skills.files(&a.out).map_err(|e| e.to_string())? {
        crate::output::write_file(&path, &bytes)?;
    }
    if a.save_corridor {
        let p = a.out.join("corridor.table");
        let bytes = t
            .run
            .table
            .file_bytes(&p, tabular::Format::Sparse)
            .map_err(|e| e.to_string())?;
        crate::output::write_file(&p, &bytes)?;
    }
    let svg_path = a.out.join("curve.svg");
    crate::output::write_file(
        &svg_path,
        curve_svg(&t.run, cfg.corridor.learner).as_bytes(),
    )?;
    let mut report = t.report;
    report["out"] = json!(a.out.display().to_string());
    let report_path = a.out.join("report.json");
    let pretty = serde_json::to_string_pretty(&report).unwrap_or_default();
    crate::output::write_file(&report_path, pretty.as_bytes())?;
    let text = format!(
        "recipe {}: trained in {:.1} s: reward table {} of {} states filled; ρ {:.2}; tables in {}\n",
        a.opts.recipe,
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

fn pct(s: &TrialStats) -> String {
    format!("{:.1}%", s.fail_rate * 100.0)
}

/// The human summary of an evaluation.
fn eval_text(r: &EvalReport, what: &str) -> String {
    let c = &r.converge;
    let mut t = format!(
        "converge {}/{}  (max travel {:.3} m, mean |offset| {:.4} m)\n",
        c.converged, c.trials, c.max_travel_m, c.mean_abs_offset_m
    );
    let doors = |name: &str, d: &skills::eval::DoorFigures| {
        format!(
            "door fail rates on {what}, {name}: forward {} ({} of {})  left {} ({} of {})  right {} ({} of {})\n",
            pct(&d.forward),
            d.forward.fails,
            d.forward.trials,
            pct(&d.left),
            d.left.fails,
            d.left.trials,
            pct(&d.right),
            d.right.fails,
            d.right.trials,
        )
    };
    if let Some(d) = &r.trials {
        t += &doors("teleported trials", d);
    }
    if let Some(l) = &r.laps_protocol {
        t += &doors("laps", &l.doors);
        t += &format!(
            "  laps: {} transfer legs ({} failed), {} resets\n",
            l.transfers.trials, l.transfers.fails, l.resets
        );
    }
    t += &format!(
        "legs: {} of {} failed ({} through a dead-end: {} failed); dead-end turnarounds {} of {} failed; collisions {}\n",
        r.legs.fails,
        r.legs.trials,
        r.legs.dead_end_trials,
        r.legs.dead_end_fails,
        r.dead_ends.fails,
        r.dead_ends.trials,
        r.collisions,
    );
    t
}

fn protocol(name: &str) -> Result<Protocol, String> {
    Protocol::parse(name).ok_or_else(|| format!("--protocol {name}: expected trials, laps or both"))
}

fn parse_size(size: &str) -> Result<(i32, i32), String> {
    maze::random::parse_nodes(size).map_err(|e| format!("--random-size {e}"))
}

fn eval(a: EvalArgs) -> CmdResult {
    // No recipe is known here: the default driver unless `--driver` names another.
    let (driver, driving, drive_options) = a.drive.driver(Driving::Default)?;
    let skills = Skills::load(&a.tables).map_err(|e| e.to_string())?;
    let corridor = load(&a.corridor)?;
    let mazes = if a.random > 0 {
        let (w, h) = parse_size(&a.random_size)?;
        random_mazes(a.random, a.seed, w, h)
            .ok_or_else(|| format!("no random {w}×{h} maze for seed {}", a.seed))?
    } else {
        vec![load(&a.maze)?]
    };
    let cfg = EvalConfig {
        per_action: a.per_action,
        protocol: protocol(&a.protocol)?,
        seed: a.seed,
        driver,
    };
    let t = Instant::now();
    let r = evaluate(&skills, &corridor, &mazes, &cfg).map_err(|e| e.to_string())?;
    let mut v = serde_json::to_value(&r).map_err(|e| e.to_string())?;
    v["seconds"] = json!(t.elapsed().as_secs_f32());
    v["driver"] = json!(driving.name());
    v["driver_options"] = json!(drive_options);
    let what = if mazes.len() == 1 {
        mazes[0].source().to_string()
    } else {
        format!("{} random mazes", mazes.len())
    };
    Ok(Report {
        json: v,
        text: format!(
            "driver {}{}\n{}",
            driving.name(),
            if drive_options.is_empty() {
                String::new()
            } else {
                format!(" with {}", drive_options.join(" "))
            },
            eval_text(&r, &what)
        ),
        status: 0,
    })
}

fn compare(a: CompareArgs) -> CmdResult {
    let corridor = load(&a.opts.corridor)?;
    let maze = load(&a.maze)?;
    let base = a.opts.config()?;
    let gamma = match base.corridor.learner {
        Learner::Q { gamma } | Learner::Sarsa { gamma } => gamma,
        Learner::R => 0.99,
    };
    let learners = [Learner::R, Learner::Q { gamma }, Learner::Sarsa { gamma }];
    let cfg = EvalConfig {
        per_action: a.per_action,
        protocol: Protocol::Both,
        seed: a.seed,
        driver: DriverConfig::default(),
    };
    let rows: Vec<Result<(Learner, EvalReport, f32), String>> = learners
        .par_iter()
        .map(|&l| {
            let mut c = base.clone();
            c.corridor.learner = l;
            let t = train_all(&a.opts, &c, a.seed, None)?;
            let r = evaluate(&t.skills, &corridor, std::slice::from_ref(&maze), &cfg)
                .map_err(|e| e.to_string())?;
            let secs = t.report["train_seconds"].as_f64().unwrap_or(0.0) as f32;
            Ok((l, r, secs))
        })
        .collect();
    let rows = rows.into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut text = String::from(
        "learner      converged  trials fwd/left/right %   laps fwd/left/right %   collisions\n",
    );
    let mut json_rows = Vec::new();
    for (l, r, secs) in &rows {
        let f = |d: Option<&skills::eval::DoorFigures>| {
            d.map_or("-".to_string(), |d| {
                format!(
                    "{:.1}/{:.1}/{:.1}",
                    d.forward.fail_rate * 100.0,
                    d.left.fail_rate * 100.0,
                    d.right.fail_rate * 100.0
                )
            })
        };
        text += &format!(
            "{:<12} {:>5}/48  {:>22}   {:>20}   {}\n",
            l.name(),
            r.converge.converged,
            f(r.trials.as_ref()),
            f(r.laps_protocol.as_ref().map(|l| &l.doors)),
            r.collisions,
        );
        let mut v = serde_json::to_value(r).map_err(|e| e.to_string())?;
        v["learner"] = json!(l.name());
        v["train_seconds"] = json!(secs);
        json_rows.push(v);
    }
    Ok(Report {
        json: json!({"steps": base.corridor.steps, "seed": a.seed, "learners": json_rows}),
        text,
        status: 0,
    })
}

/// Parses `1-10`, `1,3,7` or `1-5,9` into seeds.
fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    let bad =
        || format!("--seeds {s}: expected a range A-B or a list of seeds, e.g. 1-10 or 1,3,7");
    let mut out = Vec::new();
    for part in s.split(',') {
        let part = part.trim();
        if let Some((a, b)) = part.split_once('-') {
            let (a, b): (u64, u64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            if b < a || b - a > 10_000 {
                return Err(bad());
            }
            out.extend(a..=b);
        } else {
            out.push(part.parse().map_err(|_| bad())?);
        }
    }
    if out.is_empty() {
        return Err(bad());
    }
    Ok(out)
}

/// Parses `name=path+path,name=path` into maze groups.
fn parse_groups(s: &str) -> Result<Vec<MazeGroup>, String> {
    s.split(',')
        .filter(|g| !g.trim().is_empty())
        .map(|g| {
            let (name, paths) = g
                .split_once('=')
                .ok_or_else(|| format!("--groups {g}: expected name=path[+path…]"))?;
            let mazes = paths
                .split('+')
                .map(|p| load(Path::new(p.trim())))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(MazeGroup {
                name: name.trim().to_string(),
                mazes,
            })
        })
        .collect()
}

/// The study as the markdown table docs/low-level.md shows (spliced in by
/// `scripts/splice.sh`), one row per seed, then the mean and the worst.
fn study_text(r: &StudyReport) -> String {
    let mut t = format!(
        "Recipe `{}`{}, driver `{}`, {} door actions per action and maze, both protocols.\n\n\
         | seed | converged | worst door fail | legs failed | turnarounds failed | collisions | training s |\n\
         |---|---|---|---|---|---|---|\n",
        r.recipe,
        if r.options.is_empty() {
            String::new()
        } else {
            format!(" with `{}`", r.options.join(" "))
        },
        r.driver,
        r.per_action
    );
    for s in &r.seeds {
        t += &format!(
            "| {} | {}/48 | {:.1} % | {:.1} % | {:.1} % | {} | {:.0} |\n",
            s.seed,
            s.converged,
            s.worst_door_rate * 100.0,
            s.legs_fail_rate * 100.0,
            s.dead_end_fail_rate * 100.0,
            s.collisions,
            s.train_seconds,
        );
    }
    let m = &r.summary;
    for (name, pick) in [("mean", 0), ("worst", 1)] {
        // In f32, as the seed rows are: the worst is one seed's figure and prints as its row.
        let v = |s: skills::study::Spread| (if pick == 0 { s.mean } else { s.worst }) as f32;
        t += &format!(
            "| {name} | {:.1}/48 | {:.1} % | {:.1} % | {:.1} % | {:.0} | {:.0} |\n",
            v(m.converged),
            v(m.worst_door_rate) * 100.0,
            v(m.legs_fail_rate) * 100.0,
            v(m.dead_end_fail_rate) * 100.0,
            v(m.collisions),
            v(m.train_seconds),
        );
    }
    t
}

/// One line per report, mean (worst) over its seeds: the reports side by side.
fn studies_summary(reports: &[StudyReport]) -> String {
    let mut t = String::from(
        "\nMean (worst) over the seeds:\n\n\
         | recipe | driver | converged | worst door fail | legs failed | turnarounds failed | collisions |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in reports {
        let m = &r.summary;
        let pct = |s: skills::study::Spread| {
            format!(
                "{:.1} % ({:.1} %)",
                s.mean as f32 * 100.0,
                s.worst as f32 * 100.0
            )
        };
        let recipe = if r.options.is_empty() {
            format!("`{}`", r.recipe)
        } else {
            format!("`{}` with `{}`", r.recipe, r.options.join(" "))
        };
        t += &format!(
            "| {recipe} | `{}` | {:.1} ({:.0}) | {} | {} | {} | {:.0} ({:.0}) |\n",
            r.driver,
            m.converged.mean,
            m.converged.worst,
            pct(m.worst_door_rate),
            pct(m.legs_fail_rate),
            pct(m.dead_end_fail_rate),
            m.collisions.mean,
            m.collisions.worst,
        );
    }
    t
}

fn study_cmd(a: StudyArgs) -> CmdResult {
    let seeds = parse_seeds(&a.seeds)?;
    let mut groups = parse_groups(&a.groups)?;
    if a.random > 0 {
        // One set of random mazes for every seed, drawn from the study's first seed.
        let mazes = random_mazes(a.random, seeds[0], 5, 4)
            .ok_or_else(|| format!("no random 5×4 maze for seed {}", seeds[0]))?;
        groups.push(MazeGroup {
            name: "random".to_string(),
            mazes,
        });
    }
    let (base_driver, base_driving, drive_options) = a.drive.driver(a.opts.recipe()?.driving())?;
    // The recipe evaluated with the driver asked for and, with `--compare-drivers`, the
    // same trainings with the thesis's driver and each driver ablation (the
    // `--dither-break` given kept but where the ablation turns it off); with
    // `--ablations`, each recipe ablation with the driver asked for.
    // Each driver with the options given on top of it, decided here once.
    let mut drivers = vec![(base_driving, base_driver, drive_options.clone())];
    if a.compare_drivers {
        for d in std::iter::once(Driving::Thesis).chain(Driving::ABLATIONS) {
            if d == base_driving {
                continue;
            }
            let mut cfg = d.config();
            let keeps_break = d != Driving::NoDitherBreak && d != Driving::Thesis;
            if keeps_break {
                cfg.dither_break = base_driver.dither_break;
            }
            let options = if keeps_break {
                drive_options.clone()
            } else {
                Vec::new()
            };
            drivers.push((d, cfg, options));
        }
    }
    let mut recipes = vec![a.opts.recipe.clone()];
    if a.ablations {
        recipes.extend(Recipe::ABLATIONS.iter().map(|r| r.name().to_string()));
    }
    let bar = ProgressBar::new((seeds.len() * recipes.len()) as u64);
    let mut reports: Vec<StudyReport> = Vec::new();
    for (k, name) in recipes.into_iter().enumerate() {
        let opts = TrainOpts {
            recipe: name.clone(),
            ..a.opts.clone()
        };
        let cfg = opts.config()?;
        let mazes = TrainMazes::load(&opts)?;
        bar.set_message(name.clone());
        let these = if k == 0 { &drivers[..] } else { &drivers[..1] };
        let named: Vec<(&str, DriverConfig)> =
            these.iter().map(|(d, c, _)| (d.name(), *c)).collect();
        let rs = study(
            &name,
            &cfg,
            mazes.pipeline(),
            &groups,
            &seeds,
            StudyEval {
                per_action: a.per_action,
                drivers: &named,
            },
            &|_| bar.inc(1),
        )
        .map_err(|e| e.to_string())?;
        for (mut r, (_, _, options)) in rs.into_iter().zip(these) {
            r.options = opts.overrides();
            r.options.extend(options.iter().cloned());
            reports.push(r);
        }
    }
    bar.finish_and_clear();
    let mut text = String::new();
    for r in &reports {
        if !text.is_empty() {
            text.push('\n');
        }
        text += &study_text(r);
    }
    if reports.len() > 1 {
        text += &studies_summary(&reports);
    }
    let json = if reports.len() == 1 {
        serde_json::to_value(&reports[0])
    } else {
        serde_json::to_value(&reports)
    }
    .map_err(|e| e.to_string())?;
    Ok(Report {
        json,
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

    /// A study names what it trained: the options given on top of the recipe, as typed,
    /// and nothing for the recipe alone (the recipe's name is not an option of it).
    #[test]
    fn overrides_are_the_options_given() {
        let overrides = |args: &[&str]| {
            let mut v = vec!["train", "--out", "x"];
            v.extend_from_slice(args);
            Train::try_parse_from(v).expect("parses").a.opts.overrides()
        };
        assert_eq!(overrides(&[]), Vec::<String>::new());
        assert_eq!(overrides(&["--recipe", "thesis"]), Vec::<String>::new());
        assert_eq!(
            overrides(&[
                "--recipe",
                "thesis",
                "--centre-band",
                "0.01",
                "--learner",
                "q"
            ]),
            ["--centre-band 0.01", "--learner q"]
        );
        assert_eq!(
            overrides(&["--finetune-mazes", "mazes/training/junctions.json"]),
            ["--finetune-mazes mazes/training/junctions.json"]
        );
    }

    /// `hrlnav skills train` without options is `make tables`: the pipeline's defaults;
    /// `--recipe thesis` is the thesis's; an option given replaces the recipe's value.
    #[test]
    fn train_options_are_the_recipe_and_what_is_given() {
        let parse = |args: &[&str]| {
            let mut v = vec!["train", "--out", "x"];
            v.extend_from_slice(args);
            Train::try_parse_from(v)
                .expect("parses")
                .a
                .opts
                .config()
                .expect("config")
        };
        assert_eq!(parse(&[]), PipelineConfig::default());
        assert_eq!(parse(&["--recipe", "thesis"]), PipelineConfig::thesis());
        let t = parse(&[
            "--recipe",
            "thesis",
            "--steps",
            "5000",
            "--learner",
            "sarsa",
        ]);
        assert_eq!(
            (t.corridor.steps, t.corridor.learner, t.finetune_steps),
            (5000, Learner::Sarsa { gamma: 0.99 }, 0)
        );
        assert_eq!(
            parse(&["--gamma", "0.9"]).corridor.learner,
            Learner::Sarsa { gamma: 0.9 }
        );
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
        let e = t.a.opts.config().expect_err("refused");
        assert!(e.contains("--finetune-forward rows"), "{e}");
        let t = Train::try_parse_from(["train", "--out", "x", "--recipe", "fast"]).expect("parses");
        assert!(
            t.a.opts
                .config()
                .expect_err("refused")
                .contains("--recipe fast")
        );
        assert!(
            learner("td", 0.9)
                .expect_err("refused")
                .contains("--learner td")
        );
        assert!(
            protocol("lap")
                .expect_err("refused")
                .contains("--protocol lap")
        );
    }

    /// The walls of a maze, for telling two mazes apart whatever their names.
    fn layout(m: &Maze) -> (i32, i32, Vec<bool>) {
        (
            m.cols(),
            m.rows(),
            m.cells().map(|c| m.is_open(c)).collect(),
        )
    }

    /// Every recipe's whole trainings are judged in the same mazes: a recipe that switches
    /// a fine-tuning phase off still loads that phase's mazes for the training score.
    #[test]
    fn every_recipe_loads_every_training_maze() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let from_root = |list: &str| -> String {
            list.split(',')
                .map(|p| root.join(p.trim()).display().to_string())
                .collect::<Vec<_>>()
                .join(",")
        };
        let count = |recipe: Recipe| {
            let mut opts =
                Train::try_parse_from(["train", "--out", "x", "--recipe", recipe.name()])
                    .expect("parses")
                    .a
                    .opts;
            opts.corridor = root.join(&opts.corridor);
            opts.finetune_mazes = from_root(&opts.finetune_mazes);
            opts.deadend_mazes = from_root(&opts.deadend_mazes);
            let m = TrainMazes::load(&opts).expect("loads");
            (m.finetune.len(), m.dead_ends.len())
        };
        let default = count(Recipe::Default);
        assert!(default.0 > 0 && default.1 > 0, "{default:?}");
        for r in Recipe::ALL {
            assert_eq!(count(r), default, "{}", r.name());
        }
    }

    /// No default training maze is an evaluation maze: not one of `skills study`'s groups,
    /// not `skills eval`'s default maze, not one of the random mazes of seeds 1–10.
    #[test]
    fn default_training_mazes_are_no_evaluation_maze() {
        #[derive(Parser)]
        struct Study {
            #[command(flatten)]
            a: StudyArgs,
        }
        #[derive(Parser)]
        struct Eval {
            #[command(flatten)]
            a: EvalArgs,
        }
        let study = Study::try_parse_from(["study"]).expect("parses").a;
        let eval = Eval::try_parse_from(["eval", "--tables", "x"])
            .expect("parses")
            .a;
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let get = |p: &str| load(&root.join(p.trim())).expect("maze");
        let training: Vec<Maze> = [&study.opts.finetune_mazes, &study.opts.deadend_mazes]
            .iter()
            .flat_map(|list| list.split(','))
            .map(get)
            .collect();
        assert!(training.len() >= 3, "{}", training.len());
        let mut evaluation: Vec<Maze> = study
            .groups
            .split(',')
            .filter_map(|g| g.split_once('=').map(|(_, paths)| paths))
            .flat_map(|paths| paths.split('+'))
            .map(get)
            .collect();
        evaluation.push(get(&eval.maze.display().to_string()));
        for seed in 1..=10 {
            evaluation.extend(random_mazes(study.random, seed, 5, 4).expect("random mazes"));
        }
        for t in &training {
            for e in &evaluation {
                assert_ne!(layout(t), layout(e), "{} is {}", t.name, e.name);
            }
        }
    }

    #[test]
    fn seeds_parse_as_ranges_and_lists() {
        assert_eq!(parse_seeds("1-3").expect("ok"), vec![1, 2, 3]);
        assert_eq!(parse_seeds("1-2, 7").expect("ok"), vec![1, 2, 7]);
        for bad in ["", "3-1", "a", "1-"] {
            assert!(parse_seeds(bad).is_err(), "{bad}");
        }
    }
}
