//! Probe: every whole training a pipeline run chooses among, each evaluated as the seed
//! study evaluates the chosen one — to judge the judge (`pipeline::training_score`) on
//! evidence (`cargo run --release -p skills --example trainings -- SEED [N] > out.jsonl`).
//!
//! Training `k` of seed `S` is the lone training of seed `S + k·1 000 003` (the pipeline's
//! run `k`), phase 2 left out: the default driver never runs the turnaround table, so it
//! changes nothing evaluated here. Each training prints one JSON line: its judge score
//! (seed `S`'s score seed, as the pipeline scores it), its figures in the training mazes
//! (each its own group, both protocols, the judge's trials per action and seed) and its
//! figures in the study's groups (`lowlevel`, `maze2`, dead-ends, 20 random mazes of seed
//! 1; 200 per action, seed `S`). With `TABLES=DIR` set, training `k`'s tables are saved
//! in `DIR/S-k` too, for `skills eval` or the door probes. With `RESCORE=TRIALS` as well,
//! nothing is trained: the saved tables of `DIR/S-k` are scored again, as the judge scores
//! them but on `TRIALS` fresh trials per door action, leg and dead end (a judge of more
//! resolution), one JSON line each; `JUDGE_MAZES=PATH,…` scores them in those mazes
//! instead of the training mazes. With `TABLES=DIR` and `REEVAL=1`, nothing is trained
//! either: the saved tables are judged and evaluated as above (a change to the driver
//! measured on the same trainings without training them again). With `TABLES=DIR` and
//! `ENSEMBLE=k,…`, the listed trainings' saved tables are averaged into one set
//! (`Skills::mean`), judged and evaluated as one training, one JSON line. `EVAL_SEED=E`
//! draws the study groups' trials from seed `E` instead of `S` (how much a training's
//! figures owe to the draw of its trials). With `TABLES=DIR` and `DRAWS=E,…`, nothing is
//! trained: each saved training is judged and evaluated on the study's groups once per
//! draw seed `E`, and its line gives, per draw, whether it is within every bar of issue
//! #13 point 4 ([`SeedFigures::within`] of [`Bar::TARGET`]) and, from the failures pooled
//! over the draws, the chance that one more draw is ([`fresh_pass`]); a last line names
//! the training the judge keeps. `MAX_HEADING=DEG` trains phase 1 from starts up to `DEG`
//! off the heading (`--finetune-max-heading`).

use std::path::Path;

use maze::Maze;
use rayon::prelude::*;
use serde_json::json;
use skills::Skills;
use skills::eval::TrialStats;
use skills::eval::{EvalConfig, Protocol};
use skills::pipeline::{
    DEADEND_MAZES, FINETUNE_MAZES, PipelineConfig, PipelineMazes, TRAINING_SCORE_TRIALS,
    best_index, run_seed, score_seed, train_pipeline, training_score, validation_score,
};
use skills::study::{Bar, MazeGroup, SeedFigures, evaluate_groups, random_mazes};

fn fail(e: &dyn std::fmt::Display) -> ! {
    eprintln!("trainings: {e}");
    std::process::exit(1)
}

/// `P(X ≤ k)` for `X ~ Binomial(n, p)`, summed in logs (n is up to thousands).
fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return if k >= n { 1.0 } else { 0.0 };
    }
    let (lp, lq) = (p.ln(), (-p).ln_1p());
    let mut ln_choose = 0.0f64;
    let mut sum = 0.0;
    for i in 0..=k.min(n) {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        sum += (ln_choose + i as f64 * lp + (n - i) as f64 * lq).exp();
    }
    sum.min(1.0)
}

/// The chance that one more draw of the same trials is within the bars, from the failure
/// rates pooled over `draws` (each cell — a group's door action under one protocol, the
/// legs, the turnarounds, the Fig. 3.11 starts — a binomial at its pooled rate, the
/// collisions a Poisson at their mean, all independent).
fn fresh_pass(draws: &[SeedFigures]) -> f64 {
    // A draw's door cells, in the same order for every draw.
    let doors = |f: &SeedFigures| -> Vec<TrialStats> {
        f.groups
            .iter()
            .flat_map(|(_, r)| [r.trials, r.laps_protocol.map(|l| l.doors)])
            .flatten()
            .flat_map(|fig| [fig.forward, fig.left, fig.right])
            .collect()
    };
    let mut cells: Vec<(TrialStats, f64)> = draws
        .first()
        .map_or_else(Vec::new, doors)
        .into_iter()
        .map(|t| (t, Bar::TARGET.door_rate))
        .collect();
    for f in draws.iter().skip(1) {
        for (c, t) in cells.iter_mut().zip(doors(f)) {
            c.0.merge(&t);
        }
    }
    let (mut legs, mut turns) = (TrialStats::default(), TrialStats::default());
    for (_, r) in draws.iter().flat_map(|f| &f.groups) {
        legs.merge(&r.legs);
        turns.merge(&r.dead_ends);
    }
    // The Fig. 3.11 starts that did not converge: a cell that allows none.
    let starts = TrialStats {
        trials: draws.iter().map(SeedFigures::starts).sum(),
        fails: draws
            .iter()
            .map(|f| f.starts().saturating_sub(f.converged))
            .sum(),
        ..TrialStats::default()
    };
    let n = draws.len().max(1);
    cells.extend([
        (legs, Bar::TARGET.leg_rate),
        (turns, Bar::TARGET.turnaround_rate),
        (starts, 0.0),
    ]);
    let collisions = draws.iter().map(|f| f.collisions).sum::<u64>() as f64 / n as f64;
    cells
        .iter()
        .map(|(t, bar)| {
            let per_draw = t.trials / n;
            let allowed = (bar * per_draw as f64 + 1e-9).floor() as usize;
            binomial_cdf(allowed, per_draw, f64::from(t.rate()))
        })
        .product::<f64>()
        * (-collisions).exp()
}

/// The environment variable `name` as a comma-separated list of numbers, each a `what`.
fn env_list(name: &str, what: &str) -> Option<Vec<u64>> {
    let list = std::env::var(name).ok()?;
    let parse = |x: &str| {
        x.parse()
            .unwrap_or_else(|_| fail(&format!("{name}={list}: {x} is not a {what}")))
    };
    Some(list.split(',').map(parse).collect())
}

fn load(p: &str) -> Maze {
    Maze::load(Path::new(p)).unwrap_or_else(|e| fail(&e))
}

fn group(name: &str, paths: &[&str]) -> MazeGroup {
    MazeGroup {
        name: name.to_string(),
        mazes: paths.iter().map(|p| load(p)).collect(),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count = |i: usize, d: u64| -> u64 {
        args.get(i).map_or(d, |s| {
            s.parse()
                .unwrap_or_else(|_| fail(&format!("{s}: not a count")))
        })
    };
    if args.len() < 2 {
        eprintln!("usage: trainings SEED [N]");
        std::process::exit(2);
    }
    let (seed, n) = (count(1, 1), count(2, 8));
    let corridor = load("mazes/corridor.json");
    let finetune: Vec<Maze> = FINETUNE_MAZES.split(',').map(load).collect();
    let dead_ends: Vec<Maze> = DEADEND_MAZES.split(',').map(load).collect();
    let mazes = PipelineMazes {
        corridor: &corridor,
        finetune: &finetune,
        dead_ends: &dead_ends,
    };
    let training_groups: Vec<MazeGroup> = FINETUNE_MAZES
        .split(',')
        .chain(DEADEND_MAZES.split(','))
        .map(|p| group(p, &[p]))
        .collect();
    let mut groups = vec![
        group("lowlevel", &["mazes/lowlevel.json"]),
        group("maze2", &["mazes/maze2.json"]),
        group("dead-ends", &["mazes/stubs.json", "mazes/deadends.json"]),
    ];
    groups.push(MazeGroup {
        name: "random".to_string(),
        mazes: random_mazes(20, 1, 5, 4).unwrap_or_else(|| fail(&"no random maze")),
    });
    let base = PipelineConfig::default();
    let max_heading = std::env::var("MAX_HEADING").map_or(base.finetune_max_heading_deg, |d| {
        d.parse()
            .unwrap_or_else(|_| fail(&format!("MAX_HEADING={d}: not a number of degrees")))
    });
    let cfg = PipelineConfig {
        restarts: 1,
        deadend_steps: 0,
        finetune_max_heading_deg: max_heading,
        ..base.clone()
    };
    let score_seed = score_seed(seed);
    let tables = std::env::var("TABLES").ok();
    let rescore: Option<usize> = std::env::var("RESCORE").ok().map(|t| {
        t.parse()
            .unwrap_or_else(|_| fail(&format!("RESCORE={t}: not a count")))
    });
    let judge_mazes: Vec<Maze> = match std::env::var("JUDGE_MAZES") {
        Ok(paths) => paths.split(',').map(load).collect(),
        Err(_) => finetune.iter().chain(&dead_ends).cloned().collect(),
    };
    let eval_seed: u64 = std::env::var("EVAL_SEED").map_or(seed, |e| {
        e.parse()
            .unwrap_or_else(|_| fail(&format!("EVAL_SEED={e}: not a seed")))
    });
    let saved = |k: u64| -> Skills {
        let dir = tables
            .as_deref()
            .unwrap_or_else(|| fail(&"RESCORE, REEVAL and ENSEMBLE need TABLES"));
        Skills::load(&Path::new(dir).join(format!("{seed}-{k}"))).unwrap_or_else(|e| fail(&e))
    };
    let eval = |skills: &Skills, groups: &[MazeGroup], per_action, seed| {
        let ecfg = EvalConfig {
            per_action,
            protocol: Protocol::Both,
            seed,
            driver: base.score_driver,
        };
        evaluate_groups(skills, &corridor, groups, &ecfg).unwrap_or_else(|e| fail(&e))
    };
    // The judge's score and the study's figures: what every line but RESCORE's reports.
    let judged = |skills: &Skills| {
        let judge = training_score(skills, mazes, score_seed, base.score_driver);
        (judge, eval(skills, &groups, 200, eval_seed))
    };
    if let Some(ks) = env_list("ENSEMBLE", "training") {
        let sets: Vec<Skills> = ks.iter().map(|&k| saved(k)).collect();
        let mean = Skills::mean(&sets.iter().collect::<Vec<_>>())
            .unwrap_or_else(|| fail(&"ENSEMBLE lists no training"));
        let (judge, study) = judged(&mean);
        println!(
            "{}",
            json!({"seed": seed, "k": "mean", "ensemble": ks, "judge": judge, "study": study})
        );
        return;
    }
    if let Some(seeds) = env_list("DRAWS", "seed") {
        let rows: Vec<(u64, f32, f64)> = (0..n)
            .into_par_iter()
            .map(|k| {
                let skills = saved(k);
                let judge = training_score(&skills, mazes, score_seed, base.score_driver);
                let draws: Vec<SeedFigures> = seeds
                    .iter()
                    .map(|&e| eval(&skills, &groups, 200, e))
                    .collect();
                let pass = fresh_pass(&draws);
                let per_draw: Vec<_> = seeds
                    .iter()
                    .zip(&draws)
                    .map(|(e, f)| {
                        json!({"eval_seed": e, "within_bar": f.within(&Bar::TARGET),
                               "worst_door_rate": f.worst_door_rate, "converged": f.converged,
                               "legs_fail_rate": f.legs_fail_rate,
                               "dead_end_fail_rate": f.dead_end_fail_rate,
                               "collisions": f.collisions})
                    })
                    .collect();
                println!(
                    "{}",
                    json!({"seed": seed, "k": k, "judge": judge, "draws": per_draw,
                           "fresh_pass": pass})
                );
                (k, judge, pass)
            })
            .collect();
        let scores: Vec<f32> = rows.iter().map(|r| r.1).collect();
        let best = rows
            .get(best_index(&scores))
            .unwrap_or_else(|| fail(&"no training"));
        println!(
            "{}",
            json!({"seed": seed, "chosen": best.0, "judge": best.1, "fresh_pass": best.2})
        );
        return;
    }
    let reeval = std::env::var("REEVAL").is_ok();
    let lines: Vec<String> = (0..n)
        .into_par_iter()
        .map(|k| {
            let s = run_seed(seed, k);
            if let Some(trials) = rescore {
                let skills = saved(k);
                let score = validation_score(
                    &skills,
                    &judge_mazes,
                    &corridor,
                    trials,
                    score_seed.wrapping_add(1),
                    base.score_driver,
                );
                return json!({"seed": seed, "k": k, "trials": trials, "score": score}).to_string();
            }
            let skills = if reeval {
                saved(k)
            } else {
                let t = train_pipeline(mazes, &cfg, s, &|_| {}).unwrap_or_else(|e| fail(&e));
                if let Some(dir) = &tables {
                    let dir = Path::new(dir).join(format!("{seed}-{k}"));
                    t.skills.save(&dir).unwrap_or_else(|e| fail(&e));
                }
                t.skills
            };
            let (judge, study) = judged(&skills);
            let training = eval(&skills, &training_groups, TRAINING_SCORE_TRIALS, score_seed);
            eprintln!("trainings: seed {seed} training {k} done");
            json!({"seed": seed, "k": k, "training_seed": s, "judge": judge,
                   "training": training, "study": study})
            .to_string()
        })
        .collect();
    for l in lines {
        println!("{l}");
    }
}
