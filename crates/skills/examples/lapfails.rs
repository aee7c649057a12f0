//! Probe: the failing door actions of the laps protocol (`skills::eval::laps`), each with
//! the door, how the robot came to it (the previous leg, or a reset) and what it reached
//! (`cargo run --release -p skills --example lapfails -- mazes/deadends.json DIR left 200`).
//! It drives `laps`'s loop again (seed 1, as `skills eval` on one maze: the same draws),
//! prints each failure as it goes and ends with a count per door, cause and way in;
//! `DRIVER=NAME` drives with another driver than the default (`skills::Driving`).

use maze::{DoorId, Exit, Maze, Place};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Sim};
use skills::Skills;
use skills::driver::{Driver, Landmark};
use skills::eval::{LapsConfig, Outcome, doors_offering, judge_leg, leg_specs, random_start};
use skills::frame::Frame;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: lapfails MAZE TABLES_DIR forward|left|right [LAPS]");
        std::process::exit(2);
    }
    let fail = |e: &dyn std::fmt::Display| -> ! {
        eprintln!("lapfails: {e}");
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
    let mut cfg = LapsConfig {
        laps: args.get(4).and_then(|s| s.parse().ok()).unwrap_or(200),
        ..LapsConfig::default()
    };
    // DRIVER=NAME: the driver (`skills::Driving`), the default's unless given.
    if let Ok(name) = std::env::var("DRIVER") {
        cfg.driver = skills::Driving::parse(&name)
            .unwrap_or_else(|| fail(&format!("DRIVER={name}: not a driver name")))
            .config();
    }
    let seed = 1u64;
    let offering = doors_offering(&maze, exit);
    let topo = maze.topology();
    let specs = leg_specs(&maze);
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(&maze, EpuckConfig::default(), seed ^ 0x6c8e_9cf5_7093_2bd5)
        .unwrap_or_else(|e| fail(&e));
    let mut driver = Driver::with_config(&skills, &maze, cfg.driver);
    let put_at = |sim: &mut Sim, door: DoorId, rng: &mut Pcg32| {
        let d = &topo.doors()[door];
        let f = Frame::through(&maze, d.approach, d.heading);
        sim.set_pose(random_start(&f, cfg.start, rng))
            .unwrap_or_else(|e| fail(&e));
    };
    put_at(&mut sim, offering[0], &mut rng);
    let mut door = offering[0];
    let mut next_offering = 1;
    let (mut counted_n, mut legs) = (0, 0);
    let mut came = String::from("start");
    let mut tally: std::collections::BTreeMap<String, usize> = Default::default();
    while counted_n < cfg.laps && legs < cfg.laps * 20 {
        legs += 1;
        let exits = topo.exits(door);
        let counted = exits.contains(&exit);
        let e = if counted {
            exit
        } else {
            exits[rng.random_range(0..exits.len())]
        };
        let spec = specs.iter().find(|s| s.door == door && s.exit == e);
        let length_m = spec.map_or_else(|| topo.follow(door, e).length_m, |s| s.length_m);
        let pose0 = sim.pose();
        let leg = driver.take(&mut sim, e, cfg.cap_base_s + cfg.cap_per_m_s * length_m);
        let outcome = match spec {
            Some(s) => judge_leg(&leg, s.expect),
            None => match leg.arrived {
                _ if leg.collisions > 0 => Outcome::Collision,
                Some(Landmark::Door(_)) => Outcome::Success,
                Some(Landmark::Goal(..)) => Outcome::WrongWay,
                None => Outcome::Timeout,
            },
        };
        let label = |d: DoorId| topo.doors()[d].label.to_string();
        if counted {
            counted_n += 1;
            if outcome != Outcome::Success {
                let key = format!("{} {:?} came {}", label(door), outcome, came);
                *tally.entry(key).or_default() += 1;
                println!(
                    "lap {counted_n}: door {} ({:?}) {:?} -> {:?} expected {:?}; came {came}; pose {:.3} {:.3} {:.1}°",
                    label(door),
                    spec.map(|s| s.dead_end),
                    outcome,
                    leg.arrived.map(|l| match l {
                        Landmark::Door(d) => label(d),
                        g => format!("{g:?}"),
                    }),
                    spec.map(|s| match s.expect {
                        Landmark::Door(d) => label(d),
                        g => format!("{g:?}"),
                    }),
                    pose0.x,
                    pose0.y,
                    pose0.theta.to_degrees()
                );
            }
        }
        let at = (outcome == Outcome::Success)
            .then_some(leg.arrived)
            .flatten();
        came = format!(
            "{} {:?}{}",
            label(door),
            e,
            if spec.is_some_and(|s| s.dead_end) {
                " via dead end"
            } else {
                ""
            }
        );
        door = match at {
            Some(Landmark::Door(d)) => d,
            _ => {
                let target = match spec.map(|s| s.expect) {
                    Some(Landmark::Door(d)) => d,
                    _ => match topo.follow(door, e).to {
                        Place::Door(d) => d,
                        _ => {
                            let d = offering[next_offering % offering.len()];
                            next_offering += 1;
                            d
                        }
                    },
                };
                came = "reset".into();
                put_at(&mut sim, target, &mut rng);
                target
            }
        };
    }
    for (k, v) in &tally {
        println!("{v:4} {k}");
    }
}
