//! Development probe: finds the first failing door trial and traces its end.
use std::path::Path;
use maze::Exit;
use rand::SeedableRng;
use skills::Skills;
use skills::driver::Driver;
use skills::eval::{DoorsConfig, door_start, door_trial, doors_offering};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let skills = Skills::load(Path::new(&args[1])).expect("skills");
    let maze = maze::Maze::load(Path::new(&args[2])).expect("maze");
    let exit = match args[3].as_str() { "left" => Exit::Left, "right" => Exit::Right, _ => Exit::Forward };
    let skip: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let cfg = DoorsConfig::default();
    let offering = doors_offering(&maze, exit);
    let mut found = 0;
    for i in 0..500 {
        let door = offering[i % offering.len()];
        let seed = 1 + i as u64;
        let (o, _) = door_trial(&skills, &maze, door, exit, &cfg, seed).expect("trial");
        if o == skills::eval::DoorOutcome::Success { continue; }
        found += 1;
        if found <= skip { continue; }
        let d = maze.topology().doors()[door];
        println!("trial {i} door {door} {:?} approach {} heading {:?}: {:?}", d.label.kind, d.approach, d.heading, o);
        let mut rng = rand_pcg::Pcg32::seed_from_u64(seed);
        let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), seed ^ 0x5851_f42d_4c95_7f2d);
        sim.set_pose(door_start(&maze, door, cfg.max_offset_m, cfg.max_heading, &mut rng).expect("start")).expect("pose");
        let mut drv = Driver::new(&skills, &maze);
        drv.begin(&sim, exit);
        let f = skills::frame::Frame::through(&maze, d.junction, d.heading);
        for k in 0..940 {
            let lv = skills::discretize::levels(sim.readings());
            let s = skills::discretize::state_of_levels(&lv);
            drv.tick(&mut sim);
            let sk = drv.skill();
            let a = skills.table(sk).best_action(s);
            let l = f.local(sim.pose());
            if k % 3 == 0 && k < 400 {
                println!("{k:3} {:?} {:?} lv {:?} a {} along {:.3} x {:.3} th {:.0}", drv.mode(), sk, lv, skills::Action::from_index(a).name(), l.along, l.x, l.theta.to_degrees());
            }
        }
        break;
    }
}
