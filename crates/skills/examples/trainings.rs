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
//! figures owe to the draw of its trials).

use std::path::Path;

use maze::Maze;
use rayon::prelude::*;
use serde_json::json;
use skills::Skills;
use skills::eval::{EvalConfig, Protocol};
use skills::pipeline::{
    DEADEND_MAZES, FINETUNE_MAZES, PipelineConfig, PipelineMazes, TRAINING_SCORE_TRIALS, run_seed,
    score_seed, train_pipeline, training_score, validation_score,
};
use skills::study::{MazeGroup, evaluate_groups, random_mazes};

fn fail(e: &dyn std::fmt::Display) -> ! {
    eprintln!("trainings: {e}");
    std::process::exit(1)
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
    let cfg = PipelineConfig {
        restarts: 1,
        deadend_steps: 0,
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
    if let Ok(list) = std::env::var("ENSEMBLE") {
        let ks: Vec<u64> = list
            .split(',')
            .map(|k| {
                k.parse()
                    .unwrap_or_else(|_| fail(&format!("ENSEMBLE={list}: {k} is not a training")))
            })
            .collect();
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
