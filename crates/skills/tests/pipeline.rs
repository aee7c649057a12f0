//! The training pipeline on a tiny budget: whole-training restarts are chosen by their
//! training score, one seed gives the same tables twice (the pipeline's invariant), and
//! the chosen training is its own seed's lone training, phase 2 included.

use std::path::PathBuf;

use maze::Maze;
use skills::corridor::CorridorConfig;
use skills::pipeline::{PipelineConfig, PipelineMazes, train_pipeline};

fn load(name: &str) -> Maze {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    Maze::load(&root.join(format!("mazes/{name}.json"))).expect("maze")
}

/// The corridor and one fine-tuning and one dead-end maze, owned for [`PipelineMazes`].
struct Fixture {
    corridor: Maze,
    finetune: [Maze; 1],
    dead_ends: [Maze; 1],
}

impl Fixture {
    fn new(finetune: &str, dead_ends: &str) -> Fixture {
        Fixture {
            corridor: load("corridor"),
            finetune: [load(finetune)],
            dead_ends: [load(dead_ends)],
        }
    }

    fn mazes(&self) -> PipelineMazes<'_> {
        PipelineMazes {
            corridor: &self.corridor,
            finetune: &self.finetune,
            dead_ends: &self.dead_ends,
        }
    }
}

/// Two whole trainings on a tiny budget, the choice driven by the default driver.
fn tiny() -> PipelineConfig {
    let d = PipelineConfig::default();
    PipelineConfig {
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
    }
}

#[test]
fn restarts_keep_the_best_training_score_and_repeat_bit_for_bit() {
    let fixture = Fixture::new("tmaze", "corridor");
    let mazes = fixture.mazes();
    let cfg = tiny();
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

/// The default driver never runs the turnaround table, so the pipeline tunes it only for
/// the chosen training; the tables must be those that training gives on its own.
#[test]
fn the_chosen_training_is_its_seeds_lone_training_phase_2_included() {
    let fixture = Fixture::new("tmaze", "deadends");
    let mazes = fixture.mazes();
    let cfg = tiny();
    assert!(!cfg.score_driver.runs_turnaround_table());
    let best = train_pipeline(mazes, &cfg, 9, &|_| {}).expect("trains");
    let r = &best.report["restarts"];
    let chosen = r["chosen"].as_u64().expect("chosen") as usize;
    // Seed 9 chooses its second training; with the first, a phase 2 run on the
    // pipeline's own seed would pass unnoticed.
    assert_eq!(
        chosen, 1,
        "pick a seed whose choice is not its first training"
    );
    let seed = r["seeds"][chosen].as_u64().expect("seed");
    let lone = PipelineConfig { restarts: 1, ..cfg };
    let alone = train_pipeline(mazes, &lone, seed, &|_| {}).expect("trains");
    assert!(
        best.report["dead_end_finetune"]["restarts"].is_array(),
        "phase 2 did not run on the chosen training: {}",
        best.report["dead_end_finetune"]
    );
    for (name, x, y) in [
        ("forward", &best.skills.forward, &alone.skills.forward),
        ("left", &best.skills.left, &alone.skills.left),
        ("right", &best.skills.right, &alone.skills.right),
        (
            "turnaround",
            &best.skills.turnaround,
            &alone.skills.turnaround,
        ),
    ] {
        assert!(x.values() == y.values(), "the {name} table differs");
        assert_eq!(
            x.meta_value("seed"),
            Some(seed.to_string().as_str()),
            "{name}"
        );
    }
    assert_eq!(
        best.report["dead_end_finetune"], alone.report["dead_end_finetune"],
        "phase 2's report"
    );
}

/// With the ensemble on, the mean of the trainings is judged beside them: kept, its
/// forward, left and right tables are the mean of the lone trainings' (phase 2 changes
/// only the turnaround table), and its score is at least the best training's.
#[test]
fn the_ensemble_is_the_mean_of_the_lone_trainings_when_it_scores_best() {
    let fixture = Fixture::new("tmaze", "deadends");
    let mazes = fixture.mazes();
    let cfg = PipelineConfig {
        ensemble: true,
        ..tiny()
    };
    let best = train_pipeline(mazes, &cfg, 3, &|_| {}).expect("trains");
    let r = &best.report["restarts"];
    let best_training = r["scores"]
        .as_array()
        .expect("scores")
        .iter()
        .filter_map(|s| s.as_f64())
        .fold(f64::NEG_INFINITY, f64::max);
    let score = r["ensemble"]["score"]
        .as_f64()
        .expect("the ensemble's score");
    assert_eq!(
        r["ensemble"]["kept"],
        score >= best_training,
        "kept exactly when it scores at least the best training: {r}"
    );
    assert_eq!(
        r["ensemble"]["kept"], true,
        "pick a seed whose mean is kept: {r}"
    );
    let lone = PipelineConfig {
        restarts: 1,
        ..cfg.clone()
    };
    let alone: Vec<skills::Skills> = r["seeds"]
        .as_array()
        .expect("seeds")
        .iter()
        .map(|s| {
            let s = s.as_u64().expect("seed");
            train_pipeline(mazes, &lone, s, &|_| {})
                .expect("trains")
                .skills
        })
        .collect();
    let mean = skills::Skills::mean(&alone.iter().collect::<Vec<_>>()).expect("two sets");
    for (name, x, y) in [
        ("forward", &best.skills.forward, &mean.forward),
        ("left", &best.skills.left, &mean.left),
        ("right", &best.skills.right, &mean.right),
    ] {
        assert!(x.values() == y.values(), "the {name} table is not the mean");
    }
}
