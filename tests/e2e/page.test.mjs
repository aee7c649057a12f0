// page.test.mjs — browser tests of index.html in headless Chromium.
//
// Each test serves the repository on 127.0.0.1 (a free port, scripts/serve.mjs), opens
// the page in /usr/bin/chromium through playwright-core, and checks what a user would
// see, driving the page through its controls (clicks on buttons and on the maze) and
// reading the results through `window.hrlnav.state()`: no console error, tables
// loaded, training maze1 reaches the goal from every start, a city tour reaches every
// goal, an invalid edit is shown and keeps the old maze while a valid one retrains and
// tours, a blocked corridor on the route makes the robot reroute, the GridWorld
// learns (and refuses a bad α), the low levels are named in words a visitor knows, the
// status line stays next to the maze while the panel scrolls, and a training towards one
// goal drives around the blocked cells (and says so), a wrong route or episode count is
// refused before any training, Pause reads Resume while paused, a block clicked on the
// stretch the robot is driving is met there; then the visitor's page:
// each rough edge (B1–B14 of issue 17) reproduced, the layout's bounding boxes at four
// window sizes, learning drawn on the map, the words, the accessibility, the GridWorld's
// Step; the preset picked in the page reaches the training and the tour. A screenshot
// of most tests lands in target/e2e/<name>.png. Needs web/pkg
// (`make wasm`). Timings (ready, training speed, frames per second, page work per frame)
// are printed as `# benchmark:` lines, not asserted.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { startServer, REPO_ROOT } from '../../scripts/serve.mjs';
import { nativeCli, cliTrain } from './native-cli.mjs';

const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--disable-quic'];
const SHOTS = path.join(REPO_ROOT, 'target', 'e2e');

let server;
let browser;

before(async () => {
  assert.ok(fs.existsSync(path.join(REPO_ROOT, 'web', 'pkg', 'web.js')),
    'web/pkg/web.js is missing: build it with `make wasm` first');
  fs.mkdirSync(SHOTS, { recursive: true });
  server = await startServer({ root: REPO_ROOT, port: 0 });
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
});

after(async () => {
  await browser?.close();
  await server?.close();
});

/** Opens `query` on the served page; collects console errors and failed requests. */
async function open(query = '', viewport = { width: 1200, height: 1000 }) {
  const page = await browser.newPage({ viewport, deviceScaleFactor: 2 });
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()} (${m.location().url || 'no url'})`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  const t0 = Date.now();
  await page.goto(server.url + query, { waitUntil: 'load' });
  return { page, problems, t0 };
}

/** Waits for `hrlnav.ready`; returns `{ ok, value | error, ms }` instead of throwing. */
async function ready(page, t0 = Date.now()) {
  // Generous: on a shared two-core machine a load can take seconds; the time is reported.
  await page.waitForFunction(() => window.hrlnav !== undefined, null, { timeout: 180_000 });
  const r = await page.evaluate(() => window.hrlnav.ready.then(
    (value) => ({ ok: true, value }),
    (e) => ({ ok: false, error: String(e && e.message || e) })));
  return { ...r, ms: Date.now() - t0 };
}

const state = (page) => page.evaluate(() => window.hrlnav.state());

/** Clicks the centre of maze cell (col, row) on the canvas. */
async function clickCell(page, col, row) {
  const p = await page.evaluate(([c, r]) => window.hrlnav.cellClient(c, r), [col, row]);
  await page.mouse.click(p.x, p.y);
}

/** Counts canvas pixels that are not (near) white, reading the canvas's own pixels. */
function inkedPixels(page, id = 'world') {
  return page.evaluate((id) => {
    const c = document.getElementById(id);
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i + 3] > 0 && (data[i] < 240 || data[i + 1] < 240 || data[i + 2] < 240)) n++;
    }
    return { n, total: c.width * c.height, width: c.width, height: c.height };
  }, id);
}

function noProblems(problems) {
  assert.deepEqual(problems, [], `the page reported problems:\n${problems.join('\n')}`);
}

test('the page loads city with no console error, tables loaded (ready time reported)', async () => {
  const { page, problems, t0 } = await open();
  const r = await ready(page, t0);
  assert.ok(r.ok, `hrlnav.ready rejected: ${r.error}`);
  // A figure, not an assertion: on a shared machine it varies for reasons not the page's.
  console.log(`# benchmark: ready ${r.ms} ms after navigation (target ≤ 1000 ms on localhost)`);
  assert.equal(r.value.maze, 'city');
  assert.equal(r.value.tables.ok, true, `tables did not load: ${r.value.tables.error}`);
  const ink = await inkedPixels(page);
  assert.ok(ink.width >= 1000, `canvas not scaled by devicePixelRatio: ${ink.width}px wide`);
  assert.ok(ink.n > ink.total * 0.05, `canvas looks blank: ${ink.n} of ${ink.total} pixels inked`);
  const s = await state(page);
  assert.equal(s.readings.length, 6, 'no IR readings for the robot');
  for (const d of s.readings) assert.ok(d >= 0.04 - 1e-6 && d <= 0.30 + 1e-6, `IR reading out of range: ${d}`);
  for (const l of s.levels) assert.ok(l >= 1 && l <= 6, `IR level out of range: ${l}`);
  await page.screenshot({ path: path.join(SHOTS, 'city-ready.png'), fullPage: true });
  noProblems(problems);
  await page.close();
});

test('a missing or corrupt low-level table is reported, and the page still works', async () => {
  for (const [name, fulfil] of [['missing', { status: 404, body: 'not found' }], ['corrupt', { status: 200, body: 'not a table' }]]) {
    const page = await browser.newPage({ viewport: { width: 1200, height: 1000 }, deviceScaleFactor: 2 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.route('**/web/tables/left.table', (route) => route.fulfill(fulfil));
    await page.goto(server.url + '?maze=maze1');
    const r = await ready(page);
    assert.ok(r.ok, `${name} table: the page did not get ready: ${r.error}`);
    assert.equal(r.value.tables.ok, false, `${name} table: reported as loaded`);
    const shown = await page.locator('#tables.error').textContent();
    assert.match(shown, /tables unavailable/, `${name} table: no message in the page`);
    assert.match(shown, name === 'missing' ? /404/ : /corrupt|left/);
    assert.equal(await page.locator('#low-level option[value=sim]').isDisabled(), true);
    const rep = await page.evaluate(() => window.hrlnav.train({ episodes: 300 }));
    assert.ok(rep.greedy.every((g) => g.reached), `${name} table: the corridor-time model no longer trains`);
    await page.screenshot({ path: path.join(SHOTS, `table-${name}.png`) });
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
    await page.close();
  }
});

test('a missing maze is reported in the page, not silently', async () => {
  const { page, problems } = await open('?maze=no-such-maze');
  const r = await ready(page);
  assert.equal(r.ok, false, 'hrlnav.ready resolved for a maze that does not exist');
  assert.match(r.error, /mazes\/no-such-maze\.json/);
  const shown = await page.locator('#status.error').textContent();
  assert.match(shown, /no-such-maze/);
  await page.screenshot({ path: path.join(SHOTS, 'missing-maze.png') });
  const unexpected = problems.filter((p) => !/no-such-maze/.test(p) && !/404/.test(p));
  assert.deepEqual(unexpected, [], `unexpected problems:\n${unexpected.join('\n')}`);
  await page.close();
});

test('training maze1 through the UI reaches the goal from every start', async () => {
  const { page, problems } = await open('?maze=maze1');
  assert.ok((await ready(page)).ok);
  await page.fill('#train-episodes', '300');
  await page.fill('#train-seed', '1');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null, null, { timeout: 120_000 });
  const s = await state(page);
  assert.equal(s.trained.episodes, 300);
  assert.ok(s.trained.greedy.length >= 4, `only ${s.trained.greedy.length} greedy runs`);
  for (const g of s.trained.greedy) assert.ok(g.reached, `greedy run from ${g.start} did not reach: ${g.path.join(' ')}`);
  const text = await page.locator('#train-result').textContent();
  assert.match(text, /Greedy runs/);
  const bars = await inkedPixels(page, 'chart-visits');
  assert.ok(bars.n > bars.total * 0.01, 'the visits histogram is blank');
  await page.screenshot({ path: path.join(SHOTS, 'maze1-trained.png'), fullPage: true });
  noProblems(problems);
  await page.close();
});

test('the page trains maze2 like the native CLI: same runs with either low level, and their speed', async () => {
  const { page, problems } = await open('?maze=maze2');
  assert.ok((await ready(page)).ok);
  const cli = nativeCli();
  assert.ok(cli, 'no native hrlnav binary to compare with');
  // The corridor-time model: the thesis's 500 episodes of maze 2 give the same run on both
  // sides (asserted below). Its speed is measured on 5 000 episodes, best of 5 on both
  // sides: 500 take under a millisecond, which the page's timer (performance.now(),
  // coarsened to 0.1 ms in a page that is not cross-origin isolated) cannot resolve.
  const r = await page.evaluate(() => window.hrlnav.train({ episodes: 500, seed: 7, lowLevel: 'topo' }));
  const n = cliTrain(cli, ['--episodes', '500', '--seed', '7', '--low-level', 'topo']);
  const long = ['--episodes', '5000', '--seed', '7', '--low-level', 'topo'];
  const pageS = [];
  const nativeS = [];
  for (let i = 0; i < 5; i++) {
    pageS.push((await page.evaluate(() => window.hrlnav.train({ episodes: 5000, seed: 7, lowLevel: 'topo' }))).train_wall_s);
    nativeS.push(cliTrain(cli, long).train_wall_s);
  }
  const best = Math.min(...pageS);
  const nbest = Math.min(...nativeS);
  // The same work on both sides (seed 7, the same episodes): the ratio of training times
  // is the ratio of training rates.
  console.log(`# benchmark: topo, maze2, 5000 episodes: page ${(best * 1000).toFixed(1)} ms, native ${(nbest * 1000).toFixed(1)} ms ` +
    `(best of 5): the page at ${(nbest / best * 100).toFixed(0)} % of native speed (target ≥ 80 %)`);
  assert.equal(r.episodes, 500);
  assert.ok(r.greedy.every((g) => g.reached), 'a greedy run failed in the page');
  assert.deepEqual(r.greedy.map((g) => g.path), n.greedy.map((g) => g.path), 'greedy paths differ from the CLI');
  assert.deepEqual(r.steps_per_episode, n.steps_per_episode, 'per-episode steps differ from the CLI');
  assert.deepEqual(Object.keys(r).sort(), Object.keys(n).sort(), 'the report fields differ from the CLI');
  // A loose bar: it guards against a gross regression (a debug build, a copy per
  // decision) without flaking under the shared machine's load; the figure is printed.
  assert.ok(nbest / best > 0.25, `the page trains at ${(nbest / best * 100).toFixed(0)} % of native speed`);

  // The simulated E-puck (the CLI's default low level): the same physics, noise and
  // slip draws in wasm as natively, so the very same episodes.
  // Best of 5 on each side, as for the corridor-time model: one run of either swings by
  // a fifth or more on this shared machine. The page's first run is printed too: V8
  // starts wasm on its baseline compiler and moves hot functions to the optimising one
  // while they run, so the first training a visitor starts is the slowest.
  const simArgs = ['--episodes', '500', '--seed', '7', '--low-level', 'sim'];
  const pageRuns = [];
  const nativeRuns = [];
  for (let i = 0; i < 5; i++) {
    pageRuns.push(await page.evaluate(() => window.hrlnav.train({ episodes: 500, seed: 7, lowLevel: 'sim' })));
    nativeRuns.push(cliTrain(cli, simArgs));
  }
  const rs = pageRuns[0];
  const ns = nativeRuns[0];
  const pageBest = Math.min(...pageRuns.map((r) => r.train_wall_s));
  const nativeBest = Math.min(...nativeRuns.map((r) => r.train_wall_s));
  const simSteps = rs.time_per_episode_s.reduce((a, b) => a + b, 0) / 0.064;
  console.log(`# benchmark: sim, maze2, 500 episodes (${Math.round(simSteps)} control steps), best of 5: page ${pageBest.toFixed(3)} s ` +
    `(${Math.round(simSteps / pageBest)} steps/s; first run ${rs.train_wall_s.toFixed(3)} s), native ${nativeBest.toFixed(3)} s ` +
    `(${Math.round(simSteps / nativeBest)} steps/s): the page at ${(nativeBest / pageBest * 100).toFixed(0)} % of native speed (target ≥ 80 %)`);
  for (const r of pageRuns.slice(1)) assert.deepEqual(r.time_per_episode_s, rs.time_per_episode_s, 'sim: a repeated page run differs');
  assert.equal(rs.low_level, 'sim');
  assert.deepEqual(rs.steps_per_episode, ns.steps_per_episode, 'sim: per-episode steps differ from the CLI');
  assert.deepEqual(rs.time_per_episode_s, ns.time_per_episode_s, 'sim: per-episode simulated times differ from the CLI');
  assert.deepEqual(rs.greedy.map((g) => g.path), ns.greedy.map((g) => g.path), 'sim: greedy paths differ from the CLI');
  noProblems(problems);
  await page.close();
});

test('the simulated E-puck with the pretrained tables drives in the page', async () => {
  const { page, problems } = await open('?maze=maze1');
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'sim');
  await page.fill('#train-episodes', '50');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null, null, { timeout: 120_000 });
  const r = await page.evaluate(() => window.hrlnav.train({ episodes: 50, seed: 1, lowLevel: 'sim' }));
  assert.equal(r.low_level, 'sim');
  assert.equal(r.episodes, 50);
  assert.ok(r.time_per_episode_s.every((t) => t > 0), 'an episode took no simulated time');
  // Driven, not modelled: the simulator's times are not the corridor-time model's round numbers.
  const topo = await page.evaluate(() => window.hrlnav.train({ episodes: 50, seed: 1, lowLevel: 'topo' }));
  assert.notDeepEqual(r.time_per_episode_s, topo.time_per_episode_s);
  await page.screenshot({ path: path.join(SHOTS, 'maze1-sim.png'), fullPage: false });
  noProblems(problems);
  await page.close();
});

test('the preset picked in the page (thesis) trains and tours as `hrlnav --preset thesis` does, and the reports name it', async () => {
  const { page, problems } = await open('?maze=maze2');
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  await page.selectOption('#preset', 'thesis');
  await page.fill('#train-episodes', '500');
  await page.fill('#train-seed', '7');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null, null, { timeout: 120_000 });
  const r = (await state(page)).trained.report;
  assert.equal(r.preset, 'thesis');
  const cli = nativeCli();
  assert.ok(cli, 'no native hrlnav binary to compare with');
  const n = cliTrain(cli, ['--episodes', '500', '--seed', '7', '--low-level', 'topo', '--preset', 'thesis']);
  assert.equal(n.preset, 'thesis');
  assert.deepEqual(r.config, n.config, 'the thesis preset\'s settings differ from the CLI\'s');
  assert.deepEqual(r.steps_per_episode, n.steps_per_episode, 'per-episode steps differ from the CLI');
  assert.deepEqual(r.greedy.map((g) => g.path), n.greedy.map((g) => g.path), 'greedy paths differ from the CLI');
  const ours = await page.evaluate(() => window.hrlnav.train({ episodes: 500, seed: 7, lowLevel: 'topo' }));
  assert.equal(ours.preset, 'ours');
  assert.notDeepEqual(ours.config, r.config, 'the two presets trained with the same settings');

  const c = await open();
  assert.ok((await ready(c.page)).ok);
  await c.page.selectOption('#low-level', 'topo');
  await c.page.selectOption('#preset', 'thesis');
  await c.page.fill('#tour-route', 'home,library,home');
  await c.page.selectOption('#tour-speed', '200');
  await c.page.click('#tour-play');
  await c.page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  const rep = (await state(c.page)).tour.report;
  assert.equal(rep.preset, 'thesis');
  assert.equal(rep.legs.length, 2);
  noProblems(problems);
  noProblems(c.problems);
  await page.close();
  await c.page.close();
});

test('a city tour through the UI reaches every goal', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  assert.equal(await page.inputValue('#tour-route'), 'home,library,gym,restaurant,home');
  await page.selectOption('#tour-speed', '200');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  const s = await state(page);
  const rep = s.tour.report;
  assert.equal(rep.legs.length, 4);
  for (const l of rep.legs) assert.ok(l.reached, `leg ${l.from} → ${l.to} not reached: ${l.note}`);
  assert.equal(rep.all_reached, true);
  const rows = await page.locator('#tour-table tbody tr').count();
  assert.equal(rows, 4, 'the result table should list four legs');
  await page.screenshot({ path: path.join(SHOTS, 'city-tour.png'), fullPage: true });
  noProblems(problems);
  await page.close();
});

test('maze1-tour and maze2-tour (a goal at each thesis start) can tour, every goal reached', async () => {
  for (const maze of ['maze1-tour', 'maze2-tour']) {
    const { page, problems } = await open(`?maze=${maze}`);
    assert.ok((await ready(page)).ok);
    assert.equal(await page.inputValue('#tour-route'), 'start1,start2,start3,start4,goal');
    assert.equal(await page.isDisabled('#tour-play'), false, `${maze}: Play tour is off`);
    await page.selectOption('#low-level', 'topo');
    await page.selectOption('#tour-speed', '200');
    await page.click('#tour-play');
    await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
    const rep = (await state(page)).tour.report;
    assert.equal(rep.legs.length, 4);
    for (const l of rep.legs) assert.ok(l.reached, `${maze}: leg ${l.from} → ${l.to} not reached: ${l.note}`);
    noProblems(problems);
    await page.close();
  }
});

/**
 * Records requestAnimationFrame timestamps in the page for `ms` milliseconds; returns the
 * frame rate's median and 5th percentile (from the frame-to-frame deltas), the share of
 * frames that took longer than 20 ms, and the frame count.
 */
async function frameRate(page, ms) {
  const d = await page.evaluate((ms) => new Promise((resolve) => {
    const deltas = [];
    let last = null;
    const t0 = performance.now();
    const tick = (now) => {
      if (last !== null) deltas.push(now - last);
      last = now;
      if (now - t0 < ms) requestAnimationFrame(tick); else resolve(deltas);
    };
    requestAnimationFrame(tick);
  }), ms);
  const fps = d.map((x) => 1000 / x).sort((a, b) => a - b);
  return {
    median: fps[Math.floor(fps.length / 2)], p5: fps[Math.floor(fps.length * 0.05)],
    slow: d.filter((x) => x > 20).length / d.length, frames: d.length,
  };
}

/** Keeps a copy of the canvas's pixels in the page (`window.__pixels`). */
const keepPixels = (page, id = 'world') => page.evaluate((id) => {
  const c = document.getElementById(id);
  window.__pixels = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
}, id);
/** Pixels whose colour now differs (beyond anti-aliasing noise) from the kept copy, and the total. */
const changedPixels = (page, id = 'world') => page.evaluate((id) => {
  const c = document.getElementById(id);
  const b = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const a = window.__pixels;
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 30) n++;
  }
  return { n, total: a.length / 4 };
}, id);
const twoFrames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

test('a 1× tour animates at 60 frames per second, drawn right by small repaints', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#tour-speed', '1');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour !== null, null, { timeout: 120_000 });
  await page.waitForTimeout(500);
  const a = await state(page);
  const t0 = Date.now();
  const f = await frameRate(page, 5000);
  const elapsed = (Date.now() - t0) / 1000;
  const b = await state(page);
  console.log(`# 1× tour, ${f.frames} frames in 5 s (requestAnimationFrame deltas, headless Chromium, software ` +
    `rendering): median ${f.median.toFixed(1)} frames/s, 5th percentile ${f.p5.toFixed(1)}, ` +
    `${(f.slow * 100).toFixed(1)} % of frames over 20 ms; ${b.frame_ms.toFixed(2)} ms of page work per frame`);
  const sim = b.tour.sim_time_s - a.tour.sim_time_s;
  assert.ok(Math.abs(sim - elapsed) < 0.35 * elapsed, `1× should advance ~${elapsed.toFixed(1)} simulated seconds, got ${sim}`);
  assert.ok(Math.hypot(b.pose[0] - a.pose[0], b.pose[1] - a.pose[1]) > 0.05, 'the robot did not move');
  // The frame rate and the page's work per frame are reported (the benchmark lines above),
  // not asserted: on a shared machine they vary for reasons not the page's. The target is
  // 60 frames/s and a few ms of page work per frame.
  console.log(`# benchmark: 1× tour median ${f.median.toFixed(1)} frames/s (target 60), page work ${b.frame_ms.toFixed(2)} ms per frame`);
  await page.screenshot({ path: path.join(SHOTS, 'city-tour-1x.png'), fullPage: false });
  // Frames repaint only what moved (the robot, the new trail): paused, the canvas must
  // equal a full redraw (a resize rebuilds every layer) but for anti-aliasing at joints.
  await page.selectOption('#tour-speed', '20');
  await page.waitForTimeout(1500);
  await page.click('#tour-pause');
  await twoFrames(page);
  await keepPixels(page);
  await page.evaluate(() => window.dispatchEvent(new Event('resize')));
  await twoFrames(page);
  const d = await changedPixels(page);
  assert.ok(d.n < d.total * 0.002, `${d.n} of ${d.total} pixels differ between the incremental drawing and a full redraw`);
  noProblems(problems);
  await page.close();
});

test('an invalid edit shows the error and keeps the maze; a valid edit retrains and tours', async () => {
  const { page, problems } = await open('?maze=maze1');
  assert.ok((await ready(page)).ok);
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null, null, { timeout: 120_000 });
  await page.check('input[name=mode][value=walls]');
  // Opening (col 2, row 2) makes a 2×2 block of open cells with (1,1), (2,1), (1,2): rule 4.
  await clickCell(page, 2, 2);
  const err = page.locator('#edit-error');
  await err.waitFor({ state: 'visible' });
  assert.match(await err.textContent(), /rule 4/);
  let s = await state(page);
  assert.equal(s.maze, 'maze1');
  assert.ok(s.draft_error, 'no draft error in the state');
  assert.ok(s.trained !== null, 'the invalid draft threw the learned high level away');
  await page.screenshot({ path: path.join(SHOTS, 'edit-invalid.png'), fullPage: false });
  const refused = await page.evaluate(() => window.hrlnav.loadMaze('{"name": "bad", "rows": ["#x#"]}').then(() => 'accepted', (e) => String(e.message)));
  assert.match(refused, /rule 2/);
  assert.equal((await state(page)).maze, 'maze1', 'loadMaze replaced the maze with an invalid one');
  await page.click('#edit-undo');
  await err.waitFor({ state: 'hidden' });
  // The undo restores a valid maze, which retrains (the simulated E-puck takes seconds).
  await page.waitForFunction(() => window.hrlnav.state().trained !== null && !window.hrlnav.state().busy, null, { timeout: 120_000 });
  // A valid edit: a second goal on the straight corridor cell (col 7, row 1).
  await page.check('input[name=mode][value=goals]');
  await page.fill('#goal-name', 'shop');
  await clickCell(page, 7, 1);
  await page.waitForFunction(() => window.hrlnav.state().trained !== null && !window.hrlnav.state().busy, null, { timeout: 120_000 });
  s = await state(page);
  assert.equal(s.draft_error, null, `the valid edit was refused: ${JSON.stringify(s.draft_error)}`);
  assert.ok(s.trained.greedy.every((g) => g.reached), 'retrained greedy runs fail after the edit');
  assert.equal(await page.inputValue('#tour-route'), 'goal,shop');
  await page.selectOption('#tour-speed', 'instant');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 120_000 });
  s = await state(page);
  assert.equal(s.tour.report.all_reached, true, `the tour on the edited maze failed: ${JSON.stringify(s.tour.report.legs)}`);
  await page.screenshot({ path: path.join(SHOTS, 'edit-valid-tour.png'), fullPage: false });
  noProblems(problems);
  await page.close();
});

test('mazes are picked, imported, exported and saved in the browser', async () => {
  const { page, problems } = await open('?maze=maze1');
  assert.ok((await ready(page)).ok);
  // Picker: any shipped file.
  await page.selectOption('#maze-select', 'file:tmaze');
  await page.waitForFunction(() => window.hrlnav.state().maze === 'tmaze');
  // Export: the current maze file.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#maze-export')]);
  const exported = JSON.parse(fs.readFileSync(await download.path(), 'utf8'));
  assert.equal(exported.name, 'tmaze');
  // Import: an invalid file is refused and the maze kept; a valid one replaces it.
  await page.setInputFiles('#maze-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"name":"bad","rows":["###","#.#","###","#x#"]}') });
  await page.waitForFunction(() => /bad\.json/.test(document.getElementById('status').textContent));
  assert.match(await page.locator('#status').textContent(), /rule 2/);
  assert.equal((await state(page)).maze, 'tmaze');
  const maze2 = fs.readFileSync(path.join(REPO_ROOT, 'mazes', 'maze2.json'));
  await page.setInputFiles('#maze-file', { name: 'maze2.json', mimeType: 'application/json', buffer: maze2 });
  await page.waitForFunction(() => window.hrlnav.state().maze === 'maze2');
  // Save in the browser, reload, pick it again.
  await page.click('#maze-save');
  await page.reload();
  assert.ok((await ready(page)).ok);
  assert.ok(await page.locator('#maze-select option[value="saved:maze2"]').count() === 1, 'the saved maze is not offered');
  await page.selectOption('#maze-select', 'saved:maze2');
  await page.waitForFunction(() => window.hrlnav.state().maze === 'maze2');
  await page.screenshot({ path: path.join(SHOTS, 'maze-saved.png'), fullPage: false });
  // The refused import logs the page's own error line; nothing else may go wrong.
  const unexpected = problems.filter((p) => !/bad\.json/.test(p));
  assert.deepEqual(unexpected, [], `unexpected problems:\n${unexpected.join('\n')}`);
  await page.close();
});

test('blocking a corridor of the route during a tour makes the robot reroute', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  // A junction cannot be blocked: refused in the page, nothing breaks.
  await clickCell(page, 1, 7);
  assert.match(await page.locator('#status').textContent(), /cannot block there.*rule 7/s);
  assert.deepEqual((await state(page)).blocked, []);
  // The corridor-time model keeps this test about the page (click, block, reroute, memory) and
  // fast; `hrlnav tour --maze mazes/city.json --block 1,5` checks the simulated E-puck.
  await page.selectOption('#low-level', 'topo');
  // Leg 1, home → library, drives north from home through (col 1, row 5).
  const free = await page.evaluate(() => window.hrlnav.tour({ lowLevel: 'topo' }));
  assert.ok(free.legs[0].path.includes('fr4') && free.legs[0].path.includes('fr1'), `unexpected first leg ${free.legs[0].path}`);
  await page.selectOption('#tour-speed', '5');
  await page.click('#tour-play');
  await clickCell(page, 1, 5); // block mode is the default
  assert.deepEqual((await state(page)).blocked, [[1, 5]]);
  await page.selectOption('#tour-speed', '50');
  await page.waitForFunction(() => (window.hrlnav.state().tour?.legs.length ?? 0) >= 1, null, { timeout: 180_000 });
  await page.screenshot({ path: path.join(SHOTS, 'city-blocked-reroute.png'), fullPage: false });
  await page.selectOption('#tour-speed', 'instant');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  const rep = (await state(page)).tour.report;
  const leg = rep.legs[0];
  assert.ok(leg.blocked_detections >= 1, `the block was not detected: ${JSON.stringify(leg)}`);
  assert.ok(leg.reached, `the robot did not reach the library around the block: ${leg.note}`);
  assert.notDeepEqual(leg.path, free.legs[0].path, 'the route did not change');
  assert.equal(rep.all_reached, true);
  // The oracle timed the map without the block clicked during the tour, and the row says so.
  assert.match(await page.locator('#tour-table tbody tr').first().textContent(), /oracle: without the blocks clicked during the tour/);
  // §4.4's blocked-door memory: kept per maze in localStorage (the `--memory FILE`
  // format), shown after a reload, and forgotten on request.
  const memory = (await state(page)).blocked_memory;
  assert.ok(memory.length >= 1, 'the detected block is not in the blocked-door memory');
  const saved = JSON.parse(await page.evaluate(() => localStorage.getItem('hrlnav.blocked-memory.city')));
  assert.equal(saved.format, 'hrlnav-blocked-memory');
  assert.deepEqual(saved.blocked, memory);
  await page.reload();
  assert.ok((await ready(page)).ok);
  assert.deepEqual((await state(page)).blocked_memory, memory, 'the memory did not survive a reload');
  assert.match(await page.locator('#memory').textContent(), new RegExp(`${memory[0].state} → ${memory[0].action}`));
  await page.click('#memory-clear');
  assert.deepEqual((await state(page)).blocked_memory, []);
  assert.equal(await page.evaluate(() => localStorage.getItem('hrlnav.blocked-memory.city')), null);
  noProblems(problems);
  await page.close();
});

test('the GridWorld view learns grid A', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  // α, γ, ε start at the thesis's values; a bad one is refused with a message naming it.
  const inputs = await page.evaluate(() => ['gw-alpha', 'gw-gamma', 'gw-epsilon'].map((id) => document.getElementById(id).value));
  assert.deepEqual(inputs, ['0.3', '0.99', '0.1']);
  await page.fill('#gw-alpha', '1.5');
  await page.click('#gw-run');
  const refused = await page.evaluate(() => window.hrlnav.gridworld());
  assert.equal(refused.running, false, 'a run started with α 1.5');
  assert.match(refused.error ?? '', /alpha must be a number in \(0, 1\], got 1\.5/);
  await page.fill('#gw-alpha', '0.3');
  await page.fill('#gw-gamma', '0.99');
  await page.selectOption('#gw-speed', '10000');
  await page.click('#gw-run');
  await page.waitForFunction(() => window.hrlnav.gridworld()?.done, null, { timeout: 180_000 });
  const g = await page.evaluate(() => window.hrlnav.gridworld());
  assert.equal(g.episodes, 500);
  assert.equal(g.evaluation.reached_all, true, 'the greedy policy does not reach the goal from every cell');
  const ink = await inkedPixels(page, 'gw-canvas');
  assert.ok(ink.n > ink.total * 0.2, 'the GridWorld canvas looks blank');
  await page.locator('.gridworld').screenshot({ path: path.join(SHOTS, 'gridworld-A.png') });
  noProblems(problems);
  await page.close();
});

test('the low levels are named for what they are, with no "stand-in" anywhere on the page', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  const options = await page.locator('#low-level option').allTextContents();
  assert.deepEqual(options.map((o) => o.trim()).sort(), ['corridor-time model (fast, no physics)', 'simulated E-puck + learned skills']);
  assert.equal(await page.locator('#low-level option[value=topo]').textContent(), 'corridor-time model (fast, no physics)');
  await page.selectOption('#low-level', 'topo');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null && !window.hrlnav.state().busy, null, { timeout: 120_000 });
  assert.match(await page.locator('#train-result').textContent(), /\(corridor-time model\)/);
  // Every text the page shows, tooltips included.
  const words = await page.evaluate(() => document.body.innerText + ' ' +
    Array.from(document.querySelectorAll('[title]')).map((e) => e.title).join(' '));
  assert.doesNotMatch(words, /stand-in|\btopo\b|topological/i, 'developer jargon on the page');
  noProblems(problems);
  await page.close();
});

test('the status line sits by the maze and stays in view (errors styled) while the panel scrolls', async () => {
  for (const viewport of [{ width: 1366, height: 768 }, { width: 1920, height: 1080 }]) {
    const { page, problems } = await open('', viewport);
    assert.ok((await ready(page)).ok);
    const boxes = () => page.evaluate(() => {
      const box = (el) => { const r = el.getBoundingClientRect(); return { top: r.top, bottom: r.bottom, left: r.left, right: r.right }; };
      return {
        status: box(document.getElementById('status')), canvas: box(document.getElementById('world')),
        stage: box(document.querySelector('.stage')), inStage: document.querySelector('.stage').contains(document.getElementById('status')),
        play: box(document.getElementById('tour-play')), vh: window.innerHeight,
      };
    });
    let b = await boxes();
    const tag = `${viewport.width}×${viewport.height}`;
    assert.ok(b.inStage, `${tag}: the status line is not in the maze's column`);
    assert.ok(b.status.bottom <= b.canvas.top + 1 && b.canvas.top - b.status.bottom < 40,
      `${tag}: the status line is not right above the canvas: ${JSON.stringify(b)}`);
    assert.ok(Math.abs(b.status.left - b.canvas.left) <= 2 && b.status.right > b.canvas.left + 0.5 * (b.canvas.right - b.canvas.left),
      `${tag}: the status line is not over the canvas: ${JSON.stringify(b)}`);
    assert.ok(b.status.top >= 0 && b.status.bottom <= b.vh, `${tag}: the status line is off screen on load`);
    assert.ok(b.play.bottom <= b.vh, `${tag}: "Start here" points at Play tour, which is below the fold (${b.play.bottom} px of ${b.vh})`);
    // A refused click: an error, styled as one, next to the maze.
    await clickCell(page, 1, 7);
    const style = await page.evaluate(() => {
      const el = document.getElementById('status');
      return { cls: el.className, bg: getComputedStyle(el).backgroundColor };
    });
    assert.match(style.cls, /\berror\b/);
    assert.notEqual(style.bg, 'rgba(0, 0, 0, 0)', `${tag}: the error has no background`);
    // Scrolled down to the training charts: the maze and its status line are still in view.
    await page.evaluate(() => document.getElementById('chart-reward').scrollIntoView({ block: 'end' }));
    b = await boxes();
    assert.ok(b.status.top >= 0 && b.status.bottom <= b.vh, `${tag}: the status line scrolled away: ${JSON.stringify(b.status)}`);
    assert.ok(b.canvas.top >= 0 && b.canvas.bottom <= b.vh + 1, `${tag}: the maze does not fit the window while it sticks: ${JSON.stringify(b.canvas)} in ${b.vh}`);
    await page.screenshot({ path: path.join(SHOTS, `status-by-maze-${viewport.width}.png`) });
    noProblems(problems);
    await page.close();
  }
});

test('a training towards one goal drives around the clicked blocks and says so', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  await page.selectOption('#train-goal', 'library');
  await page.fill('#train-episodes', '500');
  // Open: home's way to the library runs north from junction 4 to junction 1 through (col 1, row 5).
  const free = await page.evaluate(() => window.hrlnav.train({ goal: 'library', episodes: 500, lowLevel: 'topo' }));
  const home = (r) => r.greedy.find((g) => g.start.startsWith('home')).path;
  const through = (p) => p.some((x, i) => x === 'fr4' && p[i + 1] === 'fr1');
  assert.ok(through(home(free)), `unexpected open route ${home(free).join(' ')}`);
  await clickCell(page, 1, 5);
  assert.deepEqual((await state(page)).blocked, [[1, 5]]);
  assert.match(await page.locator('#status').textContent(), /the next Train drives around/);
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null && !window.hrlnav.state().busy, null, { timeout: 120_000 });
  const s = await state(page);
  assert.deepEqual(s.trained.blocked, [[1, 5]], 'the training did not use the block');
  const path2 = s.trained.greedy.find((g) => g.start.startsWith('home')).path;
  assert.ok(!through(path2), `the greedy run still drives through the block: ${path2.join(' ')}`);
  assert.ok(s.trained.greedy.every((g) => g.reached), 'a greedy run fails around the block');
  assert.match(await page.locator('#status').textContent(), /trained with 1 blocked cell \(col 1, row 5\) as walls/);
  assert.match(await page.locator('#train-result').textContent(), /1 blocked cell \(col 1, row 5\) as walls/);
  // A tour's training leaves the block for the tour to find (as `hrlnav tour --block`), and says so.
  await page.selectOption('#tour-speed', 'instant');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  const t = await state(page);
  assert.deepEqual(t.trained.blocked, [], 'the tour trained with the block');
  assert.ok(t.tour.report.legs[0].blocked_detections >= 1, 'the tour did not find the block');
  // An edit of the maze keeps the blocks that are still on a straight corridor.
  await page.check('input[name=mode][value=goals]');
  await page.fill('#goal-name', 'shop');
  await clickCell(page, 1, 3);
  await page.waitForFunction(() => document.getElementById('train-goal').textContent.includes('shop'), null, { timeout: 10_000 });
  const e = await state(page);
  assert.equal(e.draft_error, null, `placing the goal was refused: ${JSON.stringify(e.draft_error)}`);
  assert.deepEqual(e.blocked, [[1, 5]], 'the edit dropped the block');
  await page.screenshot({ path: path.join(SHOTS, 'city-trained-with-block.png') });
  noProblems(problems);
  await page.close();
});

test('a wrong route or episode count is refused before any training, and a paused tour offers Resume', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  // An unknown goal: refused at once (not after the seconds of a tour's training).
  await page.fill('#tour-route', 'home,nowhere');
  await page.click('#tour-play');
  assert.match(await page.locator('#status.error').textContent(), /cannot tour "home,nowhere": .*no goal named "nowhere"/);
  let s = await state(page);
  assert.equal(s.trained, null, 'the page trained for a route it cannot tour');
  assert.equal(s.busy, null);
  // Episodes out of range: refused with the field's name, not silently replaced.
  for (const bad of ['-5', '0', '2.5']) {
    await page.fill('#train-episodes', bad);
    await page.click('#train-run');
    assert.match(await page.locator('#status.error').textContent(), /Episodes must be a whole number from 1 to 100000/);
    assert.equal((await state(page)).trained, null, `episodes ${bad} trained`);
  }
  // Pause reads Resume while the tour is paused (and is off while no tour is under way).
  assert.equal(await page.locator('#tour-pause').isDisabled(), true, 'Pause is on with no tour');
  await page.fill('#tour-route', 'home,library');
  await page.selectOption('#tour-speed', '1');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour !== null, null, { timeout: 120_000 });
  await page.click('#tour-pause');
  await page.waitForFunction(() => document.getElementById('tour-pause').textContent === 'Resume', null, { timeout: 2_000 });
  assert.equal((await state(page)).tour.paused, true);
  await page.click('#tour-pause');
  await page.waitForFunction(() => document.getElementById('tour-pause').textContent === 'Pause', null, { timeout: 2_000 });
  assert.equal((await state(page)).tour.paused, false);
  noProblems(problems);
  await page.close();
});

test('picking another maze during a training stops it cleanly, with no raw error', async () => {
  const { page, problems } = await open('?maze=maze2');
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'sim');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().busy === 'training', null, { timeout: 10_000 });
  await page.selectOption('#maze-select', 'file:maze1');
  await page.waitForFunction(() => window.hrlnav.state().busy === null, null, { timeout: 10_000 });
  const shown = await page.locator('#status').textContent();
  assert.match(shown, /training stopped: another maze was loaded/);
  assert.doesNotMatch(shown, /null pointer|rust/i);
  assert.equal(await page.locator('#status.error').count(), 0, 'a stopped training is shown as an error');
  // The new maze trains.
  await page.selectOption('#low-level', 'topo');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().trained !== null && !window.hrlnav.state().busy, null, { timeout: 120_000 });
  assert.equal((await state(page)).maze, 'maze1');
  noProblems(problems);
  await page.close();
});

// ---------------------------------------------------------------------------------------
// The visitor's page (issue 17): each rough edge B1–B14 reproduced, the layout's boxes at
// four window sizes, learning drawn on the map, the words, the accessibility.

/** Waits until a training is under way (the simulated E-puck on maze2: seconds long). */
async function slowTraining(page) {
  await page.selectOption('#low-level', 'sim');
  await page.fill('#train-episodes', '2000');
  await page.click('#train-run');
  await page.waitForFunction(() => window.hrlnav.state().busy === 'training', null, { timeout: 10_000 });
}

test('B1, B2, B14: during a training Play and Step are off, a maze click says why and the message stays; Stop ends it', async () => {
  const { page, problems } = await open('?maze=maze2');
  assert.ok((await ready(page)).ok);
  await slowTraining(page);
  assert.equal(await page.locator('#tour-play').isDisabled(), true, 'Play tour is on during a training');
  assert.equal(await page.locator('#tour-step').isDisabled(), true, 'Step is on during a training');
  await page.evaluate(() => { document.getElementById('tour-play').click(); document.getElementById('tour-step').click(); });
  await clickCell(page, 1, 3);
  const said = await page.locator('#status').textContent();
  assert.match(said, /click the maze again when it has finished/);
  await page.waitForTimeout(600);
  assert.equal(await page.locator('#status').textContent(), said, 'the message was overwritten while training');
  assert.match(await page.locator('#train-progress-text').textContent(), /of 2000 episodes/, 'no progress beside the bar');
  await page.click('#train-stop');
  await page.waitForFunction(() => window.hrlnav.state().busy === null, null, { timeout: 5_000 });
  assert.match(await page.locator('#status').textContent(), /training stopped: Stop pressed after \d+ of 2000 episodes/);
  assert.equal(await page.locator('#status.error').count(), 0, 'a stopped training is shown as an error');
  assert.equal(await page.locator('#train-run').isDisabled(), false, 'Train stays off after Stop');
  noProblems(problems);
  await page.close();
});

test('a block clicked on the stretch the robot is driving takes effect: it turns back before the cell', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  await page.selectOption('#tour-speed', '5');
  await page.click('#tour-play');
  // A decision from a door with a straight corridor cell at least 8 simulated seconds ahead.
  const doors = (await state(page)).doors.map((d) => d.label);
  await page.waitForFunction((doors) => {
    const seg = window.hrlnav.state().tour?.segment;
    return seg && doors.includes(seg.from) && seg.ahead.some(([, , t]) => t > seg.t + 8);
  }, doors, { timeout: 180_000 });
  await page.selectOption('#tour-speed', '1');
  const seg = (await state(page)).tour.segment;
  const n = (await state(page)).tour.decisions;
  const [col, row] = seg.ahead.find(([, , t]) => t > seg.t + 4);
  await clickCell(page, col, row);
  assert.deepEqual((await state(page)).blocked, [[col, row]]);
  assert.match(await page.locator('#status').textContent(), /on the stretch the robot is driving/);
  await page.selectOption('#tour-speed', '20');
  // Every frame until the decision after this one begins: the robot never stands in the
  // blocked cell, and the decision under way comes back blocked.
  const seen = await page.evaluate(([col, row, n]) => new Promise((resolve) => {
    const cell = 0.3;
    const rows = 16;
    let inside = null;
    let blocked = false;
    const t0 = performance.now();
    const tick = () => {
      const s = window.hrlnav.state();
      const p = s.pose;
      if (p && Math.floor(p[0] / cell) === col && rows - 1 - Math.floor(p[1] / cell) === row) inside = p;
      if (s.tour.decisions === n && s.tour.segment?.blocked) blocked = true;
      if (s.tour.decisions > n || s.tour.finished || performance.now() - t0 > 60_000) resolve({ inside, blocked });
      else requestAnimationFrame(tick);
    };
    tick();
  }), [col, row, n]);
  assert.equal(seen.inside, null, `the robot drove into the block at (${col}, ${row}): pose ${seen.inside}`);
  assert.ok(seen.blocked, 'the decision under way did not come back blocked');
  const log = await page.locator('#decision-log li.blocked').allTextContents();
  assert.ok(log.some((l) => /is blocked; the robot turns back/.test(l)), `no blocked decision in the log: ${log}`);
  await page.selectOption('#tour-speed', 'instant');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  const rep = (await state(page)).tour.report;
  assert.ok(rep.legs.some((l) => l.blocked_detections >= 1), 'no leg counts the block');
  assert.ok((await state(page)).blocked_memory.length >= 1, 'the block is not in the blocked-door memory');
  await page.screenshot({ path: path.join(SHOTS, 'city-block-on-the-stretch.png'), fullPage: false });
  noProblems(problems);
  await page.close();
});

test('B3: "found blocked" is said when the robot turns back at the block, not before', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  // Blocked at 5× while the robot is still south of junction 4 (before it decides to drive
  // north through the cell), then watched at 20×.
  await page.selectOption('#tour-speed', '5');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour !== null, null, { timeout: 120_000 });
  await clickCell(page, 1, 5);
  await page.selectOption('#tour-speed', '20');
  // The pose at the first frame that shows the message.
  const pose = await page.evaluate(() => new Promise((resolve) => {
    const t0 = performance.now();
    const tick = () => {
      if (/found the corridor blocked/.test(document.getElementById('status').textContent)) resolve(window.hrlnav.state().pose);
      else if (performance.now() - t0 > 30_000) resolve(null);
      else requestAnimationFrame(tick);
    };
    tick();
  }));
  assert.ok(pose, 'the block was never reported');
  const s = await page.evaluate(() => window.hrlnav.state());
  const cell = 0.3;
  const block = [1.5 * cell, (16 - 5 - 0.5) * cell];
  const d = Math.hypot(pose[0] - block[0], pose[1] - block[1]);
  assert.ok(d < 1.5 * cell, `reported ${d.toFixed(2)} m from the block (pose ${pose}); the robot was not there yet`);
  assert.ok(s.blocked_memory.length >= 1, 'the memory entry is not shown with the message');
  assert.match(await page.locator('#decision-log').textContent(), /blocked/);
  noProblems(problems);
  await page.close();
});

test('B5: Selected follows the maze: a rename can follow a rename, a new maze clears it', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.check('input[name=mode][value=goals]');
  await clickCell(page, 1, 10);
  assert.equal(await page.locator('#selected').textContent(), 'goal home');
  for (const to of ['house', 'hut']) {
    await page.fill('#goal-name', to);
    await page.click('#edit-rename');
    await page.waitForFunction((to) => Array.from(document.getElementById('train-goal').options).some((o) => o.value === to), to, { timeout: 5_000 });
    assert.equal(await page.locator('#selected').textContent(), `goal ${to}`);
  }
  await page.selectOption('#maze-select', 'file:maze1');
  await page.waitForFunction(() => window.hrlnav.state().maze === 'maze1');
  assert.equal(await page.locator('#selected').textContent(), 'none');
  assert.equal(await page.locator('#edit-rename').isDisabled(), true, 'Rename is on with nothing selected');
  assert.equal(await page.locator('#edit-delete').isDisabled(), true, 'Delete is on with nothing selected');
  noProblems(problems);
  await page.close();
});

test('B6, B7, B8: with an invalid draft, an import error shows, Save and Export refuse, the draft is drawn whole', async () => {
  const { page, problems } = await open('?maze=maze1');
  assert.ok((await ready(page)).ok);
  await page.check('input[name=mode][value=walls]');
  await clickCell(page, 2, 2); // rule 4: a 2×2 block of open cells
  await page.locator('#edit-error').waitFor({ state: 'visible' });
  // B8: the draft's new goal is drawn, and the robot.
  await page.check('input[name=mode][value=goals]');
  await page.fill('#goal-name', 'shop');
  await clickCell(page, 14, 8);
  assert.ok((await state(page)).draft_error, 'the draft became valid');
  assert.ok((await state(page)).pose, 'no robot drawn on the draft');
  await twoFrames(page);
  const px = await page.evaluate(() => {
    const p = window.hrlnav.cellClient(14, 8);
    const c = document.getElementById('world');
    const r = c.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    return Array.from(c.getContext('2d').getImageData(Math.round((p.x - r.left) * dpr), Math.round((p.y - r.top) * dpr), 1, 1).data);
  });
  assert.ok(px[0] > 200 && px[1] > 120 && px[1] < 200 && px[2] < 80, `the draft's goal is not drawn (pixel ${px})`);
  // B7: Save and Export refuse instead of saving the last valid maze.
  await page.click('#maze-save');
  assert.match(await page.locator('#status').textContent(), /cannot save while the edited maze is invalid/);
  assert.equal(await page.evaluate(() => localStorage.getItem('hrlnav.saved-mazes')), null, 'saved during an invalid draft');
  await page.click('#maze-export');
  assert.match(await page.locator('#status').textContent(), /cannot export while the edited maze is invalid/);
  // B6: an import error is visible although the draft's error was showing.
  await page.setInputFiles('#maze-file', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"name": "x", "rows": ["#x#"]}') });
  await page.waitForFunction(() => /broken\.json/.test(document.getElementById('status').textContent));
  assert.equal(await page.locator('#status').isVisible(), true, 'the import error is hidden');
  await page.screenshot({ path: path.join(SHOTS, 'draft-invalid-import.png') });
  noProblems(problems);
  await page.close();
});

test('B9: a route from a goal to itself is refused before any training', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  await page.fill('#tour-route', 'home,home');
  await page.click('#tour-play');
  assert.match(await page.locator('#status.error').textContent(), /cannot tour "home,home": .*from home to home/);
  assert.equal((await state(page)).trained, null, 'trained for a route it cannot tour');
  noProblems(problems);
  await page.close();
});

test('B11: the controls are off until the page is ready', async () => {
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  let release;
  const held = new Promise((r) => { release = r; });
  await page.route('**/web/pkg/web_bg.wasm', async (route) => { await held; await route.continue(); });
  await page.goto(server.url, { waitUntil: 'domcontentloaded' });
  await page.waitForFunction(() => window.hrlnav !== undefined);
  const off = await page.evaluate(() => ['tour-play', 'tour-step', 'train-run', 'maze-select', 'maze-import', 'maze-save', 'low-level']
    .filter((id) => !document.getElementById(id).disabled));
  assert.deepEqual(off, [], `on before the page was ready: ${off.join(', ')}`);
  release();
  assert.ok((await ready(page)).ok);
  assert.equal(await page.locator('#tour-play').isDisabled(), false, 'Play tour stays off once ready');
  await page.close();
});

test('B12, B13: Step shows the decision just taken; the corridor-time model draws no IR rays', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.selectOption('#low-level', 'topo');
  await page.click('#tour-step');
  await page.waitForFunction(() => window.hrlnav.state().tour?.decisions >= 1, null, { timeout: 120_000 });
  const log = page.locator('#decision-log li');
  assert.equal(await log.count(), 1, 'the decision taken by Step is not listed');
  assert.match(await log.first().textContent(), /^1\. \S+: \w+ → \S+ \(Q towards gym: \w+ -?\d+\.\d against \w+ -?\d/);
  await page.click('#tour-step');
  await page.waitForFunction(() => document.querySelectorAll('#decision-log li').length === 2, null, { timeout: 5_000 });
  await twoFrames(page);
  const s = await state(page);
  assert.equal(s.readings, null, 'IR readings drawn for the corridor-time model');
  assert.doesNotMatch(await page.locator('#readout').textContent(), /table|IR levels/, 'the readout names a table skill or IR levels');
  noProblems(problems);
  await page.close();
});

/** Bounding boxes of the elements the layout tests look at, in CSS pixels. */
const layoutBoxes = (page) => page.evaluate(() => {
  const box = (sel) => { const e = document.querySelector(sel); const r = e.getBoundingClientRect(); return { top: r.top, bottom: r.bottom, left: r.left, right: r.right, width: r.width }; };
  const clipped = ['#status', '#readout', '#train-result', '#tour-table', '.primary-bar', '#door-info', '.panel']
    .filter((sel) => { const e = document.querySelector(sel); return e.scrollWidth > e.clientWidth + 1; });
  // The readout's box is fixed on a wide window: its lines must fit in it.
  const r = document.getElementById('readout');
  if (r.scrollHeight > r.clientHeight + 1) clipped.push('#readout (lines cut off)');
  return {
    canvas: box('#world'), status: box('#status'), play: box('#tour-play'), panel: box('.panel'), progress: box('#train-progress'),
    vw: window.innerWidth, vh: window.innerHeight, pageWidth: document.documentElement.scrollWidth, clipped,
  };
});

test('B10 and the layout: maze, status and Play tour on load at 1366×768; one column below 1000 px; nothing clips', async () => {
  for (const viewport of [{ width: 1366, height: 768 }, { width: 1920, height: 1080 }, { width: 800, height: 1000 }, { width: 390, height: 844 }]) {
    const { page, problems } = await open('', viewport);
    assert.ok((await ready(page)).ok);
    const tag = `${viewport.width}×${viewport.height}`;
    const b = await layoutBoxes(page);
    assert.ok(b.pageWidth <= b.vw + 1, `${tag}: the page is ${b.pageWidth} px wide`);
    assert.deepEqual(b.clipped, [], `${tag}: clipped`);
    if (viewport.width >= 1000) {
      assert.ok(b.canvas.bottom <= b.vh + 1, `${tag}: the maze ends at ${b.canvas.bottom} px of ${b.vh}`);
      assert.ok(b.status.top >= 0 && b.status.bottom <= b.vh, `${tag}: the status line is off screen`);
      assert.ok(b.panel.left >= b.canvas.right, `${tag}: not two columns`);
    } else {
      assert.ok(b.panel.top >= b.canvas.bottom, `${tag}: the panel is not below the maze (one column)`);
      assert.ok(b.canvas.right <= b.vw + 1, `${tag}: the maze is wider than the window`);
    }
    // Play tour and its progress sit together, with the maze, on the first screen.
    assert.ok(b.play.bottom <= b.vh && b.canvas.top < b.vh, `${tag}: Play tour and the maze are not on screen together`);
    assert.ok(Math.abs(b.progress.top - b.play.top) < 80, `${tag}: the progress is not beside Play tour`);
    await page.selectOption('#low-level', 'topo');
    await page.selectOption('#tour-speed', 'instant');
    await page.click('#tour-play');
    await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
    await page.waitForTimeout(300);
    const a = await layoutBoxes(page);
    assert.deepEqual(a.clipped, [], `${tag}: clipped after a tour`);
    assert.ok(a.pageWidth <= a.vw + 1, `${tag}: the page is ${a.pageWidth} px wide after a tour`);
    await page.screenshot({ path: path.join(SHOTS, `layout-${viewport.width}x${viewport.height}.png`) });
    noProblems(problems);
    await page.close();
  }
});

test('learning shows on the map: doors tint and arrows appear while it trains; a door tells its Q values', async () => {
  const { page, problems } = await open('?maze=maze2');
  assert.ok((await ready(page)).ok);
  await keepPixels(page);
  await slowTraining(page);
  await page.waitForFunction(() => (window.hrlnav.state().busy === 'training') && document.getElementById('train-progress').value > 50, null, { timeout: 120_000 });
  const during = await changedPixels(page);
  assert.ok(during.n > during.total * 0.002, `the map did not change while training (${during.n} pixels)`);
  await page.click('#train-stop');
  await page.waitForFunction(() => window.hrlnav.state().busy === null);
  // Hover a door's label cell: its Q values and visits; its bar is pointed at.
  const { doors } = await state(page);
  const d = doors.find((x) => x.label.startsWith('fr')) ?? doors[0];
  const p = await page.evaluate(([c, r]) => window.hrlnav.cellClient(c, r), d.approach);
  await page.mouse.move(p.x, p.y);
  await page.waitForTimeout(300);
  const hovered = await page.evaluate(() => window.hrlnav.state().hover_door);
  assert.equal(hovered, d.label, `pointing at ${d.label}'s cell ${d.approach} (${p.x}, ${p.y}) names ${hovered}: ${await page.locator('#door-info').textContent()}`);
  assert.match(await page.locator('#door-info').textContent(), new RegExp(`door ${d.label} .*Q \\w+ -?\\d.*visits`));
  // And back: a bar of the visits chart names its door.
  await page.locator('#chart-visits').scrollIntoViewIfNeeded();
  const chart = await page.locator('#chart-visits').boundingBox();
  // Across the plot until a bar (not the gap between two junctions' groups) is under the pointer.
  let named = null;
  for (let f = 0.3; f < 0.9 && !named; f += 0.013) {
    await page.mouse.move(chart.x + chart.width * f, chart.y + chart.height * 0.6);
    named = await page.evaluate(() => window.hrlnav.state().hover_door);
  }
  assert.ok(named, 'no bar of the visits chart names its door');
  assert.match(await page.locator('#door-info').textContent(), new RegExp(`^door ${named} `));
  await page.screenshot({ path: path.join(SHOTS, 'maze2-learning.png') });
  noProblems(problems);
  await page.close();
});

test('the words: no thesis sections or CLI names outside the details; the map and charts are described', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  const words = await page.evaluate(() => {
    const clone = document.body.cloneNode(true);
    clone.querySelectorAll('details.thesis').forEach((e) => e.remove());
    return clone.innerText;
  });
  assert.doesNotMatch(words, /§|hrlnav (dynamic|tour|train)|--memory|ε 0\.3|supervisor|memorised paths/, 'thesis or CLI words in the visible text');
  for (const term of ['oracle', 'low level', 'planner', 'door']) assert.match(words, new RegExp(term, 'i'), `"${term}" is not explained`);
  // Accessibility: canvases are images with text, the click modes a fieldset, a named progress bar.
  const a11y = await page.evaluate(() => ({
    imgs: Array.from(document.querySelectorAll('canvas')).every((c) => c.getAttribute('role') === 'img' && c.getAttribute('aria-label')),
    legend: document.querySelector('fieldset.modes legend')?.textContent,
    progress: document.getElementById('train-progress').getAttribute('aria-label'),
    summary: document.getElementById('world-summary').textContent,
  }));
  assert.ok(a11y.imgs, 'a canvas without role="img" and a label');
  assert.match(a11y.legend ?? '', /Click on the maze/);
  assert.ok(a11y.progress);
  assert.match(a11y.summary, /Maze city, 21 by 16 cells/);
  await page.selectOption('#low-level', 'topo');
  await page.selectOption('#tour-speed', 'instant');
  await page.click('#tour-play');
  await page.waitForFunction(() => window.hrlnav.state().tour?.finished, null, { timeout: 180_000 });
  assert.match(await page.locator('#announce').textContent(), /tour done/);
  assert.match(await page.locator('#world-summary').textContent(), /Leg home to library reached/);
  assert.equal(await page.locator('#tour-table tbody tr td:first-child .swatch').count(), 4, 'leg colours are not swatches');
  // The keyboard cursor: focus the maze, move, Enter blocks the cell under it.
  await page.focus('#world');
  await page.keyboard.press('ArrowUp'); // home (1, 10) → (1, 9)
  await page.keyboard.press('Enter');
  assert.deepEqual((await state(page)).blocked, [[1, 9]]);
  noProblems(problems);
  await page.close();
});

test('the GridWorld can be watched: a Step moves once, values shade the cells', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  assert.equal(await page.inputValue('#gw-speed'), '10');
  await page.click('#gw-step');
  let g = await page.evaluate(() => window.hrlnav.gridworld());
  assert.equal(g.running, false);
  assert.equal(g.moves, 1, 'Step did not make exactly one move');
  await page.click('#gw-run');
  await page.waitForTimeout(1000);
  g = await page.evaluate(() => window.hrlnav.gridworld());
  assert.ok(!g.done, 'the default run finished within a second: too fast to watch');
  await page.locator('.gridworld').screenshot({ path: path.join(SHOTS, 'gridworld-values.png') });
  noProblems(problems);
  await page.close();
});

const lowlevel = (page) => page.evaluate(() => window.hrlnav.lowlevel());

/** Pixels of canvas `id` in a saturated colour (trails, rays, the robot; not the white floor,
 *  the grey walls or the black labels). */
const colouredPixels = (page, id) => page.evaluate((id) => {
  const c = document.getElementById(id);
  const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
  let n = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.max(data[i], data[i + 1], data[i + 2]) - Math.min(data[i], data[i + 1], data[i + 2]) > 60) n++;
  }
  return n;
}, id);

test('the low-level view: the 48 corridor starts of Fig. 3.11 are driven and superposed, with the IR state and the action', async () => {
  const { page, problems } = await open();
  assert.ok((await ready(page)).ok);
  await page.waitForFunction(() => window.hrlnav.lowlevel()?.maze === 'corridor' && window.hrlnav.lowlevel().placed, null, { timeout: 60_000 });
  await page.locator('#lowlevel').scrollIntoViewIfNeeded();
  let s = await lowlevel(page);
  assert.equal(s.skill, 'corridor');
  assert.equal(s.error, null);
  assert.equal(s.steps, 0);
  // Both IR legends (the view's and the readers' notes) show Table 3.2's six bands.
  for (const id of ['#ll-legend', '#ir-legend']) {
    assert.equal(await page.locator(`${id} .swatch`).count(), 6, `${id}: not six level swatches`);
    const text = await page.locator(id).textContent();
    for (const band of ['1: < 6 cm', '2: 6–10', '3: 10–15', '4: 15–20', '5: 20–25', '6: ≥ 25 cm']) {
      assert.ok(text.includes(band), `${id} lacks "${band}": ${text}`);
    }
  }
  // Step: one control step, its IR state and action in the readout.
  await page.click('#ll-step');
  s = await lowlevel(page);
  assert.equal(s.steps, 1, 'Step did not drive exactly one control step');
  const actions = ['F', 'LL', 'LR', 'ML', 'MR', 'L', 'R', 'HL', 'HR'];
  assert.ok(actions.includes(s.decision?.action_name), `no Table 3.3 action: ${JSON.stringify(s.decision)}`);
  assert.match(s.readout, /IR state it chose on \d{6} /);
  assert.match(s.readout, /action (F|LL|LR|ML|MR|L|R|HL|HR) \(wheels -?\d\.\d, -?\d\.\d rad\/s\) · forward table · mode corridor/);

  // The Fig. 3.11 starts, 120 control steps (7.7 s) each, 64 steps a frame.
  await page.fill('#ll-per-start', '120');
  await page.selectOption('#ll-speed', '64');
  await page.click('#ll-starts');
  await page.waitForFunction(() => window.hrlnav.lowlevel().batch?.k >= 8, null, { timeout: 120_000 });
  if ((await lowlevel(page)).playing) await page.click('#ll-play'); // pause (unless all 48 are done)
  s = await lowlevel(page);
  assert.equal(s.playing, false);
  const drawn = s.trails.filter((t) => t.start !== null && t.points > 120);
  assert.ok(new Set(drawn.map((t) => t.start)).size >= 8, `trails of fewer than 8 starts: ${JSON.stringify(s.trails)}`);
  assert.equal(s.batch.n, 48);
  assert.equal(s.decision.levels.length, 6);
  assert.ok(s.decision.levels.every((l) => l >= 1 && l <= 6), `levels ${s.decision.levels}`);
  assert.equal(s.robot.levels.length, 6);
  assert.equal(await page.locator('#ll-readout .ll-level').count(), 6, 'the readout does not show six IR levels');
  await page.locator('#lowlevel').screenshot({ path: path.join(SHOTS, 'lowlevel-fig-3-11.png') });
  // The trails are on the canvas: Clear (which keeps the robot) takes their colour away.
  const drawnPx = await colouredPixels(page, 'll-canvas');
  await page.click('#ll-clear');
  const clearedPx = await colouredPixels(page, 'll-canvas');
  console.log(`# low-level view: ${drawnPx} coloured pixels with the trails, ${clearedPx} once cleared`);
  assert.ok(drawnPx - clearedPx > 200, `the trails are not on the canvas: ${drawnPx} coloured pixels with them, ${clearedPx} without`);
  assert.equal((await lowlevel(page)).trails.length, 1);

  // Click to place (heading from the field), and a click on a wall refused with its reason.
  await page.fill('#ll-heading', '180');
  let p = await page.evaluate(() => window.hrlnav.lowlevelCellClient(3, 1));
  await page.mouse.click(p.x, p.y);
  s = await lowlevel(page);
  assert.equal(s.steps, 0);
  assert.equal(s.batch, null);
  assert.ok(Math.abs(s.robot.pose[0] - 1.05) < 0.01 && Math.abs(s.robot.pose[1] - 0.45) < 0.01, `placed at ${s.robot.pose}`);
  assert.ok(Math.abs(Math.cos(s.robot.pose[2]) + 1) < 1e-3, `heading ${s.robot.pose[2]}`);
  p = await page.evaluate(() => window.hrlnav.lowlevelCellClient(0, 0));
  await page.mouse.click(p.x, p.y);
  s = await lowlevel(page);
  assert.match(s.error ?? '', /not inside an open cell/);
  assert.ok(Math.abs(s.robot.pose[0] - 1.05) < 0.01, 'a refused placement moved the robot');

  // A door skill opens the T-junction and takes its table at the door.
  await page.selectOption('#ll-skill', 'door-left');
  await page.waitForFunction(() => window.hrlnav.lowlevel().maze === 'tmaze' && window.hrlnav.lowlevel().placed, null, { timeout: 60_000 });
  // Step by step, in the page, to the first decision the left table takes: played, the
  // view can drive through the door and on to the next corner between two reads on a
  // loaded machine.
  const decision = await page.evaluate(() => {
    for (let k = 0; k < 2000; k++) {
      document.getElementById('ll-step').click();
      const d = window.hrlnav.lowlevel().decision;
      if (d?.table === 'left') return { ...d, step: k + 1 };
    }
    return null;
  });
  assert.ok(decision, 'the left table never drove in 2000 steps');
  assert.equal(decision.mode, 'door left', `step ${decision.step}`);
  noProblems(problems);
  await page.close();
});
