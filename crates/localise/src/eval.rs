//! Test-set errors (§B.3, in centimetres and degrees rather than the thesis' "accuracy"):
//! mean and 95th-percentile position and heading error of the network and of the two
//! baselines, all against the symmetric image of the true pose that the estimated heading
//! picks ([`crate::target::pose_error`]).

use sim::Pose;

use crate::baseline::{Knn, MeanPose};
use crate::data::Dataset;
use crate::model::Model;
use crate::target::{Encoding, pose_error};

/// Error statistics of one estimator on one test set.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Errors {
    /// Mean position error, centimetres.
    pub position_mean_cm: f64,
    /// 95th percentile of the position error, centimetres.
    pub position_p95_cm: f64,
    /// Mean heading error, degrees.
    pub heading_mean_deg: f64,
    /// 95th percentile of the heading error, degrees.
    pub heading_p95_deg: f64,
}

impl Errors {
    /// The statistics of `estimates` against `truth`.
    pub fn of(enc: &Encoding, estimates: &[Pose], truth: &[Pose]) -> Errors {
        let (mut d, mut h): (Vec<f64>, Vec<f64>) = estimates
            .iter()
            .zip(truth)
            .map(|(&e, &t)| {
                let (d, h) = pose_error(enc, e, t);
                (d as f64 * 100.0, (h as f64).to_degrees())
            })
            .unzip();
        Errors {
            position_mean_cm: mean(&d),
            position_p95_cm: percentile(&mut d, 0.95),
            heading_mean_deg: mean(&h),
            heading_p95_deg: percentile(&mut h, 0.95),
        }
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The `q` quantile by linear interpolation between order statistics (NumPy's default).
pub fn percentile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

/// The three estimators on one test set.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// Which test set (`"test split"`, or a file name).
    pub name: String,
    /// Its rows.
    pub rows: usize,
    /// The network.
    pub network: Errors,
    /// Always the training part's mean pose.
    pub mean_pose: Errors,
    /// k-nearest neighbours on the scaled readings.
    pub knn: Errors,
}

/// Evaluates `model`, `mean` and `knn` on `test`.
pub fn evaluate_set(
    name: &str,
    test: &Dataset,
    model: &Model,
    mean: &MeanPose,
    knn: &Knn,
) -> crate::Result<Evaluation> {
    let enc = model.encoding();
    let truth = test.poses();
    Ok(Evaluation {
        name: name.to_string(),
        rows: test.len(),
        network: Errors::of(&enc, &model.predict(test)?, truth),
        mean_pose: Errors::of(&enc, &mean.predict(test), truth),
        knn: Errors::of(&enc, &knn.predict(test), truth),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate() {
        let check = |v: &[f64], q: f64, want: f64| {
            let got = percentile(&mut v.to_vec(), q);
            assert!((got - want).abs() < 1e-12, "{v:?} q{q}: {got}, want {want}");
        };
        check(&[3.0, 1.0, 2.0], 0.5, 2.0);
        check(&[1.0, 2.0, 3.0, 4.0], 0.95, 3.85);
        check(&[5.0], 0.95, 5.0);
        check(&(0..=100).map(f64::from).collect::<Vec<_>>(), 0.95, 95.0);
        assert!(percentile(&mut [], 0.5).is_nan());
    }

    #[test]
    fn errors_in_centimetres_and_degrees() {
        let enc = Encoding {
            centre: (1.5, 1.5),
            symmetry: 1,
        };
        let truth = [Pose::new(1.0, 1.0, 0.0), Pose::new(1.2, 1.2, 0.0)];
        let est = [Pose::new(1.1, 1.0, 0.1), Pose::new(1.2, 1.2, 0.0)];
        let e = Errors::of(&enc, &est, &truth);
        assert!((e.position_mean_cm - 5.0).abs() < 1e-4, "{e:?}");
        assert!(
            (e.heading_mean_deg - 0.05f64.to_degrees()).abs() < 1e-3,
            "{e:?}"
        );
    }
}
