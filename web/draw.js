// draw.js — canvas drawing for the page: the maze (walls, solid and blocked cells,
// junction numbers, door labels, goals, starts), the robot (body, heading, six IR rays
// coloured by their Table 3.2 level), trails, and small charts (bars, curves). Every
// number drawn comes from wasm (the maze summary, the pose, the readings); this file
// only turns them into pixels. All canvases are sized in device pixels (crisp on
// high-DPI screens).

/** Colour of an IR level 1 (closest, 4–6 cm) … 6 (≥ 25 cm). */
export const LEVEL_COLOURS = ['#d7191c', '#f07c28', '#e8c21a', '#8cc63f', '#2c9f5a', '#5b8fd6'];
/** One colour per tour leg. */
export const LEG_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];

/** Sizes `canvas` to its CSS box × devicePixelRatio; returns the ratio. */
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  const w = Math.max(1, Math.round(rect.width * dpr));
  const h = Math.max(1, Math.round(rect.height * dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  return dpr;
}

/** World (metres, y up) ↔ canvas (device pixels, y down) for a maze summary. */
export function makeView(canvas, maze) {
  const s = maze.cell_size;
  const w = maze.cols * s;
  const h = maze.rows * s;
  const dpr = window.devicePixelRatio || 1;
  const pad = 6 * dpr;
  const scale = Math.min((canvas.width - 2 * pad) / w, (canvas.height - 2 * pad) / h);
  const ox = (canvas.width - w * scale) / 2;
  const oy = (canvas.height - h * scale) / 2;
  const cs = s * scale;
  return {
    dpr, scale, ox, oy, cs, s,
    x: (x) => ox + x * scale,
    y: (y) => oy + (h - y) * scale,
    /** Top-left canvas corner of cell (c, r). */
    cx: (c) => ox + c * cs,
    cy: (r) => oy + r * cs,
    /** The cell under canvas point (px, py), or null. */
    cellAt: (px, py) => {
      const c = Math.floor((px - ox) / cs);
      const r = Math.floor((py - oy) / cs);
      return c >= 0 && r >= 0 && c < maze.cols && r < maze.rows ? [c, r] : null;
    },
  };
}

function text(ctx, str, x, y, size, colour, align = 'center', weight = '') {
  ctx.font = `${weight} ${size}px system-ui, sans-serif`;
  ctx.textAlign = align;
  ctx.textBaseline = 'middle';
  ctx.lineWidth = Math.max(2, size / 4);
  ctx.strokeStyle = 'rgba(255,255,255,0.85)';
  ctx.strokeText(str, x, y);
  ctx.fillStyle = colour;
  ctx.fillText(str, x, y);
}

/**
 * Draws the maze. `opts`: `grid` (row strings to draw instead of the maze's, for an
 * invalid draft), `blocked` (cells), `highlight` (a cell to ring in red), `selected`
 * (a cell to ring in blue), `visits` (per-door counts shown as a tint), `greedy`
 * (polylines of cells).
 */
export function drawMaze(ctx, v, maze, opts = {}) {
  const { dpr, cs } = v;
  const grid = opts.grid ?? maze.grid;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  ctx.fillStyle = '#d9dde3';
  for (let r = 0; r < grid.length; r++) {
    for (let c = 0; c < grid[r].length; c++) {
      if (grid[r][c] === '#') ctx.fillRect(v.cx(c), v.cy(r), cs + 0.5, cs + 0.5);
    }
  }
  if (opts.grid) {
    // An invalid draft: no walls or topology to show, only the grid.
    ctx.strokeStyle = '#c9ced6';
    ctx.lineWidth = 1;
    ctx.strokeRect(v.cx(0), v.cy(0), grid[0].length * cs, grid.length * cs);
  } else {
    ctx.strokeStyle = '#1d2a3a';
    ctx.lineWidth = 2 * dpr;
    ctx.lineCap = 'round';
    ctx.beginPath();
    const w = maze.walls;
    for (let i = 0; i + 3 < w.length; i += 4) {
      ctx.moveTo(v.x(w[i]), v.y(w[i + 1]));
      ctx.lineTo(v.x(w[i + 2]), v.y(w[i + 3]));
    }
    ctx.stroke();
    const font = Math.max(8 * dpr, Math.min(12 * dpr, cs * 0.26));
    for (const j of maze.junctions) {
      const [c, r] = j.cell;
      text(ctx, String(j.number), v.cx(c) + cs / 2, v.cy(r) + cs / 2, font * 1.1, '#6b7280', 'center', '600');
    }
    for (const d of maze.doors) {
      // Label in the approach cell, pushed towards the junction.
      const [c, r] = d.approach;
      const [jc, jr] = d.junction;
      const x = v.cx(c) + cs / 2 + (jc - c) * cs * 0.22;
      const y = v.cy(r) + cs / 2 + (jr - r) * cs * 0.22;
      text(ctx, d.label, x, y, font * 0.85, '#4b5563');
    }
  }
  for (const b of opts.blocked ?? []) {
    const [c, r] = b;
    const x = v.cx(c);
    const y = v.cy(r);
    ctx.fillStyle = 'rgba(214, 39, 40, 0.25)';
    ctx.fillRect(x, y, cs, cs);
    ctx.strokeStyle = '#b91c1c';
    ctx.lineWidth = 2 * dpr;
    ctx.beginPath();
    ctx.moveTo(x + cs * 0.2, y + cs * 0.2);
    ctx.lineTo(x + cs * 0.8, y + cs * 0.8);
    ctx.moveTo(x + cs * 0.8, y + cs * 0.2);
    ctx.lineTo(x + cs * 0.2, y + cs * 0.8);
    ctx.stroke();
  }
  for (const path of opts.greedy ?? []) {
    ctx.strokeStyle = 'rgba(31, 119, 180, 0.35)';
    ctx.lineWidth = 5 * dpr;
    ctx.lineJoin = 'round';
    ctx.beginPath();
    path.forEach(([c, r], i) => {
      const x = v.cx(c) + cs / 2;
      const y = v.cy(r) + cs / 2;
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    });
    ctx.stroke();
  }
  const font = Math.max(9 * dpr, Math.min(13 * dpr, cs * 0.3));
  for (const s of maze.starts) {
    const [c, r] = s.cell;
    const a = { E: 0, N: Math.PI / 2, W: Math.PI, S: -Math.PI / 2 }[s.heading] ?? 0;
    const x = v.cx(c) + cs / 2;
    const y = v.cy(r) + cs / 2;
    ctx.fillStyle = 'rgba(120, 120, 120, 0.7)';
    ctx.beginPath();
    ctx.moveTo(x + Math.cos(a) * cs * 0.35, y - Math.sin(a) * cs * 0.35);
    ctx.lineTo(x + Math.cos(a + 2.4) * cs * 0.25, y - Math.sin(a + 2.4) * cs * 0.25);
    ctx.lineTo(x + Math.cos(a - 2.4) * cs * 0.25, y - Math.sin(a - 2.4) * cs * 0.25);
    ctx.closePath();
    ctx.fill();
  }
  for (const g of maze.goals) {
    const [c, r] = g.cell;
    const x = v.cx(c) + cs / 2;
    const y = v.cy(r) + cs / 2;
    ctx.fillStyle = '#f59e0b';
    ctx.strokeStyle = '#92400e';
    ctx.lineWidth = 1.5 * dpr;
    ctx.beginPath();
    ctx.arc(x, y, cs * 0.2, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    text(ctx, g.name, x, y - cs * 0.38, font, '#92400e', 'center', '600');
  }
  for (const [cell, colour] of [[opts.highlight, '#dc2626'], [opts.selected, '#2563eb']]) {
    if (!cell) continue;
    ctx.strokeStyle = colour;
    ctx.lineWidth = 3 * dpr;
    ctx.strokeRect(v.cx(cell[0]) + 1.5 * dpr, v.cy(cell[1]) + 1.5 * dpr, cs - 3 * dpr, cs - 3 * dpr);
  }
}

/** Draws trails: `legs` is a list of `{colour, points: [x, y, x, y, …]}` (NaN: a gap). */
export function drawTrails(ctx, v, legs) {
  ctx.lineWidth = 2.5 * v.dpr;
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';
  for (const leg of legs) {
    const p = leg.points;
    ctx.strokeStyle = leg.colour;
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i + 1 < p.length; i += 2) {
      if (Number.isNaN(p[i])) { pen = false; continue; }
      if (pen) ctx.lineTo(v.x(p[i]), v.y(p[i + 1])); else ctx.moveTo(v.x(p[i]), v.y(p[i + 1]));
      pen = true;
    }
    ctx.stroke();
  }
}

/**
 * Draws the robot at `pose` `[x, y, θ]` with radius `radius` (m); `sense` is the
 * 12 numbers of `Nav.sense_at` (6 readings in m, 6 levels) or empty; `angles` the six
 * sensor directions.
 */
export function drawRobot(ctx, v, pose, radius, angles, sense) {
  const [x, y, th] = pose;
  const { dpr } = v;
  if (sense && sense.length === 12) {
    ctx.lineWidth = 1.8 * dpr;
    for (let i = 0; i < 6; i++) {
      const a = th + angles[i];
      const d = sense[i];
      ctx.strokeStyle = LEVEL_COLOURS[Math.max(0, Math.min(5, sense[6 + i] - 1))];
      ctx.beginPath();
      ctx.moveTo(v.x(x), v.y(y));
      ctx.lineTo(v.x(x + d * Math.cos(a)), v.y(y + d * Math.sin(a)));
      ctx.stroke();
      ctx.fillStyle = ctx.strokeStyle;
      ctx.beginPath();
      ctx.arc(v.x(x + d * Math.cos(a)), v.y(y + d * Math.sin(a)), 2 * dpr, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  ctx.fillStyle = '#2f7d4a';
  ctx.strokeStyle = '#14532d';
  ctx.lineWidth = 1.5 * dpr;
  ctx.beginPath();
  ctx.arc(v.x(x), v.y(y), radius * v.scale, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  ctx.strokeStyle = '#fff';
  ctx.lineWidth = 2.5 * dpr;
  ctx.beginPath();
  ctx.moveTo(v.x(x), v.y(y));
  ctx.lineTo(v.x(x + radius * Math.cos(th)), v.y(y + radius * Math.sin(th)));
  ctx.stroke();
}

/** A bar chart of `values` with `labels` (Fig. 4.3's visits per door); `empty` is
 *  written across it while every value is 0. */
export function drawBars(canvas, labels, values, title, empty = '') {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const W = canvas.width;
  const H = canvas.height;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  const top = 18 * dpr;
  const bottom = 30 * dpr;
  const left = 34 * dpr;
  text(ctx, title, left, 9 * dpr, 11 * dpr, '#333', 'left', '600');
  const max = Math.max(1, ...values);
  const n = Math.max(1, values.length);
  const bw = (W - left - 4 * dpr) / n;
  ctx.fillStyle = '#1f77b4';
  values.forEach((val, i) => {
    const h = (H - top - bottom) * val / max;
    ctx.fillRect(left + i * bw + bw * 0.1, H - bottom - h, bw * 0.8, h);
  });
  text(ctx, String(max), left - 3 * dpr, top, 9 * dpr, '#555', 'right');
  text(ctx, '0', left - 3 * dpr, H - bottom, 9 * dpr, '#555', 'right');
  if (empty && values.every((x) => !x)) text(ctx, empty, W / 2, (top + H - bottom) / 2, 11 * dpr, '#888');
  ctx.save();
  const fs = Math.min(9 * dpr, bw * 0.9);
  labels.forEach((l, i) => {
    ctx.save();
    ctx.translate(left + i * bw + bw / 2, H - bottom + 3 * dpr);
    ctx.rotate(-Math.PI / 3);
    ctx.font = `${fs}px system-ui, sans-serif`;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    ctx.fillStyle = '#444';
    ctx.fillText(l, 0, 0);
    ctx.restore();
  });
  ctx.restore();
}

/** A line chart of `values` (per episode), with a running mean over `smooth` points;
 *  `empty` is written across it while there are no values. */
export function drawCurve(canvas, values, title, colour = '#1f77b4', smooth = 10, empty = '') {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const W = canvas.width;
  const H = canvas.height;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  const top = 18 * dpr;
  const bottom = 14 * dpr;
  const left = 40 * dpr;
  const right = 6 * dpr;
  text(ctx, title, left, 9 * dpr, 11 * dpr, '#333', 'left', '600');
  if (values.length === 0) {
    if (empty) text(ctx, empty, W / 2, (top + H - bottom) / 2, 11 * dpr, '#888');
    return;
  }
  let lo = Infinity;
  let hi = -Infinity;
  for (const x of values) { if (x < lo) lo = x; if (x > hi) hi = x; }
  if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
  const X = (i) => left + (W - left - right) * (values.length === 1 ? 0 : i / (values.length - 1));
  const Y = (y) => top + (H - top - bottom) * (1 - (y - lo) / (hi - lo));
  ctx.strokeStyle = '#e5e7eb';
  ctx.lineWidth = 1;
  ctx.strokeRect(left, top, W - left - right, H - top - bottom);
  ctx.strokeStyle = colour + '55';
  ctx.lineWidth = 1 * dpr;
  ctx.beginPath();
  values.forEach((y, i) => (i ? ctx.lineTo(X(i), Y(y)) : ctx.moveTo(X(i), Y(y))));
  ctx.stroke();
  ctx.strokeStyle = colour;
  ctx.lineWidth = 2 * dpr;
  ctx.beginPath();
  let sum = 0;
  values.forEach((y, i) => {
    sum += y;
    if (i >= smooth) sum -= values[i - smooth];
    const m = sum / Math.min(i + 1, smooth);
    if (i) ctx.lineTo(X(i), Y(m)); else ctx.moveTo(X(i), Y(m));
  });
  ctx.stroke();
  const fmt = (x) => (Math.abs(x) >= 100 ? x.toFixed(0) : x.toFixed(1));
  text(ctx, fmt(hi), left - 3 * dpr, top, 9 * dpr, '#555', 'right');
  text(ctx, fmt(lo), left - 3 * dpr, H - bottom, 9 * dpr, '#555', 'right');
  text(ctx, `${values.length} episodes`, W - right, H - 6 * dpr, 9 * dpr, '#555', 'right');
}
