//! The pipeline's configuration is range-checked before any training: every field out
//! of range is refused with its name, range and value, and no work is done.

use skills::corridor::CorridorConfig;
use skills::pipeline::PipelineConfig;

#[track_caller]
fn check(cfg: PipelineConfig, expect: &str) {
    match cfg.check() {
        Ok(()) => assert_eq!(expect, "", "accepted"),
        Err(e) => assert_eq!(e.to_string(), expect),
    }
}

#[test]
fn pipeline_configs_out_of_range_are_refused_naming_the_field() {
    let d = PipelineConfig::default();
    check(d.clone(), "");
    let corridor = |c: CorridorConfig| PipelineConfig {
        corridor: c,
        ..d.clone()
    };
    check(
        corridor(CorridorConfig {
            alpha: f32::NAN,
            ..d.corridor
        }),
        "alpha must be in (0, 1], got NaN",
    );
    check(
        corridor(CorridorConfig {
            beta: 2.0,
            ..d.corridor
        }),
        "beta must be in (0, 1], got 2",
    );
    check(
        corridor(CorridorConfig {
            epsilon: f32::INFINITY,
            ..d.corridor
        }),
        "epsilon must be in [0, 1], got inf",
    );
    check(
        corridor(CorridorConfig {
            learner: skills::corridor::Learner::Sarsa { gamma: -1.0 },
            ..d.corridor
        }),
        "gamma must be in [0, 1], got -1",
    );
    check(
        corridor(CorridorConfig {
            centre_band_m: 0.5,
            ..d.corridor
        }),
        "centre_band_m must be in [0, 0.15], got 0.5",
    );
    check(
        corridor(CorridorConfig {
            progress_reward: f32::NAN,
            ..d.corridor
        }),
        "progress_reward must be in [-1000000, 1000000], got NaN",
    );
    check(
        corridor(CorridorConfig {
            steps: u64::MAX,
            ..d.corridor
        }),
        "steps must be in 1 ..= 1000000000, got 18446744073709551615",
    );
    check(
        PipelineConfig {
            restarts: usize::MAX,
            ..d.clone()
        },
        &format!("restarts must be in 1 ..= 64, got {}", usize::MAX),
    );
    check(
        PipelineConfig {
            corridor_restarts: 1_000_000_000,
            ..d.clone()
        },
        "corridor_restarts must be in 1 ..= 64, got 1000000000",
    );
    check(
        PipelineConfig {
            deadend_alpha: 0.0,
            ..d.clone()
        },
        "deadend_alpha must be in (0, 1], got 0",
    );
}
