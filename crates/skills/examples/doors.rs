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
    let skills = Skills::from_forward_right(tr.forward, tr.right);
    for exit in [Exit::Forward, Exit::Left, Exit::Right] {
        let st = doors(&skills, &maze, exit, &DoorsConfig { laps, ..DoorsConfig::default() }, 0..laps, 11).expect("doors");
        println!("{}: {}/{} fails (coll {}, wrong {}, timeout {}) mean {:.1}s", exit.name(), st.fails, st.trials, st.collisions, st.wrong_way, st.timeouts, st.mean_time_s);
    }
    if let Some(out) = args.get(4) {
        skills.save(Path::new(out)).expect("save");
    }
}
