//! [`SkillsView`]: the page's low-level view (ch. 3) — one skill at a time driving the
//! simulated E-puck in one maze, a few control steps per animation frame, with the IR state
//! and the action of every step. Everything comes from `skills::view` (the skill's driving
//! rule, the Fig. 3.11 starts, the default placements); this type only holds the run and
//! hands its values over with serde-wasm-bindgen. The trails being superposed are the
//! page's (animation state lives in JS).

use maze::Maze;
use serde::Serialize;
use sim::Pose;
use skills::Skills;
use skills::eval::ConvergeConfig;
use skills::view::{Decision, Sensed, SkillRun, ViewSkill, converge_starts, default_pose};
use wasm_bindgen::prelude::*;

use crate::{err, maze_summary, to_js};

/// The most control steps one [`SkillsView::step`] call drives (about 10 minutes of
/// simulated time), so that a bad count cannot hang the page.
pub const MAX_STEPS_PER_CALL: u32 = 10_000;

/// One maze, the low-level tables, the picked skill and the run under way.
#[wasm_bindgen]
pub struct SkillsView {
    maze: Maze,
    skills: Option<Skills>,
    skill: ViewSkill,
    seed: u64,
    run: Option<SkillRun>,
}

/// What [`SkillsView::step`] returns.
#[derive(Serialize)]
struct Stepped {
    /// The poses after each step, flat `[x, y, …]` (m).
    trail: Vec<f32>,
    /// The last step's decision (null when no step was asked for).
    decision: Option<Decision>,
    /// What the robot senses where it stands now.
    robot: Sensed,
    /// Control steps driven since the robot was placed.
    steps: u64,
    /// Simulated seconds since then.
    time_s: f64,
    /// Steps stopped by a wall since then.
    collisions: u64,
}

#[wasm_bindgen]
impl SkillsView {
    /// Parses and validates a maze file; throws the maze crate's message when refused.
    /// The skill starts as `corridor`, the seed as 1.
    #[wasm_bindgen(constructor)]
    pub fn new(source: &str, maze_json: &str) -> Result<SkillsView, JsError> {
        let maze = Maze::from_json(source, maze_json.as_bytes()).map_err(err)?;
        Ok(SkillsView {
            maze,
            skills: None,
            skill: ViewSkill::Corridor,
            seed: 1,
            run: None,
        })
    }

    /// The skill names, in the order the page offers them.
    pub fn skill_names() -> Vec<String> {
        ViewSkill::ALL
            .iter()
            .map(|s| s.name().to_string())
            .collect()
    }

    /// The maze as the page draws it (`check_maze`'s summary).
    pub fn summary(&self) -> Result<JsValue, JsError> {
        to_js(&maze_summary(&self.maze))
    }

    /// Hands over the four pretrained tables (the bytes of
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

    /// Picks the skill by name (`skill_names`); throws for an unknown one. The run under
    /// way ends (the robot must be placed again).
    pub fn set_skill(&mut self, name: &str) -> Result<(), JsError> {
        self.skill = ViewSkill::from_name(name).map_err(err)?;
        self.run = None;
        Ok(())
    }

    /// The picked skill's name.
    pub fn skill(&self) -> String {
        self.skill.name().to_string()
    }

    /// The seed of the simulator's noise (sensors, wheel slip) for the next placement.
    pub fn set_seed(&mut self, seed: u64) {
        self.seed = seed;
    }

    /// Places the robot at `(x, y)` m heading `theta` rad with the seed, for the picked
    /// skill; returns what it senses there. Throws the simulator's reason for a pose that
    /// does not fit (in a wall, outside the maze, not finite) and keeps the run under way.
    pub fn place(&mut self, x: f32, y: f32, theta: f32) -> Result<JsValue, JsError> {
        self.place_seeded(Pose::new(x, y, theta), self.seed)
    }

    /// Where the robot goes for the picked skill until the visitor places it, `[x, y, θ]`
    /// (`skills::view::default_pose`); throws when the maze has no place for the skill.
    pub fn default_pose(&self) -> Result<Vec<f32>, JsError> {
        let p = default_pose(&self.maze, self.skill).map_err(err)?;
        Ok(vec![p.x, p.y, p.theta])
    }

    /// The 48 start poses of Fig. 3.11, `[[x, y, θ], …]` (m, rad); throws where the
    /// convergence evaluation refuses the maze (no straight corridor long enough).
    pub fn starts(&self) -> Result<JsValue, JsError> {
        let starts = converge_starts(&self.maze, &ConvergeConfig::default()).map_err(err)?;
        let v: Vec<[f32; 3]> = starts.iter().map(|p| [p.x, p.y, p.theta]).collect();
        to_js(&v)
    }

    /// Places the robot at Fig. 3.11's start `k` with seed `seed + k` (so that with the
    /// corridor skill its run is the convergence evaluation's trial `k`); returns what it
    /// senses there. Throws for `k` past the last start.
    pub fn place_start(&mut self, k: usize) -> Result<JsValue, JsError> {
        let starts = converge_starts(&self.maze, &ConvergeConfig::default()).map_err(err)?;
        let Some(&pose) = starts.get(k) else {
            return Err(err(skills::view::ViewError::NoStart { k, n: starts.len() }));
        };
        self.place_seeded(pose, self.seed.wrapping_add(k as u64))
    }

    /// Drives `n` control steps (1 to [`MAX_STEPS_PER_CALL`]; 0 drives none) of the picked
    /// skill: `{trail: [x, y, …] (the pose after each step), decision: {levels (1–6),
    /// state, action, action_name, wheels: [l, r], table, mode, collided, pose} (the last
    /// step's), robot: {pose, readings, levels} (now), steps, time_s, collisions}`.
    /// Throws before the robot is placed, without tables, or for a count above the limit.
    pub fn step(&mut self, n: u32) -> Result<JsValue, JsError> {
        if n > MAX_STEPS_PER_CALL {
            return Err(JsError::new(&format!(
                "at most {MAX_STEPS_PER_CALL} steps per call, asked for {n}"
            )));
        }
        let Some(skills) = self.skills.as_ref() else {
            return Err(JsError::new("the low-level tables are not loaded"));
        };
        let Some(run) = self.run.as_mut() else {
            return Err(JsError::new("place the robot before stepping"));
        };
        let mut trail = Vec::with_capacity(2 * n as usize);
        let mut decision = None;
        for _ in 0..n {
            let d = run.step(skills, &self.maze);
            trail.extend_from_slice(&d.pose[..2]);
            decision = Some(d);
        }
        to_js(&Stepped {
            trail,
            decision,
            robot: run.sensed(),
            steps: run.steps(),
            time_s: run.time_s(),
            collisions: run.collisions(),
        })
    }

    /// Whether a robot is placed.
    pub fn placed(&self) -> bool {
        self.run.is_some()
    }

    /// Ends the run under way (the skill, seed and tables stay).
    pub fn reset(&mut self) {
        self.run = None;
    }
}

impl SkillsView {
    fn place_seeded(&mut self, pose: Pose, seed: u64) -> Result<JsValue, JsError> {
        let run = SkillRun::new(&self.maze, self.skill, pose, seed).map_err(err)?;
        let sensed = run.sensed();
        self.run = Some(run);
        to_js(&sensed)
    }
}
