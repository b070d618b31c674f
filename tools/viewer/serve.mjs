#!/usr/bin/env node
// A small static server for the morphkit viewer, on 127.0.0.1 only (node's built-in http).
//
//   node tools/viewer/serve.mjs [FILE] [--port P] [--no-open]
//
// Serves the viewer page (/tools/viewer/), the pinned engines from node_modules (three, Babylon.js)
// and FILE under /model/ (a .gltf's side files too, from FILE's folder). Prints the URL and, unless
// --no-open, tries xdg-open. `morphkit view` runs this script. Ctrl-C stops it.
// As a module: startServer({ file, port }) -> { server, url, port, close() } (used by the tests).
import http from 'node:http';
import { createReadStream, statSync, existsSync } from 'node:fs';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const DEFAULT_PORT = 8642;

// URL prefix -> folder. Nothing outside these folders is ever served.
const MOUNTS = [
  ['/tools/viewer/', path.join(ROOT, 'tools/viewer')],
  ['/node_modules/three/', path.join(ROOT, 'node_modules/three')],
  ['/node_modules/@babylonjs/core/', path.join(ROOT, 'node_modules/@babylonjs/core')],
  ['/node_modules/@babylonjs/loaders/', path.join(ROOT, 'node_modules/@babylonjs/loaders')],
];

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.map': 'application/json',
  '.wasm': 'application/wasm', '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream', '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg',
  '.webp': 'image/webp', '.ktx2': 'image/ktx2', '.svg': 'image/svg+xml', '.md': 'text/plain; charset=utf-8',
};

// `rel` (URL-decoded, below a mount) inside `dir`, or null if it escapes it.
function inside(dir, rel) {
  const p = path.resolve(dir, '.' + path.posix.sep + rel);
  return p === dir || p.startsWith(dir + path.sep) ? p : null;
}

function send(res, code, text, headers = {}) {
  res.writeHead(code, { 'content-type': 'text/plain; charset=utf-8', 'cache-control': 'no-store', ...headers });
  res.end(text);
}

function sendFile(req, res, file) {
  let st;
  try { st = statSync(file); } catch { return send(res, 404, 'not found\n'); }
  if (st.isDirectory()) {
    const index = path.join(file, 'index.html');
    if (!req.url.split('?')[0].endsWith('/')) return send(res, 301, '', { location: req.url.split('?')[0] + '/' });
    if (!existsSync(index)) return send(res, 404, 'not found\n');
    return sendFile(req, res, index);
  }
  res.writeHead(200, {
    'content-type': TYPES[path.extname(file).toLowerCase()] ?? 'application/octet-stream',
    'content-length': st.size,
    'cache-control': 'no-store',
  });
  if (req.method === 'HEAD') return res.end();
  createReadStream(file).on('error', () => res.destroy()).pipe(res);
}

// Options: file (optional path), port (0 = any free port), host is always 127.0.0.1.
export function startServer({ file = null, port = 0 } = {}) {
  const model = file ? path.resolve(file) : null;
  const modelDir = model ? path.dirname(model) : null;
  const modelName = model ? path.basename(model) : null;
  const server = http.createServer((req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(res, 405, 'method not allowed\n');
    let pathname;
    try { pathname = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname); } catch { return send(res, 400, 'bad url\n'); }
    if (pathname === '/' || pathname === '/index.html') {
      const q = model ? `?src=${encodeURIComponent('/model/' + modelName)}` : '';
      return send(res, 302, '', { location: `/tools/viewer/index.html${q}` });
    }
    if (pathname === '/favicon.ico') return send(res, 204, '');
    if (model && pathname.startsWith('/model/')) {
      const p = inside(modelDir, pathname.slice('/model/'.length));
      return p ? sendFile(req, res, p) : send(res, 403, 'forbidden\n');
    }
    for (const [prefix, dir] of MOUNTS) {
      if (pathname.startsWith(prefix)) {
        const p = inside(dir, pathname.slice(prefix.length));
        return p ? sendFile(req, res, p) : send(res, 403, 'forbidden\n');
      }
    }
    return send(res, 404, 'not found\n');
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => {
      server.off('error', reject);
      const actual = server.address().port;
      const url = `http://127.0.0.1:${actual}/`;
      resolve({
        server, port: actual, url,
        viewerUrl: model ? `${url}tools/viewer/index.html?src=${encodeURIComponent('/model/' + modelName)}` : `${url}tools/viewer/index.html`,
        close: () => new Promise((r) => { server.closeAllConnections?.(); server.close(() => r()); }),
      });
    });
  });
}

function usage(msg) {
  if (msg) console.error(`morphkit view: error: ${msg}`);
  console.error('usage: morphkit view [FILE] [--port P] [--no-open]   (node tools/viewer/serve.mjs ...)');
  process.exit(2);
}

async function main() {
  const argv = process.argv.slice(2);
  let file = null, port = null, open = true;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--no-open') open = false;
    else if (a === '--port') port = argv[++i];
    else if (a.startsWith('--port=')) port = a.slice(7);
    else if (a === '-h' || a === '--help') { usage(); }
    else if (a.startsWith('-')) usage(`unknown option ${a}`);
    else if (file === null) file = a;
    else usage('only one FILE');
  }
  if (port !== null && !(/^\d+$/.test(port) && Number(port) <= 65535)) usage(`--port needs a number 0..65535, got "${port}"`);
  if (file !== null) {
    let st;
    try { st = statSync(file); } catch (e) { console.error(`morphkit view: error: ${file}: cannot read: ${e.code ?? e.message}`); process.exit(3); }
    if (!st.isFile()) { console.error(`morphkit view: error: ${file}: not a file`); process.exit(3); }
  }
  if (!existsSync(path.join(ROOT, 'node_modules/three/build/three.module.js'))) {
    console.error(`morphkit view: error: ${ROOT}/node_modules/three is missing; run tools/setup.sh (npm ci)`);
    process.exit(1);
  }
  let srv;
  try {
    srv = await startServer({ file, port: port === null ? DEFAULT_PORT : Number(port) });
  } catch (e) {
    if (e.code === 'EADDRINUSE' && port === null) srv = await startServer({ file, port: 0 }); // default taken: any port
    else { console.error(`morphkit view: error: cannot listen on 127.0.0.1:${port ?? DEFAULT_PORT}: ${e.code ?? e.message}`); process.exit(2); }
  }
  console.log(`morphkit view: serving ${file ?? '(no file)'} at ${srv.viewerUrl}`);
  console.log('morphkit view: press Ctrl-C to stop');
  if (open) {
    const child = spawn('xdg-open', [srv.viewerUrl], { stdio: 'ignore', detached: true });
    child.on('error', () => console.log('morphkit view: could not run xdg-open; open the URL above in a browser'));
    child.unref();
  }
  const stop = () => { srv.close().then(() => process.exit(0)); setTimeout(() => process.exit(0), 500).unref(); };
  process.on('SIGINT', stop);
  process.on('SIGTERM', stop);
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) main();
