// gridworld.js — the §2.1.3 GridWorld view: a wasm `GridView` experiment advanced a few
// moves per animation frame (or one by Step); draws the cells shaded by their learned value
// (best Q) or by visits (Fig. 2.4), the greedy arrows (Fig. 2.5), the agent, and the moves
// and reward curves (Fig. 2.3). The Q values are
// read straight out of wasm memory. α, γ and ε come from inputs that start at the thesis's
// values and are checked by the Rust side (a bad one shows its message). Cells can be toggled by hand (click: obstacle/free,
// shift-click: the goal) before a run; the Rust grid validator judges the result.

import { fitCanvas, drawCurve } from './draw.js';
import { gridEvaluation } from './wasm.js';

const $ = (id) => document.getElementById(id);

/** Sets the GridWorld section up; `pkg` is the wasm module, `memory` its memory. */
export function setupGridWorld(pkg, memory) {
  const canvas = $('gw-canvas');
  const st = {
    view: null, running: false, custom: null, steps: [], rewards: [], error: null, lastCurves: 0,
  };

  // The thesis's α, γ, ε (§2.1.3) from the gridworld crate, shown in the inputs.
  const defaults = Array.from(pkg.GridView.defaults(), (x) => Number(x.toPrecision(6)));
  [['gw-alpha', 0], ['gw-gamma', 1], ['gw-epsilon', 2]].forEach(([id, k]) => {
    if ($(id).value === '') $(id).value = String(defaults[k]);
  });

  /** The number in input `id`, NaN when it is empty or not a number (the Rust side
   * refuses it with a message naming the parameter). */
  function number(id) {
    const text = $(id).value.trim();
    return text === '' ? NaN : Number(text);
  }

  function rowsOf(name) {
    if (st.custom) return st.custom;
    const v = new pkg.GridView(name, '', 1, ...defaults, 1n);
    const cells = v.cells();
    const cols = v.cols();
    const rows = [];
    for (let r = 0; r < v.rows(); r++) rows.push(cells.slice(r * cols, (r + 1) * cols));
    v.free();
    return rows;
  }

  function build() {
    st.view?.free();
    st.view = null;
    st.steps = [];
    st.rewards = [];
    st.excess = null;
    const name = $('gw-grid').value;
    const episodes = Math.max(1, Number($('gw-episodes').value) || 500);
    const alpha = number('gw-alpha');
    const gamma = number('gw-gamma');
    const epsilon = number('gw-epsilon');
    const seed = BigInt(Math.max(0, Math.floor(Number($('gw-seed').value) || 1)));
    try {
      const text = st.custom ? JSON.stringify({ name: 'hand-drawn', rows: st.custom }) : '';
      st.view = new pkg.GridView(st.custom ? 'hand-drawn grid' : name, text, episodes, alpha, gamma, epsilon, seed);
      st.error = null;
      $('gw-error').textContent = '';
    } catch (e) {
      // A refused grid or parameter: the gridworld crate's message, e.g. "alpha must be
      // a number in (0, 1], got 1.5".
      st.error = String(e.message ?? e);
      $('gw-error').textContent = st.error;
    }
    draw();
  }

  function draw() {
    fitCanvas(canvas);
    const ctx = canvas.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    const rows = st.view ? null : rowsOf($('gw-grid').value);
    const v = st.view;
    const now = performance.now();
    if (v && now - st.lastCurves > 150) {
      st.lastCurves = now;
      st.steps.push(...v.steps_since(st.steps.length));
      st.rewards.push(...v.rewards_since(st.rewards.length));
      drawCurves();
      const e = gridEvaluation(v);
      st.excess = e.episodes ? Array.from(v.excess()) : null;
      $('gw-eval').textContent = `episode ${e.episodes} of ${$('gw-episodes').value}, ${e.total_steps} steps` +
        (e.episodes ? ` — greedy policy reaches the goal from ${e.reached} of ${e.cells} cells, ` +
          `${e.optimal} by a shortest path (optimal ratio ${e.optimal_ratio.toFixed(3)}, ` +
          `${e.mean_excess_steps.toFixed(2)} extra moves on average; red +n on a cell: n moves longer than the shortest, ` +
          '× : bumps or loops)' : '');
    }
    const R = v ? v.rows() : rows.length;
    const C = v ? v.cols() : rows[0].length;
    const cs = Math.min(canvas.width / C, canvas.height / R);
    const ox = (canvas.width - C * cs) / 2;
    const oy = (canvas.height - R * cs) / 2;
    const cells = v ? v.cells() : rows.join('');
    const visits = v ? v.visits() : null;
    let maxV = 1;
    if (visits) for (const x of visits) if (x > maxV) maxV = x;
    const policy = v && v.episodes_done() > 0 ? v.policy() : null;
    const q = v ? new Float32Array(memory.buffer, v.q_ptr(), v.q_len()) : null;
    // Value shading: each cell's best Q, scaled between the lowest and highest learned.
    const byValue = $('gw-shade').value === 'value';
    const best = (i) => Math.max(q[i * 4], q[i * 4 + 1], q[i * 4 + 2], q[i * 4 + 3]);
    const learned = (i) => q[i * 4] !== 0 || q[i * 4 + 1] !== 0 || q[i * 4 + 2] !== 0 || q[i * 4 + 3] !== 0;
    let qLo = Infinity;
    let qHi = -Infinity;
    if (q && byValue) {
      for (let i = 0; i < R * C; i++) {
        if (cells[i] === '#' || !learned(i)) continue;
        const b = best(i);
        if (b < qLo) qLo = b;
        if (b > qHi) qHi = b;
      }
    }
    for (let r = 0; r < R; r++) {
      for (let c = 0; c < C; c++) {
        const i = r * C + c;
        const x = ox + c * cs;
        const y = oy + r * cs;
        const ch = cells[i];
        if (ch === '#') ctx.fillStyle = '#4b5563';
        else if (byValue && q && qHi > qLo && learned(i)) {
          // Value: white (lowest) → teal (highest).
          const t = (best(i) - qLo) / (qHi - qLo);
          ctx.fillStyle = `rgb(${Math.round(255 - 200 * t)}, ${Math.round(255 - 90 * t)}, ${Math.round(255 - 110 * t)})`;
        } else if (!byValue && visits) {
          // Heat map: visits on a square-root scale, white → deep orange.
          const t = Math.sqrt(visits[i] / maxV);
          ctx.fillStyle = `rgb(255, ${Math.round(255 - 150 * t)}, ${Math.round(255 - 230 * t)})`;
        } else ctx.fillStyle = '#fff';
        ctx.fillRect(x, y, cs, cs);
        ctx.strokeStyle = '#e5e7eb';
        ctx.lineWidth = 1;
        ctx.strokeRect(x, y, cs, cs);
        if (ch === 'G') {
          ctx.fillStyle = '#16a34a';
          ctx.font = `600 ${cs * 0.5}px system-ui`;
          ctx.textAlign = 'center';
          ctx.textBaseline = 'middle';
          ctx.fillText('G', x + cs / 2, y + cs / 2);
        } else if (policy && ch === '.' && q) {
          const a = policy[i];
          if (learned(i)) arrow(ctx, x + cs / 2, y + cs / 2, cs * 0.32, a, dpr);
          const ex = st.excess?.[i] ?? 0;
          if (ex !== 0 && ex !== -1) {
            // Not a shortest path from here: +n moves, or × for a bump or a loop.
            ctx.fillStyle = '#b91c1c';
            ctx.font = `600 ${cs * 0.26}px system-ui`;
            ctx.textAlign = 'right';
            ctx.textBaseline = 'top';
            ctx.fillText(ex > 0 ? `+${ex}` : '×', x + cs - 2 * dpr, y + 2 * dpr);
          }
        }
      }
    }
    if (v && !v.is_done()) {
      const a = v.agent();
      const x = ox + (a % C) * cs + cs / 2;
      const y = oy + Math.floor(a / C) * cs + cs / 2;
      ctx.fillStyle = '#2563eb';
      ctx.beginPath();
      ctx.arc(x, y, cs * 0.22, 0, 2 * Math.PI);
      ctx.fill();
    }
    st.geom = { ox, oy, cs, R, C };

  }

  function drawCurves() {
    const empty = 'filled while the agent learns (Run)';
    drawCurve($('gw-steps'), st.steps, 'moves per episode', '#1f77b4', empty, { yTitle: 'moves' });
    drawCurve($('gw-reward'), st.rewards, 'reward sum per episode', '#d62728', empty, { yTitle: 'reward' });
  }

  function arrow(ctx, x, y, len, dir, dpr) {
    const a = { N: -Math.PI / 2, E: 0, S: Math.PI / 2, W: Math.PI }[dir];
    if (a === undefined) return;
    ctx.strokeStyle = '#111827';
    ctx.fillStyle = '#111827';
    ctx.lineWidth = 1.5 * dpr;
    const ex = x + Math.cos(a) * len;
    const ey = y + Math.sin(a) * len;
    ctx.beginPath();
    ctx.moveTo(x - Math.cos(a) * len * 0.6, y - Math.sin(a) * len * 0.6);
    ctx.lineTo(ex, ey);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(ex, ey);
    ctx.lineTo(ex - Math.cos(a - 0.5) * len * 0.5, ey - Math.sin(a - 0.5) * len * 0.5);
    ctx.lineTo(ex - Math.cos(a + 0.5) * len * 0.5, ey - Math.sin(a + 0.5) * len * 0.5);
    ctx.closePath();
    ctx.fill();
  }

  function frame() {
    if (st.running && st.view) {
      const n = Number($('gw-speed').value) || 1;
      st.view.run_steps(n);
      if (st.view.is_done()) {
        st.running = false;
        $('gw-run').textContent = 'Run';
        st.lastCurves = 0;
      }
      draw();
    }
    requestAnimationFrame(frame);
  }

  $('gw-run').addEventListener('click', () => {
    if (!st.view || st.view.is_done()) build();
    if (!st.view) return;
    st.running = !st.running;
    $('gw-run').textContent = st.running ? 'Pause' : 'Run';
  });
  $('gw-step').addEventListener('click', () => {
    if (!st.view || st.view.is_done()) build();
    if (!st.view) return;
    st.running = false;
    $('gw-run').textContent = 'Run';
    st.view.run_steps(1);
    st.lastCurves = 0;
    draw();
  });
  $('gw-shade').addEventListener('change', () => draw());
  $('gw-reset').addEventListener('click', () => {
    st.running = false;
    $('gw-run').textContent = 'Run';
    st.view?.free();
    st.view = null;
    st.steps = [];
    st.rewards = [];
    st.excess = null;
    $('gw-eval').textContent = '';
    draw();
    drawCurves();
  });
  $('gw-grid').addEventListener('change', () => {
    st.custom = null;
    $('gw-reset').click();
  });
  canvas.addEventListener('click', (ev) => {
    if (st.view || !st.geom) return; // edit only before a run
    const rect = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const c = Math.floor(((ev.clientX - rect.left) * dpr - st.geom.ox) / st.geom.cs);
    const r = Math.floor(((ev.clientY - rect.top) * dpr - st.geom.oy) / st.geom.cs);
    if (c < 0 || r < 0 || c >= st.geom.C || r >= st.geom.R) return;
    const rows = rowsOf($('gw-grid').value).map((x) => x.split(''));
    if (ev.shiftKey) {
      for (const row of rows) for (let i = 0; i < row.length; i++) if (row[i] === 'G') row[i] = '.';
      rows[r][c] = 'G';
    } else if (rows[r][c] !== 'G') rows[r][c] = rows[r][c] === '#' ? '.' : '#';
    st.custom = rows.map((x) => x.join(''));
    try {
      const probe = new pkg.GridView('hand-drawn grid', JSON.stringify({ name: 'hand-drawn', rows: st.custom }), 1, ...defaults, 1n);
      probe.free();
      $('gw-error').textContent = '';
    } catch (e) {
      $('gw-error').textContent = String(e.message ?? e);
    }
    draw();
  });
  window.addEventListener('resize', () => { draw(); drawCurves(); });
  draw();
  drawCurves();
  requestAnimationFrame(frame);
  return {
    state: () => ({
      running: st.running,
      episodes: st.view ? st.view.episodes_done() : 0,
      done: st.view ? st.view.is_done() : false,
      evaluation: st.view ? gridEvaluation(st.view) : null,
      moves: st.view ? gridEvaluation(st.view).total_steps : 0,
      error: $('gw-error').textContent || null,
    }),
  };
}
