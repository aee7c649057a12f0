// main.js — the page's entry point (a plain ES module, no bundler).
//
// Loads the wasm package (web/pkg, built by `make wasm`) and the pretrained low-level
// tables (web/tables), picks a maze (`?maze=<name>` or the picker; default city), and
// wires the controls: train the high level in time slices of at most ~12 ms (progress,
// visits per door, steps and reward curves), play multi-goal tours at 1×…200× or
// instantly with pause and single step, block corridors with a click, edit the maze
// (every draft goes through the Rust validator; an invalid one never replaces the last
// valid maze), import / export / save mazes, and the GridWorld view. All numbers come
// from wasm; this file only schedules, draws and wires. `window.hrlnav` is the
// scripting API documented in the README ("The page").

import { fitCanvas, makeView, drawMaze, drawTrails, drawRobot, drawBars, drawCurve, LEG_COLOURS } from './draw.js';
import * as ed from './editor.js';
import { setupGridWorld } from './gridworld.js';

/** The shipped maze files offered by the picker (mazes/<name>.json). */
const SHIPPED = ['city', 'maze1', 'maze2', 'tmaze', 'corridor', 'lowlevel'];
const DEFAULT_ROUTE = 'home,library,gym,restaurant,home';
const SAVED_KEY = 'hrlnav.saved-mazes';
/** localStorage key of a maze's blocked-door memory (§4.4; the `--memory FILE` format). */
const memoryKey = (maze) => `hrlnav.blocked-memory.${maze}`;
/** A training slice stops after this many milliseconds (the page stays responsive). */
const SLICE_MS = 12;

const $ = (id) => document.getElementById(id);
const canvas = $('world');
const statusEl = $('status');

const app = {
  pkg: null, memory: null, angles: null, radius: 0.0355,
  nav: null, maze: null, doc: null, source: '', draft: null, draftError: null,
  history: new ed.History(), selected: null, blocked: [],
  tables: { ok: false, error: 'not loaded yet', bytes: null },
  busy: null, trained: null, visits: [], steps: [], rewards: [], trainWallS: 0,
  tour: null, robot: null, frames: 0, fps: 0, frameMs: 0, frameTimes: [], error: null,
  base: document.createElement('canvas'), staticDirty: true, view: null, gw: null,
  pen: null, baseFor: null, robotBox: null,
};

// ---------------------------------------------------------------------------------------
// Messages

/** Shows a message; an error is also logged and kept in `state().error`, unless it is a
 *  refused user input (`refused`: shown in red, nothing broke). */
function showStatus(message, isError = false, refused = false) {
  statusEl.textContent = message;
  statusEl.classList.toggle('error', isError);
  if (isError && !refused) {
    app.error = message;
    console.error(`hrlnav: ${message}`);
  }
}

function showEditError(res) {
  const el = $('edit-error');
  if (!res) {
    el.hidden = true;
    el.textContent = '';
    return;
  }
  el.hidden = false;
  el.textContent = `${res.error}\nThe last valid maze stays in use; fix the draft or undo.`;
}

// ---------------------------------------------------------------------------------------
// Loading

async function loadWasm() {
  try {
    const pkg = await import('./pkg/web.js');
    const wasm = await pkg.default();
    return { pkg, memory: wasm.memory };
  } catch (e) {
    throw new Error(`could not load the wasm package web/pkg/web.js (run \`make demo\` to build it): ${e.message ?? e}`);
  }
}

async function fetchText(url) {
  let res;
  try {
    res = await fetch(url, { cache: 'no-store' });
  } catch (e) {
    throw new Error(`could not fetch ${url}: ${e.message ?? e}`);
  }
  if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
  return res.text();
}

/** Fetches the four low-level tables; never throws (the page works without them). */
async function loadTables() {
  const names = ['forward', 'left', 'right', 'turnaround'];
  try {
    const bytes = await Promise.all(names.map(async (n) => {
      const url = `web/tables/${n}.table`;
      const res = await fetch(url, { cache: 'no-store' }).catch((e) => { throw new Error(`${url}: ${e.message ?? e}`); });
      if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
      return new Uint8Array(await res.arrayBuffer());
    }));
    return { ok: true, error: null, bytes };
  } catch (e) {
    return { ok: false, error: String(e.message ?? e), bytes: null };
  }
}

/** The low level a run uses when none is named: the simulated E-puck when its tables loaded (as `hrlnav`'s default), else the corridor-time model. */
function defaultLowLevel() {
  return app.tables?.ok ? 'sim' : 'topo';
}

/** What the page calls each low level (the reports' `low_level` field is `topo` or `sim`). */
const LOW_LEVEL_NAMES = { topo: 'corridor-time model', sim: 'simulated E-puck' };

/** `[[col, row], …]` as words: "1 blocked cell (col 1, row 5)", "2 blocked cells (…), (…)". */
function blockedWords(cells) {
  const list = cells.map(([c, r]) => `(col ${c}, row ${r})`).join(', ');
  return `${cells.length} blocked cell${cells.length === 1 ? '' : 's'} ${list}`;
}

function showTables() {
  const el = $('tables');
  const sim = document.querySelector('#low-level option[value=sim]');
  if (app.tables.ok) {
    el.textContent = `Low-level tables loaded (forward, left, right, turnaround: ${app.tables.bytes.map((b) => (b.length / 1024).toFixed(0)).join(', ')} KiB).`;
    el.classList.remove('error');
    sim.disabled = false;
  } else {
    el.textContent = `Low-level tables unavailable — ${app.tables.error}. The simulated robot cannot drive ` +
      '(build them with `make tables`); the corridor-time model (fast, no physics) still trains and tours.';
    el.classList.add('error');
    sim.disabled = true;
    $('low-level').value = 'topo';
  }
}

function savedMazes() {
  try {
    return JSON.parse(localStorage.getItem(SAVED_KEY) ?? '{}') ?? {};
  } catch {
    return {};
  }
}

function fillMazePicker(selected) {
  const sel = $('maze-select');
  sel.innerHTML = '';
  for (const n of SHIPPED) sel.add(new Option(`${n}.json`, `file:${n}`));
  for (const n of Object.keys(savedMazes())) sel.add(new Option(`${n} (saved in browser)`, `saved:${n}`));
  if (selected) sel.value = selected;
}

/** Validates `text` and, if valid, makes it the current maze. Returns the check result. */
function loadMazeText(source, text, { keepHistory = false } = {}) {
  const res = JSON.parse(app.pkg.check_maze(source, text));
  if (!res.ok) return res;
  let doc;
  try {
    doc = ed.normalise(JSON.parse(text));
  } catch {
    doc = ed.normalise(JSON.parse(res.maze.file));
  }
  setMaze(res.maze, source, doc, keepHistory);
  return res;
}

function setMaze(summary, source, doc, keepHistory) {
  stopTour();
  const nav = new app.pkg.Nav(source, summary.file);
  if (app.tables.ok) {
    try {
      nav.set_tables(...app.tables.bytes);
    } catch (e) {
      app.tables = { ok: false, error: `a table is corrupt: ${e.message ?? e}`, bytes: null };
      showTables();
    }
  }
  app.nav?.free();
  app.nav = nav;
  loadMemory(summary.name);
  app.maze = summary;
  app.states = JSON.parse(nav.states());
  app.source = source;
  app.doc = doc;
  app.draft = null;
  app.draftError = null;
  if (!keepHistory) app.history = new ed.History();
  app.blocked = summary.blocked.map((c) => [c[0], c[1]]);
  app.trained = null;
  app.greedyTrails = null;
  app.visits = [];
  app.steps = [];
  app.rewards = [];
  app.robot = null;
  app.selected = null;
  showEditError(null);
  $('maze-name').textContent = `${summary.name}: ${summary.cols}×${summary.rows} cells, ${summary.junctions.length} junctions, ` +
    `${summary.doors.length} doors, ${summary.goals.length} goals`;
  const goalSel = $('train-goal');
  goalSel.innerHTML = '';
  for (const g of summary.goals) goalSel.add(new Option(g.name, g.name));
  if (summary.goals.length === 0) goalSel.add(new Option('(no goal)', ''));
  const names = summary.goals.map((g) => g.name);
  $('tour-route').value = DEFAULT_ROUTE.split(',').every((n) => names.includes(n)) ? DEFAULT_ROUTE : names.join(',');
  $('tour-table').tBodies[0].innerHTML = '';
  showGoalHints(summary);
  // The thesis trains maze 1 (12 doors) for 300 episodes and maze 2 (33 doors) for 500.
  $('train-episodes').value = summary.doors.length > 12 ? 500 : 300;
  $('train-result').textContent = '';
  $('train-progress').value = 0;
  canvas.style.aspectRatio = `${summary.cols} / ${summary.rows}`;
  canvas.style.setProperty('--maze-aspect', String(summary.cols / summary.rows));
  app.staticDirty = true;
  drawCharts();
  showStatus(`${source}: ${summary.description || summary.name}`);
}

/** Training needs a goal and a tour two: say so (and disable the buttons) instead of
 *  failing on a click. */
function showGoalHints(summary) {
  const n = summary.goals.length;
  const how = 'add one with “Click on the maze to: goals” (on a straight corridor cell)';
  const train = $('train-hint');
  train.hidden = n > 0;
  train.textContent = n > 0 ? '' : `This maze has no goal to learn: ${how}, or pick city, maze1 or maze2.`;
  $('train-run').disabled = n === 0;
  const tour = $('tour-hint');
  tour.hidden = n > 1;
  tour.textContent = n > 1 ? '' : `A tour needs at least two goals and this maze has ${n}: ${how}, or pick city.`;
  $('tour-play').disabled = n < 2;
  $('tour-step').disabled = n < 2;
}

// ---------------------------------------------------------------------------------------
// The blocked-door memory (§4.4), kept per maze in localStorage

/** Hands the maze's saved memory to wasm; a refused one is shown and dropped. */
function loadMemory(name) {
  let text = null;
  try {
    text = localStorage.getItem(memoryKey(name));
  } catch {
    text = null;
  }
  if (text) {
    try {
      app.nav.set_memory(text);
    } catch (e) {
      localStorage.removeItem(memoryKey(name));
      showStatus(`the blocked-door memory saved for ${name} does not fit this maze and was dropped: ${e.message ?? e}`, true, true);
    }
  }
  showMemory();
}

/** Writes wasm's memory to localStorage (an empty one removes the key) and shows it. */
function saveMemory() {
  const entries = showMemory();
  try {
    if (entries.length) localStorage.setItem(memoryKey(app.maze.name), app.nav.memory_json());
    else localStorage.removeItem(memoryKey(app.maze.name));
  } catch (e) {
    showStatus(`could not keep the blocked-door memory in this browser: ${e.message ?? e}`, true, true);
  }
}

/** Shows the memory's entries; returns them. */
function showMemory() {
  const entries = JSON.parse(app.nav.memory_json()).blocked;
  app.memory = entries;
  $('memory').textContent = entries.length
    ? entries.map((e) => `${e.state} → ${e.action}${e.open_seen ? ' (seen open again)' : ''}`).join(', ')
    : 'empty';
  $('memory-clear').disabled = entries.length === 0;
  return entries;
}

// ---------------------------------------------------------------------------------------
// Training in time slices

const channel = new MessageChannel();
const waiting = [];
channel.port1.onmessage = () => waiting.shift()?.();
/** Lets the browser run (input, rendering) before the next slice. */
function yieldToBrowser() {
  return new Promise((resolve) => {
    waiting.push(resolve);
    channel.port2.postMessage(0);
  });
}

function pullCurves() {
  const nav = app.nav;
  app.steps.push(...nav.steps_since(app.steps.length));
  app.rewards.push(...nav.rewards_since(app.rewards.length));
  app.visits = Array.from(nav.visits());
}

function drawCharts() {
  const doors = [];
  const counts = [];
  (app.states ?? []).forEach((s, i) => {
    if (s.door) {
      doors.push(s.label);
      counts.push(app.visits[i] ?? 0);
    }
  });
  const empty = 'filled while the high level trains (Train or Play tour)';
  drawBars($('chart-visits'), doors, counts, 'visits per door (Fig. 4.3)', empty);
  drawCurve($('chart-steps'), app.steps, 'decisions per episode (Fig. 4.4)', '#1f77b4', 10, empty);
  drawCurve($('chart-reward'), app.rewards, 'reward sum per episode (Fig. 4.5)', '#d62728', 10, empty);
}

/** A run given up because the visitor started something else (another maze): said as
 *  such, not as a failure. */
class Superseded extends Error {}

/** Shows why `what` (training, tour, …) did not finish: a plain note when it was superseded,
 *  an error otherwise. */
function showFailure(what, e) {
  if (e instanceof Superseded) showStatus(`${what} stopped: ${e.message}`);
  else showStatus(`${what} failed: ${e.message ?? e}`, true);
}

/**
 * Trains in slices; resolves to the report (`hrlnav train --json`'s object, or for
 * `multi` the trainer of a tour). Refuses to start while another run is busy.
 */
async function runTraining({ goal = '', episodes = 300, seed = 1, lowLevel = 'topo', multi = false } = {}) {
  if (app.busy) throw new Error(`the page is still ${app.busy}; wait for it to finish`);
  const nav = app.nav;
  stopTour();
  nav.train_begin(goal, episodes, BigInt(seed), multi, lowLevel);
  // The cells this training drives around (wasm's word: the page's blocks towards one
  // goal, the maze file's for a tour), said in the status line with the progress.
  const flat = Array.from(nav.train_blocked());
  const blocked = [];
  for (let i = 0; i + 1 < flat.length; i += 2) blocked.push([flat[i], flat[i + 1]]);
  const left = multi ? app.blocked.filter((b) => !blocked.some((c) => c[0] === b[0] && c[1] === b[1])) : [];
  const what = `training ${multi ? 'for the tour' : `towards ${goal || 'the goal'}`} with the ${LOW_LEVEL_NAMES[lowLevel] ?? lowLevel}` +
    (blocked.length ? `, ${blockedWords(blocked)} as walls` : '') +
    (left.length ? ` (${blockedWords(left)} left for the robot to find while it tours)` : '');
  const progress = () => showStatus(`${what}: ${nav.episodes_done()} of ${episodes} episodes…`);
  progress();
  app.busy = 'training';
  app.steps = [];
  app.rewards = [];
  app.visits = [];
  app.trained = null;
  app.greedyTrails = null;
  const bar = $('train-progress');
  bar.max = episodes;
  $('train-run').disabled = true;
  let wallMs = 0;
  let batch = 16;
  let lastDraw = 0;
  try {
    for (;;) {
      // Another maze loaded meanwhile freed this one's wasm object: stop before touching it.
      if (nav !== app.nav) throw new Superseded('another maze was loaded');
      if (nav.train_done()) break;
      const slice0 = performance.now();
      while (!nav.train_done() && performance.now() - slice0 < SLICE_MS - 2) {
        const t0 = performance.now();
        nav.train_run(batch);
        const t1 = performance.now();
        wallMs += t1 - t0;
        // Next batch: what fits in the rest of the slice at the measured rate (growing
        // at most 8× a call: the timer is coarse, and a simulated decision is slow).
        const perDecision = Math.max((t1 - t0) / batch, 1e-4);
        const room = Math.max(0.5, SLICE_MS - 2 - (t1 - slice0));
        batch = Math.max(1, Math.min(batch * 8, Math.floor(room / perDecision)));
      }
      const now = performance.now();
      if (now - lastDraw > 100) {
        lastDraw = now;
        bar.value = nav.episodes_done();
        progress();
        pullCurves();
        drawCharts();
      }
      if (!nav.train_done()) await yieldToBrowser();
    }
    bar.value = nav.episodes_done();
    pullCurves();
    drawCharts();
    saveMemory();
    const t0 = performance.now();
    const report = JSON.parse(nav.train_report(wallMs / 1000));
    app.trained = { goal, episodes, seed, lowLevel, multi, report, blocked, wallS: wallMs / 1000, reportMs: performance.now() - t0 };
    // Fig. 4.6: the greedy trajectory from every start, drawn while no tour plays.
    app.greedyTrails = JSON.parse(nav.greedy_trails()).map((g, i) => ({
      colour: LEG_COLOURS[i % LEG_COLOURS.length] + 'aa', points: g.points.map((x) => x ?? NaN), start: g.start,
    }));
    app.trainWallS = wallMs / 1000;
    return report;
  } finally {
    app.busy = null;
    $('train-run').disabled = (app.maze?.goals.length ?? 0) === 0;
  }
}

function showTrainReport(r) {
  const rows = r.greedy.map((g) => `${g.start}: ${g.reached ? 'reached' : `not reached (${g.failure})`} in ${g.time_s.toFixed(1)} s` +
    (g.oracle_time_s != null ? ` (oracle ${g.oracle_time_s.toFixed(1)} s)` : '') + ` — ${g.path.join(' → ')}`);
  const blocked = app.trained?.blocked ?? [];
  $('train-result').textContent = `${r.maze} → ${r.goal}: ${r.episodes} episode${r.episodes === 1 ? '' : 's'} in ${(r.train_wall_s * 1000).toFixed(1)} ms ` +
    `(${LOW_LEVEL_NAMES[r.low_level] ?? r.low_level}${blocked.length ? `, ${blockedWords(blocked)} as walls` : ''}), ` +
    `${r.capped_episodes} capped. Greedy runs:\n${rows.join('\n')}`;
}

// ---------------------------------------------------------------------------------------
// Tours

function stopTour() {
  app.tour = null;
}

async function ensureTourTraining(seed, lowLevel) {
  const t = app.trained;
  if (t && t.multi && t.seed === seed && t.lowLevel === lowLevel) return;
  await runTraining({ goal: '', episodes: 600, seed, lowLevel, multi: true });
}

function beginTour(route, planner) {
  app.nav.tour_begin(route, planner);
  app.tour = {
    route, planner, paused: false, finished: false, seg: null, legs: [{ colour: LEG_COLOURS[0], points: [] }],
    leg: 0, rows: [], report: null, decisions: 0, heading: null, simTime: 0,
  };
  $('tour-table').tBodies[0].innerHTML = '';
}

/** Fetches the next decision from wasm and makes it the current segment. */
function nextDecision() {
  const T = app.tour;
  const r = JSON.parse(app.nav.tour_step());
  T.decisions++;
  if (r.blocked) {
    saveMemory();
    showStatus(`the robot found the corridor blocked and came back to ${r.to}: door ${r.from} → ${r.action} ` +
      'enters the blocked-door memory, and the leg is replanned around it');
  }
  if (r.event === 'finished') {
    T.finished = true;
    T.seg = null;
    T.report = JSON.parse(app.nav.tour_report(app.trainWallS));
    showStatus(`tour done: ${T.report.all_reached ? 'every goal reached' : 'some legs failed'}, ` +
      `${T.report.total_time_s.toFixed(1)} s (oracle ${T.report.oracle_total_s?.toFixed(1) ?? '-'} s)`);
    return;
  }
  const pts = [];
  for (let i = 0; i + 2 < r.trail.length; i += 3) pts.push([r.trail[i] ?? NaN, r.trail[i + 1] ?? NaN, r.trail[i + 2]]);
  const duration = pts.length ? Math.max(1e-3, pts[pts.length - 1][2]) : 1e-3;
  T.seg = { r, pts, duration, t: 0, h0: T.heading };
}

function finishSegment() {
  const T = app.tour;
  const { r, pts } = T.seg;
  const leg = T.legs[T.leg];
  for (const [x, y] of pts) leg.points.push(x, y);
  const end = poseAt(T.seg, T.seg.duration);
  if (end) T.heading = end[2];
  if (r.leg) {
    addLegRow(r.leg);
    T.leg++;
    T.legs.push({ colour: LEG_COLOURS[T.leg % LEG_COLOURS.length], points: [] });
  }
  T.seg = null;
}

function addLegRow(l) {
  app.tour.rows.push(l);
  const tr = document.createElement('tr');
  const note = [l.plan, l.blocked_detections ? `${l.blocked_detections} block(s) detected` : '', l.note].filter(Boolean).join('; ');
  const cells = [`${l.from} → ${l.to}`, l.reached ? 'yes' : 'no', l.time_s.toFixed(1), l.oracle_time_s?.toFixed(1) ?? '-', note];
  cells.forEach((c, i) => {
    const td = document.createElement('td');
    td.textContent = c;
    if (i === 0) td.style.color = LEG_COLOURS[(app.tour.rows.length - 1) % LEG_COLOURS.length];
    tr.append(td);
  });
  $('tour-table').tBodies[0].append(tr);
}

/** The robot's pose `[x, y, θ]` `t` seconds into segment `seg`, or null during a jump. */
function poseAt(seg, t) {
  const p = seg.pts;
  if (p.length === 0) return null;
  let i = 0;
  while (i + 1 < p.length && p[i + 1][2] <= t) i++;
  const a = p[i];
  const b = p[Math.min(i + 1, p.length - 1)];
  if (Number.isNaN(a[0])) return Number.isNaN(b[0]) ? null : [b[0], b[1], seg.h0 ?? 0];
  if (Number.isNaN(b[0]) || b === a) return [a[0], a[1], headingNear(seg, i) ?? seg.h0 ?? 0];
  const span = b[2] - a[2];
  const f = span > 0 ? Math.min(1, Math.max(0, (t - a[2]) / span)) : 1;
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  let th;
  if (Math.hypot(dx, dy) > 1e-4) th = Math.atan2(dy, dx);
  else if (seg.r.action === 'invert') th = (seg.h0 ?? 0) + Math.PI * Math.min(1, t / seg.duration);
  else th = seg.h0 ?? 0;
  return [a[0] + dx * f, a[1] + dy * f, th];
}

function headingNear(seg, i) {
  const p = seg.pts;
  for (let k = i; k > 0; k--) {
    const dx = p[k][0] - p[k - 1][0];
    const dy = p[k][1] - p[k - 1][1];
    if (Math.hypot(dx, dy) > 1e-4) return Math.atan2(dy, dx);
  }
  return null;
}

/**
 * Advances the tour by `simDt` simulated seconds (Infinity: as far as `budgetMs` of
 * work allows, so an instant tour with the simulated robot never freezes the page).
 */
function advanceTour(simDt, budgetMs = SLICE_MS) {
  const T = app.tour;
  if (!T || T.paused) return;
  const t0 = performance.now();
  let guard = 0;
  while ((simDt > 0 || simDt === Infinity) && guard++ < 10000 && performance.now() - t0 < budgetMs) {
    if (!T.seg) {
      if (T.finished) break;
      nextDecision();
      if (!T.seg) break;
    }
    const remain = T.seg.duration - T.seg.t;
    if (simDt < remain) {
      T.seg.t += simDt;
      T.simTime += simDt;
      simDt = 0;
    } else {
      simDt -= remain;
      T.simTime += remain;
      T.seg.t = T.seg.duration;
      finishSegment();
    }
  }
}

/** One decision, then pause. */
function stepTour() {
  const T = app.tour;
  if (!T || T.finished) return;
  T.paused = false;
  if (!T.seg) nextDecision();
  if (T.seg) {
    T.simTime += T.seg.duration - T.seg.t;
    T.seg.t = T.seg.duration;
    finishSegment();
  }
  T.paused = true;
}

function tourSpeed() {
  const v = $('tour-speed').value;
  return v === 'instant' ? Infinity : Number(v);
}

/** A route the maze does not have: the visitor's input, shown, not a page error. */
function refuseRoute(route, e) {
  const msg = `cannot tour "${route}": ${e.message ?? e}`;
  showStatus(msg, true, true);
  Object.assign($('tour-hint'), { hidden: false, textContent: msg });
}

async function playTour({ route, seed, planner, lowLevel }) {
  // Checked before the training, which takes seconds with the simulated E-puck.
  try {
    app.nav.check_route(route);
  } catch (e) {
    refuseRoute(route, e);
    return;
  }
  await ensureTourTraining(seed, lowLevel);
  try {
    beginTour(route, planner);
  } catch (e) {
    refuseRoute(route, e);
    return;
  }
  if (app.maze.goals.length > 1) $('tour-hint').hidden = true;
  showStatus(`touring ${route.replaceAll(',', ' → ')} (${$('tour-speed').selectedOptions[0].textContent}); ` +
    (app.blocked.length ? `${blockedWords(app.blocked)} for the robot to find; ` : '') +
    'click a white corridor cell to block it');
}

// ---------------------------------------------------------------------------------------
// Drawing

function currentPose() {
  const T = app.tour;
  if (T?.seg) return poseAt(T.seg, T.seg.t);
  if (T && T.legs.length) {
    for (let k = T.legs.length - 1; k >= 0; k--) {
      const p = T.legs[k].points;
      if (p.length >= 2 && !Number.isNaN(p[p.length - 2])) return [p[p.length - 2], p[p.length - 1], T.heading ?? 0];
    }
  }
  const s = app.maze?.starts?.[0];
  if (s) {
    const { cell_size: cs, rows } = app.maze;
    const th = { E: 0, N: Math.PI / 2, W: Math.PI, S: -Math.PI / 2 }[s.heading];
    return [(s.cell[0] + 0.5) * cs, (rows - s.cell[1] - 0.5) * cs, th];
  }
  return null;
}

// The world canvas is drawn in layers so that a playing tour repaints only a small
// rectangle per frame (a full repaint of a high-DPI canvas costs the compositor a whole
// frame's upload on a software-rendered page):
// * `app.base`, an offscreen canvas: the static maze (walls, labels, goals, blocks) plus
//   every trail piece drawn so far. Rebuilt only when the maze, the blocks, the edit
//   draft, the canvas size, the tour or the greedy trails change (`app.staticDirty`, or a
//   change of identity of `app.tour` / `app.greedyTrails`).
// * the visible canvas: the base, with the robot (body, heading, IR rays) on top. Each
//   frame copies back from the base only the rectangle the robot covered last frame and
//   the new trail pieces, then draws the robot; nothing at all when nothing moved.

/** The pixel rectangle `[x0, y0, x1, y1]` covering both (either may be null). */
function union(a, b) {
  if (!a) return b;
  if (!b) return a;
  return [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[2], b[2]), Math.max(a[3], b[3])];
}

/** Copies rectangle `box` from the base layer onto the visible canvas. */
function restore(ctx, box) {
  const W = canvas.width;
  const H = canvas.height;
  const x0 = Math.max(0, Math.floor(box[0]));
  const y0 = Math.max(0, Math.floor(box[1]));
  const x1 = Math.min(W, Math.ceil(box[2]));
  const y1 = Math.min(H, Math.ceil(box[3]));
  if (x1 > x0 && y1 > y0) ctx.drawImage(app.base, x0, y0, x1 - x0, y1 - y0, x0, y0, x1 - x0, y1 - y0);
}

/**
 * Draws onto the base the tour's trail pieces added since the last call (`app.pen`
 * remembers where: leg, number of trail points drawn, last pen position); returns the
 * pixel box they cover, or null. The trail of leg `i` is its finished points followed,
 * for the current leg, by the points of the decision under way up to its time, so a
 * point's index never changes and each is drawn once.
 */
function drawNewTrail(bctx, v, T) {
  let box = null;
  const lw = 2.5 * v.dpr;
  bctx.lineWidth = lw;
  bctx.lineJoin = 'round';
  bctx.lineCap = 'round';
  const pen = app.pen;
  const seg = (i) => (i === T.leg ? T.seg : null);
  const to = (x, y) => {
    const px = v.x(x);
    const py = v.y(y);
    if (pen.at) {
      bctx.beginPath();
      bctx.moveTo(pen.at[0], pen.at[1]);
      bctx.lineTo(px, py);
      bctx.stroke();
      box = union(box, [Math.min(pen.at[0], px) - lw, Math.min(pen.at[1], py) - lw, Math.max(pen.at[0], px) + lw, Math.max(pen.at[1], py) + lw]);
    }
    pen.at = [px, py];
  };
  for (let i = pen.leg; i < T.legs.length; i++) {
    if (i !== pen.leg) {
      pen.leg = i;
      pen.k = 0;
      pen.at = null;
    }
    const leg = T.legs[i];
    bctx.strokeStyle = leg.colour;
    const done = leg.points.length / 2;
    const s = seg(i);
    let total = done;
    if (s) while (total - done < s.pts.length && s.pts[total - done][2] <= s.t) total++;
    for (; pen.k < total; pen.k++) {
      const [x, y] = pen.k < done ? [leg.points[2 * pen.k], leg.points[2 * pen.k + 1]] : s.pts[pen.k - done];
      if (Number.isNaN(x)) pen.at = null; else to(x, y);
    }
    if (s) {
      const p = poseAt(s, s.t);
      if (p && pen.at) to(p[0], p[1]);
    }
  }
  return box;
}

/** The pixel box the robot at `pose` covers, its IR rays (≤ 30 cm) included. */
function robotBox(v, pose) {
  const r = Math.max(0.3, app.radius) * v.scale + 5 * v.dpr;
  const x = v.x(pose[0]);
  const y = v.y(pose[1]);
  return [x - r, y - r, x + r, y + r];
}

function rebuildBase(v, T) {
  const layer = app.base;
  const bctx = layer.getContext('2d');
  drawMaze(bctx, v, app.maze, {
    grid: app.draft ? app.draft.rows : null,
    blocked: app.blocked,
    highlight: app.draftError?.cell ?? null,
    selected: app.selected?.cell ?? null,
  });
  if (!T && app.greedyTrails && !app.draft) drawTrails(bctx, v, app.greedyTrails);
  app.pen = { leg: 0, k: 0, at: null };
  if (T && !app.draft) drawNewTrail(bctx, v, T);
  app.baseFor = { tour: T, greedy: app.greedyTrails };
  app.staticDirty = false;
}

function draw() {
  const maze = app.maze;
  if (!maze) return;
  if (app.staticDirty || !app.view) {
    fitCanvas(canvas);
    app.view = makeView(canvas, maze);
    if (app.base.width !== canvas.width || app.base.height !== canvas.height) {
      app.base.width = canvas.width;
      app.base.height = canvas.height;
    }
    app.staticDirty = true;
  }
  const v = app.view;
  const T = app.tour;
  const ctx = canvas.getContext('2d');
  const pose = app.draft ? null : currentPose();
  const rebuild = app.staticDirty || app.baseFor?.tour !== T || app.baseFor?.greedy !== app.greedyTrails;
  const moved = rebuild || !samePose(pose, app.robot?.pose);
  if (rebuild) {
    rebuildBase(v, T);
    ctx.drawImage(app.base, 0, 0);
    app.robotBox = null;
  } else if (T && moved) {
    const box = union(drawNewTrail(app.base.getContext('2d'), v, T), app.robotBox);
    if (box) restore(ctx, box);
  } else if (moved && app.robotBox) {
    restore(ctx, app.robotBox);
  }
  if (moved) {
    let sense = [];
    if (pose) {
      sense = Array.from(app.nav.sense_at(pose[0], pose[1], pose[2]));
      drawRobot(ctx, v, pose, app.radius, app.angles, sense);
      app.robotBox = robotBox(v, pose);
    } else {
      app.robotBox = null;
    }
    app.robot = pose ? { pose, sense } : null;
  }
  drawReadout(T);
}

function samePose(a, b) {
  if (!a || !b) return !a && !b;
  return a[0] === b[0] && a[1] === b[1] && a[2] === b[2];
}

function drawReadout(T) {
  const now = performance.now();
  // Text changes cost a style and layout pass (kept inside the readout's box by CSS
  // containment): at most five a second.
  if (now - (app.readoutAt ?? 0) < 200) return;
  app.readoutAt = now;
  const pose = app.robot?.pose;
  const sense = app.robot?.sense ?? [];
  const cm = (m) => (m * 100).toFixed(1);
  const lines = [];
  if (pose) {
    lines.push(`pose x ${cm(pose[0])} cm  y ${cm(pose[1])} cm  θ ${(pose[2] * 180 / Math.PI).toFixed(0)}°` +
      (sense.length ? `   IR levels ${sense.slice(6).join(' ')} (front, front-left, left, back, right, front-right)` : ''));
  }
  if (T) {
    const r = T.seg?.r;
    lines.push(`tour ${T.route.replaceAll(',', ' → ')}  ·  ${T.finished ? 'finished' : T.paused ? 'paused' : 'playing'}  ·  ` +
      (T.finished ? '' : `high-level state ${r ? r.from : '-'}  ·  skill ${skillOf(r)}  ·  `) +
      `${T.simTime.toFixed(1)} s simulated, ${T.decisions} decisions`);
  }
  if (T && !T.finished) lines.push(`${app.fps.toFixed(0)} frames/s, ${app.frameMs.toFixed(1)} ms of work per frame`);
  const text = lines.join('\n');
  // Pause toggles: while a tour is paused it reads Resume.
  // and with no tour under way there is nothing to pause.
  const pause = T && T.paused && !T.finished ? 'Resume' : 'Pause';
  const btn = $('tour-pause');
  if (btn.textContent !== pause) btn.textContent = pause;
  const idle = !T || T.finished;
  if (btn.disabled !== idle) btn.disabled = idle;
  const el = $('readout');
  if (el.textContent !== text) el.textContent = text;
}

function skillOf(r) {
  if (!r) return '-';
  if (r.action === 'invert') return 'invert direction (Eq. 4.4)';
  if (r.action === 'left' || r.action === 'right') return `${r.action} table at the door, then forward`;
  return r.action ? 'forward table (corners switch automatically)' : 'supervisor reset';
}

let lastFrame = null;
function frame(now) {
  const dt = lastFrame === null ? 0 : Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  app.frameTimes.push(now);
  while (app.frameTimes.length > 61) app.frameTimes.shift();
  if (app.frameTimes.length > 1) app.fps = 1000 * (app.frameTimes.length - 1) / (now - app.frameTimes[0]);
  app.frames++;
  try {
    const t0 = performance.now();
    const sp = tourSpeed();
    advanceTour(sp === Infinity ? Infinity : dt * sp);
    draw();
    // Work per frame (ms), smoothed: what the 60 frames/s budget (16.7 ms) is spent on.
    app.frameMs = 0.9 * app.frameMs + 0.1 * (performance.now() - t0);
  } catch (e) {
    app.tour = null;
    showStatus(`tour stopped: ${e.message ?? e}`, true);
  }
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------------------------------
// Canvas interaction: blocks and edits

function mode() {
  return document.querySelector('input[name=mode]:checked').value;
}

function cellOf(ev) {
  if (!app.view) return null;
  const rect = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  return app.view.cellAt((ev.clientX - rect.left) * dpr, (ev.clientY - rect.top) * dpr);
}

function currentDoc() {
  return app.draft ?? app.doc;
}

/** Hands a draft to the validator: valid → it becomes the maze; invalid → shown, kept aside. */
async function tryDoc(doc) {
  const text = JSON.stringify(doc, null, 2);
  const res = JSON.parse(app.pkg.check_maze(app.source || 'edited maze', text));
  if (res.ok) {
    const retrain = app.trained;
    const before = app.blocked;
    setMaze(res.maze, app.source, ed.normalise(doc), true);
    const dropped = keepBlocks(before);
    const lost = dropped.length ? `; ${blockedWords(dropped)} no longer on a straight corridor, unblocked` : '';
    if (lost) showStatus(`edited maze accepted${lost}`);
    if (retrain && !app.busy) {
      try {
        const r = await runTraining(retrain);
        if (!retrain.multi) showTrainReport(r);
        showStatus(`edited maze accepted and retrained (${r.episodes ?? retrain.episodes} episodes)${lost}`);
      } catch (e) {
        showFailure('edited maze accepted, retraining', e);
      }
    }
  } else {
    app.draft = doc;
    app.draftError = res;
    app.staticDirty = true;
    showEditError(res);
  }
  return res;
}

/** Blocks again, on the maze just edited, the cells blocked before the edit that wasm still
 *  accepts (a straight corridor cell each); returns the ones it refused. */
function keepBlocks(cells) {
  const kept = [];
  const dropped = [];
  for (const c of cells) {
    try {
      app.nav.set_blocked(Int32Array.from([...kept, c].flat()));
      kept.push(c);
    } catch {
      dropped.push(c);
    }
  }
  app.nav.set_blocked(Int32Array.from(kept.flat()));
  app.blocked = kept;
  app.staticDirty = true;
  return dropped;
}

function toggleBlock(cell) {
  const i = app.blocked.findIndex((b) => b[0] === cell[0] && b[1] === cell[1]);
  const next = app.blocked.map((b) => [b[0], b[1]]);
  if (i >= 0) next.splice(i, 1); else next.push(cell);
  try {
    app.nav.set_blocked(Int32Array.from(next.flat()));
    app.blocked = next;
    app.staticDirty = true;
    const T = app.tour;
    // The decision under way was taken (and driven, in wasm) before this click: a block on
    // its remaining stretch shows from the next decision on.
    const ahead = i < 0 && T?.seg && T.seg.pts.some(([x, y, t]) => t > T.seg.t && !Number.isNaN(x) &&
      Math.floor(x / app.maze.cell_size) === cell[0] && app.maze.rows - 1 - Math.floor(y / app.maze.cell_size) === cell[1]);
    const touring = T && !T.finished;
    showStatus(`${i >= 0 ? 'unblocked' : 'blocked'} (col ${cell[0]}, row ${cell[1]})` +
      (ahead ? ' — the robot is already driving this stretch; the block counts from its next decision'
        : touring ? ' — the robot finds out when it gets there'
          : ` — ${next.length === 0 ? 'no blocked cell now'
            : `${next.length === 1 ? 'the next Train drives around it; a tour finds it'
              : `${next.length} blocked cells now: the next Train drives around them; a tour finds them`} as the robot drives`}`));
  } catch (e) {
    showStatus(`cannot block there: only a straight corridor cell can be blocked.\n${e.message ?? e}`, true, true);
  }
}

function uniqueGoalName(doc, base) {
  let name = base.replace(/[^A-Za-z0-9_-]/g, '').slice(0, 32) || 'goal';
  if (!(name in doc.goals)) return name;
  for (let i = 2; ; i++) if (!(`${name}${i}` in doc.goals)) return `${name}${i}`;
}

let stroke = null;
canvas.addEventListener('pointerdown', (ev) => {
  const cell = cellOf(ev);
  if (!cell || !app.maze) return;
  if (app.busy) {
    showStatus(`the page is ${app.busy}: click the maze again when it has finished`, true, true);
    return;
  }
  const m = mode();
  if (m === 'block') return toggleBlock(cell);
  const doc = currentDoc();
  if (m === 'walls') {
    app.history.push(doc);
    const open = !ed.isOpen(doc, cell);
    stroke = { open, last: cell.join(',') };
    canvas.setPointerCapture(ev.pointerId);
    tryDoc(ed.setOpen(doc, cell, open));
  } else if (m === 'goals') {
    const at = ed.goalAt(doc, cell);
    if (at !== null) {
      app.selected = { kind: 'goal', name: at, cell };
      $('goal-name').value = at;
    } else {
      app.history.push(doc);
      const name = uniqueGoalName(doc, $('goal-name').value);
      app.selected = { kind: 'goal', name, cell };
      tryDoc(ed.placeGoal(doc, cell, name));
    }
  } else if (m === 'starts') {
    if (ed.startAt(doc, cell) >= 0) {
      app.selected = { kind: 'start', cell };
    } else {
      app.history.push(doc);
      app.selected = { kind: 'start', cell };
      tryDoc(ed.placeStart(doc, cell, $('start-heading').value));
    }
  }
  $('selected').textContent = app.selected ? (app.selected.kind === 'goal' ? `goal ${app.selected.name}` :
    `start at (col ${cell[0]}, row ${cell[1]})`) : 'none';
  app.staticDirty = true;
});
canvas.addEventListener('pointermove', (ev) => {
  if (!stroke) return;
  const cell = cellOf(ev);
  if (!cell || cell.join(',') === stroke.last) return;
  stroke.last = cell.join(',');
  const doc = currentDoc();
  if (ed.isOpen(doc, cell) !== stroke.open) tryDoc(ed.setOpen(doc, cell, stroke.open));
});
const endStroke = () => { stroke = null; };
canvas.addEventListener('pointerup', endStroke);
canvas.addEventListener('pointercancel', endStroke);

// ---------------------------------------------------------------------------------------
// Controls

/** The value of number field `id` if it is a whole number in [min, max]; otherwise shows
 *  why it is refused (naming the field) and returns null. */
function wholeNumber(id, name, min, max) {
  const text = $(id).value.trim();
  const v = Number(text);
  if (text !== '' && Number.isInteger(v) && v >= min && v <= max) return v;
  showStatus(`${name} must be a whole number from ${min} to ${max}, not "${text}"`, true, true);
  return null;
}

function seedValue() {
  return wholeNumber('train-seed', 'Seed', 0, Number.MAX_SAFE_INTEGER);
}

function wireControls() {
  $('maze-select').addEventListener('change', async (ev) => {
    const [kind, name] = ev.target.value.split(/:(.*)/s);
    try {
      const text = kind === 'saved' ? savedMazes()[name] : await fetchText(`mazes/${name}.json`);
      const res = loadMazeText(kind === 'saved' ? `saved:${name}` : `mazes/${name}.json`, text);
      if (!res.ok) showStatus(res.error, true);
    } catch (e) {
      showStatus(String(e.message ?? e), true);
    }
  });
  $('maze-import').addEventListener('click', () => $('maze-file').click());
  $('maze-file').addEventListener('change', async (ev) => {
    const f = ev.target.files?.[0];
    if (!f) return;
    const res = loadMazeText(f.name, await f.text());
    if (!res.ok) showStatus(`${res.error}\n(the current maze stays)`, true, true);
    ev.target.value = '';
  });
  $('maze-export').addEventListener('click', () => {
    const blob = new Blob([app.maze.file], { type: 'application/json' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `${app.maze.name}.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
  $('maze-save').addEventListener('click', () => {
    const all = savedMazes();
    all[app.maze.name] = app.maze.file;
    localStorage.setItem(SAVED_KEY, JSON.stringify(all));
    fillMazePicker(`saved:${app.maze.name}`);
    showStatus(`saved "${app.maze.name}" in this browser`);
  });

  document.querySelectorAll('input[name=mode]').forEach((r) => r.addEventListener('change', () => {
    if (mode() !== 'block') $('edit-panel').open = true;
  }));
  $('edit-undo').addEventListener('click', () => {
    const prev = app.history.pop();
    if (prev) tryDoc(prev);
  });
  $('edit-delete').addEventListener('click', () => {
    const s = app.selected;
    if (!s) return;
    const doc = currentDoc();
    app.history.push(doc);
    app.selected = null;
    $('selected').textContent = 'none';
    tryDoc(s.kind === 'goal' ? ed.deleteGoal(doc, s.name) : ed.deleteStart(doc, s.cell));
  });
  $('edit-rename').addEventListener('click', () => {
    const s = app.selected;
    if (!s || s.kind !== 'goal') return;
    const doc = currentDoc();
    app.history.push(doc);
    const to = $('goal-name').value.trim();
    app.selected = { ...s, name: to };
    $('selected').textContent = `goal ${to}`;
    tryDoc(ed.renameGoal(doc, s.name, to));
  });

  $('train-run').addEventListener('click', async () => {
    const episodes = wholeNumber('train-episodes', 'Episodes', 1, 100000);
    const seed = episodes === null ? null : seedValue();
    if (seed === null) return;
    try {
      const r = await runTraining({ goal: $('train-goal').value, episodes, seed, lowLevel: $('low-level').value });
      showTrainReport(r);
      const blocked = app.trained?.blocked ?? [];
      showStatus(`trained${blocked.length ? ` with ${blockedWords(blocked)} as walls` : ''}: ` +
        `${r.greedy.filter((g) => g.reached).length} of ${r.greedy.length} starts reach ${r.goal}`);
    } catch (e) {
      showFailure('training', e);
    }
  });
  $('tour-play').addEventListener('click', async () => {
    if (app.tour && app.tour.paused && !app.tour.finished) {
      app.tour.paused = false;
      return;
    }
    const seed = seedValue();
    if (seed === null) return;
    try {
      await playTour({ route: $('tour-route').value, seed, planner: $('tour-planner').value, lowLevel: $('low-level').value });
    } catch (e) {
      showFailure('tour', e);
    }
  });
  $('tour-pause').addEventListener('click', () => {
    if (app.tour) app.tour.paused = !app.tour.paused;
  });
  $('tour-step').addEventListener('click', async () => {
    try {
      if (!app.tour || app.tour.finished) {
        const seed = seedValue();
        if (seed === null) return;
        await playTour({ route: $('tour-route').value, seed, planner: $('tour-planner').value, lowLevel: $('low-level').value });
        if (!app.tour) return;
        app.tour.paused = true;
      }
      stepTour();
    } catch (e) {
      showFailure('tour', e);
    }
  });
  $('memory-clear').addEventListener('click', () => {
    app.nav.set_memory('');
    saveMemory();
    showStatus(`blocked-door memory of ${app.maze.name} forgotten`);
  });
  window.addEventListener('resize', () => { app.staticDirty = true; drawCharts(); });
  // The canvas's CSS box can change without a window resize (the panel's content, a
  // scroll bar): refit then too.
  new ResizeObserver(() => { app.staticDirty = true; }).observe(canvas);
}

// ---------------------------------------------------------------------------------------
// Start

function mazeParam() {
  const name = new URLSearchParams(location.search).get('maze') ?? 'city';
  if (!/^[A-Za-z0-9_-]{1,64}$/.test(name)) throw new Error(`maze name "${name}" is not [A-Za-z0-9_-]`);
  return name;
}

function state() {
  const T = app.tour;
  return {
    maze: app.maze?.name ?? null,
    source: app.source,
    error: app.error,
    tables: { ok: app.tables.ok, error: app.tables.error },
    busy: app.busy,
    trained: app.trained ? {
      goal: app.trained.report.goal ?? null, episodes: app.trained.episodes, multi: app.trained.multi, wall_s: app.trained.wallS,
      greedy: app.trained.report.greedy.map((g) => ({ start: g.start, reached: g.reached, path: g.path })),
      blocked: app.trained.blocked,
    } : null,
    pose: app.robot?.pose ?? null,
    readings: app.robot?.sense?.slice(0, 6) ?? null,
    levels: app.robot?.sense?.slice(6) ?? null,
    hl_state: T?.seg?.r?.from ?? null,
    skill: skillOf(T?.seg?.r),
    blocked: app.blocked,
    blocked_memory: app.memory ?? [],
    draft_error: app.draftError ? { error: app.draftError.error, cell: app.draftError.cell } : null,
    tour: T ? { route: T.route, paused: T.paused, finished: T.finished, decisions: T.decisions, sim_time_s: T.simTime, legs: T.rows, report: T.report } : null,
    frames: app.frames,
    fps: app.fps,
    frame_ms: app.frameMs,
  };
}

async function main() {
  const name = mazeParam();
  const [{ pkg, memory }, text, tables] = await Promise.all([loadWasm(), fetchText(`mazes/${name}.json`), loadTables()]);
  app.pkg = pkg;
  app.memory = memory;
  const geo = pkg.robot_geometry();
  app.angles = Array.from(geo.slice(0, 6));
  app.radius = geo[6];
  app.tables = tables;
  showTables();
  fillMazePicker(SHIPPED.includes(name) ? `file:${name}` : undefined);
  const res = loadMazeText(`mazes/${name}.json`, text);
  if (!res.ok) throw new Error(`the maze was refused: ${res.error}`);
  wireControls();
  draw();
  requestAnimationFrame(frame);
  try {
    app.gw = setupGridWorld(pkg, memory);
  } catch (e) {
    $('gw-error').textContent = `GridWorld unavailable: ${e.message ?? e}`;
  }
  return state();
}

const ready = main().catch((e) => {
  showStatus(e.message ?? String(e), true);
  throw e;
});
ready.catch(() => {}); // the failure is shown in the page; awaiting `ready` still rejects

window.hrlnav = {
  ready,
  state,
  /** Validates and loads a maze (file text or object); rejects with the validator's error. */
  async loadMaze(json) {
    await ready;
    const text = typeof json === 'string' ? json : JSON.stringify(json);
    const res = loadMazeText('hrlnav.loadMaze', text);
    if (!res.ok) throw new Error(res.error);
    return res.maze;
  },
  /** `hrlnav train --json`'s object, trained in the page. */
  async train({ goal = '', episodes = 300, seed = 1, lowLevel = defaultLowLevel() } = {}) {
    await ready;
    const r = await runTraining({ goal, episodes, seed, lowLevel });
    showTrainReport(r);
    return r;
  },
  /** `hrlnav tour --json`'s object: trains like the CLI (Alg. 6), then drives the route at once. */
  async tour({ route = DEFAULT_ROUTE, seed = 1, episodes = 600, planner = 'memorised', lowLevel = defaultLowLevel() } = {}) {
    await ready;
    const r = Array.isArray(route) ? route.join(',') : route;
    if (!(app.trained?.multi && app.trained.seed === seed && app.trained.episodes === episodes && app.trained.lowLevel === lowLevel)) {
      await runTraining({ goal: '', episodes, seed, lowLevel, multi: true });
    }
    beginTour(r, planner);
    const T = app.tour;
    while (!T.finished) {
      advanceTour(Infinity);
      if (app.tour !== T) throw new Error('the tour was replaced before it finished');
      if (!T.finished) await yieldToBrowser();
    }
    return T.report;
  },
  /** Sets the dynamic obstacles, `[[col, row], …]`; rejects a cell that is not a straight corridor. */
  async block(cells) {
    await ready;
    app.nav.set_blocked(Int32Array.from(cells.flat()));
    app.blocked = cells.map((c) => [c[0], c[1]]);
    app.staticDirty = true;
  },
  gridworld: () => app.gw?.state() ?? null,
  /** The page (client) coordinates of the centre of maze cell (col, row), for scripted clicks. */
  cellClient(col, row) {
    const v = app.view;
    const rect = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    return { x: rect.left + (v.cx(col) + v.cs / 2) / dpr, y: rect.top + (v.cy(row) + v.cs / 2) / dpr };
  },
};
