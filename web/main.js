// main.js — the page's entry point (a plain ES module, no bundler).
//
// Loads the wasm package built by `make demo` (web/pkg), fetches a maze file
// (mazes/<name>.json, name from `?maze=`, default maze1), draws the walls, the E-puck, its
// heading and its six IR rays on a devicePixelRatio-aware canvas, and drives the robot with
// a constant wheel command in requestAnimationFrame, putting it back on the start after a
// collision. All numbers (walls, pose, readings, sensor angles, body radius) come from the
// Rust World; this file only draws. `window.hrlnav = { ready, state() }` lets tests wait
// for the page and look at it.

/** Constant wheel command (rad/s, left and right): straight ahead at a third of the limit. */
const ACTION = [2.0, 2.0];
/** Simulated seconds per real second. */
const SPEED = 1.0;
/** At most this many control steps per frame, so a slow frame never freezes the page. */
const MAX_STEPS_PER_FRAME = 20;

const statusEl = document.getElementById('status');
const canvas = document.getElementById('world');
const readout = document.getElementById('readout');

const live = { maze: null, frames: 0, steps: 0, resets: 0, error: null, world: null };

function state() {
  const w = live.world;
  return {
    maze: live.maze,
    error: live.error,
    frames: live.frames,
    steps: live.steps,
    resets: live.resets,
    pose: w ? Array.from(w.pose()) : null,
    readings: w ? Array.from(w.readings()) : null,
    time_s: w ? w.time_s() : 0,
    collisions: w ? w.collisions() : 0,
  };
}

function showError(message) {
  live.error = message;
  statusEl.textContent = message;
  statusEl.classList.add('error');
  console.error(`hrlnav: ${message}`);
}

function mazeName() {
  const name = new URLSearchParams(location.search).get('maze') ?? 'maze1';
  if (!/^[A-Za-z0-9_-]{1,64}$/.test(name)) throw new Error(`maze name "${name}" is not [A-Za-z0-9_-]`);
  return name;
}

async function loadWasm() {
  try {
    const pkg = await import('./pkg/web.js');
    await pkg.default();
    return pkg;
  } catch (e) {
    throw new Error(`could not load the wasm package web/pkg/web.js (run \`make demo\` to build it): ${e.message ?? e}`);
  }
}

async function loadMaze(name) {
  const url = `mazes/${name}.json`;
  let res;
  try {
    res = await fetch(url, { cache: 'no-store' });
  } catch (e) {
    throw new Error(`could not fetch ${url}: ${e.message ?? e}`);
  }
  if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
  return { url, text: await res.text() };
}

/** World → canvas transform for the current canvas size (device pixels; y flipped). */
function view(world) {
  const s = world.cell_size();
  const w = world.cols() * s;
  const h = world.rows() * s;
  const pad = 8 * (window.devicePixelRatio || 1);
  const scale = Math.min((canvas.width - 2 * pad) / w, (canvas.height - 2 * pad) / h);
  const ox = (canvas.width - w * scale) / 2;
  const oy = (canvas.height - h * scale) / 2;
  return { scale, x: (x) => ox + x * scale, y: (y) => oy + (h - y) * scale, ox, oy, s };
}

function fitCanvas(world) {
  canvas.style.aspectRatio = `${world.cols()} / ${world.rows()}`;
  const dpr = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  const w = Math.max(1, Math.round(rect.width * dpr));
  const h = Math.max(1, Math.round(rect.height * dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
}

function draw(world, walls, rays, radius) {
  const ctx = canvas.getContext('2d');
  const v = view(world);
  const dpr = window.devicePixelRatio || 1;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);

  // Solid cells.
  ctx.fillStyle = '#d9dde3';
  const cs = v.s * v.scale;
  for (let r = 0; r < world.rows(); r++) {
    for (let c = 0; c < world.cols(); c++) {
      if (world.is_solid(c, r)) ctx.fillRect(v.ox + c * cs, v.oy + r * cs, cs + 0.5, cs + 0.5);
    }
  }

  // Walls.
  ctx.strokeStyle = '#1d2a3a';
  ctx.lineWidth = 2 * dpr;
  ctx.lineCap = 'round';
  ctx.beginPath();
  for (let i = 0; i + 3 < walls.length; i += 4) {
    ctx.moveTo(v.x(walls[i]), v.y(walls[i + 1]));
    ctx.lineTo(v.x(walls[i + 2]), v.y(walls[i + 3]));
  }
  ctx.stroke();

  // Robot: IR rays, body, heading.
  const [x, y, theta] = world.pose();
  const readings = world.readings();
  ctx.strokeStyle = 'rgba(220, 40, 40, 0.8)';
  ctx.lineWidth = 1 * dpr;
  ctx.beginPath();
  for (let i = 0; i < rays.length; i++) {
    const a = theta + rays[i];
    ctx.moveTo(v.x(x), v.y(y));
    ctx.lineTo(v.x(x + readings[i] * Math.cos(a)), v.y(y + readings[i] * Math.sin(a)));
  }
  ctx.stroke();
  ctx.fillStyle = '#2f7d4a';
  ctx.beginPath();
  ctx.arc(v.x(x), v.y(y), radius * v.scale, 0, 2 * Math.PI);
  ctx.fill();
  ctx.strokeStyle = '#fff';
  ctx.lineWidth = 2 * dpr;
  ctx.beginPath();
  ctx.moveTo(v.x(x), v.y(y));
  ctx.lineTo(v.x(x + radius * Math.cos(theta)), v.y(y + radius * Math.sin(theta)));
  ctx.stroke();

  const cm = (m) => (m * 100).toFixed(1);
  readout.textContent =
    `t ${world.time_s().toFixed(2)} s   pose x ${cm(x)} cm  y ${cm(y)} cm  θ ${(theta * 180 / Math.PI).toFixed(1)}°` +
    `   collisions ${world.collisions()}   resets ${live.resets}\n` +
    `IR (cm, front, front-left, left, back, right, front-right): ${Array.from(readings, cm).join('  ')}`;
}

async function main() {
  const name = mazeName();
  live.maze = name;
  document.getElementById('maze-name').textContent = `mazes/${name}.json`;
  const [pkg, file] = await Promise.all([loadWasm(), loadMaze(name)]);
  let world;
  try {
    world = new pkg.World(file.url, file.text, 1n);
  } catch (e) {
    throw new Error(`the maze was refused: ${e.message ?? e}`);
  }
  live.world = world;
  const walls = world.walls();
  const rays = world.sensor_angles();
  const radius = world.body_radius();
  statusEl.textContent = `${file.url}: ${world.cols()}×${world.rows()} cells, ${walls.length / 4} wall segments, wheels (${ACTION.join(', ')}) rad/s`;

  fitCanvas(world);
  window.addEventListener('resize', () => fitCanvas(world));
  draw(world, walls, rays, radius);

  let t0 = null;
  let simOffset = world.time_s();
  const frame = (now) => {
    if (t0 === null) t0 = now;
    const target = simOffset + ((now - t0) / 1000) * SPEED;
    let n = 0;
    while (world.time_s() < target && n < MAX_STEPS_PER_FRAME) {
      live.steps++;
      n++;
      if (world.step(ACTION[0], ACTION[1])) {
        world.reset();
        live.resets++;
      }
    }
    if (n === MAX_STEPS_PER_FRAME) { // fell behind: don't try to catch up later
      t0 = now;
      simOffset = world.time_s();
    }
    live.frames++;
    draw(world, walls, rays, radius);
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
  return state();
}

const ready = main().catch((e) => {
  showError(e.message ?? String(e));
  throw e;
});
ready.catch(() => {}); // the failure is shown in the page; awaiting `ready` still rejects
window.hrlnav = { ready, state };
