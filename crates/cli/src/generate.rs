//! `hrlnav generate`: write a random valid maze (`maze::random`) in the file format of
//! `docs/design.md`, for trying the learners on mazes nobody tuned them on.

use std::path::PathBuf;

use serde_json::{Value, json};

use crate::output::{CmdResult, Report};

/// Arguments of `hrlnav generate`.
#[derive(clap::Args)]
pub struct Args {
    /// Seed of the maze; when a seed's draw is unusable the next seeds are tried.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Lattice nodes, `WxH` (each node is `--pitch` cells; 5x4 gives a 15×12 maze); each
    /// side 2 to 33 with side × pitch at most 100, not 2x2 (no T-junction fits).
    #[arg(long, default_value = "5x4", value_parser = maze::random::parse_nodes)]
    nodes: (i32, i32),
    /// Cells from one lattice node to the next (`pitch − 1` corridor cells between
    /// neighbouring junctions or corners; the maze rule 6 needs at least one).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(i32).range(3..=10))]
    pitch: i32,
    /// Write the maze here (atomically) instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs `hrlnav generate`.
pub fn run(args: Args) -> CmdResult {
    crate::output::check_outputs(&[args.out.as_deref()], &[])?;
    let (w, h) = args.nodes;
    let (seed, m) = maze::random::generate_from(args.seed, w, h, args.pitch).ok_or_else(|| {
        format!(
            "no valid {w}x{h} maze of pitch {} for seeds {}..{}",
            args.pitch,
            args.seed,
            args.seed.saturating_add(1000)
        )
    })?;
    let text = m.to_json();
    let maze_json: Value = serde_json::from_str(&text)
        .map_err(|e| format!("internal: generated maze is not JSON: {e}"))?;
    let summary = format!(
        "{}: {}×{} cells, {} junctions, seed {seed}",
        m.name,
        m.cols(),
        m.rows(),
        m.topology().junctions().len()
    );
    if let Some(out) = &args.out {
        crate::output::write_file(out, text.as_bytes())?;
        return Ok(Report {
            json: json!({ "ok": true, "file": out.display().to_string(), "seed": seed }),
            text: format!("{summary}\nwrote {}\n", out.display()),
            status: 0,
        });
    }
    Ok(Report {
        json: maze_json,
        text: format!("{text}\n"),
        status: 0,
    })
}
