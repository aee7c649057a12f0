//! Chapter 3, the low level with the shipped tables: the reward table (§3.4.1, Fig. 3.3),
//! convergence (Fig. 3.11), deviation from the centre line (Fig. 3.12), corners
//! (Fig. 3.14), doors in the T-maze (Figs. 3.16, 3.17) and in the low-level maze
//! (Fig. 3.19, Table 3.4).
//!
//! The statistics are `skills::eval`'s trials; the trajectories are driven here with the
//! same starts by `skills::Driver::tick` (or, for Fig. 3.11, the corridor table alone, as
//! `skills::eval::converge`), every second control step recorded.

use maze::{Exit, Maze};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use rayon::prelude::*;
use sim::{EpuckConfig, Platform, Sim};
use skills::eval::{
    ConvergeConfig, DoorsConfig, TrialStats, converge, door_start, doors, doors_offering,
};
use skills::frame::{Frame, Local};
use skills::{Action, Driver, Landmark, Mode, RewardTable, RewardTableConfig, Skills, StraightRun};

use super::{Ctx, Item, Table};
use crate::hl_svg::{MazePanel, Trail};
use crate::svg::{HeatMap, LineChart, PALETTE, Panel, Rect, Series, Svg};

const SECTION: &str = "Chapter 3: the low level";

/// A pose is recorded every this many control steps.
const EVERY: u32 = 2;

/// Simulated-seconds cap of one drawn door leg (the door trials' cap, `DoorsConfig`).
const LEG_CAP_S: f32 = 60.0;

/// Simulated-seconds cap of one T-maze leg of Fig. 3.16: into an arm, round in its dead
/// end and back to the junction (3 m at the robot's 3 cm/s, and the turnaround).
const ARM_CAP_S: f32 = 400.0;

/// Simulated-seconds cap of one lap of the low-level maze (about 15 m).
const LAP_CAP_S: f32 = 1500.0;

fn push(trail: &mut Trail, sim: &Sim) {
    let p = sim.pose();
    trail.push((p.x, p.y));
}

/// One leg as `Driver::take` drives it — begin with `exit`, tick until a landmark or
/// `cap_s` — with the positions recorded into `trail`.
fn leg(
    driver: &mut Driver,
    sim: &mut Sim,
    exit: Exit,
    cap_s: f32,
    trail: &mut Trail,
) -> Option<Landmark> {
    driver.begin(sim, exit);
    let t0 = sim.time_s();
    push(trail, sim);
    let mut k = 0u32;
    while ((sim.time_s() - t0) as f32) < cap_s {
        let l = driver.tick(sim);
        k += 1;
        if k.is_multiple_of(EVERY) || l.is_some() {
            push(trail, sim);
        }
        if l.is_some() {
            return l;
        }
    }
    None
}

/// The pose at the centre of a start's cell, heading along it.
fn start_pose(maze: &Maze, k: usize) -> Result<sim::Pose, String> {
    let s = maze
        .starts
        .get(k)
        .ok_or_else(|| format!("{} has no start {}", maze.source(), k + 1))?;
    Ok(Frame::through(maze, s.cell, s.heading).world(Local {
        x: 0.0,
        along: 0.0,
        theta: 0.0,
    }))
}

fn world_panel<'a>(
    title: String,
    world: &'a hierarchy::World,
    paths: Vec<(String, String, Trail)>,
) -> MazePanel<'a> {
    MazePanel {
        title,
        world,
        paths,
        blocked: Vec::new(),
    }
}

/// The reward table's filled states (§3.4.1) and Eq. 3.1 as a heat map (Fig. 3.3).
pub fn reward(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let cfg = RewardTableConfig::default();
    let t = RewardTable::fill(&cfg);
    let xs: Vec<f32> = (-11..=11).map(|c| c as f32 * 0.01).collect();
    let thetas: Vec<f32> = (0..=18).map(|k| (90 - 10 * k) as f32).collect();
    let mut values = Vec::new();
    for &th in &thetas {
        for &x in &xs {
            values.push(Some(
                skills::offset_heading_reward(x, th.to_radians()) as f64
            ));
        }
    }
    let mut map = HeatMap::new(
        "Eq. 3.1: columns lateral offset −11…11 cm, rows heading +90° (top) … −90°",
        thetas.len(),
        xs.len(),
        values,
    );
    map.show_values = true;
    let f = ctx.svg("fig-3.3.svg", &Svg::single(&map, 900.0, 760.0))?;
    let mut i = Item::new(
        "reward-3.4.1",
        SECTION,
        "Fig. 3.3, §3.4.1",
        "Corridor reward function representation.",
    );
    i.thesis = "The reward table holds one reward per state of 6⁶ = 46 656, filled from Eq. 3.1 over corridor poses; states no pose produces get a very low reward.".into();
    i.ours = format!(
        "{} of {} states filled ({} by corridor poses, {} only by dead-end poses; {} dead-end poses skipped as giving a corridor state).",
        t.filled_count(),
        skills::STATES,
        t.corridor_states,
        t.dead_end_states,
        t.dead_end_poses_skipped
    );
    i.differs = "The thesis gives no count of filled states; ours sweeps offsets ±11 cm by 1 cm and headings by 1° with the noiseless simulator.".into();
    i.command = format!(
        "`{}` (also `hrlnav skills train` prints it)",
        ctx.command("ch3-reward")
    );
    i.figures.push(f);
    Ok(vec![i])
}

/// Fig. 3.11: convergence from the 48 starts, with the corridor table alone.
pub fn convergence(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let skills = ctx.skills()?;
    let corridor = ctx.maze("corridor")?;
    let cfg = ConvergeConfig::default();
    let rep = converge(&skills.forward, &corridor, &cfg, ctx.seed).map_err(|e| e.to_string())?;
    let run = StraightRun::longest(&corridor).ok_or("corridor.json has no straight run")?;
    let draw_m = cfg.within_m + cfg.hold_m + 0.3;
    let mut chart = LineChart::new(
        "Fig. 3.11: 6 offsets × 8 headings, corridor table alone",
        "travel along the corridor (cm)",
        "lateral offset (cm)",
    );
    chart.y_range = Some((-12.0, 12.0));
    let mut i = 0u64;
    for (oi, &off) in cfg.offsets_m.iter().enumerate() {
        for (hi, &head) in cfg.headings.iter().enumerate() {
            // The trial's own seed and start (skills::eval::converge).
            let mut sim = Sim::new(&corridor, EpuckConfig::default(), ctx.seed.wrapping_add(i))
                .expect("the built-in configuration passes its check");
            i += 1;
            sim.set_pose(run.frame.world(Local {
                x: off,
                along: run.start_wall() + cfg.start_from_wall_m,
                theta: head,
            }))
            .map_err(|e| e.to_string())?;
            let along0 = run.frame.local(sim.pose()).along;
            let mut pts = vec![(0.0, off as f64 * 100.0)];
            let c0 = sim.collisions();
            let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
            for k in 0..steps {
                let s = skills::discretize::state(sim.readings());
                let (l, r) = Action::from_index(skills.forward.best_action(s)).wheel_speeds();
                sim.step(l, r);
                let loc = run.frame.local(sim.pose());
                let travel = loc.along - along0;
                if k.is_multiple_of(EVERY) {
                    pts.push((travel as f64 * 100.0, loc.x as f64 * 100.0));
                }
                if travel > draw_m || sim.collisions() > c0 {
                    break;
                }
            }
            let name = if oi == 0 {
                format!("{:.0}°", head.to_degrees())
            } else {
                String::new()
            };
            chart.add(
                Series::new(name, pts)
                    .color(PALETTE[hi % PALETTE.len()])
                    .style(1.0, 0.75),
            );
        }
    }
    for y in [-cfg.tolerance_m, cfg.tolerance_m] {
        chart.add(
            Series::new(
                "",
                vec![
                    (0.0, y as f64 * 100.0),
                    (draw_m as f64 * 100.0, y as f64 * 100.0),
                ],
            )
            .color("#000")
            .style(0.8, 0.5),
        );
    }
    let f = ctx.svg("fig-3.11.svg", &Svg::single(&chart, 960.0, 520.0))?;
    let mut it = Item::new(
        "fig-3.11",
        SECTION,
        "Fig. 3.11",
        "Robot convergence to center of corridor.",
    );
    it.thesis = "From 6 offsets (−9…9 cm) × 8 headings (−60…60°) the robot always converges, in a space of about 30 cm.".into();
    it.ours = format!(
        "{} of {} converge (within 1.5 cm and 10°, held 30 cm) within at most {:.0} cm of travel; {} collisions.",
        rep.converged(),
        rep.trials.len(),
        rep.max_travel_m() * 100.0,
        rep.collisions()
    );
    it.differs = if rep.converged() == rep.trials.len() {
        "None in the outcome; the thesis does not say what 'converged' means, ours is the tolerance above.".into()
    } else {
        format!(
            "{} starts do not converge within 30 cm, where the thesis has none.",
            rep.trials.len() - rep.converged()
        )
    };
    it.command = format!(
        "`{}` (the trials alone: `hrlnav skills eval --tables web/tables`, its `converge`)",
        ctx.command("ch3-fig-3.11")
    );
    it.figures.push(f);
    Ok(vec![it])
}

/// Fig. 3.12: driving up and down the training corridor, the turnarounds included.
pub fn deviation(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let skills = ctx.skills()?;
    let corridor = ctx.maze("corridor")?;
    let run = StraightRun::longest(&corridor).ok_or("corridor.json has no straight run")?;
    let mut sim = Sim::new(&corridor, EpuckConfig::default(), ctx.seed)
        .expect("the built-in configuration passes its check");
    sim.set_pose(run.frame.world(Local {
        x: 0.05,
        along: run.start_wall() + 0.45,
        theta: 20f32.to_radians(),
    }))
    .map_err(|e| e.to_string())?;
    let mut driver = Driver::new(&skills, &corridor);
    driver.begin(&sim, Exit::Forward);
    let mut trail: Trail = Vec::new();
    let mut offsets = Vec::new();
    let mut series = Vec::new();
    let (mut turns, mut last_mode) = (0, Mode::Corridor);
    let steps = (ctx.budget.corridor_s / sim.config().control_dt()) as u32;
    for k in 0..steps {
        driver.tick(&mut sim);
        let p = sim.pose();
        if driver.mode() == Mode::DeadEnd && last_mode != Mode::DeadEnd {
            turns += 1;
        }
        last_mode = driver.mode();
        let loc = run.frame.local(p);
        // Straight stretches only: 45 cm clear of either end wall.
        let straight = loc.along > run.start_wall() + 0.45 && loc.along < run.end_wall() - 0.45;
        if straight && driver.mode() == Mode::Corridor {
            offsets.push(loc.x.abs() as f64);
        }
        if k.is_multiple_of(EVERY) {
            trail.push((p.x, p.y));
            series.push((sim.time_s(), loc.x as f64 * 100.0));
        }
    }
    offsets.sort_by(f64::total_cmp);
    let n = offsets.len().max(1);
    let mean = offsets.iter().sum::<f64>() / n as f64;
    let p95 = offsets.get(n * 95 / 100).copied().unwrap_or(0.0);
    let within1 = offsets.iter().filter(|&&o| o <= 0.01).count() as f64 / n as f64;
    let world = hierarchy::World::new(&corridor);
    let panel = world_panel(
        format!(
            "Fig. 3.12: {:.0} s of driving in corridor.json, {turns} turnarounds",
            ctx.budget.corridor_s
        ),
        &world,
        vec![("trajectory".into(), PALETTE[0].into(), trail)],
    );
    let mut chart = LineChart::new(
        "Lateral offset from the centre line (turnarounds included)",
        "simulated time (s)",
        "offset (cm)",
    );
    chart.add(Series::new("offset", series).color(PALETTE[0]));
    let mut svg = Svg::new(960.0, 560.0);
    svg.panel(&panel, Rect::new(0.0, 0.0, 960.0, 220.0));
    svg.panel(&chart, Rect::new(0.0, 220.0, 960.0, 340.0));
    let f = ctx.svg("fig-3.12.svg", &svg.finish())?;
    let mut it = Item::new(
        "fig-3.12",
        SECTION,
        "Fig. 3.12",
        "Robot deviation from center of corridor.",
    );
    it.thesis = "Never fully aligned with the centre: always about 1 cm away (the discretisation); different paths at each turn back.".into();
    it.ours = format!(
        "Mean |offset| {:.1} mm on the straight stretches (95 % within {:.1} mm, {:.0} % within 1 cm), {turns} turnarounds, {} collisions.",
        mean * 1000.0,
        p95 * 1000.0,
        within1 * 100.0,
        sim.collisions()
    );
    it.differs = "Ours stays closer to the centre than the thesis's 1 cm: its discretisation is the same, so the difference is the learned table and the simulated noise.".into();
    it.command = format!("`{}`", ctx.command("ch3-fig-3.12"));
    it.figures.push(f);
    Ok(vec![it])
}

/// Laps completed, corners taken `[right, left]`, collisions, and the trails.
type Laps = (usize, [usize; 2], u64, Vec<Trail>);

/// Fig. 3.14: laps of the low-level maze in both directions (right and left corners).
pub fn corners(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let skills = ctx.skills()?;
    let maze = ctx.maze("lowlevel")?;
    let world = hierarchy::World::new(&maze);
    let laps = ctx.budget.corner_laps;
    // Start 2 (14,7 heading W) laps clockwise, start 1 (4,7 heading E) anticlockwise.
    let dirs = [(1usize, "clockwise"), (0usize, "anticlockwise")];
    let results: Vec<Result<Laps, String>> = dirs
        .par_iter()
        .map(|&(k, _)| {
            let start = start_pose(&maze, k)?;
            let start_cell = maze.starts[k].cell;
            let mut done = 0;
            let mut sides = [0usize; 2];
            let mut collisions = 0;
            let mut trails = Vec::new();
            for lap in 0..laps {
                let mut sim = Sim::new(&maze, EpuckConfig::default(), ctx.seed + 100 * lap as u64)
                    .expect("the built-in configuration passes its check");
                sim.set_pose(start).map_err(|e| e.to_string())?;
                let mut driver = Driver::new(&skills, &maze);
                let mut trail = Vec::new();
                let mut away = false;
                let mut last = Mode::Corridor;
                driver.begin(&sim, Exit::Forward);
                let steps = (LAP_CAP_S / sim.config().control_dt()) as u32;
                for s in 0..steps {
                    if let Some(Landmark::Door(_)) = driver.tick(&mut sim) {
                        driver.begin(&sim, Exit::Forward);
                    }
                    if driver.mode() == Mode::Corner && last != Mode::Corner {
                        sides[(driver.corner_side() == Exit::Left) as usize] += 1;
                    }
                    last = driver.mode();
                    if s.is_multiple_of(EVERY) {
                        push(&mut trail, &sim);
                    }
                    let p = sim.pose();
                    let here = maze.cell_at(p.x, p.y) == Some(start_cell);
                    if !here && sim.time_s() > 20.0 {
                        away = true;
                    }
                    if away && here {
                        done += 1;
                        break;
                    }
                }
                collisions += sim.collisions();
                trails.push(trail);
            }
            Ok((done, sides, collisions, trails))
        })
        .collect();
    let mut panels = Vec::new();
    let mut ours = Vec::new();
    let mut total_c = 0;
    for ((_, name), r) in dirs.iter().zip(results) {
        let (done, sides, c, trails) = r?;
        total_c += c;
        ours.push(format!(
            "{name}: {done} of {laps} laps, {} right and {} left corners, {c} collisions",
            sides[0], sides[1]
        ));
        let paths = trails
            .into_iter()
            .enumerate()
            .map(|(i, t)| {
                (
                    if i == 0 {
                        format!("{laps} lap(s), seeds differ")
                    } else {
                        String::new()
                    },
                    PALETTE[if *name == "clockwise" { 0 } else { 1 }].to_string(),
                    t,
                )
            })
            .collect();
        panels.push(world_panel(
            format!(
                "Fig. 3.14: {name} (corners: {} right, {} left)",
                sides[0], sides[1]
            ),
            &world,
            paths,
        ));
    }
    let refs: Vec<&dyn Panel> = panels.iter().map(|p| p as &dyn Panel).collect();
    let f = ctx.svg("fig-3.14.svg", &Svg::grid(None, &refs, 1, 960.0, 520.0))?;
    let mut it = Item::new(
        "fig-3.14",
        SECTION,
        "Fig. 3.14",
        "Corner trajectories with table transformation.",
    );
    it.thesis = "Right corners by the transformed corridor table (Alg. 5) follow a very good trajectory; left ones, by symmetry, are identical.".into();
    it.ours = format!("{}.", ours.join("; "));
    it.differs = if total_c == 0 {
        "Ours laps a loop that turns both ways instead of one corner repeated; the corner tables are fine-tuned beyond the thesis's pure transform.".into()
    } else {
        "Ours collides where the thesis shows none; the corner tables are fine-tuned beyond the thesis's pure transform.".into()
    };
    it.command = format!("`{}`", ctx.command("ch3-fig-3.14"));
    it.figures.push(f);
    Ok(vec![it])
}

/// Door statistics of `exit` over `trials` trials, split over rayon's threads.
fn door_stats(
    skills: &Skills,
    maze: &Maze,
    exit: Exit,
    trials: usize,
    seed: u64,
) -> Result<TrialStats, String> {
    let cfg = DoorsConfig {
        trials,
        ..DoorsConfig::default()
    };
    let chunk = trials.div_ceil(8).max(1);
    let parts: Vec<Result<TrialStats, String>> = (0..trials.div_ceil(chunk))
        .into_par_iter()
        .map(|k| {
            doors(
                skills,
                maze,
                exit,
                &cfg,
                k * chunk..((k + 1) * chunk).min(trials),
                seed,
            )
            .map_err(|e| e.to_string())
        })
        .collect();
    let mut s = TrialStats::default();
    for p in parts {
        s.merge(&p?);
    }
    Ok(s)
}

/// `n` door legs of `exit` from the door trials' random starts, with their trails.
fn door_trails(
    skills: &Skills,
    maze: &Maze,
    exit: Exit,
    n: usize,
    seed: u64,
) -> Result<Vec<Trail>, String> {
    let offering = doors_offering(maze, exit);
    if offering.is_empty() {
        return Ok(Vec::new());
    }
    let cfg = DoorsConfig::default();
    (0..n)
        .into_par_iter()
        .map(|i| {
            let door = offering[i % offering.len()];
            let mut rng = Pcg32::seed_from_u64(seed.wrapping_add(i as u64));
            let start = door_start(maze, door, cfg.max_offset_m, cfg.max_heading, &mut rng)
                .ok_or("no door start")?;
            let mut sim = Sim::new(maze, EpuckConfig::default(), seed.wrapping_add(i as u64))
                .expect("the built-in configuration passes its check");
            sim.set_pose(start).map_err(|e| e.to_string())?;
            let mut driver = Driver::new(skills, maze);
            let mut trail = Vec::new();
            leg(&mut driver, &mut sim, exit, LEG_CAP_S, &mut trail);
            Ok(trail)
        })
        .collect()
}

const ACTIONS: [(Exit, &str); 3] = [
    (Exit::Left, "left"),
    (Exit::Right, "right"),
    (Exit::Forward, "forward"),
];

/// Per-action panels of superposed door legs, with the statistics in their legends.
fn door_panels<'a>(
    fig: &str,
    world: &'a hierarchy::World,
    per_action: &[(Exit, &str, TrialStats, Vec<Trail>)],
) -> Vec<MazePanel<'a>> {
    per_action
        .iter()
        .enumerate()
        .map(|(k, (_, name, st, trails))| {
            let paths = trails
                .iter()
                .enumerate()
                .map(|(i, t)| {
                    (
                        if i == 0 {
                            format!("{} legs drawn", trails.len())
                        } else {
                            String::new()
                        },
                        PALETTE[k].to_string(),
                        t.clone(),
                    )
                })
                .collect();
            world_panel(
                format!(
                    "{fig} ({}) {name} action on doors: {} of {} trials failed",
                    ["a", "b", "c"][k],
                    st.fails,
                    st.trials
                ),
                world,
                paths,
            )
        })
        .collect()
}

/// Figs. 3.16 and 3.17: the T-maze, every door and action.
pub fn tmaze(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let skills = ctx.skills()?;
    let maze = ctx.maze("tmaze")?;
    let world = hierarchy::World::new(&maze);
    let b = ctx.budget;
    // Fig. 3.16: one long run, a random exit at every door.
    let mut sim = Sim::new(&maze, EpuckConfig::default(), ctx.seed)
        .expect("the built-in configuration passes its check");
    sim.set_pose(start_pose(&maze, 0)?)
        .map_err(|e| e.to_string())?;
    let mut driver = Driver::new(&skills, &maze);
    let mut rng = Pcg32::seed_from_u64(ctx.seed);
    let mut trail = Vec::new();
    let mut exit = Exit::Forward;
    let mut ok = 0;
    let mut counts = [0usize; 3];
    let mut ended = "every leg was driven".to_string();
    for k in 0..b.tmaze_legs {
        let c0 = sim.collisions();
        match leg(&mut driver, &mut sim, exit, ARM_CAP_S, &mut trail) {
            Some(Landmark::Door(d)) if sim.collisions() == c0 => {
                ok += 1;
                let ex = maze.topology().exits(d);
                exit = ex[rng.random_range(0..2usize)];
                counts[exit as usize] += 1;
            }
            other => {
                ended = match other {
                    None => format!("leg {} reached no door within {ARM_CAP_S:.0} s", k + 1),
                    Some(_) => format!("leg {} collided", k + 1),
                };
                break;
            }
        }
    }
    let panel = world_panel(
        format!(
            "Fig. 3.16: {ok} legs, random exits (forward {}, left {}, right {})",
            counts[Exit::Forward as usize],
            counts[Exit::Left as usize],
            counts[Exit::Right as usize]
        ),
        &world,
        vec![("trajectory".into(), PALETTE[0].into(), trail)],
    );
    let f16 = ctx.svg("fig-3.16.svg", &Svg::single(&panel, 960.0, 560.0))?;
    let mut i16 = Item::new(
        "fig-3.16",
        SECTION,
        "Fig. 3.16 (maze of Fig. 3.15)",
        "Robot trajectory on maze with all doors combined.",
    );
    i16.thesis = "With the three final tables the robot crosses the T-maze's three doors many times with a good trajectory.".into();
    i16.ours = format!(
        "{ok} of {} legs from door to door (through a dead-end turnaround each) without collision ({ended}), {} collisions in all.",
        b.tmaze_legs,
        sim.collisions()
    );
    i16.differs = "Ours turns round in each arm's dead end with a fourth table (turnaround), beyond the thesis's three.".into();
    i16.command = format!("`{}`", ctx.command("ch3-fig-3.16"));
    i16.figures.push(f16);

    // Fig. 3.17: each action at every door offering it.
    let per_action = action_runs(ctx, &skills, &maze)?;
    let panels = door_panels("Fig. 3.17", &world, &per_action);
    let refs: Vec<&dyn Panel> = panels.iter().map(|p| p as &dyn Panel).collect();
    let f17 = ctx.svg("fig-3.17.svg", &Svg::grid(None, &refs, 1, 960.0, 520.0))?;
    let mut i17 = Item::new(
        "fig-3.17",
        SECTION,
        "Fig. 3.17",
        "Robot trajectories in each door.",
    );
    i17.thesis =
        "Each action goes through every door that offers it, multiple times, with some robustness."
            .into();
    i17.ours = per_action
        .iter()
        .map(|(_, n, s, _)| format!("{n} {} of {} failed", s.fails, s.trials))
        .collect::<Vec<_>>()
        .join(", ")
        + ".";
    i17.differs = "The thesis gives no count; ours are the door trials of Table 3.4 (random start ±3 cm, ±10° in the approach cell, success = back in corridor mode in the exit corridor) in the T-maze.".into();
    i17.command = format!(
        "`{}` (the trials alone: `hrlnav skills eval --tables web/tables --maze mazes/tmaze.json --per-action {}`)",
        ctx.command("ch3-fig-3.16"),
        b.door_laps
    );
    i17.figures.push(f17);
    Ok(vec![i16, i17])
}

/// One door action's exit, name, trial statistics and drawn trails.
type ActionRun = (Exit, &'static str, TrialStats, Vec<Trail>);

/// Each door action's trial statistics (`Budget::door_laps` trials) and drawn trails
/// (`Budget::drawn_trials`) in `maze`.
fn action_runs(ctx: &Ctx, skills: &Skills, maze: &Maze) -> Result<Vec<ActionRun>, String> {
    let b = ctx.budget;
    ACTIONS
        .iter()
        .map(|&(e, name)| {
            Ok((
                e,
                name,
                door_stats(skills, maze, e, b.door_laps, ctx.seed)?,
                door_trails(skills, maze, e, b.drawn_trials, ctx.seed)?,
            ))
        })
        .collect()
}

/// Fig. 3.19 and Table 3.4: the low-level maze, every door action.
pub fn lowlevel_doors(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let skills = ctx.skills()?;
    let maze = ctx.maze("lowlevel")?;
    let world = hierarchy::World::new(&maze);
    let b = ctx.budget;
    let per_action = action_runs(ctx, &skills, &maze)?;
    let panels = door_panels("Fig. 3.19", &world, &per_action);
    let refs: Vec<&dyn Panel> = panels.iter().map(|p| p as &dyn Panel).collect();
    let f = ctx.svg("fig-3.19.svg", &Svg::grid(None, &refs, 1, 960.0, 560.0))?;
    // Table 3.4 (thesis, §3.5): forward 0.0 %, left 0.8 %, right 7.0 % of 500 laps.
    let thesis = [(Exit::Forward, 0.0), (Exit::Left, 0.8), (Exit::Right, 7.0)];
    let mut table = Table::new(&[
        "action on door",
        "thesis fail rate",
        "ours fail rate",
        "fails of trials",
        "collisions / wrong way / time cap",
        "mean time of a success (s)",
    ]);
    for (e, t) in thesis {
        let (_, name, s, _) = per_action
            .iter()
            .find(|x| x.0 == e)
            .ok_or("missing action")?;
        table.row(vec![
            name.to_string(),
            format!("{t:.1} %"),
            format!("{:.1} %", s.fail_rate * 100.0),
            format!("{} of {}", s.fails, s.trials),
            format!("{} / {} / {}", s.collisions, s.wrong_way, s.timeouts),
            format!("{:.1}", s.mean_time_s),
        ]);
    }
    let rate = |e: Exit| {
        per_action
            .iter()
            .find(|x| x.0 == e)
            .map_or(0.0, |x| x.2.fail_rate * 100.0)
    };
    let mut it = Item::new(
        "table-3.4",
        SECTION,
        "Table 3.4, Fig. 3.19 (maze of Fig. 3.18)",
        "Robot low-level efficiency. / Actions on doors evaluation.",
    );
    it.thesis = "Fail rates over 500 laps: forward 0.0 %, left 0.8 %, right 7.0 %.".into();
    it.ours = format!(
        "Fail rates over {} trials per action: forward {:.1} %, left {:.1} %, right {:.1} %.",
        b.door_laps,
        rate(Exit::Forward),
        rate(Exit::Left),
        rate(Exit::Right)
    );
    it.differs = "Ours are door trials (a random start in the door's approach cell, judged when back in corridor mode in the exit corridor), not the thesis's laps of the maze; and the tables are SARSA-trained and fine-tuned, beyond the thesis's R-learning and pure transform.".into();
    it.command = format!(
        "`{}` (the trials alone: `hrlnav skills eval --tables web/tables --per-action {}`)",
        ctx.command("ch3-fig-3.19"),
        b.door_laps
    );
    it.figures.push(f);
    it.tables.push(table);
    Ok(vec![it])
}
