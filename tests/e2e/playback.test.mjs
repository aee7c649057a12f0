// playback.test.mjs — tour playback (web/playback.js) under node, without a browser or
// wasm: decisions are hand-written `Nav.tour_step` objects on a 0.3 m grid, so each
// expected time and pose follows from the trail written in the test, not from a run.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  newTour, advance, step, poseAt, makeSegment, trailPoints, tourPose, cellCentre, cellAtPoint, aheadOnSegment, skillOf,
  redrive,
} from '../../web/playback.js';

const COLOURS = ['red', 'blue', 'green'];
const maze = { cell_size: 0.3, rows: 4, cols: 4 };

/** A decision driving east along row 1 from x0 to x1 (m) at 0.1 m/s. */
const east = (x0, x1, extra = {}) => ({
  event: 'moved', from: 'a', to: 'b', action: 'forward', blocked: false, leg: null,
  trail: [x0, 1.05, 0, x1, 1.05, (x1 - x0) / 0.1], ...extra,
});
/** A blocked return: east 0.6 m to the block in 6 s, then back in 6 s. */
const blockedReturn = () => ({
  event: 'moved', from: 'fr4', to: 'fr4', action: 'right', blocked: true, leg: null,
  trail: [0.15, 1.05, 0, 0.45, 1.05, 3, 0.75, 1.05, 6, 0.45, 1.05, 9, 0.15, 1.05, 12],
});
const finished = { event: 'finished' };

/** A `next()` that hands out `list` in order. */
function feed(list) {
  let i = 0;
  return () => list[i++];
}

test('trail points: null is a gap, read as NaN', () => {
  const p = trailPoints([0, 1, 0, null, null, 0.5, 2, 3, 1]);
  assert.equal(p.length, 3);
  assert.ok(Number.isNaN(p[1][0]) && Number.isNaN(p[1][1]));
  assert.deepEqual(p[2], [2, 3, 1]);
});

test('the pose moves along the trail at its own times, heading the way it drives', () => {
  const seg = makeSegment(east(0.15, 0.75), 0);
  assert.ok(Math.abs(seg.duration - 6) < 1e-9, `duration ${seg.duration}`);
  const [x, y, th] = poseAt(seg, 3);
  assert.ok(Math.abs(x - 0.45) < 1e-9 && Math.abs(y - 1.05) < 1e-9, `${x}, ${y}`);
  assert.ok(Math.abs(th) < 1e-9, 'heading east');
  const back = makeSegment(east(0.75, 0.15), 0);
  assert.ok(Math.abs(Math.abs(poseAt(back, 1)[2]) - Math.PI) < 1e-9, 'heading west');
});

test('advance plays decisions at the clock, one after the other, and the legs keep their trails', () => {
  const leg = { from: 'home', to: 'library', reached: true, time_s: 12 };
  const T = newTour('home,library', 'memorised', 'topo', COLOURS);
  const next = feed([east(0.15, 0.75), east(0.75, 1.05, { leg }), finished]);
  let ev = advance(T, 2, next);
  assert.deepEqual(ev.map((e) => e.kind), ['decision']);
  assert.equal(T.decisions, 1);
  assert.ok(Math.abs(T.simTime - 2) < 1e-9);
  ev = advance(T, 5, next); // 7 s: the first decision (6 s) ended, the second is 1 s in
  assert.deepEqual(ev.map((e) => [e.kind, e.n]), [['decision', 2]]);
  assert.ok(Math.abs(tourPose(T)[0] - 0.85) < 1e-9, `pose ${tourPose(T)}`);
  ev = advance(T, 100, next);
  assert.deepEqual(ev.map((e) => e.kind), ['leg', 'finished']);
  assert.equal(ev[0].index, 0);
  assert.equal(T.finished, true);
  assert.deepEqual(T.rows, [leg]);
  assert.equal(T.legs.length, 2, 'a finished leg starts the next one');
  assert.equal(T.legs[1].colour, 'blue');
  assert.deepEqual(T.legs[0].points, [0.15, 1.05, 0.75, 1.05, 0.75, 1.05, 1.05, 1.05]);
  assert.ok(Math.abs(T.simTime - 9) < 1e-9, `the played time is the trails' ${T.simTime}`);
  assert.deepEqual(advance(T, 10, next), [], 'nothing after the end');
});

test('a block is revealed when the robot turns back at it, not when the decision is fetched', () => {
  const T = newTour('a,b', 'memorised', 'topo', COLOURS);
  const next = feed([blockedReturn(), finished]);
  let ev = advance(T, 5, next);
  assert.deepEqual(ev.map((e) => e.kind), ['decision'], 'found blocked before the robot got there');
  ev = advance(T, 0.5, next); // 5.5 s: still driving towards the block
  assert.deepEqual(ev, []);
  ev = advance(T, 1, next); // 6.5 s: past the turn at 6 s
  assert.deepEqual(ev.map((e) => e.kind), ['blocked']);
  ev = advance(T, 100, next);
  assert.deepEqual(ev.map((e) => e.kind), ['finished'], 'the block is revealed once');
});

test('one big advance reveals the turn in order, between the decision and the end', () => {
  const T = newTour('a,b', 'memorised', 'topo', COLOURS);
  const ev = advance(T, Infinity, feed([blockedReturn(), east(0.15, 0.45), finished]));
  assert.deepEqual(ev.map((e) => e.kind), ['decision', 'blocked', 'decision', 'finished']);
});

test('a paused tour does not move; step plays one whole decision and pauses', () => {
  const T = newTour('a,b', 'memorised', 'topo', COLOURS);
  const next = feed([east(0.15, 0.75), east(0.75, 1.05), finished]);
  T.paused = true;
  assert.deepEqual(advance(T, 10, next), []);
  assert.equal(T.decisions, 0);
  const ev = step(T, next);
  assert.deepEqual(ev.map((e) => e.kind), ['decision']);
  assert.equal(T.paused, true);
  assert.equal(T.seg, null, 'the decision was played to its end');
  assert.ok(Math.abs(tourPose(T)[0] - 0.75) < 1e-9);
  assert.ok(Math.abs(T.simTime - 6) < 1e-9);
});

test('the budget stops an advance before the next decision', () => {
  const T = newTour('a,b', 'memorised', 'topo', COLOURS);
  let calls = 0;
  const ev = advance(T, Infinity, feed([east(0.15, 0.75), east(0.75, 1.05), finished]), () => calls++ < 1);
  assert.deepEqual(ev.map((e) => e.kind), ['decision']);
  assert.equal(T.decisions, 1);
  assert.equal(T.finished, false);
});

test('cells and world points follow the core convention (row 0 on top, y north)', () => {
  assert.deepEqual(cellCentre(maze, [0, 3]), [0.15, 0.15]);
  assert.deepEqual(cellAtPoint(maze, 0.15, 0.15), [0, 3]);
  assert.deepEqual(cellAtPoint(maze, 1.05, 1.05), [3, 0]);
  // y 1.05 m is the centre of row 0 of 4 rows of 0.3 m; the drive goes east from col 0 to col 3.
  const seg = makeSegment({ ...east(0.15, 1.05), trail: [0.15, 1.05, 0, 0.45, 1.05, 3, 0.75, 1.05, 6, 1.05, 1.05, 9] }, 0);
  seg.t = 4; // past col 1's point (3 s), before col 2's (6 s)
  assert.equal(aheadOnSegment(maze, seg, [3, 0]), true);
  assert.equal(aheadOnSegment(maze, seg, [0, 0]), false);
  assert.equal(aheadOnSegment(maze, null, [3, 0]), false);
});

test('the corridor-time model names no table skill', () => {
  assert.match(skillOf({ action: 'left' }, 'sim'), /table/);
  assert.doesNotMatch(skillOf({ action: 'left' }, 'topo'), /table/);
});

test('a decision driven again replaces the one under way at the same clock; its turn shows at its time', () => {
  const T = newTour('a,b', 'memorised', 'topo', COLOURS);
  // East 0.6 m in 6 s, re-driven at 2 s into the blocked return (turn at 6 s there too).
  advance(T, 2, feed([east(0.15, 0.75)]));
  const before = tourPose(T);
  const ev = redrive(T, blockedReturn());
  assert.deepEqual(ev.map((e) => e.kind), ['redriven']);
  assert.equal(ev[0].t, 2);
  assert.equal(T.seg.t, 2);
  assert.equal(T.seg.duration, 12);
  // Both trails are at x = 0.35 m at 2 s: the robot goes on from where it was shown.
  assert.ok(Math.abs(tourPose(T)[0] - before[0]) < 1e-9, `${tourPose(T)} vs ${before}`);
  const kinds = advance(T, 5, feed([])).map((e) => e.kind);
  assert.deepEqual(kinds, ['blocked'], 'the turn at 6 s is revealed once, at its time');
  assert.equal(T.seg.t, 7);
  assert.equal(T.simTime, 7);
  // Nothing under way: nothing to replace.
  assert.deepEqual(redrive(newTour('a,b', 'memorised', 'topo', COLOURS), blockedReturn()), []);
});
