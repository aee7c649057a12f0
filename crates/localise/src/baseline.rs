//! The two baselines the network must beat: always predicting the mean pose of the
//! training part, and k-nearest neighbours on the scaled readings. Both work in the same
//! target space as the network ([`crate::target`]): they average encoded poses, then
//! decode.

use rayon::prelude::*;
use sim::Pose;

use crate::data::{Dataset, Scaler};
use crate::target::Encoding;
use crate::{INPUTS, OUTPUTS};

/// Predicts the training part's mean (encoded) pose, whatever it reads.
#[derive(Clone, Debug, PartialEq)]
pub struct MeanPose {
    mean: [f32; OUTPUTS],
    enc: Encoding,
}

impl MeanPose {
    /// The mean of `train`'s encoded poses.
    pub fn fit(train: &Dataset, enc: Encoding) -> MeanPose {
        let mut sum = [0.0f64; OUTPUTS];
        for &p in train.poses() {
            for (s, t) in sum.iter_mut().zip(enc.encode(p)) {
                *s += t as f64;
            }
        }
        let n = train.len().max(1) as f64;
        MeanPose {
            mean: sum.map(|s| (s / n) as f32),
            enc,
        }
    }

    /// The one pose it always predicts.
    pub fn pose(&self) -> Pose {
        self.enc.decode(&self.mean)
    }

    /// Its prediction for every row of `data`.
    pub fn predict(&self, data: &Dataset) -> Vec<Pose> {
        vec![self.pose(); data.len()]
    }
}

/// k-nearest neighbours (Euclidean, on the readings scaled by the training scaler): the
/// mean of the neighbours' encoded poses, decoded.
#[derive(Clone, Debug)]
pub struct Knn {
    k: usize,
    scaler: Scaler,
    inputs: Vec<[f32; INPUTS]>,
    targets: Vec<[f32; OUTPUTS]>,
    enc: Encoding,
}

impl Knn {
    /// Remembers `train`, scaled by `scaler`; `k` ≥ 1 neighbours.
    pub fn fit(train: &Dataset, scaler: &Scaler, enc: Encoding, k: usize) -> Knn {
        let inputs = train
            .readings()
            .iter()
            .map(|r| {
                let mut r = *r;
                scaler.apply(&mut r);
                r
            })
            .collect();
        let targets = train.poses().iter().map(|&p| enc.encode(p)).collect();
        Knn {
            k: k.max(1),
            scaler: scaler.clone(),
            inputs,
            targets,
            enc,
        }
    }

    /// Its prediction for every row of `data` (parallel over rows).
    pub fn predict(&self, data: &Dataset) -> Vec<Pose> {
        data.readings()
            .par_iter()
            .map(|r| self.predict_one(r))
            .collect()
    }

    fn predict_one(&self, readings: &[f32; INPUTS]) -> Pose {
        let mut q = *readings;
        self.scaler.apply(&mut q);
        let k = self.k.min(self.inputs.len());
        // The k smallest distances, kept sorted (k is small).
        let mut best: Vec<(f32, usize)> = Vec::with_capacity(k + 1);
        for (i, x) in self.inputs.iter().enumerate() {
            let d: f32 = x.iter().zip(&q).map(|(a, b)| (a - b) * (a - b)).sum();
            if best.len() < k || d < best[best.len() - 1].0 {
                let at = best.partition_point(|e| e.0 <= d);
                best.insert(at, (d, i));
                best.truncate(k);
            }
        }
        let mut mean = [0.0f32; OUTPUTS];
        for &(_, i) in &best {
            for (m, t) in mean.iter_mut().zip(self.targets[i]) {
                *m += t / best.len().max(1) as f32;
            }
        }
        self.enc.decode(&mean)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knn_finds_the_row_it_was_given() {
        let enc = Encoding {
            centre: (1.5, 1.5),
            symmetry: 1,
        };
        let mut d = Dataset::default();
        for i in 0..50 {
            let mut r = [0.0f32; INPUTS];
            r[0] = i as f32;
            r[8] = (i * i) as f32 * 0.01;
            d.push(
                r,
                Pose::new(1.0 + i as f32 * 0.01, 1.2, -1.0 + i as f32 * 0.04),
            );
        }
        let s = Scaler::fit(d.readings(), INPUTS);
        let knn = Knn::fit(&d, &s, enc, 1);
        let got = knn.predict(&d.select(&[7, 31]));
        for (g, want) in got.iter().zip([d.poses()[7], d.poses()[31]]) {
            let (e, h) = crate::pose_error(&enc, *g, want);
            assert!(e < 1e-5 && h < 1e-5, "{g:?} vs {want:?}");
        }
        let mean = MeanPose::fit(&d, enc).pose();
        assert!((mean.y - 1.2).abs() < 0.05, "{mean:?}");
    }
}
