//! Probe: dead-end turnaround trials in a maze, the failures per dead end, and how they
//! fail (`cargo run --release -p skills --example deadend -- mazes/stubs.json web/tables 200`;
//! `MODES=1` prints the modes each failing trial went through, `TRACE=i` replays trial
//! `i` one line per 4 control steps; `DRIVER=NAME` drives with another driver than the
//! default, `skills::Driving`).

use maze::{Exit, Maze};
use skills::eval::{DeadEndApproach, DoorsConfig, dead_end_approaches, dead_end_trial, dead_ends};
use skills::{Driver, Skills};

/// The trials' settings, with the driver `DRIVER` names (the default's without it).
fn config() -> DoorsConfig {
    let mut cfg = DoorsConfig::default();
    if let Ok(name) = std::env::var("DRIVER") {
        match skills::Driving::parse(&name) {
            Some(d) => cfg.driver = d.config(),
            None => {
                eprintln!("deadend: DRIVER={name}: not a driver name");
                std::process::exit(2);
            }
        }
    }
    cfg
}

/// Trial `i` from its start, as `dead_ends` runs it with seed 1.
fn replay<'a>(
    skills: &'a Skills,
    maze: &'a Maze,
    a: &DeadEndApproach,
    i: usize,
) -> (sim::Sim, skills::frame::Frame, Driver<'a>) {
    let cfg = config();
    let (sim, f) = dead_end_trial(maze, a, &cfg, 1u64.wrapping_add(i as u64)).expect("start pose");
    let mut d = Driver::with_config(skills, maze, cfg.driver);
    d.begin(&sim, a.door_exit.unwrap_or(Exit::Forward));
    (sim, f, d)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: deadend MAZE TABLES_DIR [TRIALS]");
        std::process::exit(2);
    }
    let maze = Maze::load(std::path::Path::new(&args[1])).unwrap_or_else(|e| panic!("{e}"));
    let skills = Skills::load(std::path::Path::new(&args[2])).unwrap_or_else(|e| panic!("{e}"));
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(50);
    let cfg = config();
    println!(
        "{:?}",
        dead_ends(&skills, &maze, &cfg, 0..n, 1).expect("trials")
    );
    let aps = dead_end_approaches(&maze);
    let failed =
        |i: usize| dead_ends(&skills, &maze, &cfg, i..i + 1, 1).map_or(true, |t| t.fails > 0);
    for (k, a) in aps.iter().enumerate() {
        let fails: Vec<usize> = (0..n)
            .filter(|i| i % aps.len() == k && failed(*i))
            .collect();
        println!(
            "dead end {k} {} out {:?}: {} fails {fails:?}",
            a.dead_end,
            a.out,
            fails.len()
        );
    }
    if std::env::var("MODES").is_ok() {
        for i in (0..n).filter(|&i| failed(i)) {
            let a = &aps[i % aps.len()];
            let (mut sim, f, mut d) = replay(&skills, &maze, a, i);
            let mut modes: Vec<String> = Vec::new();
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
            println!(
                "fail {i} at {}: along={:.3} x={:.3} th={:.0}° lv={lv:?} modes {}",
                a.dead_end,
                l.along,
                l.x,
                l.theta.to_degrees(),
                modes.join(">")
            );
        }
    }
    if let Some(i) = std::env::var("TRACE")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        let a = &aps[i % aps.len()];
        let (mut sim, f, mut d) = replay(&skills, &maze, a, i);
        println!("trial {i}: {a:?}");
        for k in 0..940 {
            let lv = skills::discretize::levels(sim.readings());
            let l = f.local(sim.pose());
            if k % 4 == 0 {
                println!(
                    "{k:4} along={:.3} x={:.3} th={:4.0}° lv={lv:?} {:?} coll={}",
                    l.along,
                    l.x,
                    l.theta.to_degrees(),
                    d.mode(),
                    sim.collisions()
                );
            }
            d.tick(&mut sim);
        }
    }
}
