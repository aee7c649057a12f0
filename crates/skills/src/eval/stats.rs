//! The one statistic every trial family reports: trials, failures by cause, and the mean
//! time of the successful trials.

use serde::{Deserialize, Deserializer, Serialize};

/// Reads back a float that may be NaN ("no value": no trial converged). JSON has no NaN,
/// and serde_json writes one as `null`; this reads that `null` as NaN again, so a saved
/// report deserializes to what was saved.
pub fn nan_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    Ok(Option::<f32>::deserialize(d)?.unwrap_or(f32::NAN))
}

/// How one trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The task was done without collision.
    Success,
    /// A collision.
    Collision,
    /// The robot went where the task did not lead: a corridor of the junction other than
    /// the exit, a landmark other than the expected one, or out of the route.
    WrongWay,
    /// The time cap passed (stalled in a corner, a junction or a dead end).
    Timeout,
}

/// Trials of one family (door actions, legs, turnarounds, laps) and their failures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrialStats {
    /// Trials run.
    pub trials: usize,
    /// Trials that did not succeed.
    pub fails: usize,
    /// Of the fails: collisions.
    pub collisions: usize,
    /// Of the fails: a wrong corridor or landmark.
    pub wrong_way: usize,
    /// Of the fails: the time cap.
    pub timeouts: usize,
    /// Trials whose route turns round in a dead end (legs only).
    pub dead_end_trials: usize,
    /// Of those, the failed ones.
    pub dead_end_fails: usize,
    /// Mean simulated seconds of the successful trials (0 without any).
    pub mean_time_s: f32,
    /// `fails / trials` (0 without trials), kept in step by [`TrialStats::record`] and
    /// [`TrialStats::merge`] so that the report carries it.
    pub fail_rate: f32,
}

impl TrialStats {
    /// Counts one trial that took `time_s` simulated seconds; `dead_end` says whether its
    /// route turned round in a dead end.
    pub fn record(&mut self, outcome: Outcome, time_s: f32, dead_end: bool) {
        let ok = self.trials - self.fails;
        self.trials += 1;
        self.dead_end_trials += usize::from(dead_end);
        match outcome {
            Outcome::Success => {
                self.mean_time_s = (self.mean_time_s * ok as f32 + time_s) / (ok + 1) as f32;
            }
            Outcome::Collision => self.collisions += 1,
            Outcome::WrongWay => self.wrong_way += 1,
            Outcome::Timeout => self.timeouts += 1,
        }
        if outcome != Outcome::Success {
            self.fails += 1;
            self.dead_end_fails += usize::from(dead_end);
        }
        self.fail_rate = self.rate();
    }

    /// Successful trials.
    pub fn successes(&self) -> usize {
        self.trials - self.fails
    }

    /// `fails / trials`, 0 without trials.
    pub fn rate(&self) -> f32 {
        if self.trials == 0 {
            0.0
        } else {
            self.fails as f32 / self.trials as f32
        }
    }

    /// Adds another batch.
    pub fn merge(&mut self, o: &TrialStats) {
        let (a, b) = (self.successes() as f32, o.successes() as f32);
        self.mean_time_s = if a + b > 0.0 {
            (self.mean_time_s * a + o.mean_time_s * b) / (a + b)
        } else {
            0.0
        };
        self.trials += o.trials;
        self.fails += o.fails;
        self.collisions += o.collisions;
        self.wrong_way += o.wrong_way;
        self.timeouts += o.timeouts;
        self.dead_end_trials += o.dead_end_trials;
        self.dead_end_fails += o.dead_end_fails;
        self.fail_rate = self.rate();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_and_merges_pool_the_success_times() {
        let mut a = TrialStats::default();
        a.record(Outcome::Success, 2.0, false);
        a.record(Outcome::Collision, 9.0, true);
        a.record(Outcome::Success, 4.0, true);
        assert_eq!(
            (
                a.trials,
                a.fails,
                a.collisions,
                a.dead_end_trials,
                a.dead_end_fails
            ),
            (3, 1, 1, 2, 1)
        );
        assert!((a.mean_time_s - 3.0).abs() < 1e-6 && (a.fail_rate - 1.0 / 3.0).abs() < 1e-6);
        let mut b = TrialStats::default();
        b.record(Outcome::Success, 6.0, false);
        b.record(Outcome::Timeout, 60.0, false);
        b.record(Outcome::WrongWay, 1.0, false);
        a.merge(&b);
        assert_eq!((a.trials, a.fails, a.timeouts, a.wrong_way), (6, 3, 1, 1));
        // (2 + 4 + 6) / 3 successes.
        assert!((a.mean_time_s - 4.0).abs() < 1e-6 && (a.fail_rate - 0.5).abs() < 1e-6);
        let mut empty = TrialStats::default();
        empty.merge(&TrialStats::default());
        assert_eq!((empty.mean_time_s, empty.fail_rate), (0.0, 0.0));
    }
}
