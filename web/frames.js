// frames.js — the animation loop: each frame advances the tour by the elapsed time at the
// chosen speed, draws the world canvas and the readout, and keeps the frame statistics
// (frames per second, ms of page work per frame) that `hrlnav.state()` reports.

import { app, SLICE_MS } from './state.js';
import { showStatus, drawReadout, syncControls } from './panels.js';
import { advanceTour, tourSpeed } from './tour.js';
import { draw, shownLowLevel } from './render.js';

let lastFrame = null;

function frame(now) {
  const dt = lastFrame === null ? 0 : Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  app.frameTimes.push(now);
  while (app.frameTimes.length > 61) app.frameTimes.shift();
  if (app.frameTimes.length > 1) app.fps = 1000 * (app.frameTimes.length - 1) / (now - app.frameTimes[0]);
  app.frames++;
  try {
    const t0 = performance.now();
    const sp = tourSpeed();
    advanceTour(sp === Infinity ? Infinity : dt * sp, SLICE_MS);
    draw();
    drawReadout(app.tour, shownLowLevel());
    // Work per frame (ms), smoothed: what the 60 frames/s budget (16.7 ms) is spent on.
    app.frameMs = 0.9 * app.frameMs + 0.1 * (performance.now() - t0);
  } catch (e) {
    app.tour = null;
    syncControls();
    showStatus(`tour stopped: ${e.message ?? e}`, true);
  }
  requestAnimationFrame(frame);
}

/** Starts the loop (once). */
export function startFrames() {
  draw();
  requestAnimationFrame(frame);
}
