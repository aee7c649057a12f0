//! Tests of the high level over the corridor-time model: state space, the model itself,
//! blocked detection, learning against the oracle, multi-goal paths and tours, the
//! dynamic experiment and the memory and knowledge files.

use maze::{Cell, Exit, GoalId, Heading, Maze, Start};

use crate::dynamic::{BlockedMemory, DynamicConfig, run_dynamic};
use crate::paths::{PathConfig, PathMemory, reverse_path};
use crate::{
    Action, CorridorTimeConfig, CorridorTimeModel, LowLevel, Oracle, Planner, StateId, Tour,
    TourConfig, TourEvent, Trainer, TrainerConfig, World, greedy_run,
};

fn maze_file(name: &str) -> Maze {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../mazes")
        .join(name);
    match Maze::load(&path) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

fn topo(m: &Maze) -> CorridorTimeModel {
    CorridorTimeModel::new(m, CorridorTimeConfig::default())
}

fn trained(m: &Maze, goal: GoalId, starts: Vec<StateId>, episodes: usize, seed: u64) -> Trainer {
    let world = World::new(m);
    let mut ll = topo(m);
    let mut t = Trainer::new(world, goal, starts, TrainerConfig::default(), seed).expect("trainer");
    for _ in 0..episodes {
        t.run_episode(&mut ll).expect("episode");
    }
    t
}

#[track_caller]
fn check_counts(file: &str, doors: usize, states: usize) {
    let m = maze_file(file);
    let w = World::new(&m);
    assert_eq!(m.topology().doors().len(), doors, "{file} doors");
    assert_eq!(w.len(), states, "{file} states");
    for (s, st) in w.state_ids().zip(w.states()) {
        assert_eq!(
            w.states().iter().filter(|x| x.label == st.label).count(),
            1,
            "{file}: label {} twice",
            st.label
        );
        if let Some(f) = w.flip(s) {
            assert_eq!(w.flip(f), Some(s));
            assert_eq!(w.state(f).heading, st.heading.opposite());
        }
    }
}

#[test]
fn state_space_counts() {
    // 3 doors per junction (§4.2.1: 12 and 33), 2 facings per goal and per start off a goal.
    check_counts("maze1.json", 12, 12 + 2 + 4 * 2);
    check_counts("maze2.json", 33, 33 + 2 + 4 * 2);
    check_counts("city.json", 33, 33 + 5 * 2);
}

#[test]
fn reverse_is_an_involution_and_mirrors_the_thesis_example() {
    let m = maze_file("maze2.json");
    let w = World::new(&m);
    for s in (0..m.topology().doors().len()).map(StateId) {
        for a in 0..2 {
            let (s2, a2) = w.reverse(s, a).expect("door reverse");
            assert_eq!(w.reverse(s2, a2), Some((s, a)), "{}", w.label(s));
            let name = |s: StateId, a: usize| format!("{}+{}", w.label(s), w.actions(s)[a].name());
            // §4.3: fl + left reverses to lr + right.
            if w.label(s).starts_with("fl") && w.actions(s)[a] == Action::Exit(maze::Exit::Left) {
                assert!(
                    name(s2, a2).starts_with("lr") && name(s2, a2).ends_with("+right"),
                    "{}",
                    name(s2, a2)
                );
            }
        }
    }
}

#[test]
fn the_corridor_time_model_drives_the_true_topology() {
    for file in ["maze1.json", "maze2.json", "city.json"] {
        let m = maze_file(file);
        let w = World::new(&m);
        let mut ll = topo(&m);
        for s in w.state_ids() {
            for a in 0..2 {
                let Some(t) = w.truth(s, a) else { continue };
                w.place(&mut ll, s).expect("reset");
                let (next, dt) = match w.actions(s)[a] {
                    Action::Invert => (w.flip(s), ll.invert().expect("invert")),
                    Action::Exit(e) => {
                        let arr = ll.take(e, 1e4);
                        (arr.landmark.and_then(|l| w.state_of(l)), arr.time_s)
                    }
                };
                assert_eq!(
                    next,
                    Some(t.next),
                    "{file} {} {}",
                    w.label(s),
                    w.actions(s)[a].name()
                );
                let min = t.length_m / CorridorTimeConfig::default().speed_mps;
                assert!(
                    dt >= min - 1e-3 && dt > 0.0,
                    "{file} {}: {dt} s for {} m",
                    w.label(s),
                    t.length_m
                );
                assert!(
                    !w.is_blocked_return(s, a, t.next),
                    "{file} {}: open corridor seen as blocked",
                    w.label(s)
                );
            }
        }
    }
}

/// The model's trail of one action: from the state's cell at 0 s to the arrival state's
/// cell at the seconds the action was charged, never back in time.
#[test]
fn the_corridor_time_model_records_its_timed_trail() {
    let m = maze_file("city.json");
    let w = World::new(&m);
    let mut ll = topo(&m);
    ll.record_trail(true);
    let mut n_checked = 0;
    for s in w.state_ids() {
        for a in 0..2 {
            let Some(t) = w.truth(s, a) else { continue };
            w.place(&mut ll, s).expect("reset");
            let placed = ll.take_trail();
            assert!(
                placed.first().is_some_and(|p| p.is_jump()),
                "a reset is a jump"
            );
            let (next, dt) = w.execute(&mut ll, s, a, 1e4);
            assert_eq!(next, Some(t.next));
            let trail = ll.take_trail();
            let what = format!("{} {}", w.label(s), w.actions(s)[a].name());
            let (first, last) = match (trail.first(), trail.last()) {
                (Some(f), Some(l)) if trail.len() >= 2 => (*f, *l),
                _ => panic!("{what}: trail {trail:?}"),
            };
            assert_eq!((first.x, first.y), m.cell_center(w.state(s).cell), "{what}");
            assert_eq!(first.t_s, 0.0, "{what}");
            assert_eq!(
                (last.x, last.y),
                m.cell_center(w.state(t.next).cell),
                "{what}"
            );
            assert!(
                (last.t_s - dt).abs() < 1e-3,
                "{what}: ends at {} s, charged {dt} s",
                last.t_s
            );
            assert!(
                trail.windows(2).all(|p| p[1].t_s >= p[0].t_s),
                "{what}: {trail:?}"
            );
            n_checked += 1;
        }
    }
    assert!(n_checked > 50, "only {n_checked} actions checked");
}

#[test]
fn a_block_sends_the_robot_back_and_is_detected() {
    let m = maze_file("maze2.json");
    let w = World::new(&m);
    let mut n_checked = 0;
    for s in (0..m.topology().doors().len()).map(StateId) {
        for a in 0..2 {
            let Some(t) = w.truth(s, a) else { continue };
            // Block the middle straight cell of the corridor, if it has one.
            let Some(&c) = t.cells.iter().skip(1).find(|&&c| {
                m.class(c) == maze::CellClass::Corridor && m.goals.iter().all(|g| g.cell != c)
            }) else {
                continue;
            };
            if t.dead_end {
                continue;
            }
            let mut ll = topo(&m);
            ll.set_blocked(&[c]);
            w.place(&mut ll, s).expect("reset");
            let Action::Exit(e) = w.actions(s)[a] else {
                continue;
            };
            let arr = ll.take(e, 1e4);
            let back = arr
                .landmark
                .and_then(|l| w.state_of(l))
                .expect("arrives somewhere");
            assert_eq!(
                w.junction_of(back),
                w.junction_of(s),
                "{} blocked at {c}",
                w.label(s)
            );
            assert!(
                w.is_blocked_return(s, a, back),
                "{} blocked at {c}: not detected",
                w.label(s)
            );
            n_checked += 1;
        }
    }
    assert!(n_checked > 20, "only {n_checked} corridors checked");
}

#[test]
fn reward_is_eq_4_1() {
    let c = TrainerConfig::default();
    let check = |t: f32, goal: bool, charge: bool, want: f32| {
        let cfg = TrainerConfig {
            charge_final_leg: charge,
            ..c
        };
        assert!(
            (cfg.reward(t, goal) - want).abs() < 1e-4,
            "t {t} goal {goal} charge {charge}"
        );
    };
    check(36.0, false, true, -5.0);
    check(7.2, false, false, -1.0);
    check(36.0, true, false, 100.0);
    check(36.0, true, true, 95.0);
}

#[track_caller]
fn check_learns(m: &Maze, episodes: usize, seed: u64) {
    check_learns_with(m, episodes, seed, TrainerConfig::default())
}

#[track_caller]
fn check_learns_with(m: &Maze, episodes: usize, seed: u64, cfg: TrainerConfig) {
    let world = World::new(m);
    let mut ll = topo(m);
    let mut t = Trainer::new(
        world.clone(),
        GoalId(0),
        world.start_states().to_vec(),
        cfg,
        seed,
    )
    .expect("trainer");
    for _ in 0..episodes {
        t.run_episode(&mut ll).expect("episode");
    }
    let mut ll = topo(m);
    let oracle = Oracle::measure(t.world(), &mut ll, 1e4);
    let w = t.world();
    let bad: Vec<String> = w
        .state_ids()
        .flat_map(|s| (0..2).map(move |a| (s, a)))
        .filter(|&(s, a)| w.truth(s, a).map(|x| x.next) != oracle.edges()[s][a].map(|e| e.next))
        .map(|(s, a)| {
            format!(
                "{}+{} truth {:?} driven {:?}",
                w.label(s),
                w.actions(s)[a].name(),
                w.truth(s, a).map(|x| w.label(x.next)),
                oracle.edges()[s][a].map(|e| w.label(e.next))
            )
        })
        .collect();
    assert!(bad.is_empty(), "{}: {bad:?}", m.name);
    for &s in t.starts() {
        let run = t.greedy(&mut ll, s);
        let o = oracle.time(t.world(), s, GoalId(0)).expect("oracle route");
        assert!(
            run.reached,
            "{} seed {seed}: {} did not reach ({})",
            m.name, run.start, run.failure
        );
        assert!(
            run.time_s <= o * 1.05,
            "{} seed {seed}: {} took {} s {:?}, oracle {o} s {:?}\n{}",
            m.name,
            run.start,
            run.time_s,
            run.path,
            oracle.route(t.world(), s, GoalId(0)),
            m.to_json()
        );
    }
    assert!(t.episodes().iter().all(|e| e.reached || e.capped));
}

#[test]
fn learns_routes_within_5_percent_of_the_oracle() {
    for seed in [1, 7] {
        check_learns(&maze_file("maze1.json"), 300, seed);
        check_learns(&maze_file("maze2.json"), 500, seed);
    }
}

#[test]
fn learns_on_a_maze_it_was_never_tuned_on() {
    // A ladder with rungs of different lengths, a dead-end stub and a goal in a rung.
    let rows = [
        "###########",
        "#.........#",
        "#.#.#####.#",
        "#.#.#####.#",
        "#...#.....#",
        "#.###.###.#",
        "#.###.###.#",
        "#.........#",
        "###.#######",
        "###.#######",
        "###########",
    ];
    let m = Maze::from_rows("ladder", &rows).expect("valid maze");
    let m = m
        .with_goals(vec![maze::Goal {
            name: "g".into(),
            cell: Cell::new(7, 4),
        }])
        .expect("goal");
    let starts = vec![
        Start {
            cell: Cell::new(1, 2),
            heading: Heading::N,
        },
        Start {
            cell: Cell::new(3, 8),
            heading: Heading::N,
        },
        Start {
            cell: Cell::new(6, 7),
            heading: Heading::W,
        },
    ];
    let m = m.with_starts(starts).expect("starts");
    for seed in [2, 3] {
        check_learns(&m, 300, seed);
    }
}

#[test]
fn episodes_hitting_the_cap_are_counted() {
    let m = maze_file("maze2.json");
    let w = World::new(&m);
    let cfg = TrainerConfig {
        episode_cap_s: 20.0,
        ..TrainerConfig::default()
    };
    let mut t =
        Trainer::new(w.clone(), GoalId(0), w.start_states().to_vec(), cfg, 1).expect("trainer");
    let mut ll = topo(&m);
    for _ in 0..20 {
        let e = t.run_episode(&mut ll).expect("episode");
        assert!(e.reached != e.capped);
        assert!(e.capped || e.time_s <= 20.0 + 1e-3);
    }
    assert!(
        t.episodes().iter().any(|e| e.capped),
        "a 20 s cap never hit on maze 2"
    );
}

#[test]
fn a_looping_greedy_policy_is_reported() {
    let m = maze_file("maze1.json");
    let w = World::new(&m);
    let mut ll = topo(&m);
    // Every state prefers an action that does not lead to the goal: the deterministic
    // corridor-time model can only go round in circles.
    let mut q = tabular::Table::new(w.len(), 2);
    for s in w.state_ids() {
        let avoid = (0..2).find(|&a| w.truth(s, a).is_some_and(|t| w.goal_of(t.next).is_none()));
        let a = avoid.unwrap_or(0);
        q.set(s.0, a, 1.0);
    }
    let run = greedy_run(
        &w,
        &q,
        GoalId(0),
        &mut ll,
        w.start_states()[0],
        &TrainerConfig::default(),
    );
    assert!(!run.reached, "{:?}", run.path);
    assert_eq!(run.failure, "loop", "{:?}", run.path);
}

#[test]
fn an_invert_is_followed_by_forward() {
    let m = maze_file("maze1.json");
    let w = World::new(&m);
    let mut ll = topo(&m);
    // Invert preferred everywhere: the robot inverts once, then must drive on (a second
    // invert would only undo the first), and training bootstraps accordingly.
    let mut q = tabular::Table::new(w.len(), 2);
    for s in w.state_ids() {
        if let Some(a) = w.action_index(s, Action::Invert) {
            q.set(s.0, a, 1.0);
        }
    }
    let start = w.start_states()[0];
    let run = greedy_run(&w, &q, GoalId(0), &mut ll, start, &TrainerConfig::default());
    let flips = run
        .states
        .windows(2)
        .filter(|p| w.flip(p[0]) == Some(p[1]))
        .count();
    assert!(
        run.states.len() > 2 && w.flip(run.states[0]) == Some(run.states[1]),
        "{:?}",
        run.path
    );
    assert!(
        run.states
            .windows(3)
            .all(|p| !(w.flip(p[0]) == Some(p[1]) && w.flip(p[1]) == Some(p[2]))),
        "{:?}",
        run.path
    );
    assert!(flips >= 1);
    // Random exploration (off-policy Q-learning still converges on the deterministic corridor-time model).
    let cfg = TrainerConfig {
        gamma: 1.0,
        epsilon: 1.0,
        ..TrainerConfig::default()
    };
    let mut t = Trainer::new(w.clone(), GoalId(0), vec![start], cfg, 3).expect("trainer");
    for _ in 0..300 {
        t.run_episode(&mut ll).expect("episode");
    }
    let inv = w
        .action_index(start, Action::Invert)
        .expect("a start can invert");
    let fwd = w
        .action_index(
            w.flip(start).expect("two facings"),
            Action::Exit(Exit::Forward),
        )
        .expect("forward");
    // Q(start, invert) backs up the other facing's forward value minus the turn's cost
    // (Eq. 4.1 for the 2 s or so of an in-place half turn: about −0.3).
    let gap = t.q().get(start.0, inv) - t.q().get(w.flip(start).expect("two facings").0, fwd);
    assert!(
        gap < 0.0 && gap > -1.0,
        "Q(invert) − Q(other facing, forward) = {gap}"
    );
}

/// The city's tour training: towards the gym from both facings of every other goal.
fn city_starts(m: &Maze) -> (GoalId, Vec<StateId>) {
    let w = World::new(m);
    let gym = m.goal_index("gym").expect("gym");
    let starts = m
        .goal_ids()
        .filter(|&g| g != gym)
        .filter_map(|g| w.goal_states(g))
        .flatten()
        .collect();
    (gym, starts)
}

fn city_trainer(seed: u64) -> Trainer {
    let m = maze_file("city.json");
    let (gym, starts) = city_starts(&m);
    trained(&m, gym, starts, 600, seed)
}

fn city_tour(t: &Trainer, planner: Planner, block: &[Cell]) -> crate::TourReport {
    let m = t.world().maze().clone();
    let route = ["home", "library", "gym", "restaurant", "home"]
        .map(|n| m.goal_index(n).expect("goal"))
        .to_vec();
    let mut ll = topo(&m);
    ll.set_blocked(block);
    let oracle = Oracle::measure(t.world(), &mut ll, 1e4);
    let mut tour = Tour::new(
        t,
        route,
        TourConfig {
            planner,
            ..TourConfig::default()
        },
        Some(oracle),
    )
    .expect("tour");
    tour.run(&mut ll).expect("tour runs")
}

/// Without the invert action a reversed path (Alg. 7) starts by driving forward, away from
/// the path; the tour replans such a leg on the experience graph and reaches its goal by a
/// longer way, or, with `replan_off_path` off, ends the leg and says where it left the path.
#[test]
fn a_tour_without_invert_replans_where_it_leaves_its_path() {
    let m = maze_file("city.json");
    let w = World::new(&m);
    let (gym, starts) = city_starts(&m);
    let cfg = TrainerConfig {
        invert: false,
        ..TrainerConfig::default()
    };
    let mut ll = topo(&m);
    let mut t = Trainer::new(w, gym, starts, cfg, 1).expect("trainer");
    for _ in 0..600 {
        t.run_episode(&mut ll).expect("episode");
    }
    let route = ["home", "library", "gym", "restaurant", "home"]
        .map(|n| m.goal_index(n).expect("goal"))
        .to_vec();
    let tour = |replan_off_path: bool| {
        let mut ll = topo(&m);
        let cfg = TourConfig {
            invert: false,
            replan_off_path,
            ..TourConfig::default()
        };
        let mut tour = Tour::new(&t, route.clone(), cfg, None).expect("tour");
        tour.run(&mut ll).expect("tour runs")
    };
    let stopped = tour(false);
    let off: Vec<_> = stopped
        .legs
        .iter()
        .filter(|l| l.note.contains("off the memorised path at"))
        .collect();
    assert!(!off.is_empty(), "no leg left its path: {:?}", stopped.legs);
    assert!(off.iter().all(|l| !l.reached));
    let replanned = tour(true);
    assert!(replanned.all_reached, "{:?}", replanned.legs);
    // Up to the first leg that left its path both tours drive the same; that leg is
    // replanned (after it the robot starts elsewhere: a given-up leg ends with a
    // supervisor reset at its goal).
    let first = stopped
        .legs
        .iter()
        .position(|l| l.note.contains("off the memorised path at"))
        .expect("one leg left its path");
    assert_eq!(stopped.legs[..first], replanned.legs[..first]);
    assert!(
        replanned.legs[first]
            .note
            .contains("replanned on the experience graph"),
        "{:?}",
        replanned.legs[first]
    );
}

#[test]
fn memorised_paths_reverse_into_working_paths() {
    let t = city_trainer(3);
    let w = t.world();
    let mut n = 0;
    for p in t.paths().paths() {
        let policy = reverse_path(w, p, true);
        // Drive it from the arrival facing of the memorised path.
        let mut ll = topo(w.maze());
        let st = w.state(p.arrival);
        ll.reset(st.cell, st.heading).expect("reset");
        let mut s = p.arrival;
        let mut reached = false;
        for _ in 0..50 {
            let Some(&a) = policy.actions.get(&s) else {
                break;
            };
            s = match w.actions(s)[a] {
                Action::Invert => {
                    ll.invert().expect("invert");
                    w.flip(s).expect("flip")
                }
                Action::Exit(e) => match ll.take(e, 1e4).landmark.and_then(|l| w.state_of(l)) {
                    Some(x) => x,
                    None => break,
                },
            };
            if w.goal_of(s) == Some(p.from) {
                reached = true;
                break;
            }
        }
        assert!(
            reached,
            "reversed {} → {} does not lead back",
            w.maze().goals[p.to].name,
            w.maze().goals[p.from].name
        );
        n += 1;
    }
    assert!(n >= 6, "only {n} memorised paths");
}

#[test]
fn city_tour_meets_the_oracle_bars() {
    for seed in [1, 2] {
        let t = city_trainer(seed);
        for (planner, bar) in [(Planner::Memorised, 1.10), (Planner::Graph, 1.02)] {
            let r = city_tour(&t, planner, &[]);
            assert!(r.all_reached, "{planner:?} seed {seed}: {:?}", r.legs);
            let o = r.oracle_total_s.expect("oracle");
            assert!(
                r.total_time_s <= o * bar,
                "{planner:?} seed {seed}: {} s vs oracle {o} s",
                r.total_time_s
            );
        }
    }
}

#[test]
fn a_tour_adapts_to_a_block() {
    let t = city_trainer(1);
    for planner in [Planner::Memorised, Planner::Graph] {
        // (1, 4) lies on home → library's best route.
        let r = city_tour(&t, planner, &[Cell::new(1, 4)]);
        assert!(r.all_reached, "{planner:?}: {:?}", r.legs);
        assert!(
            r.legs.iter().map(|l| l.blocked_detections).sum::<usize>() >= 1,
            "{planner:?}: block never detected"
        );
    }
}

/// A blocked return is an event of the tour, and the tour's blocked-door memory holds
/// the door it came back from.
#[test]
fn a_tour_reports_a_block_and_remembers_it() {
    let t = city_trainer(1);
    let m = t.world().maze().clone();
    let route = ["home", "library"]
        .map(|n| m.goal_index(n).expect("goal"))
        .to_vec();
    let mut ll = topo(&m);
    ll.set_blocked(&[Cell::new(1, 4)]);
    let mut tour = Tour::new(&t, route, TourConfig::default(), None).expect("tour");
    assert!(tour.blocked_memory().entries().is_empty());
    let mut events = Vec::new();
    loop {
        let e = tour.step(&mut ll).expect("step");
        if let TourEvent::Blocked { state, action } = e {
            let d = tour.last_decision().expect("a decision was taken");
            assert!(d.blocked && d.from == state && d.action == action);
            events.push((state, action));
        }
        if e == TourEvent::Finished {
            break;
        }
    }
    let detections: usize = tour.legs().iter().map(|l| l.blocked_detections).sum();
    assert!(!events.is_empty(), "the block was never reported");
    assert!(
        events.len() <= detections,
        "{events:?} vs {detections} detections"
    );
    for &(s, a) in &events {
        assert!(
            tour.blocked_memory().contains(s, a),
            "{} {} not remembered",
            t.world().label(s),
            t.world().actions(s)[a].name()
        );
    }
}

#[test]
fn dynamic_detects_adapts_and_rediscovers() {
    let m = maze_file("maze2.json");
    let mut t = trained(
        &m,
        GoalId(0),
        World::new(&m).start_states().to_vec(),
        500,
        1,
    );
    let mut ll = topo(&m);
    let start = t.starts()[1];
    let block = [Cell::new(13, 1)];
    let r =
        run_dynamic(&mut t, &mut ll, start, &block, &DynamicConfig::default()).expect("dynamic");
    assert!(r.block_on_route, "the block is not on {:?}", r.before.path);
    assert!(r.blocked.detected && r.blocked.reached);
    assert!(r.blocked.episodes_to_adapt.is_some(), "never adapted");
    assert!(r.blocked.greedy.time_s > r.before.time_s);
    assert!(r.reopened.rediscovered, "{:?}", r.reopened.greedy.path);
    assert!((r.reopened.greedy.time_s - r.before.time_s).abs() < 0.5);
}

/// The block §4.4 is run with on a maze nobody chose one for: a straight corridor cell of
/// the greedy route, away from junctions, starts and goals, with a way around it; and the
/// experiment passes with it on the corridor-time model.
#[test]
fn a_block_chosen_on_the_route_is_detected_and_driven_around() {
    let m = maze_file("maze2.json");
    let starts = World::new(&m).start_states().to_vec();
    let learned = trained(&m, GoalId(0), starts.clone(), 500, 1);
    let mut ll = topo(&m);
    let mut chosen = 0;
    for &s in &starts {
        // Each start's experiment from the same learned knowledge.
        let mut t = learned.clone();
        let route = t.greedy(&mut ll, s);
        assert!(route.reached, "{}", t.world().label(s));
        let Some(c) = crate::dynamic::block_for_route(t.world(), &route.states, GoalId(0)) else {
            continue;
        };
        chosen += 1;
        assert_eq!(m.class(c), maze::CellClass::Corridor, "{c}");
        assert!(
            Heading::ALL
                .iter()
                .all(|&h| m.class(c.step(h)) != maze::CellClass::Junction),
            "{c} is beside a junction"
        );
        assert!(m.goals.iter().all(|g| g.cell != c) && m.starts.iter().all(|x| x.cell != c));
        assert!(crate::dynamic::route_crosses(
            t.world(),
            &route.states,
            &[c]
        ));
        let r = run_dynamic(&mut t, &mut ll, s, &[c], &DynamicConfig::default()).expect("dynamic");
        assert!(
            r.blocked.detected && r.blocked.reached && r.reopened.rediscovered,
            "{} block {c}: {:?} {:?}",
            t.world().label(s),
            r.blocked,
            r.reopened
        );
    }
    assert!(
        chosen >= 2,
        "a block was found on {chosen} of {} routes",
        starts.len()
    );
}

#[test]
fn memory_file_round_trips_and_names_bad_labels() {
    let m = maze_file("maze2.json");
    let w = World::new(&m);
    let mut mem = BlockedMemory::default();
    mem.insert(
        &w,
        StateId(7),
        1,
        &[(w.start_states()[0], 0), (StateId(3), 1), (StateId(3), 0)],
    );
    let text = mem.to_json(&w);
    let back = BlockedMemory::from_json(&w, "mem.json", &text).expect("round trip");
    assert_eq!(back, mem);
    assert_eq!(
        back.entries()[0].via.len(),
        2,
        "loop through state 3 not erased"
    );
    let bad = text.replace(&format!("\"{}\"", w.label(StateId(7))), "\"fr99\"");
    let err = BlockedMemory::from_json(&w, "mem.json", &bad)
        .expect_err("unknown label")
        .to_string();
    assert!(err.contains("mem.json") && err.contains("fr99"), "{err}");
    let dir = std::env::temp_dir().join(format!("hl-mem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let path = dir.join("memory.json");
    assert_eq!(
        BlockedMemory::load(&w, &path).expect("missing is empty"),
        BlockedMemory::default()
    );
    mem.save(&w, &path).expect("save");
    assert_eq!(BlockedMemory::load(&w, &path).expect("load"), mem);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn knowledge_table_round_trips() {
    let t = city_trainer(2);
    let table = t.knowledge_table();
    let bytes = table.to_bytes(tabular::Format::Dense);
    let loaded = tabular::Table::from_bytes(&bytes).expect("table");
    let mut t2 = Trainer::new(
        t.world().clone(),
        t.goal(),
        t.starts().to_vec(),
        TrainerConfig::default(),
        99,
    )
    .expect("trainer");
    t2.load_knowledge(loaded).expect("knowledge");
    assert_eq!(t2.q().values(), t.q().values());
    assert_eq!(t2.paths().paths().count(), t.paths().paths().count());
    let a = city_tour(&t, Planner::Graph, &[]);
    let b = city_tour(&t2, Planner::Graph, &[]);
    assert_eq!(a, b);
    let other = maze_file("maze2.json");
    let mut t3 = Trainer::new(
        World::new(&other),
        GoalId(0),
        World::new(&other).start_states().to_vec(),
        TrainerConfig::default(),
        1,
    )
    .expect("t3");
    assert!(t3.load_knowledge(t.knowledge_table()).is_err());
}

#[test]
fn a_knowledge_table_for_another_goal_is_refused_naming_both() {
    let t = city_trainer(2);
    let trained_for = t.world().maze().goals[t.goal()].name.clone();
    let other = t
        .world()
        .maze()
        .goal_ids()
        .find(|&g| g != t.goal())
        .expect("city has several goals");
    let starts = t.world().start_states().to_vec();
    let mut t2 = Trainer::new(
        t.world().clone(),
        other,
        starts,
        TrainerConfig::default(),
        1,
    )
    .expect("trainer");
    let err = t2
        .load_knowledge(t.knowledge_table())
        .expect_err("another goal")
        .to_string();
    let asked = &t.world().maze().goals[other].name;
    assert!(
        err.contains(&format!("trained for goal {trained_for:?}, not {asked:?}")),
        "{err}"
    );
}

#[test]
fn hyper_parameters_out_of_range_are_refused_naming_the_field() {
    #[track_caller]
    fn check(cfg: TrainerConfig, expect: &str) {
        let m = maze_file("city.json");
        let w = World::new(&m);
        let starts = w.start_states().to_vec();
        match Trainer::new(w, GoalId(0), starts, cfg, 1) {
            Err(e) => assert_eq!(e.to_string(), expect),
            Ok(_) => panic!("accepted; expected {expect:?}"),
        }
    }
    let d = TrainerConfig::default();
    check(
        TrainerConfig {
            alpha: f32::NAN,
            ..d
        },
        "alpha must be in (0, 1], got NaN",
    );
    check(
        TrainerConfig { alpha: 0.0, ..d },
        "alpha must be in (0, 1], got 0",
    );
    check(
        TrainerConfig { gamma: 2.0, ..d },
        "gamma must be in [0, 1], got 2",
    );
    check(
        TrainerConfig { epsilon: -1.0, ..d },
        "epsilon must be in [0, 1], got -1",
    );
    check(
        TrainerConfig {
            q_init: f32::INFINITY,
            ..d
        },
        "q_init must be in [-1000000, 1000000], got inf",
    );
    check(
        TrainerConfig {
            max_decisions: usize::MAX,
            ..d
        },
        &format!("max_decisions must be in 1 ..= 100000, got {}", usize::MAX),
    );
}

#[test]
fn a_memory_file_that_is_not_a_regular_file_is_refused() {
    let m = maze_file("city.json");
    let w = World::new(&m);
    let err = BlockedMemory::load(&w, std::path::Path::new("/dev/zero"))
        .expect_err("a device")
        .to_string();
    assert!(
        err.contains("/dev/zero") && err.contains("character device"),
        "{err}"
    );
}

#[test]
fn path_memory_keeps_the_faster_path() {
    let m = maze_file("city.json");
    let w = World::new(&m);
    let [h0, _] = w.goal_states(GoalId(0)).expect("home");
    let [l0, _] = w.goal_states(GoalId(1)).expect("library");
    let mut mem = PathMemory::new(PathConfig::default());
    mem.begin(&w, h0);
    mem.observe(&w, h0, 0, 10.0, Some(StateId(5)));
    mem.observe(&w, StateId(5), 0, 10.0, Some(l0));
    assert_eq!(
        mem.get(GoalId(0), GoalId(1)).map(|p| p.time_s()),
        Some(20.0)
    );
    mem.begin(&w, h0);
    mem.observe(&w, h0, 0, 30.0, Some(l0));
    assert_eq!(
        mem.get(GoalId(0), GoalId(1)).map(|p| p.time_s()),
        Some(20.0),
        "a slower path replaced a faster one"
    );
    mem.begin(&w, h0);
    mem.observe(&w, h0, 0, 5.0, Some(StateId(6)));
    mem.observe(&w, StateId(6), 1, 5.0, Some(StateId(6)));
    mem.observe(&w, StateId(6), 0, 5.0, Some(l0));
    let p = mem.get(GoalId(0), GoalId(1)).expect("path");
    assert_eq!(p.steps.len(), 2, "loop at state 6 not erased");
}

fn random_maze(seed: u64, w: i32, h: i32) -> Option<Maze> {
    maze::random::generate(seed, w, h)
}

const GAMMA: f32 = 1.0;

#[test]
fn learns_on_random_mazes() {
    let mut tried = 0;
    for seed in 0..40u64 {
        let Some(m) = random_maze(seed, 5, 4) else {
            continue;
        };
        // Episodes scale with the door count (thesis: 300 for 12 doors, 500 for 33).
        let episodes = 300.max(15 * m.topology().doors().len());
        check_learns_with(
            &m,
            episodes,
            seed,
            TrainerConfig {
                gamma: GAMMA,
                ..TrainerConfig::default()
            },
        );
        tried += 1;
        if tried == 12 {
            break;
        }
    }
    assert!(tried >= 8, "only {tried} random mazes were valid");
}

#[test]
fn gamma_bias_rate_on_random_mazes() {
    // γ = 0.99 costs ~1 % of the goal reward per decision, i.e. as much as 7.2 s of
    // Eq. 4.1's time penalty, so it trades time for fewer decisions on some mazes;
    // γ = 1 optimises time alone, so it is within 5 % of the oracle on more of them.
    let mut stats = [(0, 0); 2];
    for seed in 0..60u64 {
        let Some(m) = random_maze(seed, 5, 4) else {
            continue;
        };
        let episodes = 300.max(15 * m.topology().doors().len());
        for (k, gamma) in [0.99f32, 1.0].into_iter().enumerate() {
            let ok = std::panic::catch_unwind(|| {
                check_learns_with(
                    &m,
                    episodes,
                    seed,
                    TrainerConfig {
                        gamma,
                        ..TrainerConfig::default()
                    },
                )
            })
            .is_ok();

            stats[k].0 += usize::from(ok);
            stats[k].1 += 1;
        }
    }
    eprintln!(
        "within 5 % of the oracle: γ 0.99 {}/{}, γ 1 {}/{}",
        stats[0].0, stats[0].1, stats[1].0, stats[1].1
    );
    assert!(stats[1].1 >= 50, "only {} random mazes", stats[1].1);
    assert!(
        stats[1].0 + 2 >= stats[1].1,
        "γ 1: {}/{} within 5 %",
        stats[1].0,
        stats[1].1
    );
    assert!(stats[1].0 >= stats[0].0, "γ 1 worse than γ 0.99");
}

#[test]
fn the_leg_cap_grows_with_the_longest_corridor() {
    let cfg = TrainerConfig::default();
    let m1 = maze_file("maze1.json");
    let w = World::new(&m1);
    // maze1's longest action is its 7.5 m outer corridor: at 1 cm/s that is 750 s.
    assert!(
        (w.longest_action_m() - 7.5).abs() < 1e-3,
        "{}",
        w.longest_action_m()
    );
    assert!(
        (w.leg_cap_s(&cfg) - 750.0).abs() < 0.5,
        "{}",
        w.leg_cap_s(&cfg)
    );
    // A T whose arms are 1.2 m dead ends (2.4 m round trips): the configured cap stays.
    let t = Maze::from_rows(
        "t",
        &[
            "#########",
            "#.......#",
            "####.####",
            "####.####",
            "####.####",
            "####.####",
            "#########",
        ],
    )
    .expect("valid");
    let wt = World::new(&t);
    assert!(
        wt.longest_action_m() > 1.0 && wt.longest_action_m() * 100.0 < cfg.leg_cap_s,
        "{}",
        wt.longest_action_m()
    );
    assert_eq!(wt.leg_cap_s(&cfg), cfg.leg_cap_s);
}

/// Decisions on the oracle's route from each start of `m` to goal 0 by a robot without
/// the invert action (§4.2's), over the corridor-time model.
fn oracle_decisions(m: &Maze) -> Vec<usize> {
    let w = World::new(m);
    let mut ll = topo(m);
    let mut oracle = Oracle::judge(&w, &mut ll);
    oracle.drop_inverts(&w);
    w.start_states()
        .iter()
        .map(|&s| oracle.route(&w, s, GoalId(0)).len() - 1)
        .collect()
}

#[test]
fn maze1_start_3_needs_the_fewest_decisions_and_start_4_the_most() {
    // §4.2.2 on Fig. 4.4a: "the starting position three … requires the least high-level
    // decisions and the starting position four … requires the most".
    let d = oracle_decisions(&maze_file("maze1.json"));
    assert_eq!(d.len(), 4, "{d:?}");
    for i in [0, 1, 3] {
        assert!(d[2] < d[i], "start 3 not the fewest: {d:?}");
    }
    for i in [0, 1, 2] {
        assert!(d[3] > d[i], "start 4 not the most: {d:?}");
    }
}

#[test]
fn a_block_is_told_from_a_dead_end_by_experience_not_by_the_map() {
    // §4.4 without the true map: a drive that comes back through the side it left is a
    // block only where the robot's own graph has driven that corridor through before.
    let m = maze_file("maze2.json");
    let w = World::new(&m);
    let mut g = crate::ExperienceGraph::new(&w, 1.3);
    let (mut through, mut dead) = (None, None);
    for s in w.state_ids() {
        for a in 0..2 {
            match w.truth(s, a) {
                Some(t) if t.dead_end && w.returned_same_side(s, a, t.next) => {
                    dead.get_or_insert((s, a, t.next));
                }
                Some(t) if !t.dead_end && w.junction_of(s).is_some() => {
                    through.get_or_insert((s, a, t.next));
                }
                _ => {}
            }
        }
    }
    let (s, a, n) = through.expect("a corridor between junctions");
    let back = w
        .reverse(s, a)
        .map(|(d, _)| d)
        .expect("the door it would come back to");
    assert!(w.returned_same_side(s, a, back));
    assert!(
        !g.knows_through(&w, s, a),
        "nothing driven yet: taken for a dead end"
    );
    g.observe(&w, s, a, n, 10.0);
    assert!(
        g.knows_through(&w, s, a),
        "driven through once: a return is a block"
    );
    let (ds, da, dn) = dead.expect("a dead-end stub");
    g.observe(&w, ds, da, dn, 10.0);
    assert!(!g.knows_through(&w, ds, da), "a known dead end stays one");
}

/// Applies byte edits (change, insert, remove) to `bytes`.
fn mutate(bytes: &mut Vec<u8>, edits: &[(u16, u8, u8)]) {
    for &(at, byte, kind) in edits {
        let i = at as usize % (bytes.len() + 1);
        match kind {
            0 if i < bytes.len() => bytes[i] = byte,
            1 => bytes.insert(i, byte),
            _ if i < bytes.len() => {
                bytes.remove(i);
            }
            _ => {}
        }
    }
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A memory file with a few bytes changed: a clean error naming the file, or a
        /// memory whose file form loads back equal.
        #[test]
        fn mutated_memory_files_refuse_or_round_trip(
            edits in proptest::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..5),
        ) {
            let m = maze_file("maze2.json");
            let w = World::new(&m);
            let mut mem = BlockedMemory::default();
            mem.insert(&w, StateId(7), 1, &[(w.start_states()[0], 0), (StateId(3), 1)]);
            let mut bytes = mem.to_json(&w).into_bytes();
            mutate(&mut bytes, &edits);
            let text = String::from_utf8_lossy(&bytes);
            match BlockedMemory::from_json(&w, "mem.json", &text) {
                Err(e) => prop_assert!(e.to_string().contains("mem.json"), "{e}"),
                Ok(back) => {
                    let again = BlockedMemory::from_json(&w, "again.json", &back.to_json(&w));
                    prop_assert_eq!(again.ok(), Some(back));
                }
            }
        }

        /// A saved high level (Q table with paths, graph and memory in its metadata)
        /// with a few bytes changed, re-sealed or not: refused, or loaded into a trainer
        /// whose table saves and loads again.
        #[test]
        fn mutated_q_tables_refuse_or_round_trip(
            edits in proptest::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..5),
        ) {
            let t = trained(&maze_file("maze1.json"), GoalId(0), World::new(&maze_file("maze1.json")).start_states().to_vec(), 20, 1);
            let mut bytes = t.knowledge_table().to_bytes(tabular::Format::Dense);
            mutate(&mut bytes, &edits);
            // Re-seal so that the metadata parser, behind the checksum, is reached.
            if bytes.len() >= 4 {
                let n = bytes.len() - 4;
                let crc = tabular::format::crc32(&bytes[..n]);
                bytes[n..].copy_from_slice(&crc.to_le_bytes());
            }
            let Ok(table) = tabular::Table::from_bytes(&bytes) else { return Ok(()) };
            let mut t2 = Trainer::new(t.world().clone(), t.goal(), t.starts().to_vec(), TrainerConfig::default(), 2)
                .expect("trainer");
            if t2.load_knowledge(table).is_ok() {
                let saved = t2.knowledge_table();
                prop_assert!(saved.first_non_finite().is_none());
                let mut t3 = Trainer::new(t.world().clone(), t.goal(), t.starts().to_vec(), TrainerConfig::default(), 3)
                    .expect("trainer");
                let again = tabular::Table::from_bytes(&saved.to_bytes(tabular::Format::Dense)).expect("valid");
                prop_assert!(t3.load_knowledge(again).is_ok());
            }
        }
    }
}

#[test]
fn tour_and_dynamic_configs_out_of_range_are_refused_before_any_work() {
    let m = maze_file("city.json");
    let t = trained(&m, GoalId(0), World::new(&m).start_states().to_vec(), 1, 1);
    let route = vec![GoalId(0), GoalId(1)];
    let d = TourConfig::default();
    for (cfg, expect) in [
        (
            TourConfig {
                leg_cap_s: f32::NAN,
                ..d
            },
            "tour.leg_cap_s must be in (0, 86400], got NaN",
        ),
        (
            TourConfig {
                leg_cap_s: 0.0,
                ..d
            },
            "tour.leg_cap_s must be in (0, 86400], got 0",
        ),
        (
            TourConfig {
                max_decisions: 0,
                ..d
            },
            "tour.max_decisions must be in 1 ..= 100000, got 0",
        ),
        (
            TourConfig {
                max_decisions: 100_001,
                ..d
            },
            "tour.max_decisions must be in 1 ..= 100000, got 100001",
        ),
    ] {
        assert_eq!(cfg.check().expect_err("refused").to_string(), expect);
        match Tour::new(&t, route.clone(), cfg, None) {
            Err(e) => assert_eq!(e.to_string(), expect),
            Ok(_) => panic!("Tour::new accepted {cfg:?}"),
        }
    }
    d.check().expect("the default passes");

    let d = DynamicConfig::default();
    d.check().expect("the default passes");
    let too_many = crate::MAX_EPISODES + 1;
    for (cfg, field) in [
        (
            DynamicConfig {
                max_blocked_episodes: 0,
                ..d
            },
            "dynamic.max_blocked_episodes",
        ),
        (
            DynamicConfig {
                max_reopen_episodes: too_many,
                ..d
            },
            "dynamic.max_reopen_episodes",
        ),
    ] {
        let err = cfg.check().expect_err("refused").to_string();
        assert!(err.starts_with(field), "{err}");
        let mut t = trained(&m, GoalId(0), World::new(&m).start_states().to_vec(), 1, 1);
        let mut ll = topo(&m);
        let start = t.starts()[0];
        let visits: f32 = t.knowledge_table().values().iter().sum();
        let err = run_dynamic(&mut t, &mut ll, start, &[], &cfg)
            .expect_err("refused")
            .to_string();
        assert!(err.contains(field), "{err}");
        let after: f32 = t.knowledge_table().values().iter().sum();
        assert_eq!(visits, after, "no episode ran");
    }
}

/// The first decision of a city tour from a door whose trail passes a blockable corridor
/// cell well after its start: the tour (and its low level) just after that step, the trail,
/// and those cells with the time the robot first reaches each.
fn tour_with_a_stretch_ahead<L: LowLevel>(
    t: &Trainer,
    mut ll: L,
    route: &[&str],
) -> (Tour, L, Vec<crate::TrailPoint>, Vec<(Cell, f32)>) {
    let m = t.world().maze().clone();
    let route = route
        .iter()
        .map(|n| m.goal_index(n).expect("goal"))
        .collect();
    let mut tour = Tour::new(t, route, TourConfig::default(), None).expect("tour");
    ll.record_trail(true);
    for _ in 0..20 {
        let e = tour.step(&mut ll).expect("step");
        let trail = ll.take_trail();
        assert!(
            !matches!(e, TourEvent::Finished),
            "no decision with a corridor"
        );
        // From a door: a drive from a goal that meets a block drives on past the goal
        // in the simulator (the corridor-time model stops there).
        if tour
            .last_decision()
            .is_none_or(|d| t.world().junction_of(d.from).is_none())
        {
            continue;
        }
        // A straight corridor cell, not a goal's, reached after the first 30 % of the
        // decision's time.
        let end = trail.last().map_or(0.0, |p| p.t_s);
        let mut found: Vec<(Cell, f32)> = Vec::new();
        for p in &trail {
            let Some(c) = m.cell_at(p.x, p.y) else {
                continue;
            };
            let blockable = p.t_s > 0.3 * end
                && p.t_s < 0.8 * end
                && m.class(c) == maze::CellClass::Corridor
                && m.goals.iter().all(|g| g.cell != c)
                && m.with_blocked(vec![c]).is_ok();
            if blockable && found.iter().all(|f| f.0 != c) {
                found.push((c, p.t_s));
            }
        }
        if !found.is_empty() {
            return (tour, ll, trail, found);
        }
    }
    panic!("no decision drives a corridor");
}

/// The points of `trail` at or before `t_s` (the drive up to then), bit for bit (a
/// jump's NaN equal to itself).
fn trail_until(trail: &[crate::TrailPoint], t_s: f32) -> Vec<[u32; 3]> {
    trail
        .iter()
        .filter(|p| p.t_s <= t_s)
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.t_s.to_bits()])
        .collect()
}

/// Whether the robot is in `cell` at a point of `trail` after `t_s`.
fn passes_after(m: &Maze, trail: &[crate::TrailPoint], cell: Cell, t_s: f32) -> bool {
    trail
        .iter()
        .any(|p| p.t_s > t_s && m.cell_at(p.x, p.y) == Some(cell))
}

/// A block placed on the stretch the robot is driving takes effect: the decision, driven
/// again from its start with the block from that moment on, drives as before until then,
/// comes back blocked without reaching the cell, and the leg is replanned (and still
/// arrives) as for any block; the same re-drive gives the same run.
#[test]
fn a_block_placed_while_driving_is_met() {
    let t = city_trainer(1);
    let m = t.world().maze().clone();
    let run = || {
        let (mut tour, mut ll, before, cells) =
            tour_with_a_stretch_ahead(&t, topo(&m), &["home", "library"]);
        let (cell, t_cell) = cells[0];
        let at_s = t_cell / 2.0;
        let e = tour
            .redrive(&mut ll, at_s, &[cell])
            .expect("re-drive")
            .expect("a drive to re-drive");
        let after = ll.take_trail();
        (tour, ll, e, before, after, cell, at_s)
    };
    let (mut tour, mut ll, e, before, after, cell, at_s) = run();
    assert!(
        passes_after(&m, &before, cell, at_s),
        "the first drive passes {cell}"
    );
    assert!(
        matches!(e, TourEvent::Blocked { .. })
            || matches!(&e, TourEvent::LegDone(l) if l.blocked_detections == 1),
        "{e:?}"
    );
    assert!(tour.last_decision().is_some_and(|d| d.blocked));
    assert!(
        !passes_after(&m, &after, cell, at_s),
        "the re-driven robot reaches the block at {cell}"
    );
    assert_eq!(
        trail_until(&before, at_s),
        trail_until(&after, at_s),
        "the drive before the block changed"
    );
    let d = tour.last_decision().expect("decision");
    assert!(tour.blocked_memory().contains(d.from, d.action));
    let (_, _, e2, _, after2, _, _) = run();
    assert_eq!(e, e2, "one click, one run");
    assert_eq!(
        trail_until(&after, f32::MAX),
        trail_until(&after2, f32::MAX)
    );
    let r = tour.run(&mut ll).expect("the tour goes on");
    assert!(r.all_reached, "{:?}", r.legs);
}

/// Taking a block away while the robot drives towards it lets it through; an invert or a
/// tour with no decision yet re-drives nothing (the obstacles are only placed).
#[test]
fn a_block_taken_away_while_driving_lets_the_robot_through() {
    let t = city_trainer(1);
    let m = t.world().maze().clone();
    let (mut tour, mut ll, _, cells) =
        tour_with_a_stretch_ahead(&t, topo(&m), &["home", "library"]);
    let (cell, t_cell) = cells[0];
    let at_s = t_cell / 2.0;
    tour.redrive(&mut ll, 0.0, &[cell]).expect("re-drive");
    assert!(tour.last_decision().is_some_and(|d| d.blocked));
    let blocked = ll.take_trail();
    assert!(!passes_after(&m, &blocked, cell, 0.0));
    tour.redrive(&mut ll, at_s, &[]).expect("re-drive");
    assert!(tour.last_decision().is_some_and(|d| !d.blocked));
    assert!(passes_after(&m, &ll.take_trail(), cell, at_s));

    let route = ["home", "library"]
        .map(|n| m.goal_index(n).expect("goal"))
        .to_vec();
    let mut fresh = Tour::new(&t, route, TourConfig::default(), None).expect("tour");
    let mut ll = topo(&m);
    assert_eq!(fresh.redrive(&mut ll, 1.0, &[cell]).expect("nothing"), None);
}

/// The simulated E-puck re-drives exactly up to the block's time, then meets it.
#[test]
fn the_simulated_robot_meets_a_block_placed_while_it_drives() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let skills = skills::Skills::load(&root.join("web/tables")).expect("shipped tables");
    let t = city_trainer(1);
    let m = t.world().maze().clone();
    let ll = crate::SimLowLevel::new(
        &m,
        skills,
        sim::EpuckConfig::default(),
        skills::DriverConfig::default(),
        7,
    )
    .expect("sim");
    let (mut tour, mut ll, before, cells) = tour_with_a_stretch_ahead(&t, ll, &["home", "library"]);
    // A cell the robot comes back from as from a block when the block is there from the
    // decision's start (right next to a junction the simulated robot's turn can end at
    // another door of it, which is no blocked return).
    let met = cells.iter().copied().find(|&(c, _)| {
        tour.redrive(&mut ll, 0.0, &[c]).expect("re-drive");
        ll.take_trail();
        tour.last_decision().is_some_and(|d| d.blocked)
    });
    let (cell, t_cell) = met.expect("a cell on the stretch that blocks it");
    // A change from the start replaces the earlier ones: the first drive again.
    tour.redrive(&mut ll, 0.0, &[]).expect("re-drive");
    let again = ll.take_trail();
    assert_eq!(
        trail_until(&before, f32::MAX),
        trail_until(&again, f32::MAX)
    );
    let at_s = t_cell / 2.0;
    tour.redrive(&mut ll, at_s, &[cell]).expect("re-drive");
    let after = ll.take_trail();
    assert!(passes_after(&m, &before, cell, at_s));
    assert_eq!(trail_until(&before, at_s), trail_until(&after, at_s));
    assert!(
        !passes_after(&m, &after, cell, at_s),
        "the simulated robot drives into the block at {cell}"
    );
    let d = tour.last_decision().expect("decision");
    assert!(
        d.blocked,
        "{} → {:?}: block {cell} at {at_s} s not met",
        t.world().label(d.from),
        d.to.map(|n| t.world().label(n))
    );
}

/// The oracle's spread: 0 on every edge and route with one drive per edge (the
/// corridor-time model), positive with the simulated robot's five; a route's spread is the
/// root of its edges' summed variances, so it lies between the largest edge's and their
/// sum.
#[test]
fn the_oracle_keeps_the_spread_of_its_drives() {
    let m = maze_file("maze1.json");
    let w = World::new(&m);
    let mut ll = topo(&m);
    let o = Oracle::judge(&w, &mut ll);
    let mut edges = 0;
    for s in w.state_ids() {
        for a in 0..2 {
            if let Some(e) = o.edges()[s][a] {
                assert_eq!(e.count, 1);
                assert_eq!(o.edge_sd(s, a), Some(0.0));
                edges += 1;
            } else {
                assert_eq!(o.edge_sd(s, a), None);
            }
        }
    }
    assert!(edges > 10);
    for &s in w.start_states() {
        assert_eq!(o.time_sd(&w, s, GoalId(0)), Some(0.0));
    }

    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let skills = skills::Skills::load(&root.join("web/tables")).expect("shipped tables");
    let mut sim = crate::SimLowLevel::new(
        &m,
        skills,
        sim::EpuckConfig::default(),
        skills::DriverConfig::default(),
        3,
    )
    .expect("sim");
    let o = Oracle::judge(&w, &mut sim);
    let mut spread = 0;
    for s in w.state_ids() {
        for a in 0..2 {
            let (Some(e), Some(sd)) = (o.edges()[s][a], o.edge_sd(s, a)) else {
                continue;
            };
            assert!(sd.is_finite() && sd >= 0.0);
            if e.count < 2 {
                assert_eq!(sd, 0.0);
            }
            if sd > 0.0 {
                spread += 1;
            }
        }
    }
    assert!(spread > 0, "no edge of the simulated robot varies");
    for &s in w.start_states() {
        let sd = o.time_sd(&w, s, GoalId(0)).expect("a route");
        assert!(sd > 0.0, "{}: no spread", w.label(s));
        // The route's edges, followed as Oracle::route does.
        let labels = o.route(&w, s, GoalId(0));
        let mut sds = Vec::new();
        let mut at = s;
        for next in labels.iter().skip(1) {
            let a = (0..2)
                .find(|&a| o.edges()[at][a].is_some_and(|e| w.label(e.next) == next))
                .expect("an edge of the route");
            sds.push(o.edge_sd(at, a).expect("sd"));
            at = o.edges()[at][a].expect("edge").next;
        }
        let max = sds.iter().copied().fold(0.0, f32::max);
        let sum: f32 = sds.iter().sum();
        assert!(
            sd >= max - 1e-4 && sd <= sum + 1e-4,
            "{}: {sd} outside [{max}, {sum}]",
            w.label(s)
        );
    }
}
