// lowlevel.js — the low-level view (ch. 3): one learned skill at a time driving the
// simulated E-puck, its trajectories drawn and superposed as in the thesis's trajectory
// figures (Fig. 3.11 corridor convergence, Fig. 3.14 corners, Fig. 3.17 door actions, and
// this project's dead-end turnaround). A wasm `SkillsView` drives (crates/web/src/
// skills_view.rs over skills::view: which table acts, the Fig. 3.11 starts, where the robot
// starts for each skill); this module keeps the trails, draws them with draw.js's maze
// renderer and shows the IR state and the chosen action of the last step.

import { fitCanvas, makeView, drawMaze, drawTrails, drawRobot, levelLegend, LEVEL_COLOURS, LEG_COLOURS } from './draw.js';
import { fetchText } from './wasm.js';

const $ = (id) => document.getElementById(id);

/** The maze (mazes/<name>.json, one of the Maze picker's) each skill opens by default. */
const DEFAULT_MAZE = {
  corridor: 'corridor', corner: 'lowlevel', 'door-forward': 'tmaze', 'door-left': 'tmaze', 'door-right': 'tmaze', turnaround: 'deadends',
};
/** The sensors in index order (ARCHITECTURE.md: counter-clockwise from the front). */
const SENSORS = ['front', 'front-left', 'left', 'back', 'right', 'front-right'];

/**
 * Sets the low-level section up. `pkg`: the wasm module; `tables`: the page's loaded tables
 * (`{ok, error, bytes}`, wasm.js's `loadTables`); `robot`: `{angles, radius, mount}` for
 * drawing. Returns `{state()}` for `window.hrlnav.lowlevel()`.
 */
export function setupLowLevel(pkg, tables, robot) {
  const canvas = $('ll-canvas');
  const st = {
    view: null, maze: null, mazeName: null, loading: null, error: null,
    /** Finished and current trails, `{colour, points: [x, y, …], start}`. */
    trails: [],
    current: null,
    /** What the robot senses now (`{pose, readings, levels}`), the last step's decision. */
    sensed: null, decision: null, steps: 0, timeS: 0, collisions: 0,
    playing: false,
    /** The Fig. 3.11 starts being run: `{k, n, perStart}`, or null. */
    batch: null,
    dirty: true,
    readoutAt: 0,
    placements: 0,
  };

  const showError = (msg) => {
    st.error = msg;
    $('ll-error').textContent = msg ?? '';
  };

  function setPlaying(on) {
    st.playing = on;
    $('ll-play').textContent = on ? 'Pause' : 'Play';
  }

  /** Starts a new trail at the robot's pose (`sensed` from a placement). */
  function newTrail(sensed, colour, start = null) {
    st.sensed = sensed;
    st.decision = null;
    st.steps = 0;
    st.timeS = 0;
    st.collisions = 0;
    st.current = { colour, points: [sensed.pose[0], sensed.pose[1]], start };
    st.trails.push(st.current);
    st.dirty = true;
  }

  /** Places the robot at `[x, y, θ]`; false (with the simulator's reason shown) if it does not fit. */
  function place(pose) {
    if (!st.view) return false;
    try {
      st.view.set_seed(BigInt(seed()));
      const s = st.view.place(pose[0], pose[1], pose[2]);
      newTrail(s, LEG_COLOURS[st.placements++ % LEG_COLOURS.length]);
      showError(null);
      return true;
    } catch (e) {
      showError(String(e.message ?? e));
      st.dirty = true;
      return false;
    }
  }

  function seed() {
    const n = Math.floor(Number($('ll-seed').value));
    return Number.isFinite(n) && n >= 0 ? n : 1;
  }

  /** Loads maze `name` for the picked skill and puts the robot at the skill's default pose. */
  async function load(name) {
    setPlaying(false);
    st.batch = null;
    st.loading = name;
    try {
      const text = await fetchText(`mazes/${name}.json`);
      if (st.loading !== name) return;
      const view = new pkg.SkillsView(`mazes/${name}.json`, text);
      if (!tables.ok) throw new Error(`the learned skills could not be loaded (${tables.error})`);
      view.set_tables(...tables.bytes);
      view.set_skill($('ll-skill').value);
      st.view?.free();
      st.view = view;
      st.maze = view.summary();
      // The canvas takes the maze's shape (a long corridor is wide and low), within limits.
      canvas.style.aspectRatio = String(Math.max(1, Math.min(4, st.maze.cols / st.maze.rows)));
      st.mazeName = name;
      st.trails = [];
      st.current = null;
      st.sensed = null;
      st.decision = null;
      showError(null);
      placeDefault();
    } catch (e) {
      showError(String(e.message ?? e));
    } finally {
      if (st.loading === name) st.loading = null;
      redraw();
    }
  }

  function placeDefault() {
    try {
      place(Array.from(st.view.default_pose()));
    } catch (e) {
      // No place for the skill in this maze (e.g. a door action in the corridor): the
      // visitor can still click one.
      st.sensed = null;
      showError(String(e.message ?? e));
    }
  }

  /** Drives `n` steps of the current run and extends its trail. */
  function drive(n) {
    if (!st.view?.placed() || n <= 0) return;
    let r;
    try {
      r = st.view.step(n);
    } catch (e) {
      setPlaying(false);
      showError(String(e.message ?? e));
      return;
    }
    st.current?.points.push(...r.trail);
    st.sensed = r.robot;
    st.decision = r.decision ?? st.decision;
    st.steps = r.steps;
    st.timeS = r.time_s;
    st.collisions = r.collisions;
    st.dirty = true;
  }

  /** Places the robot at Fig. 3.11's start `k` (a colour per start heading). */
  function placeStart(k) {
    st.view.set_seed(BigInt(seed()));
    const s = st.view.place_start(k);
    newTrail(s, LEG_COLOURS[k % 8], k);
  }

  function runStarts() {
    if (!st.view) return;
    const perStart = Math.max(1, Math.min(5000, Math.floor(Number($('ll-per-start').value)) || 250));
    let n;
    try {
      n = st.view.starts().length;
      st.trails = [];
      placeStart(0);
      showError(null);
    } catch (e) {
      showError(String(e.message ?? e));
      return;
    }
    st.batch = { k: 0, n, perStart };
    setPlaying(true);
  }

  /** One frame's work: `speed` steps, moving on to the next Fig. 3.11 start when one is done. */
  function advance(speed) {
    const b = st.batch;
    if (!b) {
      drive(speed);
      return;
    }
    let left = speed;
    while (left > 0 && b.k < b.n) {
      const n = Math.min(left, b.perStart - st.steps);
      drive(n);
      left -= n;
      if (st.steps >= b.perStart) {
        b.k++;
        if (b.k < b.n) placeStart(b.k);
      }
      if (!st.playing) break;
    }
    if (b.k >= b.n) setPlaying(false);
  }

  /** World coordinates (m) of canvas device-pixel point (px, py). */
  function worldAt(v, px, py) {
    return [(px - v.ox) / v.scale, st.maze.rows * st.maze.cell_size - (py - v.oy) / v.scale];
  }

  function draw(withReadout = true) {
    fitCanvas(canvas);
    const ctx = canvas.getContext('2d');
    if (!st.maze) {
      ctx.fillStyle = '#fff';
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      return;
    }
    const v = makeView(canvas, st.maze);
    st.v = v;
    drawMaze(ctx, v, st.maze);
    drawTrails(ctx, v, st.trails);
    if (st.sensed) {
      const sense = [...st.sensed.readings, ...st.sensed.levels];
      drawRobot(ctx, v, st.sensed.pose, robot.radius, robot.angles, sense, robot.mount);
    }
    if (withReadout) readout();
  }

  function readout() {
    st.readoutAt = performance.now();
    const el = $('ll-readout');
    el.textContent = '';
    const d = st.decision;
    const line = (...parts) => {
      const p = document.createElement('div');
      p.append(...parts);
      el.append(p);
    };
    if (!st.sensed) {
      line('Place the robot: click the maze (drag to set its heading).');
      return;
    }
    const levels = d ? d.levels : st.sensed.levels;
    const ir = document.createElement('span');
    ir.className = 'll-levels';
    levels.forEach((l, i) => {
      const s = document.createElement('span');
      s.className = 'll-level';
      s.style.background = LEVEL_COLOURS[Math.max(0, Math.min(5, l - 1))];
      s.title = `${SENSORS[i]}: level ${l}`;
      s.textContent = String(l);
      ir.append(s);
    });
    line(d ? 'IR state it chose on ' : 'IR state ', ir, ' (front, front-left, left, back, right, front-right; 1 closest … 6 nothing within 25 cm)');
    if (d) {
      line(`action ${d.action_name} (wheels ${d.wheels[0].toFixed(1)}, ${d.wheels[1].toFixed(1)} rad/s) · ` +
        `${d.table} table · mode ${d.mode}`);
    } else {
      line('action: none yet (Play or Step)');
    }
    const b = st.batch;
    line(`step ${st.steps} · ${st.timeS.toFixed(1)} s driven · ${st.collisions} collision${st.collisions === 1 ? '' : 's'}` +
      (b ? ` · start ${Math.min(b.k + 1, b.n)} of ${b.n}` : '') + ` · ${st.trails.length} trajector${st.trails.length === 1 ? 'y' : 'ies'}`);
  }

  /** Draws now (after a visitor's action, so that what they read is what they did). */
  function redraw() {
    st.dirty = false;
    draw();
  }

  function frame() {
    try {
      if (st.playing) advance(Number($('ll-speed').value) || 1);
      // While playing, the readout is rewritten at most ten times a second (each rewrite
      // costs a layout pass); the trails every frame.
      const now = performance.now();
      if (st.dirty) {
        st.dirty = false;
        draw(!st.playing || now - st.readoutAt > 100);
      }
    } catch (e) {
      setPlaying(false);
      showError(String(e.message ?? e));
    }
    requestAnimationFrame(frame);
  }

  levelLegend($('ll-legend'), Array.from(pkg.level_edges()));

  $('ll-skill').addEventListener('change', () => {
    const skill = $('ll-skill').value;
    const name = DEFAULT_MAZE[skill] ?? st.mazeName;
    if (name !== st.mazeName) {
      $('ll-maze').value = name;
      load(name);
      return;
    }
    setPlaying(false);
    st.batch = null;
    try {
      st.view?.set_skill(skill);
    } catch (e) {
      showError(String(e.message ?? e));
      return;
    }
    placeDefault();
    redraw();
  });
  $('ll-maze').addEventListener('change', () => load($('ll-maze').value));
  $('ll-play').addEventListener('click', () => {
    if (!st.view) return;
    if (!st.view.placed()) placeDefault();
    // After the 48 starts, Play drives the last one on.
    if (st.batch && st.batch.k >= st.batch.n) st.batch = null;
    setPlaying(!st.playing);
    redraw();
  });
  $('ll-step').addEventListener('click', () => {
    setPlaying(false);
    if (st.batch && st.batch.k < st.batch.n) advance(1); else drive(1);
    redraw();
  });
  $('ll-starts').addEventListener('click', () => {
    runStarts();
    redraw();
  });
  $('ll-clear').addEventListener('click', () => {
    setPlaying(false);
    st.batch = null;
    st.trails = st.current ? [{ ...st.current, points: st.current.points.slice(-2) }] : [];
    st.current = st.trails[0] ?? null;
    redraw();
  });

  // Click to place; a drag sets the heading from where the button went down to where it
  // came up (without a drag: the heading field, degrees counter-clockwise from east).
  let down = null;
  const devicePoint = (ev) => {
    const rect = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    return [(ev.clientX - rect.left) * dpr, (ev.clientY - rect.top) * dpr];
  };
  canvas.addEventListener('pointerdown', (ev) => {
    if (!st.v || !st.maze) return;
    down = devicePoint(ev);
    canvas.setPointerCapture?.(ev.pointerId);
  });
  canvas.addEventListener('pointerup', (ev) => {
    if (!down || !st.v) return;
    const up = devicePoint(ev);
    const [x, y] = worldAt(st.v, down[0], down[1]);
    const dx = up[0] - down[0];
    const dy = up[1] - down[1];
    const dpr = window.devicePixelRatio || 1;
    let theta = (Number($('ll-heading').value) || 0) * Math.PI / 180;
    if (Math.hypot(dx, dy) > 8 * dpr) {
      theta = Math.atan2(-dy, dx);
      $('ll-heading').value = String(Math.round(theta * 180 / Math.PI));
    }
    down = null;
    setPlaying(false);
    st.batch = null;
    place([x, y, theta]);
    redraw();
  });

  window.addEventListener('resize', () => { st.dirty = true; });
  $('ll-maze').value = DEFAULT_MAZE[$('ll-skill').value];
  const first = load($('ll-maze').value);
  requestAnimationFrame(frame);
  return {
    /** Resolves once the first maze is loaded (or refused). */
    ready: first,
    /** The page (client) coordinates of the centre of cell (col, row) of the view's maze. */
    cellClient(col, row) {
      if (!st.v) return null;
      const rect = canvas.getBoundingClientRect();
      const dpr = window.devicePixelRatio || 1;
      return { x: rect.left + (st.v.cx(col) + st.v.cs / 2) / dpr, y: rect.top + (st.v.cy(row) + st.v.cs / 2) / dpr };
    },
    state: () => ({
      skill: $('ll-skill').value,
      maze: st.mazeName,
      loading: st.loading,
      placed: Boolean(st.view?.placed()),
      playing: st.playing,
      steps: st.steps,
      collisions: st.collisions,
      robot: st.sensed,
      decision: st.decision,
      batch: st.batch ? { ...st.batch, done: st.batch.k >= st.batch.n } : null,
      trails: st.trails.map((t) => ({ start: t.start, points: t.points.length / 2 })),
      readout: $('ll-readout').textContent,
      error: st.error,
    }),
  };
}
