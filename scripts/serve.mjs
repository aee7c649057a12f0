// serve.mjs — a small static file server for the page (used by `make demo` and tests/e2e).
//
// Serves the repository root on 127.0.0.1 only, with the right MIME type for .wasm
// (application/wasm, needed by WebAssembly.instantiateStreaming) and .mjs/.js, no caching,
// and no access outside the root. Run directly: `node scripts/serve.mjs [port]` (default
// 8000, or $PORT; port 0 picks a free one). Import: `startServer({ root, port })` resolves
// to `{ server, url, close() }`.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.bin': 'application/octet-stream',
  '.tbl': 'application/octet-stream',
};

/** The repository root (this file lives in scripts/). */
export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

function send(res, status, text) {
  res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store' });
  res.end(text);
}

/** Start serving `root` on 127.0.0.1:`port`; resolves once listening. */
export function startServer({ root = REPO_ROOT, port = 8000, log = false } = {}) {
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(res, 405, 'method not allowed\n');
    let rel;
    try {
      rel = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      return send(res, 400, 'bad request\n');
    }
    let file = path.resolve(base, '.' + rel);
    if (file !== base && !file.startsWith(base + path.sep)) return send(res, 403, 'forbidden\n');
    fs.stat(file, (err, st) => {
      if (!err && st.isDirectory()) {
        file = path.join(file, 'index.html');
      }
      fs.stat(file, (err2, st2) => {
        if (err2 || !st2.isFile()) {
          if (log) console.log(`404 ${req.url}`);
          return send(res, 404, `not found: ${rel}\n`);
        }
        const type = MIME[path.extname(file).toLowerCase()] ?? 'application/octet-stream';
        res.writeHead(200, { 'Content-Type': type, 'Content-Length': st2.size, 'Cache-Control': 'no-store' });
        if (req.method === 'HEAD') return res.end();
        fs.createReadStream(file).on('error', () => res.destroy()).pipe(res);
        if (log) console.log(`200 ${req.url}`);
      });
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => {
      const { port: actual } = server.address();
      resolve({
        server,
        url: `http://127.0.0.1:${actual}/`,
        close: () => new Promise((done) => { server.closeAllConnections?.(); server.close(() => done()); }),
      });
    });
  });
}

if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) {
  const port = Number(process.argv[2] ?? process.env.PORT ?? 8000);
  startServer({ port }).then(
    ({ url }) => {
      console.log(`hrlnav: serving ${REPO_ROOT}`);
      console.log(`hrlnav: open ${url}   (Ctrl-C to stop)`);
    },
    (err) => {
      console.error(`hrlnav: cannot listen on 127.0.0.1:${port}: ${err.message}` +
        (err.code === 'EADDRINUSE' ? ` (try: make demo PORT=${port + 1})` : ''));
      process.exit(1);
    },
  );
  process.on('SIGINT', () => { console.log('\nhrlnav: stopped'); process.exit(0); });
}
