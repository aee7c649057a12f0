//! Table 3.4 by both evaluation protocols (`skills::eval`: teleported trials and §3.5's
//! laps) for the two training recipes, each trained anew from several seeds by
//! `skills::study` and evaluated in the low-level maze of Fig. 3.18: the default recipe
//! (`make tables`) and the thesis's own (`--recipe thesis`) at a cut corridor budget,
//! the fraction of §3.5's 17 500 simulated hours said in the item, or at the full budget
//! from a study saved beforehand (`hrlnav reproduce --thesis-study FILE`).

use maze::Exit;
use skills::Driving;
use skills::eval::{DoorFigures, EvalReport};
use skills::pipeline::{
    DEADEND_MAZES, FINETUNE_MAZES, PipelineConfig, PipelineMazes, Recipe, THESIS_STEPS,
};
use skills::study::{MazeGroup, StudyEval, StudyReport, study};

use super::{Ctx, Item, Table};

const SECTION: &str = "Chapter 3: the low level";

/// Table 3.4's fail rates (§3.5, 500 laps): forward, left, right, in per cent.
const THESIS_RATES: [f64; 3] = [0.0, 0.8, 7.0];

/// The default recipe with every phase's steps divided by `divisor` (1: as `make tables`).
fn default_recipe(divisor: u64) -> PipelineConfig {
    let mut c = Recipe::Default.config();
    let d = divisor.max(1);
    c.corridor.steps = (c.corridor.steps / d).max(1);
    c.finetune_steps /= d;
    c.deadend_steps /= d;
    c
}

/// The thesis recipe with `steps` corridor steps instead of [`THESIS_STEPS`].
fn thesis_recipe(steps: u64) -> PipelineConfig {
    let mut c = Recipe::Thesis.config();
    c.corridor.steps = steps.max(1);
    c
}

/// The door figures of one seed's evaluation by one protocol.
fn figures(r: &EvalReport, laps: bool) -> Option<DoorFigures> {
    if laps {
        r.laps_protocol.map(|l| l.doors)
    } else {
        r.trials
    }
}

/// Each seed's door figures by one protocol in the study's first group (`lowlevel`).
fn seed_doors(r: &StudyReport, laps: bool) -> impl Iterator<Item = DoorFigures> + '_ {
    r.seeds
        .iter()
        .filter_map(|s| s.groups.first())
        .filter_map(move |(_, g)| figures(g, laps))
}

/// Per action, `(mean, worst)` fail rate in per cent over the study's seeds.
fn spread(r: &StudyReport, laps: bool) -> [(f64, f64); 3] {
    [Exit::Forward, Exit::Left, Exit::Right].map(|e| {
        let rates: Vec<f64> = seed_doors(r, laps)
            .map(|mut d| f64::from(d.get_mut(e).fail_rate) * 100.0)
            .collect();
        super::mean_worst(&rates, false)
    })
}

/// A study's door actions by one protocol over all its seeds: trials, failures, and the
/// failures' causes (time-outs, wrong exits or landmarks, collisions).
fn causes(r: &StudyReport, laps: bool) -> [usize; 5] {
    let mut out = [0; 5];
    for d in seed_doors(r, laps) {
        for a in d.all() {
            for (o, k) in
                out.iter_mut()
                    .zip([a.trials, a.fails, a.timeouts, a.wrong_way, a.collisions])
            {
                *o += k;
            }
        }
    }
    out
}

/// A thesis-recipe study saved as `hrlnav skills study --recipe thesis --json` prints it,
/// evaluated in the low-level maze first.
fn saved_thesis_study(path: &std::path::Path) -> Result<StudyReport, String> {
    let at = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("--thesis-study {at}: {e}"))?;
    let r: StudyReport = serde_json::from_str(&text).map_err(|e| {
        format!("--thesis-study {at}: not one study saved by `hrlnav skills study --json`: {e}")
    })?;
    if r.recipe != "thesis" {
        return Err(format!(
            "--thesis-study {at}: a study of recipe `{}`, not `thesis`",
            r.recipe
        ));
    }
    if r.driver != Driving::Thesis.name() {
        return Err(format!(
            "--thesis-study {at}: driven by the `{}` driver, not the thesis's (`--driver thesis`)",
            r.driver
        ));
    }
    if r.corridor_steps.is_none() {
        return Err(format!(
            "--thesis-study {at}: the study does not record its corridor steps"
        ));
    }
    match r.seeds.first().and_then(|s| s.groups.first()) {
        Some((name, _)) if name == "lowlevel" => Ok(r),
        _ => Err(format!(
            "--thesis-study {at}: its first evaluation group must be `lowlevel` (--groups lowlevel=mazes/lowlevel.json)"
        )),
    }
}

/// Table 3.4 for the default and the thesis recipe, both protocols, mean and worst over
/// the seeds.
pub fn table(ctx: &Ctx) -> Result<Vec<Item>, String> {
    let b = ctx.budget;
    let corridor = ctx.maze("corridor")?;
    // The default recipe's own training mazes, as `make tables` trains in.
    let finetune = crate::skills::load_list(&ctx.root, FINETUNE_MAZES)?;
    let dead_ends = crate::skills::load_list(&ctx.root, DEADEND_MAZES)?;
    let groups = [MazeGroup {
        name: "lowlevel".into(),
        mazes: vec![ctx.maze("lowlevel")?],
    }];
    let mazes = PipelineMazes {
        corridor: &corridor,
        finetune: &finetune,
        dead_ends: &dead_ends,
    };
    let seeds = |n: u64| -> Vec<u64> { (0..n.max(1)).map(|k| ctx.seed + k).collect() };
    let default_cfg = default_recipe(b.study_step_divisor);
    let thesis_cfg = thesis_recipe(b.thesis_steps);
    // Each recipe driven by its own driver: the thesis's recipe by the thesis's switching.
    let run = |name: &str, cfg: &PipelineConfig, driving: Driving, n: u64| {
        study(
            name,
            cfg,
            mazes,
            &groups,
            &seeds(n),
            StudyEval {
                per_action: b.study_per_action,
                drivers: &[(driving.name(), driving.config())],
            },
            &|_| {},
        )
        .map_err(|e| format!("{name}: {e}"))
        .and_then(|mut rs| rs.pop().ok_or_else(|| format!("{name}: no report")))
    };
    let default = run("default", &default_cfg, Driving::Default, b.default_seeds)?;
    let thesis = match &ctx.thesis_study {
        Some(path) => saved_thesis_study(path)?,
        None => run("thesis", &thesis_cfg, Driving::Thesis, b.thesis_seeds)?,
    };
    let thesis_steps = thesis.corridor_steps.unwrap_or(b.thesis_steps);

    let mut table = Table::new(&[
        "recipe (seeds)",
        "protocol",
        "forward: mean / worst",
        "left: mean / worst",
        "right: mean / worst",
    ]);
    table.row(vec![
        "thesis, Table 3.4 (one training)".into(),
        "500 laps".into(),
        format!("{:.1} %", THESIS_RATES[0]),
        format!("{:.1} %", THESIS_RATES[1]),
        format!("{:.1} %", THESIS_RATES[2]),
    ]);
    let seed_range = |r: &StudyReport| {
        let s: Vec<u64> = r.seeds.iter().map(|s| s.seed).collect();
        match (s.first(), s.last()) {
            (Some(a), Some(z)) if a != z => format!("{a}–{z}"),
            (Some(a), _) => a.to_string(),
            _ => String::new(),
        }
    };
    for (label, r) in [("default", &default), ("thesis recipe", &thesis)] {
        for (protocol, laps) in [
            (format!("laps, {} per action", r.per_action), true),
            (format!("trials, {} per action", r.per_action), false),
        ] {
            let s = spread(r, laps);
            let mut row = vec![format!("{label} ({})", seed_range(r)), protocol];
            row.extend(s.iter().map(|(m, w)| format!("{m:.1} / {w:.1} %")));
            table.row(row);
        }
    }
    let (dl, dt) = (spread(&default, true), spread(&default, false));
    let (tl, tt) = (spread(&thesis, true), spread(&thesis, false));
    let fraction = thesis_steps as f64 / THESIS_STEPS as f64 * 100.0;
    let hours = thesis_steps as f64 * 0.064 / 3600.0;
    let mut it = Item::new(
        "table-3.4-recipes",
        SECTION,
        "Table 3.4, both protocols, both recipes",
        "Robot low-level efficiency.",
    );
    it.thesis =
        "Fail rates over 500 laps of one training: forward 0.0 %, left 0.8 %, right 7.0 %.".into();
    it.ours = format!(
        "Default recipe with the default driver over {} seeds, laps protocol: worst seed forward {:.1} %, left {:.1} %, right {:.1} % (mean {:.1} / {:.1} / {:.1} %); trials: worst {:.1} / {:.1} / {:.1} %. Thesis recipe at {hours:.0} simulated hours, driven by §4.1's switching alone (`--driver {}`), over {} seeds, laps: worst {:.1} / {:.1} / {:.1} % (mean {:.1} / {:.1} / {:.1} %); trials: worst {:.1} / {:.1} / {:.1} %.",
        default.seeds.len(),
        dl[0].1,
        dl[1].1,
        dl[2].1,
        dl[0].0,
        dl[1].0,
        dl[2].0,
        dt[0].1,
        dt[1].1,
        dt[2].1,
        thesis.driver,
        thesis.seeds.len(),
        tl[0].1,
        tl[1].1,
        tl[2].1,
        tl[0].0,
        tl[1].0,
        tl[2].0,
        tt[0].1,
        tt[1].1,
        tt[2].1,
    );
    let thesis_budget = if thesis_steps >= THESIS_STEPS {
        format!("the thesis recipe's corridor ran §3.5's full {thesis_steps} steps")
    } else {
        format!(
            "the thesis recipe's corridor ran {thesis_steps} steps, {fraction:.2} % of §3.5's 17 500 h ({THESIS_STEPS} steps), to fit the report's time"
        )
    };
    let thesis_source = ctx.thesis_study.as_ref().map_or(String::new(), |p| {
        format!(
            "; the thesis recipe's seeds come from the saved study `{}` ({} door actions per action and protocol; `make thesis-study`)",
            p.display(),
            thesis.per_action
        )
    });
    it.differs = format!(
        "The thesis reports one training; ours are fresh trainings from seeds with mean and worst, the default recipe's with {} door actions per action and protocol instead of 500, and {thesis_budget}{thesis_source}{}.",
        b.study_per_action,
        if b.study_step_divisor > 1 {
            format!(
                "; the default recipe ran 1/{} of its steps in every phase",
                b.study_step_divisor
            )
        } else {
            String::new()
        }
    );
    let thesis_cmd = if ctx.thesis_study.is_some() {
        format!(
            "`hrlnav skills study --recipe thesis --seeds {} --per-action {} --random 0 --groups lowlevel=mazes/lowlevel.json --json`",
            seed_range(&thesis).replace('–', "-"),
            thesis.per_action
        )
    } else {
        format!(
            "`hrlnav skills study --recipe thesis --steps {} --seeds {}-{} --per-action {} --groups lowlevel=mazes/lowlevel.json`",
            b.thesis_steps,
            ctx.seed,
            ctx.seed + b.thesis_seeds.max(1) - 1,
            b.study_per_action,
        )
    };
    it.command = format!(
        "`{}` (the same studies: `hrlnav skills study --seeds {}-{} --per-action {} --groups lowlevel=mazes/lowlevel.json` and {thesis_cmd})",
        ctx.command("ch3-table-3.4"),
        ctx.seed,
        ctx.seed + b.default_seeds.max(1) - 1,
        b.study_per_action,
    );
    let mut per_seed = Table::new(&[
        "recipe, seed",
        "converged (of 48)",
        "laps fwd / left / right failed",
        "trials fwd / left / right failed",
        "legs failed",
        "train s",
    ]);
    for (label, r) in [("default", &default), ("thesis recipe", &thesis)] {
        for s in &r.seeds {
            let Some((_, g)) = s.groups.first() else {
                continue;
            };
            let fails = |d: Option<DoorFigures>| {
                d.map_or("-".into(), |d| {
                    let [f, l, r] = d.all();
                    format!("{} / {} / {} of {}", f.fails, l.fails, r.fails, f.trials)
                })
            };
            per_seed.row(vec![
                format!("{label}, seed {}", s.seed),
                s.converged.to_string(),
                fails(figures(g, true)),
                fails(figures(g, false)),
                format!("{} of {}", g.legs.fails, g.legs.trials),
                format!("{:.0}", s.train_seconds),
            ]);
        }
    }
    // Why a recipe falls short: its failed door actions by cause, over all its seeds.
    let mut by_cause = Table::new(&[
        "recipe (seeds), protocol",
        "door actions failed",
        "time-outs (stalls)",
        "wrong exit or landmark",
        "collisions",
    ]);
    for (label, r) in [("default", &default), ("thesis recipe", &thesis)] {
        for (protocol, laps) in [("laps", true), ("trials", false)] {
            let [n, fails, t, w, c] = causes(r, laps);
            let pc = |k: usize| format!("{k} ({:.0} %)", k as f64 * 100.0 / fails.max(1) as f64);
            by_cause.row(vec![
                format!("{label} ({}), {protocol}", seed_range(r)),
                format!("{fails} of {n}"),
                pc(t),
                pc(w),
                pc(c),
            ]);
        }
    }
    let [_, fails, t, w, c] = causes(&thesis, true);
    let thesis_laps = [t, w, c].map(|k| k as f64 * 100.0 / fails.max(1) as f64);
    it.ours += &format!(
        " Of the thesis recipe's failed laps, {:.0} % are time-outs (a stall), {:.0} % a wrong exit or landmark, {:.0} % collisions.",
        thesis_laps[0], thesis_laps[1], thesis_laps[2]
    );
    it.tables.push(table);
    it.tables.push(per_seed);
    it.tables.push(by_cause);
    Ok(vec![it])
}
