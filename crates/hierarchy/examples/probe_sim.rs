//! Probe: drive every state-action of a maze once with the simulator + skills and compare
//! with the topology (`cargo run --release -p hierarchy --example probe_sim -- mazes/maze1.json web/tables`).

use hierarchy::{Action, LowLevel, SimLowLevel, World};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let maze = maze::Maze::load(std::path::Path::new(&args[1])).expect("maze");
    let skills = skills::Skills::load(std::path::Path::new(&args[2])).expect("skills");
    let world = World::new(&maze);
    let mut ll = SimLowLevel::new(
        &maze,
        skills,
        sim::EpuckConfig::default(),
        skills::DriverConfig::default(),
        1,
    )
    .expect("the default configuration passes its check");
    let (mut ok, mut bad) = (0, 0);
    for s in world.state_ids() {
        for a in 0..2 {
            let Some(t) = world.truth(s, a) else { continue };
            world.place(&mut ll, s).expect("place");
            let (next, dt) = match world.actions(s)[a] {
                Action::Invert => match ll.invert() {
                    Ok(t) => (world.flip(s), t),
                    Err(e) => {
                        println!("{} invert: {e}", world.label(s));
                        (None, 0.0)
                    }
                },
                Action::Exit(e) => {
                    let arr = ll.take(e, 300.0);
                    (arr.landmark.and_then(|l| world.state_of(l)), arr.time_s)
                }
            };
            let good = next == Some(t.next);
            if good {
                ok += 1
            } else {
                bad += 1
            }
            println!(
                "{:>10} {:<8} -> {:<10} {:6.1} s  (topology {:<10} {:4.1} m) {}",
                world.label(s),
                world.actions(s)[a].name(),
                next.map_or("-".to_string(), |n| world.label(n).to_string()),
                dt,
                world.label(t.next),
                t.length_m,
                if good { "" } else { "MISMATCH" }
            );
        }
    }
    println!("{ok} ok, {bad} mismatches, {} collisions", ll.collisions());
}
