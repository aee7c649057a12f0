//! `hrlnav localise …`: Appendix B, the neural-network localisation of a Khepera IV from
//! its 8 infrared and 5 ultrasonic readings. `collect` runs the random wander and writes
//! the CSV data set (§B.1), `train` fits the §B.2 network and draws its curves
//! (Fig. B.3–B.4), `eval` reports test-set errors in centimetres and degrees next to the
//! mean-pose and k-nearest-neighbour baselines. All computing happens in the `localise`
//! crate; this module parses, shows progress, prints and draws.

use std::path::PathBuf;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use localise::report::{CollectReport, EvalReport, SetReport, SplitSizes, TrainRunReport};
use localise::{
    Arena, Dataset, Encoding, Evaluation, Knn, MeanPose, Model, TrainConfig, WanderConfig,
};

use crate::output::{CmdResult, Report};

/// Arguments of `hrlnav localise`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(clap::Subcommand)]
enum Cmd {
    /// Wander in the arena and log readings and true poses to CSV (§B.1).
    Collect(CollectArgs),
    /// Train the §B.2 network on a CSV data set; write the model, a report and curves.
    Train(TrainArgs),
    /// Test-set errors of the network and the two baselines (and on extra test sets).
    Eval(EvalArgs),
}

#[derive(clap::Args)]
struct CollectArgs {
    /// Output CSV file.
    #[arg(long)]
    out: PathBuf,
    /// Arena file (Fig. B.1: the 1 m square).
    #[arg(long, default_value = "mazes/arena/square.json")]
    arena: PathBuf,
    /// Rows to log (§B.1.1: 59 000).
    #[arg(long, default_value_t = 60_000)]
    rows: usize,
    /// Control steps (64 ms) between logged rows.
    #[arg(long, default_value_t = 5)]
    log_every: u32,
    /// Seed of the wander and of the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(clap::Args)]
struct TrainArgs {
    /// The CSV data set (`hrlnav localise collect`).
    #[arg(long)]
    data: PathBuf,
    /// Output directory: model.json, train.json, curves.svg.
    #[arg(long)]
    out: PathBuf,
    /// Arena file the data was collected in (its centre and symmetry).
    #[arg(long, default_value = "mazes/arena/square.json")]
    arena: PathBuf,
    /// Seed of the initial weights and the batch order.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seed of the 64/16/20 split.
    #[arg(long, default_value_t = 1)]
    split_seed: u64,
    /// Most epochs.
    #[arg(long, default_value_t = 200)]
    epochs: usize,
    /// Rows per Adam step.
    #[arg(long, default_value_t = 64)]
    batch: usize,
    /// Initial learning rate (Fig. B.3b: 0.001).
    #[arg(long, default_value_t = 1e-3)]
    lr: f64,
    /// Reduce-on-plateau patience, epochs.
    #[arg(long, default_value_t = 5)]
    patience: usize,
    /// Hidden layer sizes, comma-separated (§B.2).
    #[arg(long, default_value = "250,220,200,180,160,140,120,100")]
    hidden: String,
    /// Wall-clock limit of the training, minutes.
    #[arg(long, default_value_t = 14.0)]
    time_limit_min: f64,
}

#[derive(clap::Args)]
struct EvalArgs {
    /// The model file (`hrlnav localise train`).
    #[arg(long)]
    model: PathBuf,
    /// The data set the model was trained on: its test part (20 %) is evaluated.
    #[arg(long)]
    data: PathBuf,
    /// Further test sets (e.g. a wander with another seed), evaluated whole.
    #[arg(long)]
    extra: Vec<PathBuf>,
    /// Neighbours of the k-NN baseline.
    #[arg(long, default_value_t = 5)]
    knn: usize,
}

/// Runs `hrlnav localise`.
pub fn run(args: Args) -> CmdResult {
    match args.cmd {
        Cmd::Collect(a) => collect(a),
        Cmd::Train(a) => train(a),
        Cmd::Eval(a) => eval(a),
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar())
}

fn collect(a: CollectArgs) -> CmdResult {
    let arena = Arena::load(&a.arena).map_err(|e| e.to_string())?;
    // The output is checked before the wander, as every command's is.
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        files::create_dir(dir).map_err(|e| e.to_string())?;
    }
    crate::output::check_outputs(&[Some(&a.out)], &[])?;
    let cfg = WanderConfig {
        rows: a.rows,
        log_every: a.log_every,
        ..WanderConfig::default()
    };
    let bar = ProgressBar::new(a.rows as u64);
    bar.set_style(style(
        "wander {bar:40} {pos}/{len} rows {per_sec} eta {eta}",
    ));
    let started = Instant::now();
    let (data, stats) =
        localise::collect(&arena, &cfg, a.seed, &mut |n| bar.set_position(n as u64))
            .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    crate::output::write_file(&a.out, data.to_csv().as_bytes())?;
    let report = CollectReport {
        ok: true,
        out: a.out.display().to_string(),
        arena: a.arena.display().to_string(),
        rows: data.len(),
        seed: a.seed,
        log_every: a.log_every,
        steps: stats.steps,
        collisions: stats.collisions,
        turns: stats.turns,
        sim_time_s: stats.sim_time_s,
        wall_s: started.elapsed().as_secs_f64(),
        fingerprint: format!("{:016x}", data.fingerprint()),
    };
    let text = format!(
        "{}: {} rows (seed {}), {} control steps = {:.0} s simulated, {} turns, {} collisions, {:.1} s\n",
        report.out,
        report.rows,
        report.seed,
        report.steps,
        report.sim_time_s,
        report.turns,
        report.collisions,
        report.wall_s
    );
    Report::new(&report, text)
}

fn parse_hidden(s: &str) -> Result<Vec<usize>, String> {
    s.split(',')
        .map(|p| {
            p.trim()
                .parse::<usize>()
                .ok()
                .filter(|&n| n > 0)
                .ok_or_else(|| format!("--hidden: `{p}` is not a positive layer size"))
        })
        .collect()
}

fn train(a: TrainArgs) -> CmdResult {
    let arena = Arena::load(&a.arena).map_err(|e| e.to_string())?;
    let data = Dataset::load(&a.data).map_err(|e| e.to_string())?;
    let split = localise::split(data.len(), a.split_seed);
    let cfg = TrainConfig {
        hidden: parse_hidden(&a.hidden)?,
        epochs: a.epochs,
        batch_size: a.batch,
        lr: a.lr,
        lr_patience: a.patience,
        time_limit_s: a.time_limit_min * 60.0,
        seed: a.seed,
        ..TrainConfig::default()
    };
    // The output folder is made and checked before the training, as every command's is.
    crate::output::check_outputs(&[], &[Some(&a.out)])?;
    let bar = ProgressBar::new(a.epochs as u64);
    bar.set_style(style("train {bar:40} {pos}/{len} epochs eta {eta} {msg}"));
    let (model, report) = localise::train(
        &data,
        &split,
        a.split_seed,
        Encoding::of(&arena),
        &cfg,
        &mut |e| {
            bar.set_position(e.epoch as u64);
            bar.set_message(format!(
                "val loss {:.4}, {:.1} cm, {:.1}°, lr {:.0e}",
                e.val_loss, e.val_position_cm, e.val_heading_deg, e.lr
            ));
        },
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let model_path = a.out.join("model.json");
    crate::output::write_file(&model_path, model.to_json().as_bytes())?;
    let curves = a.out.join("curves.svg");
    crate::output::write_file(&curves, crate::svg::localise_curves(&report).as_bytes())?;
    let full = TrainRunReport {
        ok: true,
        data: a.data.display().to_string(),
        rows: data.len(),
        split: SplitSizes::of(&split, a.split_seed),
        model: model_path.display().to_string(),
        curves: curves.display().to_string(),
        layers: model.sizes.clone(),
        parameters: report.parameters,
        seed: a.seed,
        batch: a.batch,
        epochs_run: report.epochs.len(),
        best_epoch: report.best_epoch,
        best: TrainRunReport::best_of(&report),
        stopped_by: report.stopped_by.clone(),
        wall_s: report.seconds,
        epochs: report.epochs.clone(),
    };
    let json = serde_json::to_value(&full).map_err(|e| format!("report: {e}"))?;
    let report_path = a.out.join("train.json");
    crate::output::write_file(
        &report_path,
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    let mut text = format!(
        "{} rows → train {} / validation {} / test {}; network {:?} ({} parameters)\n{} epochs in {:.0} s (stopped by {}), best epoch {}",
        full.rows,
        full.split.train,
        full.split.validation,
        full.split.test,
        full.layers,
        full.parameters,
        full.epochs_run,
        full.wall_s,
        full.stopped_by,
        full.best_epoch
    );
    if let Some(b) = full.best {
        text += &format!(
            ": validation loss {:.4}, mean error {:.2} cm, {:.2}°",
            b.val_loss, b.val_position_cm, b.val_heading_deg
        );
    }
    text += &format!(
        "\nwrote {}, {}, {}\n",
        model_path.display(),
        report_path.display(),
        curves.display()
    );
    Ok(Report {
        json,
        text,
        status: 0,
    })
}

fn eval(a: EvalArgs) -> CmdResult {
    let model = Model::load(&a.model).map_err(|e| e.to_string())?;
    let data = Dataset::load(&a.data).map_err(|e| e.to_string())?;
    if data.len() != model.data_rows || data.fingerprint() != model.data_fingerprint {
        return Err(format!(
            "{}: {} rows (fingerprint {:016x}), but {} was trained on {} rows (fingerprint {:016x}); its test part would not be the one it never saw",
            a.data.display(),
            data.len(),
            data.fingerprint(),
            a.model.display(),
            model.data_rows,
            model.data_fingerprint
        ));
    }
    let spinner = ProgressBar::new_spinner();
    spinner.set_style(style("{spinner} {msg} {elapsed}"));
    spinner.enable_steady_tick(std::time::Duration::from_millis(120));
    let split = localise::split(data.len(), model.split_seed);
    let enc = model.encoding();
    let train = data.select(&split.train);
    let mean = MeanPose::fit(&train, enc);
    let knn = Knn::fit(&train, &model.input_scaler, enc, a.knn);
    let mut sets: Vec<(String, Dataset)> =
        vec![("test split".to_string(), data.select(&split.test))];
    for p in &a.extra {
        sets.push((
            p.display().to_string(),
            Dataset::load(p).map_err(|e| e.to_string())?,
        ));
    }
    let mut evals: Vec<Evaluation> = Vec::new();
    for (name, set) in &sets {
        spinner.set_message(format!("evaluating {name} ({} rows)", set.len()));
        evals.push(
            localise::evaluate_set(name, set, &model, &mean, &knn).map_err(|e| e.to_string())?,
        );
    }
    spinner.finish_and_clear();
    let mut text = format!(
        "{} (symmetry {}: errors against the one of the {} equivalent true poses that the estimated heading picks), k-NN k = {}\n",
        a.model.display(),
        model.symmetry,
        model.symmetry,
        a.knn
    );
    for e in &evals {
        text += &format!(
            "{} ({} rows)\n  {:<10} {:>10} {:>10} {:>10} {:>10}\n",
            e.name, e.rows, "", "pos mean", "pos p95", "head mean", "head p95"
        );
        for (label, x) in [
            ("network", &e.network),
            ("mean pose", &e.mean_pose),
            ("k-NN", &e.knn),
        ] {
            text += &format!(
                "  {:<10} {:>7.2} cm {:>7.2} cm {:>8.2}° {:>8.2}°\n",
                label, x.position_mean_cm, x.position_p95_cm, x.heading_mean_deg, x.heading_p95_deg
            );
        }
    }
    let report = EvalReport {
        ok: true,
        model: a.model.display().to_string(),
        data: a.data.display().to_string(),
        symmetry: model.symmetry,
        knn_k: a.knn,
        sets: evals.iter().map(SetReport::from).collect(),
    };
    Report::new(&report, text)
}
