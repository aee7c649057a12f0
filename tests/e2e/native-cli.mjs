// native-cli.mjs — the native CLI for the tests and benchmarks that compare the page with
// it (page.test.mjs, bench-page.mjs): one place that finds or builds the binary and runs
// `hrlnav train --json` on maze 2.

import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { REPO_ROOT } from '../../scripts/serve.mjs';

/**
 * The native CLI binary: $HRLNAV_BIN, or target/release/hrlnav, built here first
 * (`cargo build --release -p cli`, a no-op when it is up to date) so that it is the code
 * of this checkout. Null when the build left no binary.
 */
export function nativeCli() {
  if (process.env.HRLNAV_BIN && fs.existsSync(process.env.HRLNAV_BIN)) return process.env.HRLNAV_BIN;
  const f = path.join(REPO_ROOT, 'target', 'release', 'hrlnav');
  console.log('# building the native CLI for the comparison: cargo build --release -p cli');
  execFileSync('cargo', ['build', '--release', '--quiet', '-p', 'cli'], { cwd: REPO_ROOT, stdio: 'inherit' });
  return fs.existsSync(f) ? f : null;
}

/** Runs `hrlnav train --json` on maze2 (cwd: the repository, so `--skills` finds web/tables). */
export function cliTrain(cli, args) {
  return JSON.parse(execFileSync(cli, ['train', '--maze', 'mazes/maze2.json', '--json', ...args], { encoding: 'utf8', cwd: REPO_ROOT }));
}
