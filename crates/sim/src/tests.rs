//! Behaviour tests of the simulator against closed-form geometry and kinematics.

use super::*;
use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// A straight corridor, 9 cells long, dead-ends at both ends.
const CORRIDOR: &[&str] = &["###########", "#.........#", "###########"];

/// Two loops joined by a central corridor: corners, two T-junctions, straight runs.
const LOOPS: &[&str] = &[
    "###########",
    "#.........#",
    "#.###.###.#",
    "#.###.###.#",
    "#.........#",
    "###########",
];

fn maze(rows: &[&str]) -> maze::Maze {
    maze::Maze::from_rows("test", rows).expect("test maze is valid")
}

fn sim(rows: &[&str], config: EpuckConfig) -> (Sim, maze::Maze) {
    let m = maze(rows);
    (Sim::new(&m, config, 1).expect("a checked configuration"), m)
}

/// Centre of cell `(col, row)`.
fn centre(m: &maze::Maze, col: i32, row: i32) -> (f32, f32) {
    m.cell_center(maze::Cell::new(col, row))
}

#[track_caller]
fn check_readings(got: &[f32; 6], want: [f32; 6], tol: f32) {
    for i in 0..6 {
        assert!(
            (got[i] - want[i]).abs() <= tol,
            "sensor {i}: got {got:?}, want {want:?}"
        );
    }
}

/// The E-puck's sensor mount: the body's edge.
const MOUNT: f32 = 0.0355;

#[test]
fn centred_robot_in_a_corridor_reads_half_width_sideways() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 5, 1);
    // The rays start at the belt, 3.55 cm out from the centre.
    let side = 0.15 - MOUNT;
    let side45 = 0.15 / FRAC_PI_4.sin() - MOUNT;
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    // Front and back: the end walls are 1.35 m away → 30 cm.
    let want = [0.30, side45, side, 0.30, side, side45];
    check_readings(s.readings(), want, 1e-4);
    check_readings(&s.true_distances(), want, 1e-5);
    // Drawn from the centre, a ray ends on the wall it reads.
    let ends = s.ray_ends();
    assert!(
        (ends[2].1 - (y + 0.15)).abs() < 1e-4 && (ends[2].0 - x).abs() < 1e-4,
        "{ends:?}"
    );
    assert!(
        (ends[5].0 - (x + 0.15)).abs() < 1e-4 && (ends[5].1 - (y - 0.15)).abs() < 1e-4,
        "{ends:?}"
    );
    // Facing north, across the corridor: front and back see the walls, the diagonals
    // the same walls at 45°, left and right the far ends.
    s.set_pose(Pose::new(x, y, FRAC_PI_2)).expect("free");
    check_readings(s.readings(), [side, side45, 0.30, side, 0.30, side45], 1e-4);
}

#[test]
fn a_mount_at_the_centre_reads_from_the_centre() {
    let cfg = EpuckConfig {
        sensor_mount: 0.0,
        ..EpuckConfig::noiseless()
    };
    let (mut s, m) = sim(CORRIDOR, cfg);
    let (x, y) = centre(&m, 5, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    let side45 = 0.15 / FRAC_PI_4.sin();
    check_readings(s.readings(), [0.30, side45, 0.15, 0.30, 0.15, side45], 1e-4);
}

#[test]
fn readings_clip_to_4_and_30_cm() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 5, 1);
    // The body touching the north wall: the left sensor sits on it and reads 4 cm.
    s.set_pose(Pose::new(x, y + 0.15 - 0.036, 0.0))
        .expect("free");
    let r = s.readings();
    assert!((r[2] - 0.04).abs() < 1e-6, "left {r:?}");
    assert!((r[4] - (0.264 - MOUNT)).abs() < 1e-3, "right {r:?}");
    assert!(
        (r[0] - 0.30).abs() < 1e-6 && (r[3] - 0.30).abs() < 1e-6,
        "{r:?}"
    );
    // At the west dead-end, its centre 13.55 cm from the end wall: the front sensor
    // 10 cm from it, back 30 cm.
    let (x0, y0) = centre(&m, 1, 1);
    s.set_pose(Pose::new(x0 - 0.15 + 0.10 + MOUNT, y0, PI))
        .expect("free");
    let r = s.readings();
    assert!(
        (r[0] - 0.10).abs() < 1e-3 && (r[3] - 0.30).abs() < 1e-6,
        "{r:?}"
    );
}

#[test]
fn noisy_readings_scatter_around_the_truth() {
    let (mut s, m) = sim(
        CORRIDOR,
        EpuckConfig {
            slip_sigma: 0.0,
            ..EpuckConfig::default()
        },
    );
    let (x, y) = centre(&m, 5, 1);
    let (mut sum, mut sum2, n) = (0.0f64, 0.0f64, 2000);
    let mut differs = false;
    for _ in 0..n {
        s.set_pose(Pose::new(x, y, 0.0)).expect("free");
        let d = s.readings()[2] as f64;
        differs |= d != 0.15 - MOUNT as f64;
        sum += d;
        sum2 += d * d;
    }
    let mean = sum / n as f64;
    let sd = (sum2 / n as f64 - mean * mean).sqrt();
    assert!(differs);
    assert!((mean - (0.15 - MOUNT as f64)).abs() < 5e-4, "mean {mean}");
    // 0.5 % voltage noise is a few millimetres at 11.45 cm.
    assert!(sd > 3e-4 && sd < 5e-3, "sd {sd}");
}

#[test]
fn equal_wheel_speeds_go_straight_the_exact_distance() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 2, 1);
    for (w, steps) in [(2.0f32, 50u32), (6.14, 20), (-1.0, 30)] {
        let theta = if w > 0.0 { 0.0 } else { PI };
        s.set_pose(Pose::new(x, y, theta)).expect("free");
        for _ in 0..steps {
            assert!(!s.step(w, w).collided);
        }
        let want = x + theta.cos() * 0.0205 * w * 0.064 * steps as f32;
        let p = s.pose();
        assert!((p.x - want).abs() < 1e-5, "w {w}: x {} want {want}", p.x);
        assert!(
            (p.y - y).abs() < 1e-5 && (p.theta - theta).abs() < 1e-6,
            "{p:?}"
        );
    }
}

#[test]
fn opposite_wheel_speeds_turn_in_place() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 5, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    let w = 0.0205 * (2.0 - -2.0) / 0.052; // r(ωR − ωL)/axle
    for k in 1..=5 {
        s.step(-2.0, 2.0);
        let p = s.pose();
        let want = wrap_angle(w * 0.064 * k as f32);
        assert!(
            (p.theta - want).abs() < 1e-5,
            "step {k}: θ {} want {want}",
            p.theta
        );
        assert!((p.x - x).abs() < 1e-6 && (p.y - y).abs() < 1e-6, "{p:?}");
    }
}

#[test]
fn unequal_speeds_follow_the_circle_exactly() {
    let (mut s, m) = sim(
        &["#####", "#...#", "#.#.#", "#...#", "#####"],
        EpuckConfig::noiseless(),
    );
    let (x, y) = centre(&m, 1, 2);
    s.set_pose(Pose::new(x, y, FRAC_PI_2)).expect("free");
    let cfg = *s.config();
    let (v, w) = cfg.robot.body_velocity(1.0, 1.2);
    let radius = v / w; // turning centre to the left (west) of a north-facing robot
    let t = 3.0 * 0.064;
    for _ in 0..3 {
        s.step(1.0, 1.2);
    }
    let want = (
        x - radius + radius * (w * t).cos(),
        y + radius * (w * t).sin(),
    );
    let p = s.pose();
    assert!(
        (p.x - want.0).abs() < 1e-5 && (p.y - want.1).abs() < 1e-5,
        "{p:?} vs {want:?}"
    );
    assert!((p.theta - (FRAC_PI_2 + w * t)).abs() < 1e-5);
}

#[test]
fn speeds_clamp_to_the_motor_limit() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 2, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    s.step(100.0, f32::INFINITY);
    assert!((s.pose().x - (x + 0.0205 * 6.14 * 0.064)).abs() < 1e-6);
    s.step(f32::NAN, f32::NAN);
    assert!(
        (s.pose().x - (x + 0.0205 * 6.14 * 0.064)).abs() < 1e-6,
        "NaN means stop"
    );
}

#[test]
fn driving_into_a_wall_stops_at_contact_and_counts() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 8, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    let wall_x = 10.0 * 0.3; // east end of cell (col 9)
    let mut hits = 0;
    for _ in 0..200 {
        if s.step(6.0, 6.0).collided {
            hits += 1;
        }
    }
    let p = s.pose();
    assert!(
        p.x <= wall_x - 0.0355 && p.x > wall_x - 0.0355 - 1e-4,
        "stopped at {}",
        p.x
    );
    assert_eq!(s.collisions(), hits);
    // Every step after the last free one collides (pressing into the wall).
    let free_steps = ((wall_x - 0.0355 - x) / (0.0205 * 6.0 * 0.064)).floor() as u64;
    assert_eq!(hits, 200 - free_steps);
    assert_eq!(s.steps(), 200);
    // It may still turn at the wall, and drive away without a collision.
    assert!(!s.step(-2.0, 2.0).collided);
    s.set_pose(Pose::new(p.x, p.y, PI))
        .expect("touching is free");
    assert!(!s.step(2.0, 2.0).collided);
    assert!(s.pose().x < p.x);
}

#[test]
fn supervisor_refuses_bad_poses() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 5, 1);
    s.set_pose(Pose::new(x, y, 0.3)).expect("free");
    let before = s.pose();
    let refused = |s: &mut Sim, p: Pose| {
        assert!(s.set_pose(p).is_err(), "{p:?} accepted");
        assert_eq!(s.pose(), before);
    };
    refused(&mut s, Pose::new(x, y + 0.15 - 0.03, 0.0)); // overlaps the north wall
    refused(&mut s, Pose::new(x, y + 0.30, 0.0)); // inside the solid row
    refused(&mut s, Pose::new(-1.0, y, 0.0)); // outside the grid
    refused(&mut s, Pose::new(f32::NAN, y, 0.0));
    refused(&mut s, Pose::new(x, y, f32::INFINITY));
    assert!(matches!(
        s.set_pose(Pose::new(x, y + 0.13, 0.0)),
        Err(SimError::Overlap { .. })
    ));
    s.set_pose(Pose::new(x, y, 7.0)).expect("free");
    assert!(
        (s.pose().theta - (7.0 - 2.0 * PI)).abs() < 1e-6,
        "heading wrapped"
    );
    assert!(s.fits(x, y) && !s.fits(x, y + 0.13) && !s.fits(f32::NAN, 0.0));
}

#[test]
fn run_for_turns_half_a_circle_by_eq_4_4() {
    let (mut s, m) = sim(CORRIDOR, EpuckConfig::noiseless());
    let (x, y) = centre(&m, 5, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    // Eq. 4.4: Δt = Δθ·axle / (r·2·ω).
    let dt = PI * 0.052 / (0.0205 * 2.0 * 2.0);
    let n = s.substeps_for(dt);
    assert_eq!(n, (dt / 0.016).round() as u32);
    s.run_for(-2.0, 2.0, dt);
    let turn_per_substep = 0.0205 * 4.0 / 0.052 * 0.016;
    assert!(wrap_angle(s.pose().theta - PI).abs() <= turn_per_substep / 2.0 + 1e-4);
    assert_eq!(s.steps(), 0);
    assert_eq!(s.physics_steps(), n as u64);
    assert!((s.time_s() - n as f64 * 0.016).abs() < 1e-5);
    // Facing west now: the back sensor sees the east end wall… beyond range.
    assert!((s.readings()[2] - (0.15 - MOUNT)).abs() < 1e-3);
}

/// Walls changed between two steps draw no noise: a noisy run whose walls are put back
/// unchanged after every step is the run without, while `set_maze` (which senses) is not;
/// and the new walls are sensed from the next step on.
#[test]
fn set_maze_between_steps_draws_nothing() {
    let m = maze(CORRIDOR);
    let run = |swap: u8| {
        let mut s = Sim::new(&m, EpuckConfig::default(), 5).expect("a checked configuration");
        let (x, y) = centre(&m, 2, 1);
        s.set_pose(Pose::new(x, y, 0.0)).expect("free");
        let mut out = Vec::new();
        for _ in 0..20 {
            s.step(3.0, 3.0);
            match swap {
                1 => s.set_maze_between_steps(&m),
                2 => s.set_maze(&m),
                _ => {}
            }
            out.push((s.pose(), *s.readings()));
        }
        out
    };
    assert_eq!(run(0), run(1));
    assert_ne!(run(0), run(2));
    let mut s = Sim::new(&m, EpuckConfig::noiseless(), 1).expect("a checked configuration");
    let (x, y) = centre(&m, 4, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    let before = s.readings()[0];
    let blocked = m
        .with_blocked(vec![maze::Cell::new(5, 1)])
        .expect("valid block");
    s.set_maze_between_steps(&blocked);
    assert_eq!(s.readings()[0], before, "sensed at once");
    s.step(0.0, 0.0);
    assert!(
        s.readings()[0] < before,
        "the block is not sensed after a step"
    );
}

#[test]
fn set_maze_sees_a_new_block() {
    let m = maze(CORRIDOR);
    let mut s = Sim::new(&m, EpuckConfig::noiseless(), 1).expect("a checked configuration");
    let (x, y) = centre(&m, 4, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    assert!((s.readings()[0] - 0.30).abs() < 1e-6);
    let blocked = m
        .with_blocked(vec![maze::Cell::new(5, 1)])
        .expect("valid block");
    s.set_maze(&blocked);
    assert_eq!(s.pose(), Pose::new(x, y, 0.0));
    assert!(
        (s.readings()[0] - (0.15 - MOUNT)).abs() < 1e-3,
        "{:?}",
        s.readings()
    );
}

/// A new maze on another grid (two rows more, so the same point is another row and
/// another cell index) is sensed and driven in as a simulator built on it would.
#[test]
fn set_maze_to_another_grid_senses_and_moves_in_the_new_one() {
    let m = maze(CORRIDOR);
    let mut s = Sim::new(&m, EpuckConfig::noiseless(), 1).expect("a checked configuration");
    let (x, y) = centre(&m, 4, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    // The corridor's row 1 is row 3 of this grid; its row 1 is another corridor.
    let other = maze(&[
        "###########",
        "#.........#",
        "#####.#####",
        "#.....#####",
        "###########",
    ]);
    assert_eq!(centre(&other, 4, 3), (x, y));
    s.set_maze(&other);
    let mut fresh = Sim::new(&other, EpuckConfig::noiseless(), 1).expect("a checked configuration");
    fresh.set_pose(Pose::new(x, y, 0.0)).expect("free");
    assert_eq!(s.true_distances(), fresh.true_distances());
    // Forward to the dead end two cells on (x = 1.8 m): stopped there in both.
    for _ in 0..100 {
        s.step(6.0, 6.0);
        fresh.step(6.0, 6.0);
    }
    assert_eq!(s.pose(), fresh.pose());
    assert!(
        s.collisions() > 0,
        "the new grid's dead end did not stop the robot"
    );
}

/// Drives `n` steps of random actions from the maze's start; returns the poses.
fn trajectory(seed: u64, config: EpuckConfig, n: usize) -> Vec<Pose> {
    let m = maze(LOOPS);
    let mut s = Sim::new(&m, config, seed).expect("a checked configuration");
    let (x, y) = centre(&m, 3, 1);
    s.set_pose(Pose::new(x, y, 0.0)).expect("free");
    let mut rng = Pcg32::seed_from_u64(99);
    (0..n)
        .map(|_| {
            s.step(rng.random_range(-3.0..6.0), rng.random_range(-3.0..6.0));
            s.pose()
        })
        .collect()
}

#[test]
fn same_seed_same_trajectory_different_seeds_differ() {
    let cfg = EpuckConfig::default();
    assert_eq!(trajectory(5, cfg, 500), trajectory(5, cfg, 500));
    assert_ne!(trajectory(5, cfg, 500), trajectory(6, cfg, 500));
    // Without noise and slip the seed does not matter.
    let quiet = EpuckConfig::noiseless();
    assert_eq!(trajectory(5, quiet, 500), trajectory(6, quiet, 500));
}

#[test]
fn readings_depend_on_the_seed_only_through_noise() {
    let m = maze(LOOPS);
    let read = |seed, cfg| {
        let mut s = Sim::new(&m, cfg, seed).expect("a checked configuration");
        s.step(2.0, 2.0);
        *s.readings()
    };
    assert_eq!(
        read(1, EpuckConfig::default()),
        read(1, EpuckConfig::default())
    );
    assert_ne!(
        read(1, EpuckConfig::default()),
        read(2, EpuckConfig::default())
    );
    assert_eq!(
        read(1, EpuckConfig::noiseless()),
        read(2, EpuckConfig::noiseless())
    );
}

/// FNV-1a over the bits of every pose and reading of 3000 random steps in the loops
/// maze, noise and slip on.
fn fingerprint(seed: u64) -> u64 {
    let m = maze(LOOPS);
    let mut s = Sim::new(&m, EpuckConfig::default(), seed).expect("a checked configuration");
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |v: f32| {
        h ^= v.to_bits() as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for _ in 0..3000 {
        if s.step(rng.random_range(-3.0..6.0), rng.random_range(-3.0..6.0))
            .collided
        {
            let (x, y) = centre(&m, 3, 1);
            s.set_pose(Pose::new(x, y, rng.random_range(-PI..PI)))
                .expect("free");
        }
        let p = s.pose();
        for v in [p.x, p.y, p.theta]
            .into_iter()
            .chain(s.readings().iter().copied())
        {
            eat(v);
        }
    }
    h
}

/// One seed, one run on every platform: this value was computed natively (x86-64) and
/// the same test runs as wasm under node (`wasm-pack test --node crates/sim`), so a
/// divergence between the two fails there. A deliberate change to the physics changes
/// it too: update it then.
#[test]
fn trajectories_are_bit_identical_across_platforms() {
    assert_eq!(fingerprint(11), fingerprint(11));
    assert_eq!(
        fingerprint(11),
        GOLDEN_FINGERPRINT,
        "got {:#x}",
        fingerprint(11)
    );
}

/// See [`trajectories_are_bit_identical_across_platforms`].
const GOLDEN_FINGERPRINT: u64 = 0xebd7_c16a_80c7_6fcf;

/// Smallest distance from `(x, y)` to any wall segment, computed straight from the
/// maze's segment list (independently of the simulator's per-cell buckets). Used by the
/// native property tests only.
#[cfg(not(target_arch = "wasm32"))]
fn clearance(m: &maze::Maze, x: f32, y: f32) -> f32 {
    m.wall_segments()
        .iter()
        .map(|s| {
            let (ax, ay, bx, by) = (s.a.0 as f64, s.a.1 as f64, s.b.0 as f64, s.b.1 as f64);
            let (px, py) = (x as f64 - ax, y as f64 - ay);
            let (dx, dy) = (bx - ax, by - ay);
            let t = ((px * dx + py * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            ((px - t * dx).powi(2) + (py - t * dy).powi(2)).sqrt() as f32
        })
        .fold(f32::INFINITY, f32::min)
}

#[cfg(not(target_arch = "wasm32"))]
mod property {
    use super::{EpuckConfig, LOOPS, PI, Pcg32, Pose, Sim, clearance, maze};
    use proptest::prelude::*;
    use rand::{Rng as _, SeedableRng as _};

    proptest! {
        #![proptest_config(ProptestConfig { cases: 100, ..ProptestConfig::default() })]

        /// 100 cases × 1000 random actions = 10⁵ steps from random free poses, noise and
        /// slip on: the body never overlaps a wall.
        #[test]
        fn the_body_never_overlaps_a_wall(seed in any::<u64>(), pick in any::<u64>()) {
            let m = maze(LOOPS);
            let mut s = Sim::new(&m, EpuckConfig::default(), seed).expect("a checked configuration");
            let mut rng = Pcg32::seed_from_u64(pick);
            let (w, h) = (m.cols() as f32 * m.cell_size, m.rows() as f32 * m.cell_size);
            let mut placed = false;
            while !placed {
                let p = Pose::new(rng.random_range(0.0..w), rng.random_range(0.0..h), rng.random_range(-PI..PI));
                let c = clearance(&m, p.x, p.y);
                let free = m.cell_at(p.x, p.y).is_some_and(|c| !m.is_solid(c)) && c >= 0.0355;
                let accepted = s.set_pose(p).is_ok();
                if (c - 0.0355).abs() > 1e-5 {
                    prop_assert_eq!(free, accepted, "set_pose disagrees with the geometry at {:?}", p);
                }
                placed = accepted;
            }
            for _ in 0..1000 {
                let (l, r) = (rng.random_range(-7.0..7.0), rng.random_range(-7.0..7.0));
                let steps = rng.random_range(1..6);
                for _ in 0..steps {
                    s.step(l, r);
                    let p = s.pose();
                    let c = clearance(&m, p.x, p.y);
                    prop_assert!(c >= 0.0355 - 1e-5, "overlap at {:?}: clearance {}", p, c);
                    prop_assert!(m.cell_at(p.x, p.y).is_some_and(|c| !m.is_solid(c)));
                }
            }
        }
    }
}

/// The Khepera IV in the 1 m arena of Appendix B, `[0, 1]²`.
fn khepera(config: KheperaConfig) -> (Sim<KheperaConfig>, ()) {
    (
        Sim::room(1.0, config, 1).expect("a checked configuration"),
        (),
    )
}

#[test]
fn khepera_reads_counts_and_metres_from_its_shell() {
    let (mut s, _) = khepera(KheperaConfig::noiseless());
    // Centre of the arena facing east: every wall is 0.5 m from the centre, 0.43 m from
    // the sensors on the 70 mm shell.
    s.set_pose(Pose::new(0.5, 0.5, 0.0)).expect("free");
    let r = *s.readings();
    for (i, &v) in r[..KHEPERA_IR_COUNT].iter().enumerate() {
        assert_eq!(
            v, 120.0,
            "IR {i} beyond 20 cm reads the table's last value: {r:?}"
        );
    }
    for i in [8, 10, 11] {
        assert!((r[i] - 0.43).abs() < 1e-5, "US {i} head-on: {r:?}");
    }
    // The ±45° sonars meet the walls 45° off the normal: echo lost, 2 m.
    assert_eq!((r[9], r[12]), (2.0, 2.0), "{r:?}");
    // 5 cm in front of the east wall: front IR 500 counts (table row 0.05 m).
    s.set_pose(Pose::new(1.0 - 0.07 - 0.05, 0.5, 0.0))
        .expect("free");
    let r = *s.readings();
    assert!((r[0] - 500.0).abs() < 1e-2, "{r:?}");
    // 0.05 m is below the sonar's 0.25 m: it reads 0.25.
    assert_eq!(r[8], 0.25);
    assert!((s.true_distances()[0] - 0.05).abs() < 1e-5);
    // Rays are drawn from the centre through the shell to the true hit.
    assert!(
        (s.ray_ends()[0].0 - 1.0).abs() < 1e-5,
        "{:?}",
        s.ray_ends()[0]
    );
}

#[test]
fn khepera_noise_scales_with_the_table_and_the_seed() {
    let (mut s, _) = khepera(KheperaConfig {
        slip_sigma: 0.0,
        ..KheperaConfig::default()
    });
    let (mut sum, mut sum2, n) = (0.0f64, 0.0f64, 4000);
    for _ in 0..n {
        s.set_pose(Pose::new(0.5, 0.5, 0.0)).expect("free");
        let v = s.readings()[8] as f64; // front sonar, 0.43 m
        sum += v;
        sum2 += v * v;
    }
    let mean = sum / n as f64;
    let sd = (sum2 / n as f64 - mean * mean).sqrt();
    // σ fraction interpolated between 8 % at 0.25 m and 1 % at 2 m: 7.28 % at 0.43 m.
    let want = 0.43 * (0.08 + (0.01 - 0.08) * (0.43 - 0.25) / 1.75);
    assert!((mean - 0.43).abs() < 2e-3, "mean {mean}");
    assert!((sd - want).abs() < 0.1 * want, "sd {sd}, want {want}");
}

#[test]
fn khepera_drives_with_its_own_geometry_and_stops_at_walls() {
    let (mut s, _) = khepera(KheperaConfig::noiseless());
    s.set_pose(Pose::new(0.5, 0.5, 0.0)).expect("free");
    let w = 5.0;
    for _ in 0..10 {
        s.step(w, w);
    }
    let want = 0.5 + 0.021 * w * 0.064 * 10.0;
    assert!((s.pose().x - want).abs() < 1e-5, "{:?}", s.pose());
    for _ in 0..200 {
        s.step(w, w);
    }
    assert!(
        (s.pose().x - (1.0 - 0.0704)).abs() < 1e-4,
        "stopped at the body radius: {:?}",
        s.pose()
    );
    assert!(s.collisions() > 0);
    // Turning in place: ω = r(ωR − ωL)/axle with the 105.4 mm axle.
    s.set_pose(Pose::new(0.5, 0.5, 0.0)).expect("free");
    s.step(-2.0, 2.0);
    assert!((s.pose().theta - 0.021 * 4.0 / 0.1054 * 0.064).abs() < 1e-5);
}

#[test]
fn sim_configs_out_of_range_are_refused_naming_the_field() {
    #[track_caller]
    fn check(c: EpuckConfig, expect: &str) {
        match c.check() {
            Ok(()) => assert_eq!(expect, "", "accepted"),
            Err(e) => assert!(e.to_string().starts_with(expect), "{e} vs {expect:?}"),
        }
    }
    let d = EpuckConfig::default();
    check(d, "");
    check(EpuckConfig::noiseless(), "");
    check(
        EpuckConfig {
            physics_dt: f32::NAN,
            ..d
        },
        "physics_dt must be in (0, 0.1], got NaN",
    );
    check(
        EpuckConfig { substeps: 0, ..d },
        "substeps must be in 1 ..= 100, got 0",
    );
    check(
        EpuckConfig {
            voltage_noise: -0.1,
            ..d
        },
        "voltage_noise must be in [0, 1]",
    );
    // 50 rad/s × 20.5 mm × 50 ms = 51 mm per sub-step, more than the 35.5 mm radius.
    check(
        EpuckConfig {
            physics_dt: 0.05,
            robot: DiffDrive {
                max_wheel_speed: 50.0,
                ..DiffDrive::EPUCK
            },
            ..d
        },
        "max_wheel_speed × wheel_radius × physics_dt must be in [0, 0.0355)",
    );
}

#[test]
fn simulators_are_built_from_checked_configurations_only() {
    let m = maze(CORRIDOR);
    let bad = EpuckConfig {
        substeps: 0,
        ..EpuckConfig::default()
    };
    let Err(err) = Sim::new(&m, bad, 1) else {
        panic!("accepted")
    };
    assert_eq!(err.to_string(), "substeps must be in 1 ..= 100, got 0");
    let bad = EpuckConfig {
        slip_sigma: f32::NAN,
        ..EpuckConfig::default()
    };
    assert!(Sim::new(&m, bad, 1).is_err());

    KheperaConfig::default()
        .check()
        .expect("the default passes");
    KheperaConfig::noiseless()
        .check()
        .expect("the noiseless one too");
    for (bad, field) in [
        (
            KheperaConfig {
                noise_scale: f32::INFINITY,
                ..KheperaConfig::default()
            },
            "noise_scale",
        ),
        (
            KheperaConfig {
                sensor_offset: -0.1,
                ..KheperaConfig::default()
            },
            "sensor_offset",
        ),
        (
            KheperaConfig {
                physics_dt: 0.0,
                ..KheperaConfig::default()
            },
            "physics_dt",
        ),
    ] {
        let Err(err) = Sim::room(2.0, bad, 1) else {
            panic!("accepted {field}")
        };
        let err = err.to_string();
        assert!(err.starts_with(field), "{err}");
    }
}

/// A wall as its two end points, as `maze::Maze::wall_segments` gives them.
type WallEnds = ((f32, f32), (f32, f32));

/// The first wall along a ray, computed in `f64` over every wall of the maze by solving
/// `o + t·d = a + u·(b − a)` (Cramer's rule): the distance (or `max`) and the incidence.
/// The reference for [`ray_cast_agrees_with_an_exact_cast_over_every_wall`].
fn exact_cast(walls: &[WallEnds], o: Vector, d: Vector, max: f32) -> (f32, f32) {
    let (ox, oy, dx, dy) = (o.x as f64, o.y as f64, d.x as f64, d.y as f64);
    let (mut best, mut incidence) = (max as f64, 1.0f64);
    for &((ax, ay), (bx, by)) in walls {
        let (ax, ay, ex, ey) = (ax as f64, ay as f64, (bx - ax) as f64, (by - ay) as f64);
        let denom = dx * ey - dy * ex;
        if denom == 0.0 {
            continue;
        }
        let (px, py) = (ax - ox, ay - oy);
        let t = (px * ey - py * ex) / denom;
        let u = (px * dy - py * dx) / denom;
        if t >= 0.0 && t < best && (0.0..=1.0).contains(&u) {
            best = t;
            incidence = (denom / (ex * ex + ey * ey).sqrt()).abs();
        }
    }
    (best as f32, incidence as f32)
}

/// The ray cast agrees with an exact one run over every wall of the maze (so also
/// checking that a cell's ray list misses no wall a ray from it can reach): on random
/// rays of the E-puck's reach from random points of open cells, in the thesis' mazes and
/// random ones, the distance within 1e-5 m and the incidence within 1e-4. A ray passing
/// within 2·10⁻⁵ m of a wall's end point is left out: there, whether it hits is decided
/// by f32 rounding (and by the cast's end margin), not by the geometry.
#[test]
fn ray_cast_agrees_with_an_exact_cast_over_every_wall() {
    let mut mazes = vec![
        maze::Maze::from_json("maze1", include_bytes!("../../../mazes/maze1.json")).expect("valid"),
        maze::Maze::from_json("maze2", include_bytes!("../../../mazes/maze2.json")).expect("valid"),
        maze::Maze::from_json("city", include_bytes!("../../../mazes/city.json")).expect("valid"),
        maze(LOOPS),
    ];
    mazes.extend((0..3).filter_map(|s| maze::random::generate(s, 4, 3)));
    assert!(mazes.len() >= 6, "random mazes missing");
    let config = EpuckConfig::default();
    let reach = config.ray_reach();
    let mut rng = Pcg32::seed_from_u64(3);
    let (mut hits, mut ambiguous, mut rays) = (0u32, 0u32, 0u32);
    for m in &mazes {
        let walls = walls_of(m, &config);
        let all: Vec<WallEnds> = m.wall_segments().iter().map(|s| (s.a, s.b)).collect();
        let open: Vec<maze::Cell> = m.cells().filter(|&c| !m.is_solid(c)).collect();
        for _ in 0..20_000 {
            let cell = open[rng.random_range(0..open.len())];
            let (cx, cy) = m.cell_center(cell);
            let h = 0.5 * m.cell_size * 0.999;
            let o = Vector::new(cx + rng.random_range(-h..h), cy + rng.random_range(-h..h));
            let a: f32 = rng.random_range(-PI..PI);
            let dir = Vector::new(libm::cosf(a), libm::sinf(a));
            rays += 1;
            let grazes = all.iter().any(|&(p, q)| {
                [p, q].iter().any(|&(x, y)| {
                    walls::dist2_point_segment(Vector::new(x, y), o, o + dir * reach) < 4e-10
                })
            });
            if grazes {
                ambiguous += 1;
                continue;
            }
            let (want, want_inc) = exact_cast(&all, o, dir, reach);
            let (got, inc) = walls.ray_walls(o.x, o.y).cast(o, dir, reach);
            assert!(
                (got - want).abs() <= 1e-5 && (inc - want_inc).abs() <= 1e-4,
                "{}: ray from {o:?} along {dir:?}: {got} m at incidence {inc}, \
                 exactly {want} m at {want_inc}",
                m.name
            );
            hits += (want < reach) as u32;
        }
    }
    // Most rays of a sensor's reach hit a wall in a corridor maze; few graze an end.
    assert!(hits > rays / 2, "only {hits} of {rays} rays hit a wall");
    assert!(
        ambiguous < rays / 100,
        "{ambiguous} of {rays} rays graze a wall's end"
    );
}
