// controls.js — wires the page's inputs to the other modules: the maze picker, import,
// export and save; the click modes on the maze (block, walls, goals, starts) with pointer
// and keyboard; the editor's buttons; Train, Stop, Play tour, Pause, Step; the memory's
// Forget. A value typed by the visitor is checked here and refused with the field's name.

import * as ed from './editor.js';
import { app, SAVED_KEY, MAX_EPISODES } from './state.js';
import { fetchText } from './wasm.js';
import { aheadOnSegment } from './playback.js';
import {
  $, showStatus, showFailure, showTrainReport, blockedWords, savedMazes, fillMazePicker, drawCharts, syncControls,
  setHoverDoor, doorAtChartX, updateSummary, announce,
} from './panels.js';
import { loadMazeText, currentDoc, tryDoc, saveMemory, showSelected } from './mazes.js';
import { runTraining } from './training.js';
import { playTour, stepTour, redriveTour } from './tour.js';
import { cellOf } from './render.js';

/** The door whose label sits in `cell` (its approach cell), or null. */
function doorIn(cell) {
  const d = cell && app.maze?.doors.find((x) => x.approach[0] === cell[0] && x.approach[1] === cell[1]);
  return d ? d.label : null;
}

/** The click mode chosen: `block`, `walls`, `goals` or `starts`. */
function mode() {
  return document.querySelector('input[name=mode]:checked').value;
}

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

/** Refuses an action that would act on the last valid maze while an invalid draft shows. */
function refuseDuringDraft(what) {
  if (!app.draft) return false;
  showStatus(`cannot ${what} while the edited maze is invalid (the last valid maze would be ${what === 'export' ? 'exported' : 'saved'} ` +
    `instead): ${app.draftError?.error ?? 'fix the draft or undo'}`, true, true);
  return true;
}

/** Blocks or unblocks `cell` (a straight corridor cell), or says why not. */
export function toggleBlock(cell) {
  const i = app.blocked.findIndex((b) => b[0] === cell[0] && b[1] === cell[1]);
  const next = app.blocked.map((b) => [b[0], b[1]]);
  if (i >= 0) next.splice(i, 1); else next.push(cell);
  try {
    app.nav.set_blocked(Int32Array.from(next.flat()));
    app.blocked = next;
    app.staticDirty = true;
    const T = app.tour;
    // On the stretch the robot is driving: the decision under way is driven again (in wasm)
    // with the change from the moment shown on.
    const ahead = T && aheadOnSegment(app.maze, T.seg, cell);
    const redriven = redriveTour();
    const touring = T && !T.finished;
    showStatus(`${i >= 0 ? 'unblocked' : 'blocked'} (col ${cell[0]}, row ${cell[1]})` +
      (ahead && redriven ? ` — on the stretch the robot is driving: it ${i >= 0 ? 'drives on through' : 'meets it'} from where it is now`
        : touring ? ' — the robot finds out when it gets there'
          : ` — ${next.length === 0 ? 'no blocked cell now'
            : `${next.length === 1 ? 'the next Train drives around it; a tour finds it'
              : `${next.length} blocked cells now: the next Train drives around them; a tour finds them`} as the robot drives`}`));
  } catch (e) {
    showStatus(`cannot block there: only a straight corridor cell can be blocked.\n${e.message ?? e}`, true, true);
  }
  updateSummary();
}

function uniqueGoalName(doc, base) {
  let name = base.replace(/[^A-Za-z0-9_-]/g, '').slice(0, 32) || 'goal';
  if (!(name in doc.goals)) return name;
  for (let i = 2; ; i++) if (!(`${name}${i}` in doc.goals)) return `${name}${i}`;
}

/** What a click (or Enter on the keyboard cursor) on `cell` does in the current mode;
 *  returns the stroke a wall drag continues, or null. */
function actOnCell(cell) {
  if (app.busy) {
    showStatus(`the page is ${app.busy}: click the maze again when it has finished`, true, true);
    return null;
  }
  const m = mode();
  if (m === 'block') {
    toggleBlock(cell);
    return null;
  }
  const doc = currentDoc();
  let stroke = null;
  if (m === 'walls') {
    app.history.push(doc);
    const open = !ed.isOpen(doc, cell);
    stroke = { open, last: cell.join(',') };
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
    if (ed.startAt(doc, cell) < 0) {
      app.history.push(doc);
      tryDoc(ed.placeStart(doc, cell, $('start-heading').value));
    }
    app.selected = { kind: 'start', cell };
  }
  showSelected();
  app.staticDirty = true;
  return stroke;
}

function wireCanvas() {
  const canvas = $('world');
  let stroke = null;
  canvas.addEventListener('pointerdown', (ev) => {
    const cell = cellOf(ev);
    if (!cell || !app.maze) return;
    stroke = actOnCell(cell);
    if (stroke) canvas.setPointerCapture(ev.pointerId);
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (!stroke) {
      setHoverDoor(doorIn(cellOf(ev)));
      return;
    }
    const cell = cellOf(ev);
    if (!cell || cell.join(',') === stroke.last) return;
    stroke.last = cell.join(',');
    const doc = currentDoc();
    if (ed.isOpen(doc, cell) !== stroke.open) tryDoc(ed.setOpen(doc, cell, stroke.open));
  });
  const endStroke = () => { stroke = null; };
  canvas.addEventListener('pointerup', endStroke);
  canvas.addEventListener('pointercancel', endStroke);
  canvas.addEventListener('pointerleave', () => setHoverDoor(null));
  // The keyboard cell cursor: arrows move it, Enter or Space clicks its cell.
  const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
  canvas.addEventListener('keydown', (ev) => {
    if (!app.maze) return;
    const m = app.maze;
    if (!app.cursor) app.cursor = m.starts[0]?.cell.slice() ?? [0, 0];
    if (moves[ev.key]) {
      const [dc, dr] = moves[ev.key];
      app.cursor = [Math.max(0, Math.min(m.cols - 1, app.cursor[0] + dc)), Math.max(0, Math.min(m.rows - 1, app.cursor[1] + dr))];
      setHoverDoor(doorIn(app.cursor));
      app.staticDirty = true;
      const open = m.grid[app.cursor[1]]?.[app.cursor[0]] !== '#';
      $('door-info').textContent = `cursor at (col ${app.cursor[0]}, row ${app.cursor[1]}), ${open ? 'open' : 'wall'}` +
        (app.hoverDoor ? ` — ${$('door-info').textContent}` : '');
      ev.preventDefault();
    } else if (ev.key === 'Enter' || ev.key === ' ') {
      actOnCell(app.cursor);
      ev.preventDefault();
    }
  });
  canvas.addEventListener('focus', () => {
    if (!app.cursor && app.maze) app.cursor = app.maze.starts[0]?.cell.slice() ?? [0, 0];
    app.staticDirty = true;
  });
  const chart = $('chart-visits');
  chart.addEventListener('pointermove', (ev) => setHoverDoor(doorAtChartX(ev.clientX - chart.getBoundingClientRect().left)));
  chart.addEventListener('pointerleave', () => setHoverDoor(null));
}

/** The tour's arguments from the controls, or null when the seed is refused. */
function tourArgs() {
  const seed = seedValue();
  if (seed === null) return null;
  return { route: $('tour-route').value, seed, planner: $('tour-planner').value, lowLevel: $('low-level').value, preset: $('preset').value };
}

/** Wires every control; called once the page is ready. */
export function wireControls() {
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
    if (refuseDuringDraft('export')) return;
    const blob = new Blob([app.maze.file], { type: 'application/json' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `${app.maze.name}.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
  $('maze-save').addEventListener('click', () => {
    if (refuseDuringDraft('save')) return;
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
    showSelected();
    tryDoc(s.kind === 'goal' ? ed.deleteGoal(doc, s.name) : ed.deleteStart(doc, s.cell));
  });
  $('edit-rename').addEventListener('click', () => {
    const s = app.selected;
    if (!s || s.kind !== 'goal') return;
    const doc = currentDoc();
    app.history.push(doc);
    const to = $('goal-name').value.trim();
    app.selected = { ...s, name: to };
    showSelected();
    tryDoc(ed.renameGoal(doc, s.name, to));
  });

  $('train-run').addEventListener('click', async () => {
    const episodes = wholeNumber('train-episodes', 'Episodes', 1, MAX_EPISODES);
    const seed = episodes === null ? null : seedValue();
    if (seed === null) return;
    try {
      const r = await runTraining({ goal: $('train-goal').value, episodes, seed, lowLevel: $('low-level').value, preset: $('preset').value });
      showTrainReport(r);
      const blocked = app.trained?.blocked ?? [];
      const done = `trained${blocked.length ? ` with ${blockedWords(blocked)} as walls` : ''}: ` +
        `${r.greedy.filter((g) => g.reached).length} of ${r.greedy.length} starts reach ${r.goal}`;
      showStatus(done);
      announce(done);
      updateSummary();
    } catch (e) {
      showFailure('training', e);
    }
  });
  $('train-stop').addEventListener('click', () => {
    if (app.busy === 'training') app.cancelTraining = true;
  });
  $('tour-play').addEventListener('click', async () => {
    if (app.tour && app.tour.paused && !app.tour.finished) {
      app.tour.paused = false;
      syncControls();
      return;
    }
    const args = tourArgs();
    if (!args) return;
    try {
      await playTour(args);
    } catch (e) {
      showFailure('tour', e);
    }
  });
  $('tour-pause').addEventListener('click', () => {
    if (app.tour) app.tour.paused = !app.tour.paused;
    syncControls();
  });
  $('tour-step').addEventListener('click', async () => {
    try {
      if (!app.tour || app.tour.finished) {
        const args = tourArgs();
        if (!args) return;
        if (!(await playTour(args)) || !app.tour) return;
        app.tour.paused = true;
      }
      stepTour();
      syncControls();
    } catch (e) {
      showFailure('tour', e);
    }
  });
  $('memory-clear').addEventListener('click', () => {
    app.nav.set_memory('');
    saveMemory();
    showStatus(`blocked-door memory of ${app.maze.name} forgotten`);
  });
  wireCanvas();
  window.addEventListener('resize', () => { app.staticDirty = true; drawCharts(); });
  // The canvas's CSS box can change without a window resize (the panel's content, a
  // scroll bar): refit then too.
  new ResizeObserver(() => { app.staticDirty = true; }).observe($('world'));
}
