//! SVG pictures of the high level, drawn with the shared [`crate::svg`] kit: visits per
//! state (Fig. 4.3), steps and reward sums per episode by start (Fig. 4.4, 4.5), and
//! superposed trajectories on the maze (Fig. 4.6, 4.7, 4.9) — the simulator's recorded
//! paths when the low level records them, the topology's corridor centre lines
//! otherwise. Every picture names the low level that produced it.

use std::fmt::Write;
use std::path::Path;

use hierarchy::{GreedyRun, StateId, Trainer, World};

use crate::svg::{LineChart, PALETTE, Panel, Rect, Series, Svg, escape, moving_average};

fn write(path: &Path, text: &str) -> Result<(), String> {
    crate::output::write_file(path, text.as_bytes())
}

/// A bar per state, labelled.
struct Bars {
    title: String,
    labels: Vec<String>,
    values: Vec<f64>,
}

impl Panel for Bars {
    fn draw(&self, out: &mut String, a: Rect) {
        let (l, r, t, b) = (50.0, 10.0, 30.0, 70.0);
        let w = a.w - l - r;
        let h = a.h - t - b;
        // The axis ends at the first nice tick at or above the tallest bar.
        let top = self.values.iter().copied().fold(1.0, f64::max);
        let ticks = crate::svg::nice_ticks(0.0, top, 5);
        let step = ticks.get(1).map_or(top, |t| t - ticks[0]);
        let max = (top / step).ceil() * step;
        let ticks = crate::svg::nice_ticks(0.0, max, 5);
        let n = self.values.len().max(1) as f64;
        let bw = w / n;
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">{}</text>"#,
            a.x + a.w / 2.0,
            a.y + 18.0,
            escape(&self.title)
        );
        let (x0, y0) = (a.x + l, a.y + t + h);
        let _ = write!(
            out,
            r##"<line x1="{x0}" y1="{y0}" x2="{}" y2="{y0}" stroke="#333"/><line x1="{x0}" y1="{}" x2="{x0}" y2="{y0}" stroke="#333"/>"##,
            x0 + w,
            a.y + t
        );
        for &v in &ticks {
            let y = y0 - h * v / max;
            let _ = write!(
                out,
                r##"<text x="{}" y="{}" text-anchor="end" font-size="10">{:.0}</text><line x1="{x0}" y1="{y}" x2="{}" y2="{y}" stroke="#ddd"/>"##,
                x0 - 4.0,
                y + 3.0,
                v,
                x0 + w
            );
        }
        for (i, (&v, label)) in self.values.iter().zip(&self.labels).enumerate() {
            let x = x0 + i as f64 * bw;
            let bh = h * v / max;
            let _ = write!(
                out,
                r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#3b75af"/>"##,
                x + bw * 0.1,
                y0 - bh,
                bw * 0.8,
                bh
            );
            // A state never visited is marked, so it is not mistaken for a small bar.
            let ink = if v == 0.0 { "#d62728" } else { "#222" };
            if v == 0.0 {
                let _ = write!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="9" fill="{ink}">0</text>"##,
                    x + bw / 2.0,
                    y0 - 3.0
                );
            }
            let _ = write!(
                out,
                r#"<text transform="translate({:.1},{:.1}) rotate(-60)" text-anchor="end" font-size="9" fill="{ink}">{}</text>"#,
                x + bw / 2.0,
                y0 + 10.0,
                escape(label)
            );
        }
    }
}

/// A recorded trajectory: (x, y) in m, NaN pairs break the line.
pub type Trail = Vec<(f32, f32)>;

/// The positions of a recorded trail (`None` when nothing was recorded: the figure then
/// draws the corridors of the states passed).
pub fn positions(trail: &[hierarchy::TrailPoint]) -> Option<Trail> {
    (!trail.is_empty()).then(|| trail.iter().map(|p| (p.x, p.y)).collect())
}

/// A greedy run with its trail, when the low level recorded one.
pub type TrailedRun = (GreedyRun, Option<Trail>);

/// The maze with superposed trajectories.
pub struct MazePanel<'a> {
    /// Title.
    pub title: String,
    /// The state space (maze, labels, door positions).
    pub world: &'a World,
    /// Trajectories: name, colour, points.
    pub paths: Vec<(String, String, Trail)>,
    /// Blocked cells to mark.
    pub blocked: Vec<maze::Cell>,
}

impl Panel for MazePanel<'_> {
    fn draw(&self, out: &mut String, a: Rect) {
        let m = self.world.maze();
        let (cols, rows) = (m.cols() as f64, m.rows() as f64);
        let s = m.cell_size as f64;
        let legend = 190.0;
        let k = ((a.w - legend - 20.0) / (cols * s)).min((a.h - 40.0) / (rows * s));
        let (ox, oy) = (a.x + 10.0, a.y + 30.0);
        let px = |x: f64, y: f64| (ox + x * k, oy + (rows * s - y) * k);
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">{}</text>"#,
            a.x + a.w / 2.0,
            a.y + 18.0,
            escape(&self.title)
        );
        for c in m.cells() {
            let solid = !m.is_open(c);
            let blocked = self.blocked.contains(&c);
            let fill = if blocked {
                "#d62728"
            } else if solid {
                "#444"
            } else {
                "#f4f4f4"
            };
            let _ = write!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"#,
                ox + c.col as f64 * s * k,
                oy + c.row as f64 * s * k,
                s * k + 0.3,
                s * k + 0.3
            );
        }
        for (j, &cell) in m.topology().junctions().iter().enumerate() {
            let (x, y) = m.cell_center(cell);
            let (sx, sy) = px(x as f64, y as f64);
            let _ = write!(
                out,
                r##"<text x="{sx:.1}" y="{:.1}" text-anchor="middle" font-size="{:.0}" fill="#888">{}</text>"##,
                sy + 4.0,
                (s * k * 0.45).max(8.0),
                j + 1
            );
        }
        for g in &m.goals {
            let (x, y) = m.cell_center(g.cell);
            let (sx, sy) = px(x as f64, y as f64);
            let _ = write!(
                out,
                r##"<circle cx="{sx:.1}" cy="{sy:.1}" r="{:.1}" fill="none" stroke="#2ca02c" stroke-width="2"/><text x="{sx:.1}" y="{:.1}" text-anchor="middle" font-size="10" fill="#2ca02c">{}</text>"##,
                s * k * 0.35,
                sy - s * k * 0.45,
                escape(&g.name)
            );
        }
        let mut row = 0;
        for (name, color, pts) in &self.paths {
            let mut d = String::new();
            let mut pen = false;
            for &(x, y) in pts {
                if !x.is_finite() {
                    pen = false;
                    continue;
                }
                let (sx, sy) = px(x as f64, y as f64);
                let _ = write!(d, "{}{sx:.1},{sy:.1} ", if pen { "L" } else { "M" });
                pen = true;
            }
            let _ = write!(
                out,
                r#"<path d="{d}" fill="none" stroke="{color}" stroke-width="2" stroke-opacity="0.6"/>"#
            );
            if let Some(&(x, y)) = pts.iter().find(|p| p.0.is_finite()) {
                let (sx, sy) = px(x as f64, y as f64);
                let _ = write!(
                    out,
                    r#"<circle cx="{sx:.1}" cy="{sy:.1}" r="4" fill="{color}"/>"#
                );
            }
            if name.is_empty() {
                continue;
            }
            let ly = a.y + 40.0 + row as f64 * 16.0;
            row += 1;
            let lx = a.x + a.w - legend;
            let _ = write!(
                out,
                r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{color}" stroke-width="3"/><text x="{}" y="{}" font-size="10">{}</text>"#,
                lx + 18.0,
                lx + 22.0,
                ly + 3.0,
                escape(name)
            );
        }
    }
}

/// The corridor centre lines of a route of states (the topology's view of a run).
pub fn route_points(world: &World, states: &[StateId]) -> Vec<(f32, f32)> {
    let m = world.maze();
    let mut pts = Vec::new();
    if let Some(&s0) = states.first() {
        pts.push(m.cell_center(world.state(s0).cell));
    }
    for w in states.windows(2) {
        let t = (0..2)
            .filter_map(|a| world.truth(w[0], a))
            .find(|t| t.next == w[1]);
        match t {
            Some(t) => pts.extend(t.cells.iter().skip(1).map(|&c| m.cell_center(c))),
            None => pts.push(m.cell_center(world.state(w[1]).cell)),
        }
    }
    pts
}

fn color(i: usize) -> String {
    PALETTE[i % PALETTE.len()].to_string()
}

/// Writes `visits.svg`, `steps.svg`, `rewards.svg` and `greedy.svg` into `dir`.
/// `trails` holds, per run, the recorded positions when the low level records them.
pub fn train_figures(
    dir: &Path,
    trainer: &Trainer,
    runs: &[TrailedRun],
    low_level: &str,
) -> Result<(), String> {
    files::create_dir(dir).map_err(|e| e.to_string())?;
    let world = trainer.world();
    let m = world.maze();
    let tag = format!("{} — low level: {low_level}", m.name);
    let bars = Bars {
        title: format!("Visits per state (Fig. 4.3), {tag}"),
        labels: world.states().iter().map(|s| s.label.clone()).collect(),
        values: trainer.visits().iter().map(|&v| v as f64).collect(),
    };
    write(&dir.join("visits.svg"), &Svg::single(&bars, 900.0, 420.0))?;
    let eps = trainer.episodes();
    let starts: Vec<String> = trainer
        .starts()
        .iter()
        .map(|&s| world.label(s).to_string())
        .collect();
    for (file, title, y, value) in [
        (
            "steps.svg",
            "Steps per episode (Fig. 4.4)",
            "high-level decisions",
            (|e: &hierarchy::EpisodeStats| e.steps as f64) as fn(&hierarchy::EpisodeStats) -> f64,
        ),
        (
            "rewards.svg",
            "Reward sum per episode (Fig. 4.5)",
            "reward sum",
            |e: &hierarchy::EpisodeStats| e.reward_sum as f64,
        ),
    ] {
        let mut chart = LineChart::new(&format!("{title}, {tag}"), "episode", y);
        for (i, st) in starts.iter().enumerate() {
            let pts: Vec<(f64, f64)> = eps
                .iter()
                .filter(|e| &e.start == st)
                .map(|e| (e.episode as f64, value(e)))
                .collect();
            chart.add(Series::new(st.clone(), pts).color(color(i)).style(1.0, 0.7));
        }
        let all: Vec<f64> = eps.iter().map(value).collect();
        chart.add(
            Series::new("moving mean (20)", moving_average(&all, 20))
                .color("#000")
                .style(2.0, 1.0),
        );
        write(&dir.join(file), &Svg::single(&chart, 900.0, 420.0))?;
    }
    let paths = runs
        .iter()
        .enumerate()
        .map(|(i, (r, trail))| {
            let k = starts.iter().position(|s| s == &r.start).unwrap_or(i);
            let pts = trail
                .clone()
                .unwrap_or_else(|| route_points(world, &r.states));
            // One legend entry per start (the first of its runs; the others superpose).
            let first = runs.iter().position(|(x, _)| x.start == r.start) == Some(i);
            let same: Vec<&GreedyRun> = runs
                .iter()
                .map(|(x, _)| x)
                .filter(|x| x.start == r.start)
                .collect();
            let reached = same.iter().filter(|x| x.reached).count();
            let mean = same.iter().map(|x| x.time_s).sum::<f32>() / same.len().max(1) as f32;
            let name = if first {
                format!(
                    "{} {reached}/{} reached, mean {mean:.0} s",
                    r.start,
                    same.len()
                )
            } else {
                String::new()
            };
            (name, color(k), pts)
        })
        .collect();
    let panel = MazePanel {
        title: format!("Greedy trajectories per start (Fig. 4.6), {tag}"),
        world,
        paths,
        blocked: Vec::new(),
    };
    write(&dir.join("greedy.svg"), &Svg::single(&panel, 900.0, 640.0))
}

/// Writes the superposed leg trajectories of a tour to `path` (Fig. 4.7).
pub fn tour_figure(
    path: &Path,
    world: &World,
    report: &hierarchy::TourReport,
    trails: &[Option<Vec<(f32, f32)>>],
    low_level: &str,
    planner: &str,
    block: &[maze::Cell],
) -> Result<(), String> {
    let m = world.maze();
    let paths = report
        .legs
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let pts = trails
                .get(i)
                .cloned()
                .flatten()
                .unwrap_or_else(|| route_points(world, &l.states));
            let g = m.goal_index(&l.from).map_or(i, |g| g.0);
            (
                format!("{} → {} {:.0} s", l.from, l.to, l.time_s),
                color(g),
                pts,
            )
        })
        .collect();
    let title = format!(
        "Tour, {planner} planner (Fig. 4.7): {:.0} s vs oracle {} — {} — low level: {low_level}",
        report.total_time_s,
        report
            .oracle_total_s
            .map_or("-".into(), |o| format!("{o:.0} s")),
        m.name
    );
    let panel = MazePanel {
        title,
        world,
        paths,
        blocked: block.to_vec(),
    };
    write(path, &Svg::single(&panel, 960.0, 680.0))
}

/// Writes the before / blocked / reopened trajectories of `hrlnav dynamic` (Fig. 4.9).
pub fn dynamic_figure(
    path: &Path,
    world: &World,
    runs: &[(&str, &GreedyRun, Option<Trail>)],
    low_level: &str,
    block: &[maze::Cell],
) -> Result<(), String> {
    let paths = runs
        .iter()
        .enumerate()
        .map(|(i, (name, r, trail))| {
            let pts = trail
                .clone()
                .unwrap_or_else(|| route_points(world, &r.states));
            (format!("{name}: {:.0} s", r.time_s), color(i), pts)
        })
        .collect();
    let title = format!(
        "Blocked-path adaptation (Fig. 4.9) — {} — low level: {low_level}",
        world.maze().name
    );
    let panel = MazePanel {
        title,
        world,
        paths,
        blocked: block.to_vec(),
    };
    write(path, &Svg::single(&panel, 960.0, 680.0))
}
