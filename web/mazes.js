// mazes.js — the maze in use: loading a file (every text goes through the Rust validator
// first), making a valid one current (a new wasm `Nav`, the panels reset), edited drafts
// (valid → the maze, invalid → kept aside with its error), the blocks that survive an edit,
// and the blocked-door memory (§4.4) kept per maze in localStorage.

import * as ed from './editor.js';
import { app, DEFAULT_ROUTE, memoryKey } from './state.js';
import { checkMaze, navRead } from './wasm.js';
import {
  $, showStatus, showEditError, showTables, showGoalHints, showMemory, drawCharts, blockedWords,
  showTrainReport, showFailure, clearTourPanels, syncControls, updateSummary,
} from './panels.js';
import { runTraining } from './training.js';

/** The document the editor works on: the invalid draft if there is one, else the maze. */
export function currentDoc() {
  return app.draft ?? app.doc;
}

/** Validates `text` and, if valid, makes it the current maze. Returns the check result. */
export function loadMazeText(source, text, { keepHistory = false } = {}) {
  const res = checkMaze(app.pkg, source, text);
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

/** Shows what is selected in the editor (a goal or a start), or none. */
export function showSelected() {
  const s = app.selected;
  $('selected').textContent = s ? (s.kind === 'goal' ? `goal ${s.name}` : `start at (col ${s.cell[0]}, row ${s.cell[1]})`) : 'none';
  for (const id of ['edit-rename', 'edit-delete']) $(id).disabled = !s || (id === 'edit-rename' && s.kind !== 'goal');
}

function setMaze(summary, source, doc, keepHistory) {
  app.tour = null;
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
  app.maze = summary;
  loadMemory(summary.name);
  app.states = navRead.states(nav);
  app.source = source;
  app.doc = doc;
  app.draft = null;
  app.draftError = null;
  if (!keepHistory) app.history = new ed.History();
  app.blocked = summary.blocked.map((c) => [c[0], c[1]]);
  app.trained = null;
  app.greedyTrails = null;
  app.visits = [];
  app.q = new Float32Array(0);
  app.steps = [];
  app.rewards = [];
  app.robot = null;
  // A selection names a goal or start of the maze it was made in: an edit that keeps it
  // keeps it selected (so Rename and Delete act on it), anything else clears it.
  const s = app.selected;
  const still = s && (s.kind === 'goal' ? doc.goals[s.name] !== undefined : ed.startAt(doc, s.cell) >= 0);
  if (!keepHistory || !still) app.selected = null;
  showSelected();
  showEditError(null);
  $('maze-name').textContent = `${summary.name}: ${summary.cols}×${summary.rows} cells, ${summary.junctions.length} junctions, ` +
    `${summary.doors.length} doors, ${summary.goals.length} goals`;
  const goalSel = $('train-goal');
  goalSel.innerHTML = '';
  for (const g of summary.goals) goalSel.add(new Option(g.name, g.name));
  if (summary.goals.length === 0) goalSel.add(new Option('(no goal)', ''));
  const names = summary.goals.map((g) => g.name);
  $('tour-route').value = DEFAULT_ROUTE.split(',').every((n) => names.includes(n)) ? DEFAULT_ROUTE : names.join(',');
  clearTourPanels();
  showGoalHints(summary);
  // The thesis trains maze 1 (12 doors) for 300 episodes and maze 2 (33 doors) for 500.
  $('train-episodes').value = summary.doors.length > 12 ? 500 : 300;
  $('train-result').textContent = '';
  $('train-progress').value = 0;
  $('train-progress-text').textContent = '';
  const canvas = $('world');
  canvas.style.aspectRatio = `${summary.cols} / ${summary.rows}`;
  canvas.style.setProperty('--maze-aspect', String(summary.cols / summary.rows));
  app.staticDirty = true;
  drawCharts();
  app.cursor = null;
  syncControls();
  updateSummary();
  $('maze-description').textContent = `${source}: ${summary.description || summary.name}`;
  const n = summary.goals.length;
  showStatus(`${summary.name} loaded: ${n} goal${n === 1 ? '' : 's'}, ${summary.junctions.length} junctions. ` +
    (n > 1 ? 'Press Play tour to watch the robot learn and tour the goals.'
      : n === 1 ? 'Press Train to watch it learn the way to the goal (a tour needs a second goal).'
        : 'Place a goal to give the robot something to learn.'));
}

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
  app.blockedMemory = navRead.memory(app.nav);
  showMemory();
}

/** Writes wasm's memory to localStorage (an empty one removes the key) and shows it. */
export function saveMemory() {
  app.blockedMemory = navRead.memory(app.nav);
  showMemory();
  try {
    if (app.blockedMemory.length) localStorage.setItem(memoryKey(app.maze.name), navRead.memoryFile(app.nav));
    else localStorage.removeItem(memoryKey(app.maze.name));
  } catch (e) {
    showStatus(`could not keep the blocked-door memory in this browser: ${e.message ?? e}`, true, true);
  }
}

/** Hands a draft to the validator: valid → it becomes the maze (and what was trained is
 *  trained again on it); invalid → shown, kept aside. Returns the check result. */
export async function tryDoc(doc) {
  const text = JSON.stringify(doc, null, 2);
  const res = checkMaze(app.pkg, app.source || 'edited maze', text);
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
