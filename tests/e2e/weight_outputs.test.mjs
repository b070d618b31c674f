// Compact animation (issue 26, docs/compression.md "Compact animation"): `--weight-outputs
// normalized` stores each clip's weights outputs as normalized integers where its values and
// tangents allow, float where not; the types are checked against the float build's own outputs
// (read by the independent decoder, tests/e2e/glbdecode.mjs). three.js plays the files within 1e-5 of
// `morphkit sample`; every reader command reads them; --threads 1 and 2 give the same bytes; every
// file passes the Khronos validator. A capture take stored normalized stays within its fit tolerance
// at every captured row, measured from the written file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, mkdirSync, copyFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { ROOT, HEAD, build, morphkit, tempDir, assertValid, threeLoad, sampleByTarget } from './lib.mjs';
import { readCompactGlb, readAccessor } from './glbdecode.mjs';

const FPS = 24;
const CURVES = path.join(ROOT, 'samples/timelines/curves.json');
const EXAGGERATE = path.join(ROOT, 'samples/timelines/exaggerate.json');
const HEAD_ARGS = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD];
const U16 = 0.5 / 65535, S16 = 0.5 / 32767;

// What the rule gives for a float output's values (weight_storage.cpp): the test's own statement of it.
function expectedType(values) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!(lo >= -1 && hi <= 1)) return 5126;
  const unsigned = lo >= 0, scale8 = unsigned ? 255 : 127, half = unsigned ? U16 : S16;
  const decode8 = (v) => Math.max(Math.round(v * scale8) / scale8, -1);
  const eight = values.every((v) => Math.abs(decode8(v) - v) <= half);
  return unsigned ? (eight ? 5121 : 5123) : (eight ? 5120 : 5122);
}

async function outputs(file) {
  const glb = await readCompactGlb(file);
  return Object.fromEntries(glb.json.animations.map((a) => {
    const acc = glb.json.accessors[a.samplers[0].output];
    return [a.name, { type: acc.componentType, normalized: !!acc.normalized, values: readAccessor(glb, a.samplers[0].output) }];
  }));
}

function maxDiff(a, b) {
  let worst = 0;
  for (const clip of Object.keys(a)) {
    assert.ok(b[clip], `no clip ${clip}`);
    for (const [name, w] of Object.entries(a[clip].byTarget)) {
      const g = b[clip].byTarget ? b[clip].byTarget[name] : b[clip][name];
      assert.ok(g, `${clip}: no target ${name}`);
      for (let k = 0; k < w.length; k++) worst = Math.max(worst, Math.abs(g[k] - w[k]));
    }
  }
  return worst;
}

function threeWeights(file) {
  const r = threeLoad(file, '--sample', '--fps', String(FPS));
  const names = r.meshes[0].targetNames;
  return Object.fromEntries(Object.entries(r.samples).map(([clip, frames]) =>
    [clip, Object.fromEntries(names.map((n, i) => [n, frames.map((f) => f[i])]))]));
}

test('--weight-outputs normalized: normalized where a clip allows, float where not; three.js and every reader read it', async () => {
  const dir = tempDir('morphkit-weights-');
  const f = (n) => path.join(dir, n);
  for (const timeline of [CURVES, EXAGGERATE]) {
    const stem = path.basename(timeline, '.json');
    build(...HEAD_ARGS, '--timeline', timeline, '-o', f(`${stem}-float.glb`));
    build(...HEAD_ARGS, '--timeline', timeline, '--weight-outputs', 'normalized', '-o', f(`${stem}-norm.glb`));
    // The file's name is in its JSON (the node and mesh names): the same name in two folders.
    for (const threads of ['1', '2']) {
      mkdirSync(f(`t${threads}`), { recursive: true });
      build(...HEAD_ARGS, '--timeline', timeline, '--weight-outputs', 'normalized', '--quantize', '--compress', 'meshopt',
        '--meshopt-extension', 'khr', '--threads', threads, '-o', path.join(f(`t${threads}`), `${stem}-khr-1.glb`));
    }
    copyFileSync(path.join(f('t1'), `${stem}-khr-1.glb`), f(`${stem}-khr-1.glb`));  // t2's is the same bytes
    assert.ok(readFileSync(f(`${stem}-khr-1.glb`)).equals(readFileSync(path.join(f('t2'), `${stem}-khr-1.glb`))),
      `${stem}: --threads 1 and 2 differ`);
    assertValid(f(`${stem}-float.glb`), f(`${stem}-norm.glb`), f(`${stem}-khr-1.glb`));

    const plain = await outputs(f(`${stem}-float.glb`));
    const types = {};
    for (const file of [`${stem}-norm.glb`, `${stem}-khr-1.glb`]) {
      const got = await outputs(f(file));
      for (const [clip, o] of Object.entries(plain)) {
        assert.equal(o.type, 5126, `${clip}: the float build`);
        const want = expectedType(o.values);
        assert.equal(got[clip].type, want, `${file} ${clip}: component type`);
        assert.equal(got[clip].normalized, want !== 5126, `${file} ${clip}: normalized`);
        // Each stored value within half a 16-bit step of the float one.
        const half = want === 5121 || want === 5123 ? U16 : S16;
        for (let i = 0; i < o.values.length; i++)
          assert.ok(Math.abs(got[clip].values[i] - o.values[i]) <= half + 1e-7, `${file} ${clip} value ${i}`);
        types[clip] = want;
      }
    }
    console.log(`# ${stem}: ${Object.entries(types).map(([c, t]) => `${c} ${({ 5120: 'BYTE', 5121: 'UNSIGNED_BYTE', 5122: 'SHORT', 5123: 'UNSIGNED_SHORT', 5126: 'FLOAT' })[t]}`).join(', ')}`);
    const sizes = [`${stem}-float.glb`, `${stem}-norm.glb`].map((n) => readFileSync(f(n)).length);
    console.log(`# ${stem}: ${sizes[0]} bytes float, ${sizes[1]} normalized`);
    assert.ok(stem === 'exaggerate' ? sizes[1] === sizes[0] : sizes[1] < sizes[0], `${stem}: ${sizes}`);  // exaggerate's clip leaves [-1, 1]

    const wantFloat = sampleByTarget(f(`${stem}-float.glb`), FPS);
    for (const file of [`${stem}-norm.glb`, `${stem}-khr-1.glb`]) {
      const want = sampleByTarget(f(file), FPS);
      const rounding = maxDiff(wantFloat, want);
      const three = maxDiff(want, threeWeights(f(file)));
      console.log(`# ${file}: sample vs the float build's ${rounding.toExponential(2)}; three.js vs sample ${three.toExponential(2)}`);
      assert.ok(rounding <= 5e-5, `${file}: rounding ${rounding}`);
      assert.ok(three <= 1e-5, `${file}: three.js ${three}`);
    }
  }
  // At least one clip of each kind: 8-bit, 16-bit, signed 16-bit and float (curves.json and exaggerate.json together).
  const norm = { ...(await outputs(f('curves-norm.glb'))), ...(await outputs(f('exaggerate-norm.glb'))) };
  const kinds = new Set(Object.values(norm).map((o) => o.type));
  for (const t of [5121, 5123, 5126]) assert.ok(kinds.has(t), `a clip stored as ${t}: ${[...kinds]}`);

  // inspect says so; the editing commands read the clips as sample does.
  const info = JSON.parse(morphkit('inspect', f('curves-norm.glb'), '--json').stdout);
  for (const a of info.animations) assert.equal(a.normalizedOutputs, norm[a.name].type !== 5126, a.name);
  const sampled = sampleByTarget(f('curves-norm.glb'), FPS);
  // targets --reorder: the clips follow the targets.
  const names = info.meshes[0].targets.map((t) => t.name);
  const reordered = [...names].reverse();
  let r = morphkit('targets', f('curves-norm.glb'), '-o', f('reordered.glb'), '--reorder', reordered.join(','));
  assert.equal(r.code, 0, r.stderr);
  assertValid(f('reordered.glb'));
  assert.ok(maxDiff(sampled, sampleByTarget(f('reordered.glb'), FPS)) <= 1e-6, 'targets --reorder');
  // animate: a clip added, the normalized ones kept as they were.
  r = morphkit('animate', f('curves-norm.glb'), '-o', f('animated.glb'), '--timeline', EXAGGERATE);
  assert.equal(r.code, 0, r.stderr);
  assertValid(f('animated.glb'));
  const animated = sampleByTarget(f('animated.glb'), FPS);
  assert.ok(maxDiff(sampled, animated) <= 1e-6, 'animate keeps the normalized clips');
  // extract: the clips as a timeline; rebuilt float, they sample as the normalized file does.
  r = morphkit('extract', f('curves-norm.glb'), '-o', f('x'));
  assert.equal(r.code, 0, r.stderr);
  const clipsJson = readdirSync(f('x')).includes('clips.json') ? 'clips.json' : readdirSync(f('x')).find((n) => n.endsWith('.json'));
  assert.ok(clipsJson, 'extract wrote a timeline');
  build(path.join(f('x'), 'neutral.obj'), '--targets-dir', f('x'), '--timeline', path.join(f('x'), clipsJson), '-o', f('rebuilt.glb'));
  assertValid(f('rebuilt.glb'));
  const rebuilt = sampleByTarget(f('rebuilt.glb'), FPS);
  const d = maxDiff(sampled, rebuilt);
  console.log(`# extract -> build: ${d.toExponential(2)} from the normalized file's sample`);
  assert.ok(d <= 1e-5, `extract round trip: ${d}`);
});

test('a capture take stored normalized: within the fit tolerance at every row, measured from the file', () => {
  const dir = tempDir('morphkit-weights-take-');
  // --clamp: within [0, 1], as ARKit writes its weights (the unclamped take reaches 1.3: float).
  const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/make_take.mjs'), dir, '--seconds', '2', '--fps', '60', '--clamp'],
    { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const take = path.join(dir, 'take.csv');
  const rig = [path.join(dir, 'rig/neutral.obj'), '--targets-dir', path.join(dir, 'rig'), '--capture', take];
  const errorOf = (file) => {
    const e = spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/take_error.mjs'), take, file, '--fps', '60'], { encoding: 'utf8' });
    assert.equal(e.status, 0, e.stderr);
    return JSON.parse(e.stdout).maxError;
  };
  for (const fit of ['linear', 'none', 'hermite']) {
    const float = path.join(dir, `${fit}-float.glb`), norm = path.join(dir, `${fit}-norm.glb`);
    build(...rig, '--fit', fit, '-o', float);
    build(...rig, '--fit', fit, '--weight-outputs', 'normalized', '--compress', 'meshopt', '--meshopt-extension', 'khr', '-o', norm);
    assertValid(float, norm);
    const e = errorOf(norm);
    const sizes = [float, norm].map((x) => JSON.parse(morphkit('inspect', x, '--json').stdout));
    const kind = sizes[1].animations[0].normalizedOutputs ? 'normalized' : 'float';
    console.log(`# take, --fit ${fit}: largest error against the rows ${e.toExponential(3)} (${kind} outputs; float file ${errorOf(float).toExponential(3)})`);
    assert.ok(e <= 1e-3 + 1e-7, `--fit ${fit}: ${e}`);
    if (fit !== 'hermite') assert.equal(kind, 'normalized', `--fit ${fit}`);
  }
});
