//! The whole low-level training of §3.5 as one call, from a seed to the four tables:
//!
//! 1. the state reward table (§3.4.1);
//! 2. corridor learning in `corridor.json` (Alg. 4, or Q-learning / SARSA), possibly
//!    several independent runs in parallel, the best on fresh convergence trials kept;
//! 3. Alg. 5 and mirror symmetry: forward, right and left tables from the corridor table;
//! 4. phase 1 fine-tuning at corners and doors (restarts in parallel, the best on
//!    validation trials in the fine-tuning mazes kept, and only if it beats the transform);
//! 5. phase 2: the turnaround table, a copy of the forward table fine-tuned at dead ends;
//! 6. all of it several times (whole trainings in parallel), the best on trials in the
//!    training mazes kept (or, with `ensemble`, the mean of their tables where it scores
//!    as well).
//!
//! `hrlnav skills train` and `make tables` are this function plus file writing; the report
//! it returns is what `report.json` holds (without the timings, which the caller measures).
//!
//! Invariant: one seed and one configuration give the same tables, bit for bit, on any
//! number of threads. Parallel restarts have their own seeds and are chosen by score, with
//! ties going to the lowest index; validation only ever uses the training mazes.

use maze::Maze;
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::corridor::{CorridorConfig, CorridorRun, Learner, RewardSource, train_corridor};
use crate::driver::{DriverConfig, Skill, Skills};
use crate::eval::{
    ConvergeConfig, DoorsConfig, converge, converge_score, dead_ends, doors_score, legs_score,
};
use crate::finetune::{FinetuneConfig, FinetuneReport, finetune};
use crate::reward::{RewardTable, RewardTableConfig};
use crate::switch::Driving;
use crate::transform::{TransformConfig, transform};
use crate::{STATES, SkillsError};

/// How phase 1 tunes the forward table at Front-Right/Front-Left doors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForwardTuning {
    /// Only the right and left tables are tuned.
    Off,
    /// The forward table's rows that no corridor pose produces (door states only).
    DoorRows,
    /// Every forward-table state met at a door.
    All,
}

impl ForwardTuning {
    /// The name on the command line: `off`, `door-rows` or `all`.
    pub fn name(self) -> &'static str {
        match self {
            ForwardTuning::Off => "off",
            ForwardTuning::DoorRows => "door-rows",
            ForwardTuning::All => "all",
        }
    }

    /// The inverse of [`ForwardTuning::name`].
    pub fn parse(name: &str) -> Option<Self> {
        [
            ForwardTuning::Off,
            ForwardTuning::DoorRows,
            ForwardTuning::All,
        ]
        .into_iter()
        .find(|t| t.name() == name)
    }
}

/// Every knob of the pipeline. `Default` is what `make tables` uses.
#[derive(Clone, Debug, PartialEq)]
pub struct PipelineConfig {
    /// Corridor learning (step 2). The defaults differ from `CorridorConfig`'s own in 10 M
    /// steps, SARSA (γ 0.99, the best in `hrlnav skills compare`) and 20 validation
    /// checkpoints; the reward is the thesis's state reward table, which did better than
    /// the pose reward over the seed study of the whole pipeline (docs/low-level.md).
    pub corridor: CorridorConfig,
    /// Independent corridor runs (seeds S, S+1000, …), the best on fresh convergence
    /// trials kept: how many of Fig. 3.11's starts one run converges from varies much
    /// with its seed (docs/low-level.md).
    pub corridor_restarts: usize,
    /// Phase 1 steps (0: the pure transform).
    pub finetune_steps: u64,
    /// Phase 1 restarts.
    pub finetune_restarts: usize,
    /// Phase 1's treatment of the forward table.
    pub finetune_forward: ForwardTuning,
    /// Largest |heading error| of a phase-1 episode's start, in degrees
    /// ([`FinetuneConfig::max_heading`]; ours, not the thesis's, which trains nothing
    /// beyond the corridor).
    pub finetune_max_heading_deg: f32,
    /// Phase 2 steps (0: the turnaround table stays the forward table).
    pub deadend_steps: u64,
    /// Phase 2 restarts.
    pub deadend_restarts: usize,
    /// α of phase 2.
    pub deadend_alpha: f32,
    /// ε at the start of phase 2, decaying to 0.
    pub deadend_epsilon: f32,
    /// Turnaround trials per maze at each validation checkpoint of phase 2.
    pub deadend_validation_trials: usize,
    /// Independent whole trainings (corridor to phase 2); the best on
    /// [`training_score`], driven by [`PipelineConfig::score_driver`], is kept. One
    /// run's door tables depend much on its seed, and the best of several rescues most
    /// bad seeds; the score sees only the training mazes, so a pick by it can still be
    /// worse where it does not look (docs/low-level.md, the seed study). Eight, not
    /// four, because the seed study found more seeds within the bar with eight, and a
    /// lone training of eight stays within the 3 minutes it may take.
    pub restarts: usize,
    /// Beyond the thesis, off by default (`--ensemble true`; measured, not adopted:
    /// docs/low-level.md, "The mean of the trainings"): the mean of the whole trainings'
    /// tables ([`Skills::mean`]) is a candidate beside them, judged by [`training_score`]
    /// as they are, and kept when it scores at least as well as the best of them (at the
    /// top the score saturates, and where it cannot tell the candidates apart, the mean is
    /// preferred). It brings more seeds within the bar under the default driver, but its
    /// tables lean on the driver's dither break: under the thesis's switching they fail
    /// far more doors than the best training's.
    pub ensemble: bool,
    /// The driver [`training_score`] drives with when it chooses among whole trainings:
    /// the one the tables will be driven with (the default recipe's, beyond the thesis;
    /// the thesis's switching for the thesis's recipe). Every training and its validation
    /// inside a training drive with the thesis's switching, whatever this is.
    pub score_driver: DriverConfig,
}

impl Default for PipelineConfig {
    fn default() -> Self {
        PipelineConfig {
            corridor: CorridorConfig {
                steps: 10_000_000,
                learner: Learner::Sarsa { gamma: 0.99 },
                reward: RewardSource::StateTable,
                checkpoints: 20,
                ..CorridorConfig::default()
            },
            corridor_restarts: 4,
            finetune_steps: 2_000_000,
            finetune_restarts: 4,
            finetune_forward: ForwardTuning::DoorRows,
            finetune_max_heading_deg: 15.0,
            deadend_steps: 8_000_000,
            deadend_restarts: 4,
            deadend_alpha: 0.2,
            deadend_epsilon: 0.3,
            deadend_validation_trials: 30,
            restarts: 8,
            ensemble: false,
            score_driver: Recipe::Default.driving().config(),
        }
    }
}

/// The most restarts of any kind: 64 (each holds its own four tables, about 7 MB, and
/// runs a whole training).
pub const MAX_RESTARTS: usize = 64;

/// The most turnaround trials per validation checkpoint: 10 000.
pub const MAX_TRIALS: usize = 10_000;

impl PipelineConfig {
    /// Checks every field's range before training: the corridor run's
    /// ([`CorridorConfig::check`]), phase steps at most [`crate::corridor::MAX_STEPS`],
    /// restarts 1 ..= [`MAX_RESTARTS`], phase 2's α ∈ (0, 1] and ε ∈ [0, 1], at most
    /// [`MAX_TRIALS`] validation trials. The error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        use crate::corridor::MAX_STEPS;
        let restarts = |name, n: usize| bounds::count(name, n as u64, 1, MAX_RESTARTS as u64);
        self.corridor.check()?;
        restarts("corridor_restarts", self.corridor_restarts)?;
        bounds::count("finetune_steps", self.finetune_steps, 0, MAX_STEPS)?;
        restarts("finetune_restarts", self.finetune_restarts)?;
        bounds::within(
            "finetune_max_heading_deg",
            self.finetune_max_heading_deg,
            0.0,
            90.0,
        )?;
        bounds::count("deadend_steps", self.deadend_steps, 0, MAX_STEPS)?;
        restarts("deadend_restarts", self.deadend_restarts)?;
        bounds::rate("deadend_alpha", self.deadend_alpha)?;
        bounds::unit("deadend_epsilon", self.deadend_epsilon)?;
        bounds::count(
            "deadend_validation_trials",
            self.deadend_validation_trials as u64,
            1,
            MAX_TRIALS as u64,
        )?;
        restarts("restarts", self.restarts)?;
        Ok(())
    }
}

/// Simulated hours of corridor training the thesis reports (§3.5: "after approximately
/// 17500 hours of training, in *Fast Mode*").
pub const THESIS_TRAINING_HOURS: u64 = 17_500;

/// [`THESIS_TRAINING_HOURS`] in 64 ms control steps: 17 500 · 3 600 / 0.064.
pub const THESIS_STEPS: u64 = THESIS_TRAINING_HOURS * 3_600 * 1_000 / 64;

/// A named training recipe: the thesis's own, the default, or the default with one of
/// its beyond-thesis steps switched off (the ablations of `hrlnav skills study`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Recipe {
    /// [`PipelineConfig::default`].
    Default,
    /// [`PipelineConfig::thesis`]: §3.3–3.5 as written.
    Thesis,
    /// The default with R-learning (Alg. 4) instead of SARSA.
    NoSarsa,
    /// The default with Eq. 3.1 at the true pose instead of the state reward table: a
    /// step beyond the thesis that the default no longer takes, kept to show what it does.
    PoseReward,
    /// The default without fine-tuning at corners and doors (phase 1).
    NoFinetune,
    /// The default without the turnaround table (phase 2): the forward table turns round.
    NoTurnaround,
    /// The default with one run wherever it chooses the best of several (fine-tuning
    /// restarts) and no checkpoint selection in the corridor.
    NoRestarts,
}

impl Recipe {
    /// Every recipe, the default first.
    pub const ALL: [Recipe; 7] = [
        Recipe::Default,
        Recipe::Thesis,
        Recipe::NoSarsa,
        Recipe::PoseReward,
        Recipe::NoFinetune,
        Recipe::NoTurnaround,
        Recipe::NoRestarts,
    ];

    /// The ablations: the default with one beyond-thesis step off each, and with the
    /// pose reward (the reward source's alternative) on.
    pub const ABLATIONS: [Recipe; 5] = [
        Recipe::NoSarsa,
        Recipe::PoseReward,
        Recipe::NoFinetune,
        Recipe::NoTurnaround,
        Recipe::NoRestarts,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Recipe::Default => "default",
            Recipe::Thesis => "thesis",
            Recipe::NoSarsa => "no-sarsa",
            Recipe::PoseReward => "pose-reward",
            Recipe::NoFinetune => "no-finetune",
            Recipe::NoTurnaround => "no-turnaround",
            Recipe::NoRestarts => "no-restarts",
        }
    }

    /// The inverse of [`Recipe::name`].
    pub fn parse(name: &str) -> Option<Recipe> {
        Recipe::ALL.into_iter().find(|r| r.name() == name)
    }

    /// The driver this recipe's tables are driven with, unless another is asked for:
    /// the thesis's switching for the thesis's recipe (its tables alone, as §4.1
    /// drives them), the default driver for every other.
    pub fn driving(self) -> Driving {
        match self {
            Recipe::Thesis => Driving::Thesis,
            _ => Driving::Default,
        }
    }

    /// The recipe's configuration.
    pub fn config(self) -> PipelineConfig {
        let d = PipelineConfig::default();
        match self {
            Recipe::Default => d,
            Recipe::Thesis => PipelineConfig::thesis(),
            Recipe::NoSarsa => PipelineConfig {
                corridor: CorridorConfig {
                    learner: Learner::R,
                    ..d.corridor
                },
                ..d
            },
            Recipe::PoseReward => PipelineConfig {
                corridor: CorridorConfig {
                    reward: RewardSource::Pose,
                    ..d.corridor
                },
                ..d
            },
            Recipe::NoFinetune => PipelineConfig {
                finetune_steps: 0,
                ..d
            },
            Recipe::NoTurnaround => PipelineConfig {
                deadend_steps: 0,
                ..d
            },
            Recipe::NoRestarts => PipelineConfig {
                corridor: CorridorConfig {
                    checkpoints: 0,
                    ..d.corridor
                },
                corridor_restarts: 1,
                finetune_restarts: 1,
                deadend_restarts: 1,
                restarts: 1,
                ..d
            },
        }
    }
}

impl PipelineConfig {
    /// The thesis's recipe as written (§3.3–3.5): R-learning (Alg. 4, α 0.2, β 0.05,
    /// ε-greedy 0.1) for [`THESIS_STEPS`] in the corridor, the reward from the state reward
    /// table (§3.4.1), a collision learned like any other step (the supervisor's teleport
    /// follows), the final table kept (no checkpoint selection); Alg. 5 and mirror symmetry
    /// give the forward, right and left tables, and nothing is trained beyond the corridor.
    /// The forward table turns round in dead ends: the turnaround table is a copy of it.
    pub fn thesis() -> PipelineConfig {
        PipelineConfig {
            corridor: CorridorConfig {
                steps: THESIS_STEPS,
                learner: Learner::R,
                reward: RewardSource::StateTable,
                collision_reward: None,
                checkpoints: 0,
                ..CorridorConfig::default()
            },
            corridor_restarts: 1,
            finetune_steps: 0,
            finetune_restarts: 1,
            finetune_forward: ForwardTuning::Off,
            deadend_steps: 0,
            deadend_restarts: 1,
            restarts: 1,
            ensemble: false,
            score_driver: Recipe::Thesis.driving().config(),
            ..PipelineConfig::default()
        }
    }
}

/// The default fine-tuning mazes (phase 1), comma-separated paths from the repository's
/// root: mazes made for training, which no evaluation uses.
pub const FINETUNE_MAZES: &str = "mazes/training/junctions.json,mazes/training/random-1.json";

/// The default dead-end mazes (phase 2), as [`FINETUNE_MAZES`].
pub const DEADEND_MAZES: &str = "mazes/training/stubs.json,mazes/training/random-3.json";

/// The mazes the pipeline learns in; none of them should be an evaluation maze.
#[derive(Clone, Copy)]
pub struct PipelineMazes<'a> {
    /// The straight corridor of Fig. 3.5 (corridor learning, convergence validation).
    pub corridor: &'a Maze,
    /// Phase 1 (corners and doors); the defaults: `mazes/training/junctions.json` and
    /// `random-1.json` (generated from a seed no evaluation draws).
    pub finetune: &'a [Maze],
    /// Phase 2 (dead ends); the defaults: `mazes/training/stubs.json` (one- to three-cell
    /// dead ends, stubs past corners) and `random-3.json`.
    pub dead_ends: &'a [Maze],
}

/// Where the pipeline is, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Corridor learning, this many steps done (of the first run).
    Corridor(u64),
    /// Alg. 5 and phase 1 started.
    Finetune,
    /// Phase 2 started.
    DeadEnds,
}

/// Everything one training produced.
pub struct Trained {
    /// The four tables, with their metadata set.
    pub skills: Skills,
    /// The state reward table of §3.4.1.
    pub rewards: RewardTable,
    /// The chosen corridor run (its table before Alg. 5, learning curve, ρ).
    pub run: CorridorRun,
    /// What `report.json` holds: configuration, restarts and their scores, table sizes.
    pub report: Value,
}

/// Runs the pipeline: [`PipelineConfig::restarts`] whole trainings in parallel, run `k`
/// on seed `seed + k·1 000 003` (run 0 on `seed` itself), the best on fresh trials in the
/// training mazes kept ([`training_score`]). `progress` follows run 0 and is called from
/// worker threads.
///
/// When the score's driver never runs the turnaround table
/// ([`DriverConfig::runs_turnaround_table`]: the default's half turn), phase 2 cannot
/// change the choice, and it runs once, on the chosen training, with that training's
/// seed: the same tables as when every training runs it, for a fraction of the time.
/// With [`PipelineConfig::ensemble`], the mean of the trainings' tables is judged beside
/// them and kept (with the best training's record) when it scores at least as well; phase
/// 2 then runs on the mean.
///
/// # Errors
/// A corridor maze without a straight corridor ([`SkillsError::NoCorridor`]).
pub fn train_pipeline(
    mazes: PipelineMazes<'_>,
    cfg: &PipelineConfig,
    seed: u64,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<Trained, SkillsError> {
    cfg.check()?;
    let n = cfg.restarts.max(1);
    let seeds: Vec<u64> = (0..n as u64).map(|k| run_seed(seed, k)).collect();
    let quiet = |_: Stage| {};
    let defer_dead_ends = n > 1 && !cfg.score_driver.runs_turnaround_table();
    let mut runs: Vec<Trained> = seeds
        .par_iter()
        .enumerate()
        .map(|(k, &s)| {
            let progress = if k == 0 { progress } else { &quiet };
            let mut t = train_once(mazes, cfg, s, progress)?;
            if !defer_dead_ends {
                tune_dead_ends(&mut t, mazes, cfg, s, progress);
            }
            Ok(t)
        })
        .collect::<Result<_, SkillsError>>()?;
    let score_seed = score_seed(seed);
    // A single run is kept unscored (its report lists no scores).
    let scores: Vec<f32> = if n > 1 {
        runs.par_iter()
            .map(|t| training_score(&t.skills, mazes, score_seed, cfg.score_driver))
            .collect()
    } else {
        Vec::new()
    };
    let chosen = best_index(&scores);
    let mean = (cfg.ensemble && n > 1)
        .then(|| Skills::mean(&runs.iter().map(|t| &t.skills).collect::<Vec<_>>()))
        .flatten();
    let mut best = runs.swap_remove(chosen);
    let mut ensemble_report = Value::Null;
    let mut kept_mean = false;
    if let Some(mean) = mean {
        // The best training's record (corridor run, ρ, report) goes with the mean.
        let score = training_score(&mean, mazes, score_seed, cfg.score_driver);
        kept_mean = score >= scores[chosen];
        if kept_mean {
            best.skills = mean;
        }
        ensemble_report = json!({"score": score, "kept": kept_mean});
    }
    if defer_dead_ends {
        tune_dead_ends(&mut best, mazes, cfg, seeds[chosen], progress);
    }
    label(&mut best, cfg, seeds[chosen], kept_mean.then_some(n));
    best.report["restarts"] = json!({"seeds": seeds, "scores": scores, "chosen": chosen, "ensemble": ensemble_report, "trials_per_action": TRAINING_SCORE_TRIALS});
    best.report["seed"] = json!(seed);
    Ok(best)
}

/// The seed of [`train_pipeline`]'s whole training `k` from `seed`: `seed + k·1 000 003`
/// (run 0 on `seed` itself).
pub fn run_seed(seed: u64, k: u64) -> u64 {
    seed.wrapping_add(k.wrapping_mul(1_000_003))
}

/// The seed of the trials [`train_pipeline`] judges the whole trainings of `seed` on: one
/// for all of them, none of theirs.
pub fn score_seed(seed: u64) -> u64 {
    seed.wrapping_mul(2_654_435_761).wrapping_add(13)
}

/// Trials per door action, leg and dead end in each training maze for [`training_score`].
pub const TRAINING_SCORE_TRIALS: usize = 100;

/// How well a set of tables does in the mazes it was trained in (fine-tuning and
/// dead-end mazes, each once): successful door trials, whole legs and turnarounds,
/// [`TRAINING_SCORE_TRIALS`] of each, driven by `driver` (the turnaround table on), plus the
/// corridor's convergence trials weighted as one door trial per door action and maze.
/// Never an evaluation maze: this chooses between whole trainings.
pub fn training_score(
    s: &Skills,
    mazes: PipelineMazes<'_>,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let mut ms: Vec<&Maze> = Vec::new();
    for m in mazes.finetune.iter().chain(mazes.dead_ends) {
        if !ms.iter().any(|o| o.source() == m.source()) {
            ms.push(m);
        }
    }
    let ms: Vec<Maze> = ms.into_iter().cloned().collect();
    validation_score(s, &ms, mazes.corridor, TRAINING_SCORE_TRIALS, seed, driver)
}

/// One whole training from `seed` up to phase 2 ([`tune_dead_ends`]), its tables not yet
/// labelled ([`label`]).
fn train_once(
    mazes: PipelineMazes<'_>,
    cfg: &PipelineConfig,
    seed: u64,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<Trained, SkillsError> {
    let corridor = mazes.corridor;
    let rewards = RewardTable::fill(&RewardTableConfig::default());
    let ccfg = &cfg.corridor;
    let validation_seed = seed.wrapping_mul(7919).wrapping_add(100_000);
    // Independent corridor runs in parallel; run 0 reports progress.
    let n = cfg.corridor_restarts.max(1);
    let mut runs: Vec<Result<CorridorRun, SkillsError>> = (0..n)
        .into_par_iter()
        .map(|r| {
            let s = seed.wrapping_add(1000 * r as u64);
            let mut report = |k: u64| {
                if r == 0 {
                    progress(Stage::Corridor(k));
                }
            };
            train_corridor(corridor, &rewards, ccfg, s, &mut report, &|t| {
                converge_score(t, corridor, validation_seed)
            })
        })
        .collect();
    let corridor_scores: Vec<f32> = runs
        .iter()
        .map(|r| {
            r.as_ref().ok().map_or(f32::NEG_INFINITY, |run| {
                converge_score(&run.table, corridor, validation_seed ^ 0x5eed)
            })
        })
        .collect();
    let chosen = best_index(&corridor_scores);
    let run = runs.swap_remove(chosen)?;
    progress(Stage::Finetune);
    let is_corridor = |s: usize| rewards.filled.get(s).copied().unwrap_or(false);
    let tr = transform(&run.table, &is_corridor, &TransformConfig::default());
    let mut skills = Skills::from_forward_right(tr.forward, tr.right);
    let names = |ms: &[Maze]| ms.iter().map(|m| m.name.clone()).collect::<Vec<_>>();
    let mut ft = json!(null);
    if cfg.finetune_steps > 0 {
        let ms = mazes.finetune;
        // The turnaround table is tuned only in phase 2; until then the forward table
        // turns round in dead ends, as in the thesis. (With an untuned turnaround in
        // place, this phase's choice among restarts would follow that table's quirks
        // rather than the quality of the door tables it is choosing.)
        let driver = DriverConfig {
            dead_end_hold: u32::MAX,
            ..DriverConfig::thesis()
        };
        let fcfg = FinetuneConfig {
            steps: cfg.finetune_steps,
            forward: cfg.finetune_forward != ForwardTuning::Off,
            forward_all: cfg.finetune_forward == ForwardTuning::All,
            max_heading: cfg.finetune_max_heading_deg.to_radians(),
            dead_ends: false,
            driver,
            ..FinetuneConfig::default()
        };
        let vseed = seed.wrapping_mul(104_729).wrapping_add(7);
        let final_seed = vseed.wrapping_add(1);
        let (best, mut report) = best_restart(
            &skills,
            cfg.finetune_restarts,
            &|s, r| {
                finetune(
                    s,
                    ms,
                    &is_corridor,
                    &fcfg,
                    run.rho_median,
                    seed.wrapping_add(4 + r),
                    &mut |_| {},
                    &|t| validation_score(t, ms, corridor, 30, vseed, driver),
                )
            },
            // Re-scored on more, fresh trials.
            &|s| validation_score(s, ms, corridor, 100, final_seed, driver),
        );
        skills = best;
        report["mazes"] = json!(names(ms));
        report["validation_trials"] = json!(100 * 3 * ms.len());
        ft = report;
    }
    // The turnaround table starts as the forward table after the door fine-tuning.
    skills.turnaround = skills.forward.clone();
    let mut report = json!({
        "seed": seed,
        "learner": ccfg.learner.name(),
        "reward_source": ccfg.reward.name(),
        "steps": ccfg.steps,
        "alpha": ccfg.alpha, "beta": ccfg.beta, "epsilon": ccfg.epsilon,
        "reward_table": {
            "filled_states": rewards.filled_count(),
            "corridor_states": rewards.corridor_states,
            "dead_end_states": rewards.dead_end_states,
            "dead_end_poses_skipped": rewards.dead_end_poses_skipped,
            "of": STATES,
        },
        "corridor_restarts": {"chosen": chosen, "validation_scores": corridor_scores},
        "rho": run.rho,
        "rho_median": run.rho_median,
        "resets": {"centre": run.centre_resets, "collision": run.collision_resets, "timeout": run.timeout_resets},
        "best_checkpoint": run.best_checkpoint.map(|(s, v)| json!({"step": s, "score": v})),
        "alg5": {"poses": tr.poses, "right_rows": tr.right_rows, "forward_rows": tr.forward_rows},
        "finetune_forward": cfg.finetune_forward.name(),
        "finetune": ft,
        "dead_end_finetune": null,
        "touched": {"forward": skills.forward.touched_count(), "left": skills.left.touched_count(), "right": skills.right.touched_count(),
                    "turnaround": skills.turnaround.touched_count()},
    });
    // The corridor reward's beyond-thesis terms, recorded when switched on.
    for (key, v) in [
        ("progress_reward", ccfg.progress_reward),
        ("centre_band_m", ccfg.centre_band_m),
    ] {
        if v != 0.0 {
            report[key] = json!(v);
        }
    }
    // Phase 1's start headings, recorded when not the default's.
    if cfg.finetune_max_heading_deg != PipelineConfig::default().finetune_max_heading_deg {
        report["finetune_max_heading_deg"] = json!(cfg.finetune_max_heading_deg);
    }
    Ok(Trained {
        skills,
        rewards,
        run,
        report,
    })
}

/// Phase 2 of the training from `seed`: the turnaround table, a copy of the forward table,
/// fine-tuned at the dead ends (restarts in parallel, the best on turnaround and
/// convergence trials kept); its report goes into `report.json`'s `dead_end_finetune`.
fn tune_dead_ends(
    t: &mut Trained,
    mazes: PipelineMazes<'_>,
    cfg: &PipelineConfig,
    seed: u64,
    progress: &(dyn Fn(Stage) + Sync),
) {
    if cfg.deadend_steps == 0 {
        return;
    }
    progress(Stage::DeadEnds);
    let (corridor, ms) = (mazes.corridor, mazes.dead_ends);
    let rewards = &t.rewards;
    let is_corridor = |s: usize| rewards.filled.get(s).copied().unwrap_or(false);
    let fcfg = FinetuneConfig {
        steps: cfg.deadend_steps,
        alpha: cfg.deadend_alpha,
        dead_end_epsilon: cfg.deadend_epsilon,
        junctions: false,
        dead_ends: true,
        ..FinetuneConfig::default()
    };
    let vseed = seed.wrapping_mul(15_485_863).wrapping_add(11);
    let training_doors = DoorsConfig {
        driver: DriverConfig::thesis(),
        ..DoorsConfig::default()
    };
    // Successful turnarounds plus the convergence trials, weighted as `trials` trials.
    let score = |t: &Skills, trials: usize, vs: u64| -> f32 {
        let turns: usize = ms
            .iter()
            .filter_map(|m| dead_ends(t, m, &training_doors, 0..trials, vs).ok())
            .map(|t| t.trials - t.fails)
            .sum();
        let conv = converge(&t.forward, corridor, &ConvergeConfig::default(), vs)
            .map_or(0, |r| r.converged());
        turns as f32 + conv as f32 * trials as f32 / 48.0
    };
    let rho = t.run.rho_median;
    let (best, mut report) = best_restart(
        &t.skills,
        cfg.deadend_restarts,
        &|s, r| {
            finetune(
                s,
                ms,
                &is_corridor,
                &fcfg,
                rho,
                seed.wrapping_add(40 + r),
                &mut |_| {},
                &|t| score(t, cfg.deadend_validation_trials, vseed),
            )
        },
        &|s| score(s, 100, vseed.wrapping_add(1)),
    );
    report["mazes"] = json!(ms.iter().map(|m| m.name.clone()).collect::<Vec<_>>());
    t.skills = best;
    t.report["dead_end_finetune"] = report;
    t.report["touched"]["turnaround"] = json!(t.skills.turnaround.touched_count());
}

/// Writes each table's metadata: its skill, ρ, the corridor learner and the seed of the
/// training that made it, and for the mean of `mean_of` trainings, that.
fn label(t: &mut Trained, cfg: &PipelineConfig, seed: u64, mean_of: Option<usize>) {
    let rho = t.run.rho_median;
    for skill in Skill::ALL {
        let table = t.skills.table_mut(skill);
        table.set_meta("name", skill.name());
        table.set_meta("rho", format!("{rho}"));
        table.set_meta("learner", cfg.corridor.learner.name());
        table.set_meta("seed", format!("{seed}"));
        table.set_meta("discretizer", "table-3.2");
        if let Some(n) = mean_of {
            table.set_meta("ensemble", format!("mean of {n} trainings"));
        }
    }
}

/// Phase 1 validation: successful door trials, whole legs (through every corner and
/// dead end to the next landmark) and dead-end turnarounds in the fine-tuning mazes plus,
/// so that door rows are not bought with corridor quality, the convergence trials
/// (weighted as one door trial per door action and maze each).
pub fn validation_score(
    s: &Skills,
    mazes: &[Maze],
    corridor: &Maze,
    trials: usize,
    seed: u64,
    driver: DriverConfig,
) -> f32 {
    let doors = doors_score(s, mazes, trials, seed, driver);
    let legs = legs_score(s, mazes, trials, seed, driver);
    let turns: usize = mazes
        .iter()
        .filter_map(|m| {
            dead_ends(
                s,
                m,
                &DoorsConfig {
                    driver,
                    ..DoorsConfig::default()
                },
                0..trials,
                seed,
            )
            .ok()
        })
        .map(|t| t.trials - t.fails)
        .sum();
    let conv = converge(&s.forward, corridor, &ConvergeConfig::default(), seed)
        .map_or(0, |r| r.converged());
    doors + legs + turns as f32 + (conv * 3 * mazes.len()) as f32 * trials as f32 / 48.0
}

/// Independent fine-tuning restarts from `initial`, in parallel: restart `r` runs
/// `tune(tables, r)` (which keeps its own best validation checkpoint), then every restart
/// and `initial` itself are scored by `final_score`. Returns the best — `initial` unless a
/// restart beats it — and a report of each restart and the choice.
fn best_restart(
    initial: &Skills,
    restarts: usize,
    tune: &(dyn Fn(&mut Skills, u64) -> FinetuneReport + Sync),
    final_score: &(dyn Fn(&Skills) -> f32 + Sync),
) -> (Skills, Value) {
    let runs: Vec<(Skills, FinetuneReport)> = (0..restarts.max(1) as u64)
        .into_par_iter()
        .map(|r| {
            let mut s = initial.clone();
            let rep = tune(&mut s, r);
            (s, rep)
        })
        .collect();
    let scored: Vec<f32> = runs.par_iter().map(|(s, _)| final_score(s)).collect();
    let best_i = best_index(&scored);
    let best_score = scored[best_i];
    let initial_score = final_score(initial);
    let reports: Vec<Value> = runs
        .iter()
        .zip(&scored)
        .map(|((_, rep), score)| {
            json!({"steps": rep.steps, "episodes": rep.episodes, "successes": rep.successes,
                   "collisions": rep.collisions, "wrong_way": rep.wrong_way,
                   "best_checkpoint": rep.best_checkpoint.map(|(s, v)| json!({"step": s, "score": v})),
                   "final_score": score})
        })
        .collect();
    let report = json!({"restarts": reports, "chosen": best_i, "initial_score": initial_score, "best_score": best_score});
    let best = match runs.into_iter().nth(best_i) {
        Some((s, _)) if best_score > initial_score => s,
        _ => initial.clone(),
    };
    (best, report)
}

/// The index of the highest score, the first one on ties (0 for an empty slice): how the
/// pipeline chooses among its trainings and restarts (the `trainings` probe chooses so too).
pub fn best_index(scores: &[f32]) -> usize {
    (0..scores.len()).fold(0, |b, i| if scores[i] > scores[b] { i } else { b })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_index_takes_the_first_of_equal_scores() {
        let check =
            |scores: &[f32], want: usize| assert_eq!(best_index(scores), want, "{scores:?}");
        check(&[], 0);
        check(&[1.0], 0);
        check(&[1.0, 3.0, 3.0], 1);
        check(&[f32::NEG_INFINITY, 2.0, 1.0], 1);
        check(&[5.0, 2.0, 5.0], 0);
    }

    #[test]
    fn recipes_round_trip_and_the_thesis_trains_nothing_beyond_the_corridor() {
        for r in Recipe::ALL {
            assert_eq!(Recipe::parse(r.name()), Some(r));
        }
        // 17 500 h of 64 ms steps.
        assert_eq!(THESIS_STEPS as f64 * 0.064, 17_500.0 * 3_600.0);
        let t = Recipe::Thesis.config();
        assert_eq!(
            (
                t.corridor.learner,
                t.corridor.reward,
                t.corridor.collision_reward
            ),
            (Learner::R, RewardSource::StateTable, None)
        );
        assert_eq!((t.finetune_steps, t.deadend_steps), (0, 0));
        // One run of everything, judged (were it ever) by the thesis's switching.
        assert_eq!((t.corridor_restarts, t.restarts), (1, 1));
        assert_eq!(t.score_driver, DriverConfig::thesis());
        // Each ablation differs from the default.
        for r in Recipe::ABLATIONS {
            assert_ne!(r.config(), PipelineConfig::default(), "{}", r.name());
        }
    }

    #[test]
    fn forward_tuning_names_round_trip() {
        for t in [
            ForwardTuning::Off,
            ForwardTuning::DoorRows,
            ForwardTuning::All,
        ] {
            assert_eq!(ForwardTuning::parse(t.name()), Some(t));
        }
        assert_eq!(ForwardTuning::parse("door_rows"), None);
    }

    #[test]
    fn phase_one_start_headings_default_to_the_finetune_default_and_are_range_checked() {
        let d = PipelineConfig::default();
        // At its default the switch starts phase 1 as `FinetuneConfig` always did.
        assert_eq!(
            d.finetune_max_heading_deg.to_radians(),
            FinetuneConfig::default().max_heading
        );
        let with = |deg| PipelineConfig {
            finetune_max_heading_deg: deg,
            ..PipelineConfig::default()
        };
        assert!(with(40.0).check().is_ok());
        for bad in [-1.0, 90.5, f32::NAN] {
            let e = with(bad).check().expect_err("out of range");
            assert!(e.to_string().contains("finetune_max_heading_deg"), "{e}");
        }
    }
}
