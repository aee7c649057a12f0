//! Probe: print table rows of given IR levels (`cargo run --release -p skills --example rows -- web/tables 345645 654645`).

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let skills = skills::Skills::load(std::path::Path::new(&args[1])).expect("tables");
    let t = &skills.forward;
    let floor = t
        .touched_states()
        .map(|s| t.max(s))
        .fold(f32::INFINITY, f32::min);
    let top = t
        .touched_states()
        .map(|s| t.max(s))
        .fold(f32::NEG_INFINITY, f32::max);
    println!(
        "forward: touched {} floor {floor} top {top}",
        t.touched_count()
    );
    for a in &args[2..] {
        let lv: Vec<u8> = a.bytes().map(|b| b - b'0').collect();
        let lv: [u8; 6] = lv.try_into().expect("six levels");
        let s = skills::discretize::state_of_levels(&lv);
        let row: Vec<String> = t.row(s).iter().map(|v| format!("{v:.0}")).collect();
        println!(
            "{a}: {} best {:?}",
            row.join(" "),
            skills::Action::from_index(t.best_action(s))
        );
    }
}
