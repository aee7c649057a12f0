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
    let cells = skills::eval::dead_end_cells(&maze);
    for (k, (c, out)) in cells.iter().enumerate() {
        let failed: Vec<usize> = (0..n).filter(|i| i % cells.len() == k).filter(|&i| dead_ends(&skills, &maze, &DoorsConfig::default(), i..i + 1, 1).map_or(true, |t| t.fails > 0)).collect();
        println!("dead end {k} {c} out {out:?}: {} fails {failed:?}", failed.len());
    }
    // MODES=1: the mode and pose each failing trial ends in.
    if std::env::var("MODES").is_ok() {
        use rand::{Rng, SeedableRng};
        let aps = skills::eval::dead_end_approaches(&maze);
        for i in 0..n {
            if dead_ends(&skills, &maze, &DoorsConfig::default(), i..i + 1, 1).map_or(true, |t| t.fails == 0) {
                continue;
            }
            let a = &aps[i % aps.len()];
            let s = 1u64.wrapping_add(i as u64);
            let mut rng = rand_pcg::Pcg32::seed_from_u64(s);
            let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), s ^ 0x7a3d_1b4f_9e21_c5a3);
            let (c0, h0) = a.start();
            let x = rng.random_range(-0.03f32..=0.03);
            let t = rng.random_range(-10f32.to_radians()..=10f32.to_radians());
            sim.set_pose(skills::frame::Frame::through(&maze, c0, h0).world(skills::frame::Local { x, along: 0.0, theta: t })).expect("pose");
            let f = skills::frame::Frame::through(&maze, a.before(), a.out.opposite());
            let mut d = skills::Driver::new(&skills, &maze);
            d.begin(&sim, a.door_exit.unwrap_or(maze::Exit::Forward));
            let mut modes = Vec::new();
            for _ in 0..937 {
                d.tick(&mut sim);
                let m = format!("{:?}", d.mode());
                if modes.last() != Some(&m) {
                    modes.push(m);
                }
                if sim.collisions() > 0 {
                    modes.push("COLLISION".into());
                    break;
                }
            }
            let l = f.local(sim.pose());
            let lv = skills::discretize::levels(sim.readings());
            println!("fail {i} at {}: along={:.3} x={:.3} th={:.0}° lv={lv:?} modes {}", a.dead_end, l.along, l.x, l.theta.to_degrees(), modes.join(">"));
        }
    }
    // TRACE=i replays trial i of the run above (same seeds as `dead_ends`), one line per 4 steps.
    if let Some(i) = std::env::var("TRACE").ok().and_then(|v| v.parse::<usize>().ok()) {
        use rand::{Rng, SeedableRng};
        let aps = skills::eval::dead_end_approaches(&maze);
        let a = &aps[i % aps.len()];
        let s = 1u64.wrapping_add(i as u64);
        let mut rng = rand_pcg::Pcg32::seed_from_u64(s);
        let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), s ^ 0x7a3d_1b4f_9e21_c5a3);
        let (c0, h0) = a.start();
        let x = rng.random_range(-0.03f32..=0.03);
        let t = rng.random_range(-10f32.to_radians()..=10f32.to_radians());
        sim.set_pose(skills::frame::Frame::through(&maze, c0, h0).world(skills::frame::Local { x, along: 0.0, theta: t })).expect("pose");
        let f = skills::frame::Frame::through(&maze, a.before(), a.out.opposite());
        let mut d = skills::Driver::new(&skills, &maze);
        d.begin(&sim, a.door_exit.unwrap_or(maze::Exit::Forward));
        println!("trial {i}: {a:?}");
        for k in 0..940 {
            let lv = skills::discretize::levels(sim.readings());
            let l = f.local(sim.pose());
            if k % 4 == 0 {
                println!("{k:4} along={:.3} x={:.3} th={:4.0}° lv={lv:?} {:?} coll={}", l.along, l.x, l.theta.to_degrees(), d.mode(), sim.collisions());
            }
            d.tick(&mut sim);
        }
    }
}

#[allow(dead_code)]
fn unused() {}
