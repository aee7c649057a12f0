//! Tests of the table, the selectors, the learners and the file format. Known optima
//! (Q*, ρ*) are computed here from the MDP itself (value iteration, cycle enumeration),
//! never copied from a learner's output.

#![allow(clippy::needless_range_loop)]

use crate::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

// ---------------------------------------------------------------- table basics

#[test]
fn best_action_breaks_ties_toward_lowest_index() {
    #[track_caller]
    fn check(row: &[f32], best: usize, max: f32) {
        let mut t = Table::new(1, row.len());
        t.row_mut(0).copy_from_slice(row);
        assert_eq!(t.best_action(0), best, "row {row:?}");
        assert_eq!(t.max(0), max, "row {row:?}");
    }
    check(&[0.0, 0.0, 0.0], 0, 0.0);
    check(&[1.0, 3.0, 3.0], 1, 3.0);
    check(&[-5.0, -4.0, -4.5], 1, -4.0);
    check(&[f32::NAN, 2.0, 1.0], 1, 2.0);
    check(
        &[f32::NEG_INFINITY, f32::NEG_INFINITY],
        0,
        f32::NEG_INFINITY,
    );
}

#[test]
fn writes_mark_states_touched() {
    let mut t = Table::filled(130, 3, -1.0);
    assert_eq!(t.touched_count(), 0);
    t.set(129, 2, 4.0);
    t.row_mut(64)[0] = 1.0;
    t.mark_touched(0);
    t.mark_touched(0);
    t.set(129, 1, 4.0);
    assert_eq!(t.touched_count(), 3);
    assert_eq!(t.touched_states().collect::<Vec<_>>(), vec![0, 64, 129]);
    assert!(!t.is_touched(1));
    assert_eq!(t.get(1, 1), -1.0);
    assert_eq!(t.row(129), &[-1.0, 4.0, 4.0]);
}

// ---------------------------------------------------------------- selection

#[test]
fn greedy_selection_is_the_best_action_and_not_exploratory() {
    let mut t = Table::new(2, 4);
    t.row_mut(1).copy_from_slice(&[1.0, 7.0, 7.0, -2.0]);
    let mut rng = Pcg32::seed_from_u64(1);
    for s in 0..2 {
        let c = select(&t, s, Selection::Greedy, &mut rng);
        assert_eq!(
            c,
            Choice {
                action: t.best_action(s),
                exploratory: false
            }
        );
    }
}

#[test]
fn epsilon_greedy_frequencies_and_exploratory_flag() {
    let mut t = Table::new(1, 4);
    t.row_mut(0).copy_from_slice(&[0.0, 5.0, 1.0, 5.0]);
    let eps = 0.3;
    let n = 200_000;
    let mut rng = Pcg32::seed_from_u64(7);
    let mut counts = [0usize; 4];
    for _ in 0..n {
        let c = select(&t, 0, Selection::EpsilonGreedy { epsilon: eps }, &mut rng);
        counts[c.action] += 1;
        // Actions 1 and 3 share the maximum: neither is exploratory.
        assert_eq!(c.exploratory, c.action == 0 || c.action == 2);
    }
    let expect = [eps / 4.0, 1.0 - eps + eps / 4.0, eps / 4.0, eps / 4.0];
    for a in 0..4 {
        let f = counts[a] as f32 / n as f32;
        assert!(
            (f - expect[a]).abs() < 0.005,
            "action {a}: {f} vs {}",
            expect[a]
        );
    }
}

#[test]
fn softmax_matches_eq_2_6() {
    #[track_caller]
    fn check(row: &[f32], temperature: f32) {
        let mut t = Table::new(1, row.len());
        t.row_mut(0).copy_from_slice(row);
        // Eq. 2.6 with numerator and denominator both divided by e^(max/τ).
        let m = row.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
        let e = |q: f32| ((q as f64 - m) / temperature as f64).exp();
        let z: f64 = row.iter().map(|&q| e(q)).sum();
        let exact: Vec<f64> = row.iter().map(|&q| e(q) / z).collect();
        let mut p = vec![0.0; row.len()];
        softmax_probabilities(&t, 0, temperature, &mut p);
        for a in 0..row.len() {
            assert!(
                (p[a] as f64 - exact[a]).abs() < 1e-6,
                "{row:?} τ={temperature}"
            );
        }
        let n = 100_000;
        let mut rng = Pcg32::seed_from_u64(11);
        let mut counts = vec![0usize; row.len()];
        for _ in 0..n {
            counts[select(&t, 0, Selection::Softmax { temperature }, &mut rng).action] += 1;
        }
        for a in 0..row.len() {
            let f = counts[a] as f64 / n as f64;
            assert!(
                (f - exact[a]).abs() < 0.01,
                "{row:?} τ={temperature} a={a}: {f} vs {}",
                exact[a]
            );
        }
    }
    check(&[0.0, 0.0, 0.0], 1.0);
    check(&[1.0, 2.0, 3.0], 1.0);
    check(&[1.0, 2.0, 3.0], 0.5);
    check(&[10_000.0, 10_001.0], 2.0); // R-learning magnitudes must not overflow
    check(&[-3.0, 0.0, 4.0, 1.0], 10.0);
}

// ---------------------------------------------------------------- learners

#[test]
fn single_backups_follow_the_equations() {
    let mut t = Table::new(2, 2);
    t.set(0, 1, 2.0);
    t.row_mut(1).copy_from_slice(&[1.0, 5.0]);
    let (alpha, gamma, r) = (0.5f32, 0.9f32, 1.0f32);

    let mut q = t.clone();
    let td = QLearning { alpha, gamma }.update(&mut q, 0, 1, r, Some(1));
    assert_eq!(td, r + gamma * 5.0 - 2.0);
    assert!((q.get(0, 1) - (2.0 + alpha * td)).abs() < 1e-6);
    let mut q = t.clone();
    QLearning { alpha, gamma }.update(&mut q, 0, 1, r, None);
    assert!((q.get(0, 1) - (2.0 + alpha * (r - 2.0))).abs() < 1e-6);

    let mut s = t.clone();
    let td = Sarsa { alpha, gamma }.update(&mut s, 0, 1, r, Some((1, 0)));
    assert!((td - (r + gamma * 1.0 - 2.0)).abs() < 1e-6);
    assert!((s.get(0, 1) - (2.0 + alpha * td)).abs() < 1e-6);

    // R-learning: both maxima before the update; ρ only on greedy steps.
    let (alpha, beta, rho) = (0.25f32, 0.1f32, 0.5f32);
    for exploratory in [false, true] {
        let mut rt = t.clone();
        let mut rl = RLearning { alpha, beta, rho };
        rl.update(&mut rt, 0, 1, r, 1, exploratory);
        let expect_r = 2.0 * (1.0 - alpha) + alpha * (r - rho + 5.0);
        assert!((rt.get(0, 1) - expect_r).abs() < 1e-6);
        let expect_rho = if exploratory {
            rho
        } else {
            rho * (1.0 - beta) + beta * (r + 5.0 - 2.0)
        };
        assert!(
            (rl.rho - expect_rho).abs() < 1e-6,
            "exploratory={exploratory}"
        );
    }
}

/// A chain of `N` states; action 0 moves left (bumping at state 0 costs −2 and stays),
/// action 1 moves right; every move costs −1, and moving right from the last state
/// reaches the terminal goal with +10.
const CHAIN: usize = 6;

fn chain_step(s: usize, a: usize) -> (f32, Option<usize>) {
    match (s, a) {
        (0, 0) => (-2.0, Some(0)),
        (s, 0) => (-1.0, Some(s - 1)),
        (s, _) if s + 1 == CHAIN => (10.0, None),
        (s, _) => (-1.0, Some(s + 1)),
    }
}

#[test]
fn q_learning_reaches_q_star_of_a_chain_within_one_percent() {
    let gamma = 0.9f32;
    // Q* by value iteration on the model.
    let mut q_star = [[0.0f64; 2]; CHAIN];
    for _ in 0..10_000 {
        let mut next = q_star;
        for s in 0..CHAIN {
            for a in 0..2 {
                let (r, y) = chain_step(s, a);
                let future = y.map_or(0.0, |y| q_star[y][0].max(q_star[y][1]));
                next[s][a] = r as f64 + gamma as f64 * future;
            }
        }
        q_star = next;
    }
    // Q-learning from a uniformly random behaviour policy (it is off-policy).
    let mut t = Table::new(CHAIN, 2);
    let learner = QLearning { alpha: 0.3, gamma };
    let mut rng = Pcg32::seed_from_u64(3);
    for _ in 0..3_000 {
        let mut s = rng.random_range(0..CHAIN);
        for _ in 0..200 {
            let a = select(&t, s, Selection::EpsilonGreedy { epsilon: 1.0 }, &mut rng).action;
            let (r, y) = chain_step(s, a);
            learner.update(&mut t, s, a, r, y);
            match y {
                Some(y) => s = y,
                None => break,
            }
        }
    }
    for s in 0..CHAIN {
        for a in 0..2 {
            let want = q_star[s][a];
            let got = t.get(s, a) as f64;
            assert!(
                (got - want).abs() <= 0.01 * want.abs(),
                "Q({s},{a}) = {got}, Q* = {want}"
            );
        }
    }
}

/// A continuing deterministic MDP on 5 states: action 0 advances round the ring,
/// action 1 jumps; rewards depend on state and action.
const RING: usize = 5;
const ADVANCE_REWARD: [f32; RING] = [1.0, 0.0, 4.0, -1.0, 2.0];
const JUMP_TO: [usize; RING] = [2, 1, 0, 0, 2];
const JUMP_REWARD: [f32; RING] = [0.5, 0.8, 3.0, 0.0, 1.0];

fn ring_step(x: usize, a: usize) -> (f32, usize) {
    if a == 0 {
        (ADVANCE_REWARD[x], (x + 1) % RING)
    } else {
        (JUMP_REWARD[x], JUMP_TO[x])
    }
}

/// ρ* of a deterministic MDP: the best mean reward of a cycle reachable under any
/// stationary deterministic policy (all 2^5 policies, all start states).
fn ring_rho_star() -> f64 {
    let mut best = f64::NEG_INFINITY;
    for policy in 0..(1u32 << RING) {
        for start in 0..RING {
            let mut seen = [usize::MAX; RING];
            let mut path = Vec::new();
            let mut x = start;
            while seen[x] == usize::MAX {
                seen[x] = path.len();
                let a = ((policy >> x) & 1) as usize;
                let (r, y) = ring_step(x, a);
                path.push(r as f64);
                x = y;
            }
            let cycle = &path[seen[x]..];
            best = best.max(cycle.iter().sum::<f64>() / cycle.len() as f64);
        }
    }
    best
}

#[test]
fn r_learning_estimates_rho_star_within_two_percent() {
    let rho_star = ring_rho_star();
    let mut t = Table::new(RING, 2);
    let mut learner = RLearning {
        alpha: 0.1,
        beta: 0.01,
        rho: 0.0,
    };
    let mut rng = Pcg32::seed_from_u64(5);
    let mut x = 0;
    for _ in 0..300_000 {
        let c = select(&t, x, Selection::EpsilonGreedy { epsilon: 0.2 }, &mut rng);
        let (r, y) = ring_step(x, c.action);
        learner.update(&mut t, x, c.action, r, y, c.exploratory);
        x = y;
    }
    let rho = learner.rho as f64;
    assert!(
        (rho - rho_star).abs() <= 0.02 * rho_star.abs(),
        "ρ = {rho}, ρ* = {rho_star}"
    );
}

// ---------------------------------------------------------------- file format

fn sample_table() -> Table {
    let mut t = Table::filled(37, 5, -7.5);
    let mut rng = Pcg32::seed_from_u64(9);
    for _ in 0..40 {
        let s = rng.random_range(0..37);
        let a = rng.random_range(0..5);
        t.set(s, a, rng.random::<f32>() * 2000.0 - 1000.0);
    }
    t.set(3, 0, f32::MAX);
    t.set(3, 1, -0.0);
    t.set(3, 2, f32::MIN);
    t.set(3, 3, f32::MIN_POSITIVE / 2.0); // subnormal
    t.set_meta("name", "forward");
    t.set_meta("rho", format!("{}", 12.345f32));
    t.set_meta("note", "ünïcødé; a=b");
    t
}

/// Bit-for-bit equality (NaN-aware), including touched states and metadata.
#[track_caller]
fn assert_identical(a: &Table, b: &Table) {
    assert_eq!((a.states(), a.actions()), (b.states(), b.actions()));
    assert_eq!(a.fill().to_bits(), b.fill().to_bits());
    let bits = |t: &Table| t.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a), bits(b));
    assert_eq!(
        a.touched_states().collect::<Vec<_>>(),
        b.touched_states().collect::<Vec<_>>()
    );
    assert_eq!(a.touched_count(), b.touched_count());
    assert_eq!(a.meta(), b.meta());
}

#[test]
fn table_files_round_trip_exactly() {
    let tables = [sample_table(), Table::new(0, 0), Table::new(46_656, 9), {
        let mut t = Table::new(46_656, 9);
        for s in (0..46_656).step_by(97) {
            t.row_mut(s).copy_from_slice(&[s as f32 * 0.25; 9]);
        }
        t
    }];
    for t in &tables {
        for format in [Format::Dense, Format::Sparse] {
            let bytes = t.to_bytes(format);
            let back = Table::from_bytes(&bytes).expect("round trip");
            assert_identical(t, &back);
            let mut written = Vec::new();
            t.write(&mut written, format).expect("write to a Vec");
            assert_eq!(written, bytes);
            // Re-encoding the loaded table gives the same bytes.
            assert_eq!(back.to_bytes(format), bytes);
        }
        assert!(t.to_bytes(Format::Sparse).len() <= t.to_bytes(Format::Dense).len());
    }
    let sparse = tables[3].to_bytes(Format::Sparse).len();
    let dense = tables[3].to_bytes(Format::Dense).len();
    assert!(sparse * 50 < dense, "sparse {sparse} B vs dense {dense} B");
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn table_files_round_trip_through_the_file_system() {
    let dir = std::env::temp_dir().join(format!("tabular-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("t.tab");
    let t = sample_table();
    t.write_file(&path, Format::Sparse).expect("write");
    assert_identical(&t, &Table::read_file(&path).expect("read"));
    assert_eq!(
        files::temporaries_in(&dir),
        Vec::<std::path::PathBuf>::new()
    );
    let err = Table::read_file_expecting(&path, 37, 4).expect_err("wrong actions");
    let msg = err.to_string();
    assert!(msg.contains("t.tab") && msg.contains("actions"), "{msg}");
    let err = Table::read_file(dir.join("missing.tab")).expect_err("missing file");
    assert!(err.to_string().contains("missing.tab"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_truncation_is_refused_with_an_offset() {
    for format in [Format::Dense, Format::Sparse] {
        let bytes = sample_table().to_bytes(format);
        for len in 0..bytes.len() {
            match Table::from_bytes(&bytes[..len]) {
                Err(e @ TableError::Truncated { .. }) => {
                    let msg = e.to_string();
                    assert!(msg.contains(&format!("ends at byte {len}")), "{msg}");
                }
                other => panic!("{format:?} cut at {len}: {other:?}"),
            }
        }
    }
}

#[test]
fn every_single_bit_flip_is_refused() {
    for format in [Format::Dense, Format::Sparse] {
        let bytes = sample_table().to_bytes(format);
        let mut copy = bytes.clone();
        for i in 0..bytes.len() {
            for bit in 0..8 {
                copy[i] ^= 1 << bit;
                let result = Table::from_bytes(&copy);
                assert!(
                    result.is_err(),
                    "{format:?}: flipping bit {bit} of byte {i} was accepted"
                );
                copy[i] ^= 1 << bit;
            }
        }
    }
}

/// Re-seals a hand-edited file with a correct checksum, so that the content checks
/// behind the checksum can be exercised.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 4;
    let crc = format::crc32(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn refusals_name_the_field_or_offset() {
    #[track_caller]
    fn check(format: Format, edit: impl Fn(&mut Vec<u8>), expect: &str) {
        let t = {
            let mut t = Table::new(10, 2);
            t.set(2, 0, 1.0);
            t.set(7, 1, 2.0);
            t.set_meta("k", "v");
            t
        };
        let mut bytes = t.to_bytes(format);
        edit(&mut bytes);
        let err = Table::from_bytes(&bytes).expect_err(expect);
        let msg = err.to_string();
        assert!(msg.contains(expect), "expected {expect:?} in {msg:?}");
    }
    use Format::*;
    // Header 0..32; metadata 4 + 4 + 1 + 4 + 1 = 14 bytes (32..46); bitset 46..48;
    // values 48..128; checksum 128..132.
    check(Dense, |b| b[0] = b'X', "bad magic number at byte offset 0");
    check(Dense, |b| b[8] = 2, "version 2 at byte offset 8");
    check(Dense, |b| b[10] = 7, "format byte at byte offset 10");
    check(Dense, |b| b[11] = 1, "reserved byte at byte offset 11");
    check(
        Dense,
        |b| b[24] = 11,
        "touched-states field at byte offset 24",
    );
    check(
        Dense,
        |b| b[28] = 2,
        "metadata length field at byte offset 28",
    );
    check(
        Dense,
        |b| b[16] = 3,
        "ends at byte 132, inside the values starting at byte offset 48",
    ); // actions 3: file too short
    check(
        Dense,
        |b| b.push(0),
        "trailing bytes starting at byte offset 132",
    );
    check(Dense, |b| b[60] ^= 1, "checksum mismatch");
    check(Dense, |b| b[60] ^= 1, "at byte offset 128");
    check(
        Dense,
        |b| b.truncate(20),
        "inside the fill value starting at byte offset 20",
    );
    check(Dense, |b| b.truncate(0), "inside the magic number");
    check(
        Dense,
        |b| b.truncate(40),
        "inside the metadata section starting at byte offset 32",
    );
    check(
        Dense,
        |b| b.truncate(129),
        "inside the checksum starting at byte offset 128",
    );
    check(
        Dense,
        |b| b.truncate(47),
        "inside the touched bitset starting at byte offset 46",
    );
    check(
        Dense,
        |b| {
            b[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
            b[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
        },
        "states field at byte offset 12",
    );
    // Content checks behind a valid checksum.
    check(
        Dense,
        |b| {
            b[46] |= 1;
            reseal(b)
        },
        "touched-states field at byte offset 24",
    );
    check(
        Dense,
        |b| {
            b[47] |= 0x80;
            reseal(b)
        },
        "touched bitset at byte offset 47",
    );
    check(
        Dense,
        |b| {
            b[48] = 0x3f;
            reseal(b)
        },
        "values at byte offset 48",
    );
    check(
        Dense,
        |b| {
            b[45] = 0xff;
            reseal(b)
        },
        "metadata value at byte offset 45: not valid UTF-8",
    );
    check(
        Dense,
        |b| {
            b[44] = 0xff;
            reseal(b)
        },
        "metadata value at byte offset 41",
    );
    check(
        Dense,
        |b| {
            b[36] = 9;
            reseal(b)
        },
        "metadata key at byte offset 36",
    );
    let nan = |at: usize| {
        move |b: &mut Vec<u8>| {
            b[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
            reseal(b)
        }
    };
    check(
        Dense,
        nan(48 + 4 * 5),
        "values at byte offset 68: state 2 action 1 is NaN, not a finite number",
    );
    check(
        Dense,
        |b| {
            b[20..24].copy_from_slice(&f32::NEG_INFINITY.to_le_bytes());
            reseal(b)
        },
        "fill value at byte offset 20: -inf is not a finite number",
    );
    check(
        Sparse,
        nan(50),
        "values at byte offset 50: state 2 action 0 is NaN",
    );
    // Sparse rows start at 46: (state u32, 2 × f32) per touched state.
    check(
        Sparse,
        |b| {
            b[46] = 10;
            reseal(b)
        },
        "sparse state index at byte offset 46",
    );
    check(
        Sparse,
        |b| {
            b[58] = 2;
            reseal(b)
        },
        "does not follow state 2",
    );
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_table_holding_nan_or_infinity_is_not_written() {
    let dir = std::env::temp_dir().join(format!("tabular-nan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("forward.table");
    let good = sample_table();
    good.write_file(&path, Format::Sparse).expect("write");
    for bad in [f32::NAN, f32::INFINITY] {
        let mut t = sample_table();
        t.set(5, 4, bad);
        let err = t.write_file(&path, Format::Sparse).expect_err("refused");
        let msg = err.to_string();
        assert!(
            msg.contains("state 5 action 4") && msg.contains("forward.table"),
            "{msg}"
        );
        let mut t = Table::filled(3, 2, bad);
        t.set(0, 0, 1.0);
        assert!(t.write_file(&path, Format::Sparse).is_err());
    }
    // The previous file is intact and no temporary is left.
    assert_identical(&good, &Table::read_file(&path).expect("read"));
    assert_eq!(
        files::temporaries_in(&dir),
        Vec::<std::path::PathBuf>::new()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dimension_mismatch_names_the_field() {
    let bytes = Table::new(10, 2).to_bytes(Format::Sparse);
    #[track_caller]
    fn check(bytes: &[u8], states: usize, actions: usize, expect: Option<&str>) {
        let result = Table::from_bytes_expecting(bytes, states, actions);
        match expect {
            None => assert!(result.is_ok()),
            Some(e) => {
                let msg = result.expect_err(e).to_string();
                assert!(msg.contains(e), "{msg}");
            }
        }
    }
    check(&bytes, 10, 2, None);
    check(&bytes, 11, 2, Some("expected 11 states, the file has 10"));
    check(&bytes, 10, 9, Some("expected 9 actions, the file has 2"));
}

#[test]
fn random_garbage_never_panics() {
    let mut rng = Pcg32::seed_from_u64(13);
    let good = sample_table().to_bytes(Format::Sparse);
    for _ in 0..2_000 {
        let mut b = good.clone();
        for _ in 0..rng.random_range(1..6) {
            let i = rng.random_range(0..b.len());
            b[i] = rng.random();
        }
        b.truncate(rng.random_range(0..=b.len()));
        let _ = Table::from_bytes(&b);
        let mut junk = vec![0u8; rng.random_range(0..200)];
        rng.fill(&mut junk[..]);
        let _ = Table::from_bytes(&junk);
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A valid table file with a few bytes changed, inserted or removed (and the
        /// checksum sometimes re-sealed, to reach the content checks): either a refusal,
        /// or a table whose file form loads back identical.
        #[test]
        fn mutated_table_files_refuse_or_round_trip(
            dense in any::<bool>(),
            edits in proptest::collection::vec((any::<u16>(), any::<u8>(), 0u8..3), 1..6),
            seal in any::<bool>(),
        ) {
            let format = if dense { Format::Dense } else { Format::Sparse };
            let mut bytes = sample_table().to_bytes(format);
            for (at, byte, kind) in edits {
                let i = at as usize % (bytes.len() + 1);
                match kind {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i, byte),
                    _ if i < bytes.len() => { bytes.remove(i); }
                    _ => {}
                }
            }
            if seal && bytes.len() >= 4 {
                reseal(&mut bytes);
            }
            if let Ok(t) = Table::from_bytes(&bytes) {
                prop_assert!(t.first_non_finite().is_none());
                for f in [Format::Dense, Format::Sparse] {
                    let again = Table::from_bytes(&t.to_bytes(f));
                    prop_assert!(again.is_ok(), "{:?}", again.err());
                    assert_identical(&t, &again.expect("checked"));
                }
            }
        }
    }
}
