// bench-page.mjs — the page's training speed against the native CLI's, for the same work
// (`make bench-page`; figures, not a test). Each round trains maze 2 once natively
// (`hrlnav train --json`, its `train_wall_s`) and once in the page (`window.hrlnav.train`,
// the page's own slices, the time inside wasm), one right after the other, so both see
// the shared machine in nearly the same state: on this two-core machine one run swings
// by a fifth or more with the load of its other tenants, and a ratio of single runs
// swings as much. Printed: every round, each side's best and median, the ratio of the
// bests and the median of the rounds' ratios (the steadier of the two under load).
//
//   node bench-page.mjs [--rounds N] [--episodes N] [--low-level sim|topo] [--seed S]
//
// Needs web/pkg (`make wasm`); the native CLI is $HRLNAV_BIN or target/release/hrlnav,
// built first.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';
import { startServer, REPO_ROOT } from '../../scripts/serve.mjs';
import { nativeCli, cliTrain } from './native-cli.mjs';

function fail(message) {
  console.error(`bench-page: ${message}`);
  process.exit(2);
}

let opts;
try {
  ({ values: opts } = parseArgs({
    options: {
      rounds: { type: 'string', default: '11' },
      episodes: { type: 'string', default: '500' },
      'low-level': { type: 'string', default: 'sim' },
      seed: { type: 'string', default: '7' },
    },
  }));
} catch (e) {
  fail(e.message);
}
const count = (name) => {
  const n = Number(opts[name]);
  if (!Number.isInteger(n) || n < 1) fail(`--${name} wants a whole number of at least 1, not "${opts[name]}"`);
  return n;
};
const rounds = count('rounds');
const episodes = count('episodes');
const seed = count('seed');
const lowLevel = opts['low-level'];
if (lowLevel !== 'sim' && lowLevel !== 'topo') fail(`--low-level wants sim or topo, not "${lowLevel}"`);

if (!fs.existsSync(path.join(REPO_ROOT, 'web', 'pkg', 'web.js'))) fail('web/pkg is missing: build it with `make wasm`');
const cli = nativeCli();
if (!cli) fail('the native CLI did not build: `cargo build --release -p cli`');

const nativeRun = () => cliTrain(cli, ['--episodes', String(episodes), '--seed', String(seed), '--low-level', lowLevel]).train_wall_s;

const server = await startServer({ root: REPO_ROOT, port: 0 });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'],
});
try {
  const page = await browser.newPage();
  await page.goto(`${server.url}?maze=maze2`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.hrlnav !== undefined, null, { timeout: 180_000 });
  await page.evaluate(() => window.hrlnav.ready);
  const pageRun = () => page.evaluate((a) => window.hrlnav.train(a), { episodes, seed, lowLevel }).then((r) => r.train_wall_s);

  console.log(`# ${lowLevel}, maze2, ${episodes} episodes, seed ${seed}: ${rounds} rounds, native then page; load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}`);
  const secs = (x) => (x < 0.1 ? `${(x * 1000).toFixed(2)} ms` : `${x.toFixed(3)} s`);
  const native = [];
  const inPage = [];
  for (let i = 0; i < rounds; i++) {
    native.push(nativeRun());
    inPage.push(await pageRun());
    console.log(`round ${String(i + 1).padStart(2)}: native ${secs(native[i])}, page ${secs(inPage[i])}, page at ${(native[i] / inPage[i] * 100).toFixed(0)} %`);
  }
  const sorted = (a) => [...a].sort((x, y) => x - y);
  const median = (a) => { const s = sorted(a); return s.length % 2 ? s[s.length >> 1] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2; };
  const pct = (x) => `${(x * 100).toFixed(1)} %`;
  console.log(`native: best ${secs(Math.min(...native))}, median ${secs(median(native))}`);
  console.log(`page:   best ${secs(Math.min(...inPage))}, median ${secs(median(inPage))} (first ${secs(inPage[0])})`);
  console.log(`the page at ${pct(Math.min(...native) / Math.min(...inPage))} of native speed (bests), ` +
    `${pct(median(native.map((n, i) => n / inPage[i])))} (median of the rounds); target ≥ 80 %; ` +
    `load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}`);
} finally {
  await browser.close();
  await server.close();
}
