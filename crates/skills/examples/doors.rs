//! Development probe: Alg. 5 from a corridor table, then door trials.
use std::path::Path;
use std::time::Instant;

use maze::Exit;
use skills::eval::{DoorsConfig, doors};
use skills::transform::{TransformConfig, transform};
use skills::{RewardTable, RewardTableConfig, Skills};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let corridor = tabular::Table::read_file(&args[1]).expect("table");
    let maze = maze::Maze::load(Path::new(args.get(2).map(String::as_str).unwrap_or("mazes/lowlevel.json"))).expect("maze");
    let laps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let rt = RewardTable::fill(&RewardTableConfig::default());
    let corridor_states: Vec<bool> = {
        // states produced by corridor poses: approximated by filled states.
        rt.filled.clone()
    };
    let t = Instant::now();
    let tr = transform(&corridor, &|s| corridor_states[s], &TransformConfig::default());
    println!("alg5: {} poses, right rows {}, forward rows {} in {:?}", tr.poses, tr.right_rows, tr.forward_rows, t.elapsed());
    let mut skills = Skills::from_forward_right(tr.forward, tr.right);
    let ft_steps: u64 = std::env::var("FT").ok().and_then(|v| v.parse().ok()).unwrap_or(0);
    if ft_steps > 0 {
        let names = std::env::var("TRAIN").unwrap_or("mazes/maze1.json,mazes/tmaze.json".into());
        let mazes: Vec<maze::Maze> = names.split(',').map(|n| maze::Maze::load(Path::new(n)).expect("train maze")).collect();
        let env = |k: &str, d: f32| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
        let cfg = skills::finetune::FinetuneConfig { steps: ft_steps, alpha: env("FA", 0.1), epsilon: env("FE", 0.1), forward: env("FF", 0.0) > 0.5, forward_all: env("FF", 0.0) > 1.5, epsilon_end: env("FEE", 0.0), beta: env("FB", 0.01), ..Default::default() };
        let t = Instant::now();
        let rho0 = env("RHO", 0.0);
        let rep = skills::finetune::finetune(&mut skills, &mazes, &|s| corridor_states[s], &|s| corridor_states[s], &cfg, rho0, 5, &mut |_| {}, &|s| skills::eval::doors_score(s, &mazes, 30, 99));
        println!("finetune: {:?} in {:?}", rep, t.elapsed());
    }
    for exit in [Exit::Forward, Exit::Left, Exit::Right] {
        let st = doors(&skills, &maze, exit, &DoorsConfig { laps, ..DoorsConfig::default() }, 0..laps, 11).expect("doors");
        println!("{}: {}/{} fails (coll {}, wrong {}, timeout {}) mean {:.1}s", exit.name(), st.fails, st.trials, st.collisions, st.wrong_way, st.timeouts, st.mean_time_s);
    }
    if let Some(out) = args.get(4) {
        skills.save(Path::new(out)).expect("save");
    }
}
