//! The rules of a session that every front end follows — `hrlnav train` / `tour` /
//! `dynamic` / `unseen` and the page — so that one seed gives one run whichever of them
//! drives it: which low level is built and with which seed, the oracle's seed, the goal a
//! tour trains towards and the starts it trains from, the planners' names, and the checks
//! of a goal name and of a route. A front end parses its own input (flags, JS arguments)
//! and calls these; it decides nothing of its own.

use maze::{GoalId, Maze};
use sim::EpuckConfig;
use skills::{DriverConfig, Skills};

use crate::HierError;
use crate::lowlevel::LowLevel;
use crate::oracle::Oracle;
use crate::preset::Preset;
use crate::sim_ll::SimLowLevel;
use crate::topo::{CorridorTimeConfig, CorridorTimeModel};
use crate::tour::Planner;
use crate::world::{StateId, World};

/// Which low level drives the high-level actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LowLevelKind {
    /// The corridor-time model ([`CorridorTimeModel`]): fast, no physics.
    Topo,
    /// The simulated E-puck driven by the learned skills ([`SimLowLevel`]).
    Sim,
}

impl LowLevelKind {
    /// Every kind, in the order front ends list them.
    pub const ALL: [LowLevelKind; 2] = [LowLevelKind::Topo, LowLevelKind::Sim];

    /// The name reports and front ends use (`"topo"`, `"sim"`; [`LowLevel::name`]).
    pub fn name(self) -> &'static str {
        match self {
            LowLevelKind::Topo => "topo",
            LowLevelKind::Sim => "sim",
        }
    }

    /// The kind named `name` (see [`LowLevelKind::name`]).
    pub fn from_name(name: &str) -> Result<LowLevelKind, HierError> {
        LowLevelKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| HierError::UnknownName {
                what: "low level",
                name: name.to_string(),
                known: names(LowLevelKind::ALL.map(LowLevelKind::name)),
            })
    }
}

impl Planner {
    /// Every planner, the thesis's first.
    pub const ALL: [Planner; 2] = [Planner::Memorised, Planner::Graph];

    /// The name reports and front ends use (`"memorised"`, `"graph"`).
    pub fn name(self) -> &'static str {
        match self {
            Planner::Memorised => "memorised",
            Planner::Graph => "graph",
        }
    }

    /// The planner named `name` (see [`Planner::name`]).
    pub fn from_name(name: &str) -> Result<Planner, HierError> {
        Planner::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| HierError::UnknownName {
                what: "planner",
                name: name.to_string(),
                known: names(Planner::ALL.map(Planner::name)),
            })
    }
}

/// The preset named `name` (`"ours"`, `"thesis"`; see [`Preset::name`]).
pub fn preset(name: &str) -> Result<Preset, HierError> {
    let all = [Preset::Ours, Preset::Thesis];
    Preset::from_name(name).ok_or_else(|| HierError::UnknownName {
        what: "preset",
        name: name.to_string(),
        known: names(all.map(Preset::name)),
    })
}

fn names<const N: usize>(list: [&str; N]) -> String {
    list.join(", ")
}

/// The low level of `kind` over `maze` (its `blocked` cells are physical obstacles);
/// `seed` seeds the simulator's sensor noise and wheel slip. The simulated robot needs
/// the low-level tables.
pub fn low_level(
    kind: LowLevelKind,
    maze: &Maze,
    skills: Option<&Skills>,
    seed: u64,
) -> Result<Box<dyn LowLevel>, HierError> {
    match kind {
        LowLevelKind::Topo => Ok(Box::new(CorridorTimeModel::new(
            maze,
            CorridorTimeConfig::default(),
        ))),
        LowLevelKind::Sim => {
            let skills = skills.ok_or(HierError::NoTables)?;
            Ok(Box::new(SimLowLevel::new(
                maze,
                skills.clone(),
                EpuckConfig::default(),
                DriverConfig::default(),
                seed,
            )?))
        }
    }
}

/// Mixed into a session's seed for the oracle's own low level, so that its measuring
/// drives draw other noise than the training's (the value is arbitrary: "orac").
const ORACLE_SEED_XOR: u64 = 0x6f72_6163;

/// The seed of the oracle's low level in a session seeded `seed`.
pub fn oracle_seed(seed: u64) -> u64 {
    seed ^ ORACLE_SEED_XOR
}

/// The seed of a tour's low level in a session seeded `seed` (the training's low level
/// has `seed` itself, so the tour drives with fresh noise).
pub fn tour_seed(seed: u64) -> u64 {
    seed.wrapping_add(1)
}

/// The oracle of `world` measured with a fresh low level of `kind` over `maze` (seeded
/// [`oracle_seed`]); without the invert action (`invert == false`) its invert edges are
/// dropped, so that it judges the robot by the actions it has.
pub fn oracle(
    kind: LowLevelKind,
    maze: &Maze,
    world: &World,
    skills: Option<&Skills>,
    seed: u64,
    invert: bool,
) -> Result<Oracle, HierError> {
    let mut ll = low_level(kind, maze, skills, oracle_seed(seed))?;
    let mut o = Oracle::judge(world, ll.as_mut());
    if !invert {
        o.drop_inverts(world);
    }
    Ok(o)
}

/// The goal a training towards one goal learns: the one named, or the maze's only goal.
pub fn training_goal(maze: &Maze, name: Option<&str>) -> Result<GoalId, HierError> {
    match name {
        Some(n) => crate::goal_index(maze, n),
        None if maze.goals.len() == 1 => Ok(GoalId(0)),
        None => Err(HierError::PickGoal {
            maze: maze.name.clone(),
            goals: maze.goals.len(),
            known: goal_names(maze),
        }),
    }
}

/// The goal a tour's training learns (Alg. 6): the one named, else `gym` if the maze has
/// one (the thesis's maze 2), else the maze's last goal.
pub fn tour_training_goal(maze: &Maze, name: Option<&str>) -> Result<GoalId, HierError> {
    match name {
        Some(n) => crate::goal_index(maze, n),
        None => Ok(maze
            .goal_index("gym")
            .unwrap_or(GoalId(maze.goals.len().saturating_sub(1)))),
    }
}

/// The starts of a tour's training (Alg. 6): both facings of every other goal, so that
/// the memorised paths join the goals.
pub fn tour_starts(world: &World, train_goal: GoalId) -> Vec<StateId> {
    world
        .maze()
        .goal_ids()
        .filter(|&g| g != train_goal)
        .filter_map(|g| world.goal_states(g))
        .flatten()
        .collect()
}

/// The goals of a route of goal names: at least two goals, and never the same
/// goal twice in a row (that leg would have nothing to drive; refused rather than
/// reported as a failed leg).
pub fn route<'a>(
    maze: &Maze,
    names: impl IntoIterator<Item = &'a str>,
) -> Result<Vec<GoalId>, HierError> {
    let route: Vec<GoalId> = names
        .into_iter()
        .map(|n| crate::goal_index(maze, n.trim()))
        .collect::<Result<_, _>>()?;
    if route.len() < 2 {
        return Err(HierError::ShortRoute);
    }
    if let Some(w) = route.windows(2).find(|w| w[0] == w[1]) {
        let goal = maze.goal(w[0]).map_or("?", |g| g.name.as_str());
        return Err(HierError::RepeatedGoal {
            goal: goal.to_string(),
        });
    }
    Ok(route)
}

fn goal_names(maze: &Maze) -> String {
    maze.goals
        .iter()
        .map(|g| g.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn city() -> Maze {
        let p = concat!(env!("CARGO_MANIFEST_DIR"), "/../../mazes/city.json");
        Maze::load(std::path::Path::new(p)).expect("city loads")
    }

    #[test]
    fn names_round_trip_and_unknown_names_list_the_known() {
        for k in LowLevelKind::ALL {
            assert_eq!(LowLevelKind::from_name(k.name()).ok(), Some(k));
        }
        for p in Planner::ALL {
            assert_eq!(Planner::from_name(p.name()).ok(), Some(p));
        }
        let e = Planner::from_name("astar").err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("unknown planner \"astar\" (memorised, graph)")
        );
        for p in [Preset::Ours, Preset::Thesis] {
            assert_eq!(preset(p.name()).ok(), Some(p));
        }
        let e = preset("Thesis").err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("unknown preset \"Thesis\" (ours, thesis)")
        );
        let e = LowLevelKind::from_name("").err().map(|e| e.to_string());
        assert_eq!(e.as_deref(), Some("unknown low level \"\" (topo, sim)"));
    }

    #[test]
    fn seeds_of_a_session_differ_from_each_other() {
        for seed in [0, 1, 7, u64::MAX] {
            let all = [seed, oracle_seed(seed), tour_seed(seed)];
            assert!(all[0] != all[1] && all[1] != all[2] && all[0] != all[2]);
        }
    }

    #[test]
    fn goals_and_routes_are_checked() {
        let m = city();
        assert!(m.goals.len() > 1);
        let e = training_goal(&m, None).err().map(|e| e.to_string());
        assert!(e.is_some_and(|e| e.contains("pick one") && e.contains("gym")));
        let gym = m.goal_index("gym").expect("the city has a gym");
        assert_eq!(tour_training_goal(&m, None).ok(), Some(gym));
        assert_eq!(training_goal(&m, Some("gym")).ok(), Some(gym));
        assert!(training_goal(&m, Some("moon")).is_err());
        let world = World::new(&m);
        let starts = tour_starts(&world, gym);
        assert_eq!(starts.len(), 2 * (m.goals.len() - 1));
        assert!(starts.iter().all(|&s| world.goal_of(s) != Some(gym)));
        assert!(matches!(route(&m, ["gym"]), Err(HierError::ShortRoute)));
        assert!(route(&m, ["gym", "moon"]).is_err());
        assert_eq!(route(&m, [" gym", "home "]).ok().map(|r| r.len()), Some(2));
        let e = route(&m, ["home", "gym", "gym"])
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("a route cannot go from gym to gym: name another goal in between")
        );
        assert_eq!(
            route(&m, ["gym", "home", "gym"]).ok().map(|r| r.len()),
            Some(3)
        );
    }

    #[test]
    fn the_simulated_robot_needs_tables() {
        let m = city();
        assert!(matches!(
            low_level(LowLevelKind::Sim, &m, None, 1),
            Err(HierError::NoTables)
        ));
        let ll = low_level(LowLevelKind::Topo, &m, None, 1).ok();
        assert_eq!(ll.map(|l| l.name()), Some(LowLevelKind::Topo.name()));
    }
}
