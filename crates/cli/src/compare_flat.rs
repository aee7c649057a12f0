//! `hrlnav compare-flat`: the hierarchical learner against a flat one on the same task
//! (§5.2's "compared to other approaches", beyond the thesis). Both train towards one
//! goal from the maze's starts with Eq. 4.1's time reward, and every `--check-every`
//! episodes their greedy policy is driven from every start; a learner stops once every
//! start is within `--within` of its optimum (or at its episode cap). The report gives
//! for each: episodes, decisions, simulated hours of experience and wall-clock seconds
//! of training to get there, and the final worst ratio.
//!
//! The hierarchical learner is [`hierarchy::Trainer`] on the chosen low level, judged
//! against the oracle; the flat one is [`hierarchy::flat::FlatLearner`] on the same low
//! level — the corridor-time model at cell scale ([`FlatWorld`]), judged against its own
//! Dijkstra optimum, or the simulated E-puck ([`SimFlat`]), judged against the
//! hierarchical oracle's time (or a faster flat route's, see [`flat`]).
//!
//! `hrlnav growth` runs the comparison over mazes of growing size and writes the table
//! and the log-log plot of cost against junctions.

use std::path::PathBuf;
use std::time::Instant;

use hierarchy::flat::{FlatDrive, FlatDynamics, FlatLearner, FlatWorld};
use hierarchy::flat_sim::SimFlat;
use hierarchy::{CorridorTimeConfig, Task, Trainer, World};
use serde_json::{Value, json};
use sim::EpuckConfig;
use skills::DriverConfig;

use crate::output::{CmdResult, Report};
use crate::train::{Common, LowLevelKind, load_maze, low_level, oracle, pick_goal, skills_for};

/// The stopping rule shared by `compare-flat` and `growth`.
#[derive(clap::Args, Clone, Debug)]
pub struct Budget {
    /// Judge the greedy policies every this many episodes.
    #[arg(long, default_value_t = 10)]
    pub check_every: usize,
    /// Stop once every start's greedy time is within this fraction of the optimum.
    #[arg(long, default_value_t = 0.05)]
    pub within: f32,
    /// Most episodes of the hierarchical learner.
    #[arg(long, default_value_t = 20_000)]
    pub max_episodes: usize,
    /// Most episodes of the flat learner.
    #[arg(long, default_value_t = 200_000)]
    pub max_flat_episodes: usize,
}

/// Arguments of `hrlnav compare-flat`.
#[derive(clap::Args)]
pub struct Args {
    /// The maze file.
    #[arg(long)]
    maze: PathBuf,
    /// The goal (may be left out when the maze has one goal).
    #[arg(long)]
    goal: Option<String>,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    budget: Budget,
}

/// One learner's cost to reach the target.
fn cost_json(
    episodes: usize,
    decisions: u64,
    sim_s: f64,
    wall_s: f64,
    reached: bool,
    worst: Option<f64>,
) -> Value {
    json!({
        "episodes": episodes, "decisions": decisions, "sim_hours": sim_s / 3600.0,
        "train_wall_s": wall_s, "reached_target": reached, "worst_ratio": worst,
    })
}

/// The oracle's time of each flat start (the hierarchical start state of the same pose;
/// `None` where there is none or the oracle has no route).
type StartTimes = Vec<Option<f32>>;

/// The oracle's time of every start of `fw`, from the hierarchical `world`.
fn oracle_of_flat_starts(
    fw: &FlatWorld,
    world: &World,
    oracle: &hierarchy::Oracle,
    goal: maze::GoalId,
) -> StartTimes {
    fw.starts()
        .iter()
        .map(|&fs| {
            let (c, h) = fw.pose(fs);
            let hs = world.start_states().iter().copied().find(|&s| {
                let st = world.state(s);
                st.cell == c && st.heading == h
            })?;
            oracle.time(world, hs, goal)
        })
        .collect()
}

/// The hierarchical learner until every start is within the target of the oracle; its
/// report and the oracle's time of every flat start.
fn hierarchical(
    common: &Common,
    maze: &maze::Maze,
    goal: maze::GoalId,
    budget: &Budget,
    fw: &FlatWorld,
) -> Result<(Value, StartTimes), String> {
    let world = World::new(maze);
    let mut ll = low_level(common, maze, common.seed)?;
    let mut trainer = Trainer::new(
        world.clone(),
        goal,
        world.start_states().to_vec(),
        common.config(Task::SingleGoal),
        common.seed,
    )
    .map_err(|e| e.to_string())?;
    trainer.set_path_config(common.preset().path_config());
    let oracle = oracle(common, trainer.config(), maze, &world)?;
    let flat_targets = oracle_of_flat_starts(fw, &world, &oracle, goal);
    let optimum: Vec<Option<f32>> = trainer
        .starts()
        .iter()
        .map(|&s| oracle.time(&world, s, goal))
        .collect();
    let worst = |t: &Trainer, ll: &mut dyn hierarchy::LowLevel| -> Option<f64> {
        let mut worst = 0.0f64;
        for (&s, o) in t.starts().iter().zip(&optimum) {
            let run = t.greedy(ll, s);
            let o = (*o)?;
            if !run.reached {
                return None;
            }
            worst = worst.max(f64::from(run.time_s / o));
        }
        Some(worst)
    };
    let (mut wall, mut decisions, mut sim_s) = (0.0f64, 0u64, 0.0f64);
    let mut last = None;
    let mut episodes = 0;
    let mut reached = false;
    while episodes < budget.max_episodes {
        let t0 = Instant::now();
        for _ in 0..budget.check_every.max(1) {
            let e = trainer
                .run_episode(ll.as_mut())
                .map_err(|e| e.to_string())?;
            decisions += e.steps as u64;
            sim_s += f64::from(e.time_s);
            episodes += 1;
        }
        wall += t0.elapsed().as_secs_f64();
        last = worst(&trainer, ll.as_mut());
        if last.is_some_and(|w| w <= 1.0 + f64::from(budget.within)) {
            reached = true;
            break;
        }
    }
    let mut v = cost_json(episodes, decisions, sim_s, wall, reached, last);
    v["states"] = json!(world.len());
    v["low_level"] = json!(ll.name());
    v["oracle_s"] = json!(optimum);
    Ok((v, flat_targets))
}

/// Drives the flat learner until every start's greedy time is within the target of
/// `target` (per start), or the episode cap.
fn flat_training<D: FlatDynamics>(
    learner: &mut FlatLearner<D>,
    target: &[Option<f32>],
    budget: &Budget,
) -> Result<Value, String> {
    let starts = learner.world().starts().to_vec();
    let worst = |l: &mut FlatLearner<D>| -> Result<Option<f64>, String> {
        let mut worst = 0.0f64;
        for (&s, o) in starts.iter().zip(target) {
            let run = l.greedy(s).map_err(|e| e.to_string())?;
            let Some(o) = *o else { return Ok(None) };
            if !run.reached {
                return Ok(None);
            }
            worst = worst.max(f64::from(run.time_s / o));
        }
        Ok(Some(worst))
    };
    let (mut wall, mut decisions, mut sim_s) = (0.0f64, 0u64, 0.0f64);
    let (mut lost, mut wrong, mut collided, mut lost_episodes) = (0u64, 0u64, 0u64, 0usize);
    let mut last = None;
    let mut episodes = 0;
    let mut reached = false;
    while episodes < budget.max_flat_episodes {
        let t0 = Instant::now();
        for _ in 0..budget.check_every.max(1) {
            let e = learner.run_episode().map_err(|e| e.to_string())?;
            decisions += e.decisions as u64;
            sim_s += f64::from(e.time_s);
            lost += e.lost as u64;
            lost_episodes += usize::from(e.lost > 0);
            wrong += e.wrong as u64;
            collided += e.collided as u64;
            episodes += 1;
        }
        wall += t0.elapsed().as_secs_f64();
        last = worst(learner)?;
        if last.is_some_and(|w| w <= 1.0 + f64::from(budget.within)) {
            reached = true;
            break;
        }
    }
    let mut v = cost_json(episodes, decisions, sim_s, wall, reached, last);
    let rate = |n: u64| n as f64 / decisions.max(1) as f64;
    v["states"] = json!(learner.world().len());
    v["low_level"] = json!(learner.dynamics().name());
    v["failures"] = json!({
        "lost_actions": lost, "lost_rate": rate(lost), "lost_episodes": lost_episodes,
        "wrong_cell_actions": wrong, "wrong_cell_rate": rate(wrong),
        "collided_actions": collided, "collided_rate": rate(collided),
    });
    Ok(v)
}

/// Flat optimum routes driven on the simulator, a mean over this many drives per start.
const FLAT_ROUTE_DRIVES: usize = 5;

/// The flat learner until every start is within the target. On the corridor-time model
/// the target is the flat world's own optimum (Dijkstra on the same clock as the oracle,
/// never slower than the oracle's route). On the simulator it is the hierarchical
/// oracle's time (the mean of its drives), or, at a start where the flat action set has a
/// faster route on the corridor-time model (an invert the hierarchy does not offer), the
/// better of that and the flat optimum's route driven on the simulator (the mean of
/// [`FLAT_ROUTE_DRIVES`] drives).
fn flat(
    common: &Common,
    maze: &maze::Maze,
    goal: maze::GoalId,
    budget: &Budget,
    fw: &FlatWorld,
    oracle_s: &[Option<f32>],
) -> Result<Value, String> {
    let cfg = common.config(Task::SingleGoal);
    let own: Vec<Option<f32>> = fw.starts().iter().map(|&s| fw.optimum(s)).collect();
    let mut v = match common.low_level {
        LowLevelKind::Topo => {
            let mut learner = FlatLearner::new(fw.clone(), cfg, common.seed);
            let mut v = flat_training(&mut learner, &own, budget)?;
            v["target"] = json!("flat optimum");
            v["target_s"] = json!(own);
            v
        }
        LowLevelKind::Sim => {
            let skills = skills_for(common)?.ok_or("no skills for --low-level sim")?;
            let make = |seed| {
                SimFlat::new(
                    maze,
                    goal,
                    skills.clone(),
                    EpuckConfig::default(),
                    DriverConfig::default(),
                    seed,
                )
                .map_err(|e| e.to_string())
            };
            // Where the flat action set is faster on the corridor-time model, its route.
            let topo_world = World::new(maze);
            let mut topo_cfg = common.clone();
            topo_cfg.low_level = LowLevelKind::Topo;
            let topo_oracle = oracle(&topo_cfg, &cfg, maze, &topo_world)?;
            let topo_oracle = oracle_of_flat_starts(fw, &topo_world, &topo_oracle, goal);
            let policy = fw.optimum_policy();
            let mut route_sim = make(hierarchy::session::oracle_seed(common.seed))?;
            let mut target = Vec::new();
            let mut kinds = Vec::new();
            for (i, &s) in fw.starts().iter().enumerate() {
                let faster = matches!((own[i], topo_oracle[i]), (Some(f), Some(o)) if f < o - 1e-3);
                let mut best = oracle_s[i];
                let mut kind = "oracle";
                if faster {
                    let mut sum = 0.0f32;
                    let mut all = true;
                    for _ in 0..FLAT_ROUTE_DRIVES {
                        let run = route_sim
                            .drive(s, &mut |x| policy.get(x).copied().flatten())
                            .map_err(|e| e.to_string())?;
                        all &= run.reached;
                        sum += run.time_s;
                    }
                    let mean = sum / FLAT_ROUTE_DRIVES as f32;
                    if all && best.is_none_or(|o| mean < o) {
                        best = Some(mean);
                        kind = "flat optimum route";
                    }
                }
                target.push(best);
                kinds.push(json!({ "target": kind, "faster_on_topo": faster }));
            }
            let mut learner = FlatLearner::new(make(common.seed)?, cfg, common.seed);
            let mut v = flat_training(&mut learner, &target, budget)?;
            v["target"] = json!(kinds);
            // Training and the greedy checks together.
            v["control_steps"] = json!(learner.dynamics().sim().steps());
            v["sim_time_s"] = json!(learner.dynamics().sim().time_s());
            v["target_s"] = json!(target);
            v
        }
    };
    v["flat_optimum_topo_s"] = json!(own);
    Ok(v)
}

/// Both learners on one maze; the report's object.
pub fn compare(
    common: &Common,
    maze: &maze::Maze,
    goal: maze::GoalId,
    budget: &Budget,
) -> Result<Value, String> {
    let t0 = Instant::now();
    let fw =
        FlatWorld::new(maze, goal, CorridorTimeConfig::default()).map_err(|e| e.to_string())?;
    let (h, oracle_s) = hierarchical(common, maze, goal, budget, &fw)?;
    let f = flat(common, maze, goal, budget, &fw, &oracle_s)?;
    Ok(json!({
        "maze": maze.name, "goal": maze.goals[goal].name, "seed": common.seed,
        "junctions": maze.topology().junctions().len(),
        "open_cells": maze.cells().filter(|&c| maze.is_open(c)).count(),
        "preset": common.preset().name(), "within": budget.within,
        "check_every": budget.check_every,
        "low_level": format!("{:?}", common.low_level).to_lowercase(),
        "hierarchical": h, "flat": f, "wall_s": t0.elapsed().as_secs_f64(),
    }))
}

/// One line of text for a comparison.
pub fn line(v: &Value) -> String {
    let part = |k: &str| {
        let x = &v[k];
        format!(
            "{:>7} episodes {:>10} decisions {:>8.2} h {:>7.2} s wall {} worst {}",
            x["episodes"],
            x["decisions"],
            x["sim_hours"].as_f64().unwrap_or(0.0),
            x["train_wall_s"].as_f64().unwrap_or(0.0),
            if x["reached_target"] == Value::Bool(true) {
                "reached"
            } else {
                "CAPPED "
            },
            x["worst_ratio"]
                .as_f64()
                .map_or("-".into(), |r| format!("{r:.3}"))
        )
    };
    format!(
        "{} ({} junctions, seed {})\n  hierarchical {}\n  flat         {}\n",
        v["maze"].as_str().unwrap_or(""),
        v["junctions"],
        v["seed"],
        part("hierarchical"),
        part("flat")
    )
}

/// Runs `hrlnav compare-flat`.
pub fn run(args: Args) -> CmdResult {
    let maze = load_maze(&args.maze)?;
    let goal = pick_goal(&maze, args.goal.as_deref())?;
    if args.budget.check_every == 0 {
        return Err("--check-every must be at least 1".into());
    }
    let json = compare(&args.common, &maze, goal, &args.budget)?;
    let low = if args.common.low_level == LowLevelKind::Sim {
        "the simulated E-puck"
    } else {
        "the corridor-time model"
    };
    let text = format!("{}  (both learners on {low})\n", line(&json).trim_end());
    Ok(Report {
        json,
        text,
        status: 0,
    })
}

/// Arguments of `hrlnav growth`.
#[derive(clap::Args)]
pub struct GrowthArgs {
    /// Random mazes as lattice sizes `WxH` (comma-separated; see `hrlnav generate`),
    /// besides maze 1, maze 2 and the city.
    #[arg(long, value_delimiter = ',', default_value = "4x3,5x4,8x7,11x9,15x13",
          value_parser = maze::random::parse_nodes)]
    nodes: Vec<(i32, i32)>,
    /// Seeds of the random mazes (each maze is `maze::random`'s first valid draw from
    /// that seed on) and of both learners.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    seeds: Vec<u64>,
    /// Write the log-log plot of cost against junctions here.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// With `--low-level sim`: mazes with more junctions than this run on the
    /// corridor-time model instead (each row names its low level).
    #[arg(long)]
    sim_up_to: Option<usize>,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    budget: Budget,
}

/// Runs `hrlnav growth`: the comparison on maze 1, maze 2, the city (towards the gym) and
/// random mazes, each with every seed of `--seeds`, in parallel; a markdown table as text.
pub fn growth(args: GrowthArgs) -> CmdResult {
    use rayon::prelude::*;
    crate::output::check_outputs(&[args.svg.as_deref()], &[])?;
    let mut jobs: Vec<(maze::Maze, maze::GoalId, u64)> = Vec::new();
    for (file, goal) in [
        ("mazes/maze1.json", None),
        ("mazes/maze2.json", None),
        ("mazes/city.json", Some("gym")),
    ] {
        let m = load_maze(std::path::Path::new(file))?;
        let g = pick_goal(&m, goal)?;
        for &s in &args.seeds {
            jobs.push((m.clone(), g, s));
        }
    }
    for &(w, h) in &args.nodes {
        for &s in &args.seeds {
            let (seed, m) = maze::random::generate_from(s, w, h, 3)
                .ok_or_else(|| format!("no valid {w}x{h} maze from seed {s}"))?;
            jobs.push((m, maze::GoalId(0), seed));
        }
    }
    let rows: Vec<Result<Value, String>> = jobs
        .par_iter()
        .map(|(m, g, s)| {
            let junctions = m.topology().junctions().len();
            let low_level = match (args.common.low_level, args.sim_up_to) {
                (LowLevelKind::Sim, Some(n)) if junctions > n => LowLevelKind::Topo,
                (k, _) => k,
            };
            let common = Common {
                seed: *s,
                low_level,
                ..args.common.clone()
            };
            compare(&common, m, *g, &args.budget)
        })
        .collect();
    let rows: Vec<Value> = rows.into_iter().collect::<Result<_, _>>()?;
    let mut text = String::from(
        "| maze | junctions | seed | low level | hierarchical: episodes | decisions | simulated h | wall s | flat: episodes | decisions | simulated h | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        let p = |k: &str| {
            let x = &r[k];
            let mark = if x["reached_target"] == Value::Bool(true) {
                ""
            } else {
                " (cap)"
            };
            format!(
                "{}{mark} | {} | {:.2} | {:.3}",
                x["episodes"],
                x["decisions"],
                x["sim_hours"].as_f64().unwrap_or(0.0),
                x["train_wall_s"].as_f64().unwrap_or(0.0)
            )
        };
        text.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r["maze"].as_str().unwrap_or(""),
            r["junctions"],
            r["seed"],
            r["low_level"].as_str().unwrap_or(""),
            p("hierarchical"),
            p("flat")
        ));
    }
    let slope = |learner: &str, key: &str| growth_exponent(&rows, learner, key);
    let fit = json!({
        "hierarchical": {"sim_hours": slope("hierarchical", "sim_hours"), "decisions": slope("hierarchical", "decisions")},
        "flat": {"sim_hours": slope("flat", "sim_hours"), "decisions": slope("flat", "decisions")},
    });
    let e = |learner: &str, key: &str| {
        fit[learner][key]
            .as_f64()
            .map_or("?".into(), |x| format!("{x:.2}"))
    };
    text.push_str(&format!(
        "\nFitted on log scales over these rows (least squares of log cost on log junctions): simulated hours grow as junctions^{} (hierarchical) and junctions^{} (flat), decisions as junctions^{} and junctions^{}.\n",
        e("hierarchical", "sim_hours"),
        e("flat", "sim_hours"),
        e("hierarchical", "decisions"),
        e("flat", "decisions"),
    ));
    if let Some(path) = &args.svg {
        crate::output::write_file(path, growth_svg(&rows).as_bytes())?;
    }
    Ok(Report {
        json: json!({
            "low_level": format!("{:?}", args.common.low_level).to_lowercase(),
            "sim_up_to": args.sim_up_to,
            "preset": args.common.preset().name(), "within": args.budget.within, "rows": rows,
            "fit": fit,
        }),
        text,
        status: 0,
    })
}

/// The exponent `k` of cost ∝ junctions^k: the least-squares slope of ln(cost) on
/// ln(junctions) over the rows where both are positive; `None` with fewer than two
/// distinct junction counts.
fn growth_exponent(rows: &[Value], learner: &str, key: &str) -> Option<f64> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| {
            let x = r["junctions"].as_f64()?;
            let y = r[learner][key].as_f64()?;
            (x > 0.0 && y > 0.0).then(|| (x.ln(), y.ln()))
        })
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 1e-12).then(|| sxy / sxx)
}

/// A log-log scatter of one cost against junctions, both learners (a capped run drawn
/// hollow).
struct LogLog<'a> {
    title: &'a str,
    y_label: &'a str,
    key: &'a str,
    rows: &'a [Value],
}

impl crate::svg::Panel for LogLog<'_> {
    fn draw(&self, out: &mut String, area: crate::svg::Rect) {
        use std::fmt::Write;
        let pts = |learner: &str| -> Vec<(f64, f64, bool)> {
            self.rows
                .iter()
                .filter_map(|r| {
                    let x = r["junctions"].as_f64()?;
                    let y = r[learner][self.key].as_f64()?;
                    (x > 0.0 && y > 0.0).then_some((
                        x,
                        y,
                        r[learner]["reached_target"] == Value::Bool(true),
                    ))
                })
                .collect()
        };
        let (h, f) = (pts("hierarchical"), pts("flat"));
        let all: Vec<&(f64, f64, bool)> = h.iter().chain(&f).collect();
        if all.is_empty() {
            return;
        }
        let decade = |v: f64, up: bool| {
            let l = v.log10();
            if up { l.ceil() } else { l.floor() }
        };
        let (x0, x1) = (
            decade(all.iter().map(|p| p.0).fold(f64::MAX, f64::min), false),
            decade(all.iter().map(|p| p.0).fold(0.0, f64::max), true).max(1.0),
        );
        let (y0, y1) = (
            decade(all.iter().map(|p| p.1).fold(f64::MAX, f64::min), false),
            decade(all.iter().map(|p| p.1).fold(0.0, f64::max), true),
        );
        let (y1, x1) = (y1.max(y0 + 1.0), x1.max(x0 + 1.0));
        let (l, t, r, b) = (
            area.x + 70.0,
            area.y + 40.0,
            area.x + area.w - 20.0,
            area.y + area.h - 50.0,
        );
        let px = |x: f64| l + (x.log10() - x0) / (x1 - x0) * (r - l);
        let py = |y: f64| b - (y.log10() - y0) / (y1 - y0) * (b - t);
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"#,
            (l + r) / 2.0,
            area.y + 22.0,
            crate::svg::escape(self.title)
        );
        let _ = write!(
            out,
            r##"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
            r - l,
            b - t
        );
        for k in (x0 as i32)..=(x1 as i32) {
            let x = px(10f64.powi(k));
            let _ = write!(
                out,
                r##"<line x1="{x}" y1="{t}" x2="{x}" y2="{b}" stroke="#ddd"/><text x="{x}" y="{}" text-anchor="middle" font-size="11">{}</text>"##,
                b + 15.0,
                10f64.powi(k)
            );
        }
        for k in (y0 as i32)..=(y1 as i32) {
            let y = py(10f64.powi(k));
            let label = if k < 0 {
                format!("{}", 10f64.powi(k))
            } else {
                format!("{:.0}", 10f64.powi(k))
            };
            let _ = write!(
                out,
                r##"<line x1="{l}" y1="{y}" x2="{r}" y2="{y}" stroke="#ddd"/><text x="{}" y="{}" text-anchor="end" font-size="11">{label}</text>"##,
                l - 5.0,
                y + 4.0
            );
        }
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="12">T-junctions (log scale)</text><text x="{}" y="{}" text-anchor="middle" font-size="12" transform="rotate(-90 {} {})">{} (log scale)</text>"#,
            (l + r) / 2.0,
            b + 35.0,
            area.x + 18.0,
            (t + b) / 2.0,
            area.x + 18.0,
            (t + b) / 2.0,
            crate::svg::escape(self.y_label)
        );
        for (color, p) in [("#1f77b4", &h), ("#d62728", &f)] {
            for &(x, y, ok) in p {
                let fill = if ok { color } else { "white" };
                let _ = write!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="4" fill="{fill}" stroke="{color}" stroke-width="1.5"/>"#,
                    px(x),
                    py(y)
                );
            }
        }
        let legend = [("hierarchical", "#1f77b4"), ("flat", "#d62728")];
        for (i, (name, color)) in legend.iter().enumerate() {
            let y = t + 15.0 + 16.0 * i as f64;
            let _ = write!(
                out,
                r#"<circle cx="{}" cy="{}" r="4" fill="{color}"/><text x="{}" y="{}" font-size="12">{name}</text>"#,
                l + 12.0,
                y,
                l + 22.0,
                y + 4.0
            );
        }
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" font-size="11">hollow: capped before 5 %</text>"#,
            l + 12.0,
            t + 15.0 + 32.0 + 4.0
        );
    }
}

/// The growth plot: simulated hours and decisions to reach the target, both learners.
fn growth_svg(rows: &[Value]) -> String {
    let hours = LogLog {
        title: "Experience to reach 5 % of the optimum",
        y_label: "simulated hours",
        key: "sim_hours",
        rows,
    };
    let decisions = LogLog {
        title: "Decisions to reach 5 % of the optimum",
        y_label: "decisions",
        key: "decisions",
        rows,
    };
    crate::svg::Svg::grid(None, &[&hours, &decisions], 2, 480.0, 380.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_exponent_recovers_a_power_law() {
        // hierarchical ∝ 3·j², flat ∝ j^0.5; one row without junctions is left out.
        let rows: Vec<Value> = [0.0, 2.0, 5.0, 40.0, 100.0]
            .iter()
            .map(|&j: &f64| {
                json!({"junctions": j,
                       "hierarchical": {"decisions": 3.0 * j * j},
                       "flat": {"decisions": j.sqrt()}})
            })
            .collect();
        let k = growth_exponent(&rows, "hierarchical", "decisions").expect("two junction counts");
        assert!((k - 2.0).abs() < 1e-9, "{k}");
        let k = growth_exponent(&rows, "flat", "decisions").expect("two junction counts");
        assert!((k - 0.5).abs() < 1e-9, "{k}");
        assert_eq!(growth_exponent(&rows[..2], "flat", "decisions"), None);
    }
}
