//! `hrlnav bench [--maze FILE] [--seconds S] [--seed N]`: drives the simulated E-puck
//! with random actions — the 9 wheel-speed pairs of Table 3.3, each held for 1–8
//! control steps — noise and slip on, re-teleporting to a random start after every
//! collision, and reports the simulator's speed on one thread: control steps per wall
//! second and simulated seconds per wall second.

use std::path::PathBuf;
use std::time::Instant;

use maze::Maze;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use serde_json::json;
use sim::{Pose, Sim, SimConfig};

use crate::output::{CmdResult, Report};

/// Table 3.3: (left, right) wheel speeds in rad/s of F, LL, LR, ML, MR, L, R, HL, HR.
const ACTIONS: [(f32, f32); 9] = [
    (2.0, 2.0),
    (1.5, 2.0),
    (2.0, 1.5),
    (1.0, 2.0),
    (2.0, 1.0),
    (0.0, 2.0),
    (2.0, 0.0),
    (-2.0, 2.0),
    (2.0, -2.0),
];

/// Control steps between two looks at the clock.
const CLOCK_EVERY: u64 = 4096;

/// Arguments of `hrlnav bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Maze file to drive in.
    #[arg(long, default_value = "mazes/city.json")]
    maze: PathBuf,
    /// Wall-clock seconds to run for. At most 3600.
    #[arg(long, default_value_t = 3.0, value_parser = crate::limits::seconds(crate::limits::BENCH_SECONDS))]
    seconds: f64,
    /// Seed of the simulator and of the action choice.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Switch sensor noise and wheel slip off.
    #[arg(long)]
    noiseless: bool,
}

/// The start poses of the maze (or its first open cell facing east if it has none).
fn start_poses(m: &Maze) -> Vec<Pose> {
    let mut poses: Vec<Pose> = m
        .starts
        .iter()
        .map(|s| {
            let (x, y) = m.cell_center(s.cell);
            Pose::new(x, y, s.heading.angle())
        })
        .collect();
    if poses.is_empty()
        && let Some(c) = m.cells().find(|&c| !m.is_solid(c))
    {
        let (x, y) = m.cell_center(c);
        poses.push(Pose::new(x, y, 0.0));
    }
    poses
}

/// CPU time this thread has run, seconds (Linux `/proc/thread-self/schedstat`; `None`
/// elsewhere). On a shared machine steps per CPU second is the steadier figure.
fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(format!(
            "--seconds must be a positive number, not {}",
            args.seconds
        ));
    }
    let m = Maze::load(&args.maze).map_err(|e| e.to_string())?;
    let config = if args.noiseless {
        SimConfig::noiseless()
    } else {
        SimConfig::default()
    };
    let mut sim = Sim::new(&m, config, args.seed);
    let starts = start_poses(&m);
    let mut rng = Pcg32::seed_from_u64(args.seed ^ 0x9E37_79B9_7F4A_7C15);
    let mut teleports = 0u64;
    let (mut action, mut hold) = (ACTIONS[0], 0u32);

    let cpu0 = thread_cpu_seconds();
    let t0 = Instant::now();
    let mut steps = 0u64;
    let elapsed = loop {
        for _ in 0..CLOCK_EVERY {
            if hold == 0 {
                action = ACTIONS[rng.random_range(0..ACTIONS.len())];
                hold = rng.random_range(1..=8);
            }
            hold -= 1;
            if sim.step(action.0, action.1).collided && !starts.is_empty() {
                let p = starts[rng.random_range(0..starts.len())];
                if sim.set_pose(p).is_ok() {
                    teleports += 1;
                }
            }
        }
        steps += CLOCK_EVERY;
        let e = t0.elapsed().as_secs_f64();
        if e >= args.seconds {
            break e;
        }
    };

    let cpu = cpu0
        .zip(thread_cpu_seconds())
        .map(|(a, b)| b - a)
        .filter(|&c| c > 0.0);
    let steps_per_s = steps as f64 / elapsed;
    let steps_per_cpu_s = cpu.map(|c| steps as f64 / c);
    let sim_seconds = sim.time_s();
    let realtime_factor = sim_seconds / elapsed;
    let json = json!({
        "ok": true,
        "maze": m.name,
        "maze_file": args.maze.display().to_string(),
        "seed": args.seed,
        "noise_and_slip": !args.noiseless,
        "threads": 1,
        "steps": steps,
        "wall_seconds": elapsed,
        "sim_seconds": sim_seconds,
        "steps_per_s": steps_per_s,
        "cpu_seconds": cpu,
        "steps_per_cpu_s": steps_per_cpu_s,
        "realtime_factor": realtime_factor,
        "collisions": sim.collisions(),
        "teleports": teleports,
        "wall_segments": sim.wall_segments().count(),
    });
    let text = format!(
        "bench {} ({}): {} control steps in {:.2} s on one thread\n  \
         {:.0} steps/s ({} per CPU second), realtime factor {:.0}× ({:.0} simulated s), {} collisions\n",
        m.name,
        args.maze.display(),
        steps,
        elapsed,
        steps_per_s,
        steps_per_cpu_s.map_or_else(|| "n/a".to_string(), |r| format!("{r:.0}")),
        realtime_factor,
        sim_seconds,
        sim.collisions(),
    );
    Ok(Report {
        json,
        text,
        status: 0,
    })
}
