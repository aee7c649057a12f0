//! The regression network of §B.2 on candle's CPU backend: 13 inputs, eight fully
//! connected hidden layers of 250, 220, 200, 180, 160, 140, 120 and 100 ReLU units, and a
//! linear output layer of 4 (the pose encoding of [`crate::target`]); He-uniform initial
//! weights (`U(±√(6/fan_in))`, Keras' `he_uniform`) and zero biases, Adam, mean squared
//! error, and Keras' `ReduceLROnPlateau` on the validation loss down to 1e-5. The best
//! epoch's weights (lowest validation loss) are kept.
//!
//! The initial weights and the batch order come from `Pcg32::seed_from_u64(seed)`, not
//! from candle's own generator (which cannot be seeded on the CPU).

use std::path::Path;
use std::time::Instant;

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use sim::Pose;

use crate::data::{Dataset, Scaler, Split};
use crate::target::{Encoding, pose_error};
use crate::{INPUTS, OUTPUTS};

/// The largest model file read: 64 MiB (the §B.2 network's weights as JSON are well
/// under a megabyte).
pub const MAX_FILE_BYTES: u64 = 64 * files::MIB;

/// The hidden layer sizes of §B.2.
pub const HIDDEN: [usize; 8] = [250, 220, 200, 180, 160, 140, 120, 100];

/// Training parameters; `Default` is §B.2 where the thesis says, and a choice named here
/// where it does not.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainConfig {
    /// Hidden layer sizes (§B.2: [`HIDDEN`]).
    pub hidden: Vec<usize>,
    /// Most epochs (the thesis ran 1500 on a faster machine; 2 cores here: see the CLI).
    pub epochs: usize,
    /// Rows per Adam step (the thesis does not say; 64).
    pub batch_size: usize,
    /// Initial learning rate (Fig. B.3b: 0.001).
    pub lr: f64,
    /// Factor applied to the learning rate on a plateau (not given; 0.5).
    pub lr_factor: f64,
    /// Epochs without a validation improvement before the rate drops (not given; 5).
    pub lr_patience: usize,
    /// The floor of the learning rate (§B.3: 0.00001).
    pub min_lr: f64,
    /// A validation loss must fall by more than this to count as better (Keras: 1e-4).
    pub min_delta: f64,
    /// Stop after this many epochs without improvement once the rate is at its floor.
    pub stop_patience: usize,
    /// Stop after this many seconds of training (wall-clock), whatever the epoch.
    pub time_limit_s: f64,
    /// Seed of the initial weights and batch order.
    pub seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            hidden: HIDDEN.to_vec(),
            epochs: 200,
            batch_size: 64,
            lr: 1e-3,
            lr_factor: 0.5,
            lr_patience: 5,
            min_lr: 1e-5,
            min_delta: 1e-4,
            stop_patience: 10,
            time_limit_s: 14.0 * 60.0,
            seed: 1,
        }
    }
}

impl TrainConfig {
    /// Checks every field's range: 1 to 16 hidden layers of 1 ..= 4096 units, 1 ..=
    /// 100 000 epochs, a batch of 1 ..= 65 536 rows, learning rates in (0, 1] with the
    /// floor at most the start, a factor in (0, 1), patiences and a time limit within a
    /// day. The error names the field, its range and the value.
    pub fn check(&self) -> Result<(), bounds::RangeError> {
        bounds::count("hidden layers", self.hidden.len() as u64, 1, 16)?;
        for &h in &self.hidden {
            bounds::count("hidden units", h as u64, 1, 4096)?;
        }
        bounds::count("epochs", self.epochs as u64, 1, 100_000)?;
        bounds::count("batch_size", self.batch_size as u64, 1, 65_536)?;
        let f = |x: f64| x as f32;
        bounds::rate("lr", f(self.lr))?;
        bounds::above("min_lr", f(self.min_lr), 0.0, f(self.lr))?;
        bounds::above("lr_factor", f(self.lr_factor), 0.0, 0.999_999)?;
        bounds::count("lr_patience", self.lr_patience as u64, 0, 100_000)?;
        bounds::within("min_delta", f(self.min_delta), 0.0, 1.0)?;
        bounds::count("stop_patience", self.stop_patience as u64, 0, 100_000)?;
        bounds::above("time_limit_s", f(self.time_limit_s), 0.0, 86_400.0)?;
        Ok(())
    }
}

/// One epoch's record (Fig. B.3–B.4 curves).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Epoch {
    /// 1-based epoch number.
    pub epoch: usize,
    /// Learning rate used in this epoch.
    pub lr: f64,
    /// Mean training loss over the epoch's batches (scaled targets).
    pub train_loss: f64,
    /// Validation loss after the epoch.
    pub val_loss: f64,
    /// Validation mean position error after the epoch, centimetres.
    pub val_position_cm: f64,
    /// Validation mean heading error after the epoch, degrees.
    pub val_heading_deg: f64,
    /// Wall-clock seconds since training began.
    pub seconds: f64,
}

/// How training went.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TrainReport {
    /// Every epoch.
    pub epochs: Vec<Epoch>,
    /// The epoch whose weights were kept.
    pub best_epoch: usize,
    /// Why training stopped: `"epochs"`, `"plateau"` or `"time limit"`.
    pub stopped_by: String,
    /// Wall-clock seconds of the whole training.
    pub seconds: f64,
    /// Number of trainable parameters.
    pub parameters: usize,
}

/// A trained network with the scalers and encoding it needs (the model file).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Model {
    /// File format tag, `"hrlnav-localise-model"`.
    pub format: String,
    /// Layer widths, input first: `[13, 250, …, 100, 4]`.
    pub sizes: Vec<usize>,
    /// Per layer, the weights row-major `(out, in)`.
    pub weights: Vec<Vec<f32>>,
    /// Per layer, the biases.
    pub biases: Vec<Vec<f32>>,
    /// Scaler of the readings (fitted on the training part).
    pub input_scaler: Scaler,
    /// Scaler of the encoded targets (fitted on the training part).
    pub output_scaler: Scaler,
    /// Symmetry centre of the arena, metres.
    pub centre: (f32, f32),
    /// Rotational symmetry order of the arena.
    pub symmetry: u32,
    /// Seed of the train/validation/test split it was trained with.
    pub split_seed: u64,
    /// Rows of the data set it was trained on.
    pub data_rows: usize,
    /// [`Dataset::fingerprint`] of that data set.
    pub data_fingerprint: u64,
}

/// The format tag of model files.
pub const MODEL_FORMAT: &str = "hrlnav-localise-model";

/// Per layer, the weights (row-major) and the biases, as plain vectors.
type Snapshot = (Vec<Vec<f32>>, Vec<Vec<f32>>);

/// The network's parameters as candle variables.
struct Net {
    layers: Vec<(Var, Var)>,
}

impl Net {
    /// He-uniform weights, zero biases, drawn from `rng`.
    fn init(sizes: &[usize], rng: &mut Pcg32, dev: &Device) -> crate::Result<Net> {
        let mut layers = Vec::new();
        for w in sizes.windows(2) {
            let (fan_in, fan_out) = (w[0], w[1]);
            let limit = (6.0 / fan_in as f64).sqrt() as f32;
            let data: Vec<f32> = (0..fan_in * fan_out)
                .map(|_| rng.random_range(-limit..limit))
                .collect();
            let weight = Var::from_tensor(&Tensor::from_vec(data, (fan_out, fan_in), dev)?)?;
            let bias = Var::zeros(fan_out, DType::F32, dev)?;
            layers.push((weight, bias));
        }
        Ok(Net { layers })
    }

    fn from_model(m: &Model, dev: &Device) -> crate::Result<Net> {
        let mut layers = Vec::new();
        for (i, w) in m.sizes.windows(2).enumerate() {
            let weight = Var::from_tensor(&Tensor::from_slice(&m.weights[i], (w[1], w[0]), dev)?)?;
            let bias = Var::from_tensor(&Tensor::from_slice(&m.biases[i], w[1], dev)?)?;
            layers.push((weight, bias));
        }
        Ok(Net { layers })
    }

    fn forward(&self, x: &Tensor) -> crate::Result<Tensor> {
        let mut x = x.clone();
        let last = self.layers.len().saturating_sub(1);
        for (i, (w, b)) in self.layers.iter().enumerate() {
            x = x
                .matmul(&w.as_tensor().t()?)?
                .broadcast_add(b.as_tensor())?;
            if i < last {
                x = x.relu()?;
            }
        }
        Ok(x)
    }

    fn vars(&self) -> Vec<Var> {
        self.layers
            .iter()
            .flat_map(|(w, b)| [w.clone(), b.clone()])
            .collect()
    }

    fn snapshot(&self) -> crate::Result<Snapshot> {
        let mut ws = Vec::new();
        let mut bs = Vec::new();
        for (w, b) in &self.layers {
            ws.push(w.as_tensor().flatten_all()?.to_vec1::<f32>()?);
            bs.push(b.as_tensor().to_vec1::<f32>()?);
        }
        Ok((ws, bs))
    }
}

/// Scaled inputs and targets of `data`, flattened row-major.
fn tensors_of(data: &Dataset, enc: &Encoding, sin: &Scaler, sout: &Scaler) -> (Vec<f32>, Vec<f32>) {
    let mut x = Vec::with_capacity(data.len() * INPUTS);
    let mut y = Vec::with_capacity(data.len() * OUTPUTS);
    for (r, &p) in data.readings().iter().zip(data.poses()) {
        let mut r = *r;
        sin.apply(&mut r);
        x.extend_from_slice(&r);
        let mut t = enc.encode(p);
        sout.apply(&mut t);
        y.extend_from_slice(&t);
    }
    (x, y)
}

/// Mean position (cm) and heading (deg) error of scaled outputs `out` against `poses`.
fn mean_errors(out: &[f32], poses: &[Pose], enc: &Encoding, sout: &Scaler) -> (f64, f64) {
    let (mut sp, mut sh) = (0.0f64, 0.0f64);
    for (o, &p) in out.chunks_exact(OUTPUTS).zip(poses) {
        let mut o = [o[0], o[1], o[2], o[3]];
        sout.invert(&mut o);
        let (d, h) = pose_error(enc, enc.decode(&o), p);
        sp += d as f64;
        sh += h as f64;
    }
    let n = poses.len().max(1) as f64;
    (100.0 * sp / n, (sh / n).to_degrees())
}

/// Trains the network on `data` split by `split` (the scalers are fitted on the training
/// rows only), reporting each epoch to `progress`.
pub fn train(
    data: &Dataset,
    split: &Split,
    split_seed: u64,
    enc: Encoding,
    cfg: &TrainConfig,
    progress: &mut dyn FnMut(&Epoch),
) -> crate::Result<(Model, TrainReport)> {
    cfg.check()?;
    if split.train.is_empty() || split.validation.is_empty() {
        return Err(crate::Error::Data(format!(
            "{} rows are too few to train: the training and validation parts must not be empty",
            data.len()
        )));
    }
    if cfg.batch_size == 0 {
        return Err(crate::Error::Data(
            "the batch size must be at least 1".into(),
        ));
    }
    let started = Instant::now();
    let dev = Device::Cpu;
    let train_set = data.select(&split.train);
    let val_set = data.select(&split.validation);
    let sin = Scaler::fit(train_set.readings(), INPUTS);
    let train_targets: Vec<[f32; OUTPUTS]> =
        train_set.poses().iter().map(|&p| enc.encode(p)).collect();
    let sout = Scaler::fit(&train_targets, OUTPUTS);
    let (xtr, ytr) = tensors_of(&train_set, &enc, &sin, &sout);
    let (xv, yv) = tensors_of(&val_set, &enc, &sin, &sout);
    let xv = Tensor::from_vec(xv, (val_set.len(), INPUTS), &dev)?;
    let yv = Tensor::from_vec(yv, (val_set.len(), OUTPUTS), &dev)?;

    let mut sizes = vec![INPUTS];
    sizes.extend(&cfg.hidden);
    sizes.push(OUTPUTS);
    let mut rng = Pcg32::seed_from_u64(cfg.seed);
    let net = Net::init(&sizes, &mut rng, &dev)?;
    let parameters = sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
    let params = ParamsAdamW {
        lr: cfg.lr,
        beta1: 0.9,
        beta2: 0.999,
        eps: 1e-7,
        weight_decay: 0.0,
    };
    let mut opt = AdamW::new(net.vars(), params)?;

    let n = train_set.len();
    let mut order: Vec<usize> = (0..n).collect();
    let mut bx = Vec::with_capacity(cfg.batch_size * INPUTS);
    let mut by = Vec::with_capacity(cfg.batch_size * OUTPUTS);
    let mut lr = cfg.lr;
    let mut best = (f64::INFINITY, 0usize, net.snapshot()?);
    let mut since_best = 0usize;
    let mut epochs = Vec::new();
    let mut stopped_by = "epochs";
    for epoch in 1..=cfg.epochs {
        order.shuffle(&mut rng);
        let mut sum = 0.0f64;
        for chunk in order.chunks(cfg.batch_size) {
            bx.clear();
            by.clear();
            for &i in chunk {
                bx.extend_from_slice(&xtr[i * INPUTS..(i + 1) * INPUTS]);
                by.extend_from_slice(&ytr[i * OUTPUTS..(i + 1) * OUTPUTS]);
            }
            let x = Tensor::from_slice(&bx, (chunk.len(), INPUTS), &dev)?;
            let y = Tensor::from_slice(&by, (chunk.len(), OUTPUTS), &dev)?;
            let loss = candle_nn::loss::mse(&net.forward(&x)?, &y)?;
            opt.backward_step(&loss)?;
            sum += loss.to_scalar::<f32>()? as f64 * chunk.len() as f64;
        }
        let out = net.forward(&xv)?;
        let val_loss = candle_nn::loss::mse(&out, &yv)?.to_scalar::<f32>()? as f64;
        let out = out.flatten_all()?.to_vec1::<f32>()?;
        let (val_position_cm, val_heading_deg) = mean_errors(&out, val_set.poses(), &enc, &sout);
        let e = Epoch {
            epoch,
            lr,
            train_loss: sum / n as f64,
            val_loss,
            val_position_cm,
            val_heading_deg,
            seconds: started.elapsed().as_secs_f64(),
        };
        epochs.push(e);
        progress(&e);
        if val_loss.is_finite() && val_loss < best.0 - cfg.min_delta {
            best = (val_loss, epoch, net.snapshot()?);
            since_best = 0;
        } else {
            since_best += 1;
            let at_floor = lr <= cfg.min_lr * (1.0 + 1e-9);
            if at_floor && since_best >= cfg.stop_patience {
                stopped_by = "plateau";
                break;
            }
            if !at_floor && since_best >= cfg.lr_patience {
                lr = (lr * cfg.lr_factor).max(cfg.min_lr);
                opt.set_learning_rate(lr);
                since_best = 0;
            }
        }
        if started.elapsed().as_secs_f64() >= cfg.time_limit_s {
            stopped_by = "time limit";
            break;
        }
    }
    let (_, best_epoch, (weights, biases)) = best;
    let model = Model {
        format: MODEL_FORMAT.to_string(),
        sizes,
        weights,
        biases,
        input_scaler: sin,
        output_scaler: sout,
        centre: enc.centre,
        symmetry: enc.symmetry,
        split_seed,
        data_rows: data.len(),
        data_fingerprint: data.fingerprint(),
    };
    let report = TrainReport {
        epochs,
        best_epoch,
        stopped_by: stopped_by.to_string(),
        seconds: started.elapsed().as_secs_f64(),
        parameters,
    };
    Ok((model, report))
}

impl Model {
    /// The encoding the model was trained with.
    pub fn encoding(&self) -> Encoding {
        Encoding {
            centre: self.centre,
            symmetry: self.symmetry,
        }
    }

    /// Estimated poses for every row of `data` (one of the `k` symmetric images each).
    pub fn predict(&self, data: &Dataset) -> crate::Result<Vec<Pose>> {
        let dev = Device::Cpu;
        let net = Net::from_model(self, &dev)?;
        let enc = self.encoding();
        let mut out = Vec::with_capacity(data.len());
        for rows in data.readings().chunks(4096) {
            let mut x = Vec::with_capacity(rows.len() * INPUTS);
            for r in rows {
                let mut r = *r;
                self.input_scaler.apply(&mut r);
                x.extend_from_slice(&r);
            }
            let y = net.forward(&Tensor::from_vec(x, (rows.len(), INPUTS), &dev)?)?;
            for o in y.flatten_all()?.to_vec1::<f32>()?.chunks_exact(OUTPUTS) {
                let mut o = [o[0], o[1], o[2], o[3]];
                self.output_scaler.invert(&mut o);
                out.push(enc.decode(&o));
            }
        }
        Ok(out)
    }

    /// The model as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Writes the model file.
    pub fn save(&self, path: &Path) -> crate::Result<()> {
        Ok(files::write(path, self.to_json().as_bytes())?)
    }

    /// Reads and checks a model file (a regular file of at most [`MAX_FILE_BYTES`]).
    pub fn load(path: &Path) -> crate::Result<Model> {
        let name = path.display().to_string();
        let text = files::read(path, MAX_FILE_BYTES, "a model file")?;
        Model::from_json(&name, &text)
    }

    /// Parses and checks model JSON; `source` names it in errors.
    pub fn from_json(source: &str, text: &[u8]) -> crate::Result<Model> {
        let bad = |message: String| crate::Error::Model {
            path: source.to_string(),
            message,
        };
        let m: Model = serde_json::from_slice(text)
            .map_err(|e| bad(format!("line {}, column {}: {e}", e.line(), e.column())))?;
        if m.format != MODEL_FORMAT {
            return Err(bad(format!(
                "format is `{}`, expected `{MODEL_FORMAT}`",
                m.format
            )));
        }
        if m.sizes.len() < 2 || m.sizes[0] != INPUTS || m.sizes[m.sizes.len() - 1] != OUTPUTS {
            return Err(bad(format!(
                "layer sizes {:?} must run from {INPUTS} to {OUTPUTS}",
                m.sizes
            )));
        }
        let layers = m.sizes.len() - 1;
        if m.weights.len() != layers || m.biases.len() != layers {
            return Err(bad(format!(
                "{layers} layers need {layers} weight and bias arrays"
            )));
        }
        for (i, w) in m.sizes.windows(2).enumerate() {
            if m.weights[i].len() != w[0] * w[1] || m.biases[i].len() != w[1] {
                return Err(bad(format!(
                    "layer {}: {} weights and {} biases, expected {} and {}",
                    i + 1,
                    m.weights[i].len(),
                    m.biases[i].len(),
                    w[0] * w[1],
                    w[1]
                )));
            }
            if m.weights[i]
                .iter()
                .chain(&m.biases[i])
                .any(|v| !v.is_finite())
            {
                return Err(bad(format!("layer {}: a weight is not finite", i + 1)));
            }
        }
        if m.input_scaler.width() != INPUTS
            || m.output_scaler.width() != OUTPUTS
            || m.input_scaler.sd.len() != INPUTS
            || m.output_scaler.sd.len() != OUTPUTS
        {
            return Err(bad("scaler widths do not match the layers".into()));
        }
        if m.symmetry == 0 {
            return Err(bad("symmetry must be at least 1".into()));
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arena::Arena;
    use crate::collect::{WanderConfig, collect};

    #[test]
    fn a_small_network_learns_the_pose_and_beats_the_mean() {
        let arena = Arena::thesis();
        let (data, _) = collect(
            &arena,
            &WanderConfig {
                rows: 2500,
                ..WanderConfig::default()
            },
            5,
            &mut |_| {},
        )
        .expect("collect");
        let s = crate::data::split(data.len(), 1);
        let enc = Encoding::of(&arena);
        let cfg = TrainConfig {
            hidden: vec![64, 64],
            epochs: 25,
            batch_size: 32,
            lr: 3e-3,
            ..TrainConfig::default()
        };
        let mut seen = 0;
        let (model, report) = train(&data, &s, 1, enc, &cfg, &mut |_| seen += 1).expect("train");
        assert_eq!(seen, report.epochs.len());
        let first = report.epochs[0].val_loss;
        let best = report.epochs[report.best_epoch - 1].val_loss;
        assert!(best < 0.7 * first, "validation loss {first} → {best}");
        // It beats the mean pose on the test rows.
        let test = data.select(&s.test);
        let net = model.predict(&test).expect("predict");
        let mean = crate::MeanPose::fit(&data.select(&s.train), enc).predict(&test);
        let err = |ps: &[Pose]| {
            ps.iter()
                .zip(test.poses())
                .map(|(&e, &t)| pose_error(&enc, e, t).0)
                .sum::<f32>()
                / test.len() as f32
        };
        assert!(
            err(&net) < 0.8 * err(&mean),
            "net {} vs mean {}",
            err(&net),
            err(&mean)
        );
        // The file round-trips and predicts the same.
        let back = Model::from_json("m", model.to_json().as_bytes()).expect("reloads");
        assert_eq!(back, model);
        assert_eq!(back.predict(&test).expect("predict"), net);
        // Same seed, same model.
        let (again, _) = train(&data, &s, 1, enc, &cfg, &mut |_| {}).expect("train");
        assert_eq!(again.weights, model.weights);
    }

    #[track_caller]
    fn check_bad_model(text: &str, want: &str) {
        let e = Model::from_json("m.json", text.as_bytes()).expect_err("refused");
        assert!(e.to_string().contains(want), "`{e}` lacks `{want}`");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]

        /// A model file with a few bytes changed, inserted or removed: a clean error naming
        /// the file, or a model whose file form loads back equal.
        #[test]
        fn mutated_model_files_refuse_or_round_trip(
            edits in proptest::collection::vec((0u16..u16::MAX, 0u8..=255, 0u8..3), 1..6),
        ) {
            let good = Model {
                format: MODEL_FORMAT.into(),
                sizes: vec![INPUTS, 3, OUTPUTS],
                weights: vec![vec![0.25; INPUTS * 3], vec![-0.5; 3 * OUTPUTS]],
                biases: vec![vec![0.125; 3], vec![0.0; OUTPUTS]],
                input_scaler: Scaler { mean: vec![0.0; INPUTS], sd: vec![1.0; INPUTS] },
                output_scaler: Scaler { mean: vec![0.0; OUTPUTS], sd: vec![1.0; OUTPUTS] },
                centre: (1.5, 1.5),
                symmetry: 4,
                split_seed: 1,
                data_rows: 1,
                data_fingerprint: 1,
            };
            let mut bytes = good.to_json().into_bytes();
            for (at, byte, kind) in edits {
                let i = at as usize % (bytes.len() + 1);
                match kind {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i, byte),
                    _ if i < bytes.len() => { bytes.remove(i); }
                    _ => {}
                }
            }
            match Model::from_json("m.json", &bytes) {
                Err(e) => proptest::prop_assert!(e.to_string().contains("m.json"), "{e}"),
                Ok(m) => {
                    let again = Model::from_json("again.json", m.to_json().as_bytes());
                    proptest::prop_assert!(again.is_ok(), "{:?}", again.err());
                    proptest::prop_assert_eq!(again.expect("checked").to_json(), m.to_json());
                }
            }
        }
    }

    #[test]
    fn malformed_model_files_are_refused() {
        check_bad_model("{", "m.json: line 1");
        check_bad_model("[]", "m.json");
        let s13 = Scaler {
            mean: vec![0.0; INPUTS],
            sd: vec![1.0; INPUTS],
        };
        let s4 = Scaler {
            mean: vec![0.0; OUTPUTS],
            sd: vec![1.0; OUTPUTS],
        };
        let good = Model {
            format: MODEL_FORMAT.into(),
            sizes: vec![INPUTS, OUTPUTS],
            weights: vec![vec![0.0; INPUTS * OUTPUTS]],
            biases: vec![vec![0.0; OUTPUTS]],
            input_scaler: s13,
            output_scaler: s4,
            centre: (1.5, 1.5),
            symmetry: 4,
            split_seed: 1,
            data_rows: 1,
            data_fingerprint: 1,
        };
        assert!(Model::from_json("m", good.to_json().as_bytes()).is_ok());
        let mut m = good.clone();
        m.weights[0].pop();
        check_bad_model(&m.to_json(), "layer 1: 51 weights");
        let mut m = good.clone();
        m.sizes = vec![12, 4];
        check_bad_model(&m.to_json(), "must run from 13 to 4");
        let mut m = good.clone();
        m.format = "x".into();
        check_bad_model(&m.to_json(), "format is `x`");
    }
}
