//! `hrlnav generate`: write a random valid maze (`maze::random`) in the file format of
//! DESIGN §3, for trying the learners on mazes nobody tuned them on.

use std::path::PathBuf;

use serde_json::{Value, json};

use crate::output::{CmdResult, Report};

/// Arguments of `hrlnav generate`.
#[derive(clap::Args)]
pub struct Args {
    /// Seed of the maze; when a seed's draw is unusable the next seeds are tried.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Lattice nodes, `WxH` (each node is 3 cells; 5x4 gives a 15×12 maze).
    #[arg(long, default_value = "5x4", value_parser = parse_nodes)]
    nodes: (i32, i32),
    /// Cells from one lattice node to the next (`pitch − 1` corridor cells between
    /// neighbouring junctions or corners; DESIGN §3 rule 6 needs at least one).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(i32).range(3..=10))]
    pitch: i32,
    /// Write the maze here (atomically) instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_nodes(s: &str) -> Result<(i32, i32), String> {
    let bad = || {
        format!(
            "`{s}`: expected WxH, each in {}..={}",
            maze::random::NODES.start(),
            maze::random::NODES.end()
        )
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (i32, i32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if maze::random::NODES.contains(&w) && maze::random::NODES.contains(&h) {
        Ok((w, h))
    } else {
        Err(bad())
    }
}

/// Runs `hrlnav generate`.
pub fn run(args: Args) -> CmdResult {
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
        let tmp = out.with_extension("json.tmp");
        std::fs::write(&tmp, &text)
            .and_then(|()| std::fs::rename(&tmp, out))
            .map_err(|e| format!("{}: {e}", out.display()))?;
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
