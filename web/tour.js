// tour.js — plays a tour: trains for it when needed (as `hrlnav tour` does), starts it in
// wasm, feeds playback.js the decisions as its clock reaches them, and shows what playback
// reveals when it reveals it: each decision in the log, a block found when the robot turns
// back, a leg's row when the leg ends, the result when the tour ends.

import { app, TOUR_EPISODES } from './state.js';
import { navRead } from './wasm.js';
import { LEG_COLOURS } from './draw.js';
import { newTour, advance, step, skillOf, redrive } from './playback.js';
import {
  $, showStatus, blockedWords, addLegRow, logDecision, clearTourPanels, syncControls, updateSummary, announce, oracleText,
} from './panels.js';
import { runTraining } from './training.js';
import { saveMemory } from './mazes.js';

/** The playback speed chosen (simulated seconds per second; Infinity: instant). */
export function tourSpeed() {
  const v = $('tour-speed').value;
  return v === 'instant' ? Infinity : Number(v);
}

/** Trains for a tour unless the last training was one with this seed, low level and preset. */
async function ensureTourTraining(seed, lowLevel, preset, episodes = TOUR_EPISODES) {
  const t = app.trained;
  if (t && t.multi && t.seed === seed && t.lowLevel === lowLevel && t.preset === preset && t.episodes === episodes) return;
  await runTraining({ goal: '', episodes, seed, lowLevel, preset, multi: true });
}

/** The cells blocked when the tour began (`col,row`): the oracle's map has them. */
let tourBlocked = [];

/** Starts tour `route` in wasm and in the page (throws the binding's refusal). */
export function beginTour(route, planner) {
  app.nav.tour_begin(route, planner);
  app.tour = newTour(route, planner, app.trained?.lowLevel ?? 'topo', LEG_COLOURS);
  tourBlocked = app.blocked.map((c) => c.join(','));
  clearTourPanels();
  syncControls();
}

/** The learned Q values at the decision's state in words (the training's goal named: a
 *  tour's other legs follow remembered paths, not these values), or ''. */
function qWords(r) {
  const i = app.states.findIndex((s) => s.label === r.from);
  if (i < 0 || app.q.length < 2 * i + 2 || !app.states[i].actions) return '';
  const names = app.states[i].actions;
  const q = [app.q[2 * i], app.q[2 * i + 1]];
  if (q[0] === 0 && q[1] === 0) return '';
  const goal = app.trained?.report.goal ? ` towards ${app.trained.report.goal}` : '';
  const a = names.indexOf(r.action);
  if (a < 0) return ` (Q${goal}: ${names[0]} ${q[0].toFixed(1)}, ${names[1]} ${q[1].toFixed(1)})`;
  return ` (Q${goal}: ${r.action} ${q[a].toFixed(1)} against ${names[1 - a]} ${q[1 - a].toFixed(1)})`;
}

/** Shows what playback revealed. */
function show(events) {
  const T = app.tour;
  for (const e of events) {
    if (e.kind === 'decision') {
      const r = e.r;
      const what = r.action ? `${r.from}: ${r.action}` : `${r.from}: moved to ${r.to}`;
      logDecision(`${e.n}. ${what} → ${r.to}${qWords(r)} — ${skillOf(r, T.lowLevel)}`);
    } else if (e.kind === 'redriven') {
      const r = e.r;
      logDecision(`${e.n}. driven again from ${e.t.toFixed(1)} s with the blocks changed: ${r.from}: ${r.action} → ${r.to}`, 'redriven');
    } else if (e.kind === 'blocked') {
      saveMemory();
      logDecision(`blocked: ${e.r.from} → ${e.r.action} is blocked; the robot turns back`, 'blocked');
      showStatus(`the robot found the corridor blocked and turns back to ${e.r.to}: door ${e.r.from} → ${e.r.action} ` +
        'enters the blocked-door memory, and the leg is replanned around it');
      announce(`blocked at door ${e.r.from}, exit ${e.r.action}: the robot turns back`);
    } else if (e.kind === 'leg') {
      // The oracle timed the map as it was when the tour began.
      const late = e.leg.blocked_detections > 0 && app.blocked.some((c) => !tourBlocked.includes(c.join(',')));
      addLegRow(e.leg, e.index, late ? 'oracle: without the blocks clicked during the tour' : '');
      updateSummary();
    } else if (e.kind === 'finished') {
      T.report = navRead.tourReport(app.nav, app.trainWallS);
      const done = `tour done: ${T.report.all_reached ? 'every goal reached' : 'some legs failed'}, ` +
        `${T.report.total_time_s.toFixed(1)} s (oracle ${oracleText(T.report.oracle_total_s, T.report.oracle_total_sd_s)} s)`;
      showStatus(done);
      announce(done);
      updateSummary();
      syncControls();
    }
  }
}

const nextDecision = () => navRead.tourStep(app.nav);

/**
 * The cells blocked (`Nav.set_blocked`) changed while the tour animates a decision: wasm
 * drives that decision again with the change from the moment shown on, and playback goes on
 * with the new drive. Returns whether a decision was driven again (false: none under way,
 * or one with nothing to re-drive; the change then counts from the next decision).
 */
export function redriveTour() {
  const T = app.tour;
  if (!T || T.finished || !T.seg) return false;
  const r = navRead.tourRedrive(app.nav, T.seg.t);
  if (!r) return false;
  show(redrive(T, r));
  return true;
}

/**
 * Advances the tour by `simDt` simulated seconds (Infinity: as far as `budgetMs` of work
 * allows, so that an instant tour with the simulated robot never freezes the page).
 */
export function advanceTour(simDt, budgetMs) {
  const T = app.tour;
  if (!T) return;
  const t0 = performance.now();
  show(advance(T, simDt, nextDecision, () => performance.now() - t0 < budgetMs));
}

/** One decision, then paused. */
export function stepTour() {
  const T = app.tour;
  if (!T || T.finished) return;
  show(step(T, nextDecision));
}

/** A route the maze does not have: the visitor's input, shown, not a page error. */
function refuseRoute(route, e) {
  const msg = `cannot tour "${route}": ${e.message ?? e}`;
  showStatus(msg, true, true);
  Object.assign($('tour-hint'), { hidden: false, textContent: msg });
}

/** Trains if needed and starts a tour; resolves once it plays (false: refused). */
export async function playTour({ route, seed, planner, lowLevel, preset = 'ours', episodes = TOUR_EPISODES }) {
  // Checked before the training, which takes seconds with the simulated E-puck.
  try {
    app.nav.check_route(route);
  } catch (e) {
    refuseRoute(route, e);
    return false;
  }
  await ensureTourTraining(seed, lowLevel, preset, episodes);
  try {
    beginTour(route, planner);
  } catch (e) {
    refuseRoute(route, e);
    return false;
  }
  if (app.maze.goals.length > 1) $('tour-hint').hidden = true;
  showStatus(`touring ${route.replaceAll(',', ' → ')} (${$('tour-speed').selectedOptions[0].textContent}); ` +
    (app.blocked.length ? `${blockedWords(app.blocked)} for the robot to find; ` : '') +
    'click a white corridor cell to block it');
  return true;
}
