// state.js — the page's one mutable state and its constants. Every field the page keeps is
// declared here, with what it holds; the other modules read and write `app` but never add
// fields to it. Animation state (trails, the playback clock) lives here, in JS; everything
// learned or simulated lives in wasm behind `app.nav`.

import { History } from './editor.js';

/** The shipped maze files offered by the picker (mazes/<name>.json). */
export const SHIPPED = ['city', 'maze1', 'maze2', 'maze1-tour', 'maze2-tour', 'tmaze', 'corridor', 'lowlevel'];
/** The tour the page offers on a maze that has these goals (city's). */
export const DEFAULT_ROUTE = 'home,library,gym,restaurant,home';
/** localStorage key of the mazes saved in this browser (`{name: file text}`). */
export const SAVED_KEY = 'hrlnav.saved-mazes';
/** localStorage key of a maze's blocked-door memory (§4.4; the `--memory FILE` format). */
export const memoryKey = (maze) => `hrlnav.blocked-memory.${maze}`;
/** A training slice or an instant tour's work stops after this many milliseconds, so that
 *  the page keeps answering input and drawing between slices. */
export const SLICE_MS = 12;
/** Episodes a tour trains for when it has no training yet (`hrlnav tour`'s default). */
export const TOUR_EPISODES = 600;
/** The largest Episodes the Train field accepts. */
export const MAX_EPISODES = 100000;
/** What the page calls each low level (the reports' `low_level` field is `topo` or `sim`). */
export const LOW_LEVEL_NAMES = { topo: 'corridor-time model', sim: 'simulated E-puck' };

/** The page's state. */
export const app = {
  /** The wasm package's exports (web/pkg/web.js), once loaded. */
  pkg: null,
  /** The wasm instance's `WebAssembly.Memory` (GridWorld reads Q values straight out of it). */
  wasmMemory: null,
  /**
   * The six IR sensor directions (rad, robot frame), the body radius (m) and the sensors'
   * distance from the body centre (m, where each ray starts), from wasm.
   */
  angles: null,
  radius: 0.0355,
  mount: 0.0355,
  /** Whether `main` finished booting (controls are off until then). */
  ready: false,

  /** The wasm `Nav` of the current maze (its high level, tours, blocks). */
  nav: null,
  /** The current (valid) maze as `check_maze` describes it. */
  maze: null,
  /** The high-level states of the maze (`Nav.states`), in state order. */
  states: [],
  /** The maze file the current maze came from (shown in messages). */
  source: '',
  /** The current maze as an editable document (the file format, all fields present). */
  doc: null,
  /** An invalid edited document kept aside (never the maze in use), and its error. */
  draft: null,
  draftError: null,
  /** Undo stack of documents. */
  history: new History(),
  /** The goal or start the editor has selected: `{kind: 'goal', name, cell}` or `{kind: 'start', cell}`. */
  selected: null,
  /** The cells blocked by clicks, `[[col, row], …]`. */
  blocked: [],
  /** The blocked-door memory's entries (§4.4), as `Nav.memory_json` lists them. */
  blockedMemory: [],

  /** The low-level tables: `{ok, error, bytes: [forward, left, right, turnaround]}`. */
  tables: { ok: false, error: 'not loaded yet', bytes: null },
  /** What the page is doing that other runs must wait for (`'training'`), or null. */
  busy: null,
  /** Set to stop the training under way at its next slice. */
  cancelTraining: false,
  /** The last finished training: `{goal, episodes, seed, lowLevel, multi, report, blocked, wallS, reportMs}`. */
  trained: null,
  /** After a training, the greedy trajectory from every start (Fig. 4.6), as trails. */
  greedyTrails: null,
  /** Training curves: visits per state, decisions and reward sum per episode; the Q values
   *  (two per state, `Nav.q_values`) as last pulled. */
  visits: [],
  q: new Float32Array(0),
  steps: [],
  rewards: [],
  /** Wall time of the last training (s), for the tour report. */
  trainWallS: 0,

  /** The tour being played (playback.js's `newTour`), or null. */
  tour: null,
  /** The robot as last drawn: `{pose: [x, y, θ], sense: 12 numbers or []}`, or null. */
  robot: null,

  /** Frame statistics: frames drawn, frames per second, smoothed ms of work per frame. */
  frames: 0,
  fps: 0,
  frameMs: 0,
  frameTimes: [],
  /** The last error the page hit (not a refused input), for `hrlnav.state()`. */
  error: null,

  /** Drawing layers (render.js): the offscreen base layer, whether it must be rebuilt, the
   *  view transform, where the trail pen stands, what the base was drawn for, the robot's box. */
  base: document.createElement('canvas'),
  staticDirty: true,
  view: null,
  pen: null,
  baseFor: null,
  robotBox: null,
  /** The keyboard cursor's cell on the maze (arrow keys move it, Enter acts), or null. */
  cursor: null,
  /** The label of the door under the pointer (on the map or the visits chart), or null. */
  hoverDoor: null,
  /** When the readout text was last rewritten (ms). */
  readoutAt: 0,

  /** The GridWorld view's handle (gridworld.js), or null when it failed to start. */
  gw: null,
  /** The low-level view's handle (lowlevel.js), or null when it failed to start. */
  ll: null,
};
