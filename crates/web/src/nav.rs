//! [`Nav`]: one maze with its high level, seen from the page — train (in slices of
//! decisions the page schedules), report, tour one decision at a time with the trail the
//! robot drove, place obstacles. Every number comes from `hierarchy`; the reports are
//! `hierarchy::report`'s, the same objects `hrlnav train` / `hrlnav tour --json` print.
//! The page measures wall-clock time itself (`performance.now`) and passes it in.
//! The blocked-door memory (§4.4) lives here between runs, in the file format of
//! `hrlnav dynamic --memory FILE`: the page keeps it per maze in localStorage
//! ([`Nav::memory_json`], [`Nav::set_memory`]); a tour adds the blocks it detects, and
//! training honours it (and prunes it) as the CLI's next run does.
//! The cells blocked in the page are obstacles to a training towards one goal (as
//! `hrlnav train` on the maze file with those `blocked` cells), while a tour's training
//! is `hrlnav tour --block`'s: on the maze file, the blocks left for the tour to find.

use hierarchy::report::{TourContext, tour_report, train_report};
use hierarchy::session::{self, LowLevelKind};
use hierarchy::{
    BlockedMemory, LowLevel, Planner, Preset, StateId, Task, Tour, TourConfig, TourEvent, Trainer,
    World,
};
use maze::{Cell, Maze};
use serde_json::{Value, json};
use sim::{EpuckConfig, Pose, Sim};
use skills::Skills;
use wasm_bindgen::prelude::*;

use crate::{err, maze_summary, to_js};

struct TourRun {
    tour: Tour,
    ll: Box<dyn LowLevel>,
    planner: Planner,
    started_blocked: Vec<Cell>,
}

/// A maze, its state space and what was learned on it (see the module docs).
#[wasm_bindgen]
pub struct Nav {
    maze: Maze,
    world: World,
    skills: Option<Skills>,
    display: Sim,
    blocked: Vec<Cell>,
    kind: LowLevelKind,
    seed: u64,
    /// The preset of the current (or last) training.
    preset: Preset,
    trainer: Option<Trainer>,
    train_ll: Option<Box<dyn LowLevel>>,
    target_episodes: usize,
    multi: bool,
    /// The maze the current training's low level drives in (its `blocked` cells are
    /// obstacles), for the training's oracle and greedy trails.
    train_maze: Maze,
    tour: Option<TourRun>,
    /// §4.4's blocked-door memory between runs (training starts from it and leaves its
    /// pruned state here; tours add what they detect).
    memory: BlockedMemory,
}

fn low_level(
    kind: LowLevelKind,
    maze: &Maze,
    skills: Option<&Skills>,
    seed: u64,
) -> Result<Box<dyn LowLevel>, JsError> {
    session::low_level(kind, maze, skills, seed).map_err(err)
}

#[wasm_bindgen]
impl Nav {
    /// Parses and validates a maze file; throws the maze crate's message when refused.
    #[wasm_bindgen(constructor)]
    pub fn new(source: &str, maze_json: &str) -> Result<Nav, JsError> {
        let maze = Maze::from_json(source, maze_json.as_bytes()).map_err(err)?;
        let world = World::new(&maze);
        let cfg = EpuckConfig {
            voltage_noise: 0.0,
            slip_sigma: 0.0,
            ..EpuckConfig::default()
        };
        let display = Sim::new(&maze, cfg, 1).map_err(err)?;
        let blocked = maze.blocked.clone();
        Ok(Nav {
            train_maze: maze.clone(),
            maze,
            world,
            skills: None,
            display,
            blocked,
            kind: LowLevelKind::Topo,
            seed: 1,
            preset: Preset::Ours,
            trainer: None,
            train_ll: None,
            target_episodes: 0,
            multi: false,
            tour: None,
            memory: BlockedMemory::default(),
        })
    }

    /// The maze as the page draws it (grid, classes, walls, junctions, doors,
    /// goals, starts, blocks, the file text).
    pub fn summary(&self) -> Result<JsValue, JsError> {
        to_js(&maze_summary(&self.maze))
    }

    /// The high-level state labels, in state order.
    pub fn state_labels(&self) -> Result<JsValue, JsError> {
        let labels: Vec<&str> = self
            .world
            .states()
            .iter()
            .map(|s| s.label.as_str())
            .collect();
        to_js(&labels)
    }

    /// The high-level states, `[{label, cell: [c, r], heading, door, actions}]`;
    /// `actions` names the state's two actions in the order of [`Nav::q_values`].
    pub fn states(&self) -> Result<JsValue, JsError> {
        let v: Vec<Value> = self
            .world
            .state_ids()
            .zip(self.world.states())
            .map(|(i, s)| {
                let door = matches!(s.kind, hierarchy::StateKind::Door(_));
                let actions = self.world.actions(i).map(|a| a.name());
                json!({"label": s.label, "cell": [s.cell.col, s.cell.row], "heading": s.heading.to_string(), "door": door, "actions": actions})
            })
            .collect();
        to_js(&v)
    }

    /// The learned Q values of the last training, two per high-level state in state order
    /// (the actions [`Nav::states`] names); empty before any training.
    pub fn q_values(&self) -> Vec<f32> {
        self.trainer
            .as_ref()
            .map_or_else(Vec::new, |t| t.q().values().to_vec())
    }

    /// Hands over the four pretrained low-level tables (the bytes of
    /// `web/tables/{forward,left,right,turnaround}.table`); throws the skills crate's
    /// message when one is corrupt or of the wrong size.
    pub fn set_tables(
        &mut self,
        forward: &[u8],
        left: &[u8],
        right: &[u8],
        turnaround: &[u8],
    ) -> Result<(), JsError> {
        self.skills = Some(Skills::from_bytes(forward, left, right, turnaround).map_err(err)?);
        Ok(())
    }

    /// Whether the low-level tables are loaded.
    pub fn has_tables(&self) -> bool {
        self.skills.is_some()
    }

    /// Starts training: `goal` by name (empty: the maze's only goal, or for `multi` the
    /// `gym` or the last goal), `episodes`, `seed`; `multi` trains like `hrlnav tour`
    /// (starts at the other goals, Alg. 6; the maze file's blocks only, the page's are
    /// left for the tour to find), otherwise like `hrlnav train` (the maze's starts,
    /// with the cells of [`Nav::set_blocked`] as obstacles). `low_level` is `"topo"`
    /// (the corridor-time model) or `"sim"` (the simulated E-puck); `preset` is `"ours"`
    /// or `"thesis"` (`hrlnav train --preset`; empty: ours).
    pub fn train_begin(
        &mut self,
        goal: &str,
        episodes: usize,
        seed: u64,
        multi: bool,
        low_level_name: &str,
        preset: &str,
    ) -> Result<(), JsError> {
        let kind = match low_level_name {
            "" => LowLevelKind::Topo,
            name => LowLevelKind::from_name(name).map_err(err)?,
        };
        let preset = match preset {
            "" => Preset::Ours,
            name => session::preset(name).map_err(err)?,
        };
        let goal = (!goal.is_empty()).then_some(goal);
        let (g, starts, task) = if multi {
            let g = session::tour_training_goal(&self.maze, goal).map_err(err)?;
            (g, session::tour_starts(&self.world, g), Task::MultiGoal)
        } else {
            let g = session::training_goal(&self.maze, goal).map_err(err)?;
            (g, self.world.start_states().to_vec(), Task::SingleGoal)
        };
        let mut trainer =
            Trainer::new(self.world.clone(), g, starts, preset.config(task), seed).map_err(err)?;
        trainer.set_path_config(preset.path_config());
        trainer.blocked = self.memory.clone();
        let train_maze = if multi {
            self.maze.clone()
        } else {
            self.maze.with_blocked(self.blocked.clone()).map_err(err)?
        };
        self.train_ll = Some(low_level(kind, &train_maze, self.skills.as_ref(), seed)?);
        self.train_maze = train_maze;
        self.trainer = Some(trainer);
        self.kind = kind;
        self.seed = seed;
        self.preset = preset;
        self.target_episodes = episodes;
        self.multi = multi;
        self.tour = None;
        Ok(())
    }

    /// Runs at most `decisions` high-level decisions of training (stopping at the episode
    /// target); returns the episodes finished so far.
    pub fn train_run(&mut self, decisions: u32) -> Result<usize, JsError> {
        let (Some(t), Some(ll)) = (self.trainer.as_mut(), self.train_ll.as_mut()) else {
            return Err(JsError::new("train_run before train_begin"));
        };
        for _ in 0..decisions {
            if t.episodes().len() >= self.target_episodes {
                break;
            }
            t.step(ll.as_mut()).map_err(err)?;
        }
        if t.episodes().len() >= self.target_episodes {
            self.memory = t.blocked.clone();
        }
        Ok(t.episodes().len())
    }

    /// The cells the current (or last) training treats as obstacles, flat `[col, row, …]`:
    /// the page's blocks for a training towards one goal, the maze file's for a tour's.
    pub fn train_blocked(&self) -> Vec<i32> {
        self.train_maze
            .blocked
            .iter()
            .flat_map(|c| [c.col, c.row])
            .collect()
    }

    /// Whether the episode target is reached.
    pub fn train_done(&self) -> bool {
        self.trainer
            .as_ref()
            .is_some_and(|t| t.episodes().len() >= self.target_episodes)
    }

    /// Episodes finished so far.
    pub fn episodes_done(&self) -> usize {
        self.trainer.as_ref().map_or(0, |t| t.episodes().len())
    }

    /// Decisions (steps) of each finished episode from `from` on (Fig. 4.4).
    pub fn steps_since(&self, from: usize) -> Vec<u32> {
        let Some(t) = self.trainer.as_ref() else {
            return Vec::new();
        };
        t.episodes()
            .get(from..)
            .unwrap_or(&[])
            .iter()
            .map(|e| u32::try_from(e.steps).unwrap_or(u32::MAX))
            .collect()
    }

    /// Reward sum of each finished episode from `from` on (Fig. 4.5).
    pub fn rewards_since(&self, from: usize) -> Vec<f32> {
        let Some(t) = self.trainer.as_ref() else {
            return Vec::new();
        };
        t.episodes()
            .get(from..)
            .unwrap_or(&[])
            .iter()
            .map(|e| e.reward_sum)
            .collect()
    }

    /// Visits per high-level state, in state order (Fig. 4.3).
    pub fn visits(&self) -> Vec<f64> {
        self.trainer
            .as_ref()
            .map_or_else(Vec::new, |t| t.visits().iter().map(|&v| v as f64).collect())
    }

    /// The training report, exactly `hrlnav train --json`'s object (the greedy run from
    /// every start next to the oracle included); `wall_s` is the page's measured time.
    pub fn train_report(&mut self, wall_s: f64) -> Result<JsValue, JsError> {
        let (Some(t), Some(ll)) = (self.trainer.as_ref(), self.train_ll.as_mut()) else {
            return Err(JsError::new("no training to report"));
        };
        let oracle = session::oracle(
            self.kind,
            &self.train_maze,
            &self.world,
            self.skills.as_ref(),
            self.seed,
            t.config().invert,
        )
        .map_err(err)?;
        to_js(&train_report(t, ll.as_mut(), &oracle, wall_s, self.preset))
    }

    /// The greedy trajectory from every start (Fig. 4.6), `[{start, reached,
    /// points: [x, y, …]}]` in metres (null pairs: a gap): the simulator's recorded
    /// path, or the corridor-time model's corridors.
    pub fn greedy_trails(&mut self) -> Result<JsValue, JsError> {
        let (Some(t), Some(ll)) = (self.trainer.as_ref(), self.train_ll.as_mut()) else {
            return Err(JsError::new("nothing trained yet"));
        };
        let mut out = Vec::new();
        for &s in t.starts() {
            ll.record_trail(true);
            let run = t.greedy(ll.as_mut(), s);
            let points: Vec<Value> = ll
                .take_trail()
                .iter()
                .flat_map(|p| [p.x, p.y])
                .map(|v| if v.is_nan() { Value::Null } else { json!(v) })
                .collect();
            ll.record_trail(false);
            out.push(json!({"start": run.start, "reached": run.reached, "points": points}));
        }
        to_js(&out)
    }

    /// Places the dynamic obstacles (flat `[col, row, …]`); refused with the maze
    /// crate's message if a cell is not a straight corridor cell. A running tour sees
    /// them from its next decision on, or from where the robot is in the decision under
    /// way with [`Nav::tour_redrive`].
    pub fn set_blocked(&mut self, cells: &[i32]) -> Result<(), JsError> {
        let cells: Vec<Cell> = cells
            .chunks_exact(2)
            .map(|c| Cell::new(c[0], c[1]))
            .collect();
        let physical = self.maze.with_blocked(cells.clone()).map_err(err)?;
        self.display.set_maze(&physical);
        if let Some(run) = self.tour.as_mut() {
            run.ll.set_blocked(&cells);
        }
        self.blocked = cells;
        Ok(())
    }

    /// Starts a tour over `route` (comma-separated goal names) with what the last
    /// training learned; `planner` is `"memorised"` (the thesis) or `"graph"`.
    pub fn tour_begin(&mut self, route: &str, planner: &str) -> Result<(), JsError> {
        let route = self.route(route)?;
        let Some(trainer) = self.trainer.as_ref() else {
            return Err(JsError::new("train the high level before a tour"));
        };
        let planner = match planner {
            "" => Planner::Memorised,
            name => Planner::from_name(name).map_err(err)?,
        };
        let blocked_maze = self.maze.with_blocked(self.blocked.clone()).map_err(err)?;
        let mut ll = low_level(
            self.kind,
            &blocked_maze,
            self.skills.as_ref(),
            session::tour_seed(self.seed),
        )?;
        ll.set_blocked(&self.blocked);
        let invert = trainer.config().invert;
        let oracle = session::oracle(
            self.kind,
            &blocked_maze,
            &self.world,
            self.skills.as_ref(),
            self.seed,
            invert,
        )
        .map_err(err)?;
        ll.record_trail(true);
        let cfg = TourConfig {
            planner,
            invert,
            ..TourConfig::default()
        };
        let mut tour = Tour::new(trainer, route, cfg, Some(oracle)).map_err(err)?;
        tour.set_blocked_memory(self.memory.clone());
        self.tour = Some(TourRun {
            tour,
            ll,
            planner,
            started_blocked: self.blocked.clone(),
        });
        Ok(())
    }

    /// Checks a route (comma-separated goal names) before anything is trained for it;
    /// throws the message [`Nav::tour_begin`] would (an unknown goal, fewer than two).
    pub fn check_route(&self, route: &str) -> Result<(), JsError> {
        self.route(route).map(|_| ())
    }

    /// One decision of the tour: `{event: "moved" | "leg" | "finished",
    /// from, to (state labels), action, trail: [x, y, t, …] (metres, seconds since the
    /// decision began; a null x: a supervisor jump), leg (a finished leg's result)}`.
    pub fn tour_step(&mut self) -> Result<JsValue, JsError> {
        let Some(run) = self.tour.as_mut() else {
            return Err(JsError::new("no tour under way"));
        };
        let s = run.tour.state();
        let event = run.tour.step(run.ll.as_mut()).map_err(err)?;
        self.decision_js(s, &event)
    }

    /// Takes the decision [`Nav::tour_step`] last returned again with the cells now blocked
    /// ([`Nav::set_blocked`]) in place from `at_s` seconds into it (the playback clock of
    /// that decision when the visitor blocked or unblocked a cell): `hierarchy`'s
    /// [`Tour::redrive`]. Returns the decision's new object, as [`Nav::tour_step`]'s with
    /// the whole decision's trail (the same as before up to `at_s`), or null when there is
    /// nothing to re-drive (an invert, a leg ended without a decision); the blocks then
    /// count from the next decision.
    pub fn tour_redrive(&mut self, at_s: f32) -> Result<JsValue, JsError> {
        let Some(run) = self.tour.as_mut() else {
            return Err(JsError::new("no tour under way"));
        };
        let Some(event) = run
            .tour
            .redrive(run.ll.as_mut(), at_s, &self.blocked)
            .map_err(err)?
        else {
            return Ok(JsValue::NULL);
        };
        self.memory = run.tour.blocked_memory().clone();
        let from = run
            .tour
            .last_decision()
            .map_or(run.tour.state(), |d| d.from);
        self.decision_js(from, &event)
    }

    /// The blocked-door memory as the file `hrlnav dynamic --memory FILE` reads and
    /// writes (`{"format": "hrlnav-blocked-memory", "version": 1, "maze", "blocked":
    /// [{state, action, via, open_seen}]}`).
    pub fn memory_json(&self) -> String {
        self.memory.to_json(&self.world)
    }

    /// Replaces the blocked-door memory with a memory file's text (empty: forget it);
    /// throws the hierarchy crate's message for a file of another maze or a bad label,
    /// and keeps the current memory then.
    pub fn set_memory(&mut self, text: &str) -> Result<(), JsError> {
        self.memory = if text.trim().is_empty() {
            BlockedMemory::default()
        } else {
            BlockedMemory::from_json(&self.world, "the saved blocked-door memory", text)
                .map_err(err)?
        };
        Ok(())
    }

    /// The tour report, exactly `hrlnav tour --json`'s object; `train_wall_s` is the
    /// page's measured training time.
    pub fn tour_report(&self, train_wall_s: f64) -> Result<JsValue, JsError> {
        let (Some(run), Some(trainer)) = (self.tour.as_ref(), self.trainer.as_ref()) else {
            return Err(JsError::new("no tour to report"));
        };
        let report = run.tour.report();
        let ctx = TourContext {
            planner: run.planner,
            low_level: run.ll.name(),
            episodes: Some(self.target_episodes),
            loaded: false,
            train_wall_s: Some(train_wall_s),
            blocked: &run.started_blocked,
            preset: self.preset,
        };
        to_js(&tour_report(trainer, &report, &ctx))
    }

    /// The six IR readings (m) and their Table 3.2 levels (1–6) the robot would have at
    /// pose `(x, y, θ)` with the current obstacles: 12 numbers, or none if the pose does
    /// not fit (noise-free, for drawing the rays).
    pub fn sense_at(&mut self, x: f32, y: f32, theta: f32) -> Vec<f32> {
        if self.display.set_pose(Pose::new(x, y, theta)).is_err() {
            return Vec::new();
        }
        let r = *self.display.readings();
        let lv = skills::discretize::levels(&r);
        r.iter()
            .copied()
            .chain(lv.iter().map(|&l| f32::from(l)))
            .collect()
    }
}

impl Nav {
    /// The object of a tour decision taken in state `s` that ended in `event` (see
    /// [`Nav::tour_step`]), with the trail the low level recorded (taken).
    fn decision_js(&mut self, s: StateId, event: &TourEvent) -> Result<JsValue, JsError> {
        let Some(run) = self.tour.as_mut() else {
            return Err(JsError::new("no tour under way"));
        };
        let n = run.tour.state();
        let trail = timed_trail(&run.ll.take_trail());
        let (name, leg) = match event {
            TourEvent::Moved | TourEvent::Blocked { .. } => ("moved", Value::Null),
            TourEvent::LegDone(l) => ("leg", json!(l)),
            TourEvent::Finished => ("finished", Value::Null),
        };
        let decision = run.tour.last_decision();
        let action = decision.map(|d| self.world.actions(d.from)[d.action].name());
        let blocked = decision.is_some_and(|d| d.blocked);
        if blocked {
            self.memory = run.tour.blocked_memory().clone();
        }
        to_js(&json!({
            "event": name, "from": self.world.label(s), "to": self.world.label(n), "state": n,
            "action": action, "trail": trail, "leg": leg, "blocked": blocked,
        }))
    }

    /// The goal indices of a comma-separated route of goal names.
    fn route(&self, route: &str) -> Result<Vec<maze::GoalId>, JsError> {
        session::route(&self.maze, route.split(',')).map_err(err)
    }
}

/// A recorded trail as flat `[x, y, t]` triples (null x, y: a supervisor jump).
fn timed_trail(points: &[hierarchy::TrailPoint]) -> Vec<Value> {
    points
        .iter()
        .flat_map(|p| {
            if p.is_jump() {
                [Value::Null, Value::Null, json!(p.t_s)]
            } else {
                [json!(p.x), json!(p.y), json!(p.t_s)]
            }
        })
        .collect()
}
