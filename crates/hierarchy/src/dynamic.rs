//! Dynamic behaviour (§4.4). A path is *blocked* when the robot comes back to the
//! junction it last left, through the side it left by ([`crate::World::returned_same_side`]),
//! from a corridor its experience graph says leads on
//! ([`crate::ExperienceGraph::knows_through`]): the robot uses what it recognised and
//! learned, never the true map (which only the oracle and the evaluation's
//! [`hits_block`] read). The Q update then happens at the state
//! that led there — the ordinary Q-learning backup of that decision, whose reward now
//! carries the time of the wasted round trip — and the state-action enters the
//! [`BlockedMemory`], which keeps a per-state exploration rate at that state so that the
//! robot re-checks the blocked path now and then. The memory is persisted as a small
//! JSON file (written atomically) and honoured by the next run; an entry leaves the
//! memory when the re-checked action is the greedy one again.
//!
//! [`run_dynamic`] is the §4.4 experiment: greedy route, block, adapt, reopen, rediscover.

use std::path::Path;

use maze::{Cell, GoalId};
use serde::Serialize;
use tabular::Table;

use crate::HierError;
use crate::lowlevel::LowLevel;
use crate::train::{GreedyRun, Trainer};
use crate::world::{StateId, World};

/// The blocked-door memory: state-actions found blocked and not yet seen open and
/// preferred again, each with the states the robot came through on the way to it
/// (`via`). Exploration is kept at the blocked state *and* on that way: once the robot
/// has adapted, its new route may never pass the blocked state again, and a re-check
/// confined to that one state would never happen.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BlockedMemory {
    entries: Vec<BlockedDoor>,
}

/// One memory entry.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockedDoor {
    /// The state whose action ran into the block.
    pub state: StateId,
    /// That action's index.
    pub action: usize,
    /// The decisions `(state, action)` taken before it in the episode that found the
    /// block, loops erased: the old route to it.
    pub via: Vec<(StateId, usize)>,
    /// Whether its corridor has been driven through open since.
    pub open_seen: bool,
}

/// One memory entry, by label, as written to the file.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct BlockedEntry {
    /// The state's label, e.g. `fr4`.
    pub state: String,
    /// The action's name, e.g. `left`.
    pub action: String,
    /// The decisions on the way to it, as `[state label, action name]`.
    #[serde(default)]
    pub via: Vec<[String; 2]>,
    /// Whether the corridor has been seen open again since.
    #[serde(default)]
    pub open_seen: bool,
}

#[derive(Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MemoryFile {
    format: String,
    version: u32,
    maze: String,
    blocked: Vec<BlockedEntry>,
}

const FORMAT: &str = "hrlnav-blocked-memory";

impl BlockedMemory {
    /// Adds `(s, a)` reached through the decisions `via` (an entry already there keeps
    /// its way). Loops are erased from the way.
    pub fn insert(&mut self, _world: &World, s: StateId, a: usize, via: &[(StateId, usize)]) {
        if !self.contains(s, a) {
            let mut v: Vec<(StateId, usize)> = Vec::new();
            for &(x, b) in via {
                if let Some(p) = v.iter().position(|&(y, _)| y == x) {
                    v.truncate(p);
                }
                v.push((x, b));
            }
            if let Some(p) = v.iter().position(|&(y, _)| y == s) {
                v.truncate(p);
            }
            self.entries.push(BlockedDoor {
                state: s,
                action: a,
                via: v,
                open_seen: false,
            });
        }
    }

    /// Whether exploration is kept at state `s` (a blocked state or one on its way).
    pub fn contains_state(&self, s: StateId) -> bool {
        self.entries
            .iter()
            .any(|e| e.state == s || e.via.iter().any(|&(x, _)| x == s))
    }

    /// Whether `(s, a)` is in memory.
    pub fn contains(&self, s: StateId, a: usize) -> bool {
        self.entries.iter().any(|e| (e.state, e.action) == (s, a))
    }

    /// `(s, a)` was driven through: its corridor is open again (the entries of that
    /// corridor are marked; [`BlockedMemory::prune`] forgets them once preferred again).
    pub fn reopened(&mut self, world: &World, q: &Table, s: StateId, a: usize) {
        if self.entries.is_empty() {
            return;
        }
        let corridor = world.same_corridor(s, a);
        for e in &mut self.entries {
            if corridor.contains(&(e.state, e.action)) {
                e.open_seen = true;
            }
        }
        self.prune(world, q);
    }

    /// Forgets the corridors seen open again whose old route (and the action into
    /// them) is the greedy choice again — all entries of such a corridor at once.
    pub fn prune(&mut self, world: &World, q: &Table) {
        let done: Vec<(StateId, usize)> = self
            .entries
            .iter()
            .filter(|e| {
                e.open_seen
                    && q.best_action(e.state.0) == e.action
                    && e.via.iter().all(|&(x, b)| q.best_action(x.0) == b)
            })
            .map(|e| (e.state, e.action))
            .collect();
        for (s, a) in done {
            let corridor = world.same_corridor(s, a);
            self.entries
                .retain(|e| !corridor.contains(&(e.state, e.action)));
        }
    }

    /// The entries.
    pub fn entries(&self) -> &[BlockedDoor] {
        &self.entries
    }

    /// The entries by label.
    pub fn labelled(&self, world: &World) -> Vec<BlockedEntry> {
        self.entries
            .iter()
            .map(|e| BlockedEntry {
                state: world.label(e.state).to_string(),
                action: world.actions(e.state)[e.action].name().to_string(),
                via: e
                    .via
                    .iter()
                    .map(|&(x, b)| {
                        [
                            world.label(x).to_string(),
                            world.actions(x)[b].name().to_string(),
                        ]
                    })
                    .collect(),
                open_seen: e.open_seen,
            })
            .collect()
    }

    /// The memory file's text.
    pub fn to_json(&self, world: &World) -> String {
        let file = MemoryFile {
            format: FORMAT.into(),
            version: 1,
            maze: world.maze().name.clone(),
            blocked: self.labelled(world),
        };
        serde_json::to_string_pretty(&file).unwrap_or_default()
    }

    /// Reads a memory file's text (`source` names it in errors).
    pub fn from_json(world: &World, source: &str, text: &str) -> Result<BlockedMemory, HierError> {
        let bad = |why: String| HierError::Memory {
            path: source.to_string(),
            why,
        };
        let file: MemoryFile = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        if file.format != FORMAT || file.version != 1 {
            return Err(bad(format!("not a {FORMAT} version 1 file")));
        }
        if file.maze != world.maze().name {
            return Err(bad(format!(
                "the memory is of maze {:?}, not {:?}",
                file.maze,
                world.maze().name
            )));
        }
        let mut memory = BlockedMemory::default();
        let find = |label: &str| {
            world
                .states()
                .iter()
                .position(|x| x.label == label)
                .map(StateId)
                .ok_or_else(|| bad(format!("no state {label:?} in this maze")))
        };
        let act = |s: StateId, name: &str| {
            world
                .actions(s)
                .iter()
                .position(|x| x.name() == name)
                .ok_or_else(|| bad(format!("state {} has no action {name:?}", world.label(s))))
        };
        for e in &file.blocked {
            let s = find(&e.state)?;
            let a = world
                .actions(s)
                .iter()
                .position(|x| x.name() == e.action)
                .ok_or_else(|| bad(format!("state {} has no action {:?}", e.state, e.action)))?;
            let via = e
                .via
                .iter()
                .map(|[v, b]| find(v).and_then(|x| Ok((x, act(x, b)?))))
                .collect::<Result<Vec<_>, _>>()?;
            memory.insert(world, s, a, &via);
            if let Some(last) = memory.entries.last_mut() {
                last.open_seen = e.open_seen;
            }
        }
        Ok(memory)
    }

    /// Loads a memory file (a regular file of at most [`MAX_MEMORY_BYTES`]); a missing
    /// file is an empty memory.
    pub fn load(world: &World, path: &Path) -> Result<BlockedMemory, HierError> {
        if std::fs::symlink_metadata(path).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound)
        {
            return Ok(BlockedMemory::default());
        }
        let text = files::read_string(path, MAX_MEMORY_BYTES, "a blocked-door memory file")?;
        BlockedMemory::from_json(world, &path.display().to_string(), &text)
    }

    /// Writes the memory file atomically ([`files::write`]).
    pub fn save(&self, world: &World, path: &Path) -> Result<(), HierError> {
        files::write(path, self.to_json(world).as_bytes())?;
        Ok(())
    }
}

/// The largest blocked-door memory file read: 4 MiB (an entry is about 100 bytes, and a
/// maze has at most a few thousand doors).
pub const MAX_MEMORY_BYTES: u64 = 4 * files::MIB;

/// Settings of [`run_dynamic`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicConfig {
    /// Most episodes with the block in place.
    pub max_blocked_episodes: usize,
    /// Most episodes after the block is removed.
    pub max_reopen_episodes: usize,
}

impl DynamicConfig {
    /// Checks every field's range before the experiment: 1 ..= [`crate::MAX_EPISODES`]
    /// episodes for each phase (each episode is a full training episode). The error
    /// names the field, its range and the value. [`run_dynamic`] calls it.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        let max = crate::MAX_EPISODES as u64;
        bounds::count(
            "dynamic.max_blocked_episodes",
            self.max_blocked_episodes as u64,
            1,
            max,
        )?;
        bounds::count(
            "dynamic.max_reopen_episodes",
            self.max_reopen_episodes as u64,
            1,
            max,
        )?;
        Ok(())
    }
}

impl Default for DynamicConfig {
    fn default() -> DynamicConfig {
        DynamicConfig {
            max_blocked_episodes: 50,
            max_reopen_episodes: 500,
        }
    }
}

/// The first run with the block in place.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BlockedPhase {
    /// Whether the block was detected.
    pub detected: bool,
    /// Whether that first run still reached the goal.
    pub reached: bool,
    /// The states it passed.
    pub path: Vec<String>,
    /// Its simulated seconds.
    pub time_s: f32,
    /// Decisions from the first detection to the goal.
    pub decisions_to_adapt: usize,
    /// Episodes until the greedy policy reaches the goal without running into the block.
    pub episodes_to_adapt: Option<usize>,
    /// The greedy run once adapted (with the block).
    pub greedy: GreedyRun,
    /// The memory after the blocked phase.
    pub memory: Vec<BlockedEntry>,
}

/// After the block is removed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReopenedPhase {
    /// Whether the greedy route is as fast as before the block again.
    pub rediscovered: bool,
    /// After how many episodes.
    pub episodes: Option<usize>,
    /// The last greedy run.
    pub greedy: GreedyRun,
    /// The memory at the end.
    pub memory: Vec<BlockedEntry>,
}

/// The §4.4 experiment's outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DynamicReport {
    /// The greedy route before the block.
    pub before: GreedyRun,
    /// Whether the block lies on that route.
    pub block_on_route: bool,
    /// With the block.
    pub blocked: BlockedPhase,
    /// After removing it.
    pub reopened: ReopenedPhase,
}

/// Whether a route ran into a block somewhere (came back to a junction it had just left
/// where the true corridor goes on): the evaluation's test, with the map.
pub fn hits_block(world: &World, states: &[StateId]) -> bool {
    states
        .windows(2)
        .any(|w| (0..2).any(|a| world.is_blocked_return(w[0], a, w[1])))
}

/// Whether any corridor driven on the route `states` passes through one of `block`.
pub fn route_crosses(world: &World, states: &[StateId], block: &[Cell]) -> bool {
    states.windows(2).any(|w| {
        (0..2).any(|a| {
            world
                .truth(w[0], a)
                .is_some_and(|t| t.next == w[1] && t.cells.iter().any(|c| block.contains(c)))
        })
    })
}

/// A cell to block on the route `states` from `start` to goal `goal`, as §4.4's experiment
/// needs one on a maze nobody chose a block for: a straight corridor cell of the route
/// that is no goal or start and touches no junction (a block right beside a junction
/// leaves a one-cell dead end, the low level's weakest turnaround), such that the goal
/// stays reachable from the start around it. The corridor out of a start pose is left
/// out: a start is no landmark, so a robot turned round there meets no place it left and
/// cannot tell a block (§4.4 detects one at the junction it last went through). Of the
/// route's other corridors the longest with such cells is taken, and its middle
/// candidate; `None` when the route has none.
pub fn block_for_route(world: &World, states: &[StateId], goal: GoalId) -> Option<Cell> {
    let m = world.maze();
    let from = world.state(*states.first()?).cell;
    let to = m.goal(goal)?.cell;
    let named =
        |c: Cell| m.goals.iter().any(|g| g.cell == c) || m.starts.iter().any(|s| s.cell == c);
    let beside_junction = |c: Cell| {
        maze::Heading::ALL
            .into_iter()
            .any(|h| m.class(c.step(h)) == maze::CellClass::Junction)
    };
    let mut best: Option<Vec<Cell>> = None;
    for w in states.windows(2) {
        if matches!(world.state(w[0]).kind, crate::StateKind::Start(_)) {
            continue;
        }
        let Some(t) = (0..2)
            .filter_map(|a| world.truth(w[0], a))
            .find(|t| t.next == w[1])
        else {
            continue;
        };
        let candidates: Vec<Cell> = t
            .cells
            .iter()
            .copied()
            .filter(|&c| {
                m.class(c) == maze::CellClass::Corridor
                    && !named(c)
                    && !beside_junction(c)
                    && reachable_around(m, from, to, c)
            })
            .collect();
        if candidates.len() > best.as_ref().map_or(0, Vec::len) {
            best = Some(candidates);
        }
    }
    let best = best?;
    best.get(best.len() / 2).copied()
}

/// Whether `to` is reachable from `from` over the open cells of `m` with `block` closed.
fn reachable_around(m: &maze::Maze, from: Cell, to: Cell, block: Cell) -> bool {
    let mut seen = std::collections::BTreeSet::from([from]);
    let mut todo = vec![from];
    while let Some(c) = todo.pop() {
        if c == to {
            return true;
        }
        for h in maze::Heading::ALL {
            let n = c.step(h);
            if n != block && m.is_open(n) && seen.insert(n) {
                todo.push(n);
            }
        }
    }
    false
}

/// §4.4: greedy route from `start`, then `block` placed and episodes from `start`
/// (greedy, learning on, per-state exploration at blocked states only) until the
/// greedy policy reaches the goal again, then the block removed and episodes until
/// the greedy route is as fast as before (within 0.5 %). `trainer` is left with
/// detection on and its ε restored; `ll` with no blocks.
pub fn run_dynamic(
    trainer: &mut Trainer,
    ll: &mut dyn LowLevel,
    start: StateId,
    block: &[Cell],
    cfg: &DynamicConfig,
) -> Result<DynamicReport, HierError> {
    cfg.check()?;
    let before = trainer.greedy(ll, start);
    let block_on_route = route_crosses(trainer.world(), &before.states, block);
    let epsilon = trainer.config().epsilon;
    trainer.config_mut().epsilon = 0.0;
    trainer.detect_blocks = true;
    ll.set_blocked(block);

    // The first run with the block: follow it decision by decision.
    trainer.begin_at(ll, start)?;
    let mut path = vec![trainer.world().label(start).to_string()];
    let mut first_detection: Option<usize> = None;
    let mut decisions = 0;
    let stats = loop {
        let (info, done) = trainer.step(ll)?;
        decisions += 1;
        if let Some(n) = info.next {
            path.push(trainer.world().label(n).to_string());
        }
        if info.blocked && first_detection.is_none() {
            first_detection = Some(decisions);
        }
        if let Some(stats) = done {
            break stats;
        }
    };
    let decisions_to_adapt = first_detection.map_or(0, |d| decisions - d);
    let adapted = |t: &Trainer, g: &GreedyRun| g.reached && !hits_block(t.world(), &g.states);
    let mut greedy = trainer.greedy(ll, start);
    let mut episodes_to_adapt = adapted(trainer, &greedy).then_some(1);
    let mut k = 1;
    while episodes_to_adapt.is_none() && k < cfg.max_blocked_episodes {
        trainer.begin_at(ll, start)?;
        trainer.finish_episode(ll)?;
        k += 1;
        greedy = trainer.greedy(ll, start);
        if adapted(trainer, &greedy) {
            episodes_to_adapt = Some(k);
        }
    }
    let blocked = BlockedPhase {
        detected: first_detection.is_some(),
        reached: stats.reached,
        path,
        time_s: stats.time_s,
        decisions_to_adapt,
        episodes_to_adapt,
        greedy,
        memory: trainer.blocked.labelled(trainer.world()),
    };

    ll.set_blocked(&[]);
    let target = before.time_s * 1.005;
    let mut greedy = trainer.greedy(ll, start);
    let mut episodes = (greedy.reached && greedy.time_s <= target).then_some(0);
    let mut k = 0;
    while episodes.is_none() && k < cfg.max_reopen_episodes {
        trainer.begin_at(ll, start)?;
        trainer.finish_episode(ll)?;
        k += 1;
        greedy = trainer.greedy(ll, start);
        if greedy.reached && greedy.time_s <= target {
            episodes = Some(k);
        }
    }
    let reopened = ReopenedPhase {
        rediscovered: episodes.is_some(),
        episodes,
        greedy,
        memory: trainer.blocked.labelled(trainer.world()),
    };
    trainer.config_mut().epsilon = epsilon;
    Ok(DynamicReport {
        before,
        block_on_route,
        blocked,
        reopened,
    })
}
