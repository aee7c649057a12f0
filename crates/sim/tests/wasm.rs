//! The simulator compiled to wasm32 and run under node (`wasm-pack test --node
//! crates/sim`): one seed gives one trajectory, the IR readings stay inside the Sharp
//! sensor's 4–30 cm range, and the body never ends up inside a wall.
#![cfg(target_arch = "wasm32")]

use maze::Maze;
use sim::{EpuckConfig, Pose, Sim};
use wasm_bindgen_test::wasm_bindgen_test;

/// A ring of corridor around a solid block, the robot starting east on the top corridor.
fn ring() -> Maze {
    let rows = ["#######", "#.....#", "#.###.#", "#.....#", "#######"].map(|r| format!("\"{r}\""));
    let text = format!(
        "{{\"name\":\"ring\",\"rows\":[{}],\"starts\":[{{\"cell\":[3,1],\"heading\":\"E\"}}]}}",
        rows.join(",")
    );
    Maze::from_json("ring", text.as_bytes()).expect("the ring maze is valid")
}

/// Drives a fresh simulator with a fixed command sequence; returns every pose and reading.
fn trajectory(seed: u64, steps: usize) -> Vec<(Pose, [f32; 6], bool)> {
    let maze = ring();
    let mut sim = Sim::new(&maze, EpuckConfig::default(), seed).expect("a checked configuration");
    (0..steps)
        .map(|i| {
            // Mostly forward, with a swerve every 20 steps so that walls get hit.
            let (l, r) = if i % 20 < 15 { (4.0, 4.0) } else { (6.0, -2.0) };
            let out = sim.step(l, r);
            (sim.pose(), *sim.readings(), out.collided)
        })
        .collect()
}

#[wasm_bindgen_test]
fn same_seed_same_trajectory() {
    let a = trajectory(7, 400);
    let b = trajectory(7, 400);
    assert_eq!(a, b, "two runs with seed 7 differ");
    let c = trajectory(8, 400);
    assert_ne!(
        a, c,
        "seeds 7 and 8 gave the same run: noise or slip is not seeded"
    );
    let start = ring().cell_center(maze::Cell::new(3, 1));
    let last = a[a.len() - 1].0;
    assert!(
        (last.x - start.0).abs() + (last.y - start.1).abs() > 0.05,
        "the robot did not move: {last:?}"
    );
}

#[wasm_bindgen_test]
fn readings_clip_to_the_sensor_range() {
    let cfg = EpuckConfig::default();
    let (lo, hi) = (cfg.sensor.min_range, cfg.sensor.max_range);
    assert_eq!((lo, hi), (0.04, 0.30), "the Sharp range is 4–30 cm");
    let mut saw_far = false;
    for (_, readings, _) in trajectory(3, 600) {
        for d in readings {
            assert!((lo..=hi).contains(&d), "reading {d} m outside [{lo}, {hi}]");
            saw_far |= d == hi;
        }
    }
    assert!(
        saw_far,
        "along a 5-cell corridor some ray must read the 30 cm maximum"
    );
}

#[wasm_bindgen_test]
fn the_body_stays_out_of_the_walls() {
    let maze = ring();
    let mut sim = Sim::new(&maze, EpuckConfig::default(), 1).expect("a checked configuration");
    let mut collided = false;
    for _ in 0..300 {
        collided |= sim.step(6.0, 6.0).collided;
        let p = sim.pose();
        assert!(sim.fits(p.x, p.y), "body overlaps a wall at {p:?}");
    }
    assert!(
        collided,
        "driving straight for 19 s in a ring must hit a wall"
    );
    assert!(sim.collisions() > 0);
    // A teleport into the solid centre is refused and leaves the robot where it was.
    let before = sim.pose();
    let (x, y) = maze.cell_center(maze::Cell::new(3, 2));
    assert!(sim.set_pose(Pose::new(x, y, 0.0)).is_err());
    assert_eq!(sim.pose(), before);
}
