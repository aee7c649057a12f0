//! The data set (§B.1–B.1.1): rows of thirteen readings and the true pose, their CSV
//! file, the 64 % / 16 % / 20 % train / validation / test split, and the per-column
//! scaler fitted on the training part only.
//!
//! CSV: a header `ir0,…,ir7,us0,…,us4,x,y,theta`, then one row per line; readings in the
//! devices' units (infrared counts, ultrasonic metres), pose in metres and radians.
//! Floats are written in Rust's shortest round-trip form, so a file reads back exactly.

use std::fmt::Write as _;
use std::path::Path;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_pcg::Pcg32;
use sim::Pose;

use crate::INPUTS;

/// Readings of one row, in [`sim::KHEPERA_SENSOR_ANGLES`] order.
pub type Readings = [f32; INPUTS];

/// The largest data set file read: 256 MiB (a row is about 200 bytes, so over a million
/// rows; the default collection is far smaller).
pub const MAX_FILE_BYTES: u64 = 256 * files::MIB;

/// The column names of the CSV file, in order.
pub const COLUMNS: [&str; INPUTS + 3] = [
    "ir0", "ir1", "ir2", "ir3", "ir4", "ir5", "ir6", "ir7", "us0", "us1", "us2", "us3", "us4", "x",
    "y", "theta",
];

/// Rows of readings with their true poses.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    readings: Vec<Readings>,
    poses: Vec<Pose>,
}

impl Dataset {
    /// An empty data set with room for `n` rows.
    pub fn with_capacity(n: usize) -> Dataset {
        Dataset {
            readings: Vec::with_capacity(n),
            poses: Vec::with_capacity(n),
        }
    }

    /// Appends a row.
    pub fn push(&mut self, readings: Readings, pose: Pose) {
        self.readings.push(readings);
        self.poses.push(pose);
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// No rows?
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The readings, row by row.
    pub fn readings(&self) -> &[Readings] {
        &self.readings
    }

    /// The true poses, row by row.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// The rows at `idx`, in that order.
    pub fn select(&self, idx: &[usize]) -> Dataset {
        let mut out = Dataset::with_capacity(idx.len());
        for &i in idx {
            out.push(self.readings[i], self.poses[i]);
        }
        out
    }

    /// FNV-1a over the bits of every value: identifies the data a model was trained on.
    pub fn fingerprint(&self) -> u64 {
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        let mut eat = |v: f32| {
            h ^= v.to_bits() as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        };
        for (r, p) in self.readings.iter().zip(&self.poses) {
            r.iter().for_each(|&v| eat(v));
            [p.x, p.y, p.theta].into_iter().for_each(&mut eat);
        }
        h
    }

    /// The CSV text (see the module doc).
    pub fn to_csv(&self) -> String {
        let mut out = COLUMNS.join(",");
        out.push('\n');
        for (r, p) in self.readings.iter().zip(&self.poses) {
            for v in r {
                let _ = write!(out, "{v},");
            }
            let _ = writeln!(out, "{},{},{}", p.x, p.y, p.theta);
        }
        out
    }

    /// Writes the CSV file.
    pub fn save(&self, path: &Path) -> crate::Result<()> {
        Ok(files::write(path, self.to_csv().as_bytes())?)
    }

    /// Reads a CSV file (a regular file of at most [`MAX_FILE_BYTES`]).
    pub fn load(path: &Path) -> crate::Result<Dataset> {
        let name = path.display().to_string();
        let text = files::read(path, MAX_FILE_BYTES, "a data set")?;
        Dataset::from_csv(&name, &text)
    }

    /// Parses CSV bytes; `source` names them in errors. Refuses a missing or wrong
    /// header, a row with the wrong number of fields, a field that is not a finite
    /// number, and an empty file, naming the line (and the column).
    pub fn from_csv(source: &str, bytes: &[u8]) -> crate::Result<Dataset> {
        let err = |line: usize, message: String| crate::Error::Csv {
            path: source.to_string(),
            line,
            message,
        };
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let line = 1 + bytes[..e.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            err(line, "not UTF-8 text".into())
        })?;
        let mut lines = text.lines().enumerate();
        let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
        let want = COLUMNS.join(",");
        if header != want {
            return Err(err(
                1,
                format!("the header must be `{want}`, found `{header}`"),
            ));
        }
        let mut data = Dataset::default();
        for (i, line) in lines {
            let n = i + 1;
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            let mut values = [0.0f32; INPUTS + 3];
            let mut count = 0;
            for (k, field) in line.split(',').enumerate() {
                if k >= values.len() {
                    count = k + 1;
                    continue;
                }
                let v: f32 = field.trim().parse().map_err(|_| {
                    err(
                        n,
                        format!(
                            "column {} (`{}`): `{field}` is not a number",
                            k + 1,
                            COLUMNS[k]
                        ),
                    )
                })?;
                if !v.is_finite() {
                    return Err(err(
                        n,
                        format!(
                            "column {} (`{}`): `{field}` is not finite",
                            k + 1,
                            COLUMNS[k]
                        ),
                    ));
                }
                values[k] = v;
                count = k + 1;
            }
            if count != values.len() {
                return Err(err(n, format!("{count} fields, expected {}", values.len())));
            }
            let mut r = [0.0f32; INPUTS];
            r.copy_from_slice(&values[..INPUTS]);
            data.push(
                r,
                Pose::new(values[INPUTS], values[INPUTS + 1], values[INPUTS + 2]),
            );
        }
        if data.is_empty() {
            return Err(err(1, "no data rows".into()));
        }
        Ok(data)
    }
}

/// Row indices of the three parts (§B.1.1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Split {
    /// 64 % of the rows.
    pub train: Vec<usize>,
    /// 16 %.
    pub validation: Vec<usize>,
    /// 20 %.
    pub test: Vec<usize>,
}

/// The thesis' split, done as scikit-learn's `train_test_split` twice: shuffle the rows
/// (seeded), take 20 % (rounded up) as the test part, then 20 % of the rest (rounded up)
/// as the validation part; the remaining 64 % train.
pub fn split(n: usize, seed: u64) -> Split {
    let mut idx: Vec<usize> = (0..n).collect();
    idx.shuffle(&mut Pcg32::seed_from_u64(seed));
    let n_test = n.div_ceil(5);
    let n_val = (n - n_test).div_ceil(5);
    let test = idx[..n_test].to_vec();
    let validation = idx[n_test..n_test + n_val].to_vec();
    let train = idx[n_test + n_val..].to_vec();
    Split {
        train,
        validation,
        test,
    }
}

/// Per-column standardisation `(v − mean) / sd` (scikit-learn's `StandardScaler`), fitted
/// on the training rows only (§B.1.1: "transforming all the data to the same resolution").
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scaler {
    /// Column means.
    pub mean: Vec<f32>,
    /// Column standard deviations (1 where a column is constant).
    pub sd: Vec<f32>,
}

impl Scaler {
    /// Fits the scaler on `rows` (each of the same length). An empty set gives the
    /// identity of width `width`.
    pub fn fit<R: AsRef<[f32]>>(rows: &[R], width: usize) -> Scaler {
        let n = rows.len().max(1) as f64;
        let mut mean = vec![0.0f64; width];
        for r in rows {
            for (m, &v) in mean.iter_mut().zip(r.as_ref()) {
                *m += v as f64;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n);
        let mut var = vec![0.0f64; width];
        for r in rows {
            for ((s, &v), m) in var.iter_mut().zip(r.as_ref()).zip(&mean) {
                *s += (v as f64 - m).powi(2);
            }
        }
        let sd = var.iter().map(|s| {
            let sd = (s / n).sqrt();
            if sd > 1e-12 { sd as f32 } else { 1.0 }
        });
        Scaler {
            mean: mean.iter().map(|&m| m as f32).collect(),
            sd: sd.collect(),
        }
    }

    /// Scales one row in place.
    pub fn apply(&self, row: &mut [f32]) {
        for ((v, m), s) in row.iter_mut().zip(&self.mean).zip(&self.sd) {
            *v = (*v - m) / s;
        }
    }

    /// Undoes [`Scaler::apply`] in place.
    pub fn invert(&self, row: &mut [f32]) {
        for ((v, m), s) in row.iter_mut().zip(&self.mean).zip(&self.sd) {
            *v = *v * s + m;
        }
    }

    /// Width (number of columns).
    pub fn width(&self) -> usize {
        self.mean.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> Dataset {
        let mut d = Dataset::default();
        for i in 0..10 {
            let mut r = [0.0f32; INPUTS];
            r.iter_mut()
                .enumerate()
                .for_each(|(k, v)| *v = (i * 13 + k) as f32 * 0.1 + 1.0 / 3.0);
            d.push(
                r,
                Pose::new(0.1 * i as f32, 1.0 / 7.0, -3.0 + i as f32 * 0.5),
            );
        }
        d
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]

        /// A data file with a few bytes changed, inserted or removed: a clean error naming
        /// the file, or a data set whose CSV loads back equal.
        #[test]
        fn mutated_csv_files_refuse_or_round_trip(
            edits in proptest::collection::vec((0u16..u16::MAX, 0u8..=255, 0u8..3), 1..6),
        ) {
            let mut bytes = tiny().to_csv().into_bytes();
            for (at, byte, kind) in edits {
                let i = at as usize % (bytes.len() + 1);
                match kind {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i, byte),
                    _ if i < bytes.len() => { bytes.remove(i); }
                    _ => {}
                }
            }
            match Dataset::from_csv("m.csv", &bytes) {
                Err(e) => proptest::prop_assert!(e.to_string().contains("m.csv"), "{e}"),
                Ok(d) => {
                    let again = Dataset::from_csv("again.csv", d.to_csv().as_bytes());
                    proptest::prop_assert_eq!(again.ok(), Some(d));
                }
            }
        }
    }

    #[test]
    fn csv_round_trips_exactly() {
        let d = tiny();
        let back = Dataset::from_csv("t.csv", d.to_csv().as_bytes()).expect("parses");
        assert_eq!(back, d);
        assert_eq!(back.fingerprint(), d.fingerprint());
    }

    #[track_caller]
    fn check_bad(text: &str, want: &str) {
        match Dataset::from_csv("bad.csv", text.as_bytes()) {
            Ok(_) => panic!("accepted {text:?}"),
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains(want), "`{msg}` lacks `{want}`");
            }
        }
    }

    #[test]
    fn malformed_csv_is_refused_with_its_line() {
        let header = COLUMNS.join(",");
        let good = tiny().to_csv();
        let row = good.lines().nth(1).expect("a row");
        check_bad("", "bad.csv, line 1: the header must be");
        check_bad("a,b\n1,2\n", "line 1: the header");
        check_bad(&format!("{header}\n"), "line 1: no data rows");
        check_bad(
            &format!("{header}\n{row}\n1,2,3\n"),
            "line 3: 3 fields, expected 16",
        );
        check_bad(&format!("{header}\n{row},4\n"), "line 2: 17 fields");
        let with = |k: usize, v: &str| {
            let mut f: Vec<&str> = row.split(',').collect();
            f[k] = v;
            f.join(",")
        };
        check_bad(
            &format!("{header}\n{}\n", with(1, "x")),
            "line 2: column 2 (`ir1`): `x` is not a number",
        );
        check_bad(
            &format!("{header}\n{row}\n{}\n", with(15, "NaN")),
            "line 3: column 16 (`theta`): `NaN` is not finite",
        );
        check_bad(
            &format!("{header}\n{row}\n\n{}\n", with(13, "inf")),
            "line 4: column 14 (`x`)",
        );
        let mut bytes = format!("{header}\n{row}\n").into_bytes();
        bytes.push(0xff);
        assert!(
            Dataset::from_csv("b", &bytes)
                .expect_err("binary")
                .to_string()
                .contains("line 3: not UTF-8")
        );
    }

    #[test]
    fn split_is_64_16_20_disjoint_and_seeded() {
        let s = split(59_000, 3);
        assert_eq!(
            (s.train.len(), s.validation.len(), s.test.len()),
            (37_760, 9_440, 11_800)
        );
        let mut all: Vec<usize> = s
            .train
            .iter()
            .chain(&s.validation)
            .chain(&s.test)
            .copied()
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..59_000).collect::<Vec<_>>());
        assert_eq!(split(59_000, 3), s);
        assert_ne!(split(59_000, 4).test, s.test);
    }

    #[test]
    fn scaler_standardises_the_training_columns() {
        let rows = vec![[1.0f32, 10.0, 5.0], [3.0, 30.0, 5.0]];
        let s = Scaler::fit(&rows, 3);
        assert_eq!(s.mean, vec![2.0, 20.0, 5.0]);
        assert_eq!(s.sd, vec![1.0, 10.0, 1.0]);
        let mut r = [3.0f32, 10.0, 5.0];
        s.apply(&mut r);
        assert_eq!(r, [1.0, -1.0, 0.0]);
        s.invert(&mut r);
        assert_eq!(r, [3.0, 10.0, 5.0]);
    }
}
