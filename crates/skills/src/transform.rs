//! Table transformation (Alg. 5, §3.4.2–3.4.3): "a corner is the start of a new
//! corridor". For every pose of a corner or door sweep, the equivalent corridor pose is
//! found — in the entrance section the pose itself in the arrival corridor, folded by
//! symmetry (§3.4.1, the lateral sign flips with θ); inside the junction the pose in
//! the frame of the exit corridor (θ + π/2 for a right turn), next to a dead-end wall
//! where the junction has a wall behind it in that frame — the corridor table's best
//! action and value there are read, and the value is added to the new table in the
//! state the robot really sees and that action. Left tables come from right ones by
//! mirror symmetry (swap ±45°/±90° sensors and L/R actions).

use maze::{Cell, Exit, Heading, Maze};
use sim::{EpuckConfig, Pose, Sim};
use tabular::Table;

use crate::action::{ACTIONS, mirror_action};
use crate::discretize::{STATES, mirror_state};
use crate::frame::{Frame, Local, fold};
use crate::reward::{state_at, steps};

/// The mirror image of a table: `T'[mirror(s)][mirror(a)] = T[s][a]` (§3.5).
pub fn mirror_table(t: &Table) -> Table {
    let mut m = Table::filled(t.states(), t.actions(), t.fill());
    for s in t.touched_states() {
        let ms = mirror_state(s);
        for a in 0..t.actions() {
            m.set(ms, mirror_action(a), t.get(s, a));
        }
    }
    for (k, v) in t.meta() {
        m.set_meta(k.clone(), v.clone());
    }
    m
}

/// Sweep resolution of Alg. 5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformConfig {
    /// Lateral step, metres.
    pub lateral_step_m: f32,
    /// Along step, metres.
    pub along_step_m: f32,
    /// Heading step, degrees.
    pub heading_step_deg: f32,
}

impl Default for TransformConfig {
    fn default() -> Self {
        TransformConfig {
            lateral_step_m: 0.01,
            along_step_m: 0.01,
            heading_step_deg: 2.0,
        }
    }
}

/// A junction situation to sweep: a small maze, the arrival cell and heading, the
/// junction (or corner) cell and the exit to take.
struct Situation {
    rows: &'static [&'static str],
    approach: Cell,
    junction: Cell,
    arrival: Heading,
    exit: Exit,
}

/// Right corner: arrive heading east at (4,1), leave south.
const CORNER_ROWS: &[&str] = &[
    "#######", "#....##", "####.##", "####.##", "####.##", "#######",
];
/// A T-junction at (4,1) with arms west, east and south.
const TEE_ROWS: &[&str] = &[
    "#########",
    "#.......#",
    "####.####",
    "####.####",
    "####.####",
    "#########",
];
/// A straight corridor between two dead-ends, for the equivalent corridor poses.
const STRAIGHT_ROWS: &[&str] = &["#############", "#...........#", "#############"];

/// The situations of the right table: right corner, right at a Front-Right door, right
/// at a Left-Right door.
fn right_situations() -> Vec<Situation> {
    vec![
        Situation {
            rows: CORNER_ROWS,
            approach: Cell::new(3, 1),
            junction: Cell::new(4, 1),
            arrival: Heading::E,
            exit: Exit::Right,
        },
        Situation {
            rows: TEE_ROWS,
            approach: Cell::new(3, 1),
            junction: Cell::new(4, 1),
            arrival: Heading::E,
            exit: Exit::Right,
        },
        Situation {
            rows: TEE_ROWS,
            approach: Cell::new(4, 2),
            junction: Cell::new(4, 1),
            arrival: Heading::N,
            exit: Exit::Right,
        },
    ]
}

/// The situation of forward at a Front-Right door (Front-Left is its mirror image).
fn forward_situations() -> Vec<Situation> {
    vec![Situation {
        rows: TEE_ROWS,
        approach: Cell::new(3, 1),
        junction: Cell::new(4, 1),
        arrival: Heading::E,
        exit: Exit::Forward,
    }]
}

/// Per (state, action): the sum and count of the corridor values written there.
struct Votes {
    sum: Vec<f64>,
    count: Vec<u32>,
}

impl Votes {
    fn new() -> Votes {
        Votes {
            sum: vec![0.0; STATES * ACTIONS],
            count: vec![0; STATES * ACTIONS],
        }
    }

    fn add(&mut self, s: usize, a: usize, v: f32) {
        self.sum[s * ACTIONS + a] += v as f64;
        self.count[s * ACTIONS + a] += 1;
    }

    fn voted(&self, s: usize) -> bool {
        self.count[s * ACTIONS..(s + 1) * ACTIONS]
            .iter()
            .any(|&c| c > 0)
    }

    /// Writes the voted rows into `t`: the action with the best mean corridor value
    /// becomes greedy, one above the row's previous maximum, the other voted actions
    /// below it by their mean's gap; unvoted actions keep their values. `only_if`
    /// filters the rows written.
    fn write(&self, t: &mut Table, only_if: &dyn Fn(usize) -> bool) -> usize {
        let mut written = 0;
        for s in 0..STATES {
            if !self.voted(s) || !only_if(s) {
                continue;
            }
            let means: Vec<Option<f32>> = (0..ACTIONS)
                .map(|a| {
                    let c = self.count[s * ACTIONS + a];
                    (c > 0).then(|| (self.sum[s * ACTIONS + a] / c as f64) as f32)
                })
                .collect();
            let best = means
                .iter()
                .flatten()
                .copied()
                .fold(f32::NEG_INFINITY, f32::max);
            let base = t.max(s).max(best) + 1.0;
            let lowest_other = t.row(s).iter().copied().fold(f32::INFINITY, f32::min);
            for (a, m) in means.iter().enumerate() {
                if let Some(m) = m {
                    t.set(s, a, base - (best - m));
                } else if t.get(s, a) >= base - 1.0 {
                    // Keep unvoted actions strictly below the best voted one.
                    t.set(s, a, lowest_other.min(base - 2.0));
                }
            }
            written += 1;
        }
        written
    }
}

/// Alg. 5 over one situation: adds a vote per swept pose.
fn sweep(sit: &Situation, corridor: &Table, cfg: &TransformConfig, votes: &mut Votes) -> usize {
    let Ok(maze) = Maze::from_rows("alg5-sweep", sit.rows) else {
        return 0;
    };
    let Ok(straight) = Maze::from_rows("alg5-corridor", STRAIGHT_ROWS) else {
        return 0;
    };
    let mut real = Sim::new(&maze, EpuckConfig::noiseless(), 0)
        .expect("the built-in configuration passes its check");
    let mut equiv = Sim::new(&straight, EpuckConfig::noiseless(), 0)
        .expect("the built-in configuration passes its check");
    let s = maze.cell_size;
    let out = sit.exit.heading(sit.arrival);
    let arrival_frame = Frame::through(&maze, sit.junction, sit.arrival);
    let exit_frame = Frame::through(&maze, sit.junction, out);
    // Does the junction have a wall behind it in the exit frame?
    let wall_behind = !maze.is_open(sit.junction.step(out.opposite()));
    // Equivalent corridor frames in the straight maze: mid-corridor, and a dead-end
    // frame whose origin is on the west dead-end wall, pointing east.
    let (mx, my) = straight.cell_center(Cell::new(6, 1));
    let mid = Frame {
        origin: (mx, my),
        axis: 0.0,
    };
    let dead_end = Frame {
        origin: (s, my),
        axis: 0.0,
    };
    let lat = steps(-0.5 * s + 0.036, 0.5 * s - 0.036, cfg.lateral_step_m);
    let along = steps(-1.5 * s, 0.5 * s, cfg.along_step_m);
    let heads = steps(-180.0, 180.0 - cfg.heading_step_deg, cfg.heading_step_deg);
    let mut n = 0;
    for &u in &along {
        for &x in &lat {
            for &deg in &heads {
                // The pose in the arrival frame (origin at the junction centre).
                let pose: Pose = arrival_frame.world(Local {
                    x,
                    along: u,
                    theta: deg.to_radians(),
                });
                let Some(cell) = maze.cell_at(pose.x, pose.y) else {
                    continue;
                };
                if cell != sit.approach && cell != sit.junction {
                    continue;
                }
                let Some(real_state) = state_at(&mut real, pose) else {
                    continue;
                };
                let eq_pose = if cell == sit.junction {
                    // Inside: the pose in the exit frame (Alg. 5 lines 4–5).
                    let l = exit_frame.local(pose);
                    if wall_behind {
                        // Distance from the wall behind: the junction's far side.
                        dead_end.world(Local {
                            x: l.x,
                            along: l.along + 0.5 * s,
                            theta: l.theta,
                        })
                    } else {
                        mid.world(Local {
                            x: l.x,
                            along: 0.0,
                            theta: l.theta,
                        })
                    }
                } else {
                    // Entrance: fold by symmetry (Alg. 5 line 7), lateral sign with it.
                    let l = arrival_frame.local(pose);
                    let (fx, ft) = fold(l.x, l.theta);
                    mid.world(Local {
                        x: fx,
                        along: 0.0,
                        theta: ft,
                    })
                };
                let Some(cs) = state_at(&mut equiv, eq_pose) else {
                    continue;
                };
                let a = corridor.best_action(cs);
                votes.add(real_state, a, corridor.get(cs, a));
                n += 1;
            }
        }
    }
    n
}

/// What Alg. 5 produced.
#[derive(Clone, Debug)]
pub struct Transformed {
    /// The right table: corridor rows, overwritten in the states the right corner and
    /// the right action at Front-Right and Left-Right doors produce.
    pub right: Table,
    /// The forward table: the corridor table, plus the states of forward at
    /// Front-Right and Front-Left doors that no corridor pose produces.
    pub forward: Table,
    /// Rows written into `right`.
    pub right_rows: usize,
    /// Rows written into `forward`.
    pub forward_rows: usize,
    /// Poses swept.
    pub poses: usize,
}

/// Alg. 5 for the right table and the door rows of the forward table. `corridor_state`
/// tells which states corridor poses produce (the reward table's corridor sweep); the
/// forward table keeps the corridor's own rows there.
pub fn transform(
    corridor: &Table,
    corridor_state: &dyn Fn(usize) -> bool,
    cfg: &TransformConfig,
) -> Transformed {
    let mut poses = 0;
    let mut rv = Votes::new();
    for sit in right_situations() {
        poses += sweep(&sit, corridor, cfg, &mut rv);
    }
    let mut right = corridor.clone();
    let right_rows = rv.write(&mut right, &|_| true);
    let mut fv = Votes::new();
    for sit in forward_situations() {
        poses += sweep(&sit, corridor, cfg, &mut fv);
    }
    // Front-Left forward = mirror image of Front-Right forward.
    let mut mirrored = Votes::new();
    for s in 0..STATES {
        for a in 0..ACTIONS {
            let c = fv.count[s * ACTIONS + a];
            if c > 0 {
                let (ms, ma) = (mirror_state(s), mirror_action(a));
                mirrored.sum[ms * ACTIONS + ma] += fv.sum[s * ACTIONS + a];
                mirrored.count[ms * ACTIONS + ma] += c;
            }
        }
    }
    for i in 0..STATES * ACTIONS {
        fv.sum[i] += mirrored.sum[i];
        fv.count[i] += mirrored.count[i];
    }
    let mut forward = corridor.clone();
    let forward_rows = fv.write(&mut forward, &|s| !corridor_state(s));
    Transformed {
        right,
        forward,
        right_rows,
        forward_rows,
        poses,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::Action;
    use crate::discretize::state_of_levels;

    #[test]
    fn mirror_table_swaps_states_and_actions() {
        let mut t = Table::new(STATES, ACTIONS);
        let s = state_of_levels(&[6, 5, 4, 6, 6, 6]);
        t.set(s, Action::HR.index(), 7.0);
        let m = mirror_table(&t);
        let ms = state_of_levels(&[6, 6, 6, 6, 4, 5]);
        assert_eq!(m.get(ms, Action::HL.index()), 7.0);
        assert_eq!(m.best_action(ms), Action::HL.index());
        assert_eq!(mirror_table(&m).get(s, Action::HR.index()), 7.0);
    }
}
