//! Development probe: traces one door trial.
use std::path::Path;
use maze::Exit;
use skills::Skills;
use skills::driver::Driver;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let skills = Skills::load(Path::new(&args[1])).expect("skills");
    let maze = maze::Maze::load(Path::new(&args[2])).expect("maze");
    let exit = match args[3].as_str() { "left" => Exit::Left, "right" => Exit::Right, _ => Exit::Forward };
    let n: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let doors = skills::eval::doors_offering(&maze, exit);
    let door = doors[n % doors.len()];
    let d = maze.topology().doors()[door];
    println!("door {} {:?} approach {} heading {:?}", door, d.label.kind, d.approach, d.heading);
    let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), 3);
    let f = skills::frame::Frame::through(&maze, d.approach, d.heading);
    sim.set_pose(f.world(skills::frame::Local { x: 0.0, along: 0.0, theta: 0.0 })).expect("pose");
    let mut drv = Driver::new(&skills, &maze);
    drv.begin(&sim, exit);
    for i in 0..400 {
        let lv = skills::discretize::levels(sim.readings());
        let s = skills::discretize::state_of_levels(&lv);
        let sk = drv.skill();
        let lm = drv.tick(&mut sim);
        let p = sim.pose();
        let a = skills.table(sk).best_action(s);
        if i % 2 == 0 || lm.is_some() {
            println!("{i:3} {:?} {:?} lv {:?} a {} pose ({:.3},{:.3},{:.0}°) cell {:?} {:?}", drv.mode(), sk, lv, skills::Action::from_index(a).name(), p.x, p.y, p.theta.to_degrees(), maze.cell_at(p.x,p.y).map(|c|(c.col,c.row)), lm);
        }
    }
}
