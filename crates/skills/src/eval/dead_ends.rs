//! Dead-end turnarounds: the robot approaches a dead end as a leg would and must turn
//! round and come out.

use core::f32::consts::PI;

use maze::{Cell, Exit, Heading, Maze};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Platform, Sim, wrap_angle};

use super::doors::DoorsConfig;
use super::start::{StartLimits, random_start};
use super::stats::{Outcome, TrialStats};
use crate::SkillsError;
use crate::driver::{Driver, Mode, Skills};
use crate::frame::Frame;

/// The dead-end cells of `maze` and the heading out of each.
pub fn dead_end_cells(maze: &Maze) -> Vec<(Cell, Heading)> {
    maze.cells()
        .filter(|&c| maze.class(c) == maze::CellClass::DeadEnd)
        .filter_map(|c| {
            Heading::ALL
                .into_iter()
                .find(|&h| maze.is_open(c.step(h)))
                .map(|h| (c, h))
        })
        .collect()
}

/// How a robot arrives at a dead end, as a leg would: from the nearest straight
/// corridor cell on the way in, through any corners, in corridor mode; or, for a stub
/// off a junction with no straight cell before it, from a door of that junction with
/// the exit into the stub.
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEndApproach {
    /// The dead-end cell.
    pub dead_end: Cell,
    /// The heading out of the dead end.
    pub out: Heading,
    /// The cells from the start to the dead end, each with the heading of travel in.
    pub path: Vec<(Cell, Heading)>,
    /// The door action to command at the start (a stub off a junction), or `None`.
    pub door_exit: Option<Exit>,
}

impl DeadEndApproach {
    /// The start cell and heading.
    pub fn start(&self) -> (Cell, Heading) {
        self.path[0]
    }

    /// The cell before the dead end (origin of the turnaround's frame, which points out).
    pub fn before(&self) -> Cell {
        self.dead_end.step(self.out)
    }
}

/// The approach of the dead end `dead_end` whose way out is `out` (see
/// [`DeadEndApproach`]); `None` when no straight corridor cell or door leads in.
pub fn dead_end_approach(maze: &Maze, dead_end: Cell, out: Heading) -> Option<DeadEndApproach> {
    use maze::CellClass;
    let mut path = vec![(dead_end, out.opposite())];
    let (mut prev, mut c) = (dead_end, dead_end.step(out));
    for _ in 0..(maze.cols() * maze.rows()).max(0) as usize {
        let inward = Heading::ALL.into_iter().find(|&h| c.step(h) == prev)?;
        match maze.class(c) {
            CellClass::Corridor => {
                path.push((c, inward));
                path.reverse();
                return Some(DeadEndApproach {
                    dead_end,
                    out,
                    path,
                    door_exit: None,
                });
            }
            CellClass::Corner => {
                path.push((c, inward));
                let next = Heading::ALL
                    .into_iter()
                    .map(|h| c.step(h))
                    .find(|&n| n != prev && maze.is_open(n))?;
                (prev, c) = (c, next);
            }
            CellClass::Junction => {
                let topo = maze.topology();
                let (d, e) = topo
                    .doors()
                    .iter()
                    .filter(|d| d.junction == c && d.approach != prev)
                    .find_map(|d| {
                        d.label
                            .kind
                            .exits()
                            .into_iter()
                            .find(|e| e.heading(d.heading) == inward)
                            .map(|e| (d, e))
                    })?;
                path.push((c, inward));
                path.push((d.approach, d.heading));
                path.reverse();
                return Some(DeadEndApproach {
                    dead_end,
                    out,
                    path,
                    door_exit: Some(e),
                });
            }
            _ => return None,
        }
    }
    None
}

/// The approaches of every dead end of `maze` (see [`dead_end_approach`]).
pub fn dead_end_approaches(maze: &Maze) -> Vec<DeadEndApproach> {
    dead_end_cells(maze)
        .into_iter()
        .filter_map(|(c, out)| dead_end_approach(maze, c, out))
        .collect()
}

/// The start of the dead-end trial with seed `s` at approach `a`: the simulator with the
/// robot placed (±`max_offset_m`, ±`max_heading` from the start cell's centre line) and
/// the frame of the way in, origin at the centre of the cell before the dead end.
pub fn dead_end_trial(
    maze: &Maze,
    a: &DeadEndApproach,
    cfg: &DoorsConfig,
    s: u64,
) -> Result<(Sim, Frame), SkillsError> {
    let mut rng = Pcg32::seed_from_u64(s);
    let mut sim = Sim::new(maze, EpuckConfig::default(), s ^ 0x7a3d_1b4f_9e21_c5a3)
        .expect("the built-in configuration passes its check");
    let (c0, h0) = a.start();
    let limits = StartLimits {
        max_offset_m: cfg.max_offset_m,
        max_heading: cfg.max_heading,
        max_back_m: 0.0,
    };
    sim.set_pose(random_start(
        &Frame::through(maze, c0, h0),
        limits,
        &mut rng,
    ))?;
    Ok((sim, Frame::through(maze, a.before(), a.out.opposite())))
}

/// Dead-end turnaround trials `range`: trial `i` uses the `i`-th dead-end of `maze`
/// (cyclically) and seed `seed + i`. The robot starts where [`dead_end_approach`] says
/// (±3 cm, ±10°, as the door trials) and drives with the skill switching of the driver;
/// it succeeds when, within 60 simulated seconds and without collision, it has gone
/// into the dead end (5 cm past the centre of the cell before it), has handed the
/// turnaround over to another skill, and is either back at the centre of the cell
/// before the dead end heading out (within 30°) or in a cell farther out. An empty
/// statistic if the maze has no dead-end.
pub fn dead_ends(
    skills: &Skills,
    maze: &Maze,
    cfg: &DoorsConfig,
    range: std::ops::Range<usize>,
    seed: u64,
) -> Result<TrialStats, SkillsError> {
    let approaches = dead_end_approaches(maze);
    let mut stats = TrialStats::default();
    if approaches.is_empty() {
        return Ok(stats);
    }
    for i in range {
        let a = &approaches[i % approaches.len()];
        let (mut sim, f) = dead_end_trial(maze, a, cfg, seed.wrapping_add(i as u64))?;
        let mut driver = Driver::with_config(skills, maze, cfg.driver);
        driver.begin(&sim, a.door_exit.unwrap_or(Exit::Forward));
        let c0 = sim.collisions();
        let steps = (cfg.cap_s / sim.config().control_dt()) as u32;
        let mut ok = false;
        let mut left_start = false;
        for _ in 0..steps {
            driver.tick(&mut sim);
            if sim.collisions() > c0 {
                break;
            }
            let p = sim.pose();
            let l = f.local(p);
            left_start |= l.along > 0.05;
            if !left_start || driver.mode() == Mode::DeadEnd {
                continue;
            }
            let farther = maze
                .cell_at(p.x, p.y)
                .is_some_and(|c| c != a.dead_end && c != a.before());
            if farther || (l.along <= 0.0 && wrap_angle(l.theta - PI).abs() < 30f32.to_radians()) {
                ok = true;
                break;
            }
        }
        let outcome = if ok {
            Outcome::Success
        } else if sim.collisions() > c0 {
            Outcome::Collision
        } else {
            Outcome::Timeout
        };
        stats.record(outcome, sim.time_s() as f32, false);
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::Landmark;
    use crate::eval::leg_specs;

    #[track_caller]
    fn check_legs(rows: &[&str], expect: &[(maze::DoorId, Exit, Landmark, bool)]) {
        let maze = Maze::from_rows("legs-test", rows).expect("valid maze");
        let got: Vec<(maze::DoorId, Exit, Landmark, bool)> = leg_specs(&maze)
            .iter()
            .map(|l| (l.door, l.exit, l.expect, l.dead_end))
            .collect();
        assert_eq!(got, expect);
    }

    #[test]
    fn leg_specs_follow_the_topology_through_dead_ends() {
        // One T-junction whose three arms end in dead-ends: every leg turns round in a
        // dead-end and comes back to the door of the arm it drove into.
        let tee = [
            "#############",
            "#...........#",
            "######.######",
            "######.######",
            "######.######",
            "#############",
        ];
        let maze = Maze::from_rows("legs-test", &tee).expect("valid maze");
        let topo = maze.topology();
        let door_from = |h: Heading| {
            topo.door_ids()
                .find(|&d| topo.doors()[d].heading == h)
                .expect("door")
        };
        let (from_w, from_e, from_s) = (
            door_from(Heading::E),
            door_from(Heading::W),
            door_from(Heading::N),
        );
        check_legs(
            &tee,
            &[
                // fr (arriving from the west): forward into the east arm, back to the
                // door met arriving from the east; right into the stem.
                (from_w, Exit::Forward, Landmark::Door(from_e), true),
                (from_w, Exit::Right, Landmark::Door(from_s), true),
                (from_e, Exit::Forward, Landmark::Door(from_w), true),
                (from_e, Exit::Left, Landmark::Door(from_s), true),
                (from_s, Exit::Left, Landmark::Door(from_w), true),
                (from_s, Exit::Right, Landmark::Door(from_e), true),
            ],
        );
    }

    #[test]
    fn dead_ends_are_approached_as_a_leg_would() {
        // Stubs of one and two cells off the top corridor, and a dead end one cell past
        // the corner at (12, 3).
        let rows = [
            "#################",
            "#...............#",
            "#.##.####.##.##.#",
            "#..#.######..##.#",
            "#.############..#",
            "#.##...########.#",
            "#.####.######.#.#",
            "#...............#",
            "#################",
        ];
        let maze = Maze::from_rows("approaches", &rows).expect("valid maze");
        let approach = |col, row| {
            let (c, out) = dead_end_cells(&maze)
                .into_iter()
                .find(|&(c, _)| c == Cell::new(col, row))
                .expect("a dead end");
            dead_end_approach(&maze, c, out).expect("an approach")
        };
        // Two cells deep: from the straight cell before it, in corridor mode.
        let two = approach(4, 3);
        assert_eq!(
            (two.path.clone(), two.door_exit, two.before()),
            (
                vec![(Cell::new(4, 2), Heading::S), (Cell::new(4, 3), Heading::S)],
                None,
                Cell::new(4, 2)
            )
        );
        // One cell past a corner: from the straight cell before the corner.
        let corner = approach(11, 3);
        assert_eq!(
            (corner.path.clone(), corner.door_exit),
            (
                vec![
                    (Cell::new(12, 2), Heading::S),
                    (Cell::new(12, 3), Heading::W),
                    (Cell::new(11, 3), Heading::W)
                ],
                None
            )
        );
        // One cell off the junction at (9, 1): from a door of the junction, turning into
        // the stub (right when arriving eastwards, left westwards).
        let stub = approach(9, 2);
        let expected_exit = match stub.start() {
            (c, Heading::E) if c == Cell::new(8, 1) => Exit::Right,
            (c, Heading::W) if c == Cell::new(10, 1) => Exit::Left,
            other => panic!("the stub is approached from {other:?}"),
        };
        assert_eq!(stub.door_exit, Some(expected_exit));
        assert_eq!(
            &stub.path[1..],
            &[(Cell::new(9, 1), Heading::S), (Cell::new(9, 2), Heading::S)]
        );
        assert_eq!(dead_end_approaches(&maze).len(), 7);
    }

    #[test]
    fn dead_end_cells_face_out() {
        let tee = [
            "#############",
            "#...........#",
            "######.######",
            "######.######",
            "######.######",
            "#############",
        ];
        let maze = Maze::from_rows("dead-ends", &tee).expect("valid maze");
        let mut got = dead_end_cells(&maze);
        got.sort_by_key(|(c, _)| (c.col, c.row));
        assert_eq!(
            got,
            vec![
                (Cell::new(1, 1), Heading::E),
                (Cell::new(6, 4), Heading::N),
                (Cell::new(11, 1), Heading::W)
            ]
        );
    }
}
