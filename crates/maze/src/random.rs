//! Random valid mazes, for testing learners on mazes nobody tuned them on.
//!
//! Nodes sit on a lattice of pitch 3 cells (or more, [`generate_with`]), so two corridor
//! cells (or more) separate neighbours: rule 6 (a straight cell between two junctions or
//! corners) holds with a margin and no 2×2 open block can appear. A random spanning tree
//! (depth-first) links every node, then up to `w·h` extra links add loops; no node gets
//! more than three links, so junctions are T-junctions and no 4-way crossing appears.
//! The goal and four starts are placed on straight corridor cells between nodes.
//!
//! Invariant: [`generate`] returns only mazes that passed the validator, and the same
//! `(seed, w, h)` gives the same maze on every platform (PCG32 from `seed_from_u64`).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;

use crate::{Cell, CellClass, Goal, Heading, Maze, Start};

/// Node-lattice sizes [`generate`] accepts: at least 2×2 nodes, and at most as many as
/// fit in [`crate::MAX_SIDE`] cells (3 cells per node).
pub const NODES: std::ops::RangeInclusive<i32> = 2..=crate::MAX_SIDE as i32 / 3;

/// Parses a lattice size `WxH` (also `W×H`, `WXH`) with each side in [`NODES`] and not
/// 2×2 — a 2×2 lattice has no node with three neighbours, hence no T-junction, and no
/// seed gives a maze. The one parser of every command's size flag.
pub fn parse_nodes(s: &str) -> Result<(i32, i32), String> {
    let bad = || {
        format!(
            "{s:?}: expected WxH lattice nodes, each side in {}..={} (but not 2x2, which has no T-junction)",
            NODES.start(),
            NODES.end()
        )
    };
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let side = |t: &str| t.trim().parse::<i32>().ok().filter(|n| NODES.contains(n));
    match (side(w), side(h)) {
        (Some(w), Some(h)) if (w, h) != (2, 2) => Ok((w, h)),
        _ => Err(bad()),
    }
}

/// Lattice pitches [`generate_with`] accepts (cells from one node to the next).
pub const PITCHES: std::ops::RangeInclusive<i32> = 3..=10;

/// A random valid maze of `w × h` lattice nodes (`3w` × `3h` cells with the border), one goal named `goal` and four starts, or `None` when this seed's draw has
/// fewer than two junctions or six straight corridor cells (try the next seed) or when
/// `w`/`h` lie outside [`NODES`].
pub fn generate(seed: u64, w: i32, h: i32) -> Option<Maze> {
    generate_with(seed, w, h, 3)
}

/// [`generate`] with `pitch` cells from node to node (`pitch − 1` corridor cells between
/// neighbouring nodes), `pitch` in [`PITCHES`] and `pitch · w`, `pitch · h` at most
/// [`crate::MAX_SIDE`]. The same seed draws the same links at every pitch.
pub fn generate_with(seed: u64, w: i32, h: i32, pitch: i32) -> Option<Maze> {
    if w < 2
        || h < 2
        || !PITCHES.contains(&pitch)
        || pitch * w > crate::MAX_SIDE as i32
        || pitch * h > crate::MAX_SIDE as i32
    {
        return None;
    }
    let mut rng = Pcg32::seed_from_u64(seed);
    let id = |i: i32, j: i32| (j * w + i) as usize;
    let mut deg = vec![0u8; (w * h) as usize];
    let mut links: Vec<((i32, i32), (i32, i32))> = Vec::new();
    let mut seen = vec![false; (w * h) as usize];
    let mut stack = vec![(0, 0)];
    seen[0] = true;
    let mut nb: Vec<(i32, i32)> = Vec::with_capacity(4);
    while let Some(&(i, j)) = stack.last() {
        nb.clear();
        if deg[id(i, j)] < 3 {
            nb.extend(
                [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .map(|(di, dj)| (i + di, j + dj))
                    .filter(|&(a, b)| a >= 0 && b >= 0 && a < w && b < h && !seen[id(a, b)]),
            );
        }
        if nb.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = nb[rng.random_range(0..nb.len())];
        seen[id(a, b)] = true;
        deg[id(i, j)] += 1;
        deg[id(a, b)] += 1;
        links.push(((i, j), (a, b)));
        stack.push((a, b));
    }
    if seen.iter().any(|s| !s) {
        return None;
    }
    for _ in 0..(w * h) {
        let (i, j) = (rng.random_range(0..w), rng.random_range(0..h));
        let (di, dj) = if rng.random_bool(0.5) { (1, 0) } else { (0, 1) };
        let (a, b) = (i + di, j + dj);
        if a >= w || b >= h || deg[id(i, j)] >= 3 || deg[id(a, b)] >= 3 {
            continue;
        }
        if links
            .iter()
            .any(|&l| l == ((i, j), (a, b)) || l == ((a, b), (i, j)))
        {
            continue;
        }
        deg[id(i, j)] += 1;
        deg[id(a, b)] += 1;
        links.push(((i, j), (a, b)));
    }

    let (cols, rows) = (pitch * w - pitch + 3, pitch * h - pitch + 3);
    let node = |i: i32, j: i32| (i * pitch + 1, j * pitch + 1);
    let mut grid = vec![vec!['#'; cols as usize]; rows as usize];
    let mut between = Vec::new();
    for &((i, j), (a, b)) in &links {
        let (x0, y0) = node(i, j);
        let (x1, y1) = node(a, b);
        for t in 0..=pitch {
            let (x, y) = (x0 + (x1 - x0) * t / pitch, y0 + (y1 - y0) * t / pitch);
            grid[y as usize][x as usize] = '.';
            if t > 0 && t < pitch {
                between.push((
                    Cell::new(x, y),
                    if y0 == y1 { Heading::E } else { Heading::N },
                ));
            }
        }
    }
    let rows_s: Vec<String> = grid.iter().map(|r| r.iter().collect()).collect();
    let refs: Vec<&str> = rows_s.iter().map(String::as_str).collect();
    let name = if pitch == 3 {
        format!("random-{w}x{h}-{seed}")
    } else {
        format!("random-{w}x{h}p{pitch}-{seed}")
    };
    let m = Maze::from_rows(&name, &refs).ok()?;
    let straight: Vec<(Cell, Heading)> = between
        .into_iter()
        .filter(|&(c, _)| m.class(c) == CellClass::Corridor)
        .collect();
    if straight.len() < 6 || m.topology().junctions().len() < 2 {
        return None;
    }
    let (goal, _) = straight[rng.random_range(0..straight.len())];
    let m = m
        .with_goals(vec![Goal {
            name: "goal".into(),
            cell: goal,
        }])
        .ok()?;
    let mut starts: Vec<Start> = Vec::with_capacity(4);
    while starts.len() < 4 {
        let (c, h) = straight[rng.random_range(0..straight.len())];
        if c != goal && starts.iter().all(|s| s.cell != c) {
            let heading = if rng.random_bool(0.5) {
                h
            } else {
                h.opposite()
            };
            starts.push(Start { cell: c, heading });
        }
    }
    let mut m = m.with_starts(starts).ok()?;
    m.description =
        format!("random maze of {w}×{h} lattice nodes, pitch {pitch}, seed {seed} (maze::random)");
    Some(m)
}

/// The first valid maze of [`generate_with`] at `seed`, `seed + 1`, … (at most 1 000 tries),
/// with the seed that produced it.
pub fn generate_from(seed: u64, w: i32, h: i32, pitch: i32) -> Option<(u64, Maze)> {
    (seed..seed.saturating_add(1000)).find_map(|s| generate_with(s, w, h, pitch).map(|m| (s, m)))
}
