//! The bounds of the command line's counts and times, and the parsers that enforce
//! them. Each bound keeps one run within this machine's memory and a day's time; the
//! core crates' `Config::check`s hold the same rules for their fields, these catch a
//! flag at parse time (exit status 2) with the flag's name and range.

use clap::builder::{RangedU64ValueParser, TypedValueParser, ValueParser};

/// A count flag in `lo ..= hi`.
pub fn count(lo: u64, hi: u64) -> RangedU64ValueParser<usize> {
    RangedU64ValueParser::<usize>::new().range(lo..=hi)
}

/// A `u64` count flag in `lo ..= hi`.
pub fn count_u64(lo: u64, hi: u64) -> RangedU64ValueParser<u64> {
    RangedU64ValueParser::<u64>::new().range(lo..=hi)
}

/// A time in seconds, finite and in `(0, hi]`.
pub fn seconds(hi: f64) -> ValueParser {
    ValueParser::new(
        clap::builder::StringValueParser::new().try_map(move |s: String| {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| format!("{s:?} is not a number of seconds"))?;
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(v)
            } else {
                Err(format!("{s} is outside (0, {hi}] seconds"))
            }
        }),
    )
}

/// Training episodes of the high level: [`hierarchy::MAX_EPISODES`].
pub const EPISODES: u64 = hierarchy::MAX_EPISODES as u64;
/// Random mazes in one run (`unseen --mazes`, `skills eval --random`): 1000.
pub const MAZES: u64 = 1000;
/// Trials per door, leg or dead end (`skills eval --per-action`): [`skills::pipeline::MAX_TRIALS`].
pub const TRIALS: u64 = skills::pipeline::MAX_TRIALS as u64;
/// Restarts of a training phase: [`skills::pipeline::MAX_RESTARTS`].
pub const RESTARTS: u64 = skills::pipeline::MAX_RESTARTS as u64;
/// Control steps of one learning phase: [`skills::corridor::MAX_STEPS`].
pub const STEPS: u64 = skills::corridor::MAX_STEPS;
/// Wall-clock seconds of `bench`: one hour.
pub const BENCH_SECONDS: f64 = 3600.0;
