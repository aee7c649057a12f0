//! Development probe: traces one convergence trial.
use std::path::Path;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let t = tabular::Table::read_file(&args[1]).expect("table");
    let x: f32 = args[2].parse().expect("x cm");
    let h: f32 = args[3].parse().expect("deg");
    let maze = maze::Maze::load(Path::new("mazes/corridor.json")).expect("maze");
    let run = skills::StraightRun::longest(&maze).expect("run");
    let mut sim = sim::Sim::new(&maze, sim::SimConfig::default(), 3);
    sim.set_pose(run.frame.world(skills::frame::Local { x: x / 100.0, along: run.start_wall() + 0.45, theta: h.to_radians() })).expect("pose");
    for i in 0..120 {
        let lv = skills::discretize::levels(sim.readings());
        let s = skills::discretize::state_of_levels(&lv);
        let a = t.best_action(s);
        let row: Vec<String> = t.row(s).iter().map(|v| format!("{v:.0}")).collect();
        let (l, r) = skills::Action::from_index(a).wheel_speeds();
        let o = sim.step(l, r);
        let loc = run.frame.local(sim.pose());
        println!("{i:3} lv {:?} a {:2} -> x {:6.2} cm th {:5.1} coll {} row {}", lv, skills::Action::from_index(a).name(), loc.x * 100.0, loc.theta.to_degrees(), o.collided, row.join(" "));
    }
}
