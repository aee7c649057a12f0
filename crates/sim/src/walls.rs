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
        Walls {
            cols,
            rows,
            cell_size,
            solid,
            segs,
            cells,
            all,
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

    /// The collision list and the ray list of the open cell holding `(x, y)`.
    #[inline]
    fn lists(&self, x: f32, y: f32) -> Option<(&[Segment], &[Segment])> {
        let c = self.cells[self.open_cell_index(x, y)?];
        let all = &self.segs[c.start as usize..(c.start + c.len) as usize];
        Some((&all[..c.near as usize], all))
    }

    /// The collision list of the open cell holding `(x, y)`, or `None` outside the grid
    /// or in a solid cell (where the body must not move at all).
    #[inline]
    pub(crate) fn near_segments(&self, x: f32, y: f32) -> Option<&[Segment]> {
        self.lists(x, y).map(|l| l.0)
    }

    /// The ray list of the open cell holding `(x, y)` (empty outside).
    #[inline]
    pub(crate) fn ray_segments(&self, x: f32, y: f32) -> &[Segment] {
        self.lists(x, y).map_or(&[], |l| l.1)
    }

    /// Does a disk of `radius` at `p` overlap one of `segs`?
    #[inline]
    pub(crate) fn overlaps(segs: &[Segment], p: Vector, radius: f32) -> bool {
        let r2 = radius * radius;
        segs.iter().any(|s| dist2_point_segment(p, s.a, s.b) < r2)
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
        let mut best = max;
        for s in segs {
            if Walls::surely_missed(s, origin, dir, best) {
                continue;
            }
            if let Some(t) = s.cast_local_ray(&ray, best, true)
                && t < best
            {
                best = t;
            }
        }
        best
    }

    /// A cheap test that the unit ray from `origin` along `dir` cannot hit `s` nearer
    /// than `best`: both end points lie, by more than [`MISS_MARGIN`], on one side of the
    /// ray's line, or behind the origin, or beyond `best`. Only segments for which
    /// parry's cast returns no hit or one at `best` or further pass it, so skipping them
    /// changes no result (the simulator's trajectories stay bit for bit the same); it
    /// spares the exact cast for most of a cell's walls.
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
