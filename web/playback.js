// playback.js — tour playback as pure functions of a tour value: no DOM, no wasm, no clock.
// A tour is a sequence of decisions (`Nav.tour_step`'s objects); each carries the trail the
// robot drove, `[x, y, t, …]` (metres, seconds since the decision began; a null x is a
// supervisor jump). Playback advances a clock through those trails and says what became
// visible and when: a decision begins, the robot turns back at a block, a leg ends, the tour
// ends. The caller (tour.js) fetches decisions and shows the events; tests/e2e/playback.test.mjs
// checks these functions under node without a browser.
//
// The world frame is the Rust core's (ARCHITECTURE.md, Conventions): x east, y north, origin
// at the grid's south-west corner, row 0 the top line, heading counter-clockwise from east.

/** Heading names of the maze file → angle (rad). */
export const HEADING_ANGLE = { E: 0, N: Math.PI / 2, W: Math.PI, S: -Math.PI / 2 };

/** The centre `[x, y]` (m) of cell `[col, row]` of `maze` (`{cell_size, rows}`). */
export function cellCentre(maze, [c, r]) {
  const s = maze.cell_size;
  return [(c + 0.5) * s, (maze.rows - r - 0.5) * s];
}

/** The cell `[col, row]` that world point `(x, y)` lies in. */
export function cellAtPoint(maze, x, y) {
  const s = maze.cell_size;
  return [Math.floor(x / s), maze.rows - 1 - Math.floor(y / s)];
}

/** A new tour value over `route` (comma-separated goal names) driven by `lowLevel` (`sim`
 *  or `topo`); `colours` colours its legs. */
export function newTour(route, planner, lowLevel, colours) {
  return {
    route, planner, lowLevel, colours,
    /** Paused by the visitor; finished once wasm said so. */
    paused: false, finished: false,
    /** The decision being animated: see `makeSegment`. */
    seg: null,
    /** Trail points of each leg drawn so far, `{colour, points: [x, y, …]}` (NaN: a gap). */
    legs: [{ colour: colours[0], points: [] }],
    /** Index of the leg under way. */
    leg: 0,
    /** The legs' results as they finished, and the tour report once finished. */
    rows: [], report: null,
    /** Decisions fetched, the heading at the end of the last one, simulated seconds played. */
    decisions: 0, heading: null, simTime: 0,
  };
}

/** `[x, y, t, …]` (null: a gap) as `[[x, y, t], …]` with NaN for a gap. */
export function trailPoints(flat) {
  const pts = [];
  for (let i = 0; i + 2 < flat.length; i += 3) pts.push([flat[i] ?? NaN, flat[i + 1] ?? NaN, flat[i + 2]]);
  return pts;
}

/**
 * The segment that animates decision `r`, starting at heading `h0`: its points, duration,
 * clock `t`, and for a blocked return (`r.blocked`) `turnT`, the time the robot stands
 * farthest from where it began — where it met the block and turned back.
 */
export function makeSegment(r, h0) {
  const pts = trailPoints(r.trail ?? []);
  const duration = pts.length ? Math.max(1e-3, pts[pts.length - 1][2]) : 1e-3;
  let turnT = null;
  if (r.blocked) {
    turnT = duration;
    let far = -1;
    const o = pts.find((p) => !Number.isNaN(p[0]));
    for (const p of pts) {
      if (!o || Number.isNaN(p[0])) continue;
      const d = Math.hypot(p[0] - o[0], p[1] - o[1]);
      if (d > far + 1e-9) { far = d; turnT = p[2]; }
    }
  }
  return { r, pts, duration, t: 0, h0, turnT, turned: false };
}

/** The heading of the last move before point `i` of `seg`, or null. */
function headingNear(seg, i) {
  const p = seg.pts;
  for (let k = i; k > 0; k--) {
    const dx = p[k][0] - p[k - 1][0];
    const dy = p[k][1] - p[k - 1][1];
    if (Math.hypot(dx, dy) > 1e-4) return Math.atan2(dy, dx);
  }
  return null;
}

/** The robot's pose `[x, y, θ]` `t` seconds into segment `seg`, or null during a jump. */
export function poseAt(seg, t) {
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

/** The robot's pose in tour `T` now: in the decision under way, else where the last one
 *  ended; null before the first decision. */
export function tourPose(T) {
  if (T.seg) return poseAt(T.seg, T.seg.t);
  for (let k = T.legs.length - 1; k >= 0; k--) {
    const p = T.legs[k].points;
    if (p.length >= 2 && !Number.isNaN(p[p.length - 2])) return [p[p.length - 2], p[p.length - 1], T.heading ?? 0];
  }
  return null;
}

/** Ends the segment under way: its points join the leg's trail; a finished leg starts the
 *  next one. Pushes the events it reveals onto `events`. */
function finishSegment(T, events) {
  const seg = T.seg;
  const leg = T.legs[T.leg];
  for (const [x, y] of seg.pts) leg.points.push(x, y);
  const end = poseAt(seg, seg.duration);
  if (end) T.heading = end[2];
  if (seg.r.blocked && !seg.turned) events.push({ kind: 'blocked', r: seg.r });
  if (seg.r.leg) {
    T.rows.push(seg.r.leg);
    events.push({ kind: 'leg', leg: seg.r.leg, index: T.leg });
    T.leg++;
    T.legs.push({ colour: T.colours[T.leg % T.colours.length], points: [] });
  }
  T.seg = null;
}

/** Takes the next decision from `next()` (a `Nav.tour_step` object) into `T`. */
function begin(T, next, events) {
  const r = next();
  T.decisions++;
  if (r.event === 'finished') {
    T.finished = true;
    T.seg = null;
    events.push({ kind: 'finished' });
    return;
  }
  T.seg = makeSegment(r, T.heading);
  events.push({ kind: 'decision', r, n: T.decisions });
}

/** Moves the clock of the segment under way to `t`; reveals the turn at a block. */
function setClock(T, t, events) {
  const seg = T.seg;
  T.simTime += t - seg.t;
  seg.t = t;
  if (seg.turnT !== null && !seg.turned && t >= seg.turnT) {
    seg.turned = true;
    events.push({ kind: 'blocked', r: seg.r });
  }
}

/**
 * Advances tour `T` by `simDt` simulated seconds (Infinity: to the end), taking decisions
 * from `next()` as the clock reaches them. `budget()` is asked before each decision and
 * stops the advance when it returns false (an instant tour with the simulated robot does
 * its work in slices). Returns the events revealed, in order: `{kind: 'decision', r, n}`
 * (`n`: the decision's number, from 1),
 * `{kind: 'blocked', r}` (the robot turns back at a block), `{kind: 'leg', leg, index}`,
 * `{kind: 'finished'}`.
 */
export function advance(T, simDt, next, budget = () => true) {
  const events = [];
  if (T.paused || T.finished) return events;
  let left = simDt;
  for (let guard = 0; left > 0 && guard < 10000; guard++) {
    if (!T.seg) {
      if (T.finished || !budget()) break;
      begin(T, next, events);
      if (!T.seg) break;
    }
    const seg = T.seg;
    if (seg.turnT !== null && !seg.turned && seg.t < seg.turnT && left >= seg.turnT - seg.t) {
      // Stop at the turn first, so that it is revealed at its own time.
      const dt = seg.turnT - seg.t;
      setClock(T, seg.turnT, events);
      left -= dt;
    }
    const remain = seg.duration - seg.t;
    if (left < remain) {
      setClock(T, seg.t + left, events);
      left = 0;
    } else {
      left -= remain;
      setClock(T, seg.duration, events);
      finishSegment(T, events);
    }
  }
  return events;
}

/** One whole decision (the rest of the one under way, or the next), then paused. */
export function step(T, next) {
  const events = [];
  if (T.finished) return events;
  if (!T.seg) begin(T, next, events);
  if (T.seg) {
    setClock(T, T.seg.duration, events);
    finishSegment(T, events);
  }
  T.paused = true;
  return events;
}

/**
 * Puts decision `r` (the decision under way, driven again by `Nav.tour_redrive` with the
 * obstacles changed now) in place of the segment under way, at the same clock: its trail is
 * the whole decision's, the same as before up to now, so the robot goes on from where it is
 * shown. A turn at a block already revealed stays revealed. Returns the events:
 * `{kind: 'redriven', r, n, t}` (`n`: the decision's number, `t`: seconds into it).
 */
export function redrive(T, r) {
  const old = T.seg;
  if (!old || !r) return [];
  const seg = makeSegment(r, old.h0);
  seg.t = Math.min(old.t, seg.duration);
  seg.turned = seg.turnT !== null && seg.turnT <= seg.t && old.turned;
  if (seg.turnT !== null && seg.turnT < seg.t && !seg.turned) seg.turnT = seg.t;
  T.seg = seg;
  return [{ kind: 'redriven', r, n: T.decisions, t: seg.t }];
}

/** Whether cell `cell` lies on the part of segment `seg` still to be driven. */
export function aheadOnSegment(maze, seg, cell) {
  if (!seg) return false;
  return seg.pts.some(([x, y, t]) => t > seg.t && !Number.isNaN(x) &&
    cellAtPoint(maze, x, y)[0] === cell[0] && cellAtPoint(maze, x, y)[1] === cell[1]);
}

/** What the robot does in decision `r`, in words. */
export function skillOf(r, lowLevel = 'sim') {
  if (!r) return '-';
  if (r.action === 'invert') return 'turn around in place (invert)';
  if (lowLevel === 'topo') return r.action ? `take the ${r.action} exit (modelled, not simulated)` : 'moved to a start';
  if (r.action === 'left' || r.action === 'right') return `${r.action} table at the door, then forward`;
  return r.action ? 'forward table (corners switch automatically)' : 'moved to a start';
}
