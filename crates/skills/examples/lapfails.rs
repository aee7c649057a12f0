//! Probe: the failing door actions of the laps protocol, each with the door, how the robot
//! came to it (the leg before, or put back there) and what it reached
//! (`cargo run --release -p skills --example lapfails -- mazes/deadends.json DIR left 200`).
//! It runs `skills::eval::laps_traced` with seed 1 (`hrlnav skills eval` on one maze draws
//! the same), prints each failure as it goes and ends with a count per door, cause and way
//! in; `DRIVER=NAME` drives with another driver than the default (`skills::Driving`).

use skills::driver::Landmark;
use skills::eval::{LapLeg, LapsConfig, Outcome, laps_traced};

mod probe;

fn main() {
    let probe::Args {
        maze,
        skills,
        exit,
        n: laps,
        driver,
    } = probe::args("lapfails", 200);
    let cfg = LapsConfig {
        laps,
        driver,
        ..LapsConfig::default()
    };
    let topo = maze.topology();
    let label = |l: Option<Landmark>| match l {
        Some(Landmark::Door(d)) => topo.door_at(d).map_or("?".into(), |d| d.label.to_string()),
        Some(g) => format!("{g:?}"),
        None => "nothing".into(),
    };
    let mut tally: std::collections::BTreeMap<String, usize> = Default::default();
    let (mut came, mut n) = (String::from("put there"), 0);
    let on_leg = |l: &LapLeg| {
        if l.put_back {
            came = "put there".into();
        }
        let door = label(Some(Landmark::Door(l.door)));
        if l.counted {
            n += 1;
            if l.outcome != Outcome::Success {
                println!(
                    "lap {n}: door {door} {:?}: reached {}, expected {}; came {came}; from ({:.3}, {:.3}) heading {:.1}°",
                    l.outcome,
                    label(l.leg.arrived),
                    label(l.expect),
                    l.start.x,
                    l.start.y,
                    l.start.theta.to_degrees()
                );
                *tally
                    .entry(format!("{door} {:?}, came {came}", l.outcome))
                    .or_default() += 1;
            }
        }
        came = format!("from {door} by {:?}", l.exit);
    };
    let stats = laps_traced(&skills, &maze, exit, &cfg, 1, on_leg)
        .unwrap_or_else(|e| probe::fail("lapfails", &e));
    println!(
        "{} of {} {} actions failed; {} resets",
        stats.doors.fails,
        stats.doors.trials,
        exit.name(),
        stats.resets
    );
    for (k, v) in &tally {
        println!("{v:4} {k}");
    }
}
