// Hostile glTF input for `inspect` and `sample` (issue 10): every case is a clean input error (exit 3)
// whose message names the file and the JSON pointer; and the same reader accepts real files from
// other tools (gltfpack, Debian's assimp test models) and every mode of ours, without false alarms.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, readFileSync, existsSync, readdirSync, mkdirSync, symlinkSync, statSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { morphkit, build, tempDir, HEAD } from './lib.mjs';

const dir = tempDir('morphkit-gltf-hostile-');

// --- GLB in and out -------------------------------------------------------------------------------
function splitGlb(bytes) {
  const b = Buffer.from(bytes);
  const jsonLen = b.readUInt32LE(12);
  const doc = JSON.parse(b.subarray(20, 20 + jsonLen).toString('utf8'));
  const at = 20 + jsonLen;
  const bin = at + 8 <= b.length ? b.subarray(at + 8, at + 8 + b.readUInt32LE(at)) : Buffer.alloc(0);
  return { doc, bin };
}
function joinGlb(doc, bin, json = JSON.stringify(doc)) {
  let text = Buffer.from(json);
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const padded = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  const head = Buffer.alloc(12);
  head.writeUInt32LE(0x46546c67, 0); head.writeUInt32LE(2, 4);
  head.writeUInt32LE(12 + 8 + text.length + (padded.length ? 8 + padded.length : 0), 8);
  const chunk = (data, type) => { const h = Buffer.alloc(8); h.writeUInt32LE(data.length, 0); h.writeUInt32LE(type, 4); return [h, data]; };
  return Buffer.concat([head, ...chunk(text, 0x4e4f534a), ...(padded.length ? chunk(padded, 0x004e4942) : [])]);
}

// --- a tiny valid .gltf: one triangle, a sparse target without bufferView, one weights clip ---------
function triangle() {
  const b = Buffer.alloc(68);
  [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => b.writeFloatLE(v, 4 * i));
  b[36] = 2;
  [0, 0, 1].forEach((v, i) => b.writeFloatLE(v, 40 + 4 * i));
  [0, 1, 0, 1].forEach((v, i) => b.writeFloatLE(v, 52 + 4 * i));
  return {
    asset: { version: '2.0' },
    buffers: [{ byteLength: 68, uri: 'data:application/octet-stream;base64,' + b.toString('base64') }],
    bufferViews: [{ buffer: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 1 },
      { buffer: 0, byteOffset: 40, byteLength: 12 }, { buffer: 0, byteOffset: 52, byteLength: 16 }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] },
      { componentType: 5126, count: 3, type: 'VEC3',
        sparse: { count: 1, indices: { bufferView: 1, componentType: 5121 }, values: { bufferView: 2 } } },
      { bufferView: 3, componentType: 5126, count: 2, type: 'SCALAR', min: [0], max: [1] },
      { bufferView: 3, byteOffset: 8, componentType: 5126, count: 2, type: 'SCALAR' }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, targets: [{ POSITION: 1 }] }] }],
    nodes: [{ mesh: 0 }],
    animations: [{ samplers: [{ input: 2, output: 3 }],
      channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }] }],
  };
}

let serial = 0;
function writeCase(data, ext = '.gltf') {
  const file = path.join(dir, `case${serial++}${ext}`);
  writeFileSync(file, typeof data === 'object' && !Buffer.isBuffer(data) ? JSON.stringify(data) : data);
  return file;
}
function escape(s) { return s.replace(/[.*+?^${}()|[\]\\]/g, '\\$&'); }

// Both verbs refuse `file` with exit 3, naming it and (when given) the JSON pointer and a fragment.
const tested = [];
function assertRefused(name, file, pointer, fragment = '') {
  for (const verb of ['inspect', 'sample']) {
    const r = morphkit(verb, file);
    tested.push({ name, verb, code: r.code });
    assert.equal(r.code, 3, `${name}: ${verb} exit code; stderr:\n${r.stderr}`);
    assert.match(r.stderr, new RegExp(`^morphkit: error: ${escape(file)}(:\\d+)?: ${pointer ? escape(pointer) + ': ' : ''}`, 'm'), name);
    if (fragment) assert.match(r.stderr, new RegExp(escape(fragment)), name);
    assert.doesNotMatch(r.stderr, /internal|AddressSanitizer|runtime error/, name);
  }
}
const mutate = (f) => { const d = triangle(); f(d); return writeCase(d); };

test('control: the tiny file reads, and sample evaluates its sparse target clip', () => {
  const file = writeCase(triangle());
  const r = morphkit('sample', file, '--fps', '2');
  assert.equal(r.code, 0, r.stderr);
  assert.equal(r.stdout.trim().split('\n').length, 4);  // header + frames at 0, 0.5, 1 s
  const i = morphkit('inspect', file);
  assert.equal(i.code, 0, i.stderr);
  assert.match(i.stdout, /max displacement 1 \(sparse\)/);
});

test('accessor counts and offsets that wrap or exceed the bytes present', () => {
  for (const count of [2 ** 32, 2 ** 40, 2 ** 52]) {
    assertRefused(`count ${count}`, mutate((d) => { d.accessors[0].count = count; }), '/accessors/0', 'reach past');
    assertRefused(`zero-backed count ${count}`, mutate((d) => { d.accessors[1].count = count; }), '/accessors/1/count');
  }
  // 2^62 and 2^64-16 as JSON integers (JS numbers cannot hold them exactly: patch the text).
  const big = JSON.stringify(triangle()).replace('"count":3,"type":"VEC3","min"', '"count":4611686018427387904,"type":"VEC3","min"');
  assertRefused('count 2^62', writeCase(big), '/accessors/0/count', 'out of range');
  assertRefused('byteOffset 2^64-16', writeCase(JSON.stringify(triangle()).replace('"bufferView":0,', '"bufferView":0,"byteOffset":18446744073709551600,')),
    '/accessors/0/byteOffset');
});

test('sparse parts', () => {
  assertRefused('sparse count 2^32+1 (wraps to 1 as int)', writeCase(JSON.stringify(triangle()).replace('"sparse":{"count":1', '"sparse":{"count":4294967297')),
    '/accessors/1/sparse/count');
  assertRefused('sparse count > count', mutate((d) => { d.accessors[1].sparse.count = 4; }), '/accessors/1/sparse/count');
  assertRefused('sparse index out of range', mutate((d) => { d.accessors[1].count = 2; }), '/accessors/1/sparse/indices', 'not below the count');
  assertRefused('sparse indices past view', mutate((d) => { d.accessors[1].sparse.count = 2; }), '/accessors/1/sparse/indices', 'reach past');
  assertRefused('sparse values without bufferView', mutate((d) => { delete d.accessors[1].sparse.values.bufferView; }), '/accessors/1/sparse/values');
  assertRefused('sparse indices float', mutate((d) => { d.accessors[1].sparse.indices.componentType = 5126; }), '/accessors/1/sparse/indices/componentType');
});

test('types, strides, references, JSON member types', () => {
  assertRefused('componentType DOUBLE', mutate((d) => { d.accessors[0].componentType = 5130; }), '/accessors/0/componentType');
  assertRefused('normalized FLOAT', mutate((d) => { d.accessors[0].normalized = true; }), '/accessors/0/normalized');
  assertRefused('type VEC7', mutate((d) => { d.accessors[0].type = 'VEC7'; }), '/accessors/0/type');
  assertRefused('byteStride 3', mutate((d) => { d.bufferViews[0].byteStride = 3; }), '/bufferViews/0/byteStride');
  assertRefused('byteStride 8 < 12', mutate((d) => { d.bufferViews[0].byteStride = 8; }), '/bufferViews/0/byteStride', 'smaller than');
  assertRefused('view past buffer', mutate((d) => { d.bufferViews[0].byteLength = 1000; }), '/bufferViews/0', 'reach past');
  assertRefused('POSITION 99', mutate((d) => { d.meshes[0].primitives[0].attributes.POSITION = 99; }), '/meshes/0/primitives/0/attributes/POSITION');
  assertRefused('count as string', mutate((d) => { d.accessors[0].count = '3'; }), '/accessors/0/count', 'not a non-negative integer');
  assertRefused('sampler output as string', mutate((d) => { d.animations[0].samplers[0].output = '3'; }), '/animations/0/samplers/0/output');
  assertRefused('buffer shorter than byteLength', mutate((d) => { d.buffers[0].byteLength = 1000; }), '/buffers/0', 'holds 68 bytes');
  assertRefused('bad base64', mutate((d) => { d.buffers[0].uri = 'data:application/octet-stream;base64,@@'; }), '/buffers/0/uri');
  assertRefused('JSON nested 100000 deep', writeCase('{"a": ' + '['.repeat(100000) + ']'.repeat(100000) + '}'), '', 'nested deeper');
  // Not an object at all: refused from its first byte (docs/limits.md), before any depth check or parse.
  assertRefused('a top-level array', writeCase('['.repeat(100000) + ']'.repeat(100000)), '', 'not a glTF file: byte 0 is 0x5B');
  assertRefused('not JSON', writeCase('{"asset":'), '', 'not valid JSON');
});

test('URIs: outside the folder, symlinks out, folders, schemes', () => {
  const sub = path.join(dir, 'uris');
  mkdirSync(sub);
  const bin = Buffer.alloc(36);
  writeFileSync(path.join(sub, 'tri angle.bin'), bin);
  const doc = (uri) => ({ asset: { version: '2.0' }, buffers: [{ byteLength: 36, uri }],
    bufferViews: [{ buffer: 0, byteLength: 36 }], accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3' }] });
  const at = (name, d) => { const f = path.join(sub, name); writeFileSync(f, JSON.stringify(d)); return f; };
  assert.equal(morphkit('inspect', at('ok.gltf', doc('tri%20angle.bin'))).code, 0, 'percent-decoded URI');
  assertRefused('../../etc/passwd', at('up.gltf', doc('../../../../../../../../etc/passwd')), '/buffers/0/uri', 'outside the input');
  assertRefused('absolute /etc/passwd', at('abs.gltf', doc('/etc/passwd')), '/buffers/0/uri', 'outside the input');
  symlinkSync('/etc/passwd', path.join(sub, 'link.bin'));
  assertRefused('symlink out', at('link.gltf', doc('link.bin')), '/buffers/0/uri', 'outside the input');
  assertRefused('folder as buffer', at('dir.gltf', doc('.')), '/buffers/0/uri', 'not a regular file');
  assertRefused('http URI', at('http.gltf', doc('http://example.com/a.bin')), '/buffers/0/uri', 'only data: URIs');
  const img = doc('tri%20angle.bin');
  img.images = [{ uri: '../../../../../../../../etc/shadow' }];
  assertRefused('image outside', at('img.gltf', img), '/images/0/uri', 'outside the input');
});

test('the file itself: folder, FIFO, device', () => {
  assertRefused('folder', dir, '', 'a folder');
  const fifo = path.join(dir, 'fifo.glb');
  spawnSync('mkfifo', [fifo]);
  assertRefused('FIFO', fifo, '', 'FIFO');
  assertRefused('/dev/zero', '/dev/zero', '', 'a device');
});

test('meshopt and Draco files of ours, damaged in their extension objects', () => {
  const meshopt = path.join(dir, 'meshopt.glb');
  const draco = path.join(dir, 'draco.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--compress', 'meshopt', '-o', meshopt);
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--compress', 'draco', '-o', draco);
  const patch = (src, f) => { const { doc, bin } = splitGlb(readFileSync(src)); f(doc); return writeCase(joinGlb(doc, bin), '.glb'); };
  const mv = splitGlb(readFileSync(meshopt)).doc.bufferViews.findIndex((v) => v.extensions?.EXT_meshopt_compression);
  const ext = `/bufferViews/${mv}/extensions/EXT_meshopt_compression`;
  const em = (f) => patch(meshopt, (d) => f(d.bufferViews[mv].extensions.EXT_meshopt_compression));
  assertRefused('meshopt byteStride 0', em((e) => { e.byteStride = 0; }), `${ext}/byteStride`);
  assertRefused('meshopt byteStride 3', em((e) => { e.byteStride = 3; }), `${ext}/byteStride`);
  assertRefused('meshopt byteOffset past end', em((e) => { e.byteOffset = 2 ** 40; }), ext, 'reach past');
  const wrap = (() => {
    const { doc, bin } = splitGlb(readFileSync(meshopt));
    doc.bufferViews[mv].extensions.EXT_meshopt_compression.byteOffset = 12345;
    const text = JSON.stringify(doc).replace('"byteOffset":12345', '"byteOffset":18446744073709551600');
    return writeCase(joinGlb(null, bin, text), '.glb');
  })();
  assertRefused('meshopt byteOffset 2^64-16', wrap, `${ext}/byteOffset`);
  assertRefused('meshopt mode as number', em((e) => { e.mode = 3; }), `${ext}/mode`, 'not a string');
  assertRefused('meshopt count as string', em((e) => { e.count = '3'; }), `${ext}/count`);
  assertRefused('meshopt extension as string', patch(meshopt, (d) => { d.bufferViews[mv].extensions.EXT_meshopt_compression = 'x'; }), ext, 'not an object');
  const dp = '/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression';
  const ed = (f) => patch(draco, (d) => f(d.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression, d));
  assertRefused('Draco bufferView 999', ed((e) => { e.bufferView = 999; }), `${dp}/bufferView`);
  assertRefused('Draco bufferView as string', ed((e) => { e.bufferView = '0'; }), `${dp}/bufferView`);
  assertRefused('Draco attribute id 77', ed((e) => { e.attributes.POSITION = 77; }), dp, 'no attribute with id 77');
  assertRefused('Draco attributes as array', ed((e) => { e.attributes = []; }), `${dp}/attributes`);
  assertRefused('Draco point count mismatch', ed((e, d) => { d.accessors[d.meshes[0].primitives[0].attributes.POSITION].count += 1; }), dp, 'points');
  writeFileSync(path.join(dir, 'hostile-cases.json'), JSON.stringify(tested, null, 1));
});

// --- no false alarms ----------------------------------------------------------------------------
function assertReads(file, allowRefusal) {
  for (const verb of ['inspect', 'sample']) {
    const r = morphkit(verb, file);
    // sample on a file without weights animation is exit 3 by design (README "Exit codes").
    const still = verb === 'sample' && r.code === 3 && /(no morph weights to sample|nothing to sample)$/m.test(r.stderr);
    const ok = r.code === 0 || still || (allowRefusal && r.code === 3 && /^morphkit: error: /m.test(r.stderr));
    assert.ok(ok, `${verb} ${file}: exit ${r.code}\n${r.stderr}`);
  }
}

test('files from gltfpack read (plain, -c, -cc, -cf, -kn, -vpn, -noq)', () => {
  const neutral = path.join(HEAD, 'neutral.obj');
  for (const flags of [[], ['-c'], ['-cc'], ['-cf'], ['-kn'], ['-vpn'], ['-noq'], ['-cc', '-vpn', '-kn'], ['-c', '-si', '0.5']]) {
    const out = path.join(dir, `gltfpack${flags.join('')}.glb`);
    const r = spawnSync('gltfpack', ['-i', neutral, '-o', out, ...flags], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    assertReads(out, false);
  }
});

test('every mode of ours reads', () => {
  const neutral = path.join(HEAD, 'neutral.obj');
  const timeline = path.join(path.dirname(HEAD), 'timelines', 'demo.json');
  const modes = [[], ['--quantize'], ['--sparse', 'always'], ['--compress', 'meshopt'], ['--compress', 'draco'],
    ['--quantize', '--compress', 'meshopt']];
  for (const [i, flags] of modes.entries())
    for (const ext of ['.glb', '.gltf']) {
      const out = path.join(dir, `ours${i}${ext}`);
      build(neutral, '--targets-dir', HEAD, '--timeline', timeline, ...flags, '-o', out);
      assertReads(out, false);
    }
});

test("Debian's assimp test models: exit 0 or a clean input error, never a crash", { skip: !existsSync('/usr/share/assimp/models') }, () => {
  const files = [];
  const walk = (d) => { for (const e of readdirSync(d)) { const p = path.join(d, e); if (statSync(p).isDirectory()) walk(p); else if (/\.(gltf|glb)$/i.test(e)) files.push(p); } };
  walk('/usr/share/assimp/models');
  assert.ok(files.length >= 50, `found ${files.length}`);
  let read = 0;
  for (const f of files) {
    assertReads(f, true);
    if (morphkit('inspect', f).code === 0) read++;
  }
  assert.ok(read >= files.length / 2, `only ${read} of ${files.length} read`);
});
