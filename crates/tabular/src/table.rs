//! The [`Table`]: a dense, row-major state × action array of `f32` that also records
//! which states have been *touched* (written at least once), so that it can be saved
//! sparsely, and carries a small list of metadata strings (a skill's name, its ρ, the
//! discretizer it belongs to …) that travel with it in the file.

use crate::format::{self, Format, TableError};
use std::path::Path;

/// A state × action table of `f32` values (Q values, R values, rewards …).
///
/// Values are stored row-major: the row of state `s` is `values[s·A .. (s+1)·A]`.
/// A state is *touched* once any of its values has been written through [`Table::set`],
/// [`Table::row_mut`] or [`Table::mark_touched`] (the learners in this crate write
/// through these). Untouched rows always hold the table's fill value, which is what lets
/// the sparse file form store touched rows only and still round-trip exactly.
///
/// Indices out of range are programming errors and panic like slice indexing does.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    states: usize,
    actions: usize,
    fill: f32,
    values: Vec<f32>,
    touched: Vec<u64>,
    touched_count: usize,
    meta: Vec<(String, String)>,
}

impl Table {
    /// A table of `states × actions` zeros, nothing touched.
    pub fn new(states: usize, actions: usize) -> Table {
        Table::filled(states, actions, 0.0)
    }

    /// A table of `states × actions` copies of `value` (the *fill value*), nothing
    /// touched.
    pub fn filled(states: usize, actions: usize, value: f32) -> Table {
        Table {
            states,
            actions,
            fill: value,
            values: vec![value; states * actions],
            touched: vec![0; states.div_ceil(64)],
            touched_count: 0,
            meta: Vec::new(),
        }
    }

    /// Builds a table from its parts; used by the file loader, which has validated them.
    pub(crate) fn from_parts(
        states: usize,
        actions: usize,
        fill: f32,
        values: Vec<f32>,
        touched_states: &[usize],
        meta: Vec<(String, String)>,
    ) -> Table {
        let mut table = Table {
            states,
            actions,
            fill,
            values,
            touched: vec![0; states.div_ceil(64)],
            touched_count: 0,
            meta,
        };
        for &s in touched_states {
            table.mark_touched(s);
        }
        table
    }

    /// Number of states (rows).
    pub fn states(&self) -> usize {
        self.states
    }

    /// Number of actions (columns).
    pub fn actions(&self) -> usize {
        self.actions
    }

    /// The value every untouched row holds (the constructor's `value`).
    pub fn fill(&self) -> f32 {
        self.fill
    }

    /// The value of action `a` in state `s`.
    #[inline]
    pub fn get(&self, s: usize, a: usize) -> f32 {
        assert!(
            a < self.actions,
            "action {a} out of range 0..{}",
            self.actions
        );
        self.values[s * self.actions + a]
    }

    /// Sets the value of action `a` in state `s` and marks `s` touched.
    #[inline]
    pub fn set(&mut self, s: usize, a: usize, v: f32) {
        assert!(
            a < self.actions,
            "action {a} out of range 0..{}",
            self.actions
        );
        self.mark_touched(s);
        self.values[s * self.actions + a] = v;
    }

    /// The values of all actions in state `s`.
    #[inline]
    pub fn row(&self, s: usize) -> &[f32] {
        let start = s * self.actions;
        &self.values[start..start + self.actions]
    }

    /// The values of all actions in state `s`, writable; marks `s` touched (a caller
    /// that only reads should use [`Table::row`]).
    #[inline]
    pub fn row_mut(&mut self, s: usize) -> &mut [f32] {
        self.mark_touched(s);
        let start = s * self.actions;
        &mut self.values[start..start + self.actions]
    }

    /// All values, row-major (`states × actions`).
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// The greedy action of state `s`: the arg-max of its row, ties broken toward the
    /// lowest index so that the choice is deterministic. A table with zero actions
    /// answers 0.
    #[inline]
    pub fn best_action(&self, s: usize) -> usize {
        let row = self.row(s);
        let mut best = 0;
        let mut best_value = f32::NEG_INFINITY;
        for (a, &v) in row.iter().enumerate() {
            if v > best_value {
                best = a;
                best_value = v;
            }
        }
        best
    }

    /// The largest value in the row of state `s` (`max_a Q(s, a)`); `-∞` for a table
    /// with zero actions. NaN entries are ignored.
    #[inline]
    pub fn max(&self, s: usize) -> f32 {
        self.row(s)
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max)
    }

    /// Whether state `s` has been written.
    #[inline]
    pub fn is_touched(&self, s: usize) -> bool {
        assert!(s < self.states, "state {s} out of range 0..{}", self.states);
        self.touched[s / 64] & (1 << (s % 64)) != 0
    }

    /// How many states have been written.
    pub fn touched_count(&self) -> usize {
        self.touched_count
    }

    /// Marks state `s` touched without changing its values.
    #[inline]
    pub fn mark_touched(&mut self, s: usize) {
        assert!(s < self.states, "state {s} out of range 0..{}", self.states);
        let word = &mut self.touched[s / 64];
        let bit = 1u64 << (s % 64);
        if *word & bit == 0 {
            *word |= bit;
            self.touched_count += 1;
        }
    }

    /// The touched states in increasing order.
    pub fn touched_states(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.states).filter(|&s| self.is_touched(s))
    }

    /// The metadata as `(key, value)` pairs, in insertion order. Keys are unique.
    ///
    /// Metadata is free-form UTF-8 carried in the file header, e.g. `("name",
    /// "forward")`, `("rho", "12.5")`, `("discretizer", "table-3.2")`. Numbers are stored
    /// as text; the caller chooses the spelling (use `{}` on an `f32` for an exact
    /// round-trip).
    pub fn meta(&self) -> &[(String, String)] {
        &self.meta
    }

    /// The value stored under `key`, if any.
    pub fn meta_value(&self, key: &str) -> Option<&str> {
        self.meta
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Stores `value` under `key`, replacing an earlier value of the same key.
    pub fn set_meta(&mut self, key: impl Into<String>, value: impl Into<String>) {
        let key = key.into();
        let value = value.into();
        match self.meta.iter_mut().find(|(k, _)| *k == key) {
            Some(entry) => entry.1 = value,
            None => self.meta.push((key, value)),
        }
    }

    /// Removes `key` from the metadata; answers whether it was there.
    pub fn remove_meta(&mut self, key: &str) -> bool {
        let before = self.meta.len();
        self.meta.retain(|(k, _)| k != key);
        self.meta.len() != before
    }

    /// Writes the table in the file format of [`crate::format`].
    pub fn write(&self, w: &mut impl std::io::Write, format: Format) -> std::io::Result<()> {
        w.write_all(&self.to_bytes(format))
    }

    /// The table in the file format of [`crate::format`].
    pub fn to_bytes(&self, format: Format) -> Vec<u8> {
        format::encode(self, format)
    }

    /// Parses a table file; refuses a truncated, corrupted or malformed one with an
    /// error that names the byte offset or the field. Never panics.
    pub fn from_bytes(bytes: &[u8]) -> Result<Table, TableError> {
        format::decode(bytes)
    }

    /// Like [`Table::from_bytes`], and also refuses a table whose dimensions are not
    /// `states × actions` ([`TableError::Mismatch`]).
    pub fn from_bytes_expecting(
        bytes: &[u8],
        states: usize,
        actions: usize,
    ) -> Result<Table, TableError> {
        let table = format::decode(bytes)?;
        table.check_dimensions(states, actions)?;
        Ok(table)
    }

    /// `Ok` if the table is `states × actions`, else a [`TableError::Mismatch`] naming
    /// the field that differs.
    pub fn check_dimensions(&self, states: usize, actions: usize) -> Result<(), TableError> {
        if self.states != states {
            return Err(TableError::Mismatch {
                field: "states",
                expected: states as u64,
                found: self.states as u64,
            });
        }
        if self.actions != actions {
            return Err(TableError::Mismatch {
                field: "actions",
                expected: actions as u64,
                found: self.actions as u64,
            });
        }
        Ok(())
    }

    /// Reads a table file (a regular file of at most [`format::MAX_FILE_BYTES`]); errors
    /// name the file.
    pub fn read_file(path: impl AsRef<Path>) -> Result<Table, TableError> {
        let path = path.as_ref();
        let bytes = files::read(path, format::MAX_FILE_BYTES, "a table file")?;
        format::decode(&bytes).map_err(|e| e.in_file(path))
    }

    /// The first value (state, action, value) that is NaN or infinite, in row-major order.
    pub fn first_non_finite(&self) -> Option<(usize, usize, f32)> {
        let i = self.values.iter().position(|v| !v.is_finite())?;
        Some((i / self.actions, i % self.actions, self.values[i]))
    }

    /// Reads a table file and checks its dimensions; errors name the file.
    pub fn read_file_expecting(
        path: impl AsRef<Path>,
        states: usize,
        actions: usize,
    ) -> Result<Table, TableError> {
        let path = path.as_ref();
        let table = Table::read_file(path)?;
        table
            .check_dimensions(states, actions)
            .map_err(|e| e.in_file(path))?;
        Ok(table)
    }

    /// Writes a table file atomically through [`files::write`]: a reader never sees half
    /// a file, and a failed write leaves the previous file. A table holding NaN or an
    /// infinity is refused (the loader would refuse it) and nothing is written.
    pub fn write_file(&self, path: impl AsRef<Path>, format: Format) -> Result<(), TableError> {
        let path = path.as_ref();
        files::write(path, &self.file_bytes(path, format)?)?;
        Ok(())
    }

    /// The bytes [`Table::write_file`] would write to `path`, for a caller that writes
    /// several files together (`files::Batch`); the same refusals, naming `path`.
    pub fn file_bytes(&self, path: &Path, format: Format) -> Result<Vec<u8>, TableError> {
        if let Some((state, action, value)) = self.first_non_finite() {
            return Err(TableError::NotFinite {
                state,
                action,
                value,
            }
            .in_file(path));
        }
        if !self.fill.is_finite() {
            return Err(TableError::Field {
                offset: 20,
                field: "fill value",
                reason: format!(
                    "{} is not a finite number; the table is not written",
                    self.fill
                ),
            }
            .in_file(path));
        }
        Ok(self.to_bytes(format))
    }
}
