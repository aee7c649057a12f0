// api.js — `window.hrlnav`, the page's scripting API (docs/page.md): the browser tests and
// anyone at the console drive the page through it and read its state. Each call waits for
// the page to be ready and goes through the same functions as the controls.

import { app, DEFAULT_ROUTE, TOUR_EPISODES, SLICE_MS } from './state.js';
import { showTrainReport } from './panels.js';
import { loadMazeText } from './mazes.js';
import { runTraining, yieldToBrowser } from './training.js';
import { beginTour, advanceTour } from './tour.js';
import { skillOf, cellAtPoint } from './playback.js';
import { cellClient, shownLowLevel } from './render.js';

/** The low level a run uses when none is named: the simulated E-puck when its tables
 *  loaded (as `hrlnav`'s default), else the corridor-time model. */
function defaultLowLevel() {
  return app.tables.ok ? 'sim' : 'topo';
}

/** The decision under way as plain data: its clock and duration (s), states, action,
 *  whether it came back blocked, and `ahead`, the straight corridor cells (no goal's) its
 *  trail still drives through, `[col, row, t]` with the time it first reaches each. */
function segmentState(seg) {
  if (!seg) return null;
  const m = app.maze;
  const goal = (c, r) => m.goals.some((g) => g.cell[0] === c && g.cell[1] === r);
  const ahead = [];
  for (const [x, y, t] of seg.pts) {
    if (Number.isNaN(x) || t <= seg.t) continue;
    const [c, r] = cellAtPoint(m, x, y);
    if (m.classes[r * m.cols + c] !== 2 || goal(c, r) || ahead.some((a) => a[0] === c && a[1] === r)) continue;
    ahead.push([c, r, t]);
  }
  return { t: seg.t, duration: seg.duration, from: seg.r.from, action: seg.r.action, to: seg.r.to, blocked: seg.r.blocked, ahead };
}

/** A snapshot of what the page shows, as plain data. */
export function state() {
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
      blocked: app.trained.blocked, preset: app.trained.preset,
      /** The whole report, `hrlnav train --json`'s object. */
      report: app.trained.report,
    } : null,
    pose: app.robot?.pose ?? null,
    readings: app.robot?.sense?.length ? app.robot.sense.slice(0, 6) : null,
    levels: app.robot?.sense?.length ? app.robot.sense.slice(6) : null,
    hl_state: T?.seg?.r?.from ?? null,
    skill: skillOf(T?.seg?.r, shownLowLevel()),
    blocked: app.blocked,
    doors: app.maze ? app.maze.doors.map((d) => ({ label: d.label, approach: d.approach })) : [],
    hover_door: app.hoverDoor,
    blocked_memory: app.blockedMemory,
    draft_error: app.draftError ? { error: app.draftError.error, cell: app.draftError.cell } : null,
    tour: T ? { route: T.route, paused: T.paused, finished: T.finished, decisions: T.decisions, sim_time_s: T.simTime, legs: T.rows, report: T.report, segment: segmentState(T.seg) } : null,
    frames: app.frames,
    fps: app.fps,
    frame_ms: app.frameMs,
  };
}

/** Installs `window.hrlnav`; `ready` resolves with the first state once the page booted. */
export function installApi(ready) {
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
    async train({ goal = '', episodes = 300, seed = 1, lowLevel = defaultLowLevel(), preset = 'ours' } = {}) {
      await ready;
      const r = await runTraining({ goal, episodes, seed, lowLevel, preset });
      showTrainReport(r);
      return r;
    },
    /** `hrlnav tour --json`'s object: trains like the CLI (Alg. 6), then drives the route at once. */
    async tour({ route = DEFAULT_ROUTE, seed = 1, episodes = TOUR_EPISODES, planner = 'memorised', lowLevel = defaultLowLevel(), preset = 'ours' } = {}) {
      await ready;
      const r = Array.isArray(route) ? route.join(',') : route;
      const t = app.trained;
      if (!(t?.multi && t.seed === seed && t.episodes === episodes && t.lowLevel === lowLevel && t.preset === preset)) {
        await runTraining({ goal: '', episodes, seed, lowLevel, preset, multi: true });
      }
      beginTour(r, planner);
      const T = app.tour;
      while (!T.finished) {
        advanceTour(Infinity, SLICE_MS);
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
    /** The low-level view: skill, maze, the run's steps, decision and sensing, the trails, the Fig. 3.11 batch. */
    lowlevel: () => app.ll?.state() ?? null,
    /** The page coordinates of the centre of cell (col, row) of the low-level view's maze. */
    lowlevelCellClient: (col, row) => app.ll?.cellClient(col, row) ?? null,
    /** The page (client) coordinates of the centre of maze cell (col, row), for scripted clicks. */
    cellClient,
  };
}
