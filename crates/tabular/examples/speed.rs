//! Throughput of ε-greedy selection plus an R-learning update on a 46 656 × 9 table
//! (the low level's size), with random state transitions: `cargo run --release -p
//! tabular --example speed`.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use tabular::{RLearning, Selection, Table, select};

fn main() {
    let mut t = Table::new(46_656, 9);
    let mut learner = RLearning {
        alpha: 0.5,
        beta: 0.01,
        rho: 0.0,
    };
    let mut rng = Pcg32::seed_from_u64(1);
    let steps = 20_000_000u32;
    let mut x = 0usize;
    let start = std::time::Instant::now();
    for _ in 0..steps {
        let c = select(&t, x, Selection::EpsilonGreedy { epsilon: 0.1 }, &mut rng);
        let y = rng.random_range(0..46_656);
        let r = (y % 7) as f32 - 3.0;
        learner.update(&mut t, x, c.action, r, y, c.exploratory);
        x = y;
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{steps} select+update steps in {secs:.2} s = {:.1} ns/step (ρ = {}, touched {})",
        secs * 1e9 / steps as f64,
        learner.rho,
        t.touched_count()
    );
}
