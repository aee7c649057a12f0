//! Portable Gaussian draws for sensor noise and wheel slip.
//!
//! Marsaglia and Tsang's ziggurat (2000) over `Pcg32`'s 32-bit outputs: the normal
//! density is covered by 128 horizontal strips of equal area, one output picks a strip
//! and a point in it, and in about 99 % of draws that point lies inside the density and
//! is returned after one comparison and one multiplication. The rest (the strip's edge
//! beyond the density, or the tail beyond [`R`]) are decided exactly with `libm`'s `expf`
//! and `logf`. The strips are computed once with `libm` in `f64`: pure integer and IEEE
//! arithmetic throughout, so a seed gives the same numbers natively and in wasm, bit for
//! bit.

use std::sync::OnceLock;

use rand::RngCore;

/// Number of strips (a power of two: the strip is 7 bits of an output).
const STRIPS: usize = 128;
/// Where the tail starts: the `x` at which 128 strips of area [`V`] cover the density.
const R: f64 = 3.442_619_855_899;
/// Area of each strip (the base strip's includes the tail beyond [`R`]), for the
/// unnormalised density `exp(−x²/2)`.
const V: f64 = 9.912_563_035_262_17e-3;
/// The signed 25-bit integer of an output spans `±2²⁴`.
const SCALE: f64 = 16_777_216.0;
/// 2⁻²⁴: turns the top 24 bits of a `u32` into an `f32` in `[0, 1)` exactly.
const INV_2_24: f32 = 1.0 / 16_777_216.0;

/// The strips: for strip `i`, `w[i]` turns the integer into `x`, `k[i]` is the
/// integer's bound for a point surely under the density, `f[i]` the density at the
/// strip's outer edge.
struct Ziggurat {
    k: [u32; STRIPS],
    w: [f32; STRIPS],
    f: [f32; STRIPS],
}

impl Ziggurat {
    /// One output as a point: its low 7 bits the strip `i`, the other 25 as a signed
    /// integer `j`, the point `x = j·w[i]`, and whether it lies in the strip's inner
    /// rectangle, surely under the density (`|j| < k[i]`).
    #[inline(always)]
    fn point(&self, u: u32) -> (usize, i32, f32, bool) {
        let (i, j) = ((u as usize) % STRIPS, (u as i32) >> 7);
        (i, j, j as f32 * self.w[i], j.unsigned_abs() < self.k[i])
    }
}

static TABLES: OnceLock<Ziggurat> = OnceLock::new();

/// The strips, built on first use. The check inlines into every draw; the construction
/// stays out of line.
#[inline]
fn ziggurat() -> &'static Ziggurat {
    match TABLES.get() {
        Some(z) => z,
        None => build_ziggurat(),
    }
}

/// Marsaglia and Tsang's table construction, in `f64` with `libm`.
#[cold]
#[inline(never)]
fn build_ziggurat() -> &'static Ziggurat {
    TABLES.get_or_init(|| {
        let density = |x: f64| libm::exp(-0.5 * x * x);
        let (mut k, mut w, mut f) = ([0u32; STRIPS], [0f32; STRIPS], [0f32; STRIPS]);
        let q = V / density(R);
        k[0] = (R / q * SCALE) as u32;
        k[1] = 0;
        w[0] = (q / SCALE) as f32;
        w[STRIPS - 1] = (R / SCALE) as f32;
        f[0] = 1.0;
        f[STRIPS - 1] = density(R) as f32;
        let (mut d, mut t) = (R, R);
        for i in (1..STRIPS - 1).rev() {
            d = libm::sqrt(-2.0 * libm::log(V / d + density(d)));
            k[i + 1] = (d / t * SCALE) as u32;
            t = d;
            f[i] = density(d) as f32;
            w[i] = (d / SCALE) as f32;
        }
        Ziggurat { k, w, f }
    })
}

/// A uniform draw in `(0, 1]` (so that its logarithm is finite).
#[inline]
fn open_unit(rng: &mut impl RngCore) -> f32 {
    ((rng.next_u32() >> 8) + 1) as f32 * INV_2_24
}

/// A standard-normal source. It keeps no state between draws (everything comes from
/// the generator), so a copy draws as the original would.
#[derive(Clone, Debug, Default)]
pub struct Gaussian {}

impl Gaussian {
    /// A source.
    pub fn new() -> Self {
        Gaussian {}
    }

    /// One draw from N(0, 1). The common case (the point lies inside its strip's
    /// rectangle under the density) inlines into the caller; the rest is out of line.
    #[inline]
    pub fn sample(&mut self, rng: &mut impl RngCore) -> f32 {
        let z = ziggurat();
        let (i, j, x, inside) = z.point(rng.next_u32());
        if inside {
            return x;
        }
        Self::sample_edge(z, rng, i, j, x)
    }

    /// The rest of a draw whose point `x` (strip `i`, integer `j`) fell outside its
    /// strip's inner rectangle: the tail, the exact test at the strip's edge, and the
    /// draws after a rejection.
    #[cold]
    #[inline(never)]
    fn sample_edge(
        z: &Ziggurat,
        rng: &mut impl RngCore,
        mut i: usize,
        mut j: i32,
        mut x: f32,
    ) -> f32 {
        loop {
            if i == 0 {
                // The tail beyond R (Marsaglia's exponential rejection).
                let r = R as f32;
                loop {
                    let e = -libm::logf(open_unit(rng)) / r;
                    let y = -libm::logf(open_unit(rng));
                    if y + y >= e * e {
                        return if j > 0 { r + e } else { -(r + e) };
                    }
                }
            }
            // The strip's edge: under the density with the exact test.
            let uni = (rng.next_u32() >> 8) as f32 * INV_2_24;
            if z.f[i] + uni * (z.f[i - 1] - z.f[i]) < libm::expf(-0.5 * x * x) {
                return x;
            }
            // Rejected: a new draw, as in `sample`.
            let inside;
            (i, j, x, inside) = z.point(rng.next_u32());
            if inside {
                return x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_pcg::Pcg32;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn moments_are_those_of_a_standard_normal() {
        let mut rng = Pcg32::seed_from_u64(7);
        let mut g = Gaussian::new();
        let n = 200_000;
        let (mut sum, mut sum2, mut beyond2) = (0.0f64, 0.0f64, 0u32);
        for _ in 0..n {
            let z = g.sample(&mut rng) as f64;
            sum += z;
            sum2 += z * z;
            if z.abs() > 2.0 {
                beyond2 += 1;
            }
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
        // P(|z| > 2) = 4.55 %.
        let tail = beyond2 as f64 / n as f64;
        assert!((tail - 0.0455).abs() < 0.003, "tail {tail}");
    }

    /// The distribution's shape, bin by bin: the share of 10⁶ draws in each 0.25-wide
    /// bin from −4 to 4 against the normal's own probability (from `erf`), and the
    /// tails beyond ±3.44 (the ziggurat's tail branch) against theirs.
    #[test]
    fn draws_follow_the_normal_distribution_bin_by_bin() {
        let mut rng = Pcg32::seed_from_u64(11);
        let mut g = Gaussian::new();
        let n = 1_000_000;
        let mut bins = [0u32; 32];
        let mut tail = 0u32;
        for _ in 0..n {
            let z = g.sample(&mut rng) as f64;
            let b = ((z + 4.0) / 0.25).floor();
            if (0.0..32.0).contains(&b) {
                bins[b as usize] += 1;
            }
            tail += (z.abs() > R) as u32;
        }
        let cdf = |x: f64| 0.5 * (1.0 + libm::erf(x / core::f64::consts::SQRT_2));
        for (i, &c) in bins.iter().enumerate() {
            let lo = -4.0 + 0.25 * i as f64;
            let p = cdf(lo + 0.25) - cdf(lo);
            let sd = (n as f64 * p * (1.0 - p)).sqrt();
            let dev = (c as f64 - n as f64 * p).abs();
            assert!(
                dev < 5.0 * sd + 2.0,
                "bin [{lo}, {}): {c} draws, expected {}",
                lo + 0.25,
                n as f64 * p
            );
        }
        let p = 2.0 * (1.0 - cdf(R));
        let sd = (n as f64 * p).sqrt();
        assert!(
            ((tail as f64) - n as f64 * p).abs() < 5.0 * sd,
            "{tail} draws beyond ±R, expected {}",
            n as f64 * p
        );
    }

    #[test]
    fn same_seed_same_draws() {
        let draw = |seed| {
            let mut rng = Pcg32::seed_from_u64(seed);
            let mut g = Gaussian::new();
            (0..5).map(|_| g.sample(&mut rng)).collect::<Vec<_>>()
        };
        assert_eq!(draw(3), draw(3));
        assert_ne!(draw(3), draw(4));
    }
}
