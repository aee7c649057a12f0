//! `hrlnav reproduce --out DIR [--quick]`: regenerates, from seeds, the thesis's figures
//! and tables that this project reproduces, and writes one report, `DIR/README.md`, with
//! its SVG figures beside it and the same items as `DIR/report.json`.
//!
//! Every item calls the core crates (`gridworld`, `sim`, `skills`, `hierarchy`,
//! `localise`) directly — or, for the flat-against-hierarchical comparison, whose
//! computation lives in the CLI, `compare_flat::compare` and `compare_flat::growth` — and
//! draws with the figure functions the other commands use (`svg`, `hl_svg`), so an item
//! changes by changing the calls in its module: `ch2` (§2.1.3), `ch3` (the low level),
//! `recipes` (Table 3.4's seed study of both recipes), `ch4` (the high level),
//! `appendix` (Appendix A's sensor model, Appendix B's localisation). Each item
//! carries the thesis's figure number and caption, the thesis's number where it gives
//! one, ours, the command that made it and one sentence where they differ.
//!
//! `--quick` runs the same code on small budgets ([`Budget::quick`]); the full budgets
//! ([`Budget::full`]) are the thesis's where it names them.

mod appendix;
mod ch2;
mod ch3;
mod ch4;
mod recipes;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::output::{CmdResult, Report};

/// Arguments of `hrlnav reproduce`.
#[derive(clap::Args)]
pub struct Args {
    /// Directory the report (README.md, report.json) and its SVG figures are written to.
    #[arg(long)]
    out: PathBuf,
    /// Small budgets (the same code; under two minutes): for tests and development.
    #[arg(long)]
    quick: bool,
    /// The repository root: where `mazes/` and `web/tables/` are.
    #[arg(long, default_value = ".")]
    root: PathBuf,
    /// Seed of every run (GridWorld studies use this and the seeds after it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Only the item groups whose id starts with one of these (comma-separated), e.g.
    /// `ch2,fig-3.11`; the report then holds those alone.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// A thesis-recipe seed study saved by `hrlnav skills study --recipe thesis --groups
    /// lowlevel=mazes/lowlevel.json --json` (`make thesis-study`: §3.5's full 17 500
    /// simulated hours, longer than this report's 20 minutes): Table 3.4 shows it instead
    /// of training the thesis recipe on the report's cut budget.
    #[arg(long)]
    thesis_study: Option<PathBuf>,
}

/// The compute given to each item; [`Budget::full`] is the thesis's where it names one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// GridWorld seeds per configuration (mean and worst are reported).
    pub gridworld_seeds: u64,
    /// GridWorld episodes (Algorithm 3, §2.1.3: 500).
    pub gridworld_episodes: usize,
    /// Door trials per action for Table 3.4 (§3.5: 500 laps).
    pub door_laps: usize,
    /// Door trials per action drawn in a trajectory figure.
    pub drawn_trials: usize,
    /// Laps of the low-level maze per direction for Fig. 3.14.
    pub corner_laps: usize,
    /// Door legs driven in the T-maze for Fig. 3.16.
    pub tmaze_legs: usize,
    /// Simulated seconds of corridor driving for Fig. 3.12.
    pub corridor_s: f32,
    /// High-level training episodes on maze 1 (§4.2.1: 300).
    pub maze1_episodes: usize,
    /// High-level training episodes on maze 2 (§4.2.1: 500).
    pub maze2_episodes: usize,
    /// Multi-goal training episodes (Alg. 6, line 1: 600).
    pub tour_episodes: usize,
    /// Greedy runs per start superposed in Fig. 4.6 (§4.2.3: ten).
    pub greedy_runs: usize,
    /// Seeds of the single-goal trainings (the figures show the first; mean and worst
    /// over all are reported).
    pub hl_seeds: u64,
    /// Appendix B: rows the wander collects (§B.1.1: 59 000).
    pub localise_rows: usize,
    /// Appendix B: training epochs (Fig. B.4: 1 500). A count, not a clock, bounds the
    /// training, so that one seed gives one report.
    pub localise_epochs: usize,
    /// Appendix B: a wall-clock guard on that training, seconds, far above what the epochs
    /// take on an idle machine; the item says so when it stopped the training.
    pub localise_limit_s: f64,
    /// Table 3.4's seed study: seeds of the default recipe.
    pub default_seeds: u64,
    /// Table 3.4's seed study: seeds of the thesis recipe.
    pub thesis_seeds: u64,
    /// Table 3.4's seed study: corridor steps of the thesis recipe (§3.5: 17 500 h,
    /// `skills::pipeline::THESIS_STEPS`).
    pub thesis_steps: u64,
    /// Table 3.4's seed study: every phase of the default recipe runs 1/this of its steps.
    pub study_step_divisor: u64,
    /// Table 3.4's seed study: door actions per action and protocol.
    pub study_per_action: usize,
    /// The low level of both learners in `compare-flat` and `growth` (`sim` or `topo`).
    pub compare_low_level: &'static str,
    /// `growth`'s random lattices (`hrlnav growth --nodes`).
    pub growth_nodes: &'static str,
    /// `growth`'s seeds (`hrlnav growth --seeds`).
    pub growth_seeds: &'static str,
}

impl Budget {
    /// The full report: the thesis's budgets, except where the 20-minute run needs less,
    /// each said in its item: Appendix B's training (20 epochs), the drawn
    /// subsets of trials, and Table 3.4's seed study (four default and five thesis-recipe
    /// seeds, the thesis recipe's corridor at 20 M steps, about 2 % of §3.5's 17 500 h,
    /// 100 door actions per action and protocol).
    pub fn full() -> Budget {
        Budget {
            gridworld_seeds: 20,
            gridworld_episodes: 500,
            door_laps: 500,
            drawn_trials: 60,
            corner_laps: 3,
            tmaze_legs: 30,
            corridor_s: 600.0,
            maze1_episodes: 300,
            maze2_episodes: 500,
            tour_episodes: 600,
            greedy_runs: 10,
            hl_seeds: 3,
            localise_rows: 60_000,
            localise_epochs: 20,
            localise_limit_s: 900.0,
            default_seeds: 4,
            thesis_seeds: 5,
            thesis_steps: 20_000_000,
            study_step_divisor: 1,
            study_per_action: 100,
            compare_low_level: "sim",
            growth_nodes: "4x3,5x4,8x7,11x9,15x13",
            growth_seeds: "1,2,3",
        }
    }

    /// `--quick`: every item on small budgets.
    pub fn quick() -> Budget {
        Budget {
            gridworld_seeds: 2,
            gridworld_episodes: 200,
            door_laps: 12,
            drawn_trials: 4,
            corner_laps: 1,
            tmaze_legs: 6,
            corridor_s: 150.0,
            maze1_episodes: 25,
            maze2_episodes: 25,
            tour_episodes: 30,
            greedy_runs: 1,
            hl_seeds: 2,
            localise_rows: 1_500,
            localise_epochs: 3,
            localise_limit_s: 120.0,
            default_seeds: 1,
            thesis_seeds: 1,
            thesis_steps: 200_000,
            study_step_divisor: 100,
            study_per_action: 4,
            compare_low_level: "topo",
            growth_nodes: "4x3",
            growth_seeds: "1",
        }
    }
}

/// A table of the report.
#[derive(Clone, Debug, Serialize)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as many cells as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with `header` and no rows.
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    fn markdown(&self) -> String {
        let cell = |s: &str| s.replace('|', "\\|");
        let mut out = format!(
            "| {} |\n|{}\n",
            self.header
                .iter()
                .map(|h| cell(h))
                .collect::<Vec<_>>()
                .join(" | "),
            "---|".repeat(self.header.len())
        );
        for r in &self.rows {
            let _ = writeln!(
                out,
                "| {} |",
                r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
            );
        }
        out
    }
}

/// One reproduced item: a figure (or several) or a table of the thesis.
#[derive(Clone, Debug, Serialize)]
pub struct Item {
    /// Stable id, e.g. `fig-3.11`.
    pub id: String,
    /// The report section it belongs to (a chapter or appendix).
    pub section: &'static str,
    /// The thesis's figure or table numbers, e.g. `Fig. 3.11`.
    pub figure: String,
    /// The thesis's caption, verbatim.
    pub caption: String,
    /// The thesis's number (or its words where it gives none).
    pub thesis: String,
    /// Ours, measured by this run.
    pub ours: String,
    /// The command that made it.
    pub command: String,
    /// One honest sentence where ours and the thesis's differ.
    pub differs: String,
    /// The SVG files written, relative to the output directory.
    pub figures: Vec<String>,
    /// Tables.
    pub tables: Vec<Table>,
    /// Wall-clock seconds of the group that produced it.
    pub seconds: f64,
}

impl Item {
    /// An item with its identity filled and everything else empty.
    pub fn new(id: &str, section: &'static str, figure: &str, caption: &str) -> Item {
        Item {
            id: id.into(),
            section,
            figure: figure.into(),
            caption: caption.into(),
            thesis: String::new(),
            ours: String::new(),
            command: String::new(),
            differs: String::new(),
            figures: Vec::new(),
            tables: Vec::new(),
            seconds: 0.0,
        }
    }
}

/// What every item needs: where to read and write, the budgets, the seed.
pub struct Ctx {
    /// The repository root.
    pub root: PathBuf,
    /// The output directory.
    pub out: PathBuf,
    /// The budgets.
    pub budget: Budget,
    /// `--quick`.
    pub quick: bool,
    /// The seed.
    pub seed: u64,
    /// `--thesis-study`.
    pub thesis_study: Option<PathBuf>,
}

impl Ctx {
    /// Loads `mazes/NAME.json`.
    pub fn maze(&self, name: &str) -> Result<maze::Maze, String> {
        maze::Maze::load(&self.root.join("mazes").join(format!("{name}.json")))
            .map_err(|e| e.to_string())
    }

    /// The shipped low-level tables, `web/tables`.
    pub fn skills(&self) -> Result<skills::Skills, String> {
        skills::Skills::load(&self.root.join("web/tables")).map_err(|e| e.to_string())
    }

    /// Writes an SVG document as `name` in the output directory; returns `name`.
    pub fn svg(&self, name: &str, text: &str) -> Result<String, String> {
        let path = self.out.join(name);
        crate::output::write_file(&path, text.as_bytes())?;
        Ok(name.to_string())
    }

    /// A sub-directory of the output directory (created).
    pub fn dir(&self, name: &str) -> Result<PathBuf, String> {
        let d = self.out.join(name);
        files::create_dir(&d).map_err(|e| e.to_string())?;
        Ok(d)
    }

    /// `hrlnav reproduce` as this run was called, restricted to one group (`--only`
    /// prefix); `--thesis-study` only where the group reads it.
    pub fn command(&self, group: &str) -> String {
        let study = match &self.thesis_study {
            Some(p) if THESIS_STUDY_GROUP.starts_with(group) => {
                format!(" --thesis-study {}", p.display())
            }
            _ => String::new(),
        };
        format!(
            "hrlnav reproduce --out DIR{}{study} --only {group}",
            if self.quick { " --quick" } else { "" },
        )
    }
}

/// The group that reads `--thesis-study` (Table 3.4 of both recipes).
const THESIS_STUDY_GROUP: &str = "ch3-table-3.4-recipes";

/// An item group: one computation that yields one or more items.
type Group = fn(&Ctx) -> Result<Vec<Item>, String>;

/// Every group, in report order, with its id (the `--only` prefix).
fn groups() -> Vec<(&'static str, Group)> {
    vec![
        ("ch2-gridworld", ch2::gridworld),
        ("ch3-reward", ch3::reward),
        ("ch3-fig-3.11", ch3::convergence),
        ("ch3-fig-3.12", ch3::deviation),
        ("ch3-fig-3.14", ch3::corners),
        ("ch3-fig-3.16-3.17", ch3::tmaze),
        ("ch3-fig-3.19", ch3::lowlevel_doors),
        (THESIS_STUDY_GROUP, recipes::table),
        ("ch4-maze1", ch4::maze1),
        ("ch4-maze2", ch4::maze2),
        ("ch4-tour", ch4::tour),
        ("ch4-presets", ch4::presets),
        ("ch4-flat", ch4::flat),
        ("appA-sensor", appendix::sensor),
        ("appB-localise", appendix::localise),
    ]
}

/// The sections of the report, in order.
const SECTIONS: [&str; 5] = [
    "§2.1.3 GridWorld",
    "Chapter 3: the low level",
    "Chapter 4: the high level",
    "Appendix A: the Sharp sensor",
    "Appendix B: localisation",
];

/// Runs the command.
pub fn run(args: Args) -> CmdResult {
    let quick = args.quick;
    let ctx = Ctx {
        root: args.root.clone(),
        out: args.out.clone(),
        budget: if quick {
            Budget::quick()
        } else {
            Budget::full()
        },
        quick,
        seed: args.seed,
        thesis_study: args.thesis_study.clone(),
    };
    files::create_dir(&ctx.out).map_err(|e| e.to_string())?;
    let chosen: Vec<(&str, Group)> = groups()
        .into_iter()
        .filter(|(id, _)| args.only.is_empty() || args.only.iter().any(|p| id.starts_with(p)))
        .collect();
    if chosen.is_empty() {
        return Err(format!(
            "--only {}: no item group starts with that (groups: {})",
            args.only.join(","),
            groups()
                .iter()
                .map(|(id, _)| *id)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let t0 = Instant::now();
    let mut items = Vec::new();
    let n = chosen.len();
    for (k, (id, group)) in chosen.into_iter().enumerate() {
        eprint!("[{}/{n}] {id} … ", k + 1);
        let t = Instant::now();
        let mut got = group(&ctx).map_err(|e| format!("{id}: {e}"))?;
        let s = t.elapsed().as_secs_f64();
        for i in &mut got {
            i.seconds = s;
        }
        eprintln!(
            "{:.1} s: {}",
            s,
            got.iter()
                .map(|i| format!("{} {}", i.figure, i.ours.lines().next().unwrap_or("")))
                .collect::<Vec<_>>()
                .join("; ")
        );
        items.extend(got);
    }
    let total_s = t0.elapsed().as_secs_f64();
    let md = markdown(&ctx, &items, total_s);
    let readme = ctx.out.join("README.md");
    crate::output::write_file(&readme, md.as_bytes())?;
    let json = serde_json::json!({
        "ok": true,
        "quick": quick,
        "seed": ctx.seed,
        "budget": format!("{:?}", ctx.budget),
        "seconds": total_s,
        "readme": readme.display().to_string(),
        "items": items,
    });
    let report = ctx.out.join("report.json");
    crate::output::write_file(
        &report,
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    let text = format!(
        "{} items in {:.0} s; wrote {} and {}\n",
        items.len(),
        total_s,
        readme.display(),
        report.display()
    );
    Ok(Report {
        json,
        text,
        status: 0,
    })
}

/// A short cell for the summary table: the first sentence, without a final full stop.
fn short(s: &str) -> String {
    // The first sentence of the first line: a ". " after an abbreviation such as "Eq." or
    // "Fig." does not end it.
    const ABBREVIATIONS: [&str; 8] = ["Eq", "Eqs", "Alg", "Fig", "Figs", "Tab", "App", "cf"];
    let line = s.lines().next().unwrap_or("");
    let mut end = line.len();
    let mut from = 0;
    while let Some(i) = line[from..].find(". ") {
        let at = from + i;
        let word = line[..at].rsplit([' ', '(']).next().unwrap_or("");
        if !ABBREVIATIONS.contains(&word) {
            end = at;
            break;
        }
        from = at + 2;
    }
    line[..end].trim_end_matches('.').to_string()
}

fn anchor(item: &Item) -> String {
    item.id.replace('.', "-")
}

/// The report as markdown.
fn markdown(ctx: &Ctx, items: &[Item], total_s: f64) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Reproduction report\n\nGenerated by `hrlnav reproduce --out {}{}{}` (seed {}) in {:.0} s \
         on this machine; `make reproduce` regenerates it. Every figure and table below is computed \
         from seeds by the project's crates, beside the thesis's own number, with the command that \
         made it. The low level is the shipped tables in `web/tables/` (`make tables`, seed 1) \
         unless an item says otherwise; every high-level run uses the simulated E-puck driven by \
         them.{}\n",
        display_dir(&ctx.out),
        if ctx.quick { " --quick" } else { "" },
        ctx.thesis_study.as_ref().map_or(String::new(), |p| format!(
            " --thesis-study {}",
            p.display()
        )),
        ctx.seed,
        total_s,
        if ctx.quick {
            "\n\n**This is a `--quick` run: small budgets, the numbers are not the results.**"
        } else {
            ""
        }
    );
    let _ = writeln!(md, "## Summary\n");
    let mut sum = Table::new(&["item", "thesis", "ours"]);
    for i in items {
        sum.row(vec![
            format!("[{}](#{})", i.figure, anchor(i)),
            short(&i.thesis),
            short(&i.ours),
        ]);
    }
    md += &sum.markdown();
    for section in SECTIONS {
        let in_section: Vec<&Item> = items.iter().filter(|i| i.section == section).collect();
        if in_section.is_empty() {
            continue;
        }
        let _ = writeln!(md, "\n## {section}");
        for i in in_section {
            let _ = writeln!(
                md,
                "\n<a id=\"{}\"></a>\n### {} — {}\n",
                anchor(i),
                i.figure,
                i.caption
            );
            let _ = writeln!(md, "* **Thesis:** {}", i.thesis);
            let _ = writeln!(md, "* **Ours:** {}", i.ours);
            let _ = writeln!(md, "* **Where they differ:** {}", i.differs);
            let _ = writeln!(md, "* **Command:** {} ({:.0} s)\n", i.command, i.seconds);
            for t in &i.tables {
                md += &t.markdown();
                md += "\n";
            }
            for f in &i.figures {
                let _ = writeln!(md, "![{}]({f})\n", i.figure);
            }
        }
    }
    md
}

fn display_dir(p: &Path) -> String {
    p.display().to_string()
}

/// Mean and worst of `values` (worst = `min` when larger is better, else `max`).
pub fn mean_worst(values: &[f64], larger_is_better: bool) -> (f64, f64) {
    let n = values.len().max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let worst = if larger_is_better {
        values.iter().copied().fold(f64::INFINITY, f64::min)
    } else {
        values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    };
    (mean, worst)
}
