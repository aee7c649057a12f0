// render.js — the world canvas: the maze, the trails and the robot, drawn in layers so that
// a playing tour repaints only a small rectangle per frame (a full repaint of a high-DPI
// canvas costs the compositor a whole frame's upload on a software-rendered page):
// * `app.base`, an offscreen canvas: the static maze (walls, labels, goals, blocks) plus
//   every trail piece drawn so far. Rebuilt only when the maze, the blocks, the edit draft,
//   the canvas size, the tour or the greedy trails change (`app.staticDirty`, or a change
//   of identity of `app.tour` / `app.greedyTrails`).
// * the visible canvas: the base, with the robot (body, heading, IR rays) on top. Each frame
//   copies back from the base only the rectangle the robot covered last frame and the new
//   trail pieces, then draws the robot; nothing at all when nothing moved.

import { fitCanvas, makeView, drawMaze, drawTrails, drawRobot } from './draw.js';
import { app } from './state.js';
import { poseAt, tourPose, cellCentre, HEADING_ANGLE } from './playback.js';

const canvas = () => document.getElementById('world');

/** The low level whose robot is shown: the tour's, else the one selected. */
export function shownLowLevel() {
  return app.tour?.lowLevel ?? document.getElementById('low-level').value;
}

/** Where the robot is drawn: in the tour, else at the maze's first start; null for none. */
export function currentPose() {
  const T = app.tour;
  if (T) {
    const p = tourPose(T);
    if (p) return p;
  }
  const s = app.maze?.starts?.[0];
  if (s) return [...cellCentre(app.maze, s.cell), HEADING_ANGLE[s.heading] ?? 0];
  return null;
}

/** The pixel rectangle `[x0, y0, x1, y1]` covering both (either may be null). */
function union(a, b) {
  if (!a) return b;
  if (!b) return a;
  return [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[2], b[2]), Math.max(a[3], b[3])];
}

/** Copies rectangle `box` from the base layer onto the visible canvas. */
function restore(ctx, box) {
  const W = ctx.canvas.width;
  const H = ctx.canvas.height;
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

/** What the high level learned at each door, for `drawDoorPolicy`: the door, its arrival
 *  heading, its two actions with their Q values, and its visits. */
export function doorPolicy() {
  const byLabel = new Map(app.maze.doors.map((d) => [d.label, d]));
  const out = [];
  app.states.forEach((s, i) => {
    const door = s.door ? byLabel.get(s.label) : null;
    if (!door) return;
    const q = app.q.length >= 2 * i + 2 ? [app.q[2 * i], app.q[2 * i + 1]] : null;
    out.push({ door, heading: s.heading, actions: s.actions ?? [], q, visits: app.visits[i] ?? 0, state: i });
  });
  return out;
}

function rebuildBase(v, T) {
  const bctx = app.base.getContext('2d');
  drawMaze(bctx, v, app.maze, {
    policy: app.draft ? null : doorPolicy(),
    hoverDoor: app.hoverDoor,
    draft: app.draft,
    blocked: app.blocked,
    highlight: app.draftError?.cell ?? null,
    selected: app.selected?.cell ?? null,
    cursor: app.cursor,
  });
  if (!T && app.greedyTrails && !app.draft) drawTrails(bctx, v, app.greedyTrails);
  app.pen = { leg: 0, k: 0, at: null };
  if (T && !app.draft) drawNewTrail(bctx, v, T);
  app.baseFor = { tour: T, greedy: app.greedyTrails };
  app.staticDirty = false;
}

function samePose(a, b) {
  if (!a || !b) return !a && !b;
  return a[0] === b[0] && a[1] === b[1] && a[2] === b[2];
}

/** Draws the world canvas for this frame (as little as changed). */
export function draw() {
  const maze = app.maze;
  if (!maze) return;
  const cv = canvas();
  if (app.staticDirty || !app.view) {
    fitCanvas(cv);
    app.view = makeView(cv, maze);
    if (app.base.width !== cv.width || app.base.height !== cv.height) {
      app.base.width = cv.width;
      app.base.height = cv.height;
    }
    app.staticDirty = true;
  }
  const v = app.view;
  const T = app.tour;
  const ctx = cv.getContext('2d');
  const pose = currentPose();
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
      // Rays only for the simulated robot: the corridor-time model senses nothing.
      if (shownLowLevel() === 'sim' && !app.draft) sense = Array.from(app.nav.sense_at(pose[0], pose[1], pose[2]));
      drawRobot(ctx, v, pose, app.radius, app.angles, sense, app.mount);
      app.robotBox = robotBox(v, pose);
    } else {
      app.robotBox = null;
    }
    app.robot = pose ? { pose, sense } : null;
  }
}

/** The page (client) coordinates of the centre of maze cell (col, row). */
export function cellClient(col, row) {
  const v = app.view;
  const rect = canvas().getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  return { x: rect.left + (v.cx(col) + v.cs / 2) / dpr, y: rect.top + (v.cy(row) + v.cs / 2) / dpr };
}

/** The maze cell under pointer event `ev`, or null. */
export function cellOf(ev) {
  if (!app.view) return null;
  const rect = canvas().getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  return app.view.cellAt((ev.clientX - rect.left) * dpr, (ev.clientY - rect.top) * dpr);
}
