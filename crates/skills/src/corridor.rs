//! Corridor training (§3.5): R-learning (Alg. 4) in a straight corridor with dead-ends,
//! the robot teleported by the supervisor to a random pose whenever it has reached the
//! centre (and held it for a moment, so that the centre's own actions are learned), and
//! also after a collision — without that reset R-learning settles on pressing into a
//! wall (docs/low-level.md). Q-learning and SARSA run the same loop for the comparison of §5.2.

use core::f32::consts::PI;

use maze::Maze;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Pose, Sim};
use tabular::{QLearning, RLearning, Sarsa, Selection, Table, select};

use crate::SkillsError;
use crate::action::{ACTIONS, Action, mirror_action};
use crate::discretize::{self, STATES, mirror_state};
use crate::frame::Local;
use crate::reward::RewardTable;
use crate::run::StraightRun;

/// Where the reward of a step comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RewardSource {
    /// The thesis's state reward table, `RewardTable[next state]` (Alg. 4 line 4).
    StateTable,
    /// Eq. 3.1 at the supervisor's true pose after the step (simulation only too).
    Pose,
}

impl RewardSource {
    /// `"state-table"` or `"pose"`.
    pub fn name(self) -> &'static str {
        match self {
            RewardSource::StateTable => "state-table",
            RewardSource::Pose => "pose",
        }
    }
}

/// The learning rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Learner {
    /// R-learning, Alg. 4 (the thesis).
    R,
    /// Q-learning, Eq. 2.4, with discount γ.
    Q {
        /// Discount factor.
        gamma: f32,
    },
    /// SARSA, Eq. 2.5, with discount γ.
    Sarsa {
        /// Discount factor.
        gamma: f32,
    },
}

impl Learner {
    /// `"r-learning"`, `"q-learning"` or `"sarsa"`.
    pub fn name(self) -> &'static str {
        match self {
            Learner::R => "r-learning",
            Learner::Q { .. } => "q-learning",
            Learner::Sarsa { .. } => "sarsa",
        }
    }
}

/// Corridor-training settings. Defaults: the thesis where it says (β = 0.05, §3.3;
/// "high α is better", "more exploration is better"), our own choices elsewhere
/// (docs/low-level.md compares them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorridorConfig {
    /// Control steps of 64 ms.
    pub steps: u64,
    /// Learning rate of the table values (α of Alg. 4).
    pub alpha: f32,
    /// Learning rate of ρ (β of Alg. 4; 0.05, §3.3).
    pub beta: f32,
    /// ε of the ε-greedy selection.
    pub epsilon: f32,
    /// The learning rule.
    pub learner: Learner,
    /// The reward source.
    pub reward: RewardSource,
    /// Also write each update into the mirror state/action, keeping the table
    /// mirror-symmetric like the corridor (§3.4.3).
    pub mirror: bool,
    /// "At the centre": |lateral offset| below this, metres…
    pub centre_offset_m: f32,
    /// … and |heading error| below this, radians.
    pub centre_heading: f32,
    /// Steps the centre must be held before the teleport.
    pub hold_steps: u32,
    /// Longest stretch between teleports, steps.
    pub max_episode_steps: u32,
    /// Largest |lateral offset| of a random start pose, metres.
    pub start_max_offset_m: f32,
    /// Points on the learning curve.
    pub curve_points: usize,
    /// Reward of a step that ends in a collision, `Some` beyond the thesis: the supervisor
    /// then teleports the robot, and without a cost above that of recovering, the
    /// teleport makes a collision a cheap escape from a bad pose. `None` is Alg. 4 as
    /// written: the step is learned like any other, its reward that of the state at
    /// contact, and the next step starts from the teleported pose.
    pub collision_reward: Option<f32>,
    /// Beyond the thesis, for the pose reward: a lateral offset below this (metres) counts
    /// as centred, and earns Eq. 3.1's centred branch whatever the heading's sign
    /// ([`crate::reward::banded_offset_heading_reward`]). 0 is Eq. 3.1 as written, where a
    /// robot a millimetre off the centre line and turned a hair away from it earns −10
    /// instead of +15.
    pub centre_band_m: f32,
    /// Beyond the thesis: the reward added for a control step that moves the robot forward
    /// along its own heading as far as Table 3.3's straight action F does (2 rad/s on both
    /// wheels), in proportion to the distance moved (supervisor pose). Eq. 3.1 pays being
    /// centred and aligned, not moving: a weave that keeps turning toward the centre line
    /// is paid as well as driving along it. 0 is the thesis.
    pub progress_reward: f32,
    /// Validation checkpoints: this many times during training the table is scored by
    /// the `validate` callback of [`train_corridor`] and the best-scoring table is the
    /// one returned (0: the final table).
    pub checkpoints: u32,
}

impl Default for CorridorConfig {
    fn default() -> Self {
        CorridorConfig {
            steps: 20_000_000,
            alpha: 0.2,
            beta: 0.05,
            epsilon: 0.1,
            learner: Learner::R,
            reward: RewardSource::StateTable,
            mirror: true,
            centre_offset_m: 0.01,
            centre_heading: 5f32.to_radians(),
            hold_steps: 50,
            max_episode_steps: 3000,
            start_max_offset_m: 0.11,
            curve_points: 200,
            checkpoints: 0,
            collision_reward: Some(-1000.0),
            centre_band_m: 0.0,
            progress_reward: 0.0,
        }
    }
}

/// The most control steps one learning run takes: 10⁹ (about a day of CPU; `make
/// tables` uses 10⁷).
pub const MAX_STEPS: u64 = 1_000_000_000;

impl CorridorConfig {
    /// Checks every field's range before learning: α, β ∈ (0, 1], ε and γ ∈ [0, 1],
    /// 1 ..= [`MAX_STEPS`] steps, positive centre tolerances and start offset, a finite
    /// collision reward within ±10⁶, at most 10⁶ hold and episode steps and curve points,
    /// at most 1000 checkpoints. The error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        bounds::count("steps", self.steps, 1, MAX_STEPS)?;
        bounds::rate("alpha", self.alpha)?;
        bounds::rate("beta", self.beta)?;
        bounds::unit("epsilon", self.epsilon)?;
        if let Learner::Q { gamma } | Learner::Sarsa { gamma } = self.learner {
            bounds::unit("gamma", gamma)?;
        }
        bounds::above("centre_offset_m", self.centre_offset_m, 0.0, 1.0)?;
        bounds::above(
            "centre_heading",
            self.centre_heading,
            0.0,
            std::f32::consts::PI,
        )?;
        bounds::count("hold_steps", self.hold_steps.into(), 0, 1_000_000)?;
        bounds::count(
            "max_episode_steps",
            self.max_episode_steps.into(),
            1,
            1_000_000,
        )?;
        bounds::within("start_max_offset_m", self.start_max_offset_m, 0.0, 1.0)?;
        bounds::count("curve_points", self.curve_points as u64, 0, 1_000_000)?;
        if let Some(r) = self.collision_reward {
            bounds::finite("collision_reward", r, 1e6)?;
        }
        bounds::count("checkpoints", self.checkpoints.into(), 0, 1000)?;
        bounds::within("centre_band_m", self.centre_band_m, 0.0, 0.15)?;
        bounds::finite("progress_reward", self.progress_reward, 1e6)?;
        Ok(())
    }
}

/// One point of the learning curve: averages over the steps since the previous point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// Steps done.
    pub step: u64,
    /// R-learning's ρ at that step (0 for the discounted learners).
    pub rho: f32,
    /// Mean Eq. 3.1 reward per step (the true pose, whatever the reward source).
    pub mean_reward: f32,
    /// Mean |lateral offset| of the true pose, metres.
    pub mean_abs_offset_m: f32,
    /// Collisions in the window.
    pub collisions: u64,
}

/// What a corridor training run produced.
#[derive(Clone, Debug)]
pub struct CorridorRun {
    /// The median of ρ over the second half of the learning curve: a steadier estimate
    /// of the average reward than the final ρ, which swings with single collisions.
    pub rho_median: f32,
    /// The corridor table (states × 9 actions).
    pub table: Table,
    /// Final ρ (R-learning).
    pub rho: f32,
    /// The learning curve.
    pub curve: Vec<CurvePoint>,
    /// Teleports after reaching the centre.
    pub centre_resets: u64,
    /// Teleports after a collision.
    pub collision_resets: u64,
    /// Teleports after `max_episode_steps`.
    pub timeout_resets: u64,
    /// The step of the checkpoint returned and its validation score.
    pub best_checkpoint: Option<(u64, f32)>,
}

/// A uniformly random pose in the run that the body fits in.
pub(crate) fn random_pose(
    sim: &mut Sim,
    run: &StraightRun,
    max_offset: f32,
    rng: &mut Pcg32,
) -> Option<Pose> {
    for _ in 0..1000 {
        let along = rng.random_range(run.start_wall()..run.end_wall());
        let x = rng.random_range(-max_offset..=max_offset);
        let theta = rng.random_range(-PI..PI);
        let pose = run.frame.world(Local { x, along, theta });
        if sim.set_pose(pose).is_ok() {
            return Some(pose);
        }
    }
    None
}

/// Trains the corridor table in `maze`'s longest straight run. `progress` is called
/// with the steps done every 2¹⁶ steps; `validate` scores a table at the
/// [`CorridorConfig::checkpoints`] (higher is better).
pub fn train_corridor(
    maze: &Maze,
    rewards: &RewardTable,
    cfg: &CorridorConfig,
    seed: u64,
    progress: &mut dyn FnMut(u64),
    validate: &dyn Fn(&Table) -> f32,
) -> Result<CorridorRun, SkillsError> {
    let run = StraightRun::longest(maze)
        .ok_or_else(|| SkillsError::NoCorridor(maze.source().to_string()))?;
    let mut table = Table::new(STATES, ACTIONS);
    let mut out = train_corridor_into(
        &mut table, 0.0, &run, maze, rewards, cfg, seed, progress, validate,
    )?;
    if out.best_checkpoint.is_none() {
        out.table = table;
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn train_corridor_into(
    table: &mut Table,
    rho0: f32,
    run: &StraightRun,
    maze: &Maze,
    rewards: &RewardTable,
    cfg: &CorridorConfig,
    seed: u64,
    progress: &mut dyn FnMut(u64),
    validate: &dyn Fn(&Table) -> f32,
) -> Result<CorridorRun, SkillsError> {
    let check_every = if cfg.checkpoints > 0 {
        (cfg.steps / cfg.checkpoints as u64).max(1)
    } else {
        u64::MAX
    };
    let mut best: Option<(u64, f32, Table)> = None;
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut sim = Sim::new(maze, EpuckConfig::default(), seed ^ 0x9e37_79b9_7f4a_7c15)
        .expect("the built-in configuration passes its check");
    // How far action F (Table 3.3) carries the robot in one control step.
    let full_step_m = {
        let (l, r) = Action::F.wheel_speeds();
        sim.config().robot.body_velocity(l, r).0 * sim::Platform::control_dt(sim.config())
    };
    let mut r_learn = RLearning {
        alpha: cfg.alpha,
        beta: cfg.beta,
        rho: rho0,
    };
    let eps = Selection::EpsilonGreedy {
        epsilon: cfg.epsilon,
    };
    let window = (cfg.steps / cfg.curve_points.max(1) as u64).max(1);
    let mut curve = Vec::with_capacity(cfg.curve_points + 1);
    let (mut w_reward, mut w_offset, mut w_coll, mut w_n) = (0f64, 0f64, 0u64, 0u64);
    let (mut centre_resets, mut collision_resets, mut timeout_resets) = (0, 0, 0);

    random_pose(&mut sim, run, cfg.start_max_offset_m, &mut rng)
        .ok_or_else(|| SkillsError::NoCorridor(maze.source().to_string()))?;
    let mut x = discretize::state(sim.readings());
    let mut choice = select(table, x, eps, &mut rng);
    let (mut held, mut episode) = (0u32, 0u32);
    for step in 0..cfg.steps {
        let a = choice.action;
        let (l, r) = Action::from_index(a).wheel_speeds();
        let before = sim.pose();
        let out = sim.step(l, r);
        let pose = sim.pose();

        let mut y = discretize::state(sim.readings());
        let loc = run.reward_local(pose);
        let true_reward =
            crate::reward::banded_offset_heading_reward(loc.x, loc.theta, cfg.centre_band_m);
        let mut reward = match cfg.reward {
            RewardSource::StateTable => rewards.get(y),
            RewardSource::Pose => true_reward,
        };
        if cfg.progress_reward != 0.0 {
            let (s, c) = libm::sincosf(before.theta);
            let forward = (pose.x - before.x) * c + (pose.y - before.y) * s;
            reward += cfg.progress_reward * forward / full_step_m;
        }
        w_reward += true_reward as f64;
        w_offset += loc.x.abs() as f64;
        w_n += 1;
        episode += 1;
        let centred = loc.x.abs() < cfg.centre_offset_m && loc.theta.abs() < cfg.centre_heading;
        held = if centred { held + 1 } else { 0 };
        let reset = if out.collided {
            w_coll += 1;
            collision_resets += 1;
            true
        } else if held >= cfg.hold_steps {
            centre_resets += 1;
            true
        } else if episode >= cfg.max_episode_steps {
            timeout_resets += 1;
            true
        } else {
            false
        };
        // After a collision the supervisor teleports the robot; with a collision reward
        // the step is learned towards the teleported state at that cost, without one
        // towards the state at contact (and the teleport follows the update).
        let mut teleport_after = false;
        if out.collided {
            match cfg.collision_reward {
                Some(c) => {
                    random_pose(&mut sim, run, cfg.start_max_offset_m, &mut rng)
                        .ok_or_else(|| SkillsError::NoCorridor(maze.source().to_string()))?;
                    y = discretize::state(sim.readings());
                    reward = c;
                }
                None => teleport_after = true,
            }
        }
        let mut next = None;
        match cfg.learner {
            Learner::R => {
                r_learn.update(table, x, a, reward, y, choice.exploratory);
            }
            Learner::Q { gamma } => {
                QLearning {
                    alpha: cfg.alpha,
                    gamma,
                }
                .update(table, x, a, reward, Some(y));
            }
            Learner::Sarsa { gamma } => {
                let c = select(table, y, eps, &mut rng);
                Sarsa {
                    alpha: cfg.alpha,
                    gamma,
                }
                .update(table, x, a, reward, Some((y, c.action)));
                next = Some(c);
            }
        }
        if cfg.mirror {
            let v = table.get(x, a);
            table.set(mirror_state(x), mirror_action(a), v);
        }
        if reset && (!out.collided || teleport_after) {
            random_pose(&mut sim, run, cfg.start_max_offset_m, &mut rng)
                .ok_or_else(|| SkillsError::NoCorridor(maze.source().to_string()))?;
            y = discretize::state(sim.readings());
            next = None;
        }
        if reset {
            held = 0;
            episode = 0;
        }
        x = y;
        choice = match next {
            Some(c) => c,
            None => select(table, x, eps, &mut rng),
        };
        if (step + 1) % window == 0 {
            curve.push(CurvePoint {
                step: step + 1,
                rho: r_learn.rho,
                mean_reward: (w_reward / w_n.max(1) as f64) as f32,
                mean_abs_offset_m: (w_offset / w_n.max(1) as f64) as f32,
                collisions: w_coll,
            });
            (w_reward, w_offset, w_coll, w_n) = (0.0, 0.0, 0, 0);
        }
        if (step + 1) & 0xffff == 0 {
            progress(step + 1);
        }
        if (step + 1) % check_every == 0 {
            let score = validate(table);
            if best.as_ref().is_none_or(|b| score > b.1) {
                best = Some((step + 1, score, table.clone()));
            }
        }
    }
    progress(cfg.steps);
    let (best_checkpoint, best_table) = match best {
        Some((s, v, t)) => (Some((s, v)), t),
        None => (None, Table::new(0, 0)),
    };
    let mut late: Vec<f32> = curve
        .iter()
        .skip(curve.len() / 2)
        .map(|p| p.rho)
        .filter(|r| r.is_finite())
        .collect();
    late.sort_by(f32::total_cmp);
    let rho_median = late.get(late.len() / 2).copied().unwrap_or(r_learn.rho);
    Ok(CorridorRun {
        rho_median,
        table: best_table,
        best_checkpoint,
        rho: r_learn.rho,
        curve,
        centre_resets,
        collision_resets,
        timeout_resets,
    })
}
