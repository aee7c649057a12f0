// page.test.mjs — browser tests of index.html in headless Chromium (DESIGN §7).
//
// Each test serves the repository on 127.0.0.1 (a free port, scripts/serve.mjs), opens
// the page in /usr/bin/chromium through playwright-core, and checks what a user would
// see: no console error, `hrlnav.ready` resolves, the canvas has ink on it, and the robot
// moves. A screenshot of every page lands in target/e2e/<name>.png. Needs web/pkg
// (`make wasm`).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { startServer, REPO_ROOT } from '../../scripts/serve.mjs';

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
async function open(query = '') {
  const page = await browser.newPage({ viewport: { width: 900, height: 1000 }, deviceScaleFactor: 2 });
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()} (${m.location().url || 'no url'})`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(server.url + query, { waitUntil: 'load' });
  return { page, problems };
}

/** Waits for `hrlnav.ready`; returns `{ ok, value | error }` instead of throwing. */
async function ready(page) {
  await page.waitForFunction(() => window.hrlnav !== undefined, null, { timeout: 10_000 });
  return page.evaluate(() => window.hrlnav.ready.then(
    (value) => ({ ok: true, value }),
    (e) => ({ ok: false, error: String(e && e.message || e) })));
}

/** Counts canvas pixels that are not (near) white, reading the canvas's own pixels. */
function inkedPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('world');
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i + 3] > 0 && (data[i] < 240 || data[i + 1] < 240 || data[i + 2] < 240)) n++;
    }
    return { n, total: c.width * c.height, width: c.width, height: c.height };
  });
}

test('maze1 loads, draws, and the robot moves', async () => {
  const { page, problems } = await open();
  const r = await ready(page);
  assert.ok(r.ok, `hrlnav.ready rejected: ${r.error}`);
  assert.equal(r.value.maze, 'maze1');

  const ink = await inkedPixels(page);
  assert.ok(ink.width >= 1000, `canvas not scaled by devicePixelRatio: ${ink.width}px wide`);
  assert.ok(ink.n > ink.total * 0.01, `canvas looks blank: ${ink.n} of ${ink.total} pixels inked`);

  const a = await page.evaluate(() => window.hrlnav.state());
  await page.waitForTimeout(1000);
  const b = await page.evaluate(() => window.hrlnav.state());
  assert.ok(b.steps > a.steps, `no control steps in 1 s (${a.steps} → ${b.steps})`);
  assert.ok(b.time_s > a.time_s + 0.5, `simulated time barely moved: ${a.time_s} → ${b.time_s}`);
  const moved = Math.hypot(b.pose[0] - a.pose[0], b.pose[1] - a.pose[1]);
  assert.ok(moved > 0.005 || b.resets > a.resets, `robot did not move in 1 s: ${JSON.stringify([a.pose, b.pose])}`);
  assert.equal(b.readings.length, 6);
  for (const d of b.readings) assert.ok(d >= 0.04 - 1e-6 && d <= 0.30 + 1e-6, `IR reading out of range: ${d}`);

  await page.screenshot({ path: path.join(SHOTS, 'maze1.png'), fullPage: true });
  assert.deepEqual(problems, [], `the page reported problems:\n${problems.join('\n')}`);
  await page.close();
});

test('a missing maze is reported in the page, not silently', async () => {
  const { page, problems } = await open('?maze=no-such-maze');
  const r = await ready(page);
  assert.equal(r.ok, false, 'hrlnav.ready resolved for a maze that does not exist');
  assert.match(r.error, /mazes\/no-such-maze\.json/);
  const shown = await page.locator('#status.error').textContent();
  assert.match(shown, /no-such-maze/);
  await page.screenshot({ path: path.join(SHOTS, 'missing-maze.png') });
  // The 404 and the page's own error line are expected; nothing else.
  const unexpected = problems.filter((p) => !/no-such-maze/.test(p) && !/404/.test(p));
  assert.deepEqual(unexpected, [], `unexpected problems:\n${unexpected.join('\n')}`);
  await page.close();
});
