//! The physical world as the simulator sees it: wall segments, bucketed per grid cell.
//!
//! Every open cell gets, once at construction, the list of wall segments that a sensor
//! ray from anywhere inside the cell can reach, sorted by distance to the cell so that
//! the first few — those the body can touch during one physics sub-step — double as the
//! collision list. The lists are stored flat (one `Vec<Segment>` plus a range per
//! cell), so a step touches a handful of segments and allocates nothing. Rays are cast
//! with parry2d; body overlap is a point–segment distance.

use parry2d::math::Vector;
use parry2d::query::{Ray, RayCast};
use parry2d::shape::Segment;

/// A cell's slice of the flat segment list.
#[derive(Clone, Copy, Debug, Default)]
struct CellRange {
    /// First segment of the cell in `Walls::segs`.
    start: u32,
    /// How many of them the body can touch from inside the cell (collision list).
    near: u32,
    /// How many in all (ray list).
    len: u32,
}

/// Wall segments of a grid world, bucketed per cell (see the module doc).
#[derive(Clone, Debug)]
pub struct Walls {
    cols: i32,
    rows: i32,
    cell_size: f32,
    /// Row-major (`row * cols + col`, row 0 the north line): is the cell solid?
    solid: Vec<bool>,
    /// Per-cell copies of the reachable segments, concatenated.
    segs: Vec<Segment>,
    /// Per cell, row-major.
    cells: Vec<CellRange>,
    /// Every wall once, as given.
    all: Vec<Segment>,
    /// `xb[k]`: the smallest `x` whose column, `floor(x / cell_size)`, is at least `k`
    /// (`k = 0 ..= cols`), so column `c` holds exactly the `x` in `[xb[c], xb[c + 1])`.
    xb: Vec<f32>,
    /// The same for `y` and the grid lines counted from the south (`k = 0 ..= rows`).
    yb: Vec<f32>,
}

/// What [`Walls::crossing`] decided about a ray and a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Crossing {
    /// parry would report a hit at this distance.
    Hit(f32),
    /// parry would report no hit.
    Miss,
    /// Near-parallel or degenerate: parry itself must decide.
    AskParry,
}

/// Where [`Walls::locate`] found a point: the open cell (row-major index) or none, and
/// the box `[x0, x1) × [y0, y1)` of coordinates the same lookup maps to the same answer
/// (empty when there is no cell: such points are always looked up again).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Located {
    idx: Option<usize>,
    x0: f32,
    x1: f32,
    y0: f32,
    y1: f32,
}

/// The smallest non-negative `f32` `v` with `floor(v / cell) >= k` (bisection over the
/// ordered bit patterns of non-negative floats; the predicate grows with `v` because
/// rounded division and floor do). `k = 0` gives 0.
fn grid_line(k: i32, cell: f32) -> f32 {
    if k <= 0 {
        return 0.0;
    }
    let reaches = |bits: u32| libm::floorf(f32::from_bits(bits) / cell) >= k as f32;
    let (mut lo, mut hi) = (0u32, f32::MAX.to_bits());
    if !reaches(hi) {
        return f32::INFINITY;
    }
    // Invariant: !reaches(lo), reaches(hi).
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if reaches(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    f32::from_bits(hi)
}

/// Metres by which [`Walls::surely_missed`] wants a wall clear of a ray before it skips
/// the exact cast: far above f32 rounding at maze scale (~1e-7 m), far below a sensor's
/// resolution.
const MISS_MARGIN: f32 = 1e-4;

/// Squared distance from `p` to the segment `a`–`b`.
#[inline]
pub(crate) fn dist2_point_segment(p: Vector, a: Vector, b: Vector) -> f32 {
    let ab = b - a;
    let ap = p - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        (ap.dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap - ab * t).length_squared()
}

/// Distance from the segment `a`–`b` to the axis-aligned rectangle `[lo, hi]` (0 when
/// they intersect).
fn dist_segment_rect(a: Vector, b: Vector, lo: Vector, hi: Vector) -> f32 {
    if segment_hits_rect(a, b, lo, hi) {
        return 0.0;
    }
    let clamp = |p: Vector| p.clamp(lo, hi);
    let corners = [lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)];
    let mut d2 = (a - clamp(a))
        .length_squared()
        .min((b - clamp(b)).length_squared());
    for c in corners {
        d2 = d2.min(dist2_point_segment(c, a, b));
    }
    d2.sqrt()
}

/// Does the segment `a`–`b` meet the rectangle `[lo, hi]`? (Liang–Barsky clipping.)
fn segment_hits_rect(a: Vector, b: Vector, lo: Vector, hi: Vector) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d.x, a.x - lo.x),
        (d.x, hi.x - a.x),
        (-d.y, a.y - lo.y),
        (d.y, hi.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

impl Walls {
    /// Buckets `segments` over a `cols × rows` grid of `cell_size` cells whose solidity
    /// is `solid` (row-major, row 0 north). A cell's ray list holds the segments within
    /// `ray_reach` of it, its collision list those within `body_reach`. Solid cells get
    /// empty lists (the body centre never enters one).
    pub fn new(
        cols: i32,
        rows: i32,
        cell_size: f32,
        solid: Vec<bool>,
        segments: &[(Vector, Vector)],
        ray_reach: f32,
        body_reach: f32,
    ) -> Walls {
        let cols = cols.max(0);
        let rows = rows.max(0);
        let n = (cols as usize) * (rows as usize);
        let mut solid = solid;
        solid.resize(n, true);
        let all: Vec<Segment> = segments.iter().map(|&(a, b)| Segment::new(a, b)).collect();
        let reach = ray_reach.max(body_reach);
        let mut segs = Vec::new();
        let mut cells = vec![CellRange::default(); n];
        let mut near: Vec<(f32, usize)> = Vec::new();
        for row in 0..rows {
            for col in 0..cols {
                let idx = (row * cols + col) as usize;
                if solid[idx] {
                    continue;
                }
                let lo = Vector::new(col as f32 * cell_size, (rows - 1 - row) as f32 * cell_size);
                let hi = lo + Vector::splat(cell_size);
                near.clear();
                for (i, s) in all.iter().enumerate() {
                    let d = dist_segment_rect(s.a, s.b, lo, hi);
                    if d <= reach {
                        near.push((d, i));
                    }
                }
                near.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                let start = segs.len() as u32;
                let n_near = near.iter().filter(|(d, _)| *d <= body_reach).count() as u32;
                segs.extend(near.iter().map(|&(_, i)| all[i]));
                cells[idx] = CellRange {
                    start,
                    near: n_near,
                    len: near.len() as u32,
                };
            }
        }
        let xb = (0..=cols).map(|k| grid_line(k, cell_size)).collect();
        let yb = (0..=rows).map(|k| grid_line(k, cell_size)).collect();
        Walls {
            cols,
            rows,
            cell_size,
            solid,
            segs,
            cells,
            all,
            xb,
            yb,
        }
    }

    /// Every wall segment once.
    pub fn segments(&self) -> &[Segment] {
        &self.all
    }

    /// The row-major index of the open cell holding `(x, y)`, or `None` outside the
    /// grid or in a solid cell.
    #[inline]
    fn open_cell_index(&self, x: f32, y: f32) -> Option<usize> {
        let fc = libm::floorf(x / self.cell_size);
        let fr = libm::floorf(y / self.cell_size);
        if !(fc >= 0.0 && fc < self.cols as f32 && fr >= 0.0 && fr < self.rows as f32) {
            return None;
        }
        let col = fc as i32;
        let row = self.rows - 1 - fr as i32;
        let idx = (row * self.cols + col) as usize;
        (!self.solid[idx]).then_some(idx)
    }

    /// The open cell holding `(x, y)` as [`Walls::open_cell_index`] finds it, with the
    /// box of points that have the same answer.
    pub(crate) fn locate(&self, x: f32, y: f32) -> Located {
        let idx = self.open_cell_index(x, y);
        let Some(i) = idx else {
            return Located {
                idx,
                x0: f32::INFINITY,
                x1: f32::NEG_INFINITY,
                y0: f32::INFINITY,
                y1: f32::NEG_INFINITY,
            };
        };
        let (col, row) = (i % self.cols as usize, i / self.cols as usize);
        let fr = self.rows as usize - 1 - row;
        Located {
            idx,
            x0: self.xb[col],
            x1: self.xb[col + 1],
            y0: self.yb[fr],
            y1: self.yb[fr + 1],
        }
    }

    /// [`Walls::locate`] for a point that may still lie in `at`'s box: two comparisons
    /// per axis instead of two divisions and two floors when it does, the same answer.
    #[inline]
    pub(crate) fn relocate(&self, at: &mut Located, x: f32, y: f32) {
        if !(x >= at.x0 && x < at.x1 && y >= at.y0 && y < at.y1) {
            *at = self.locate(x, y);
        }
    }

    /// The collision list and the ray list of a located cell.
    #[inline]
    fn lists_at(&self, at: &Located) -> Option<(&[Segment], &[Segment])> {
        let c = self.cells[at.idx?];
        let all = &self.segs[c.start as usize..(c.start + c.len) as usize];
        Some((&all[..c.near as usize], all))
    }

    /// The collision list and the ray list of the open cell holding `(x, y)`.
    #[inline]
    fn lists(&self, x: f32, y: f32) -> Option<(&[Segment], &[Segment])> {
        self.lists_at(&self.locate(x, y))
    }

    /// [`Walls::near_segments`] of a located cell.
    #[inline]
    pub(crate) fn near_segments_at(&self, at: &Located) -> Option<&[Segment]> {
        self.lists_at(at).map(|l| l.0)
    }

    /// [`Walls::ray_segments`] of a located cell.
    #[inline]
    pub(crate) fn ray_segments_at(&self, at: &Located) -> &[Segment] {
        self.lists_at(at).map_or(&[], |l| l.1)
    }

    /// The collision list of the open cell holding `(x, y)`, or `None` outside the grid
    /// or in a solid cell (where the body must not move at all).
    #[cfg(test)]
    pub(crate) fn near_segments(&self, x: f32, y: f32) -> Option<&[Segment]> {
        self.lists(x, y).map(|l| l.0)
    }

    /// The ray list of the open cell holding `(x, y)` (empty outside).
    #[cfg(test)]
    pub(crate) fn ray_segments(&self, x: f32, y: f32) -> &[Segment] {
        self.lists(x, y).map_or(&[], |l| l.1)
    }

    /// Does a disk of `radius` at `p` overlap one of `segs`? A segment whose bounding box,
    /// grown by `radius` and [`MISS_MARGIN`], leaves `p` outside is farther than `radius`
    /// and is skipped before the exact distance (a comparison instead of a division):
    /// only segments the exact test would also find clear are skipped, so the answer is
    /// the same.
    #[inline]
    pub(crate) fn overlaps(segs: &[Segment], p: Vector, radius: f32) -> bool {
        let r2 = radius * radius;
        let far = radius + MISS_MARGIN;
        segs.iter().any(|s| {
            let clear = p.x < s.a.x.min(s.b.x) - far
                || p.x > s.a.x.max(s.b.x) + far
                || p.y < s.a.y.min(s.b.y) - far
                || p.y > s.a.y.max(s.b.y) + far;
            !clear && dist2_point_segment(p, s.a, s.b) < r2
        })
    }

    /// Distance from `(x, y)` to the nearest wall that a body centred in that cell can
    /// touch, or `None` if the point is outside the grid or in a solid cell. At least
    /// `body_reach` (as built) means "free".
    pub fn clearance(&self, x: f32, y: f32) -> Option<f32> {
        let (near, _) = self.lists(x, y)?;
        let p = Vector::new(x, y);
        let d2 = near
            .iter()
            .map(|s| dist2_point_segment(p, s.a, s.b))
            .fold(f32::INFINITY, f32::min);
        Some(d2.sqrt())
    }

    /// Like [`Walls::cast`], also giving the incidence: `|cos|` of the angle between the
    /// ray and the normal of the wall it hits (1 when nothing is hit).
    #[inline]
    pub(crate) fn cast_with_incidence(
        segs: &[Segment],
        origin: Vector,
        dir: Vector,
        max: f32,
    ) -> (f32, f32) {
        let ray = Ray::new(origin, dir);
        let (mut best, mut incidence) = (max, 1.0f32);
        for s in segs {
            if let Some(hit) = s.cast_local_ray_and_get_normal(&ray, best, true)
                && hit.time_of_impact < best
            {
                best = hit.time_of_impact;
                incidence = hit.normal.dot(dir).abs();
            }
        }
        (best, incidence)
    }

    /// Distance along the ray from `origin` in the unit direction `dir` to the first of
    /// `segs`, or `max` if none is nearer.
    #[inline]
    pub(crate) fn cast(segs: &[Segment], origin: Vector, dir: Vector, max: f32) -> f32 {
        let ray = Ray::new(origin, dir);
        let dir2 = dir.length_squared();
        let mut best = max;
        for s in segs {
            if Walls::surely_missed(s, origin, dir, best) {
                continue;
            }
            let hit = match Walls::crossing(s, origin, dir, dir2, best) {
                Crossing::Hit(t) => Some(t),
                Crossing::Miss => None,
                Crossing::AskParry => s.cast_local_ray(&ray, best, true),
            };
            if let Some(t) = hit
                && t < best
            {
                best = t;
            }
        }
        best
    }

    /// parry's ray–segment cast (`Segment::cast_local_ray`, parry2d 0.31) for a ray and a
    /// wall that clearly cross at an angle, the same arithmetic in the same order without
    /// the parts its answer then does not need (the normal, the feature); near-parallel or
    /// degenerate cases are left to parry itself. `dir2` is `dir.length_squared()`.
    ///
    /// parry finds the line parameters `s` (ray) and `t` (segment) of the closest points of
    /// the two lines (Ericson's closest points of two lines, with parallel lines told by
    /// `denom <= ε` or `ae` and `bb` within 4 ulps) and reports a hit at `s` when
    /// `0 <= s <= max` and `0 <= t <= 1`, unless the wall's normal is perpendicular to the
    /// ray. When `denom` exceeds both 10⁻⁶ and 10⁻³ `ae`, the lines are not parallel by
    /// either test and meet at more than about 1.8°, so the normal is not perpendicular to
    /// the ray: the hit is decided by `s` and `t` alone, computed as parry computes them.
    /// The simulator's trajectories stay bit for bit the same (a test compares every cast
    /// of a grid of rays in six mazes with parry's).
    #[inline]
    fn crossing(s: &Segment, origin: Vector, dir: Vector, dir2: f32, max: f32) -> Crossing {
        const EPS: f32 = f32::EPSILON;
        let seg_dir = s.b - s.a;
        let r = origin - s.a;
        let e = seg_dir.length_squared();
        if dir2 <= EPS || e <= EPS {
            return Crossing::AskParry;
        }
        let f = seg_dir.dot(r);
        let c = dir.dot(r);
        let b = dir.dot(seg_dir);
        let ae = dir2 * e;
        let bb = b * b;
        let denom = ae - bb;
        if !(denom > 1e-6 && denom > 1e-3 * ae) {
            return Crossing::AskParry;
        }
        let t_ray = (b * f - c * e) / denom;
        let t_seg = (b * t_ray + f) / e;
        if (0.0..=max).contains(&t_ray) && (0.0..=1.0).contains(&t_seg) {
            Crossing::Hit(t_ray)
        } else {
            Crossing::Miss
        }
    }

    /// A cheap test that the unit ray from `origin` along `dir` cannot hit `s` nearer
    /// than `best`: both end points lie, by more than [`MISS_MARGIN`], on one side of the
    /// ray's line, or behind the origin, or beyond `best`. It spares the exact cast for
    /// most of a cell's walls. It is also the simulator's rule where parry's would be a
    /// rounding artefact: a wall the ray runs along (within about 2 mrad) and passes more
    /// than 0.1 mm beside is missed, where parry's parallel test (`ae` and `bb` within
    /// `f32::EPSILON` or 4 ulps) can call it collinear and report a hit at its end.
    #[inline]
    fn surely_missed(s: &Segment, origin: Vector, dir: Vector, best: f32) -> bool {
        let (a, b) = (s.a - origin, s.b - origin);
        let (ca, cb) = (dir.x * a.y - dir.y * a.x, dir.x * b.y - dir.y * b.x);
        if (ca > MISS_MARGIN && cb > MISS_MARGIN) || (ca < -MISS_MARGIN && cb < -MISS_MARGIN) {
            return true;
        }
        let (pa, pb) = (a.dot(dir), b.dot(dir));
        (pa < -MISS_MARGIN && pb < -MISS_MARGIN)
            || (pa > best + MISS_MARGIN && pb > best + MISS_MARGIN)
    }
}

#[cfg(test)]
pub(crate) mod fixture {
    //! A tiny ASCII grid → `Walls` builder for tests: walls are the unit edges between
    //! an open and a solid cell. Not a maze loader (that is the `maze` crate's job).
    use super::*;

    /// `rows[r][c]`: `#` solid, anything else open; cell side `s`.
    pub fn walls(
        rows: &[&str],
        s: f32,
        ray_reach: f32,
        body_reach: f32,
    ) -> (Walls, Vec<(Vector, Vector)>) {
        let nr = rows.len() as i32;
        let nc = rows.iter().map(|r| r.len()).max().unwrap_or(0) as i32;
        let solid_at = |c: i32, r: i32| {
            if c < 0 || r < 0 || r >= nr || c >= nc {
                return true;
            }
            rows[r as usize]
                .as_bytes()
                .get(c as usize)
                .is_none_or(|&b| b == b'#')
        };
        let mut solid = Vec::new();
        let mut segs = Vec::new();
        for r in 0..nr {
            for c in 0..nc {
                solid.push(solid_at(c, r));
                if solid_at(c, r) {
                    continue;
                }
                let x0 = c as f32 * s;
                let y0 = (nr - 1 - r) as f32 * s;
                let (x1, y1) = (x0 + s, y0 + s);
                let v = Vector::new;
                if solid_at(c, r - 1) {
                    segs.push((v(x0, y1), v(x1, y1)));
                }
                if solid_at(c, r + 1) {
                    segs.push((v(x0, y0), v(x1, y0)));
                }
                if solid_at(c - 1, r) {
                    segs.push((v(x0, y0), v(x0, y1)));
                }
                if solid_at(c + 1, r) {
                    segs.push((v(x1, y0), v(x1, y1)));
                }
            }
        }
        (
            Walls::new(nc, nr, s, solid, &segs, ray_reach, body_reach),
            segs,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// [`Walls::cast`] with its own arithmetic for walls a ray clearly crosses gives the
    /// distance that [`Walls::surely_missed`] and parry's segment cast for the rest give,
    /// bit for bit: rays from every open cell of six mazes — centres, 1 cm inside a side,
    /// on a side, random points — with random headings and headings along, across, a few
    /// ulps off and up to 0.05 rad off the walls (where parry's parallel tests decide).
    /// Against parry's cast of every wall (no miss test) it agrees to 1 µm: the miss test
    /// skips a wall that a ray passes more than 0.1 mm beside, which parry's 4-ulp parallel
    /// test can take as collinear and report hit at its end (the same place to rounding).
    #[test]
    fn casts_are_the_miss_test_and_parrys_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let mazes = [
            include_str!("../../../mazes/maze1.json"),
            include_str!("../../../mazes/maze2.json"),
            include_str!("../../../mazes/city.json"),
            include_str!("../../../mazes/lowlevel.json"),
            include_str!("../../../mazes/stubs.json"),
            include_str!("../../../mazes/deadends.json"),
        ];
        let config = crate::EpuckConfig::default();
        let reach = config.sensor_mount + config.sensor.max_range;
        let mut rng = rand_pcg::Pcg32::seed_from_u64(5);
        let (mut rays, mut hits, mut ours_own, mut graze) = (0u32, 0u32, 0u32, 0u32);
        for text in mazes {
            let m = maze::Maze::from_json("test", text.as_bytes()).expect("a shipped maze");
            let walls = crate::walls_of(&m, &config);
            for cell in m.cells().filter(|&c| !m.is_solid(c)) {
                let (cx, cy) = m.cell_center(cell);
                let half = 0.5 * m.cell_size;
                let mut inside = || rng.random_range(-half..half);
                let origins = [
                    (cx, cy),
                    (cx + half - 0.01, cy + inside()),
                    (cx + inside(), cy - half),
                    (cx + inside(), cy + inside()),
                ];
                for (ox, oy) in origins {
                    for k in 0..10 {
                        let axis = rng.random_range(-2..=2) as f32 * FRAC_PI_2;
                        let theta = match k % 5 {
                            0 => rng.random_range(-PI..PI),
                            1 => rng.random_range(-4..=4) as f32 * FRAC_PI_4,
                            2 => f32::from_bits(
                                (axis.to_bits() as i32 + rng.random_range(-8..=8)) as u32,
                            ),
                            3 => axis + rng.random_range(-0.05..0.05),
                            _ => axis + rng.random_range(-1e-5..1e-5),
                        };
                        let origin = Vector::new(ox, oy);
                        let dir = Vector::new(libm::cosf(theta), libm::sinf(theta));
                        let segs = walls.ray_segments(ox, oy);
                        let ray = Ray::new(origin, dir);
                        let (mut reference, mut plain) = (reach, reach);
                        for s in segs {
                            let t = s.cast_local_ray(&ray, reach, true).unwrap_or(reach);
                            plain = plain.min(t);
                            if !Walls::surely_missed(s, origin, dir, reference) {
                                let t = s.cast_local_ray(&ray, reference, true);
                                reference = reference.min(t.unwrap_or(reach));
                            }
                            let dir2 = dir.length_squared();
                            ours_own += (Walls::crossing(s, origin, dir, dir2, reach)
                                != Crossing::AskParry)
                                as u32;
                        }
                        let ours = Walls::cast(segs, origin, dir, reach);
                        assert_eq!(
                            ours.to_bits(),
                            reference.to_bits(),
                            "{}: from ({ox}, {oy}) at {theta} rad, ours {ours}, reference {reference}",
                            m.name
                        );
                        if ours != plain {
                            // parry saw a grazed wall end as a hit; its heading is along
                            // a wall.
                            let off_axis = (theta - (theta / FRAC_PI_2).round() * FRAC_PI_2).abs();
                            assert!(
                                plain < ours && off_axis < 2e-3,
                                "{}: from ({ox}, {oy}) at {theta} rad, ours {ours}, parry {plain}",
                                m.name
                            );
                            graze += 1;
                        }
                        rays += 1;
                        hits += (ours < reach) as u32;
                    }
                }
            }
        }
        assert!(rays > 10_000 && hits > rays / 4, "{rays} rays, {hits} hits");
        assert!(
            ours_own > rays,
            "{ours_own} walls decided without parry over {rays} rays"
        );
        assert!(
            graze < rays / 100,
            "{graze} of {rays} rays graze a wall end"
        );
    }

    #[test]
    fn segment_rect_distance() {
        let v = Vector::new;
        let (lo, hi) = (v(0.0, 0.0), v(1.0, 1.0));
        let check = |a: Vector, b: Vector, want: f32| {
            let d = dist_segment_rect(a, b, lo, hi);
            assert!((d - want).abs() < 1e-6, "{a:?}-{b:?}: {d}, want {want}");
        };
        check(v(0.5, 0.5), v(2.0, 2.0), 0.0);
        check(v(-1.0, 0.5), v(2.0, 0.5), 0.0);
        check(v(2.0, 0.0), v(2.0, 1.0), 1.0);
        check(v(2.0, 2.0), v(3.0, 2.0), 2.0f32.sqrt());
        check(v(-0.5, 1.5), v(1.5, 1.5), 0.5);
        check(v(1.5, 0.0), v(0.0, 1.5), 0.0);
        // Line x/2 + y/2.5 = 1 passes 0.1/√0.41 from the corner (1, 1).
        check(v(2.0, 0.0), v(0.0, 2.5), 0.1 / 0.41f32.sqrt());
    }

    /// The bounding-box skip in [`Walls::overlaps`] never changes its answer: random
    /// disks against random segments (axis-aligned, as maze walls are, and oblique),
    /// many of them grazing, checked against the exact distance alone.
    #[test]
    fn overlap_skip_agrees_with_the_exact_distance() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg32::seed_from_u64(5);
        let radius = 0.037;
        let mut touching = 0;
        for i in 0..200_000 {
            let a = Vector::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
            let b = match i % 3 {
                0 => Vector::new(rng.random_range(0.0..1.0), a.y),
                1 => Vector::new(a.x, rng.random_range(0.0..1.0)),
                _ => Vector::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)),
            };
            // Points within a few radii of the segment, some at the radius to 1e-6 m.
            let t: f32 = rng.random_range(-0.2..1.2);
            let off = Vector::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize_or_zero()
                * if i % 2 == 0 {
                    radius + rng.random_range(-1e-6..1e-6)
                } else {
                    rng.random_range(0.0..3.0 * radius)
                };
            let p = a + (b - a) * t + off;
            let seg = [Segment::new(a, b)];
            let exact = dist2_point_segment(p, a, b) < radius * radius;
            assert_eq!(
                Walls::overlaps(&seg, p, radius),
                exact,
                "{a:?}-{b:?} at {p:?}"
            );
            touching += exact as u32;
        }
        assert!(
            touching > 10_000,
            "too few overlapping cases drawn: {touching}"
        );
    }

    /// A located box answers as a fresh lookup does, at the grid lines to the last bit:
    /// points a few ulps either side of every line, with the box of a neighbour cell.
    #[test]
    fn relocating_within_a_box_gives_the_lookup_answer() {
        use rand::{Rng, SeedableRng};
        let (w, _) = fixture::walls(
            &["#####", "#...#", "#.#.#", "#...#", "#####"],
            0.3,
            0.34,
            0.04,
        );
        let mut rng = rand_pcg::Pcg32::seed_from_u64(9);
        let near_line = |rng: &mut rand_pcg::Pcg32, n: i32| {
            let k = rng.random_range(0..=n);
            let v = k as f32 * 0.3;
            let ulps = rng.random_range(-4i32..=4);
            f32::from_bits((v.to_bits() as i32 + ulps).max(0) as u32)
        };
        let mut at = w.locate(0.45, 0.45);
        for i in 0..100_000 {
            let x = if i % 2 == 0 {
                near_line(&mut rng, 5)
            } else {
                rng.random_range(-0.1..1.6)
            };
            let y = if i % 3 == 0 {
                near_line(&mut rng, 5)
            } else {
                rng.random_range(-0.1..1.6)
            };
            w.relocate(&mut at, x, y);
            assert_eq!(at.idx, w.open_cell_index(x, y), "({x}, {y})");
        }
    }

    #[test]
    fn a_corridor_cell_sees_its_two_walls_and_touches_them_only_near_the_ends() {
        let (w, _) = fixture::walls(&["#####", "#...#", "#####"], 0.3, 0.301, 0.04);
        // Middle cell (col 2, row 1): ray list holds both long sides of three cells and
        // the two end caps (0.30 m away).
        assert_eq!(w.ray_segments(0.75, 0.45).len(), 8);
        // Collision list: own two walls plus the neighbours' walls touching the cell.
        assert_eq!(w.near_segments(0.75, 0.45).map(<[_]>::len), Some(6));
        assert!(w.ray_segments(0.15, 0.15).is_empty(), "solid cell");
        assert!(w.ray_segments(-1.0, 0.45).is_empty(), "outside");
        let d = Walls::cast(
            w.ray_segments(0.75, 0.45),
            Vector::new(0.75, 0.45),
            Vector::new(0.0, 1.0),
            0.3,
        );
        assert!((d - 0.15).abs() < 1e-6, "{d}");
    }
}
