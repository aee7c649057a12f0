//! A seed study: one recipe trained from every seed of a list and each training evaluated
//! on the same mazes, by one driver or several, with the figures per seed, their mean and
//! their worst (`hrlnav skills study`). Seeds run in parallel over rayon's threads; each seed's
//! training and evaluation are those of `hrlnav skills train` and `hrlnav skills eval`.

use std::time::Instant;

use maze::Maze;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::SkillsError;
use crate::driver::DriverConfig;
use crate::eval::{EvalConfig, EvalReport, Protocol, evaluate};
use crate::pipeline::{PipelineConfig, PipelineMazes, train_pipeline};

/// `n` random valid mazes (`maze::random`, lattice pitch 3) of `w × h` lattice nodes,
/// drawn from seeds no training uses (`1 000 003 · seed + 7 919 · k`).
pub fn random_mazes(n: usize, seed: u64, w: i32, h: i32) -> Option<Vec<Maze>> {
    (0..n as u64)
        .map(|k| {
            let s = seed.wrapping_mul(1_000_003).wrapping_add(7_919 * k);
            maze::random::generate_from(s, w, h, 3).map(|(_, m)| m)
        })
        .collect()
}

/// One group of evaluation mazes, evaluated together (figures summed over its mazes).
#[derive(Clone, Debug)]
pub struct MazeGroup {
    /// The group's name in the report (`lowlevel`, `maze2`, `random`, `dead-ends`).
    pub name: String,
    /// Its mazes.
    pub mazes: Vec<Maze>,
}

/// The figures of one seed.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SeedFigures {
    /// The seed.
    pub seed: u64,
    /// Wall-clock seconds of the training (on a machine shared by the other seeds).
    pub train_seconds: f32,
    /// Convergence trials converged (of 48), the first group's corridor evaluation.
    pub converged: usize,
    /// The worst door fail rate per group and protocol, with the group's name.
    pub worst_door_rate: f32,
    /// Whole legs failed over every group, as a rate.
    pub legs_fail_rate: f32,
    /// Dead-end turnarounds failed over every group, as a rate.
    pub dead_end_fail_rate: f32,
    /// Collisions over every group's trials.
    pub collisions: u64,
    /// The full evaluation of each group.
    pub groups: Vec<(String, EvalReport)>,
}

/// The figures a seed's training is held to: every Fig. 3.11 start converged, no
/// collision, and at most these fail rates (each door action per group and protocol; the
/// legs and the turnarounds over every group).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    /// Door actions failed, per action, group and protocol.
    pub door_rate: f64,
    /// Whole legs failed.
    pub leg_rate: f64,
    /// Dead-end turnarounds failed.
    pub turnaround_rate: f64,
}

impl Bar {
    /// What the default recipe must reach on every seed (docs/low-level.md, "The default
    /// recipe over seeds"): doors and legs at most 0.5 % failed, turnarounds at most 1 %.
    pub const TARGET: Bar = Bar {
        door_rate: 0.005,
        leg_rate: 0.005,
        turnaround_rate: 0.01,
    };
}

impl SeedFigures {
    /// The Fig. 3.11 starts run (the first group's convergence trials, which `converged`
    /// counts from).
    pub fn starts(&self) -> usize {
        self.groups.first().map_or(0, |(_, r)| r.converge.trials)
    }

    /// Every convergence trial converged, no collision, and each fail rate within `bar`.
    pub fn within(&self, bar: &Bar) -> bool {
        self.converged == self.starts()
            && self.collisions == 0
            && f64::from(self.worst_door_rate) <= bar.door_rate
            && f64::from(self.legs_fail_rate) <= bar.leg_rate
            && f64::from(self.dead_end_fail_rate) <= bar.turnaround_rate
    }
}

/// Mean and worst of one figure over the seeds.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Spread {
    /// The mean over the seeds.
    pub mean: f64,
    /// The worst seed's value (the largest failure, the fewest converged).
    pub worst: f64,
}

impl Spread {
    fn of(values: &[f64], higher_is_worse: bool) -> Spread {
        let n = values.len().max(1) as f64;
        let mean = values.iter().sum::<f64>() / n;
        let worst = if higher_is_worse {
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        } else {
            values.iter().copied().fold(f64::INFINITY, f64::min)
        };
        Spread {
            mean,
            worst: if values.is_empty() { 0.0 } else { worst },
        }
    }
}

/// Mean and worst over the seeds.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct StudySummary {
    /// Converged trials of 48.
    pub converged: Spread,
    /// The worst door fail rate.
    pub worst_door_rate: Spread,
    /// Legs failed.
    pub legs_fail_rate: Spread,
    /// Turnarounds failed.
    pub dead_end_fail_rate: Spread,
    /// Collisions.
    pub collisions: Spread,
    /// Training seconds.
    pub train_seconds: Spread,
}

/// A whole study.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StudyReport {
    /// The recipe's name.
    pub recipe: String,
    /// Options given on top of the recipe, as typed (`--centre-band 0.01`); empty for the
    /// recipe as it is. [`study`] leaves it empty for its caller, which knows them.
    #[serde(default)]
    pub options: Vec<String>,
    /// The driver of the evaluation ([`crate::Driving::name`]); a report saved before it
    /// was recorded was driven by what is now the `thesis` driver (the default then had
    /// no beyond-thesis rule).
    #[serde(default = "thesis_driver")]
    pub driver: String,
    /// Door actions per action and maze, legs and turnarounds at least as many.
    pub per_action: usize,
    /// Corridor training steps of 64 ms per seed (absent in a report saved before it was
    /// recorded).
    #[serde(default)]
    pub corridor_steps: Option<u64>,
    /// Every seed.
    pub seeds: Vec<SeedFigures>,
    /// The seeds whose figures are within [`Bar::TARGET`], in the order of `seeds`
    /// (empty in a report saved before it was recorded).
    #[serde(default)]
    pub within_target: Vec<u64>,
    /// Mean and worst.
    pub summary: StudySummary,
}

/// How a study evaluates each training.
#[derive(Clone, Copy, Debug)]
pub struct StudyEval<'a> {
    /// Door actions per action, maze and protocol; legs and turnarounds at least as many.
    pub per_action: usize,
    /// The drivers every training is evaluated with, each with its name: one report per
    /// driver, from the same trainings (training keeps its own driver,
    /// [`DriverConfig::thesis`]).
    pub drivers: &'a [(&'a str, DriverConfig)],
}

/// Trains `cfg` from each of `seeds` in the training mazes and evaluates every training on
/// `groups` (convergence in `mazes.corridor`) with both protocols, once with each of
/// `eval.drivers`: one report per driver, in their order. `progress` is called with a
/// seed when it is done.
///
/// # Errors
/// A training or evaluation error of any seed.
pub fn study(
    recipe: &str,
    cfg: &PipelineConfig,
    mazes: PipelineMazes<'_>,
    groups: &[MazeGroup],
    seeds: &[u64],
    eval: StudyEval<'_>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<StudyReport>, SkillsError> {
    let per_action = eval.per_action;
    // Per seed, one row per driver.
    let rows: Vec<Vec<SeedFigures>> = seeds
        .par_iter()
        .map(|&seed| -> Result<Vec<SeedFigures>, SkillsError> {
            let t0 = Instant::now();
            let trained = train_pipeline(mazes, cfg, seed, &|_| {})?;
            let train_seconds = t0.elapsed().as_secs_f32();
            let rows = eval
                .drivers
                .iter()
                .map(|&(_, driver)| {
                    let ecfg = EvalConfig {
                        per_action,
                        protocol: Protocol::Both,
                        seed,
                        driver,
                    };
                    Ok(SeedFigures {
                        train_seconds,
                        ..evaluate_groups(&trained.skills, mazes.corridor, groups, &ecfg)?
                    })
                })
                .collect::<Result<_, SkillsError>>()?;
            progress(seed);
            Ok(rows)
        })
        .collect::<Result<_, _>>()?;
    Ok(eval
        .drivers
        .iter()
        .enumerate()
        .map(|(k, &(name, _))| {
            let rows: Vec<SeedFigures> = rows.iter().map(|r| r[k].clone()).collect();
            report(recipe, name, cfg, per_action, rows)
        })
        .collect())
}

/// The report of one driver's rows.
fn report(
    recipe: &str,
    driver: &str,
    cfg: &PipelineConfig,
    per_action: usize,
    rows: Vec<SeedFigures>,
) -> StudyReport {
    let col = |f: &dyn Fn(&SeedFigures) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let summary = StudySummary {
        converged: Spread::of(&col(&|r| r.converged as f64), false),
        worst_door_rate: Spread::of(&col(&|r| r.worst_door_rate as f64), true),
        legs_fail_rate: Spread::of(&col(&|r| r.legs_fail_rate as f64), true),
        dead_end_fail_rate: Spread::of(&col(&|r| r.dead_end_fail_rate as f64), true),
        collisions: Spread::of(&col(&|r| r.collisions as f64), true),
        train_seconds: Spread::of(&col(&|r| r.train_seconds as f64), true),
    };
    StudyReport {
        recipe: recipe.to_string(),
        options: Vec::new(),
        driver: driver.to_string(),
        per_action,
        corridor_steps: Some(cfg.corridor.steps),
        within_target: rows
            .iter()
            .filter(|r| r.within(&Bar::TARGET))
            .map(|r| r.seed)
            .collect(),
        seeds: rows,
        summary,
    }
}

fn thesis_driver() -> String {
    crate::Driving::Thesis.name().to_string()
}

/// One set of tables evaluated on `groups` (convergence in `corridor`) as a study
/// evaluates each seed's training: the figures of the seed `cfg.seed`, its training time 0.
///
/// # Errors
/// An evaluation error of any group.
pub fn evaluate_groups(
    skills: &crate::Skills,
    corridor: &Maze,
    groups: &[MazeGroup],
    cfg: &EvalConfig,
) -> Result<SeedFigures, SkillsError> {
    let reports: Vec<(String, EvalReport)> = groups
        .par_iter()
        .map(|g| evaluate(skills, corridor, &g.mazes, cfg).map(|r| (g.name.clone(), r)))
        .collect::<Result<_, _>>()?;
    Ok(figures(cfg.seed, reports))
}

fn figures(seed: u64, groups: Vec<(String, EvalReport)>) -> SeedFigures {
    let mut legs = crate::eval::TrialStats::default();
    let mut turns = crate::eval::TrialStats::default();
    for (_, r) in &groups {
        legs.merge(&r.legs);
        turns.merge(&r.dead_ends);
    }
    SeedFigures {
        seed,
        train_seconds: 0.0,
        converged: groups.first().map_or(0, |(_, r)| r.converge.converged),
        worst_door_rate: groups
            .iter()
            .map(|(_, r)| r.worst_door_rate())
            .fold(0.0, f32::max),
        legs_fail_rate: legs.rate(),
        dead_end_fail_rate: turns.rate(),
        // Convergence runs once per group on the same seed: counted once.
        collisions: groups
            .iter()
            .enumerate()
            .map(|(k, (_, r))| r.collisions - if k > 0 { r.converge.collisions } else { 0 })
            .sum(),
        groups,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seed_is_within_the_target_only_when_every_figure_is() {
        let at_bar = SeedFigures {
            seed: 1,
            train_seconds: 0.0,
            converged: 0,
            // 1 of 200 doors, 1 of 200 legs, 2 of 200 turnarounds: exactly at the bar.
            worst_door_rate: 1.0 / 200.0,
            legs_fail_rate: 1.0 / 200.0,
            dead_end_fail_rate: 2.0 / 200.0,
            collisions: 0,
            groups: Vec::new(),
        };
        assert!(at_bar.within(&Bar::TARGET));
        let past: [fn(&mut SeedFigures); 5] = [
            |f| f.worst_door_rate = 2.0 / 200.0,
            |f| f.legs_fail_rate = 2.0 / 200.0,
            |f| f.dead_end_fail_rate = 3.0 / 200.0,
            |f| f.collisions = 1,
            // Converged must equal the starts run (none here).
            |f| f.converged = 1,
        ];
        for (k, nudge) in past.iter().enumerate() {
            let mut f = at_bar.clone();
            nudge(&mut f);
            assert!(!f.within(&Bar::TARGET), "figure {k} past the bar");
        }
    }
}
