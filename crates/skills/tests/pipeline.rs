//! The training pipeline on a tiny budget: whole-training restarts are chosen by their
//! training score, and one seed gives the same tables twice (the pipeline's invariant).

use std::path::PathBuf;

use maze::Maze;
use skills::corridor::CorridorConfig;
use skills::pipeline::{PipelineConfig, PipelineMazes, train_pipeline};

fn load(name: &str) -> Maze {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    Maze::load(&root.join(format!("mazes/{name}.json"))).expect("maze")
}

#[test]
fn restarts_keep_the_best_training_score_and_repeat_bit_for_bit() {
    let corridor = load("corridor");
    let finetune = [load("tmaze")];
    let dead_ends = [load("corridor")];
    let mazes = PipelineMazes {
        corridor: &corridor,
        finetune: &finetune,
        dead_ends: &dead_ends,
    };
    let d = PipelineConfig::default();
    let cfg = PipelineConfig {
        corridor: CorridorConfig {
            steps: 40_000,
            checkpoints: 2,
            ..d.corridor
        },
        finetune_steps: 4_000,
        finetune_restarts: 1,
        deadend_steps: 4_000,
        deadend_restarts: 1,
        deadend_validation_trials: 2,
        restarts: 2,
        ..d
    };
    let a = train_pipeline(mazes, &cfg, 5, &|_| {}).expect("trains");
    let r = &a.report["restarts"];
    let seeds: Vec<u64> = r["seeds"]
        .as_array()
        .expect("seeds")
        .iter()
        .filter_map(|s| s.as_u64())
        .collect();
    assert_eq!(seeds, [5, 5 + 1_000_003]);
    let scores: Vec<f64> = r["scores"]
        .as_array()
        .expect("scores")
        .iter()
        .filter_map(|s| s.as_f64())
        .collect();
    assert_eq!(scores.len(), 2);
    let chosen = r["chosen"].as_u64().expect("chosen") as usize;
    assert!(
        scores.iter().all(|&s| s <= scores[chosen]),
        "chose {chosen} of {scores:?}"
    );
    assert_eq!(a.report["seed"], 5);
    let b = train_pipeline(mazes, &cfg, 5, &|_| {}).expect("trains");
    for (x, y) in [
        (&a.skills.forward, &b.skills.forward),
        (&a.skills.left, &b.skills.left),
        (&a.skills.turnaround, &b.skills.turnaround),
    ] {
        assert!(x.values() == y.values(), "a second run differs");
    }
}
