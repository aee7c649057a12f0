//! Portable Gaussian draws for sensor noise and wheel slip.
//!
//! The Box–Muller transform over `libm`'s `logf` and `sincosf`, fed by `Pcg32`'s 32-bit
//! outputs: pure integer and IEEE `f32` arithmetic, so a seed gives the same numbers
//! natively and in wasm, bit for bit. Each transform yields two normals; the second is
//! kept for the next draw.

use rand::RngCore;

/// 2⁻²⁴: turns the top 24 bits of a `u32` into an `f32` in `[0, 1)` exactly.
const INV_2_24: f32 = 1.0 / 16_777_216.0;

/// A standard-normal source with the Box–Muller spare kept between draws.
#[derive(Clone, Debug, Default)]
pub struct Gaussian {
    spare: Option<f32>,
}

impl Gaussian {
    /// A source with no spare draw.
    pub fn new() -> Self {
        Gaussian { spare: None }
    }

    /// One draw from N(0, 1).
    pub fn sample(&mut self, rng: &mut impl RngCore) -> f32 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite; u2 in [0, 1).
        let u1 = ((rng.next_u32() >> 8) + 1) as f32 * INV_2_24;
        let u2 = (rng.next_u32() >> 8) as f32 * INV_2_24;
        let r = (-2.0 * libm::logf(u1)).sqrt();
        let (s, c) = libm::sincosf(core::f32::consts::TAU * u2);
        self.spare = Some(r * s);
        r * c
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
