//! Range checks for configuration fields: the one error type every crate's
//! `Config::check` returns, naming the field, its range and the value, so that a NaN,
//! an infinity or a count that would exhaust memory is refused before work starts.
//!
//! The checks are small functions returning `Result<(), RangeError>`, chained with `?`
//! in a `check` method beside each `Config` (as `gridworld::Config::check` does).

use thiserror::Error;

/// A configuration value outside its range.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{name} must be in {range}, got {value}")]
pub struct RangeError {
    /// The field (or command-line flag) name.
    pub name: &'static str,
    /// The allowed range, written as an interval (`(0, 1]`, `1 ..= 100000`).
    pub range: String,
    /// The value found, as written by `Display`.
    pub value: String,
}

fn refuse(name: &'static str, range: String, value: impl ToString) -> RangeError {
    RangeError {
        name,
        range,
        value: value.to_string(),
    }
}

/// `value` is finite and in `[lo, hi]`.
pub fn within(name: &'static str, value: f32, lo: f32, hi: f32) -> Result<(), RangeError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(refuse(name, format!("[{lo}, {hi}]"), value))
    }
}

/// `value` is finite and in `(lo, hi]` (a rate that must not be zero, a positive time).
pub fn above(name: &'static str, value: f32, lo: f32, hi: f32) -> Result<(), RangeError> {
    if value.is_finite() && value > lo && value <= hi {
        Ok(())
    } else {
        Err(refuse(name, format!("({lo}, {hi}]"), value))
    }
}

/// `value` is a probability or a discount: finite, in `[0, 1]`.
pub fn unit(name: &'static str, value: f32) -> Result<(), RangeError> {
    within(name, value, 0.0, 1.0)
}

/// `value` is a learning rate: finite, in `(0, 1]`.
pub fn rate(name: &'static str, value: f32) -> Result<(), RangeError> {
    above(name, value, 0.0, 1.0)
}

/// `value` is finite and its magnitude at most `max` (an initial value, a reward).
pub fn finite(name: &'static str, value: f32, max: f32) -> Result<(), RangeError> {
    within(name, value, -max, max)
}

/// A count in `lo ..= hi`.
pub fn count(name: &'static str, value: u64, lo: u64, hi: u64) -> Result<(), RangeError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(refuse(name, format!("{lo} ..= {hi}"), value))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn refused(r: Result<(), RangeError>, expect: &str) {
        assert_eq!(r.expect_err(expect).to_string(), expect);
    }

    #[test]
    fn values_outside_their_range_are_named() {
        assert_eq!(rate("alpha", 1.0), Ok(()));
        refused(rate("alpha", 0.0), "alpha must be in (0, 1], got 0");
        refused(rate("alpha", f32::NAN), "alpha must be in (0, 1], got NaN");
        assert_eq!(unit("gamma", 0.0), Ok(()));
        refused(unit("gamma", 2.0), "gamma must be in [0, 1], got 2");
        refused(unit("epsilon", -1.0), "epsilon must be in [0, 1], got -1");
        refused(
            finite("q_init", f32::INFINITY, 1e6),
            "q_init must be in [-1000000, 1000000], got inf",
        );
        assert_eq!(count("episodes", 100_000, 1, 100_000), Ok(()));
        refused(
            count("episodes", u64::MAX, 1, 100_000),
            "episodes must be in 1 ..= 100000, got 18446744073709551615",
        );
        refused(
            count("episodes", 0, 1, 100_000),
            "episodes must be in 1 ..= 100000, got 0",
        );
        refused(
            above("cap_s", -0.0, 0.0, 10.0),
            "cap_s must be in (0, 10], got -0",
        );
    }
}
