// draw.js — canvas drawing for the page: the maze (walls, solid and blocked cells,
// junction numbers, door labels, goals, starts), the robot (body, heading, six IR rays
// coloured by their Table 3.2 level), trails, and small charts (bars, curves). Every
// number drawn comes from wasm (the maze summary, the pose, the readings); this file
// only turns them into pixels. All canvases are sized in device pixels (crisp on
// high-DPI screens).

/** Colour of an IR level 1 (closest, 4–6 cm) … 6 (≥ 25 cm). */
export const LEVEL_COLOURS = ['#d7191c', '#f07c28', '#e8c21a', '#8cc63f', '#2c9f5a', '#5b8fd6'];
/**
 * Fills `el` with the legend of the six IR levels in the colours the rays are drawn in:
 * a swatch and the level's distance band per level, the bands from `edgesM` (the five
 * Table 3.2 edges in metres, `level_edges()` of the wasm package).
 */
export function levelLegend(el, edgesM) {
  const cm = edgesM.map((m) => Math.round(m * 100));
  const bands = cm.map((c, i) => (i === 0 ? `< ${c} cm` : `${cm[i - 1]}–${c}`));
  bands.push(`≥ ${cm[cm.length - 1]} cm`);
  el.replaceChildren();
  bands.forEach((t, i) => {
    const s = document.createElement('span');
    s.className = 'swatch';
    s.style.background = LEVEL_COLOURS[i];
    el.append(s, `${i + 1}: ${t} `);
  });
}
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
  // Positive even before the canvas has its size (a first frame may see a 1-pixel box).
  const scale = Math.max(1e-3, Math.min((canvas.width - 2 * pad) / w, (canvas.height - 2 * pad) / h));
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
 * Draws the maze. `opts`: `draft` (an invalid edited document to draw instead of the
 * maze: its cells, goals and starts; it has no topology, so no walls or labels),
 * `blocked` (cells), `highlight` (a cell to ring in red), `selected` (a cell to ring in
 * blue), `greedy` (polylines of cells), `policy` (what was learned at each door, see
 * `drawDoorPolicy`), `hoverDoor` (the label of the door under the pointer) and `cursor`
 * (the keyboard cursor's cell, ringed in green).
 */
export function drawMaze(ctx, v, maze, opts = {}) {
  const { dpr, cs } = v;
  const draft = opts.draft ?? null;
  const grid = draft ? draft.rows : maze.grid;
  const goals = draft ? Object.entries(draft.goals).map(([name, cell]) => ({ name, cell })) : maze.goals;
  const starts = draft ? draft.starts : maze.starts;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  ctx.fillStyle = '#d9dde3';
  for (let r = 0; r < grid.length; r++) {
    for (let c = 0; c < grid[r].length; c++) {
      if (grid[r][c] === '#') ctx.fillRect(v.cx(c), v.cy(r), cs + 0.5, cs + 0.5);
    }
  }
  if (draft) {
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
    if (opts.policy) drawDoorPolicy(ctx, v, opts.policy, opts.hoverDoor ?? null);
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
      // At least 10 CSS pixels: readable on a laptop screen.
      text(ctx, d.label, x, y, Math.max(10 * dpr, font * 0.85), '#374151');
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
  for (const s of starts) {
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
  for (const g of goals) {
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
  for (const [cell, colour] of [[opts.highlight, '#dc2626'], [opts.selected, '#2563eb'], [opts.cursor, '#059669']]) {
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
 * sensor directions; `mount` the sensors' distance from the centre (m): each ray is drawn
 * from its sensor on the belt to the point it reads, `mount + reading` from the centre.
 */
export function drawRobot(ctx, v, pose, radius, angles, sense, mount = 0) {
  const [x, y, th] = pose;
  const { dpr } = v;
  if (sense && sense.length === 12) {
    ctx.lineWidth = 1.8 * dpr;
    for (let i = 0; i < 6; i++) {
      const a = th + angles[i];
      const d = mount + sense[i];
      ctx.strokeStyle = LEVEL_COLOURS[Math.max(0, Math.min(5, sense[6 + i] - 1))];
      ctx.beginPath();
      ctx.moveTo(v.x(x + mount * Math.cos(a)), v.y(y + mount * Math.sin(a)));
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

/** About `n` round tick values covering [lo, hi]. */
export function ticks(lo, hi, n = 4) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / n;
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * p).find((x) => x >= raw) ?? 10 * p;
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  return out;
}

const fmtTick = (x) => (Math.abs(x) >= 1000 ? `${(x / 1000).toFixed(x % 1000 ? 1 : 0)}k` : Number.isInteger(x) ? String(x) : x.toFixed(1));

/** Chart frame: white background, title, axis titles; returns the plot box and context. */
function chartFrame(canvas, title, xTitle, yTitle) {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const W = canvas.width;
  const H = canvas.height;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  const box = { left: 46 * dpr, right: W - 8 * dpr, top: 20 * dpr, bottom: H - 30 * dpr, dpr, W, H };
  text(ctx, title, 4 * dpr, 9 * dpr, 11 * dpr, '#222', 'left', '600');
  text(ctx, xTitle, (box.left + box.right) / 2, H - 6 * dpr, 10 * dpr, '#444');
  ctx.save();
  ctx.translate(9 * dpr, (box.top + box.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  text(ctx, yTitle, 0, 0, 10 * dpr, '#444');
  ctx.restore();
  return { ctx, box };
}

/** Horizontal grid lines and labels at the y ticks of [lo, hi]. */
function yAxis(ctx, box, lo, hi, Y) {
  const { dpr } = box;
  ctx.strokeStyle = '#e5e7eb';
  ctx.lineWidth = 1;
  for (const t of ticks(lo, hi, 3)) {
    const y = Y(t);
    ctx.beginPath();
    ctx.moveTo(box.left, y);
    ctx.lineTo(box.right, y);
    ctx.stroke();
    text(ctx, fmtTick(t), box.left - 4 * dpr, y, 10 * dpr, '#444', 'right');
  }
}

/**
 * A bar chart of `values` with `labels` (Fig. 4.3's visits per door). Bars of one group
 * (`groupOf(label)`, a junction's doors) stand together under the group's name; `empty` is
 * written across it while every value is 0; bar `hover` is ringed. Returns the bars'
 * x ranges in CSS pixels (`[{x0, x1}]`), for hit tests.
 */
export function drawBars(canvas, labels, values, title, empty = '', { groupOf = null, xTitle = '', yTitle = '', hover = -1 } = {}) {
  const { ctx, box } = chartFrame(canvas, title, xTitle, yTitle);
  const { dpr } = box;
  const max = Math.max(1, ...values);
  const Y = (y) => box.bottom - (box.bottom - box.top) * y / max;
  yAxis(ctx, box, 0, max, Y);
  const groups = [];
  labels.forEach((l, i) => {
    const g = groupOf ? groupOf(l) : l;
    if (!groups.length || groups[groups.length - 1].name !== g) groups.push({ name: g, first: i, last: i });
    else groups[groups.length - 1].last = i;
  });
  const gap = groupOf ? 0.6 : 0;
  const slots = labels.length + gap * Math.max(0, groups.length - 1);
  const bw = (box.right - box.left) / Math.max(1, slots);
  const xs = [];
  let x = box.left;
  groups.forEach((g, k) => {
    if (k) x += gap * bw;
    const gx0 = x;
    for (let i = g.first; i <= g.last; i++) {
      const h = box.bottom - Y(values[i]);
      ctx.fillStyle = i === hover ? '#ff7f0e' : '#1f77b4';
      ctx.fillRect(x + bw * 0.1, box.bottom - h, bw * 0.8, h);
      xs.push({ x0: x / dpr, x1: (x + bw) / dpr });
      x += bw;
    }
    text(ctx, String(g.name), (gx0 + x) / 2, box.bottom + 8 * dpr, 10 * dpr, '#333');
  });
  ctx.strokeStyle = '#9ca3af';
  ctx.beginPath();
  ctx.moveTo(box.left, box.bottom);
  ctx.lineTo(box.right, box.bottom);
  ctx.stroke();
  if (empty && values.every((v) => !v)) text(ctx, empty, (box.left + box.right) / 2, (box.top + box.bottom) / 2, 11 * dpr, '#666');
  return xs;
}

/** The running mean of `values` over `window` points (the first ones over what there is). */
export function runningMean(values, window) {
  const out = new Array(values.length);
  let sum = 0;
  for (let i = 0; i < values.length; i++) {
    sum += values[i];
    if (i >= window) sum -= values[i - window];
    out[i] = sum / Math.min(i + 1, window);
  }
  return out;
}

/** A line chart of `values` (per episode): the raw line, faint, and over it a running mean
 *  over about a thirtieth of the run (at least 10 episodes), named in the legend; x and y
 *  ticks. `empty` is written across it while there are no values. */
export function drawCurve(canvas, values, title, colour = '#1f77b4', empty = '', { xTitle = 'episode', yTitle = '' } = {}) {
  const { ctx, box } = chartFrame(canvas, title, xTitle, yTitle);
  const { dpr } = box;
  if (values.length === 0) {
    if (empty) text(ctx, empty, (box.left + box.right) / 2, (box.top + box.bottom) / 2, 11 * dpr, '#666');
    return;
  }
  let lo = Infinity;
  let hi = -Infinity;
  for (const x of values) { if (x < lo) lo = x; if (x > hi) hi = x; }
  if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
  const n = values.length;
  const X = (i) => box.left + (box.right - box.left) * (n === 1 ? 0 : i / (n - 1));
  const Y = (y) => box.top + (box.bottom - box.top) * (1 - (y - lo) / (hi - lo));
  yAxis(ctx, box, lo, hi, Y);
  for (const t of ticks(1, n, 4)) {
    if (t < 1 || t > n || !Number.isInteger(t)) continue;
    text(ctx, fmtTick(t), X(t - 1), box.bottom + 8 * dpr, 10 * dpr, '#444');
  }
  ctx.strokeStyle = colour + '40';
  ctx.lineWidth = 1 * dpr;
  ctx.beginPath();
  values.forEach((y, i) => (i ? ctx.lineTo(X(i), Y(y)) : ctx.moveTo(X(i), Y(y))));
  ctx.stroke();
  const window = Math.max(10, Math.round(n / 30));
  const mean = runningMean(values, window);
  ctx.strokeStyle = colour;
  ctx.lineWidth = 2 * dpr;
  ctx.beginPath();
  mean.forEach((y, i) => (i ? ctx.lineTo(X(i), Y(y)) : ctx.moveTo(X(i), Y(y))));
  ctx.stroke();
  text(ctx, `thick: mean of ${window} episodes · ${n} episode${n === 1 ? '' : 's'}`, box.right, 9 * dpr, 10 * dpr, '#444', 'right');
}

/** Turn of each exit relative to the arrival heading (rad, counter-clockwise). */
const EXIT_TURN = { forward: 0, left: Math.PI / 2, right: -Math.PI / 2 };
const HEADINGS = { E: 0, N: Math.PI / 2, W: Math.PI, S: -Math.PI / 2 };

/**
 * What the high level has learned at each door, drawn where the door's label is: a disc
 * tinted by the door's share of the visits, and an arrow towards the greedy exit whose
 * width grows with the Q-value margin over the other exit (a thin arrow: nearly a tie).
 * `doors`: `[{door (the summary's), heading, actions: [a0, a1], q: [q0, q1], visits}]`;
 * `hover`: the label of a door to ring.
 */
export function drawDoorPolicy(ctx, v, doors, hover = null) {
  const { cs, dpr } = v;
  let maxVisits = 1;
  let maxMargin = 1e-6;
  for (const d of doors) {
    maxVisits = Math.max(maxVisits, d.visits);
    if (d.q) maxMargin = Math.max(maxMargin, Math.abs(d.q[0] - d.q[1]));
  }
  for (const d of doors) {
    const [c, r] = d.door.approach;
    const [jc, jr] = d.door.junction;
    const x = v.cx(c) + cs / 2 + (jc - c) * cs * 0.22;
    const y = v.cy(r) + cs / 2 + (jr - r) * cs * 0.22;
    if (d.visits > 0) {
      ctx.fillStyle = `rgba(255, 127, 14, ${(0.15 + 0.55 * Math.sqrt(d.visits / maxVisits)).toFixed(3)})`;
      ctx.beginPath();
      ctx.arc(x, y, cs * 0.3, 0, 2 * Math.PI);
      ctx.fill();
    }
    if (hover === d.door.label) {
      ctx.strokeStyle = '#2563eb';
      ctx.lineWidth = 2 * dpr;
      ctx.beginPath();
      ctx.arc(x, y, cs * 0.34, 0, 2 * Math.PI);
      ctx.stroke();
    }
    if (!d.q || (d.q[0] === 0 && d.q[1] === 0)) continue;
    const best = d.q[1] > d.q[0] ? 1 : 0;
    const turn = EXIT_TURN[d.actions[best]];
    if (turn === undefined) continue;
    const a = (HEADINGS[d.heading] ?? 0) + turn;
    const margin = Math.abs(d.q[0] - d.q[1]) / maxMargin;
    const len = cs * 0.42;
    const ex = x + Math.cos(a) * len;
    const ey = y - Math.sin(a) * len;
    ctx.strokeStyle = '#7c2d12';
    ctx.fillStyle = '#7c2d12';
    ctx.lineWidth = (1 + 4 * margin) * dpr;
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(ex, ey);
    ctx.stroke();
    const h = cs * 0.14 + ctx.lineWidth;
    ctx.beginPath();
    ctx.moveTo(ex + Math.cos(a) * h * 0.6, ey - Math.sin(a) * h * 0.6);
    ctx.lineTo(ex + Math.cos(a + 2.3) * h, ey - Math.sin(a + 2.3) * h);
    ctx.lineTo(ex + Math.cos(a - 2.3) * h, ey - Math.sin(a - 2.3) * h);
    ctx.closePath();
    ctx.fill();
  }
}
