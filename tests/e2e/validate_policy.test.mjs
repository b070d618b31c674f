// `morphkit validate` reads inside the path policy (issue 24, docs/limits.md): every byte the
// Khronos validator sees is read by morphkit's checked input layer, and node gets it on stdin. Run
// under strace, neither morphkit nor node opens (or tries to open) any file outside the input's
// folder for the traversal URIs a campaign found validate following: ../, %2e%2e, ..\, absolute
// paths, /proc/self/environ, a symlink out of the folder. Skipped when strace is absent or cannot
// trace here (tools/packages.txt installs it).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync, readFileSync, symlinkSync } from 'node:fs';
import path from 'node:path';
import { BIN, tempDir } from './lib.mjs';

const straceWorks = spawnSync('strace', ['-f', '-qq', '-e', 'trace=openat', '-o', '/dev/null', 'true']).status === 0;
const skip = straceWorks ? false : 'skipped: strace is absent or cannot trace in this environment';

const PNG = Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), Buffer.from('MORPHKIT-SECRET')]);

// Every path an open/openat/openat2 call named, from `strace -o` output (failed calls included).
function openedPaths(log) {
  const out = [];
  for (const line of log.split('\n')) {
    const m = line.match(/\bopen(?:at2?)?\((?:[^,]+, )?"((?:[^"\\]|\\.)*)"/);
    if (m) out.push(m[1].replace(/\\(.)/g, '$1'));
  }
  return out;
}

test('validate under strace: no file outside the input folder is opened for traversal URIs', { skip }, () => {
  const dir = tempDir('morphkit-validate-policy-');
  const model = path.join(dir, 'model'), secret = path.join(dir, 'private');
  mkdirSync(model);
  mkdirSync(secret);
  writeFileSync(path.join(secret, 'secret.png'), PNG);
  writeFileSync(path.join(secret, 'secret.bin'), Buffer.alloc(64, 7));
  symlinkSync('../private/secret.png', path.join(model, 'link.png'));
  symlinkSync('../private/secret.bin', path.join(model, 'link.bin'));
  const up = '../'.repeat(12);
  const uris = [
    '../private/secret', '%2e%2e/private/secret', `${secret}/secret`, '..\\private\\secret', 'link',
  ];
  const tri = Buffer.alloc(36);
  [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => tri.writeFloatLE(v, 4 * i));
  const json = {
    asset: { version: '2.0' },
    buffers: [{ uri: `data:application/octet-stream;base64,${tri.toString('base64')}`, byteLength: 36 },
      ...uris.map((u) => ({ uri: `${u}.bin`, byteLength: 64 })),
      { uri: `${up}etc/passwd`, byteLength: 16 }, { uri: '/proc/self/environ', byteLength: 16 }],
    bufferViews: [{ buffer: 0, byteLength: 36 }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }], scene: 0,
    images: [...uris.map((u) => ({ uri: `${u}.png`, mimeType: 'image/png' })),
      { uri: `${up}etc/passwd`, mimeType: 'image/png' }, { uri: '/proc/self/environ', mimeType: 'image/png' }],
  };
  const file = path.join(model, 'traversal.gltf');
  writeFileSync(file, JSON.stringify(json));
  const log = path.join(dir, 'strace.log');
  const r = spawnSync('strace', ['-f', '-qq', '-e', 'trace=open,openat,openat2', '-o', log, path.resolve(BIN), 'validate', file],
    { cwd: model, encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(r.status, 3, r.stderr);
  // Each refused URI is an error naming the file and its pointer.
  for (let i = 1; i <= uris.length + 2; ++i)
    assert.match(r.stderr, new RegExp(`^morphkit: error: .*traversal\\.gltf.*/buffers/${i}/uri`, 'm'), r.stderr);
  for (let i = 0; i < uris.length + 2; ++i)
    assert.match(r.stderr, new RegExp(`^morphkit: error: .*traversal\\.gltf.*/images/${i}/uri`, 'm'), r.stderr);

  const opened = openedPaths(readFileSync(log, 'utf8'));
  // The trace saw both processes: morphkit opening the input, node loading the validator.
  assert.ok(opened.some((p) => p.endsWith('traversal.gltf')), 'strace saw no open of the input');
  assert.ok(opened.some((p) => p.endsWith('gltf_validator.dart.js')), 'strace did not follow node (-f)');
  // Outside: anything in the test's private folder, the system files the URIs named, and the
  // symlinks in the folder that lead out (opening them would read the secret). A name with
  // backslashes is a file inside the folder on Linux: trying to open it is within the policy.
  const isOutside = (p) => {
    const abs = path.resolve(model, p);
    if (abs.startsWith(model + path.sep)) return /\/link\.(png|bin)$/.test(abs);
    return abs.startsWith(dir + path.sep) || abs === '/etc/passwd' || abs.endsWith('/environ');
  };
  const outside = opened.filter(isOutside);
  assert.deepEqual(outside, [], `files outside the input folder were opened:\n${outside.join('\n')}`);
});

test('validate takes the readers\' limits: --max-input-bytes and --max-json-depth refuse before the validator runs', () => {
  const dir = tempDir('morphkit-validate-limits-');
  const file = path.join(dir, 'deep.gltf');
  writeFileSync(file, '{"asset": {"version": "2.0"}, "extras": ' + '['.repeat(40) + ']'.repeat(40) + '}');
  const big = spawnSync(BIN, ['validate', '--max-input-bytes', '16', file], { encoding: 'utf8' });
  assert.equal(big.status, 3, big.stderr);
  assert.match(big.stderr, /deep\.gltf/);
  assert.match(big.stderr, /max-input-bytes/);
  const deep = spawnSync(BIN, ['validate', '--max-json-depth', '10', file], { encoding: 'utf8' });
  assert.equal(deep.status, 3, deep.stderr);
  assert.match(deep.stderr, /nested deeper than 10/);
});

// Several files go to the validator in groups within --max-validate-bytes (one node run each), so
// memory follows the limit, not the file count; each verdict stays with its file, in order.
test('validate sends several files in groups within --max-validate-bytes, each verdict with its file', () => {
  const dir = tempDir('morphkit-validate-groups-');
  const good = '{"asset": {"version": "2.0"}}';
  const bad = '{"asset": {"version": "2.0"}, "nodes": [{"mesh": 7}], "scenes": [{"nodes": [0]}]}';
  const files = ['a.gltf', 'b.gltf', 'c.gltf'].map((n) => path.join(dir, n));
  [good, bad, good].forEach((text, i) => writeFileSync(files[i], text));
  // A stand-in node that counts its runs, then runs node.
  const log = path.join(dir, 'runs.log'), node = path.join(dir, 'node.sh');
  writeFileSync(node, `#!/bin/sh\necho run >> '${log}'\nexec '${process.execPath}' "$@"\n`, { mode: 0o755 });
  const verdicts = (limit) => {
    writeFileSync(log, '');
    const r = spawnSync(BIN, ['validate', ...(limit ? ['--max-validate-bytes', String(limit)] : []), ...files],
      { encoding: 'utf8', env: { ...process.env, MORPHKIT_NODE: node } });
    assert.equal(r.status, 3, r.stderr);
    const runs = readFileSync(log, 'utf8').split('\n').filter(Boolean).length;
    return [runs, `${r.stdout}${r.stderr}`.split('\n').filter((l) => /: \d+ errors/.test(l))];
  };
  const [runsTogether, together] = verdicts(0), [runsApart, apart] = verdicts(bad.length);
  assert.equal(runsTogether, 1, 'the default limit holds all three files: one node run');
  assert.equal(runsApart, 3, 'a limit of the largest file: one node run per file');
  assert.equal(apart.length, 3, apart.join('\n'));
  assert.deepEqual(apart, together);
  assert.match(apart[0], /a\.gltf: 0 errors/);
  assert.match(apart[1], /b\.gltf: [1-9]\d* errors/);
  assert.match(apart[2], /c\.gltf: 0 errors/);
  // A file larger than the limit by itself is refused before it is read, naming it.
  const one = spawnSync(BIN, ['validate', '--max-validate-bytes', String(bad.length - 1), ...files], { encoding: 'utf8' });
  assert.equal(one.status, 3, one.stderr);
  assert.match(one.stderr, /b\.gltf: is \d+ bytes, more than the \d+ bytes validate hands the validator/);
});
