//! Probe: the failing teleported door trials of one action, with where each one left its
//! route (the junction's other exits, back, or the exit's far end) and the skill modes it
//! went through
//! (`cargo run --release -p skills --example doorfails -- mazes/lowlevel.json DIR right 200`).
//! It replays `skills::eval::door_trial` (seed 1 + i, the `i`-th door offering the action)
//! with the judge's rules, recording as it goes; for a failure it also prints the IR
//! states met in the door's approach and junction cells, each with the action the active table took there and
//! whether that table's row was ever written (`*`: trained or transformed; `-`: never,
//! so its first action wins a tie of zeros), and how many of its control steps there
//! turned the other way from the step before (a dither between left and right turns).

use std::io::Write;

use maze::{CellClass, Exit, Maze};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Platform, Sim, wrap_angle};
use skills::eval::{DoorsConfig, door_route, door_start, doors_offering};
use skills::{Driver, Mode, Skills};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: doorfails MAZE TABLES_DIR forward|left|right [TRIALS]");
        std::process::exit(2);
    }
    let fail = |e: &dyn std::fmt::Display| -> ! {
        eprintln!("doorfails: {e}");
        std::process::exit(1)
    };
    let maze = Maze::load(std::path::Path::new(&args[1])).unwrap_or_else(|e| fail(&e));
    let skills = Skills::load(std::path::Path::new(&args[2])).unwrap_or_else(|e| fail(&e));
    let exit = match args[3].as_str() {
        "forward" => Exit::Forward,
        "left" => Exit::Left,
        "right" => Exit::Right,
        other => fail(&format!("{other}: expected forward, left or right")),
    };
    let n: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(200);
    let cfg = DoorsConfig::default();
    let offering = doors_offering(&maze, exit);
    let topo = maze.topology();
    let mut tally: std::collections::BTreeMap<String, usize> = Default::default();
    let (mut fail_door_steps, mut fail_flips) = (0u32, 0u32);
    // A closed pipe (`| head`) ends the probe quietly.
    let mut out = std::io::stdout().lock();
    for i in 0..n {
        let door = offering[i % offering.len()];
        let seed = 1 + i as u64;
        let mut rng = Pcg32::seed_from_u64(seed);
        let mut sim = Sim::new(&maze, EpuckConfig::default(), seed ^ 0x5851_f42d_4c95_7f2d)
            .expect("the built-in configuration passes its check");
        let start =
            door_start(&maze, door, cfg.max_offset_m, cfg.max_heading, &mut rng).expect("a door");
        sim.set_pose(start).expect("free start");
        let route = door_route(&maze, door, exit);
        let d = topo.door_at(door).expect("a door");
        let mut driver = Driver::with_config(&skills, &maze, cfg.driver);
        driver.begin(&sim, exit);
        let mut modes: Vec<String> = Vec::new();
        let mut at_door: Vec<String> = Vec::new();
        let (mut door_steps, mut flips, mut last_turn) = (0u32, 0u32, 0i8);
        let c0 = sim.collisions();
        let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
        let mut end = "time-out".to_string();
        let mut ok = false;
        for _ in 0..steps {
            let p = sim.pose();
            let here = maze.cell_at(p.x, p.y);
            let place = if here == Some(d.junction) {
                Some('J')
            } else if here == Some(d.approach) {
                Some('A')
            } else {
                None
            };
            if let Some(place) = place {
                let lv = skills::discretize::levels(sim.readings());
                let t = skills.table(driver.skill());
                let s = skills::discretize::state_of_levels(&lv);
                let seen = format!(
                    "{place}:{}{} {:?}",
                    lv.iter().map(|l| l.to_string()).collect::<String>(),
                    if t.is_touched(s) { "*" } else { "-" },
                    skills::Action::from_index(t.best_action(s))
                );
                if at_door.last() != Some(&seen) {
                    at_door.push(seen);
                }
                let (l, r) = skills::Action::from_index(t.best_action(s)).wheel_speeds();
                let turn = if r > l {
                    1
                } else if r < l {
                    -1
                } else {
                    0
                };
                door_steps += 1;
                flips += u32::from(turn != 0 && last_turn != 0 && turn != last_turn);
                if turn != 0 {
                    last_turn = turn;
                }
            }
            driver.tick(&mut sim);
            let m = format!("{:?}", driver.mode());
            if modes.last() != Some(&m) {
                modes.push(m);
            }
            let p = sim.pose();
            if sim.collisions() > c0 {
                end = "collision".to_string();
                break;
            }
            let Some(cell) = maze.cell_at(p.x, p.y) else {
                end = "left the maze".to_string();
                break;
            };
            let Some(k) = route.iter().position(|&(c, _)| c == cell) else {
                // Which way out of the junction it went, as an exit of the door.
                let way = [Exit::Forward, Exit::Left, Exit::Right]
                    .into_iter()
                    .find(|e| d.junction.step(e.heading(d.heading)) == cell)
                    .map(|e| format!("{} exit", e.name()))
                    .unwrap_or_else(|| {
                        if cell == d.approach.step(d.heading.opposite()) {
                            "back".to_string()
                        } else {
                            format!("off route at {cell}")
                        }
                    });
                end = format!("wrong way: {way}");
                break;
            };
            if k >= 2 && maze.class(cell) == CellClass::DeadEnd && driver.mode() == Mode::DeadEnd {
                ok = true;
                break;
            }
            if k >= 2
                && driver.mode() == Mode::Corridor
                && wrap_angle(p.theta - route[k].1.angle()).abs() < 60f32.to_radians()
            {
                ok = true;
                break;
            }
        }
        if ok {
            *tally.entry("success".to_string()).or_default() += 1;
            continue;
        }
        let p = sim.pose();
        let line = writeln!(
            out,
            "trial {i:3} door {door:?}: {end} after {:.1} s at ({:.2}, {:.2}) heading {:.0}°; modes {}; {door_steps} steps in the approach (A) and junction (J) cells, {flips} turning the other way: {}",
            sim.time_s(),
            p.x,
            p.y,
            p.theta.to_degrees(),
            modes.join(" > "),
            at_door.join(", ")
        );
        if line.is_err() {
            return;
        }
        fail_door_steps += door_steps;
        fail_flips += flips;
        *tally.entry(end).or_default() += 1;
    }
    let dither = writeln!(
        out,
        "failed trials: {fail_flips} of their {fail_door_steps} control steps in the approach and junction cells turned the other way from the step before"
    );
    if dither.is_err() {
        return;
    }
    for (k, v) in tally {
        if writeln!(out, "{k}: {v} of {n}").is_err() {
            return;
        }
    }
}
