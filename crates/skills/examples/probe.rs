//! Development probe: trains the corridor table and prints convergence figures.
use std::path::Path;
use std::time::Instant;

use skills::{CorridorConfig, RewardSource, RewardTable, RewardTableConfig, train_corridor};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5_000_000);
    let source = if args.get(2).map(String::as_str) == Some("pose") { RewardSource::Pose } else { RewardSource::StateTable };
    let alpha: f32 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.2);
    let eps: f32 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let seed: u64 = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(1);
    let maze = maze::Maze::load(Path::new("mazes/corridor.json")).expect("maze");
    let t = Instant::now();
    let rt = RewardTable::fill(&RewardTableConfig::default());
    println!("reward table: filled {} (corridor {}, dead-end {}, skipped {}) in {:?}", rt.filled_count(), rt.corridor_states, rt.dead_end_states, rt.dead_end_poses_skipped, t.elapsed());
    let env = |k: &str, d: f32| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let cfg = CorridorConfig { steps, reward: source, alpha, epsilon: eps, beta: env("BETA", 0.05), hold_steps: env("HOLD", 50.0) as u32, checkpoints: env("CK", 0.0) as u32, mirror: env("MIRROR", 1.0) > 0.5, ..CorridorConfig::default() };
    let t = Instant::now();
    let run = train_corridor(&maze, &rt, &cfg, seed, &mut |_| {}, &|t| skills::eval::converge_score(t, &maze, 1000)).expect("train");
    println!("best {:?}", run.best_checkpoint);
    println!("trained {} steps in {:?}: rho {} centre {} coll {} timeout {}", steps, t.elapsed(), run.rho, run.centre_resets, run.collision_resets, run.timeout_resets);
    for p in run.curve.iter().step_by(run.curve.len().max(10) / 10) {
        println!("  step {} rho {:.2} reward {:.2} offset {:.4} coll {}", p.step, p.rho, p.mean_reward, p.mean_abs_offset_m, p.collisions);
    }
    let rep = skills::eval::converge(&run.table, &maze, &skills::eval::ConvergeConfig::default(), 7).expect("eval");
    println!("converge {}/48 max travel {:.3} mean offset {:.4} collisions {}", rep.converged(), rep.max_travel_m(), rep.mean_abs_offset_m(), rep.collisions());
    for t in &rep.trials { if t.travel_m.is_none() { print!("({:.0}cm,{:.0}°) ", t.offset_m*100.0, t.heading.to_degrees()); } }
    println!();
    if let Some(out) = args.get(6) {
        run.table.write_file(out, tabular::Format::Sparse).expect("write");
    }
}
