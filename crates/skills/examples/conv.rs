//! Development probe: per-trial convergence figures of a forward table.
use std::path::Path;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let p = Path::new(&args[1]); let t = tabular::Table::read_file(if p.is_dir() { p.join("forward.table") } else { p.to_path_buf() }).expect("table");
    let maze = maze::Maze::load(Path::new("mazes/corridor.json")).expect("maze");
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let r = skills::eval::converge(&t, &maze, &skills::eval::ConvergeConfig::default(), seed).expect("conv");
    for tr in &r.trials {
        println!("{:5.1} cm {:5.0}° travel {:?} off {:.4} coll {}", tr.offset_m * 100.0, tr.heading.to_degrees(), tr.travel_m, tr.mean_abs_offset_m, tr.collisions);
    }
    println!("converged {}", r.converged());
}
