//! The shipped tables in `web/tables` load and drive: a short evaluation on the
//! low-level maze (convergence trials and a few trials per door action), whole legs
//! through corners (low-level maze) and dead-ends (maze 2), and dead-end turnarounds
//! (maze 2, and the stubs next to junctions of `mazes/stubs.json`, which no training
//! uses).

use std::path::PathBuf;

use maze::{Exit, Maze};
use skills::Skills;
use skills::eval::{
    ConvergeConfig, DoorsConfig, LegsConfig, converge, dead_ends, doors, leg_specs, legs,
};

/// What these tests ask of the shipped tables: that they work, with a margin below the worst
/// seed of the default recipe's seed study (docs/low-level.md), not the project's quality
/// bar of 0.5 %. Tables trained wrongly or saved into the wrong file fail by far.
const MIN_CONVERGED: usize = 36;

/// The most of `trials` that may fail: 15 %, rounded down, at least one.
fn allowed_fails(trials: usize) -> usize {
    (trials * 15 / 100).max(1)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn shipped_tables_converge_and_take_doors() {
    let skills = Skills::load(&root().join("web/tables"))
        .expect("web/tables holds the forward, left, right and turnaround tables");
    let corridor = Maze::load(&root().join("mazes/corridor.json")).expect("corridor maze");
    let conv = converge(&skills.forward, &corridor, &ConvergeConfig::default(), 3)
        .expect("convergence trials");
    assert_eq!(conv.trials.len(), 48);
    assert!(
        conv.converged() >= MIN_CONVERGED,
        "converged {} of 48",
        conv.converged()
    );
    assert!(
        conv.mean_abs_offset_m() <= 0.015,
        "mean offset {}",
        conv.mean_abs_offset_m()
    );
    let maze = Maze::load(&root().join("mazes/lowlevel.json")).expect("low-level maze");
    let cfg = DoorsConfig {
        trials: 20,
        ..DoorsConfig::default()
    };
    for exit in [Exit::Forward, Exit::Left, Exit::Right] {
        let s = doors(&skills, &maze, exit, &cfg, 0..20, 5).expect("door trials");
        assert_eq!(s.trials, 20);
        assert!(
            s.fails <= allowed_fails(s.trials),
            "{}: {} of 20 failed",
            exit.name(),
            s.fails
        );
        assert_eq!(s.collisions, 0, "{}", exit.name());
    }
}

#[test]
fn shipped_tables_drive_whole_legs_and_turn_round_in_dead_ends() {
    let skills = Skills::load(&root().join("web/tables")).expect("tables");
    for (name, min_dead_end_legs) in [("lowlevel", 0), ("maze2", 6)] {
        let maze = Maze::load(&root().join(format!("mazes/{name}.json"))).expect("maze");
        let n = leg_specs(&maze).len();
        let s = legs(&skills, &maze, &LegsConfig::default(), 0..n, 9).expect("leg trials");
        assert_eq!(s.trials, n);
        assert!(
            s.dead_end_trials >= min_dead_end_legs,
            "{name}: {} legs through a dead-end",
            s.dead_end_trials
        );
        assert!(
            s.fails <= allowed_fails(n),
            "{name}: {} of {n} legs failed ({s:?})",
            s.fails
        );
        assert_eq!(s.collisions, 0, "{name}");
    }
    let maze2 = Maze::load(&root().join("mazes/maze2.json")).expect("maze 2");
    let t = dead_ends(&skills, &maze2, &DoorsConfig::default(), 0..12, 4).expect("turnarounds");
    assert_eq!(t.trials, 12);
    assert!(
        t.fails <= allowed_fails(t.trials),
        "{} of 12 dead-end turnarounds failed",
        t.fails
    );
    let stubs = Maze::load(&root().join("mazes/stubs.json")).expect("stubs");
    let t = dead_ends(&skills, &stubs, &DoorsConfig::default(), 0..14, 4).expect("turnarounds");
    assert_eq!(t.trials, 14);
    assert!(
        t.fails <= allowed_fails(t.trials),
        "{} of 14 turnarounds in stubs failed",
        t.fails
    );
    assert_eq!(t.collisions, 0);
}

#[test]
fn turnaround_learning_kept_its_mirror_images_in_step() {
    // The turnaround table starts as a copy of the forward table; every entry the
    // dead-end fine-tuning wrote, it wrote in mirror image too.
    let skills = Skills::load(&root().join("web/tables")).expect("tables");
    let (t, f) = (&skills.turnaround, &skills.forward);
    let mut tuned = 0;
    for s in t.touched_states() {
        let ms = skills::discretize::mirror_state(s);
        for a in 0..skills::ACTIONS {
            if t.get(s, a) != f.get(s, a) {
                tuned += 1;
                assert_eq!(
                    t.get(s, a),
                    t.get(ms, skills::action::mirror_action(a)),
                    "state {s}, action {a}"
                );
            }
        }
    }
    assert!(tuned > 100, "only {tuned} entries tuned in dead ends");
}

#[test]
fn left_table_is_the_mirror_of_the_right_one() {
    let skills = Skills::load(&root().join("web/tables")).expect("tables");
    for s in skills.right.touched_states().step_by(13) {
        let ms = skills::discretize::mirror_state(s);
        for a in 0..skills::ACTIONS {
            assert_eq!(
                skills.right.get(s, a),
                skills.left.get(ms, skills::action::mirror_action(a))
            );
        }
    }
}
