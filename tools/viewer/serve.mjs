#!/usr/bin/env node
// A small static server for the morphkit viewer, on 127.0.0.1 only (node's built-in http).
//
//   node tools/viewer/serve.mjs [FILE] [--port P] [--no-open]
//
// It serves an explicit allow-list and nothing else (docs/viewer.md, "What the server serves"):
// - the viewer's pages and the files they need: tools/viewer/{index,babylon}.html, what those pages
//   reference, the modules their import maps lead to (found by following import/export specifiers
//   from the pages' scripts, at start-up) and the Draco decoder files the scripts load by URL;
// - FILE under /model/NAME and, for a .gltf, the files its JSON names in buffers[].uri and
//   images[].uri (not data: URIs), each only if it resolves (fs.realpath) inside FILE's folder and is
//   a regular file. A FIFO, device or directory is refused without being read.
// Every other path is 404 (no directory listings); a Host header other than 127.0.0.1:PORT or
// localhost:PORT is 403, so a DNS-rebinding page cannot read through it. Prints the URL and, unless
// --no-open, tries xdg-open. `morphkit view` runs this script. Ctrl-C stops it.
// As a module: startServer({ file, port, log, maxGltfJsonBytes }) -> { server, url, port, viewerUrl,
// addModel(file) (serve one more file under /model/; the tests show several), close() }.
import http from 'node:http';
import fs, { statSync, existsSync, realpathSync } from 'node:fs';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const DEFAULT_PORT = 8642;
// Largest .gltf whose JSON is read to find its side files, in bytes (a bigger one is still served,
// but its side files are not). The JSON of a .gltf with external buffers is small; 64 MiB leaves
// room for embedded data: URIs.
export const MAX_GLTF_JSON_BYTES = 64 << 20;

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream',
  '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg', '.webp': 'image/webp', '.ktx2': 'image/ktx2',
};

// ---------------------------------------------------------------------------------------------
// The viewer's assets: URL path -> absolute file, computed once from the pages themselves.

const VIEWER = path.join(ROOT, 'tools/viewer');
const PAGES = ['index.html', 'babylon.html'];
// Folders an asset may come from (after realpath): the viewer, the pinned engines and the needle
// KHR_animation_pointer plugin the three.js page registers (pointers to materials, lights, ...).
const ASSET_DIRS = ['tools/viewer', 'node_modules/three', 'node_modules/@babylonjs/core', 'node_modules/@babylonjs/loaders',
                    'node_modules/@needle-tools/three-animation-pointer'];
const ASSET_EXTS = new Set(['.html', '.js', '.mjs', '.css', '.wasm']);
// Loaded by URL at run time (not imported): the Draco decoders three's DRACOLoader (libs/draco/) and
// babylon.js (libs/draco/gltf/) point at, and KTX2Loader's Basis transcoder.
const FETCHED = ['', 'gltf/'].flatMap((d) => ['draco_decoder.js', 'draco_decoder.wasm', 'draco_wasm_wrapper.js']
  .map((f) => `node_modules/three/examples/jsm/libs/draco/${d}${f}`))
  // KTX2Loader's Basis Universal transcoder (libs/basis/), fetched by its worker.
  .concat(['basis_transcoder.js', 'basis_transcoder.wasm'].map((f) => `node_modules/three/examples/jsm/libs/basis/${f}`));
// import / export ... from / import(...) with a string literal. Over-matching (a specifier-like
// string in a comment) can only add an existing code file inside ASSET_DIRS.
const SPECIFIER = /(?:\bimport\s*(?:[\w*{}\s,$]+?\s*from\s*)?|\bexport\s*(?:\*(?:\s+as\s+[\w$]+)?|\{[^}]*\})\s*from\s*|\bimport\s*\(\s*)(['"])([^'"\n]+)\1/g;

function importMapOf(html) {
  const m = /<script type="importmap">([\s\S]*?)<\/script>/.exec(html);
  return m ? JSON.parse(m[1]).imports ?? {} : {};
}

// A specifier as the browser resolves it (relative, absolute path, or through the import map) -> file.
function resolveSpecifier(spec, fromFile, imports) {
  if (spec.startsWith('./') || spec.startsWith('../')) return path.resolve(path.dirname(fromFile), spec);
  let url = null;
  if (spec.startsWith('/')) url = spec;
  else for (const [key, target] of Object.entries(imports))
    if (key.endsWith('/') ? spec.startsWith(key) : spec === key) { url = target + spec.slice(key.length); break; }
  return url && url.startsWith('/') ? path.join(ROOT, url) : null;
}

const inside = (dir, p) => p.startsWith(dir + path.sep);

// The mount folder (a realpath) holding `file`, if it is an asset-like regular file inside one.
async function assetDir(file, dirs) {
  try {
    const real = await fs.promises.realpath(file);
    const dir = dirs.find((d) => inside(d, real));
    return dir && ASSET_EXTS.has(path.extname(real)) && (await fs.promises.stat(real)).isFile() ? dir : null;
  } catch {
    return null;
  }
}

// URL path ('/tools/viewer/viewer.js') -> { file, dir }: the pages, what they load, and what that
// imports, transitively. Files are read in parallel (about 1,100, mostly Babylon.js modules), once
// per process, while the server starts listening.
let assetList = null;
export function viewerAssets() {
  assetList ??= (async () => {
    const dirs = ASSET_DIRS.map((d) => { try { return realpathSync(path.join(ROOT, d)); } catch { return null; } }).filter(Boolean);
    const assets = new Map();
    const add = async (file) => {
      const url = '/' + path.relative(ROOT, file).split(path.sep).join('/');
      if (assets.has(url)) return false;
      assets.set(url, null);  // claimed: a module imported twice is read once
      const dir = await assetDir(file, dirs);
      if (dir) assets.set(url, { file, dir }); else assets.delete(url);
      return !!dir;
    };
    const walk = async (file, imports) => {
      if (!(await add(file)) || !/\.m?js$/.test(file)) return;
      const text = await fs.promises.readFile(file, 'utf8');
      const deps = [...text.matchAll(SPECIFIER)].map((m) => resolveSpecifier(m[2], file, imports)).filter(Boolean);
      // Loaded by URL beside the module (babylon.js: meshopt_global.js).
      const byUrl = [...text.matchAll(/new URL\(\s*(['"])(\.{0,2}\/?[\w./-]+)\1\s*,\s*import\.meta\.url\s*\)/g)]
        .map((m) => path.resolve(path.dirname(file), m[2]));
      await Promise.all([...deps.map((d) => walk(d, imports)), ...byUrl.map(add)]);
    };
    await Promise.all(PAGES.map(async (page) => {
      const file = path.join(VIEWER, page);
      const html = await fs.promises.readFile(file, 'utf8');
      const imports = importMapOf(html);
      await add(file);
      await Promise.all([...html.matchAll(/<(?:script|link)\b[^>]*\b(?:src|href)="([^"#?:]+)"/g)]
        .map((m) => walk(m[1].startsWith('/') ? path.join(ROOT, m[1]) : path.join(VIEWER, m[1]), imports)));
    }));
    await Promise.all(FETCHED.map((f) => add(path.join(ROOT, f))));
    return assets;
  })();
  return assetList;
}

// ---------------------------------------------------------------------------------------------
// Opening files without following them anywhere unexpected.

const { O_RDONLY, O_NONBLOCK, O_NOFOLLOW } = fs.constants;

// Why a path is refused, or null. `st` is an lstat/stat/fstat result.
const notRegular = (st) => (st.isFile() ? null : st.isDirectory() ? 'a directory' : st.isFIFO() ? 'a FIFO'
  : st.isCharacterDevice() || st.isBlockDevice() ? 'a device' : st.isSocket() ? 'a socket' : 'not a regular file');

// Opens `file` for reading if it is a regular file: stat first (a FIFO or device is never opened),
// then O_NONBLOCK (a FIFO swapped in after the stat cannot block the open) and fstat on the handle.
// With `dir` (a realpath), the file must also resolve inside it, and the opened file is checked
// again through /proc/self/fd, so a component swapped for a symlink in between is caught too.
// -> { fh, size } or { refused: reason } or { missing: true }.
async function openRegular(file, dir = null) {
  let real = file;
  try {
    if (dir) {
      real = await fs.promises.realpath(file);
      if (!inside(dir, real)) return { refused: `resolves outside the model's folder (${real})` };
    }
    const why = notRegular(await fs.promises.stat(real));
    if (why) return { refused: `is ${why}` };
  } catch (e) {
    return e.code === 'ENOENT' || e.code === 'ENOTDIR' ? { missing: true } : { refused: `cannot be read (${e.code ?? e.message})` };
  }
  let fh;
  try {
    fh = await fs.promises.open(real, O_RDONLY | O_NONBLOCK | (dir ? O_NOFOLLOW : 0));
    const st = await fh.stat();
    const why = notRegular(st);
    if (why) throw Object.assign(new Error(`is ${why}`), { refusal: true });
    if (dir && existsSync('/proc/self/fd')) {
      const opened = await fs.promises.readlink(`/proc/self/fd/${fh.fd}`);
      if (!inside(dir, opened)) throw Object.assign(new Error(`resolves outside the model's folder (${opened})`), { refusal: true });
    }
    return { fh, size: st.size };
  } catch (e) {
    await fh?.close();
    return { refused: e.refusal ? e.message : `cannot be read (${e.code ?? e.message})` };
  }
}

// Reads at most `limit` bytes of an open regular file; null when it is bigger.
async function readBounded(fh, size, limit) {
  if (size > limit) return null;
  const buf = Buffer.alloc(size);
  let n = 0;
  while (n < size) {
    const { bytesRead } = await fh.read(buf, n, size - n, n);
    if (bytesRead === 0) break;
    n += bytesRead;
  }
  return buf.subarray(0, n);
}

// ---------------------------------------------------------------------------------------------
// A .gltf's side files: the relative, non-data: URIs of buffers[] and images[], percent-decoded and
// normalised ('a/./b.bin' -> 'a/b.bin'). URIs that leave the folder lexically are dropped here; the
// rest are checked again against the file system (realpath) when requested.

export function sideFileNames(json) {
  const names = new Set();
  const uris = [...(Array.isArray(json?.buffers) ? json.buffers : []), ...(Array.isArray(json?.images) ? json.images : [])]
    .map((x) => x?.uri).filter((u) => typeof u === 'string');
  for (const uri of uris) {
    if (/^[a-z][a-z0-9+.-]*:/i.test(uri)) continue;  // data:, http:, file: ... : not a side file
    let rel;
    try { rel = decodeURIComponent(uri.split(/[?#]/)[0]); } catch { continue; }
    if (rel === '' || rel.includes('\0') || rel.includes('\\')) continue;
    rel = path.posix.normalize(rel);
    if (rel.startsWith('/') || rel === '..' || rel.startsWith('../')) continue;
    names.add(rel);
  }
  return names;
}

// ---------------------------------------------------------------------------------------------
// The server.

function send(res, code, text, headers = {}) {
  res.writeHead(code, { 'content-type': 'text/plain; charset=utf-8', 'cache-control': 'no-store',
                        'x-content-type-options': 'nosniff', ...headers });
  res.end(text);
}

function sendOpened(req, res, { fh, size }, file) {
  res.writeHead(200, {
    'content-type': TYPES[path.extname(file).toLowerCase()] ?? 'application/octet-stream',
    'content-length': size, 'cache-control': 'no-store',
    'x-content-type-options': 'nosniff', 'cross-origin-resource-policy': 'same-origin',
  });
  if (req.method === 'HEAD' || size === 0) { res.end(); fh.close().catch(() => {}); return; }
  fh.createReadStream({ start: 0, end: size - 1 }).on('error', () => res.destroy()).pipe(res);
}

const quote = (s) => JSON.stringify(s);

// Options: file (optional path), port (0 = any free port), log (one line per refusal),
// maxGltfJsonBytes (tests lower it). The host is always 127.0.0.1.
export async function startServer({ file = null, port = 0, log = (m) => console.error(`morphkit view: ${m}`),
                                    maxGltfJsonBytes = MAX_GLTF_JSON_BYTES } = {}) {
  const assets = viewerAssets();  // a promise, awaited with the listen below
  const models = new Map();  // NAME (as under /model/) -> { file, dir (realpath), gltf, cache }
  const addModel = (f) => {
    const abs = path.resolve(f);
    const name = path.basename(abs);
    const have = models.get(name);
    if (have && have.file !== abs) throw new Error(`${abs}: another file named ${name} is already served`);
    if (!have) models.set(name, { file: abs, dir: realpathSync(path.dirname(abs)), gltf: /\.gltf$/i.test(name), cache: null });
    return `/model/${encodeURIComponent(name)}`;
  };
  const first = file ? addModel(file) : null;
  let hosts = new Set();

  // The side-file names of a .gltf model, re-read when the file changes (a rebuild while the page is open).
  async function sideFiles(m) {
    const opened = await openRegular(m.file);
    if (!opened.fh) return new Set();
    try {
      const st = await opened.fh.stat();
      const key = `${st.dev}:${st.ino}:${st.size}:${st.mtimeMs}`;
      if (m.cache?.key === key) return m.cache.names;
      const bytes = await readBounded(opened.fh, opened.size, maxGltfJsonBytes);
      let names = new Set();
      if (!bytes) log(`${m.file}: larger than ${maxGltfJsonBytes} bytes; its side files are not served`);
      else {
        try { names = sideFileNames(JSON.parse(bytes.toString('utf8').replace(/^\uFEFF/, ''))); }
        catch (e) { log(`${m.file}: not JSON (${e.message}); its side files are not served`); }
      }
      m.cache = { key, names };
      return names;
    } finally {
      await opened.fh.close();
    }
  }

  async function serveModelPath(req, res, rel) {
    const m = models.get(rel);
    if (m) {
      const opened = await openRegular(m.file);
      if (opened.fh) return sendOpened(req, res, opened, m.file);
      if (opened.refused) log(`refused ${quote(rel)}: ${m.file} ${opened.refused}`);
      return send(res, opened.missing ? 404 : 403, opened.missing ? 'not found\n' : 'forbidden\n');
    }
    const want = path.posix.normalize(rel);
    for (const g of models.values()) {
      if (!g.gltf || !(await sideFiles(g)).has(want)) continue;
      const opened = await openRegular(path.join(g.dir, want), g.dir);
      if (opened.fh) return sendOpened(req, res, opened, want);
      if (opened.missing) continue;
      log(`refused ${quote(want)} (named by ${path.basename(g.file)}): it ${opened.refused}`);
      return send(res, 403, 'forbidden\n');
    }
    return send(res, 404, 'not found\n');
  }

  async function handle(req, res) {
    // DNS rebinding: a page on evil.example that re-resolves to 127.0.0.1 still sends its own Host.
    const host = String(req.headers.host ?? '').toLowerCase();
    if (!hosts.has(host)) {
      log(`refused a request with Host ${quote(req.headers.host ?? '(none)')}: only ${[...hosts].join(' or ')}`);
      return send(res, 403, 'forbidden: wrong Host header\n');
    }
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(res, 405, 'method not allowed\n', { allow: 'GET, HEAD' });
    let pathname;
    try { pathname = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname); } catch { return send(res, 400, 'bad url\n'); }
    if (['/', '/index.html', '/tools/viewer', '/tools/viewer/'].includes(pathname))
      return send(res, 302, '', { location: `/tools/viewer/index.html${first ? `?src=${encodeURIComponent(first)}` : ''}` });
    if (pathname === '/favicon.ico') return send(res, 204, '');
    const asset = (await assets).get(pathname);
    if (asset) {
      const opened = await openRegular(asset.file, asset.dir);
      return opened.fh ? sendOpened(req, res, opened, asset.file) : send(res, 404, 'not found\n');
    }
    if (pathname.startsWith('/model/')) return serveModelPath(req, res, pathname.slice('/model/'.length));
    return send(res, 404, 'not found\n');
  }

  // requireHostHeader: false, so a request without Host meets the same check (403) as a wrong one.
  const server = http.createServer({ requireHostHeader: false }, (req, res) => {
    handle(req, res).catch((e) => { log(`internal error on ${quote(req.url)}: ${e.stack ?? e}`); if (!res.headersSent) send(res, 500, 'internal error\n'); else res.destroy(); });
  });
  const listening = new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => {
      server.off('error', reject);
      const actual = server.address().port;
      hosts = new Set([`127.0.0.1:${actual}`, `localhost:${actual}`]);
      const url = `http://127.0.0.1:${actual}/`;
      resolve({
        server, port: actual, url, addModel,
        viewerUrl: `${url}tools/viewer/index.html${first ? `?src=${encodeURIComponent(first)}` : ''}`,
        close: () => new Promise((r) => { server.closeAllConnections?.(); server.close(() => r()); }),
      });
    });
  });
  // Ready (the URL printed) only once the asset list is known too.
  const [srv] = await Promise.all([listening, assets]);
  return srv;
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
    if (a === '--') {  // the file after it, even when its name starts with '-' (morphkit view passes it so)
      if (argv.length - i - 1 > 1 || (file !== null && argv.length - i - 1 === 1)) usage('only one FILE');
      if (argv.length - i - 1 === 1) file = argv[i + 1];
      break;
    }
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
