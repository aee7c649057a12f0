//! Seed spread of the default experiment on the four mazes:
//! `cargo run --release -p gridworld --example seeds [episodes] [epsilon] [initial_q] [row|terminal]`.
//! Prints, per maze, over seeds 1–20: how many seeds reach the goal from every cell, the
//! optimal ratio's min, median, mean and max, how many seeds reach 0.9, capped episodes
//! and the time of one run.

use gridworld::{Config, Experiment, GoalUpdate, builtin, builtin_names, evaluate};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let episodes = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(500);
    let epsilon = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(0.1);
    let initial_q = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0.0);
    let goal_update = args
        .get(4)
        .and_then(|a| GoalUpdate::parse(a))
        .unwrap_or_default();
    for name in builtin_names() {
        let grid = builtin(name).expect("builtin maze");
        let (mut ratios, mut all, mut capped, mut ms) = (Vec::new(), 0, 0, 0.0);
        for seed in 1..=20 {
            let config = Config {
                seed,
                episodes,
                epsilon,
                initial_q,
                goal_update,
                ..Config::default()
            };
            let t = std::time::Instant::now();
            let mut e = Experiment::new(grid.clone(), config);
            e.run();
            ms += t.elapsed().as_secs_f64() * 1e3;
            let ev = evaluate(&grid, e.table());
            ratios.push(ev.optimal_ratio);
            all += ev.reached_all as usize;
            capped += e.capped_episodes();
        }
        ratios.sort_by(f64::total_cmp);
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        let good = ratios.iter().filter(|&&r| r >= 0.9).count();
        println!(
            "maze {name}: reached_all {all}/20, optimal_ratio min {:.3} median {:.3} mean {mean:.3} max {:.3}, ≥ 0.9 in {good}/20, capped {capped}, {:.2} ms/run",
            ratios[0],
            ratios[10],
            ratios[19],
            ms / 20.0
        );
    }
}
