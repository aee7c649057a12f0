//! Probe: the failing teleported door trials of one action, with where each one left its
//! route (the junction's other exits, back, or the exit's far end) and the skill modes it
//! went through
//! (`cargo run --release -p skills --example doorfails -- mazes/lowlevel.json DIR right 200`).
//! It runs `skills::eval::door_trial`'s trials (seed 1 + i, the `i`-th door offering the
//! action; `DoorTrial`'s start and judge), recording as it goes; for a failure it also prints the IR
//! states met in the door's approach and junction cells, each with the action the active table took there and
//! whether that table's row was ever written (`*`: trained or transformed; `-`: never,
//! so its first action wins a tie of zeros), and how many of its control steps there
//! turned the other way from the step before (a dither between left and right turns).

use std::io::Write;

use maze::Exit;
use sim::Platform;
use skills::driver::Dither;
use skills::eval::{DoorTrial, DoorsConfig, Outcome, doors_offering};

mod probe;

fn main() {
    let probe::Args {
        maze,
        skills,
        exit,
        n,
        driver,
    } = probe::args("doorfails", 200);
    let fail = |e: &dyn std::fmt::Display| -> ! { probe::fail("doorfails", e) };
    let cfg = DoorsConfig {
        driver,
        ..DoorsConfig::default()
    };
    let offering = doors_offering(&maze, exit);
    let topo = maze.topology();
    let mut tally: std::collections::BTreeMap<String, usize> = Default::default();
    let (mut fail_door_steps, mut fail_flips) = (0u32, 0u32);
    // A closed pipe (`| head`) ends the probe quietly.
    let mut out = std::io::stdout().lock();
    for i in 0..n {
        let door = offering[i % offering.len()];
        let d = topo.door_at(door).expect("a door");
        let mut t = DoorTrial::start(&skills, &maze, door, exit, &cfg, 1 + i as u64)
            .unwrap_or_else(|e| fail(&e));
        let mut modes: Vec<String> = Vec::new();
        let mut at_door: Vec<String> = Vec::new();
        let (mut door_steps, mut flips, mut run, mut dither) =
            (0u32, 0u32, 0u32, Dither::default());
        let steps = (cfg.cap_s / t.sim.config().control_dt()) as u32;
        let mut outcome = Outcome::Timeout;
        for _ in 0..steps {
            let p = t.sim.pose();
            let here = maze.cell_at(p.x, p.y);
            let place = if here == Some(d.junction) {
                Some('J')
            } else if here == Some(d.approach) {
                Some('A')
            } else {
                None
            };
            if let Some(place) = place {
                let lv = skills::discretize::levels(t.sim.readings());
                let table = skills.table(t.driver.skill());
                let s = skills::discretize::state_of_levels(&lv);
                let a = skills::Action::from_index(table.best_action(s));
                let seen = format!(
                    "{place}:{}{} {a:?}",
                    lv.iter().map(|l| l.to_string()).collect::<String>(),
                    if table.is_touched(s) { "*" } else { "-" },
                );
                if at_door.last() != Some(&seen) {
                    at_door.push(seen);
                }
                // A reversal lengthens the driver's own count of them by one.
                let next = dither.observe(a);
                flips += u32::from(next > run);
                run = next;
                door_steps += 1;
            }
            t.driver.tick(&mut t.sim);
            let m = format!("{:?}", t.driver.mode());
            if modes.last() != Some(&m) {
                modes.push(m);
            }
            if let Some(o) = t.judge(&maze) {
                outcome = o;
                break;
            }
        }
        let p = t.sim.pose();
        let end = match (outcome, maze.cell_at(p.x, p.y)) {
            (Outcome::Success, _) => {
                *tally.entry("success".to_string()).or_default() += 1;
                continue;
            }
            (Outcome::WrongWay, None) => "left the maze".to_string(),
            (Outcome::WrongWay, Some(cell)) => {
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
                format!("wrong way: {way}")
            }
            (Outcome::Collision, _) => "collision".to_string(),
            (Outcome::Timeout, _) => "time-out".to_string(),
        };
        let line = writeln!(
            out,
            "trial {i:3} door {door:?}: {end} after {:.1} s at ({:.2}, {:.2}) heading {:.0}°; modes {}; {door_steps} steps in the approach (A) and junction (J) cells, {flips} turning the other way: {}",
            t.sim.time_s(),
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
