//! Seed spread of the default experiment, as the markdown table docs/gridworld.md shows:
//! `cargo run --release -p gridworld --example seeds [episodes] [epsilon] [initial_q]`.
//! Over seeds 1–20, for the four built-in grids and `mazes/gridworld/room.json`, with each
//! goal backup (Alg. 3 as written, then the terminal reading): the optimal ratio's mean
//! and min, how many seeds reach 0.9, the mean excess moves; a grid on which some seed
//! misses a cell or caps an episode says so in its row.

use gridworld::{Config, Experiment, GoalUpdate, Grid, builtin, builtin_names, evaluate};

const SEEDS: u64 = 20;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let episodes = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(500);
    let epsilon = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(0.1);
    let initial_q = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0.0);
    let mut grids: Vec<(String, Grid)> = builtin_names()
        .iter()
        .filter_map(|&n| Some((n.to_string(), builtin(n)?)))
        .collect();
    let room = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../mazes/gridworld/room.json"
    );
    match Grid::load(room) {
        Ok(g) => grids.push(("room".into(), g)),
        Err(e) => eprintln!("seeds: room left out: {e}"),
    }
    println!("| grid | goal backup | mean | min | seeds ≥ 0.9 | mean excess moves |");
    println!("|---|---|---|---|---|---|");
    for (goal_update, backup) in [
        (GoalUpdate::Row, "row (default)"),
        (GoalUpdate::Terminal, "terminal"),
    ] {
        for (name, grid) in &grids {
            let (mut ratios, mut excess, mut missed, mut capped) = (Vec::new(), 0.0, 0, 0);
            for seed in 1..=SEEDS {
                let config = Config {
                    seed,
                    episodes,
                    epsilon,
                    initial_q,
                    goal_update,
                    ..Config::default()
                };
                let mut e = Experiment::new(grid.clone(), config);
                e.run();
                let ev = evaluate(grid, e.table());
                ratios.push(ev.optimal_ratio);
                excess += ev.mean_excess_steps;
                missed += usize::from(!ev.reached_all);
                capped += e.capped_episodes();
            }
            let n = ratios.len() as f64;
            let mean = ratios.iter().sum::<f64>() / n;
            let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
            let good = ratios.iter().filter(|&&r| r >= 0.9).count();
            let note = match (missed, capped) {
                (0, 0) => String::new(),
                _ => format!(" ({missed} seeds miss a cell, {capped} episodes capped)"),
            };
            println!(
                "| {name} | {backup} | {} | {} | {good} of {SEEDS}{note} | {:.2} |",
                short(mean),
                short(min),
                excess / n
            );
        }
    }
}

/// Three decimals, a whole 1 written `1`.
fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "1.000" { "1".into() } else { s }
}
