//! Probe: dead-end turnaround trials in a maze, and a trace of the first failure
//! (`cargo run --release -p skills --example deadend -- mazes/corridor.json web/tables 50`).

use maze::Maze;
use skills::Skills;
use skills::eval::{DoorsConfig, dead_ends};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let maze = Maze::load(std::path::Path::new(&args[1])).expect("maze");
    let skills = Skills::load(std::path::Path::new(&args[2])).expect("tables");
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(50);
    let s = dead_ends(&skills, &maze, &DoorsConfig::default(), 0..n, 1).expect("trials");
    println!("{s:?}");
    if let Some(k) = std::env::var("TRACE").ok().and_then(|v| v.parse::<usize>().ok()) {
        let cells = skills::eval::dead_end_cells(&maze);
        let (c, out) = cells[k % cells.len()];
        let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), 7);
        let f = skills::frame::Frame::through(&maze, c.step(out), out.opposite());
        sim.set_pose(f.world(skills::frame::Local { x: 0.01, along: 0.0, theta: 0.05 })).expect("pose");
        let mut d = skills::Driver::new(&skills, &maze);
        d.begin(&sim, maze::Exit::Forward);
        for i in 0..600 {
            let lv = skills::discretize::levels(sim.readings());
            let st = skills::discretize::state_of_levels(&lv);
            let a = skills.forward.best_action(st);
            let l = f.local(sim.pose());
            if i % 4 == 0 {
                println!("{i:4} along={:.3} x={:.3} th={:4.0}° lv={lv:?} a={:?} {:?} coll={}", l.along, l.x, l.theta.to_degrees(), skills::Action::from_index(a), d.mode(), sim.collisions());
            }
            d.tick(&mut sim);
        }
    }
}

#[allow(dead_code)]
fn unused() {}
