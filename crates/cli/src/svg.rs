//! A small, dependency-free SVG plotting kit shared by the commands: line charts with
//! axes, ticks, labels and a legend; heat maps over a grid of cells; grids of arrows
//! (policies). Each chart is a [`Panel`] drawn into a [`Rect`]; an [`Svg`] document
//! places any number of panels, so a figure of several charts is one file.
//!
//! ```ignore
//! let mut chart = LineChart::new("Steps per episode", "episode", "steps");
//! chart.add(Series::new("α 0.3", points));
//! std::fs::write("steps.svg", Svg::single(&chart, 640.0, 360.0))?;
//! ```

#![allow(dead_code)]

use std::fmt::Write;

/// A rectangle in SVG user units (pixels), origin top-left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

impl Rect {
    /// A rectangle.
    pub fn new(x: f64, y: f64, w: f64, h: f64) -> Rect {
        Rect { x, y, w, h }
    }
}

/// Something that can draw itself into a rectangle of an SVG document.
pub trait Panel {
    /// Appends SVG elements drawing the panel inside `area`.
    fn draw(&self, out: &mut String, area: Rect);
}

/// An SVG document under construction.
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
}

impl Svg {
    /// An empty white document of `width × height` pixels.
    pub fn new(width: f64, height: f64) -> Svg {
        let mut body = String::new();
        let _ = write!(
            body,
            r#"<rect x="0" y="0" width="{width}" height="{height}" fill="white"/>"#
        );
        Svg {
            width,
            height,
            body,
        }
    }

    /// Draws `panel` into `area`.
    pub fn panel(&mut self, panel: &dyn Panel, area: Rect) -> &mut Svg {
        panel.draw(&mut self.body, area);
        self
    }

    /// Adds a centred title line at the top (y = 20).
    pub fn title(&mut self, text: &str) -> &mut Svg {
        let _ = write!(
            self.body,
            r#"<text x="{}" y="20" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
            self.width / 2.0,
            escape(text)
        );
        self
    }

    /// The finished document.
    pub fn finish(&self) -> String {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">{body}</svg>
"#,
            w = self.width,
            h = self.height,
            body = self.body
        )
    }

    /// A document holding one panel filling `width × height`.
    pub fn single(panel: &dyn Panel, width: f64, height: f64) -> String {
        let mut svg = Svg::new(width, height);
        svg.panel(panel, Rect::new(0.0, 0.0, width, height));
        svg.finish()
    }

    /// A document of `panels` laid out in a grid of `columns` columns, each cell
    /// `cell_w × cell_h`, under an optional title.
    pub fn grid(
        title: Option<&str>,
        panels: &[&dyn Panel],
        columns: usize,
        cell_w: f64,
        cell_h: f64,
    ) -> String {
        let columns = columns.max(1);
        let rows = panels.len().div_ceil(columns);
        let top = if title.is_some() { 30.0 } else { 0.0 };
        let mut svg = Svg::new(columns as f64 * cell_w, top + rows as f64 * cell_h);
        if let Some(t) = title {
            svg.title(t);
        }
        for (i, p) in panels.iter().enumerate() {
            let area = Rect::new(
                (i % columns) as f64 * cell_w,
                top + (i / columns) as f64 * cell_h,
                cell_w,
                cell_h,
            );
            svg.panel(*p, area);
        }
        svg.finish()
    }
}

/// Escapes `&`, `<`, `>` and `"` for SVG text and attributes.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A categorical palette (Tableau 10) for series.
pub const PALETTE: [&str; 10] = [
    "#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948", "#b07aa1", "#ff9da7",
    "#9c755f", "#bab0ac",
];

/// "Nice" tick values (1, 2, 5 × 10ᵏ steps) covering `[min, max]`, about `n` of them.
pub fn nice_ticks(min: f64, max: f64, n: usize) -> Vec<f64> {
    if !(min.is_finite() && max.is_finite()) || max <= min {
        return vec![min];
    }
    let raw = (max - min) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (min / step).ceil() as i64;
    let last = (max / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn format_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 10_000.0 || v.abs() < 0.01 {
        format!("{v:.0e}")
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

/// The viridis colour map (purple → green → yellow, as the thesis' heat maps) at
/// `t ∈ [0, 1]`, as `#rrggbb`.
pub fn viridis(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 9] = [
        (68.0, 1.0, 84.0),
        (71.0, 44.0, 122.0),
        (59.0, 81.0, 139.0),
        (44.0, 113.0, 142.0),
        (33.0, 144.0, 141.0),
        (39.0, 173.0, 129.0),
        (92.0, 200.0, 99.0),
        (170.0, 220.0, 50.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// The trailing moving average of `values` over `window` samples (shorter at the
/// start), as chart points `(index, mean)`.
pub fn moving_average(values: &[f64], window: usize) -> Vec<(f64, f64)> {
    let window = window.max(1);
    let mut sum = 0.0;
    let mut out = Vec::with_capacity(values.len());
    for (i, &v) in values.iter().enumerate() {
        sum += v;
        if i >= window {
            sum -= values[i - window];
        }
        out.push((i as f64, sum / (i + 1).min(window) as f64));
    }
    out
}

/// One line of a [`LineChart`].
#[derive(Clone, Debug)]
pub struct Series {
    /// The legend entry (empty: not in the legend).
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour; `None` picks from [`PALETTE`] by position.
    pub color: Option<String>,
    /// Stroke width in pixels.
    pub width: f64,
    /// Stroke opacity in `[0, 1]`.
    pub opacity: f64,
}

impl Series {
    /// A series with default style.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            color: None,
            width: 1.5,
            opacity: 1.0,
        }
    }

    /// The series with `color`.
    pub fn color(mut self, color: impl Into<String>) -> Series {
        self.color = Some(color.into());
        self
    }

    /// The series with stroke `width` and `opacity`.
    pub fn style(mut self, width: f64, opacity: f64) -> Series {
        self.width = width;
        self.opacity = opacity;
        self
    }
}

/// A line chart with axes, ticks, axis labels and a legend.
#[derive(Clone, Debug, Default)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// Label under the x axis.
    pub x_label: String,
    /// Label left of the y axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Fixed y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Fixed x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
}

impl LineChart {
    /// An empty chart.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChart {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..LineChart::default()
        }
    }

    /// Adds a series.
    pub fn add(&mut self, series: Series) -> &mut LineChart {
        self.series.push(series);
        self
    }

    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let fit = |f: &dyn Fn(&(f64, f64)) -> f64| {
            let (lo, hi) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(f(p)), hi.max(f(p)))
            });
            if lo > hi {
                (0.0, 1.0)
            } else if lo == hi {
                (lo - 1.0, hi + 1.0)
            } else {
                (lo, hi)
            }
        };
        (
            self.x_range.unwrap_or_else(|| fit(&|p| p.0)),
            self.y_range.unwrap_or_else(|| fit(&|p| p.1)),
        )
    }
}

impl Panel for LineChart {
    fn draw(&self, out: &mut String, area: Rect) {
        let ((x0, x1), (y0, y1)) = self.bounds();
        let plot = Rect::new(area.x + 62.0, area.y + 28.0, area.w - 78.0, area.h - 70.0);
        let sx = |x: f64| plot.x + (x - x0) / (x1 - x0) * plot.w;
        let sy = |y: f64| plot.y + plot.h - (y - y0) / (y1 - y0) * plot.h;
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13" font-weight="bold">{}</text>"#,
            plot.x + plot.w / 2.0,
            area.y + 18.0,
            escape(&self.title)
        );
        // Grid lines and ticks.
        for t in nice_ticks(y0, y1, 6) {
            let y = sy(t);
            let _ = write!(
                out,
                r##"<line x1="{}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#e5e5e5"/><text x="{}" y="{:.1}" text-anchor="end" font-size="10">{}</text>"##,
                plot.x,
                plot.x + plot.w,
                plot.x - 5.0,
                y + 3.5,
                format_tick(t)
            );
        }
        for t in nice_ticks(x0, x1, 8) {
            let x = sx(t);
            let _ = write!(
                out,
                r##"<line x1="{x:.1}" y1="{}" x2="{x:.1}" y2="{}" stroke="#e5e5e5"/><text x="{x:.1}" y="{}" text-anchor="middle" font-size="10">{}</text>"##,
                plot.y,
                plot.y + plot.h,
                plot.y + plot.h + 14.0,
                format_tick(t)
            );
        }
        let _ = write!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            plot.x, plot.y, plot.w, plot.h
        );
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="11">{}</text>"#,
            plot.x + plot.w / 2.0,
            plot.y + plot.h + 32.0,
            escape(&self.x_label)
        );
        let (lx, ly) = (area.x + 14.0, plot.y + plot.h / 2.0);
        let _ = write!(
            out,
            r#"<text x="{lx}" y="{ly}" text-anchor="middle" font-size="11" transform="rotate(-90 {lx} {ly})">{}</text>"#,
            escape(&self.y_label)
        );
        // Lines, clipped to the plot by clamping.
        for (i, s) in self.series.iter().enumerate() {
            let color = s
                .color
                .clone()
                .unwrap_or_else(|| PALETTE[i % PALETTE.len()].to_owned());
            let mut d = String::new();
            for &(x, y) in s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
            {
                let px = sx(x.clamp(x0, x1));
                let py = sy(y.clamp(y0, y1));
                let _ = write!(
                    d,
                    "{}{px:.1},{py:.1}",
                    if d.is_empty() { "M" } else { " L" }
                );
            }
            let _ = write!(
                out,
                r#"<path d="{d}" fill="none" stroke="{color}" stroke-width="{}" stroke-opacity="{}"/>"#,
                s.width, s.opacity
            );
        }
        // Legend, top right inside the plot.
        let named: Vec<(usize, &Series)> = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.name.is_empty())
            .collect();
        if !named.is_empty() {
            let width = 26.0
                + 6.2
                    * named
                        .iter()
                        .map(|(_, s)| s.name.chars().count())
                        .max()
                        .unwrap_or(0) as f64;
            let (bx, by) = (plot.x + plot.w - width - 6.0, plot.y + 6.0);
            let _ = write!(
                out,
                r##"<rect x="{bx:.1}" y="{by:.1}" width="{width:.1}" height="{}" fill="white" fill-opacity="0.85" stroke="#bbb"/>"##,
                8.0 + 14.0 * named.len() as f64
            );
            for (k, (i, s)) in named.iter().enumerate() {
                let color = s
                    .color
                    .clone()
                    .unwrap_or_else(|| PALETTE[i % PALETTE.len()].to_owned());
                let y = by + 14.0 + 14.0 * k as f64;
                let _ = write!(
                    out,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="2.5"/><text x="{:.1}" y="{:.1}" font-size="10">{}</text>"#,
                    bx + 5.0,
                    y - 3.5,
                    bx + 19.0,
                    y - 3.5,
                    bx + 23.0,
                    y,
                    escape(&s.name)
                );
            }
        }
    }
}

/// A heat map over a `rows × cols` grid of cells (row 0 on top), coloured by
/// [`viridis`] from the smallest to the largest value; `None` cells (obstacles) are
/// drawn dark grey. Optionally prints each value in its cell.
#[derive(Clone, Debug)]
pub struct HeatMap {
    /// Title above the map.
    pub title: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Row-major values; `None` for a blocked cell.
    pub values: Vec<Option<f64>>,
    /// Print the values (rounded) in the cells.
    pub show_values: bool,
    /// Extra per-cell labels drawn on top (row-major, empty string for none).
    pub labels: Vec<String>,
}

impl HeatMap {
    /// A heat map with values shown and no labels.
    pub fn new(title: &str, rows: usize, cols: usize, values: Vec<Option<f64>>) -> HeatMap {
        HeatMap {
            title: title.into(),
            rows,
            cols,
            values,
            show_values: true,
            labels: Vec::new(),
        }
    }
}

fn cell_geometry(area: Rect, rows: usize, cols: usize) -> (f64, f64, f64) {
    let top = 28.0;
    let size = ((area.w - 20.0) / cols.max(1) as f64)
        .min((area.h - top - 10.0) / rows.max(1) as f64)
        .max(1.0);
    let x = area.x + (area.w - size * cols as f64) / 2.0;
    (x, area.y + top, size)
}

impl Panel for HeatMap {
    fn draw(&self, out: &mut String, area: Rect) {
        let (x0, y0, size) = cell_geometry(area, self.rows, self.cols);
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13" font-weight="bold">{}</text>"#,
            area.x + area.w / 2.0,
            area.y + 18.0,
            escape(&self.title)
        );
        let finite = self
            .values
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        let span = if hi > lo { hi - lo } else { 1.0 };
        for r in 0..self.rows {
            for c in 0..self.cols {
                let i = r * self.cols + c;
                let (x, y) = (x0 + c as f64 * size, y0 + r as f64 * size);
                let value = self.values.get(i).copied().flatten();
                let fill = match value {
                    Some(v) => viridis((v - lo) / span),
                    None => "#3a3a3a".to_owned(),
                };
                let _ = write!(
                    out,
                    r#"<rect x="{x:.1}" y="{y:.1}" width="{size:.1}" height="{size:.1}" fill="{fill}" stroke="white" stroke-width="0.5"/>"#
                );
                let t = value.map(|v| (v - lo) / span).unwrap_or(0.0);
                let ink = if t > 0.6 { "black" } else { "white" };
                let (cx, cy) = (x + size / 2.0, y + size / 2.0);
                let label = self.labels.get(i).filter(|l| !l.is_empty());
                // With a label, the label takes the upper half and the value shrinks
                // into the lower half.
                if self.show_values
                    && let Some(v) = value
                {
                    let (dy, font) = if label.is_some() {
                        (0.36, 0.22)
                    } else {
                        (0.12, 0.3)
                    };
                    let _ = write!(
                        out,
                        r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="{:.1}" fill="{ink}">{}</text>"#,
                        cy + size * dy,
                        size * font,
                        format_tick(v.round())
                    );
                }
                if let Some(label) = label {
                    let dy = if self.show_values && value.is_some() {
                        0.02
                    } else {
                        0.15
                    };
                    let _ = write!(
                        out,
                        r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="{:.1}" font-weight="bold" fill="{ink}">{}</text>"#,
                        cy + size * dy,
                        size * 0.4,
                        escape(label)
                    );
                }
            }
        }
    }
}

/// What one cell of an [`ArrowGrid`] shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Mark {
    /// Nothing (a free cell without a policy).
    Blank,
    /// An obstacle, filled dark.
    Blocked,
    /// A label in a highlighted cell (a goal: `"G"`).
    Target(String),
    /// An arrow pointing `(dx, dy)` in screen directions (y down), e.g. `(0, -1)` up.
    Arrow(f64, f64),
}

/// A grid of cells with arrows (a policy map, Fig. 2.5). Cells listed in `highlight`
/// get a tinted background (e.g. cells whose greedy path is not the shortest).
#[derive(Clone, Debug)]
pub struct ArrowGrid {
    /// Title above the grid.
    pub title: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Row-major marks.
    pub marks: Vec<Mark>,
    /// Row-major highlight flags (may be empty).
    pub highlight: Vec<bool>,
}

impl Panel for ArrowGrid {
    fn draw(&self, out: &mut String, area: Rect) {
        let (x0, y0, size) = cell_geometry(area, self.rows, self.cols);
        let _ = write!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13" font-weight="bold">{}</text>"#,
            area.x + area.w / 2.0,
            area.y + 18.0,
            escape(&self.title)
        );
        for r in 0..self.rows {
            for c in 0..self.cols {
                let i = r * self.cols + c;
                let (x, y) = (x0 + c as f64 * size, y0 + r as f64 * size);
                let mark = self.marks.get(i).cloned().unwrap_or(Mark::Blank);
                let fill = match (&mark, self.highlight.get(i).copied().unwrap_or(false)) {
                    (Mark::Blocked, _) => "#3a3a3a",
                    (Mark::Target(_), _) => "#59a14f",
                    (_, true) => "#fde0c5",
                    _ => "#ffffff",
                };
                let _ = write!(
                    out,
                    r##"<rect x="{x:.1}" y="{y:.1}" width="{size:.1}" height="{size:.1}" fill="{fill}" stroke="#999" stroke-width="0.5"/>"##
                );
                let (cx, cy) = (x + size / 2.0, y + size / 2.0);
                match mark {
                    Mark::Arrow(dx, dy) => {
                        let n = (dx * dx + dy * dy).sqrt().max(1e-9);
                        let (ux, uy) = (dx / n, dy / n);
                        let l = size * 0.32;
                        let (tx, ty) = (cx + ux * l, cy + uy * l);
                        let (bx, by) = (cx - ux * l, cy - uy * l);
                        let h = size * 0.16;
                        let (px, py) = (-uy, ux);
                        let _ = write!(
                            out,
                            r#"<line x1="{bx:.1}" y1="{by:.1}" x2="{tx:.1}" y2="{ty:.1}" stroke="black" stroke-width="{:.1}"/><path d="M{tx:.1},{ty:.1} L{:.1},{:.1} L{:.1},{:.1} Z" fill="black"/>"#,
                            (size * 0.05).max(1.0),
                            tx - ux * h + px * h * 0.7,
                            ty - uy * h + py * h * 0.7,
                            tx - ux * h - px * h * 0.7,
                            ty - uy * h - py * h * 0.7,
                        );
                    }
                    Mark::Target(label) => {
                        let _ = write!(
                            out,
                            r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="{:.1}" font-weight="bold" fill="white">{}</text>"#,
                            cy + size * 0.15,
                            size * 0.45,
                            escape(&label)
                        );
                    }
                    Mark::Blank | Mark::Blocked => {}
                }
            }
        }
    }
}

/// A per-episode curve with its moving mean of 20 (the GridWorld figures, Figs. 2.3–2.5).
pub fn episode_curve(title: &str, y: &str, values: &[f64]) -> LineChart {
    let mut c = LineChart::new(title, "episode", y);
    let raw = values
        .iter()
        .enumerate()
        .map(|(i, &v)| (i as f64, v))
        .collect();
    c.add(
        Series::new("per episode", raw)
            .color(PALETTE[0])
            .style(1.0, 0.45),
    );
    c.add(
        Series::new("mean of 20", moving_average(values, 20))
            .color(PALETTE[2])
            .style(2.0, 1.0),
    );
    c
}

/// The visits of a GridWorld run as a heat map, the goal marked `G` (obstacles blank).
pub fn gridworld_visits(grid: &gridworld::Grid, visits: &[u32], title: &str) -> HeatMap {
    let values = (0..grid.states())
        .map(|s| grid.is_free(s).then(|| visits[s] as f64))
        .collect();
    let mut map = HeatMap::new(title, grid.rows(), grid.cols(), values);
    map.labels = (0..grid.states())
        .map(|s| {
            if s == grid.goal() {
                "G".into()
            } else {
                String::new()
            }
        })
        .collect();
    map
}

/// A GridWorld greedy policy (`N`, `E`, `S`, `W` per state) as arrows, the states whose
/// greedy path is longer than the shortest highlighted.
pub fn gridworld_policy(
    grid: &gridworld::Grid,
    policy: &[char],
    eval: &gridworld::Evaluation,
    title: &str,
) -> ArrowGrid {
    use gridworld::{Action, Cell};
    let marks = (0..grid.states())
        .map(|s| match grid.cell(s) {
            Cell::Obstacle => Mark::Blocked,
            Cell::Goal => Mark::Target("G".into()),
            Cell::Free => {
                let a = match policy[s] {
                    'N' => Action::N,
                    'E' => Action::E,
                    'S' => Action::S,
                    _ => Action::W,
                };
                let (dx, dy) = a.delta();
                Mark::Arrow(dx as f64, dy as f64)
            }
        })
        .collect();
    let highlight = (0..grid.states())
        .map(|s| grid.cell(s) == Cell::Free && eval.greedy_lengths[s] != eval.shortest_lengths[s])
        .collect();
    ArrowGrid {
        title: title.to_owned(),
        rows: grid.rows(),
        cols: grid.cols(),
        marks,
        highlight,
    }
}

/// Fig. B.3–B.4 (Appendix B, `hrlnav localise train` and the report) as four panels: training and validation loss (log scale), validation
/// position and heading error, and the learning rate (log scale) per epoch.
#[cfg(feature = "localise")]
pub fn localise_curves(report: &localise::TrainReport) -> String {
    let pts = |f: &dyn Fn(&localise::Epoch) -> f64| {
        report
            .epochs
            .iter()
            .map(|e| (e.epoch as f64, f(e)))
            .collect::<Vec<_>>()
    };
    let mut loss = LineChart::new("Model loss (MSE, scaled targets)", "epoch", "log10 loss");
    loss.add(Series::new(
        "train",
        pts(&|e| e.train_loss.max(1e-12).log10()),
    ));
    loss.add(Series::new(
        "validation",
        pts(&|e| e.val_loss.max(1e-12).log10()),
    ));
    let mut pos = LineChart::new("Validation mean position error", "epoch", "cm");
    pos.add(Series::new("position", pts(&|e| e.val_position_cm)));
    let mut head = LineChart::new("Validation mean heading error", "epoch", "degrees");
    head.add(Series::new("heading", pts(&|e| e.val_heading_deg)));
    let mut lr = LineChart::new("Learning rate (reduce on plateau)", "epoch", "log10 lr");
    lr.add(Series::new("lr", pts(&|e| e.lr.log10())));
    Svg::grid(
        Some("Appendix B: training of the localisation network"),
        &[&loss, &pos, &head, &lr],
        2,
        520.0,
        340.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        #[track_caller]
        fn check(min: f64, max: f64, expect: &[f64]) {
            assert_eq!(nice_ticks(min, max, 5), expect);
        }
        check(0.0, 10.0, &[0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        check(-3.0, 97.0, &[0.0, 20.0, 40.0, 60.0, 80.0]);
        check(0.0, 500.0, &[0.0, 100.0, 200.0, 300.0, 400.0, 500.0]);
        check(1.0, 1.0, &[1.0]);
    }

    #[test]
    fn documents_are_well_formed_and_escaped() {
        let mut chart = LineChart::new("a < b", "x", "y");
        chart.add(Series::new(
            "s&t",
            vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0)],
        ));
        let heat = HeatMap::new("h", 2, 2, vec![Some(1.0), None, Some(3.0), Some(2.0)]);
        let arrows = ArrowGrid {
            title: "p".into(),
            rows: 1,
            cols: 3,
            marks: vec![
                Mark::Arrow(1.0, 0.0),
                Mark::Blocked,
                Mark::Target("G".into()),
            ],
            highlight: vec![true, false, false],
        };
        let doc = Svg::grid(Some("fig"), &[&chart, &heat, &arrows], 2, 300.0, 200.0);
        assert!(doc.starts_with("<svg") && doc.trim_end().ends_with("</svg>"));
        assert!(doc.contains("a &lt; b") && doc.contains("s&amp;t"));
        assert!(!doc.contains("NaN"));
        assert_eq!(doc.matches("<svg").count(), 1);
    }

    #[test]
    fn moving_average_and_colours() {
        let m = moving_average(&[2.0, 4.0, 6.0, 8.0], 2);
        assert_eq!(m, vec![(0.0, 2.0), (1.0, 3.0), (2.0, 5.0), (3.0, 7.0)]);
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
        assert_eq!(viridis(f64::NAN), "#440154");
    }
}
