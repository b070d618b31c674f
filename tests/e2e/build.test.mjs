// `morphkit build` end to end: bundled sample and the real ICT rig, every output through the
// Khronos validator and three.js, deltas checked independently against the OBJ files.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { build, assertValid, threeLoad, tempDir, HEAD, ICT, ictSkip, morphkit, ROOT } from './lib.mjs';
import { readGlb, readObj, checkTarget } from './objcheck.mjs';

const EKMAN = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const headSkip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet';

function assertDeltas(glbFile, neutral, targets, scale) {
  const glb = readGlb(glbFile);
  const n = readObj(neutral);
  targets.forEach((file, t) => {
    const r = checkTarget(glb, n, readObj(file), t, scale);
    assert.equal(r.unmatched, 0, `${file}: ${r.unmatched} glTF vertices match no neutral position`);
    assert.ok(r.worst <= r.tol, `${file}: base + delta is off by ${r.worst} (tolerance ${r.tol})`);
    assert.equal(r.unreached, 0, `${file}: ${r.unreached} positions used by faces are never reached`);
  });
}

test('bundled head sample: six Ekman targets, valid, three.js names in order, exact deltas', { skip: headSkip }, () => {
  const out = path.join(tempDir(), 'head.glb');
  const r = build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', out);
  assert.match(r.stdout, /6 targets/);
  assertValid(out);
  const three = threeLoad(out);
  assert.deepEqual(three.meshes[0].targetNames, EKMAN);
  assert.equal(three.meshes[0].consistent, true);
  assertDeltas(out, path.join(HEAD, 'neutral.obj'), EKMAN.map((e) => path.join(HEAD, `${e}.obj`)), 1);
});

test('.gltf output writes JSON plus .bin, valid and loadable', { skip: headSkip }, () => {
  const dir = tempDir();
  const out = path.join(dir, 'head.gltf');
  build(path.join(HEAD, 'neutral.obj'), '--target', `smile=${path.join(HEAD, 'happiness.obj')}`, '-o', out);
  assert.ok(existsSync(path.join(dir, 'head.bin')));
  assertValid(out);
  assert.deepEqual(threeLoad(out).meshes[0].targetNames, ['smile']);
});

test('same inputs give byte-identical output; the mesh is named after the output or --name', { skip: headSkip }, () => {
  // The default mesh name is the output's stem, so both runs write head.glb (in two folders).
  const [a, b] = [tempDir(), tempDir()].map((d) => path.join(d, 'head.glb'));
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD];
  build(...args, '-o', a);
  build(...args, '-o', b);
  assert.ok(readFileSync(a).equals(readFileSync(b)));
  const c = path.join(tempDir(), 'other.glb');
  build(...args, '--name', 'head', '-o', c);
  assert.ok(readFileSync(a).equals(readFileSync(c)));
  assert.equal(threeLoad(a).meshes[0].name, 'head');
});

test('ICT rig: ten expressions in the order given, valid, loadable, exact deltas', { skip: ictSkip }, () => {
  const neutral = path.join(ICT, 'generic_neutral_mesh.obj');
  const names = readdirSync(ICT).filter((f) => f.endsWith('.obj') && f !== 'generic_neutral_mesh.obj')
    .map((f) => f.slice(0, -4)).sort().reverse();  // reverse name order: order given must be kept
  assert.equal(names.length, 10);
  const out = path.join(tempDir(), 'ict.glb');
  const r = build(neutral, ...names.flatMap((n) => ['--target', `${n}=${path.join(ICT, n + '.obj')}`]),
    '--scale', '0.01', '-o', out);
  assert.match(r.stdout, /10 targets/);
  assertValid(out);
  const three = threeLoad(out);
  assert.deepEqual(three.meshes[0].targetNames, names);
  assert.equal(three.meshes[0].primitives, 12);
  assert.equal(three.meshes[0].consistent, true);
  assertDeltas(out, neutral, names.map((n) => path.join(ICT, n + '.obj')), 0.01);
});

test('ICT rig with --sparse never and --normals none is valid too', { skip: ictSkip }, () => {
  const out = path.join(tempDir(), 'ict-dense.glb');
  build(path.join(ICT, 'generic_neutral_mesh.obj'), '--targets-dir', ICT, '--sparse', 'never', '--normals', 'none',
    '-o', out);
  assertValid(out);
  assert.equal(threeLoad(out).meshes[0].targetNames.length, 10);
});

test('inspect reports meshes, targets and byte categories, as text and JSON', { skip: headSkip }, () => {
  const out = path.join(tempDir(), 'head.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', out);
  const text = morphkit('inspect', out);
  assert.equal(text.code, 0, text.stderr);
  assert.match(text.stdout, /target 3 'happiness': max displacement/);
  const json = JSON.parse(morphkit('inspect', out, '--json').stdout);
  assert.deepEqual(json.meshes[0].targets.map((t) => t.name), EKMAN);
  assert.ok(json.bytes.targets > 0 && json.bytes.geometry > 0);
  assert.ok(json.meshes[0].targets.every((t) => t.maxDisplacement > 0));
});

test('scale: 52 triangle-only targets over the ICT topology build, validate and load in order', { skip: ictSkip }, async () => {
  const { makeRig } = await import('../../tools/bench/make_rig.mjs');
  const dir = tempDir('morphkit-rig-');
  const rig = makeRig(dir, { count: 52, triangles: true, ict: ICT });
  const out = path.join(dir, 'rig.glb');
  const r = build(rig.neutral, '--targets-dir', dir, '--scale', '0.01', '-o', out);
  assert.match(r.stdout, /52 targets/);
  assert.equal(r.stderr, '', 'a clean rig gives no warnings');
  assertValid(out);
  assert.deepEqual(threeLoad(out).meshes[0].targetNames, rig.names);
});

test('the demo: six targets, a Hermite clip per expression and the tour; valid, loads in three.js', { skip: headSkip }, () => {
  const out = path.join(tempDir(), 'head.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline',
    path.join(HEAD, '..', 'timelines', 'demo.json'), '-o', out);
  assertValid(out);
  const three = threeLoad(out);
  assert.deepEqual(three.meshes[0].targetNames, EKMAN);
  assert.deepEqual(three.animations.map((a) => a.name), [...EKMAN, 'tour']);
});

test('inspect reads files from other tools: a hand-made fixture and gltfpack output', { skip: headSkip }, () => {
  const dir = tempDir();
  const fixture = path.join(dir, 'fixture.glb');
  const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/make_fixture.mjs'), fixture], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const f = JSON.parse(morphkit('inspect', fixture, '--json').stdout);
  assert.deepEqual(f.meshes[0].targets.map((t) => t.name), ['jawOpen', 'eyeBlink_L']);
  assert.ok(f.animations.length >= 2);
  const ours = path.join(dir, 'head.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '12', '-o', ours);
  const packed = path.join(dir, 'packed.glb');
  const g = spawnSync('gltfpack', ['-cc', '-i', ours, '-o', packed], { encoding: 'utf8' });
  if (g.error) return;  // gltfpack comes with tools/setup.sh; without it only the fixture is checked
  assert.equal(g.status, 0, g.stderr);
  const p = morphkit('inspect', packed, '--json');
  assert.equal(p.code, 0, p.stderr);
  const pj = JSON.parse(p.stdout);
  assert.match(pj.generator, /gltfpack/);
  assert.ok(pj.extensionsUsed.length > 0);  // gltfpack quantizes (and may compress)
  assert.deepEqual(pj.meshes.flatMap((m) => m.targets.map((t) => t.name)).slice(0, 6), EKMAN);
  // No error record from another tool, and inspect says so; displacements come out in metres (the
  // node scale that holds gltfpack's dequantisation is applied), close to our float file's.
  assert.equal(pj.quantization, undefined);
  assert.match(morphkit('inspect', packed).stdout, /KHR_mesh_quantization without morphkit's error record/);
  const mine = JSON.parse(morphkit('inspect', ours, '--json').stdout).meshes[0].targets;
  pj.meshes[0].targets.forEach((t, i) => assert.ok(Math.abs(t.maxDisplacement - mine[i].maxDisplacement) < 1e-4,
    `${t.name}: gltfpack file ${t.maxDisplacement} m vs ours ${mine[i].maxDisplacement} m`));
});

test('the FACS rig: the twelve action units as targets, valid, loads in three.js', { skip: headSkip }, () => {
  const out = path.join(tempDir(), 'facs.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', path.join(HEAD, 'au'), '--frames', '12', '-o', out);
  assertValid(out);
  const names = threeLoad(out).meshes[0].targetNames;
  assert.equal(names.length, 12);
  assert.ok(names.every((n) => /^AU\d\d_/.test(n)), names.join(' '));
});

test('inspect and sample read our own compressed files (.glb and .gltf) like the float one', { skip: headSkip }, () => {
  const dir = tempDir();
  const timeline = path.join(HEAD, '..', 'timelines', 'demo.json');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', timeline, '--name', 'head'];
  const float = path.join(dir, 'float.glb');
  build(...args, '-o', float);
  const weights = (file) => morphkit('sample', file, '--format', 'csv').stdout;
  for (const out of [path.join(dir, 'packed.glb'), path.join(dir, 'packed.gltf')]) {
    build(...args, '--quantize', '--compress', 'meshopt', '-o', out);
    const s = morphkit('sample', out, '--format', 'csv');
    assert.equal(s.code, 0, s.stderr);
    assert.equal(s.stdout, weights(float), `${out}: sampled weights differ from the float build`);
    const i = JSON.parse(morphkit('inspect', out, '--json').stdout);
    assert.ok(i.extensionsUsed.includes('EXT_meshopt_compression'));
    assert.deepEqual(i.meshes[0].targets.map((t) => t.name), EKMAN);
    assert.ok(i.bytes.targets > 0 && i.bytes.targets < 272318 / 2, `compressed target bytes: ${i.bytes.targets}`);
  }
});

test('the output is the same bytes with 1 and 2 threads, in every encoding', { skip: headSkip }, () => {
  const dir = tempDir();
  // --name: the mesh is named after the output file otherwise, and the two outputs' names differ
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--name', 'head'];
  for (const [label, opts] of [['float', []], ['quantized', ['--quantize']], ['meshopt', ['--quantize', '--compress', 'meshopt']],
    ['sparse', ['--sparse', 'always']]]) {
    const files = [1, 2].map((n) => {
      const out = path.join(dir, `${label}-${n}.glb`);
      build(...args, ...opts, '--threads', String(n), '-o', out);
      return readFileSync(out);
    });
    assert.ok(files[0].equals(files[1]), `${label}: --threads 1 and --threads 2 differ`);
  }
  assertValid(path.join(dir, 'float-2.glb'));
});

test('--progress draws one line on stderr with targets read and MB/s; --no-progress draws none', { skip: headSkip }, () => {
  const out = path.join(tempDir(), 'p.glb');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', out];
  const on = build(...args, '--progress');
  assert.match(on.stderr, /\rmorphkit: read 6\/6 targets, \d+ MB, \d+ MB\/s/);
  assert.equal(on.stderr.split('\n').filter((l) => l.includes('targets,')).length, 1, on.stderr);
  const off = build(...args, '--no-progress');
  assert.doesNotMatch(off.stderr, /targets,/);
  const quiet = build(...args);  // stderr is a pipe here: off by default
  assert.doesNotMatch(quiet.stderr, /targets,/);
});
