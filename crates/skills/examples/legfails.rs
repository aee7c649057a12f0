//! Probe: the failing whole-leg trials of a maze, with where and in which mode each one
//! ended (`cargo run --release -p skills --example legfails -- mazes/lowlevel.json web/tables 200`).

use maze::Maze;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Sim};
use skills::eval::{LegsConfig, leg_specs};
use skills::frame::{Frame, Local};
use skills::{Driver, Skills};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let maze = Maze::load(std::path::Path::new(&args[1])).expect("maze");
    let skills = Skills::load(std::path::Path::new(&args[2])).expect("tables");
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    let specs = leg_specs(&maze);
    let cfg = LegsConfig::default();
    let mut fails = 0;
    for i in 0..n {
        let spec = specs[i % specs.len()];
        let seed = 1 + i as u64;
        let mut rng = Pcg32::seed_from_u64(seed);
        let mut sim = Sim::new(&maze, EpuckConfig::default(), seed ^ 0x2545_f491_4f6c_dd1d)
            .expect("the built-in configuration passes its check");
        let d = maze.topology().doors()[spec.door];
        let f = Frame::through(&maze, d.approach, d.heading);
        let x = rng.random_range(-cfg.max_offset_m..=cfg.max_offset_m);
        let theta = rng.random_range(-cfg.max_heading..=cfg.max_heading);
        let along = -rng.random_range(0.0..=cfg.max_back_m);
        sim.set_pose(f.world(Local { x, along, theta }))
            .expect("pose");
        let mut drv = Driver::new(&skills, &maze);
        drv.begin(&sim, spec.exit);
        let cap = cfg.cap_base_s + cfg.cap_per_m_s * spec.length_m;
        let c0 = sim.collisions();
        let mut got = None;
        let mut trace = Vec::new();
        let verbose = std::env::var("LEG")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
            == Some(i);
        // `LEG_UNTIL=s`: trace the first s simulated seconds (60 unless given).
        let trace_until: f64 = std::env::var("LEG_UNTIL")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(60.0);
        while (sim.time_s() as f32) < cap {
            if verbose && sim.time_s() < trace_until {
                let lv = skills::discretize::levels(sim.readings());
                let p = sim.pose();
                println!(
                    "t={:.2} ({:.3},{:.3},{:.0}°) lv={:?} mode={:?}",
                    sim.time_s(),
                    p.x,
                    p.y,
                    p.theta.to_degrees(),
                    lv,
                    drv.mode()
                );
            }
            let l = drv.tick(&mut sim);
            let p = sim.pose();
            trace.push((maze.cell_at(p.x, p.y), drv.mode()));
            if l.is_some() {
                got = l;
                break;
            }
        }
        let ok = sim.collisions() == c0
            && match (got, spec.expect) {
                (Some(skills::Landmark::Goal(a, _)), skills::Landmark::Goal(b, _)) => a == b,
                (a, b) => a == Some(b),
            };
        if !ok {
            fails += 1;
            let p = sim.pose();
            // The cells and modes visited, compressed.
            let mut path = String::new();
            let mut last = None;
            for &(c, m) in &trace {
                if last != Some((c, m)) {
                    path += &format!(" {}:{:?}", c.map_or("-".into(), |c| c.to_string()), m);
                    last = Some((c, m));
                }
            }
            let tail: String = path
                .split(' ')
                .rev()
                .take(8)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect::<Vec<_>>()
                .join(" ");
            println!(
                "#{i} leg {} {} {:?} dead_end={} -> {:?} coll={} at ({:.3},{:.3},{:.0}°) t={:.0}s | ...{}",
                d.label,
                spec.exit.name(),
                spec.expect,
                spec.dead_end,
                got,
                sim.collisions() - c0,
                p.x,
                p.y,
                p.theta.to_degrees(),
                sim.time_s(),
                tail
            );
        }
    }
    println!("{fails} of {n} failed");
}
