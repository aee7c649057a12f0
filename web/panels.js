// panels.js — the page's text and charts around the maze: the status line, the edit error,
// the tables' state, the maze picker, the goal hints, the blocked-door memory, the training
// charts and report, the tour's leg table and decision log, and the readout under the maze.
// Each function writes what it is given (and `app`) into the DOM; none computes a result.

import { drawBars, drawCurve, LEG_COLOURS } from './draw.js';
import { app, SHIPPED, SAVED_KEY, LOW_LEVEL_NAMES } from './state.js';
import { skillOf } from './playback.js';

export const $ = (id) => document.getElementById(id);

/** Shows a message; an error is also logged and kept in `state().error`, unless it is a
 *  refused user input (`refused`: shown in red, nothing broke). */
export function showStatus(message, isError = false, refused = false) {
  const el = $('status');
  el.textContent = message;
  el.classList.toggle('error', isError);
  // The edit error shares the status line's slot; a newer message takes the slot.
  if (!$('edit-error').hidden && message) $('edit-error').hidden = true;
  if (isError && !refused) {
    app.error = message;
    console.error(`hrlnav: ${message}`);
  }
}

/** Shows the validator's refusal of an edited draft (`res`), or hides it (null). */
export function showEditError(res) {
  const el = $('edit-error');
  if (!res) {
    el.hidden = true;
    el.textContent = '';
    return;
  }
  el.hidden = false;
  el.textContent = `${res.error}\nThe last valid maze stays in use; fix the draft or undo.`;
}

/** Announces a result to screen readers (the live region speaks results only, never progress). */
export function announce(text) {
  $('announce').textContent = text;
}

/** The maze canvas's text alternative: the maze, the route, the decisions so far, the result. */
export function updateSummary() {
  const m = app.maze;
  if (!m) return;
  const T = app.tour;
  const parts = [`Maze ${m.name}, ${m.cols} by ${m.rows} cells, goals ${m.goals.map((g) => g.name).join(', ') || 'none'}.`];
  if (app.blocked.length) parts.push(`${blockedWords(app.blocked)}.`);
  if (app.trained && !T) {
    const g = app.trained.report.greedy;
    parts.push(`Learned ${app.trained.episodes} episodes; ${g.filter((x) => x.reached).length} of ${g.length} starts reach the goal.`);
  }
  if (T) {
    parts.push(`Tour ${T.route.replaceAll(',', ' to ')}: ${T.decisions} decisions, ${T.rows.length} legs done.`);
    for (const l of T.rows) parts.push(`Leg ${l.from} to ${l.to} ${l.reached ? 'reached' : 'not reached'} in ${l.time_s.toFixed(1)} s.`);
    if (T.report) parts.push(T.report.all_reached ? 'Every goal reached.' : 'Some legs failed.');
  }
  $('world-summary').textContent = parts.join(' ');
}

/** A run given up because the visitor started something else (another maze, Stop): said
 *  as such, not as a failure. */
export class Superseded extends Error {}

/** Shows why `what` (training, tour, …) did not finish: a plain note when it was superseded,
 *  an error otherwise. */
export function showFailure(what, e) {
  if (e instanceof Superseded) showStatus(`${what} stopped: ${e.message}`);
  else showStatus(`${what} failed: ${e.message ?? e}`, true);
}

/** `[[col, row], …]` as words: "1 blocked cell (col 1, row 5)", "2 blocked cells (…), (…)". */
export function blockedWords(cells) {
  const list = cells.map(([c, r]) => `(col ${c}, row ${r})`).join(', ');
  return `${cells.length} blocked cell${cells.length === 1 ? '' : 's'} ${list}`;
}

/** Says whether the low-level tables loaded; without them the simulated robot is off. */
export function showTables() {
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

/** The mazes saved in this browser, `{name: file text}`. */
export function savedMazes() {
  try {
    return JSON.parse(localStorage.getItem(SAVED_KEY) ?? '{}') ?? {};
  } catch {
    return {};
  }
}

/** Fills the maze picker with the shipped and the saved mazes; selects `selected`. */
export function fillMazePicker(selected) {
  const sel = $('maze-select');
  sel.innerHTML = '';
  for (const n of SHIPPED) sel.add(new Option(`${n}.json`, `file:${n}`));
  for (const n of Object.keys(savedMazes())) sel.add(new Option(`${n} (saved in browser)`, `saved:${n}`));
  if (selected) sel.value = selected;
}

/** Training needs a goal and a tour two: say so (and disable the buttons) instead of
 *  failing on a click. */
export function showGoalHints(summary) {
  const n = summary.goals.length;
  const how = 'add one with “Click on the maze to: goals” (on a straight corridor cell)';
  const train = $('train-hint');
  train.hidden = n > 0;
  train.textContent = n > 0 ? '' : `This maze has no goal to learn: ${how}, or pick city, maze1 or maze2.`;
  const tour = $('tour-hint');
  tour.hidden = n > 1;
  tour.textContent = n > 1 ? '' : `A tour needs at least two goals and this maze has ${n}: ${how}, or pick city, maze1-tour or maze2-tour (the thesis mazes with a goal at each start).`;
  syncControls();
}

/** Turns the controls on or off for what the page can do now: nothing before it is ready,
 *  no Train without a goal, no tour without two, no second run while one trains. */
export function syncControls() {
  const goals = app.maze?.goals.length ?? 0;
  const idle = app.ready && !app.busy;
  const set = (id, on) => { const el = $(id); if (el.disabled === on) el.disabled = !on; };
  set('train-run', idle && goals > 0);
  set('tour-play', app.ready && goals > 1 && (idle || Boolean(app.tour?.paused)));
  set('tour-step', idle && goals > 1);
  set('train-stop', app.busy === 'training');
  for (const id of ['maze-select', 'maze-import', 'maze-export', 'maze-save', 'low-level', 'preset']) set(id, app.ready);
}

/** Shows the blocked-door memory's entries (`app.blockedMemory`). */
export function showMemory() {
  const entries = app.blockedMemory;
  $('memory').textContent = entries.length
    ? entries.map((e) => `${e.state} → ${e.action}${e.open_seen ? ' (seen open again)' : ''}`).join(', ')
    : 'empty';
  $('memory-clear').disabled = entries.length === 0;
}

/** The bars' x ranges of the visits chart as last drawn (CSS pixels), for hover. */
let visitBars = [];

/** The door labels of the visits chart, in bar order. */
export function chartDoors() {
  return app.states.filter((s) => s.door).map((s) => s.label);
}

/** The visits bar under CSS x `x` (from the chart's left), as a door label, or null. */
export function doorAtChartX(x) {
  const i = visitBars.findIndex((b) => x >= b.x0 && x < b.x1);
  return i >= 0 ? chartDoors()[i] ?? null : null;
}

/** The training charts: visits per door (Fig. 4.3) grouped by junction, decisions and
 *  reward per episode (Fig. 4.4, 4.5). */
export function drawCharts() {
  const doors = [];
  const counts = [];
  app.states.forEach((s, i) => {
    if (s.door) {
      doors.push(s.label);
      counts.push(app.visits[i] ?? 0);
    }
  });
  const empty = 'filled while the high level learns (Play tour or Train)';
  visitBars = drawBars($('chart-visits'), doors, counts, 'visits per door', empty, {
    groupOf: (l) => l.replace(/^[a-z]+/, ''), xTitle: 'junction (its doors: fr, fl, lr)', yTitle: 'visits',
    hover: doors.indexOf(app.hoverDoor),
  });
  drawCurve($('chart-steps'), app.steps, 'decisions per episode', '#1f77b4', empty, { yTitle: 'decisions' });
  drawCurve($('chart-reward'), app.rewards, 'reward sum per episode', '#d62728', empty, { yTitle: 'reward' });
}

/** What is known of door `label`: its exits' Q values and its visits, in words. */
export function doorWords(label) {
  const i = app.states.findIndex((s) => s.label === label);
  if (i < 0) return '';
  const s = app.states[i];
  const q = app.q.length >= 2 * i + 2 ? [app.q[2 * i], app.q[2 * i + 1]] : null;
  const vals = q && (q[0] !== 0 || q[1] !== 0)
    ? s.actions.map((a, k) => `${a} ${q[k].toFixed(1)}`).join(', ') + ` — the robot takes ${s.actions[q[1] > q[0] ? 1 : 0]}`
    : 'not learned yet';
  return `door ${label} (arriving heading ${s.heading}): Q ${vals}; ${app.visits[i] ?? 0} visits`;
}

/** Points at door `label` (or none) on the map and in the visits chart, and says what is
 *  known of it. */
export function setHoverDoor(label) {
  if (app.hoverDoor === label) return;
  app.hoverDoor = label;
  app.staticDirty = true;
  drawCharts();
  $('door-info').textContent = label ? doorWords(label)
    : 'Point at a door on the map or a bar of the visits chart to see what was learned there.';
}

/** An oracle time with the spread of the drives it averaged (`oracle_sd_s`): `166.2 ± 4.1`
 *  (s), as `hrlnav` prints it; '-' when the oracle knows no route. */
export function oracleText(time, sd) {
  if (time == null) return '-';
  return sd == null ? time.toFixed(1) : `${time.toFixed(1)} ± ${sd.toFixed(1)}`;
}

/** A training report (`hrlnav train --json`'s object) under the Train button. */
export function showTrainReport(r) {
  const rows = r.greedy.map((g) => `${g.start}: ${g.reached ? 'reached' : `not reached (${g.failure})`} in ${g.time_s.toFixed(1)} s` +
    (g.oracle_time_s != null ? ` (oracle ${oracleText(g.oracle_time_s, g.oracle_sd_s)} s)` : '') + ` — ${g.path.join(' → ')}`);
  const blocked = app.trained?.blocked ?? [];
  $('train-result').textContent = `${r.maze} → ${r.goal}: ${r.episodes} episode${r.episodes === 1 ? '' : 's'} in ${(r.train_wall_s * 1000).toFixed(1)} ms ` +
    `(${LOW_LEVEL_NAMES[r.low_level] ?? r.low_level}${blocked.length ? `, ${blockedWords(blocked)} as walls` : ''}), ` +
    `${r.capped_episodes} capped. Greedy runs:\n${rows.join('\n')}`;
}

/** Empties the tour's leg table and decision log. */
export function clearTourPanels() {
  $('tour-table').tBodies[0].innerHTML = '';
  $('decision-log').innerHTML = '';
}

/** Appends leg `l` (a tour report's leg) as row `index` of the leg table, with `extra`
 *  added to its note. */
export function addLegRow(l, index, extra = '') {
  const tr = document.createElement('tr');
  const note = [l.plan, l.blocked_detections ? `${l.blocked_detections} block(s) detected` : '', l.note, extra].filter(Boolean).join('; ');
  const cells = [`${l.from} → ${l.to}`, l.reached ? 'yes' : 'no', l.time_s.toFixed(1), oracleText(l.oracle_time_s, l.oracle_sd_s), note];
  cells.forEach((c, i) => {
    const td = document.createElement('td');
    if (i === 0) {
      // The leg's trail colour as a swatch beside the text (the text stays dark: readable).
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = LEG_COLOURS[index % LEG_COLOURS.length];
      td.append(sw, c);
    } else td.textContent = c;
    tr.append(td);
  });
  $('tour-table').tBodies[0].append(tr);
}

/** Appends a line to the tour's decision log (the newest shown; the list keeps 200). */
export function logDecision(text, cls = '') {
  const ol = $('decision-log');
  const li = document.createElement('li');
  li.textContent = text;
  if (cls) li.className = cls;
  ol.append(li);
  while (ol.children.length > 200) ol.firstElementChild.remove();
  ol.scrollTop = ol.scrollHeight;
}

/** The readout under the maze: pose, IR levels, tour state, frame rate; rewritten at most
 *  five times a second (each rewrite costs a style and layout pass, kept inside the
 *  readout's box by CSS containment). */
export function drawReadout(T, lowLevel) {
  const now = performance.now();
  if (now - app.readoutAt < 200) return;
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
      (T.finished ? '' : `high-level state ${r ? r.from : '-'}  ·  ${skillOf(r, lowLevel)}  ·  `) +
      `${T.simTime.toFixed(1)} s simulated, ${T.decisions} decisions`);
  }
  if (T && !T.finished) lines.push(`${app.fps.toFixed(0)} frames/s, ${app.frameMs.toFixed(1)} ms of work per frame`);
  const text = lines.join('\n');
  // Pause reads Resume while a tour is paused, and is off while no tour is under way.
  const pause = T && T.paused && !T.finished ? 'Resume' : 'Pause';
  const btn = $('tour-pause');
  if (btn.textContent !== pause) btn.textContent = pause;
  const idle = !T || T.finished;
  if (btn.disabled !== idle) btn.disabled = idle;
  const el = $('readout');
  if (el.textContent !== text) el.textContent = text;
}
