//! Presets of the high level: chapter 4 as written ([`Preset::Thesis`]) or this
//! project's defaults ([`Preset::Ours`]). They differ in exactly four settings, each of
//! which also has its own switch:
//!
//! | setting | thesis (ch. 4) | ours | switch |
//! |---|---|---|---|
//! | initial Q | 0 (Alg. 6 line 5) | 100, the goal reward | [`TrainerConfig::q_init`] |
//! | reward of the decision that reaches the goal | +100 (Eq. 4.1) | 100 − 500·t/3600 | [`TrainerConfig::charge_final_leg`] |
//! | invert direction while learning one goal | none (§4.2.3: the robot drives on to the first door) | available | [`TrainerConfig::invert`] |
//! | which path Alg. 6 keeps | the shorter state list, loops included (Alg. 6 l. 11) | the faster, loops erased | [`PathConfig`] |
//!
//! Multi-goal training (§4.3) keeps the invert action in both presets: the thesis
//! trains the tour "one more time" with it (Fig. 4.7b, Alg. 8). Every other setting —
//! α, γ, ε, the caps, §4.4's replays — is the same in both.

use serde::Serialize;

use crate::paths::{PathConfig, PathCriterion};
use crate::train::TrainerConfig;

/// Which reading of chapter 4 a run uses (see the module docs); reports spell it as
/// [`Preset::name`] does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// This project's defaults ([`TrainerConfig::default`], [`PathConfig::default`]).
    #[default]
    Ours,
    /// Everything as chapter 4 writes it.
    Thesis,
}

/// What the high level is trained for: it decides whether the thesis has the invert
/// action (§4.2 has none, §4.3's Alg. 8 has it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// One goal from the maze's starts (§4.2, §4.4).
    SingleGoal,
    /// One goal from the other goals, memorising paths between them (§4.3, Alg. 6).
    MultiGoal,
}

impl Preset {
    /// The preset's name as the CLI and reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Ours => "ours",
            Preset::Thesis => "thesis",
        }
    }

    /// The preset named `name` (`"ours"`, `"thesis"`).
    pub fn from_name(name: &str) -> Option<Preset> {
        match name {
            "ours" => Some(Preset::Ours),
            "thesis" => Some(Preset::Thesis),
            _ => None,
        }
    }

    /// The hyper-parameters of this preset for `task`.
    pub fn config(self, task: Task) -> TrainerConfig {
        let ours = TrainerConfig::default();
        match self {
            Preset::Ours => ours,
            Preset::Thesis => TrainerConfig {
                q_init: 0.0,
                charge_final_leg: false,
                invert: task == Task::MultiGoal,
                ..ours
            },
        }
    }

    /// Alg. 6's path memory settings of this preset.
    pub fn path_config(self) -> PathConfig {
        match self {
            Preset::Ours => PathConfig::default(),
            Preset::Thesis => PathConfig {
                criterion: PathCriterion::Decisions,
                erase_loops: false,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_preset_changes_exactly_the_four_settings() {
        let ours = Preset::Ours.config(Task::SingleGoal);
        assert_eq!(ours, TrainerConfig::default());
        let t = Preset::Thesis.config(Task::SingleGoal);
        assert_eq!(t.q_init, 0.0);
        assert!(!t.charge_final_leg);
        assert!(!t.invert);
        // Eq. 4.1 literally: +100 at the goal whatever the time.
        assert_eq!(t.reward(360.0, true), 100.0);
        assert_eq!(t.reward(360.0, false), -50.0);
        let back = TrainerConfig {
            q_init: ours.q_init,
            charge_final_leg: ours.charge_final_leg,
            invert: ours.invert,
            ..t
        };
        assert_eq!(back, ours, "no other setting differs");
        assert!(Preset::Thesis.config(Task::MultiGoal).invert);
        assert_eq!(
            Preset::Thesis.path_config().criterion,
            PathCriterion::Decisions
        );
        assert!(!Preset::Thesis.path_config().erase_loops);
        assert_eq!(Preset::Ours.path_config(), PathConfig::default());
        for p in [Preset::Ours, Preset::Thesis] {
            assert_eq!(Preset::from_name(p.name()), Some(p));
            let spelled = serde_json::to_value(p).ok();
            assert_eq!(spelled.as_ref().and_then(|v| v.as_str()), Some(p.name()));
        }
        assert_eq!(Preset::from_name("Thesis"), None);
    }
}
