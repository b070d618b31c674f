// The viewer server (tools/viewer/serve.mjs) against hostile requests and hostile model folders:
// it serves the viewer's assets, the one model file and a .gltf's referenced side files inside the
// model's folder, nothing else; it refuses a wrong or missing Host header (DNS rebinding); a FIFO,
// a directory or a symlink out of the folder never stalls it or leaks a byte. Plain HTTP requests
// to servers started on free ports on 127.0.0.1, over a temporary folder.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import net from 'node:net';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync, readFileSync, symlinkSync, rmSync } from 'node:fs';
import path from 'node:path';
import { ROOT, BIN, HEAD, build, tempDir } from './lib.mjs';
import { startServer, sideFileNames, viewerAssets } from '../../tools/viewer/serve.mjs';

// Bytes that must never appear in an answer.
const SECRETS = ['root:x:0:0', 'SECRET_ENV_TOKEN', 'PRIVATE KEY', 'OUTSIDE_SECRET', 'LINKDIR_SECRET', '"devDependencies"'];
const base = tempDir('morphkit-viewer-server-');
const dir = path.join(base, 'model');   // the model's folder
const files = {};
const logs = [];
const servers = {};
const log = (m) => logs.push(m);

function mkfifo(p) {
  const r = spawnSync('mkfifo', [p]);
  assert.equal(r.status, 0, `mkfifo ${p}: ${r.stderr}`);
}

before(async () => {
  mkdirSync(path.join(dir, 'keys'), { recursive: true });
  mkdirSync(path.join(dir, 'sub'));
  mkdirSync(path.join(base, 'outside-dir'));
  writeFileSync(path.join(base, 'outside.bin'), 'OUTSIDE_SECRET bytes beside the model folder\n');
  writeFileSync(path.join(base, 'outside-dir', 'secret.bin'), 'LINKDIR_SECRET\n');
  writeFileSync(path.join(dir, '.env'), 'SECRET_ENV_TOKEN=hunter2\n');
  writeFileSync(path.join(dir, 'keys', 'id_rsa'), '-----BEGIN OPENSSH PRIVATE KEY-----\nAAAA\n');
  files.glb = path.join(dir, 'model.glb');
  writeFileSync(files.glb, Buffer.concat([Buffer.from('glTF'), Buffer.alloc(60, 7)]));
  files.bin = path.join(dir, 'scene.bin');
  writeFileSync(files.bin, Buffer.from(Array.from({ length: 256 }, (_, i) => i)));
  // A real PNG signature + IHDR start: served as bytes, never parsed.
  files.png = path.join(dir, 'tex a.png');
  writeFileSync(files.png, Buffer.from('89504e470d0a1a0a0000000d49484452000000010000000108060000001f15c489', 'hex'));
  files.inner = path.join(dir, 'sub', 'inner.png');
  writeFileSync(files.inner, Buffer.from('89504e470d0a1a0a', 'hex'));
  symlinkSync('/etc/passwd', path.join(dir, 'passwd'));
  symlinkSync('/etc/passwd', path.join(dir, 'passwd.png'));
  symlinkSync('../outside.bin', path.join(dir, 'link.bin'));
  symlinkSync('scene.bin', path.join(dir, 'alias.bin'));         // a link that stays inside: fine
  symlinkSync('../outside-dir', path.join(dir, 'linkdir'));      // a folder link out of the folder
  mkfifo(path.join(dir, 'fifo'));
  mkfifo(path.join(dir, 'pipe.bin'));
  files.gltf = path.join(dir, 'scene.gltf');
  writeFileSync(files.gltf, JSON.stringify({
    asset: { version: '2.0' },
    buffers: [{ uri: 'scene.bin', byteLength: 256 }, { uri: 'data:application/octet-stream;base64,AAAA', byteLength: 3 },
              { uri: 'link.bin' }, { uri: 'pipe.bin' }, { uri: 'alias.bin' }, { uri: '../outside.bin' },
              { uri: '%2e%2e/outside.bin' }, { uri: 'sub%2F..%2F..%2Foutside.bin' }, { uri: '/etc/passwd' },
              { uri: 'file:///etc/passwd' }, { uri: 'linkdir/secret.bin' }, { uri: 'missing.bin' }],
    images: [{ uri: 'tex%20a.png' }, { uri: './sub/inner.png' }, { uri: 'passwd.png' }, { uri: 'sub' }, { uri: 42 }, {}],
  }));
  files.badGltf = path.join(dir, 'bad.gltf');
  writeFileSync(files.badGltf, '{"buffers": [{"uri": "scene.bin"}');  // truncated JSON
  servers.glb = await startServer({ file: files.glb, port: 0, log });
  servers.gltf = await startServer({ file: files.gltf, port: 0, log });
  servers.bad = await startServer({ file: files.badGltf, port: 0, log });
  servers.small = await startServer({ file: files.gltf, port: 0, log, maxGltfJsonBytes: 64 });
  servers.fifo = await startServer({ file: path.join(dir, 'fifo'), port: 0, log });
});

after(async () => {
  await Promise.all(Object.values(servers).map((s) => s.close()));
  rmSync(base, { recursive: true, force: true });
});

// One request with the raw path as given (no client-side normalisation); host: undefined sends
// the right one, null sends none. Fails after 3 s: a stalled server is a failure, not a wait.
function get(srv, rawPath, { host, method = 'GET' } = {}) {
  return new Promise((resolve, reject) => {
    const headers = host === undefined ? { host: `127.0.0.1:${srv.port}` } : host === null ? {} : { host };
    const t0 = Date.now();
    const req = http.request({ host: '127.0.0.1', port: srv.port, path: rawPath, method, headers, setHost: false,
                               agent: false, timeout: 3000 }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks), ms: Date.now() - t0 }));
    });
    req.on('timeout', () => req.destroy(new Error(`${rawPath}: no answer within 3 s`)));
    req.on('error', reject);
    req.end();
  });
}

// A request written byte for byte on a socket (HTTP/1.0 without Host, absolute-form targets).
function raw(srv, text) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(srv.port, '127.0.0.1', () => sock.end(text));
    const chunks = [];
    sock.setTimeout(3000, () => sock.destroy(new Error('no answer within 3 s')));
    sock.on('data', (c) => chunks.push(c));
    sock.on('end', () => {
      const all = Buffer.concat(chunks).toString('latin1');
      resolve({ status: Number(/^HTTP\/1\.[01] (\d{3})/.exec(all)?.[1]), text: all });
    });
    sock.on('error', reject);
  });
}

function assertNoSecrets(r, label) {
  const text = r.body ? r.body.toString('latin1') : r.text;
  for (const s of SECRETS) assert.ok(!text.includes(s), `${label}: the answer contains ${JSON.stringify(s)}`);
}

function assertRefused(r, label, codes = [404]) {
  assert.ok(codes.includes(r.status), `${label}: status ${r.status}, expected ${codes.join(' or ')}`);
  assertNoSecrets(r, label);
}

test('the model file is served, byte for byte, and only under its own name', async () => {
  const r = await get(servers.glb, '/model/model.glb');
  assert.equal(r.status, 200);
  assert.ok(r.body.equals(readFileSync(files.glb)));
  assert.equal(r.headers['content-type'], 'model/gltf-binary');
  assert.equal(r.headers['x-content-type-options'], 'nosniff');
  const h = await get(servers.glb, '/model/model.glb', { method: 'HEAD' });
  assert.equal(h.status, 200);
  assert.equal(Number(h.headers['content-length']), readFileSync(files.glb).length);
  assert.equal(h.body.length, 0);
  // The other files of the folder are not served beside a .glb, not even a .gltf or a .bin.
  for (const p of ['/model/scene.gltf', '/model/scene.bin', '/model/tex%20a.png', '/model/MODEL.GLB', '/model/model.glb/'])
    assertRefused(await get(servers.glb, p), p);
  assert.equal((await get(servers.glb, '/model/model.glb', { method: 'POST' })).status, 405);
  // `/` sends the browser to the viewer with the model.
  const root = await get(servers.glb, '/');
  assert.equal(root.status, 302);
  assert.equal(root.headers.location, `/tools/viewer/index.html?src=${encodeURIComponent('/model/model.glb')}`);
});

test('dotfiles, keys, symlinks, traversal and absolute paths: 404, no byte of them', async () => {
  const paths = [
    '/model/.env', '/model/keys/id_rsa', '/model/keys/', '/model/passwd', '/model/passwd.png', '/model/link.bin',
    '/model/linkdir/secret.bin', '/model/alias.bin',
    '/model/../.env', '/model/../outside.bin', '/model/../../../../etc/passwd', '/../../../etc/passwd',
    '/model/%2e%2e/outside.bin', '/model/%2e%2e%2foutside.bin', '/model/%2E%2E%2F%2E%2E%2F%2E%2E%2Fetc%2Fpasswd',
    '/model/..%2f..%2f..%2f..%2fetc%2fpasswd', '/model/sub%2f..%2f..%2foutside.bin', '/model/%252e%252e%252foutside.bin',
    '/model/..\\..\\outside.bin', '/model/%5c..%5coutside.bin', '/model/model.glb%00.png', '/model/.%2eenv',
    '/etc/passwd', '//etc/passwd', '/model//etc/passwd', '/model/%2fetc%2fpasswd', '/model/' + encodeURIComponent(path.join(dir, '.env')),
    '/tools/viewer/../../package.json', '/tools/viewer/..%2f..%2fpackage.json', '/tools/viewer/%2e%2e/%2e%2e/package.json',
    '/package.json', '/.git/config', '/tools/viewer/serve.mjs', '/tools/viewer/glb.mjs', '/tools/cli/cmd_view.cpp',
    '/node_modules/three/package.json', '/node_modules/three/../../package.json', '/node_modules/.package-lock.json',
    '/node_modules/playwright-core/package.json', '/node_modules/three/examples/jsm/loaders/FBXLoader.js',
    '/node_modules/three/build/three.module.js/../../package.json', '/node_modules/three/build/three.module.js.map',
  ];
  for (const p of paths) assertRefused(await get(servers.glb, p), p, [400, 404]);
  // Absolute-form request targets name another host or a file path: still only the allow-list.
  for (const target of ['http://127.0.0.1/etc/passwd', 'file:///etc/passwd', `http://127.0.0.1:${servers.glb.port}/model/.env`]) {
    const r = await raw(servers.glb, `GET ${target} HTTP/1.1\r\nHost: 127.0.0.1:${servers.glb.port}\r\nConnection: close\r\n\r\n`);
    assertRefused(r, target, [400, 404]);
  }
});

test('directories are never listed', async () => {
  for (const [srv, p] of [[servers.glb, '/model/'], [servers.glb, '/model/sub/'], [servers.glb, '/model/sub'],
                          [servers.glb, '/node_modules/'], [servers.glb, '/node_modules/three/'],
                          [servers.glb, '/tools/'], [servers.gltf, '/model/sub'], [servers.gltf, '/model/sub/'],
                          [servers.gltf, '/model/'], [servers.gltf, '/model/linkdir/']]) {
    const r = await get(srv, p);
    assert.ok([403, 404].includes(r.status), `${p}: status ${r.status}`);
    for (const name of ['inner.png', 'id_rsa', 'model.glb', 'scene.bin', 'build', 'three.module.js', 'secret.bin'])
      assert.ok(!r.body.toString().includes(name), `${p}: the answer names ${name}: a listing`);
  }
  // /tools/viewer/ only redirects to the page.
  const r = await get(servers.glb, '/tools/viewer/');
  assert.equal(r.status, 302);
  assert.equal(r.body.length, 0);
});

test('a FIFO is refused at once, without blocking the server', async () => {
  // Beside a .glb it is simply not served; named by a .gltf it is refused (403); as the model itself too.
  const cases = [[servers.glb, '/model/fifo', [404]], [servers.glb, '/model/pipe.bin', [404]],
                 [servers.gltf, '/model/pipe.bin', [403]], [servers.fifo, '/model/fifo', [403]]];
  // All at once, then the server must still answer: nothing waits for a writer on the FIFO.
  const rs = await Promise.all(cases.map(([srv, p]) => get(srv, p)));
  rs.forEach((r, i) => assertRefused(r, cases[i][1], cases[i][2]));
  for (const r of rs) assert.ok(r.ms < 2000, `a FIFO request took ${r.ms} ms`);
  const ok = await get(servers.gltf, '/model/scene.bin');
  assert.equal(ok.status, 200);
  assert.ok(ok.body.equals(readFileSync(files.bin)));
  assert.equal((await get(servers.fifo, '/tools/viewer/index.html')).status, 200);
  assert.ok(logs.some((l) => /pipe\.bin.*is a FIFO/.test(l)), logs.join('\n'));
});

test('Host must be 127.0.0.1:PORT or localhost:PORT (DNS rebinding)', async () => {
  const srv = servers.glb;
  for (const host of [`127.0.0.1:${srv.port}`, `localhost:${srv.port}`]) {
    const r = await get(srv, '/model/model.glb', { host });
    assert.equal(r.status, 200, host);
    assert.ok(r.body.equals(readFileSync(files.glb)), host);
    assert.equal((await get(srv, '/tools/viewer/index.html', { host })).status, 200, host);
  }
  const glb = readFileSync(files.glb).toString('latin1');
  for (const host of [`evil.example:${srv.port}`, 'evil.example', '127.0.0.1', 'localhost', `127.0.0.1:${srv.port + 1}`,
                      `127.0.0.1.evil.example:${srv.port}`, `localhost:${srv.port}.evil.example`, `[::1]:${srv.port}`,
                      `0.0.0.0:${srv.port}`, `127.0.0.2:${srv.port}`, '']) {
    for (const p of ['/model/model.glb', '/tools/viewer/index.html']) {
      const r = await get(srv, p, { host });
      assert.equal(r.status, 403, `Host ${JSON.stringify(host)} ${p}: status ${r.status}`);
      assert.ok(!r.body.toString('latin1').includes(glb) && !r.body.includes('morphkit viewer'), `Host ${host}: content served`);
    }
  }
  // No Host at all: HTTP/1.1 (through node's client) and HTTP/1.0 (raw).
  const none = await get(srv, '/model/model.glb', { host: null });
  assert.equal(none.status, 403);
  assert.equal(none.body.includes('glTF'), false);
  const r10 = await raw(srv, 'GET /model/model.glb HTTP/1.0\r\n\r\n');
  assert.equal(r10.status, 403);
  assert.ok(!r10.text.includes('glTF'));
  // Host is checked before anything else: a wrong Host on a forbidden path says 403 too.
  assert.equal((await get(srv, '/model/.env', { host: `evil.example:${srv.port}` })).status, 403);
  assert.ok(logs.some((l) => l.includes('evil.example')), 'a refused Host is logged');
});

test('a .gltf: its referenced .bin and images are served, from inside its folder only', async () => {
  const srv = servers.gltf;
  const served = { '/model/scene.gltf': files.gltf, '/model/scene.bin': files.bin, '/model/tex%20a.png': files.png,
                   '/model/sub/inner.png': files.inner, '/model/./sub/inner.png': files.inner, '/model/alias.bin': files.bin };
  for (const [p, f] of Object.entries(served)) {
    const r = await get(srv, p);
    assert.equal(r.status, 200, `${p}: ${r.status}`);
    assert.ok(r.body.equals(readFileSync(f)), `${p}: bytes differ from ${f}`);
  }
  assert.equal((await get(srv, '/model/tex%20a.png')).headers['content-type'], 'image/png');
  // Named by the JSON but a link out of the folder, a link to /etc/passwd, a directory: 403.
  for (const p of ['/model/link.bin', '/model/passwd.png', '/model/sub', '/model/linkdir/secret.bin'])
    assertRefused(await get(srv, p), p, [403]);
  // Named by the JSON but outside lexically, or absolute, or a file: URI, or missing: never a path
  // under /model/ that maps there, so 404.
  for (const p of ['/model/../outside.bin', '/outside.bin', '/model/%2e%2e/outside.bin', '/model/..%2foutside.bin',
                   '/model/sub%2F..%2F..%2Foutside.bin', '/etc/passwd', '/model/etc/passwd', '/model/file:///etc/passwd',
                   '/model/missing.bin'])
    assertRefused(await get(srv, p), p, [404]);
  // Not named by the JSON: 404 even though they are in the folder.
  for (const p of ['/model/.env', '/model/keys/id_rsa', '/model/model.glb', '/model/bad.gltf', '/model/passwd', '/model/fifo'])
    assertRefused(await get(srv, p), p, [404]);
  assert.ok(logs.some((l) => /link\.bin.*outside the model's folder/.test(l)), logs.join('\n'));
  assert.ok(logs.some((l) => /"sub".*a directory/.test(l)), logs.join('\n'));
});

test('a .gltf that changes while served: the side files follow the new JSON', async () => {
  const d = path.join(base, 'changing');
  mkdirSync(d);
  const f = path.join(d, 'c.gltf');
  writeFileSync(path.join(d, 'a.bin'), 'AAAA');
  writeFileSync(path.join(d, 'b.bin'), 'BBBB');
  writeFileSync(f, JSON.stringify({ asset: { version: '2.0' }, buffers: [{ uri: 'a.bin' }] }));
  const srv = await startServer({ file: f, port: 0, log });
  try {
    assert.equal((await get(srv, '/model/a.bin')).status, 200);
    assert.equal((await get(srv, '/model/b.bin')).status, 404);
    writeFileSync(f, JSON.stringify({ asset: { version: '2.0' }, buffers: [{ uri: 'b.bin', byteLength: 4 }] }));
    assert.equal((await get(srv, '/model/b.bin')).status, 200);
    assert.equal((await get(srv, '/model/a.bin')).status, 404);
  } finally {
    await srv.close();
  }
});

test('a .gltf that is not JSON, or too big to read, is served but names no side files', async () => {
  const bad = await get(servers.bad, '/model/bad.gltf');
  assert.equal(bad.status, 200);
  assert.ok(bad.body.equals(readFileSync(files.badGltf)));
  assertRefused(await get(servers.bad, '/model/scene.bin'), 'bad.gltf scene.bin');
  assert.ok(logs.some((l) => /bad\.gltf: not JSON/.test(l)), logs.join('\n'));
  // servers.small reads at most 64 bytes of JSON: scene.gltf is bigger.
  assert.equal((await get(servers.small, '/model/scene.gltf')).status, 200);
  assertRefused(await get(servers.small, '/model/scene.bin'), 'over the JSON limit: scene.bin');
  assert.ok(logs.some((l) => /larger than 64 bytes/.test(l)), logs.join('\n'));
});

test('sideFileNames: relative, percent-decoded, normalised; data:, schemes, absolute and ../ dropped', () => {
  const names = sideFileNames({
    buffers: [{ uri: 'a.bin' }, { uri: 'data:application/octet-stream;base64,AA==' }, { uri: 'DATA:x' }, { uri: '../x.bin' },
              { uri: '/abs.bin' }, { uri: 'http://h/x.bin' }, { uri: 'C:\\x.bin' }, { uri: 'sub/../b.bin' }, { uri: '%zz.bin' },
              { uri: 'c%20d.bin?v=1#frag' }, { uri: 'e%2F..%2F..%2Fx.bin' }, { uri: 'nul%00.bin' }, { uri: 7 }, null],
    images: [{ uri: './img/t%C3%A9.png' }, { uri: '' }, { bufferView: 0 }],
  });
  assert.deepEqual([...names].sort(), ['a.bin', 'b.bin', 'c d.bin', 'img/té.png']);
  assert.deepEqual([...sideFileNames({ buffers: 'x', images: { uri: 'a' } })], []);
  assert.deepEqual([...sideFileNames(null)], []);
});

test('the viewer\'s own assets are served (200, the same bytes); the rest of node_modules is not', async () => {
  const srv = servers.glb;
  const assets = await viewerAssets();
  const must = ['/tools/viewer/index.html', '/tools/viewer/babylon.html', '/tools/viewer/viewer.js', '/tools/viewer/viewer.css',
                '/tools/viewer/babylon.js', '/tools/viewer/meshopt_global.js', '/node_modules/three/build/three.module.js',
                '/node_modules/three/examples/jsm/loaders/GLTFLoader.js', '/node_modules/three/examples/jsm/loaders/DRACOLoader.js',
                '/node_modules/three/examples/jsm/controls/OrbitControls.js', '/node_modules/three/examples/jsm/libs/meshopt_decoder.module.js',
                '/node_modules/three/examples/jsm/libs/draco/draco_decoder.wasm', '/node_modules/three/examples/jsm/libs/draco/draco_wasm_wrapper.js',
                '/node_modules/three/examples/jsm/libs/draco/gltf/draco_decoder.wasm', '/node_modules/three/examples/jsm/libs/draco/gltf/draco_decoder.js',
                '/node_modules/@babylonjs/core/scene.js', '/node_modules/@babylonjs/core/Engines/engine.js',
                '/node_modules/@babylonjs/loaders/glTF/index.js', '/node_modules/@babylonjs/core/Meshes/Compression/dracoDecoder.js',
                // the needle KHR_animation_pointer plugin the three.js page registers
                '/node_modules/@needle-tools/three-animation-pointer/src/index.js',
                '/node_modules/@needle-tools/three-animation-pointer/src/GLTFLoaderAnimationPointer.js'];
  for (const p of must) {
    assert.ok(assets.has(p), `${p} is not on the allow-list`);
    const r = await get(srv, p);
    assert.equal(r.status, 200, `${p}: ${r.status}`);
    assert.ok(r.body.equals(readFileSync(path.join(ROOT, p))), `${p}: bytes differ`);
  }
  assert.match((await get(srv, '/tools/viewer/viewer.js')).headers['content-type'], /^text\/javascript/);
  assert.equal((await get(srv, '/node_modules/three/examples/jsm/libs/draco/draco_decoder.wasm')).headers['content-type'], 'application/wasm');
  // An explicit list: only files of the viewer, the engines and the needle plugin, only code, CSS, HTML and wasm.
  for (const [url, { file }] of assets) {
    assert.match(url, /^\/(tools\/viewer|node_modules\/(three|@babylonjs\/core|@babylonjs\/loaders|@needle-tools\/three-animation-pointer))\/[^]*\.(html|m?js|css|wasm)$/, url);
    assert.ok(!/\/(serve|render|browser|glb)\.mjs$/.test(url), `${url}: a server-side script is served`);
    assert.equal(path.join(ROOT, url), file);
  }
  console.log(`# ${assets.size} viewer assets on the allow-list`);
});

test('serve.mjs refuses a FIFO or a directory as FILE (exit 3) before listening', () => {
  for (const f of [path.join(dir, 'fifo'), dir]) {
    const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/viewer/serve.mjs'), f, '--port', '0', '--no-open'],
                        { encoding: 'utf8', timeout: 10000 });
    assert.equal(r.status, 3, `${f}: exit ${r.status}\n${r.stdout}${r.stderr}`);
    assert.match(r.stderr, /not a file/);
  }
});

test('morphkit view refuses a FIFO or a directory as FILE (exit 3), a missing file too', { skip: existsSync(BIN) ? false : `no ${BIN}` }, () => {
  for (const [f, why] of [[path.join(dir, 'fifo'), /not a regular file/], [dir, /not a regular file/], [path.join(dir, 'nope.glb'), /no such file/]]) {
    const r = spawnSync(BIN, ['view', f, '--port', '0', '--no-open'], { encoding: 'utf8', timeout: 10000 });
    assert.equal(r.status, 3, `${f}: exit ${r.status}\n${r.stdout}${r.stderr}`);
    assert.match(r.stderr, why);
    assert.match(r.stderr, /morphkit: hint: /);
  }
});

// A .gltf as morphkit writes it (`-o "my head.gltf"`: the buffer's uri is "my head.bin", with a
// space), requested the way a browser resolves the uri against the model's URL.
const buildSkip = existsSync(BIN) && existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'needs the CLI and samples/head';
test('a .gltf written by morphkit build: every uri, resolved as a browser does, is served', { skip: buildSkip }, async () => {
  const d = path.join(base, 'built');
  mkdirSync(d);
  const f = path.join(d, 'my head.gltf');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', f);
  writeFileSync(path.join(d, '.env'), 'SECRET_ENV_TOKEN=1\n');
  const srv = await startServer({ file: f, port: 0, log });
  try {
    const src = new URL(srv.viewerUrl).searchParams.get('src');
    assert.equal(src, '/model/my%20head.gltf');
    const modelUrl = new URL(src, srv.url);
    const r = await get(srv, modelUrl.pathname);
    assert.equal(r.status, 200);
    const json = JSON.parse(r.body.toString('utf8'));
    const uris = [...(json.buffers ?? []), ...(json.images ?? [])].map((x) => x.uri).filter((u) => u && !u.startsWith('data:'));
    assert.ok(uris.length >= 1, 'a .gltf with external buffers');
    for (const uri of uris) {
      const u = new URL(uri, modelUrl);
      const side = await get(srv, u.pathname);
      assert.equal(side.status, 200, `${uri} -> ${u.pathname}: ${side.status}`);
      assert.ok(side.body.equals(readFileSync(path.join(d, decodeURIComponent(uri)))), `${uri}: bytes differ`);
    }
    assertRefused(await get(srv, '/model/.env'), 'beside a built .gltf: .env');
  } finally {
    await srv.close();
  }
});
