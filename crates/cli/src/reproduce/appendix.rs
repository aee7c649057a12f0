//! The appendices: the Sharp sensor's distance–voltage curve and its inverse as the
//! simulator models them (Appendix A, Eq. A.6) with the noise band `sim::measure` draws,
//! and the localisation network (Appendix B, `localise`, behind the `localise` feature).

use rand::SeedableRng;
use rand_pcg::Pcg32;
use sim::{EpuckConfig, Gaussian, SharpSensor, eq_a6_cm, inverse_eq_a6_cm, measure};

use super::{Ctx, Item, Table};
use crate::svg::{LineChart, Panel, Series, Svg};

const SECTION_A: &str = "Appendix A: the Sharp sensor";
const SECTION_B: &str = "Appendix B: localisation";

/// Noise draws per distance for the band.
const DRAWS: usize = 2000;

/// The 2.5 % and 97.5 % quantiles of `v` (sorted in place).
fn band(v: &mut [f64]) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    (v[n * 25 / 1000], v[(n * 975 / 1000).min(n - 1)])
}

/// Appendix A: Eq. A.6, its inverse and the noise band.
pub fn sensor(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let sensor = SharpSensor::default();
    let scale = EpuckConfig::default().voltage_noise;
    let mut gauss = Gaussian::new();
    let mut rng = Pcg32::seed_from_u64(ctx.seed);
    let (lo, hi) = (sensor.min_range * 100.0, sensor.max_range * 100.0);
    let ds: Vec<f32> = (0..=((hi - lo) * 4.0) as i32)
        .map(|k| lo + k as f32 * 0.25)
        .collect();
    let (mut v_mid, mut v_lo, mut v_hi) = (Vec::new(), Vec::new(), Vec::new());
    let (mut r_lo, mut r_hi, mut ident) = (Vec::new(), Vec::new(), Vec::new());
    let mut worst_round_trip = 0f64;
    let mut widths = Vec::new();
    for &d in &ds {
        let v = inverse_eq_a6_cm(d);
        worst_round_trip = worst_round_trip.max((eq_a6_cm(v) - d).abs() as f64);
        let (mut vs, mut rs) = (Vec::with_capacity(DRAWS), Vec::with_capacity(DRAWS));
        for _ in 0..DRAWS {
            let (_, noisy, reading) = measure(&sensor, scale, d * 0.01, 1.0, &mut gauss, &mut rng);
            vs.push(noisy as f64);
            rs.push(reading as f64 * 100.0);
        }
        let (a, b) = band(&mut vs);
        let (c, e) = band(&mut rs);
        v_mid.push((d as f64, v as f64));
        v_lo.push((d as f64, a));
        v_hi.push((d as f64, b));
        r_lo.push((d as f64, c - d as f64));
        r_hi.push((d as f64, e - d as f64));
        ident.push((d as f64, 0.0));
        widths.push((d, (e - c) / 2.0));
    }
    let at = |cm: f32| {
        widths
            .iter()
            .min_by(|x, y| (x.0 - cm).abs().total_cmp(&(y.0 - cm).abs()))
            .map_or(f64::NAN, |w| w.1)
    };
    let mut volt = LineChart::new(
        "Voltage at a distance (Eq. A.6 inverted), 95 % noise band",
        "distance (cm)",
        "voltage (V)",
    );
    volt.add(Series::new("Eq. A.6 inverted", v_mid.clone()).style(2.0, 1.0));
    volt.add(
        Series::new("noise 2.5 %", v_lo)
            .color("#999")
            .style(1.0, 1.0),
    );
    volt.add(
        Series::new("noise 97.5 %", v_hi)
            .color("#999")
            .style(1.0, 1.0),
    );
    // Eq. A.6 itself: distance against voltage, over the voltages the range gives.
    let mut eq = LineChart::new(
        "Eq. A.6: distance from voltage",
        "voltage (V)",
        "distance (cm)",
    );
    let mut pts: Vec<(f64, f64)> = v_mid.iter().map(|&(d, v)| (v, d)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let pieces: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(v, _)| (v, eq_a6_cm(v as f32) as f64))
        .collect();
    eq.add(Series::new("Eq. A.6", pieces).style(2.0, 1.0));
    let mut read = LineChart::new(
        "Reading minus true distance, 95 % noise band",
        "true distance (cm)",
        "reading − distance (cm)",
    );
    read.add(Series::new("exact", ident).color("#000").style(1.0, 1.0));
    read.add(Series::new("2.5 %", r_lo).style(1.5, 1.0));
    read.add(Series::new("97.5 %", r_hi).style(1.5, 1.0));
    let refs: [&dyn Panel; 3] = [&volt, &eq, &read];
    let f = ctx.svg(
        "fig-A.svg",
        &Svg::grid(
            Some("Appendix A: the simulated Sharp GP2Y0A41SK0F"),
            &refs,
            1,
            860.0,
            340.0,
        ),
    )?;
    let mut table = Table::new(&["true distance", "95 % band half-width of the reading"]);
    for cm in [5.0, 10.0, 15.0, 20.0, 25.0, 29.0] {
        table.row(vec![format!("{cm:.0} cm"), format!("±{:.2} cm", at(cm))]);
    }
    let mut it = Item::new(
        "fig-A",
        SECTION_A,
        "Figs. A.2, A.5, Eq. A.6",
        "Raw voltage relation to theoretical distance. / System of 3 equations vs Webots equations.",
    );
    it.thesis = "The sensor reads 4–30 cm; Eq. A.6, three pieces split at 0.48 V and 0.53 V, converts a voltage to a distance with less error than Webots' Eq. A.1.".into();
    it.ours = format!(
        "Eq. A.6 inverted and re-applied returns the distance within {:.1e} cm over 4–30 cm; with the simulator's noise (σ = {:.1} % of the voltage) the reading's 95 % band is ±{:.2} cm at 10 cm and ±{:.2} cm at 25 cm.",
        worst_round_trip,
        scale * 100.0,
        at(10.0),
        at(25.0)
    );
    it.differs = "The thesis fits Eq. A.6 to measured voltages; the simulator has no measured voltages, so it inverts Eq. A.6 to make them, and the curve matches the equation by construction.".into();
    it.command = format!("`{}`", ctx.command("appA"));
    it.figures.push(f);
    it.tables.push(table);
    Ok(vec![it])
}

/// Appendix B: collect, train (a fixed, short epoch budget), evaluate.
#[cfg(feature = "localise")]
pub fn localise(ctx: &Ctx) -> Result<Vec<Item>, String> {
    use localise::{Arena, Encoding, Knn, MeanPose, TrainConfig, WanderConfig};
    let b = ctx.budget;
    let arena =
        Arena::load(&ctx.root.join("mazes/arena/square.json")).map_err(|e| e.to_string())?;
    let wcfg = WanderConfig {
        rows: b.localise_rows,
        ..WanderConfig::default()
    };
    let (data, stats) =
        localise::collect(&arena, &wcfg, ctx.seed, &mut |_| {}).map_err(|e| e.to_string())?;
    let split = localise::split(data.len(), ctx.seed);
    let tcfg = TrainConfig {
        epochs: b.localise_epochs,
        time_limit_s: b.localise_limit_s,
        seed: ctx.seed,
        ..TrainConfig::default()
    };
    let (model, report) = localise::train(
        &data,
        &split,
        ctx.seed,
        Encoding::of(&arena),
        &tcfg,
        &mut |_| {},
    )
    .map_err(|e| e.to_string())?;
    let enc = model.encoding();
    let train = data.select(&split.train);
    let mean = MeanPose::fit(&train, enc);
    let knn = Knn::fit(&train, &model.input_scaler, enc, 5);
    let ev = localise::evaluate_set("test split", &data.select(&split.test), &model, &mean, &knn)
        .map_err(|e| e.to_string())?;
    let f = ctx.svg("fig-B.4.svg", &crate::svg::localise_curves(&report))?;
    let mut table = Table::new(&[
        "estimator",
        "position mean",
        "position p95",
        "heading mean",
        "heading p95",
    ]);
    for (name, e) in [
        ("network", &ev.network),
        ("k-NN (k = 5)", &ev.knn),
        ("mean pose", &ev.mean_pose),
    ] {
        table.row(vec![
            name.into(),
            format!("{:.2} cm", e.position_mean_cm),
            format!("{:.2} cm", e.position_p95_cm),
            format!("{:.2}°", e.heading_mean_deg),
            format!("{:.2}°", e.heading_p95_deg),
        ]);
    }
    let mut it = Item::new(
        "fig-B.4",
        SECTION_B,
        "Figs. B.3–B.4, §B.3",
        "Accuracy and Loss with final model configuration, 1500 epochs and adaptive learning rate.",
    );
    it.thesis = "59 000 rows, 8 hidden layers (250 … 100), 1 500 epochs with an adaptive learning rate: training and test accuracy over 80 %, loss close to zero.".into();
    it.ours = format!(
        "{} rows ({} collisions in the wander), {} epochs in {:.0} s (stopped by {}, best epoch {}): test mean position error {:.2} cm, heading {:.2}° (k-NN {:.2} cm, mean pose {:.2} cm).",
        data.len(),
        stats.collisions,
        report.epochs.len(),
        report.seconds,
        report.stopped_by,
        report.best_epoch,
        ev.network.position_mean_cm,
        ev.network.heading_mean_deg,
        ev.knn.position_mean_cm,
        ev.mean_pose.position_mean_cm
    );
    let guard = if report.stopped_by == "time limit" {
        format!(
            " The {:.0} s guard stopped this training before its epochs were done, so this run is not the seed's deterministic one.",
            b.localise_limit_s
        )
    } else {
        String::new()
    };
    it.differs = format!(
        "A shorter budget than the thesis's: {} rows and {} epochs of training (the thesis: 59 000 rows, 1 500 epochs); and errors in cm and degrees, where the thesis reports a classification 'accuracy' a regression does not define.{guard}",
        b.localise_rows, b.localise_epochs
    );
    it.command = format!(
        "`{}` (built with `--features localise`; the full-size run: `hrlnav localise collect`, `train`, `eval`, README)",
        ctx.command("appB")
    );
    it.figures.push(f);
    it.tables.push(table);
    Ok(vec![it])
}

/// Appendix B is not in a build without the `localise` feature: the item says so.
#[cfg(not(feature = "localise"))]
pub fn localise(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let mut it = Item::new(
        "fig-B.4",
        SECTION_B,
        "Figs. B.3–B.4, §B.3",
        "Accuracy and Loss with final model configuration, 1500 epochs and adaptive learning rate.",
    );
    it.thesis = "Training and test accuracy over 80 %, loss close to zero.".into();
    it.ours = "Not run: this hrlnav was built without the `localise` feature.".into();
    it.differs =
        "Rebuild with `cargo build --release -p cli --features localise` (`make reproduce` does)."
            .into();
    it.command = format!("`{}`", ctx.command("appB"));
    Ok(vec![it])
}
