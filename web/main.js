// main.js — the page's entry point (a plain ES module, no bundler): boots the page. Loads
// the wasm package (web/pkg, built by `make wasm`), the maze (`?maze=<name>`, default city)
// and the pretrained low-level tables (web/tables) at once, makes the maze current, wires
// the controls, starts the animation loop and the GridWorld view, and installs
// `window.hrlnav` (api.js). What each part does lives in its module: state.js (the state),
// wasm.js (the wasm client), mazes.js (the maze in use), training.js, playback.js and
// tour.js (tours), render.js and frames.js (drawing), panels.js (text and charts),
// controls.js (inputs), gridworld.js (§2.1.3), lowlevel.js (ch. 3's skills).

import { app, SHIPPED } from './state.js';
import { loadWasm, fetchText, loadTables, robotGeometry } from './wasm.js';
import { $, showStatus, showTables, fillMazePicker, syncControls } from './panels.js';
import { loadMazeText } from './mazes.js';
import { wireControls } from './controls.js';
import { startFrames } from './frames.js';
import { levelLegend } from './draw.js';
import { setupGridWorld } from './gridworld.js';
import { setupLowLevel } from './lowlevel.js';
import { installApi, state } from './api.js';

/** The maze named in the address (`?maze=`), default city. */
function mazeParam() {
  const name = new URLSearchParams(location.search).get('maze') ?? 'city';
  if (!/^[A-Za-z0-9_-]{1,64}$/.test(name)) throw new Error(`maze name "${name}" is not [A-Za-z0-9_-]`);
  return name;
}

async function main() {
  const name = mazeParam();
  const [{ pkg, memory }, text, tables] = await Promise.all([loadWasm(), fetchText(`mazes/${name}.json`), loadTables()]);
  app.pkg = pkg;
  app.wasmMemory = memory;
  Object.assign(app, robotGeometry(pkg));
  app.tables = tables;
  showTables();
  levelLegend($('ir-legend'), Array.from(pkg.level_edges()));
  fillMazePicker(SHIPPED.includes(name) ? `file:${name}` : undefined);
  const res = loadMazeText(`mazes/${name}.json`, text);
  if (!res.ok) throw new Error(`the maze was refused: ${res.error}`);
  wireControls();
  app.ready = true;
  syncControls();
  startFrames();
  try {
    app.gw = setupGridWorld(pkg, memory);
  } catch (e) {
    $('gw-error').textContent = `GridWorld unavailable: ${e.message ?? e}`;
  }
  try {
    app.ll = setupLowLevel(pkg, tables, { angles: app.angles, radius: app.radius, mount: app.mount });
  } catch (e) {
    $('ll-error').textContent = `The low-level view is unavailable: ${e.message ?? e}`;
  }
  return state();
}

const ready = main().catch((e) => {
  showStatus(e.message ?? String(e), true);
  throw e;
});
ready.catch(() => {}); // the failure is shown in the page; awaiting `ready` still rejects
installApi(ready);
