//! `hrlnav bench [--maze FILE] [--seconds S] [--seed N]`: drives the simulated E-puck
//! with random actions — the 9 wheel-speed pairs of Table 3.3, each held for 1–8
//! control steps — noise and slip on, re-teleporting to a random start after every
//! collision, and reports the simulator's speed on one thread: control steps per wall
//! second and simulated seconds per wall second.
//!
//! `hrlnav bench --train FILE [--episodes N] [--repeat K]`: runs the work of `hrlnav
//! train --maze FILE --episodes N` (training, the oracle, the greedy evaluation) `K`
//! times in this process, through the train command's own code, and reports for each
//! run the wall-clock and CPU seconds (every thread of the process), the training's
//! share, and the simulated control steps per second of training. Figures, not a test:
//! on a shared machine they vary with the load, so the best and the median are given.

use std::path::PathBuf;
use std::time::Instant;

use maze::Maze;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use serde_json::{Value, json};
use sim::{EpuckConfig, Platform, Pose, Sim};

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
    /// Benchmark `hrlnav train` on this maze instead of random driving.
    #[arg(long)]
    train: Option<PathBuf>,
    /// With `--train`: training episodes (maze 2 in the thesis: 500).
    #[arg(long, default_value_t = 500, value_parser = crate::limits::count(1, crate::limits::EPISODES))]
    episodes: usize,
    /// With `--train`: how many times to run the work. At most 100.
    #[arg(long, default_value_t = 3, value_parser = crate::limits::count(1, 100))]
    repeat: usize,
    /// With `--train`: the low level (`sim`, the simulated E-puck, or `topo`).
    #[arg(long = "low-level", value_enum, default_value_t = crate::train::LowLevelKind::Sim)]
    low_level: crate::train::LowLevelKind,
    /// With `--train`: the low-level tables for `--low-level sim`.
    #[arg(long, default_value = "web/tables")]
    skills: PathBuf,
}

/// `hrlnav train`'s arguments, parsed from a command line the benchmark writes.
#[derive(clap::Parser)]
struct TrainCommand {
    #[command(flatten)]
    args: crate::train::Args,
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

/// CPU seconds every live thread of this process has run (Linux
/// `/proc/self/task/*/schedstat`; `None` elsewhere). The rayon workers live as long as
/// the process, so a difference of two readings counts their work.
fn process_cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let path = task.ok()?.path().join("schedstat");
        let text = std::fs::read_to_string(path).ok()?;
        ns += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// The median of a non-empty list (the mean of the middle two for an even length).
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// The load average over the last minute (Linux `/proc/loadavg`).
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// `--train`: the train command's work, `args.repeat` times.
fn run_train(args: &Args, maze: &std::path::Path) -> CmdResult {
    use clap::Parser;
    let low = match args.low_level {
        crate::train::LowLevelKind::Sim => "sim",
        crate::train::LowLevelKind::Topo => "topo",
    };
    let argv: Vec<String> = [
        "train",
        "--maze",
        &maze.display().to_string(),
        "--episodes",
        &args.episodes.to_string(),
        "--seed",
        &args.seed.to_string(),
        "--low-level",
        low,
        "--skills",
        &args.skills.display().to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let control_dt = EpuckConfig::default().control_dt() as f64;
    let load_before = load_average();
    let (mut runs, mut walls, mut cpus) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..args.repeat {
        let cmd = TrainCommand::try_parse_from(&argv).map_err(|e| e.to_string())?;
        let cpu0 = process_cpu_seconds();
        let t0 = Instant::now();
        let report = crate::train::run(cmd.args)?;
        let wall = t0.elapsed().as_secs_f64();
        let cpu = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
        let train_wall = report.json["train_wall_s"].as_f64().unwrap_or(f64::NAN);
        let sim_s: f64 = report.json["time_per_episode_s"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_f64)
            .sum();
        let steps = sim_s / control_dt;
        walls.push(wall);
        if let Some(c) = cpu {
            cpus.push(c);
        }
        runs.push(json!({
            "wall_s": wall,
            "cpu_s": cpu,
            "train_wall_s": train_wall,
            "evaluation_wall_s": wall - train_wall,
            "train_sim_s": sim_s,
            "train_control_steps": steps,
            "train_steps_per_s": steps / train_wall,
        }));
        last = Some(report.json);
    }
    let last = last.unwrap_or(Value::Null);
    let best_wall = walls.iter().copied().fold(f64::INFINITY, f64::min);
    let best_cpu = cpus.iter().copied().fold(f64::INFINITY, f64::min);
    let json = json!({
        "ok": true,
        "command": argv.join(" "),
        "maze": last["maze"],
        "low_level": last["low_level"],
        "episodes": args.episodes,
        "seed": args.seed,
        "threads": rayon::current_num_threads(),
        "load_average_1min": load_before,
        "runs": runs,
        "best_wall_s": best_wall,
        "median_wall_s": median(&walls),
        "best_cpu_s": (!cpus.is_empty()).then_some(best_cpu),
        "median_cpu_s": (!cpus.is_empty()).then(|| median(&cpus)),
        "all_within_5pct_of_oracle": last["all_within_5pct_of_oracle"],
    });
    let mut text = format!(
        "bench: hrlnav {} — {} run(s), {} threads, load average {}\n",
        argv.join(" "),
        args.repeat,
        rayon::current_num_threads(),
        load_before.map_or("n/a".into(), |l| format!("{l:.2}")),
    );
    for r in json["runs"].as_array().into_iter().flatten() {
        let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        text.push_str(&format!(
            "  wall {:.3} s  CPU {:.3} s  (training {:.3} s wall, {:.0} control steps, {:.0} steps/s; evaluation {:.3} s wall)\n",
            f("wall_s"),
            f("cpu_s"),
            f("train_wall_s"),
            f("train_control_steps"),
            f("train_steps_per_s"),
            f("evaluation_wall_s"),
        ));
    }
    text.push_str(&format!(
        "  best wall {best_wall:.3} s, median {:.3} s; best CPU {}, median {}\n",
        median(&walls),
        if cpus.is_empty() {
            "n/a".into()
        } else {
            format!("{best_cpu:.3} s")
        },
        if cpus.is_empty() {
            "n/a".into()
        } else {
            format!("{:.3} s", median(&cpus))
        },
    ));
    Ok(Report {
        json,
        text,
        status: 0,
    })
}

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    if let Some(maze) = args.train.clone() {
        return run_train(&args, &maze);
    }
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(format!(
            "--seconds must be a positive number, not {}",
            args.seconds
        ));
    }
    let m = Maze::load(&args.maze).map_err(|e| e.to_string())?;
    let config = if args.noiseless {
        EpuckConfig::noiseless()
    } else {
        EpuckConfig::default()
    };
    let mut sim = Sim::new(&m, config, args.seed).map_err(|e| format!("simulator: {e}"))?;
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
