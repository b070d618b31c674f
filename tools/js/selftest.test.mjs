// Self-test of the JS tooling against the hand-made fixture.
//   node --test tools/js/selftest.test.mjs     (or: npm test)
// Runs the scripts as a user would (child processes), so exit codes and
// stdout/stderr separation are tested too.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { TARGET_NAMES, LINEAR, CUBIC } from './make_fixture.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const run = (script, ...args) => spawnSync(process.execPath, [path.join(here, script), ...args], { encoding: 'utf8' });
let dir, glb, gltf;

before(() => {
  dir = mkdtempSync(path.join(tmpdir(), 'morphkit-js-'));
  glb = path.join(dir, 'fixture.glb');
  gltf = path.join(dir, 'fixture.gltf');
  for (const out of [glb, gltf]) assert.equal(run('make_fixture.mjs', out).status, 0);
});
after(() => rmSync(dir, { recursive: true, force: true }));

// Derived .gltf variants sharing fixture.bin, to reach the multi-primitive paths.
function variant(name, edit) {
  const json = JSON.parse(readFileSync(gltf, 'utf8'));
  edit(json);
  const file = path.join(dir, name);
  writeFileSync(file, JSON.stringify(json));
  return file;
}

function load(file, ...args) {
  const r = run('three_load.mjs', file, ...args);
  assert.equal(r.status, 0, r.stderr);
  return JSON.parse(r.stdout);
}

// Reference evaluators written from the glTF spec (Appendix C), not from three.js.
function segment(times, t) {
  let k = 0;
  while (k < times.length - 2 && t >= times[k + 1]) k++;
  const td = times[k + 1] - times[k];
  return { k, td, s: Math.min(Math.max((t - times[k]) / td, 0), 1) };
}
function linearAt(t) {
  const { k, s } = segment(LINEAR.times, t);
  return LINEAR.values[k].map((v, i) => v + s * (LINEAR.values[k + 1][i] - v));
}
function cubicAt(t) {
  const { k, td, s } = segment(CUBIC.times, t);
  const [p, q] = [CUBIC.keys[k], CUBIC.keys[k + 1]];
  const s2 = s * s, s3 = s2 * s;
  return p.v.map((_, i) => (2 * s3 - 3 * s2 + 1) * p.v[i] + td * (s3 - 2 * s2 + s) * p.b[i]
    + (-2 * s3 + 3 * s2) * q.v[i] + td * (s3 - s2) * q.a[i]);
}
function assertClose(actual, expected, what) {
  assert.equal(actual.length, expected.length, what);
  actual.forEach((a, i) => assert.ok(Math.abs(a - expected[i]) <= 1e-5, `${what}[${i}]: ${a} vs ${expected[i]}`));
}

test('fixture validates clean (.glb and .gltf+.bin)', () => {
  const r = run('validate.mjs', glb, gltf);
  assert.equal(r.status, 0, r.stdout + r.stderr);
  assert.match(r.stdout, /fixture\.glb: 0 errors, 0 warnings, 0 infos, 0 hints/);
  assert.match(r.stdout, /fixture\.gltf: 0 errors, 0 warnings/);
  const reports = JSON.parse(run('validate.mjs', '--json', glb).stdout);
  assert.equal(reports.length, 1);
  assert.equal(reports[0].info.hasMorphTargets, true);
  assert.equal(reports[0].info.animationCount, 2);
});

test('validate fails on broken files and on usage errors', () => {
  const cut = path.join(dir, 'truncated.glb');
  writeFileSync(cut, readFileSync(glb).subarray(0, 100));
  const r = run('validate.mjs', glb, cut);
  assert.equal(r.status, 1);
  assert.match(r.stdout, /truncated\.glb: [1-9]\d* errors/);
  assert.match(r.stdout, /error: GLB_/);

  // .gltf whose .bin is gone: the external resource function must report it.
  const lonely = path.join(dir, 'lonely.gltf');
  writeFileSync(lonely, readFileSync(gltf, 'utf8').replace('fixture.bin', 'missing.bin'));
  assert.equal(run('validate.mjs', lonely).status, 1);

  assert.equal(run('validate.mjs').status, 2);
  assert.equal(run('validate.mjs', path.join(dir, 'nope.glb')).status, 2);
});

test('three.js sees meshes, target names and clips', () => {
  for (const file of [glb, gltf]) {
    const out = load(file);
    assert.deepEqual(out.meshes, [{
      name: 'faceMesh', targetNames: TARGET_NAMES, targetCount: 2, vertexCount: 3, primitives: 1, consistent: true,
    }]);
    assert.deepEqual(out.animations, [
      { name: 'linear', duration: 1.25, tracks: 1 },
      { name: 'cubic', duration: 1.5, tracks: 1 },
    ]);
    assert.deepEqual(out.warnings, []);
    assert.equal(out.samples, undefined);
  }
});

test('sampled LINEAR and CUBICSPLINE weights match the spec formulas', () => {
  const fps = 24;
  const out = load(glb, '--sample', '--fps', String(fps));
  for (const [clip, f, keys] of [['linear', linearAt, LINEAR.values], ['cubic', cubicAt, CUBIC.keys.map((k) => k.v)]]) {
    const frames = out.samples[clip];
    const duration = out.animations.find((a) => a.name === clip).duration;
    assert.equal(frames.length, Math.round(duration * fps) + 1, clip);
    frames.forEach((w, k) => assertClose(w, f(k / fps), `${clip} frame ${k}`));
    // Starts on the first key (not mesh.weights) and ends exactly on the last
    // key (no wrap to t=0, no fallback to mesh.weights when the clip finishes).
    assertClose(frames[0], keys[0], `${clip} first`);
    assertClose(frames.at(-1), keys.at(-1), `${clip} last`);
  }
  assert.deepEqual(out.sampledNodes, { linear: 'face', cubic: 'face' });
});

test('--clip samples only that clip', () => {
  const out = load(gltf, '--clip', 'cubic', '--fps', '10');
  assert.deepEqual(Object.keys(out.samples), ['cubic']);
  out.samples.cubic.forEach((w, k) => assertClose(w, cubicAt(k / 10), `cubic@10fps frame ${k}`));
  assert.equal(run('three_load.mjs', gltf, '--clip', 'nosuch').status, 2);
});

test('multi-primitive mesh: one entry, consistency flag', () => {
  const two = variant('two.gltf', (j) => j.meshes[0].primitives.push(structuredClone(j.meshes[0].primitives[0])));
  assert.equal(run('validate.mjs', two).status, 0);
  const out = load(two, '--clip', 'linear');
  assert.deepEqual(out.meshes[0], {
    name: 'faceMesh', targetNames: TARGET_NAMES, targetCount: 2, vertexCount: 6, primitives: 2, consistent: true,
  });
  assert.equal(out.animations[0].tracks, 2); // one track per child mesh
  out.samples.linear.forEach((w, k) => assertClose(w, linearAt(k / 24), `two-prim frame ${k}`));

  // Second primitive without targets: invalid glTF, and the loader's view differs.
  const bad = variant('bad.gltf', (j) => j.meshes[0].primitives.push({ attributes: { POSITION: 0 } }));
  const v = run('validate.mjs', bad);
  assert.equal(v.status, 1);
  assert.match(v.stdout, /MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT/);
  assert.equal(load(bad).meshes[0].consistent, false);
});

test('three.js warnings are captured in JSON, not lost or mixed into stdout', () => {
  const file = variant('names.gltf', (j) => { j.meshes[0].extras.targetNames = ['only_one']; });
  const out = load(file);
  assert.deepEqual(out.meshes[0].targetNames, ['0', '1']); // three falls back to indices
  assert.equal(out.warnings.length, 1);
  assert.match(out.warnings[0], /Invalid extras\.targetNames length/);
});

test('KHR_meshopt_compression: the validator\'s info only, and the decoded copy is validated too', async () => {
  const { readGlb, writeGlb } = await import('../viewer/glb.mjs');
  const khr = path.join(dir, 'khr.glb');
  const gp = spawnSync(process.execPath, [path.join(here, '../../node_modules/gltfpack/cli.js'), '-cz', '-i', glb, '-o', khr],
    { encoding: 'utf8' });
  assert.equal(gp.status, 0, gp.stderr);
  let r = run('validate.mjs', khr);
  assert.equal(r.status, 0, r.stdout + r.stderr);
  assert.match(r.stdout, /khr\.glb: 0 errors, 0 warnings, 1 infos/);
  assert.match(r.stdout, /the decoded copy was validated too/);
  const messages = JSON.parse(run('validate.mjs', '--json', khr).stdout)[0].issues.messages;
  assert.deepEqual(messages.map((m) => m.code), ['UNSUPPORTED_EXTENSION']);
  // A wrong accessor max is only visible in the decoded data: the check must catch it.
  const g = readGlb(khr);
  const a = g.json.accessors.findIndex((x) => x.max && g.json.bufferViews[x.bufferView]?.extensions?.KHR_meshopt_compression);
  g.json.accessors[a].max = g.json.accessors[a].max.map((x) => x + 100);
  const bad = path.join(dir, 'khr-bad-max.glb');
  writeGlb(bad, g);
  r = run('validate.mjs', bad);
  assert.equal(r.status, 1);
  assert.match(r.stdout, new RegExp(`error: ACCESSOR_MAX_MISMATCH /accessors/${a}/max/0: \\(decoded copy\\)`));
  // A stream that does not decode is an error of the file.
  const h = readGlb(khr);
  const v = h.json.bufferViews.find((x) => x.extensions?.KHR_meshopt_compression?.mode === 'ATTRIBUTES');
  h.bin[v.extensions.KHR_meshopt_compression.byteOffset ?? 0] = 0x55;
  const broken = path.join(dir, 'khr-broken.glb');
  writeGlb(broken, h);
  r = run('validate.mjs', broken);
  assert.equal(r.status, 1);
  assert.match(r.stdout, /KHR_MESHOPT_DECODE_FAILED/);
});
