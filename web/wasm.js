// wasm.js — the page's client of the wasm package and of the files it serves: loads
// web/pkg (built by `make wasm`), the maze files and the pretrained low-level tables, and
// turns what the binding returns into plain JS values. It is the only module that knows
// how a value crosses the boundary (JSON text or a typed value), so the rest of the page
// sees objects either way.

/** Loads the wasm package; resolves to `{pkg, memory}` (its exports and its memory). */
export async function loadWasm() {
  try {
    const pkg = await import('./pkg/web.js');
    const wasm = await pkg.default();
    return { pkg, memory: wasm.memory };
  } catch (e) {
    throw new Error(`could not load the wasm package web/pkg/web.js (run \`make demo\` to build it): ${e.message ?? e}`);
  }
}

/** The text at `url`; rejects with a message naming the url. */
export async function fetchText(url) {
  let res;
  try {
    res = await fetch(url, { cache: 'no-store' });
  } catch (e) {
    throw new Error(`could not fetch ${url}: ${e.message ?? e}`);
  }
  if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
  return res.text();
}

/** The four low-level tables' order, as `Nav.set_tables` takes them. */
export const TABLE_NAMES = ['forward', 'left', 'right', 'turnaround'];

/** Fetches the four low-level tables; never throws (the page works without them):
 *  `{ok: true, bytes}` or `{ok: false, error}`. */
export async function loadTables() {
  try {
    const bytes = await Promise.all(TABLE_NAMES.map(async (n) => {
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

/** A value the binding returned: JSON text (parsed) or an already typed value. */
const value = (v) => (typeof v === 'string' ? JSON.parse(v) : v);

/** The validator's verdict on maze file `text`: `{ok: true, maze}` or `{ok: false, error, cell}`. */
export function checkMaze(pkg, source, text) {
  return value(pkg.check_maze(source, text));
}

/**
 * The sensor directions (rad), the body radius (m) and the sensors' mount distance from the
 * body centre (m) of the E-puck: a reading starts at the mount.
 */
export function robotGeometry(pkg) {
  const geo = pkg.robot_geometry();
  return { angles: Array.from(geo.slice(0, 6)), radius: geo[6], mount: geo[7] };
}

/** Typed reads of a `Nav`: each returns what the binding documents, as JS values. */
export const navRead = {
  states: (nav) => value(nav.states()),
  memory: (nav) => value(nav.memory_json()).blocked,
  /** The memory as the file `hrlnav dynamic --memory FILE` reads (text, for localStorage). */
  memoryFile: (nav) => {
    const v = nav.memory_json();
    return typeof v === 'string' ? v : JSON.stringify(v);
  },
  trainReport: (nav, wallS) => value(nav.train_report(wallS)),
  greedyTrails: (nav) => value(nav.greedy_trails()),
  tourStep: (nav) => value(nav.tour_step()),
  /** The decision under way driven again with the current blocks from `atS` seconds into
   *  it (a `tourStep` object), or null when there is nothing to re-drive. */
  tourRedrive: (nav, atS) => {
    const v = nav.tour_redrive(atS);
    return v === null || v === undefined ? null : value(v);
  },
  tourReport: (nav, wallS) => value(nav.tour_report(wallS)),
  /** The learned Q values, two per state in the order of the states' `actions`. */
  qValues: (nav) => Float32Array.from(nav.q_values()),
  /** The cells the training under way drives around, `[[col, row], …]`. */
  trainBlocked: (nav) => pairs(nav.train_blocked()),
};

/** `[c0, r0, c1, r1, …]` as `[[c0, r0], [c1, r1], …]`. */
export function pairs(flat) {
  const a = Array.from(flat);
  const out = [];
  for (let i = 0; i + 1 < a.length; i += 2) out.push([a[i], a[i + 1]]);
  return out;
}

/** A GridWorld view's evaluation (`GridView.evaluation`). */
export const gridEvaluation = (view) => value(view.evaluation());
