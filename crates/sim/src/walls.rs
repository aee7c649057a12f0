//! The physical world as the simulator sees it: wall segments, bucketed per grid cell.
//!
//! Every open cell gets, once at construction, two lists: the wall segments the body can
//! touch during one physics sub-step from inside the cell (its collision list), and those
//! a sensor ray from anywhere inside the cell can reach (its ray list). The lists are
//! stored flat (one `Vec` per kind plus ranges per cell), so a step touches a handful of
//! walls and allocates nothing. Body overlap is a point–segment distance.
//!
//! Rays are cast analytically. The walls of a grid maze are axis-aligned, so a ray list
//! keeps its horizontal and vertical walls apart as [`Span`]s: the ray meets the line of
//! a horizontal wall at `t = (y − oy) / dy`, one subtraction and one multiplication by
//! the ray's precomputed `1 / dy`, and hits it if `ox + t·dx` lies within the span.
//! Walls at any other angle (none in a maze file, but [`Walls::new`] takes any) go
//! through the general ray–segment intersection.

use parry2d::math::Vector;
use parry2d::shape::Segment;

/// A cell's slices of the flat lists: `[near.0, near.1)` of `Walls::near`, and of
/// `Walls::hor`, `Walls::ver` and `Walls::obl` its ray list.
#[derive(Clone, Copy, Debug, Default)]
struct CellRange {
    near: (u32, u32),
    hor: (u32, u32),
    ver: (u32, u32),
    obl: (u32, u32),
}

/// An axis-aligned wall as a ray sees it: the line `at` on one axis (`y` for a horizontal
/// wall, `x` for a vertical one) and the interval `[lo, hi]` it covers on the other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Span {
    at: f32,
    lo: f32,
    hi: f32,
}

/// A wall of a collision list with its bounding box (`lo`, `hi`: the smaller and larger
/// coordinates of its ends), which [`Walls::overlaps`] tests before the exact distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NearWall {
    a: Vector,
    b: Vector,
    lo: Vector,
    hi: Vector,
}

impl NearWall {
    pub(crate) fn new(s: Segment) -> NearWall {
        NearWall {
            a: s.a,
            b: s.b,
            lo: s.a.min(s.b),
            hi: s.a.max(s.b),
        }
    }
}

/// Metres by which a ray may pass beyond the end of a wall and still hit it. Where two
/// walls meet at a corner, a ray through the corner computes each crossing point with
/// its own rounding and could otherwise miss both; the margin is far above f32 rounding
/// at maze scale (~1e-6 m at 10 m) and far below a sensor's resolution (mm).
const END_MARGIN: f32 = 1e-5;

/// The nearest of `spans`, walls across the ray's `n` axis at `n = at` spanning `lo..=hi`
/// along its `t` axis, closer than `hit.0`: `hit` becomes its distance and incidence. The
/// ray starts at `n = o_n, t = o_t` with direction `(d_n, d_t)`; with `d_n = 0`, `1 / d_n`
/// is ±∞ and every distance infinite or NaN, which fails `t < hit.0`.
#[inline(always)]
fn cast_spans(spans: &[Span], o_n: f32, o_t: f32, d_n: f32, d_t: f32, hit: &mut (f32, f32)) {
    let inv = 1.0 / d_n;
    for w in spans {
        let t = (w.at - o_n) * inv;
        if t >= 0.0 && t < hit.0 {
            let along = o_t + t * d_t;
            if along >= w.lo - END_MARGIN && along <= w.hi + END_MARGIN {
                *hit = (t, d_n.abs());
            }
        }
    }
}

/// The walls one cell's rays can reach (see the module doc), and the cast against them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayWalls<'a> {
    hor: &'a [Span],
    ver: &'a [Span],
    obl: &'a [Segment],
}

impl RayWalls<'_> {
    /// How many walls the list holds.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.hor.len() + self.ver.len() + self.obl.len()
    }

    /// The first wall along the ray from `origin` in the unit direction `dir`: its
    /// distance, or `max` if none is nearer, and the incidence, `|cos|` of the angle
    /// between the ray and the wall's normal (1 when nothing is hit). Walls are
    /// two-sided; a ray parallel to a wall never hits it.
    #[inline]
    pub(crate) fn cast(&self, origin: Vector, dir: Vector, max: f32) -> (f32, f32) {
        // Horizontal walls cross the ray where y = at, vertical ones where x = at.
        let mut hit = (max, 1.0f32);
        cast_spans(self.hor, origin.y, origin.x, dir.y, dir.x, &mut hit);
        cast_spans(self.ver, origin.x, origin.y, dir.x, dir.y, &mut hit);
        for s in self.obl {
            // origin + t·dir = a + u·e, solved by cross products (Cramer's rule).
            let e = s.b - s.a;
            let denom = dir.perp_dot(e);
            if denom == 0.0 {
                continue;
            }
            let ao = s.a - origin;
            let t = ao.perp_dot(e) / denom;
            let u = ao.perp_dot(dir) / denom;
            let slack = END_MARGIN / e.length();
            if t >= 0.0 && t < hit.0 && u >= -slack && u <= 1.0 + slack {
                hit = (t, (denom / e.length()).abs());
            }
        }
        hit
    }
}

/// Wall segments of a grid world, bucketed per cell (see the module doc).
#[derive(Clone, Debug)]
pub struct Walls {
    cols: i32,
    rows: i32,
    cell_size: f32,
    /// Row-major (`row * cols + col`, row 0 the north line): is the cell solid?
    solid: Vec<bool>,
    /// Per-cell collision lists, concatenated.
    near: Vec<NearWall>,
    /// Per-cell horizontal walls of the ray lists, concatenated.
    hor: Vec<Span>,
    /// Per-cell vertical walls of the ray lists, concatenated.
    ver: Vec<Span>,
    /// Per-cell walls of the ray lists that are neither, concatenated.
    obl: Vec<Segment>,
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
    let reaches = |bits: u32| (f32::from_bits(bits) / cell).floor() >= k as f32;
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

/// Metres by which [`Walls::overlaps`] wants a wall's bounding box clear of the body
/// before it skips the exact distance: far above f32 rounding at maze scale (~1e-7 m),
/// far below the body's size.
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
        let (mut near_walls, mut hor, mut ver, mut obl) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut cells = vec![CellRange::default(); n];
        let mut near: Vec<(f32, usize)> = Vec::new();
        let len = |v: usize| v as u32;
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
                let (n0, h0, v0, o0) = (near_walls.len(), hor.len(), ver.len(), obl.len());
                near_walls.extend(
                    near.iter()
                        .filter(|(d, _)| *d <= body_reach)
                        .map(|&(_, i)| NearWall::new(all[i])),
                );
                for &(d, i) in &near {
                    if d > ray_reach {
                        continue;
                    }
                    let s = all[i];
                    if s.a.y == s.b.y {
                        hor.push(Span {
                            at: s.a.y,
                            lo: s.a.x.min(s.b.x),
                            hi: s.a.x.max(s.b.x),
                        });
                    } else if s.a.x == s.b.x {
                        ver.push(Span {
                            at: s.a.x,
                            lo: s.a.y.min(s.b.y),
                            hi: s.a.y.max(s.b.y),
                        });
                    } else {
                        obl.push(s);
                    }
                }
                cells[idx] = CellRange {
                    near: (len(n0), len(near_walls.len())),
                    hor: (len(h0), len(hor.len())),
                    ver: (len(v0), len(ver.len())),
                    obl: (len(o0), len(obl.len())),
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
            near: near_walls,
            hor,
            ver,
            obl,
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
        let fc = (x / self.cell_size).floor();
        let fr = (y / self.cell_size).floor();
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

    /// The collision list of a located cell, or `None` outside the grid or in a solid
    /// cell (where the body must not move at all).
    #[inline]
    pub(crate) fn near_walls_at(&self, at: &Located) -> Option<&[NearWall]> {
        let (a, b) = self.cells[at.idx?].near;
        Some(&self.near[a as usize..b as usize])
    }

    /// The ray list of a located cell (empty outside the grid or in a solid cell).
    #[inline]
    pub(crate) fn ray_walls_at(&self, at: &Located) -> RayWalls<'_> {
        let Some(i) = at.idx else {
            return RayWalls {
                hor: &[],
                ver: &[],
                obl: &[],
            };
        };
        let c = self.cells[i];
        let r = |(a, b): (u32, u32)| a as usize..b as usize;
        RayWalls {
            hor: &self.hor[r(c.hor)],
            ver: &self.ver[r(c.ver)],
            obl: &self.obl[r(c.obl)],
        }
    }

    /// The collision list of the open cell holding `(x, y)`, or `None` outside the grid
    /// or in a solid cell.
    #[inline]
    pub(crate) fn near_walls(&self, x: f32, y: f32) -> Option<&[NearWall]> {
        self.near_walls_at(&self.locate(x, y))
    }

    /// The ray list of the open cell holding `(x, y)` (empty outside).
    #[cfg(test)]
    pub(crate) fn ray_walls(&self, x: f32, y: f32) -> RayWalls<'_> {
        self.ray_walls_at(&self.locate(x, y))
    }

    /// Does a disk of `radius` at `p` overlap one of `walls`? A wall whose bounding box,
    /// grown by `radius` and [`MISS_MARGIN`], leaves `p` outside is farther than `radius`
    /// and is skipped before the exact distance (a comparison instead of a division):
    /// only walls the exact test would also find clear are skipped, so the answer is the
    /// same.
    #[inline]
    pub(crate) fn overlaps(walls: &[NearWall], p: Vector, radius: f32) -> bool {
        let r2 = radius * radius;
        let far = radius + MISS_MARGIN;
        walls.iter().any(|w| {
            let clear = p.x < w.lo.x - far
                || p.x > w.hi.x + far
                || p.y < w.lo.y - far
                || p.y > w.hi.y + far;
            !clear && dist2_point_segment(p, w.a, w.b) < r2
        })
    }

    /// Distance from `(x, y)` to the nearest wall that a body centred in that cell can
    /// touch, or `None` if the point is outside the grid or in a solid cell. At least
    /// `body_reach` (as built) means "free".
    pub fn clearance(&self, x: f32, y: f32) -> Option<f32> {
        let near = self.near_walls(x, y)?;
        let p = Vector::new(x, y);
        let d2 = near
            .iter()
            .map(|w| dist2_point_segment(p, w.a, w.b))
            .fold(f32::INFINITY, f32::min);
        Some(d2.sqrt())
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
            let seg = [NearWall::new(Segment::new(a, b))];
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
        assert_eq!(w.ray_walls(0.75, 0.45).len(), 8);
        // Collision list: own two walls plus the neighbours' walls touching the cell.
        assert_eq!(w.near_walls(0.75, 0.45).map(<[_]>::len), Some(6));
        assert_eq!(w.ray_walls(0.15, 0.15).len(), 0, "solid cell");
        assert_eq!(w.ray_walls(-1.0, 0.45).len(), 0, "outside");
        let (d, incidence) =
            w.ray_walls(0.75, 0.45)
                .cast(Vector::new(0.75, 0.45), Vector::new(0.0, 1.0), 0.3);
        assert!((d - 0.15).abs() < 1e-6, "{d}");
        assert_eq!(incidence, 1.0);
    }
}
