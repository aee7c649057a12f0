//! Fine-tuning the transformed tables by R-learning in corner and door situations — the
//! extension (docs/design.md, beyond the thesis) used when the pure Alg. 5 transform falls
//! short. The robot is put in the corridor cell before a corner or a door (random
//! offset and heading), the real skill switching of [`crate::driver`] runs, and the
//! active turn (or door) table learns with Alg. 4 from Eq. 3.1 taken, at the
//! supervisor's true pose, in the frame of the corridor the robot should be in: the
//! arrival corridor in the approach cell, the exit corridor from the junction (or
//! corner) cell on (Alg. 5's frames). An episode ends back in corridor mode in the
//! exit corridor (bootstrapping from the frozen forward table), or on a collision, a
//! wrong corridor or the time cap (a failure value below every corridor value).
//!
//! Left experiences train the right table through mirror symmetry, so the left table
//! stays the exact mirror image of the right one (§3.5).
//!
//! Dead-end turnarounds train the `turnaround` table alone, which the driver runs from
//! the moment the IR state says dead end ([`crate::driver::is_dead_end`]) until it says
//! corridor with the way out ahead; the dead end may be entered from a corridor, a
//! corner or a junction (a stub).

use maze::{Cell, CellClass, Exit, Heading, Maze};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Platform, Sim, wrap_angle};
use tabular::{Selection, Table, select};

use crate::action::{Action, mirror_action};
use crate::discretize::{self, mirror_state};
use crate::driver::{DriverConfig, Mode, Skill, Skills, Switch};
use crate::eval::dead_end_approaches;
use crate::frame::{Frame, Local};
use crate::reward::offset_heading_reward;

/// Fine-tuning settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FinetuneConfig {
    /// Control steps.
    pub steps: u64,
    /// α of Alg. 4.
    pub alpha: f32,
    /// β of Alg. 4. 0 keeps ρ at the corridor's: the turn tables are learned relative to
    /// the corridor's average reward, and a moving ρ diverged (to ±400) because the
    /// episode ends bootstrap from a different table.
    pub beta: f32,
    /// ε-greedy exploration at the start…
    pub epsilon: f32,
    /// … decaying linearly to this at the end: greedy episodes let the learner pay for
    /// the two-state limit cycles (§3.5, "stuck in-between two states") that random
    /// actions would otherwise break for it.
    pub epsilon_end: f32,
    /// Largest |lateral offset| of a start, metres.
    pub max_offset_m: f32,
    /// Largest |heading error| of a start, radians.
    pub max_heading: f32,
    /// Time cap per episode, seconds.
    pub cap_s: f32,
    /// Also tune the forward table in forward door situations (rows no corridor pose
    /// produces only, unless `forward_all`).
    pub forward: bool,
    /// Tune every forward row met in a forward door situation, corridor states too
    /// (fewer forward door failures, but the corridor rows it changes cost convergence
    /// from the large offsets of Fig. 3.11).
    pub forward_all: bool,
    /// Run the dead-end turnarounds, tuning the turnaround table: the corridor training
    /// alone leaves two-state limit cycles facing the dead-end wall.
    pub dead_ends: bool,
    /// Also run the corner and door situations (false: a dead-end-only phase).
    pub junctions: bool,
    /// ε at the start of dead-end episodes (decaying to `epsilon_end` too): a turnaround
    /// takes some 30 steps of turning through coarse states, and with the door ε the
    /// greedy two-state limit cycle facing the wall is never broken.
    pub dead_end_epsilon: f32,
    /// Share of dead-end episodes started at a random pose in the dead-end (any heading)
    /// instead of in front of it.
    pub dead_end_random_starts: f32,
    /// Share of episodes spent in dead-end situations (when the mazes have both kinds):
    /// a turnaround needs far more episodes than a door or a corner.
    pub dead_end_share: f32,
    /// Skill switching: the thesis's ([`DriverConfig::thesis`]), as every training drives.
    pub driver: DriverConfig,
    /// Validation checkpoints: this many times the tables are scored by the `validate`
    /// callback of [`finetune`] and the best-scoring tables are kept (0: the final ones).
    pub checkpoints: u32,
}

impl Default for FinetuneConfig {
    fn default() -> Self {
        FinetuneConfig {
            steps: 2_000_000,
            alpha: 0.2,
            beta: 0.0,
            epsilon: 0.05,
            epsilon_end: 0.0,
            max_offset_m: 0.05,
            max_heading: 15f32.to_radians(),
            cap_s: 40.0,
            forward: true,
            forward_all: false,
            dead_ends: true,
            junctions: true,
            dead_end_epsilon: 0.3,
            dead_end_random_starts: 0.5,
            dead_end_share: 0.4,
            driver: DriverConfig::thesis(),
            checkpoints: 12,
        }
    }
}

/// A corner or door situation of a maze.
#[derive(Clone, Debug, PartialEq)]
pub struct Situation {
    /// Index of the maze in the list given to [`finetune`].
    pub maze: usize,
    /// `Some(exit)` for a door action, `None` for an automatic corner or a dead-end.
    pub door_exit: Option<Exit>,
    /// A dead-end turnaround: the cell before the dead end and the heading out of it
    /// (the frame of the turnaround's reward). The route is the dead end's
    /// [`crate::eval::DeadEndApproach`] path; only the turnaround table learns.
    pub turn: Option<(Cell, Heading)>,
    /// The route: approach cell, junction or corner cell, exit corridor cells, each with
    /// its heading of travel.
    pub route: Vec<(Cell, Heading)>,
}

impl Situation {
    /// Whether this is a dead-end turnaround.
    pub fn is_dead_end(&self) -> bool {
        self.turn.is_some()
    }
}

/// The route from `approach` (heading `arrival`) through `junction` out along `out`.
pub fn route(
    maze: &Maze,
    approach: Cell,
    arrival: Heading,
    junction: Cell,
    out: Heading,
) -> Vec<(Cell, Heading)> {
    let mut r = vec![(approach, arrival), (junction, out)];
    let mut c = junction.step(out);
    while maze.class(c) == CellClass::Corridor {
        r.push((c, out));
        c = c.step(out);
    }
    if maze.class(c) == CellClass::DeadEnd {
        r.push((c, out));
    }
    r
}

/// Every door action and every corner (both directions) of the mazes whose approach is
/// a straight corridor cell, and every dead end.
pub fn situations(mazes: &[Maze]) -> Vec<Situation> {
    let mut out = Vec::new();
    for (m, maze) in mazes.iter().enumerate() {
        let topo = maze.topology();
        for d in topo.doors() {
            if maze.class(d.approach) != CellClass::Corridor {
                continue;
            }
            for e in d.label.kind.exits() {
                let r = route(
                    maze,
                    d.approach,
                    d.heading,
                    d.junction,
                    e.heading(d.heading),
                );
                // An exit straight into a one-cell stub has no corridor to end the door
                // skill in: the turnaround's situation, not a door's.
                if r.len() == 3 && maze.class(r[2].0) == CellClass::DeadEnd {
                    continue;
                }
                out.push(Situation {
                    maze: m,
                    door_exit: Some(e),
                    turn: None,
                    route: r,
                });
            }
        }
        for c in maze.cells() {
            if maze.class(c) != CellClass::Corner {
                continue;
            }
            let open: Vec<Heading> = Heading::ALL
                .into_iter()
                .filter(|&h| maze.is_open(c.step(h)))
                .collect();
            if open.len() != 2 {
                continue;
            }
            for (i, &side) in open.iter().enumerate() {
                let approach = c.step(side);
                if maze.class(approach) != CellClass::Corridor {
                    continue;
                }
                let r = route(maze, approach, side.opposite(), c, open[1 - i]);
                out.push(Situation {
                    maze: m,
                    door_exit: None,
                    turn: None,
                    route: r,
                });
            }
        }
        for a in dead_end_approaches(maze) {
            out.push(Situation {
                maze: m,
                door_exit: a.door_exit,
                turn: Some((a.before(), a.out)),
                route: a.path,
            });
        }
    }
    out
}

/// Eq. 3.1 for a dead-end turnaround, in the frame `out` through the cell before the
/// dead-end pointing out of it: within reach of the wall (the sensors see it,
/// [`crate::run::DEAD_END_REACH_M`]) the full circle counts, farther out the pose is
/// folded by corridor symmetry — the reward the corridor training uses (§3.4.1).
fn dead_end_reward(l: Local, cell_size: f32) -> f32 {
    let from_wall = l.along + 1.5 * cell_size;
    if from_wall < crate::run::DEAD_END_REACH_M {
        offset_heading_reward(l.x, l.theta)
    } else {
        let (x, t) = crate::frame::fold(l.x, l.theta);
        offset_heading_reward(x, t)
    }
}

/// What fine-tuning did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FinetuneReport {
    /// Episodes run.
    pub episodes: u64,
    /// Of which ended back in corridor mode in the exit corridor.
    pub successes: u64,
    /// Steps run.
    pub steps: u64,
    /// Episodes ended by a collision.
    pub collisions: u64,
    /// Episodes ended by leaving the route.
    pub wrong_way: u64,
    /// Failed episodes by the mode they ended in: corridor, corner or dead end, door.
    pub fail_modes: [u64; 3],
    /// Failed episodes by situation: corner, door, dead-end.
    pub fail_kinds: [u64; 3],
    /// Final ρ.
    pub rho: f32,
    /// The checkpoint kept (steps, validation score); `None` for the initial tables or
    /// without checkpoints.
    pub best_checkpoint: Option<(u64, f32)>,
}

/// Fine-tunes `skills.right` (and `skills.left` as its mirror; `skills.forward` door rows
/// if configured) in the corner and door situations of `mazes`, and
/// `skills.turnaround` in their dead ends. `corridor_state` tells the states the reward
/// table's sweeps produce (corridor and dead-end poses), whose forward rows stay frozen
/// at doors. `progress` gets the steps done.
#[allow(clippy::too_many_arguments)]
pub fn finetune(
    skills: &mut Skills,
    mazes: &[Maze],
    corridor_state: &dyn Fn(usize) -> bool,
    cfg: &FinetuneConfig,
    rho0: f32,
    seed: u64,
    progress: &mut dyn FnMut(u64),
    validate: &dyn Fn(&Skills) -> f32,
) -> FinetuneReport {
    let check_every = if cfg.checkpoints > 0 {
        (cfg.steps / cfg.checkpoints as u64).max(1)
    } else {
        u64::MAX
    };
    let mut next_check = check_every;
    let mut best: Option<(f32, Skills)> = if cfg.checkpoints > 0 {
        Some((validate(skills), skills.clone()))
    } else {
        None
    };
    let sits: Vec<Situation> = situations(mazes)
        .into_iter()
        .filter(|s| {
            if s.is_dead_end() {
                cfg.dead_ends
            } else {
                cfg.junctions
            }
        })
        .collect();
    let mut rep = FinetuneReport {
        rho: rho0,
        ..FinetuneReport::default()
    };
    if sits.is_empty() {
        return rep;
    }
    let dead: Vec<usize> = (0..sits.len()).filter(|&i| sits[i].is_dead_end()).collect();
    let other: Vec<usize> = (0..sits.len())
        .filter(|&i| !sits[i].is_dead_end())
        .collect();
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sims: Vec<Sim> = mazes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            Sim::new(m, EpuckConfig::default(), seed ^ ((i as u64 + 1) * 0x9e37))
                .expect("the built-in configuration passes its check")
        })
        .collect();
    // A failure is worth less than any state of the forward table, minus the most an
    // episode can cost before its time cap.
    let floor = skills
        .forward
        .touched_states()
        .map(|s| skills.forward.max(s))
        .fold(f32::INFINITY, f32::min);
    let cap_steps = cfg.cap_s / EpuckConfig::default().control_dt();
    let worst_step = 200.0 + rho0.abs();
    let fail_value = if floor.is_finite() { floor } else { 0.0 } - worst_step * cap_steps;

    let mut rho = rho0;
    let mut steps = 0u64;
    let mut next_report = 1u64 << 16;
    while steps < cfg.steps {
        let sit = if !dead.is_empty() && !other.is_empty() {
            let pool = if rng.random_bool(cfg.dead_end_share as f64) {
                &dead
            } else {
                &other
            };
            &sits[pool[rng.random_range(0..pool.len())]]
        } else {
            &sits[rng.random_range(0..sits.len())]
        };
        let maze = &mazes[sit.maze];
        let sim = &mut sims[sit.maze];
        let (approach, arrival) = sit.route[0];
        let f = Frame::through(maze, approach, arrival);
        let x0 = rng.random_range(-cfg.max_offset_m..=cfg.max_offset_m);
        let t0 = rng.random_range(-cfg.max_heading..=cfg.max_heading);
        let u0 = rng.random_range(-0.10..=0.05);
        let random_start = sit.is_dead_end() && rng.random_bool(cfg.dead_end_random_starts as f64);
        let start = if let (true, Some((before, out))) = (random_start, sit.turn) {
            let f = Frame::through(maze, before, out.opposite());
            // Anywhere in the dead-end cell or the cell before it, any heading: the later
            // parts of a turnaround get experience of their own, so the value of having
            // turned round reaches the wall-facing states sooner.
            let x = rng.random_range(-0.08..=0.08);
            let u = rng.random_range(0.0..=0.40);
            f.world(Local {
                x,
                along: u,
                theta: rng.random_range(-core::f32::consts::PI..core::f32::consts::PI),
            })
        } else {
            f.world(Local {
                x: x0,
                along: u0,
                theta: t0,
            })
        };
        if sim.set_pose(start).is_err() {
            continue;
        }
        let progress_frac = steps as f32 / cfg.steps.max(1) as f32;
        let eps0 = if sit.is_dead_end() {
            cfg.dead_end_epsilon
        } else {
            cfg.epsilon
        };
        let eps = Selection::EpsilonGreedy {
            epsilon: eps0 + (cfg.epsilon_end - eps0) * progress_frac,
        };
        let mut switch = Switch::new();
        if random_start {
            switch.dead_end();
        } else if let Some(e) = sit.door_exit {
            switch.door(e);
        }
        let c0 = sim.collisions();
        let cap = (cfg.cap_s / sim.config().control_dt()) as u32;
        let mut lv = discretize::levels(sim.readings());
        switch.update(&lv, &cfg.driver);
        rep.episodes += 1;
        let mut done_ok = false;
        for _ in 0..cap {
            let s = discretize::state_of_levels(&lv);
            let skill = switch.skill();
            let learn = if sit.is_dead_end() {
                skill == Skill::Turnaround
            } else {
                match skill {
                    Skill::Forward => {
                        cfg.forward
                            && matches!(switch.mode, Mode::Door(_))
                            && (cfg.forward_all || !corridor_state(s))
                    }
                    Skill::Turnaround => false,
                    _ => true,
                }
            };
            let choice = if learn {
                select(skills.table(skill), s, eps, &mut rng)
            } else {
                select(skills.table(skill), s, Selection::Greedy, &mut rng)
            };
            let (l, r) = Action::from_index(choice.action).wheel_speeds();
            let out = sim.step(l, r);
            steps += 1;
            let p = sim.pose();
            lv = discretize::levels(sim.readings());
            let mut next = switch;
            next.update(&lv, &cfg.driver);
            let y = discretize::state_of_levels(&lv);
            let k = maze
                .cell_at(p.x, p.y)
                .and_then(|c| sit.route.iter().position(|&(rc, _)| rc == c));
            // Reward and terminal value.
            let (reward, terminal): (f32, Option<f32>) = match k {
                _ if out.collided => {
                    rep.collisions += 1;
                    (-150.0, Some(fail_value))
                }
                None => {
                    rep.wrong_way += 1;
                    (-150.0, Some(fail_value))
                }
                Some(_) if let Some((before, out)) = sit.turn => {
                    let l = Frame::through(maze, before, out).local(p);
                    let r = dead_end_reward(l, maze.cell_size);
                    // The turnaround ends when the switch hands over (to corridor
                    // following or a corner); the skill taking over values the state.
                    let done = switch.mode == Mode::DeadEnd && next.mode != Mode::DeadEnd;
                    let max_next = || match next.skill() {
                        Skill::Left => skills.right.max(mirror_state(y)),
                        ns => skills.table(ns).max(y),
                    };
                    if done {
                        (r, Some(max_next()))
                    } else {
                        (r, None)
                    }
                }
                Some(k) => {
                    let (cell, h) = sit.route[k];
                    let l = Frame::through(maze, cell, h).local(p);
                    let r = offset_heading_reward(l.x, l.theta);
                    let done = k >= 2
                        && next.mode == Mode::Corridor
                        && wrap_angle(p.theta - h.angle()).abs() < 60f32.to_radians();
                    if done {
                        (r, Some(skills.forward.max(y)))
                    } else {
                        (r, None)
                    }
                }
            };
            if learn {
                let max_next = terminal.unwrap_or_else(|| {
                    let ns = next.skill();
                    match ns {
                        Skill::Left => skills.right.max(mirror_state(y)),
                        _ => skills.table(ns).max(y),
                    }
                });
                // Left experience trains the right table in mirror image.
                let (tbl, xs, xa): (Skill, usize, usize) = match skill {
                    Skill::Left => (Skill::Right, mirror_state(s), mirror_action(choice.action)),
                    other => (other, s, choice.action),
                };
                let t: &mut Table = skills.table_mut(tbl);
                let q = t.get(xs, xa);
                let max_x = t.max(xs);
                let target = reward - rho + max_next;
                let v = q * (1.0 - cfg.alpha) + cfg.alpha * target;
                t.set(xs, xa, v);
                if !choice.exploratory {
                    rho = rho * (1.0 - cfg.beta) + cfg.beta * (reward + max_next - max_x);
                }
                // Keep the mirror images in step.
                match tbl {
                    Skill::Right => skills.left.set(mirror_state(xs), mirror_action(xa), v),
                    Skill::Forward => skills.forward.set(mirror_state(xs), mirror_action(xa), v),
                    Skill::Turnaround => {
                        skills
                            .turnaround
                            .set(mirror_state(xs), mirror_action(xa), v)
                    }
                    Skill::Left => {}
                }
            }
            switch = next;
            if terminal.is_some() {
                if k.is_some()
                    && !out.collided
                    && sim.collisions() == c0
                    && (next.mode == Mode::Corridor || sit.is_dead_end())
                {
                    rep.successes += 1;
                    done_ok = true;
                }
                break;
            }
        }
        if !done_ok {
            let m = match switch.mode {
                Mode::Corridor | Mode::Invert => 0,
                Mode::Corner | Mode::DeadEnd => 1,
                Mode::Door(_) => 2,
            };
            rep.fail_modes[m] += 1;
            rep.fail_kinds[if sit.is_dead_end() {
                2
            } else {
                usize::from(sit.door_exit.is_some())
            }] += 1;
        }
        if steps >= next_report {
            progress(steps);
            next_report += 1 << 16;
        }
        if steps >= next_check {
            next_check += check_every;
            let score = validate(skills);
            if best.as_ref().is_none_or(|b| score > b.0) {
                best = Some((score, skills.clone()));
                rep.best_checkpoint = Some((steps, score));
            }
        }
    }
    if let Some((_, b)) = best {
        *skills = b;
    }
    progress(steps);
    rep.steps = steps;
    rep.rho = rho;
    rep
}
