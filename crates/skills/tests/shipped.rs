//! The shipped tables in `web/tables` load and drive: a short evaluation on the
//! low-level maze (convergence trials and a few trials per door action).

use std::path::PathBuf;

use maze::{Exit, Maze};
use skills::Skills;
use skills::eval::{ConvergeConfig, DoorsConfig, converge, doors};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn shipped_tables_converge_and_take_doors() {
    let skills = Skills::load(&root().join("web/tables")).expect("web/tables holds forward, left and right tables");
    let corridor = Maze::load(&root().join("mazes/corridor.json")).expect("corridor maze");
    let conv = converge(&skills.forward, &corridor, &ConvergeConfig::default(), 3).expect("convergence trials");
    assert_eq!(conv.trials.len(), 48);
    assert!(conv.converged() >= 46, "converged {} of 48", conv.converged());
    assert!(conv.mean_abs_offset_m() <= 0.015, "mean offset {}", conv.mean_abs_offset_m());
    let maze = Maze::load(&root().join("mazes/lowlevel.json")).expect("low-level maze");
    let cfg = DoorsConfig { laps: 20, ..DoorsConfig::default() };
    for exit in [Exit::Forward, Exit::Left, Exit::Right] {
        let s = doors(&skills, &maze, exit, &cfg, 0..20, 5).expect("door trials");
        assert_eq!(s.trials, 20);
        assert!(s.fails <= 1, "{}: {} of 20 failed", exit.name(), s.fails);
        assert_eq!(s.collisions, 0, "{}", exit.name());
    }
}

#[test]
fn left_table_is_the_mirror_of_the_right_one() {
    let skills = Skills::load(&root().join("web/tables")).expect("tables");
    for s in skills.right.touched_states().step_by(13) {
        let ms = skills::discretize::mirror_state(s);
        for a in 0..skills::ACTIONS {
            assert_eq!(skills.right.get(s, a), skills.left.get(ms, skills::action::mirror_action(a)));
        }
    }
}
