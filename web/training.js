// training.js — schedules a high-level training in time slices: wasm trains a batch of
// decisions, the page measures how long it took and sizes the next batch to fill a slice of
// at most SLICE_MS, then yields to the browser (input, drawing) before the next. Progress,
// curves and visits are pulled from wasm at most ten times a second. A training stops
// cleanly when another maze replaces the one it trains on, or when the visitor presses Stop.

import { app, SLICE_MS, LOW_LEVEL_NAMES } from './state.js';
import { navRead } from './wasm.js';
import { LEG_COLOURS } from './draw.js';
import { $, showStatus, blockedWords, drawCharts, Superseded, syncControls } from './panels.js';
import { saveMemory } from './mazes.js';

const channel = new MessageChannel();
const waiting = [];
channel.port1.onmessage = () => waiting.shift()?.();
/** Lets the browser run (input, rendering) before the next slice. */
export function yieldToBrowser() {
  return new Promise((resolve) => {
    waiting.push(resolve);
    channel.port2.postMessage(0);
  });
}

function pullCurves(nav) {
  app.steps.push(...nav.steps_since(app.steps.length));
  app.rewards.push(...nav.rewards_since(app.rewards.length));
  app.visits = Array.from(nav.visits());
  app.q = navRead.qValues(nav);
  // The doors' tint and arrows on the map show the new values.
  app.staticDirty = true;
}

/** The training progress beside its button (and the bar's accessible name). */
function showProgress(what, done, episodes) {
  const bar = $('train-progress');
  bar.max = episodes;
  bar.value = done;
  const text = `${what}: ${done} of ${episodes} episodes`;
  $('train-progress-text').textContent = text;
  bar.setAttribute('aria-valuetext', text);
}

/**
 * Trains in slices; resolves to the report (`hrlnav train --json`'s object, or for
 * `multi` the trainer of a tour). Refuses to start while another run is busy.
 */
export async function runTraining({ goal = '', episodes = 300, seed = 1, lowLevel = 'topo', preset = 'ours', multi = false } = {}) {
  if (app.busy) throw new Error(`the page is still ${app.busy}; wait for it to finish`);
  const nav = app.nav;
  app.tour = null;
  nav.train_begin(goal, episodes, BigInt(seed), multi, lowLevel, preset);
  // The cells this training drives around (wasm's word: the page's blocks towards one
  // goal, the maze file's for a tour), said in the status line with the progress.
  const blocked = navRead.trainBlocked(nav);
  const left = multi ? app.blocked.filter((b) => !blocked.some((c) => c[0] === b[0] && c[1] === b[1])) : [];
  const what = `training ${multi ? 'for the tour' : `towards ${goal || 'the goal'}`} with the ${LOW_LEVEL_NAMES[lowLevel] ?? lowLevel}` +
    (blocked.length ? `, ${blockedWords(blocked)} as walls` : '') +
    (left.length ? ` (${blockedWords(left)} left for the robot to find while it tours)` : '');
  showStatus(`${what}…`);
  app.busy = 'training';
  app.cancelTraining = false;
  app.steps = [];
  app.rewards = [];
  app.visits = [];
  app.q = new Float32Array(0);
  app.trained = null;
  app.greedyTrails = null;
  syncControls();
  showProgress('training', 0, episodes);
  let wallMs = 0;
  let batch = 16;
  let lastDraw = 0;
  try {
    for (;;) {
      // Another maze loaded meanwhile freed this one's wasm object: stop before touching it.
      if (nav !== app.nav) throw new Superseded('another maze was loaded');
      if (app.cancelTraining) throw new Superseded(`Stop pressed after ${nav.episodes_done()} of ${episodes} episodes`);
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
        showProgress('training', nav.episodes_done(), episodes);
        pullCurves(nav);
        drawCharts();
      }
      if (!nav.train_done()) await yieldToBrowser();
    }
    showProgress('trained', nav.episodes_done(), episodes);
    pullCurves(nav);
    drawCharts();
    // A training forgets the blocked doors it drove through open and preferred again.
    saveMemory();
    const t0 = performance.now();
    const report = navRead.trainReport(nav, wallMs / 1000);
    app.trained = { goal, episodes, seed, lowLevel, preset, multi, report, blocked, wallS: wallMs / 1000, reportMs: performance.now() - t0 };
    // Fig. 4.6: the greedy trajectory from every start, drawn while no tour plays.
    app.greedyTrails = navRead.greedyTrails(nav).map((g, i) => ({
      colour: LEG_COLOURS[i % LEG_COLOURS.length] + 'aa', points: g.points.map((x) => x ?? NaN), start: g.start,
    }));
    app.trainWallS = wallMs / 1000;
    return report;
  } catch (e) {
    if (e instanceof Superseded && nav === app.nav) showProgress('stopped', nav.episodes_done(), episodes);
    throw e;
  } finally {
    app.busy = null;
    app.cancelTraining = false;
    syncControls();
  }
}
