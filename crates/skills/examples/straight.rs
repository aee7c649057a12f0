//! Probe: does the corridor table drive *along* a straight corridor? Trains the default
//! recipe's corridor table for seeds 1–10 (the corridor phase only, as
//! `hrlnav skills train` does before fine-tuning), derives the forward table by Alg. 5,
//! and drives it greedily 2.4 m down `mazes/corridor.json` from 2 cm off the centre line
//! and 0.1 rad off its axis, three noise seeds each. Action F covers that in about 59 s;
//! a table whose centred state prefers a turning action weaves and takes 73–100 s.
//!
//! ```text
//! cargo run --release -p skills --example straight -- [--centre-band M] [--progress-reward R] [--state-table]
//! ```
//!
//! It prints one Markdown table row: the reward, the two beyond-thesis terms, how many
//! seeds' tables choose F in the centred state, and each seed's mean time for the 2.4 m
//! (`scripts/straight.sh` prints the header and runs the variants).

use maze::{Cell, Maze};
use rayon::prelude::*;
use sim::{EpuckConfig, Pose, Sim};
use skills::Action;
use skills::corridor::{RewardSource, train_corridor};
use skills::discretize;
use skills::eval::converge_score;
use skills::pipeline::PipelineConfig;
use skills::reward::{RewardTable, RewardTableConfig};
use skills::transform::{TransformConfig, transform};

/// Control steps of 64 ms before a drive is given up.
const MAX_STEPS: u32 = 3000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| -> f32 {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .map_or(0.0, |v| v.parse().expect("a number after the flag"))
    };
    let mut cfg = PipelineConfig::default().corridor;
    cfg.centre_band_m = value("--centre-band");
    cfg.progress_reward = value("--progress-reward");
    if args.iter().any(|a| a == "--state-table") {
        cfg.reward = RewardSource::StateTable;
    }
    let maze =
        Maze::load(std::path::Path::new("mazes/corridor.json")).expect("mazes/corridor.json");
    let rewards = RewardTable::fill(&RewardTableConfig::default());
    let is_corridor = |s: usize| rewards.filled.get(s).copied().unwrap_or(false);
    let (cx, cy) = maze.cell_center(Cell::new(2, 1));
    // The IR state of a robot on the centre line, along the axis, without noise.
    let centred = {
        let mut s = Sim::new(&maze, EpuckConfig::default(), 1).expect("checked");
        s.set_pose(Pose::new(cx, cy, 0.0))
            .expect("the corridor's cell (2, 1) is open");
        discretize::state(&s.true_distances())
    };
    let rows: Vec<(f32, bool)> = (1..=10u64)
        .into_par_iter()
        .map(|seed| {
            // The validation seed of `skills::pipeline` for its first corridor run.
            let vseed = seed.wrapping_mul(7919).wrapping_add(100_000);
            let run = train_corridor(&maze, &rewards, &cfg, seed, &mut |_| {}, &|t| {
                converge_score(t, &maze, vseed)
            })
            .expect("a corridor to train in");
            let forward = transform(&run.table, &is_corridor, &TransformConfig::default()).forward;
            let mut total_s = 0.0;
            for noise in 1..=3u64 {
                let mut s = Sim::new(&maze, EpuckConfig::default(), noise).expect("checked");
                s.set_pose(Pose::new(cx, cy + 0.02, 0.1)).expect("open");
                let mut steps = 0;
                while s.pose().x < cx + 2.4 && steps < MAX_STEPS {
                    let state = discretize::state(s.readings());
                    let (l, r) = Action::from_index(forward.best_action(state)).wheel_speeds();
                    s.step(l, r);
                    steps += 1;
                }
                total_s += steps as f32 * 0.064;
            }
            (
                total_s / 3.0,
                forward.best_action(centred) == Action::F.index(),
            )
        })
        .collect();
    let reward = match cfg.reward {
        RewardSource::Pose => "pose",
        RewardSource::StateTable => "state table",
    };
    let times: Vec<String> = rows.iter().map(|r| format!("{:.0}", r.0)).collect();
    println!(
        "| {reward} | {} | {} | {} of 10 | {} |",
        cfg.centre_band_m,
        cfg.progress_reward,
        rows.iter().filter(|r| r.1).count(),
        times.join(" · ")
    );
}
