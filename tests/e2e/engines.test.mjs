// Engine presets (docs/engines.md, issue 15): `build --target-engine NAME` writes what that engine
// reads correctly. For each engine available here, the weights that engine plays from the preset's
// output are compared with `morphkit sample` of the same file (the spec's evaluation), within 1e-4
// at every frame of every clip of samples/timelines/curves.json (step, linear, Catmull-Rom, cubic
// and a cross-fade). The same clips without the preset are measured too, so the table's figures of
// what goes wrong come from this test. Every output goes through the Khronos validator.
//   three.js: tools/js/three_load.mjs (GLTFLoader + AnimationMixer in Node)
//   Blender:  tools/blender/sample_weights.py (its glTF importer; F-curves evaluated)
//   assimp:   build/morphkit_assimp_weights (tools/assimp; libassimp's keys, interpolated linearly
//             as an application does: assimp's morph keys carry no interpolation mode)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, BIN, HEAD, build, morphkit, tempDir, assertValid, threeLoad, sampleByTarget } from './lib.mjs';

const TOL = 1e-4;
const FPS = 24;
const CURVES = path.join(ROOT, 'samples/timelines/curves.json');
const HEAD_ARGS = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', CURVES];

const haveBlender = !spawnSync('blender', ['--version'], { encoding: 'utf8' }).error;
const blenderSkip = haveBlender ? false : 'skipped: blender is not installed (tools/packages.txt)';
const ASSIMP = path.join(path.dirname(BIN), 'morphkit_assimp_weights');
const assimpSkip = existsSync(ASSIMP) ? false
  : `skipped: ${ASSIMP} is absent (built when libassimp-dev from tools/packages.txt is installed)`;

const sampled = (file) => sampleByTarget(file, FPS);

// Largest |engine - sample| over every clip, frame and target; a clip or target the engine lacks fails.
function maxDiff(want, got, engine, clips = Object.keys(want)) {
  let worst = 0;
  for (const clip of clips) {
    assert.ok(got[clip], `${engine}: no clip ${clip}; has ${Object.keys(got)}`);
    for (const [name, w] of Object.entries(want[clip].byTarget)) {
      const g = got[clip][name];
      assert.ok(g, `${engine} ${clip}: no target ${name}`);
      assert.equal(g.length, w.length, `${engine} ${clip} ${name}: frames`);
      for (let k = 0; k < w.length; k++) worst = Math.max(worst, Math.abs(g[k] - w[k]));
    }
  }
  return worst;
}

// `want` with every weight clamped to [lo, hi]: what an engine that clamps plays.
function clampedTo(want, clips, lo, hi) {
  return Object.fromEntries(clips.map((c) => [c, { times: want[c].times,
    byTarget: Object.fromEntries(Object.entries(want[c].byTarget).map(([n, w]) => [n, w.map((x) => Math.min(hi, Math.max(lo, x)))])) }]));
}

function buildFor(dir, name, ...extra) {
  const file = path.join(dir, `${name}.glb`);
  build(...HEAD_ARGS, ...extra, '-o', file);
  assertValid(file);
  return file;
}

// inspect --target-engine: warnings about the file for that engine (none for a preset's own output).
function engineWarnings(file, engine) {
  const r = morphkit('inspect', file, '--target-engine', engine);
  assert.equal(r.code, 0, r.stderr);
  return r.stderr.split('\n').filter((l) => l.startsWith('morphkit: warning: '));
}

// --- three.js -------------------------------------------------------------------------------------

function threeWeights(file) {
  const r = threeLoad(file, '--sample', '--fps', String(FPS));
  const names = r.meshes[0].targetNames;
  const out = {};
  for (const [clip, frames] of Object.entries(r.samples)) {
    out[clip] = {};
    names.forEach((n, i) => { out[clip][n] = frames.map((f) => f[i]); });
  }
  return out;
}

test('web preset: three.js plays every clip as morphkit sample does, quantized and meshopt too', () => {
  const dir = tempDir('morphkit-engines-');
  for (const [name, extra] of [['web', []], ['web-compact', ['--quantize', '--compress', 'meshopt']]]) {
    const file = buildFor(dir, name, '--target-engine', 'web', ...extra);
    const d = maxDiff(sampled(file), threeWeights(file), `three.js ${name}`);
    console.log(`# three.js ${name}: largest weight difference to morphkit sample ${d.toExponential(2)}`);
    assert.ok(d <= TOL, `three.js ${name}: off by ${d}`);
    assert.deepEqual(engineWarnings(file, 'web'), []);
  }
});

// --- Blender --------------------------------------------------------------------------------------

function blenderWeights(file, want, dir) {
  const times = path.join(dir, `${path.basename(file)}.times.json`);
  writeFileSync(times, JSON.stringify(Object.fromEntries(Object.entries(want).map(([c, v]) => [c, v.times]))));
  const r = spawnSync('blender', ['-b', '--factory-startup', '--python', path.join(ROOT, 'tools/blender/sample_weights.py'),
    '--', file, times], { encoding: 'utf8', timeout: 300000, maxBuffer: 1 << 26 });
  const line = (r.stdout || '').split('\n').find((l) => l.startsWith('MORPHKIT_RESULT '));
  assert.ok(line, `no result from Blender for ${file}:\n${r.stdout}\n${r.stderr}`);
  const result = JSON.parse(line.slice('MORPHKIT_RESULT '.length));
  assert.equal(result.status, 'loaded', `Blender: ${result.error}`);
  return result.clips;
}

test('blender preset: Blender plays every clip within 1e-4 of morphkit sample; without it cubic clips are off', { skip: blenderSkip }, () => {
  const dir = tempDir('morphkit-engines-blender-');
  for (const [name, extra] of [['blender', []], ['blender-quantized', ['--quantize']]]) {
    const file = path.join(dir, `${name}.glb`);
    const built = build(...HEAD_ARGS, '--target-engine', 'blender', ...extra, '-o', file);
    assertValid(file);
    const want = sampled(file), got = blenderWeights(file, want, dir);
    // Blender 3.4 plays a shape key within its slider range, which its importer leaves at [0, 1]:
    // the Catmull-Rom clip's undershoot plays as 0. The build warns; that clip matches the sample
    // clamped to [0, 1], every other clip the sample itself.
    assert.match(built.stderr, /animation 'wince-catmull-rom' keys weights down to -0\.08889: Blender 3\.4\.1 misreads it: weights below 0 play as 0/);
    const outside = ['wince-catmull-rom'], exact = Object.keys(want).filter((c) => !outside.includes(c));
    const d = maxDiff(want, got, `Blender ${name}`, exact);
    const dc = maxDiff(clampedTo(want, outside, 0, 1), got, `Blender ${name} clamped`);
    console.log(`# Blender ${name}: largest weight difference to morphkit sample ${d.toExponential(2)} (${exact.join(', ')}); ` +
      `${outside}: ${maxDiff(want, got, 'Blender', outside).toFixed(4)}, ${dc.toExponential(2)} from the sample clamped to [0, 1]`);
    assert.ok(d <= TOL, `Blender ${name}: off by ${d}`);
    assert.ok(dc <= TOL, `Blender ${name} clamped: off by ${dc}`);
    assert.deepEqual(engineWarnings(file, 'blender').length, 1);
  }
  // The same clips as authored (CUBICSPLINE): Blender flattens the tangents.
  const plain = buildFor(dir, 'plain');
  const want = sampled(plain), got = blenderWeights(plain, want, dir);
  for (const clip of Object.keys(want)) {
    const d = maxDiff(want, got, 'Blender plain', [clip]);
    console.log(`# Blender without the preset, clip ${clip}: off by ${d.toFixed(4)}`);
  }
  assert.ok(maxDiff(want, got, 'Blender plain', ['frown-cubic']) > 0.01, 'Blender read CUBICSPLINE right: revise docs/engines.md');
  assert.ok(maxDiff(want, got, 'Blender plain', ['blink-step', 'smile-linear']) <= TOL);
  assert.match(engineWarnings(plain, 'blender').join('\n'), /animation 'frown-cubic' is CUBICSPLINE with tangents: Blender 3\.4\.1 misreads it/);
  // Options Blender misreads are refused, with the reason.
  const r = morphkit('build', ...HEAD_ARGS, '--target-engine', 'blender', '--compress', 'meshopt', '-o', path.join(dir, 'x.glb'));
  assert.equal(r.code, 2, r.stderr);
  assert.match(r.stderr, /--target-engine blender: --compress meshopt is misread by Blender 3\.4\.1 \(EXT_meshopt_compression files are refused\)/);
  assert.ok(!existsSync(path.join(dir, 'x.glb')));
});

// Hermite keys (zero tangents) in Blender: its importer drops the tangents and gives each key an
// automatic clamped handle, flat at a peak, a trough or beside a plateau, sloped at a key between
// its neighbours. 'rise-hermite' (0 -> 0.5 -> 1: frame 20 samples 0.6296) has such a key;
// 'hold-hermite' (0 -> 1 -> 1 -> 0.2, uneven intervals) has none. inspect --target-engine blender
// must warn about the first only, and the preset's output must play both within 1e-4.
const HERMITE = { fps: 24, clips: [
  { name: 'rise-hermite', interpolation: 'hermite', keys: [{ frame: 0, weights: {} },
    { frame: 12, weights: { happiness: 0.5 } }, { frame: 36, weights: { happiness: 1 } }] },
  { name: 'hold-hermite', interpolation: 'hermite', keys: [{ frame: 0, weights: {} },
    { frame: 5, weights: { surprise: 1 } }, { frame: 14, weights: { surprise: 1 } }, { frame: 24, weights: { surprise: 0.2 } }] },
] };

test('Blender and Hermite keys: a key between its neighbours plays off (inspect fails); peaks and plateaus play right; the preset plays both', { skip: blenderSkip }, () => {
  const dir = tempDir('morphkit-engines-hermite-');
  const timeline = path.join(dir, 'hermite.json');
  writeFileSync(timeline, JSON.stringify(HERMITE));
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', timeline];
  const plain = path.join(dir, 'hermite.glb');
  build(...args, '-o', plain);
  assertValid(plain);
  const want = sampled(plain), got = blenderWeights(plain, want, dir);
  const rise = maxDiff(want, got, 'Blender', ['rise-hermite']), hold = maxDiff(want, got, 'Blender', ['hold-hermite']);
  const f20 = { sample: want['rise-hermite'].byTarget.happiness[20], blender: got['rise-hermite'].happiness[20] };
  console.log(`# Blender, Hermite keys: rise-hermite (a key between its neighbours) off by ${rise.toFixed(4)} ` +
    `(frame 20: ${f20.blender.toFixed(4)} against the sample's ${f20.sample.toFixed(4)}); hold-hermite (peaks and plateaus) ${hold.toExponential(2)}`);
  assert.ok(rise > TOL, 'Blender plays Hermite keys between their neighbours right: revise engines.cpp and docs/engines.md');
  assert.ok(hold <= TOL, `Blender hold-hermite: off by ${hold}`);
  const r = morphkit('inspect', plain, '--target-engine', 'blender', '--warnings-as-errors');
  assert.equal(r.code, 5, r.stderr);
  assert.match(r.stderr, /animation 'rise-hermite' is CUBICSPLINE with keys between their neighbours: Blender 3\.4\.1 misreads it/);
  assert.doesNotMatch(r.stderr, /hold-hermite/);
  // The preset bakes both to LINEAR keys: Blender plays them as the sample does.
  const preset = path.join(dir, 'hermite-blender.glb');
  build(...args, '--target-engine', 'blender', '-o', preset);
  assertValid(preset);
  const pw = sampled(preset), pd = maxDiff(pw, blenderWeights(preset, pw, dir), 'Blender preset');
  const againstPlain = maxDiff(want, blenderWeights(preset, pw, dir), 'Blender preset vs the Hermite sample');
  // Against the Hermite file's sample the difference is the 60 fps bake's own (LINEAR keys between
  // which the curve bends; evaluated at 24 fps, half the frames fall between keys), not Blender's.
  console.log(`# Blender preset, Hermite clips: off by ${pd.toExponential(2)} from its sample; the bake is ${againstPlain.toExponential(2)} from the Hermite file's sample`);
  assert.ok(pd <= TOL, `Blender preset: ${pd}`);
  assert.ok(againstPlain < 0.01, `the bake: ${againstPlain}`);
  assert.deepEqual(engineWarnings(preset, 'blender'), []);
});

// --- assimp ---------------------------------------------------------------------------------------

function assimpImport(file) {
  const r = spawnSync(ASSIMP, [file], { encoding: 'utf8', maxBuffer: 1 << 26 });
  return JSON.parse(r.stdout);
}

// assimp's keys for each clip, interpolated linearly at `times` (clamped outside), by target name.
function assimpWeights(scene, want) {
  const names = scene.meshes[0].targets.map((t) => t.name);
  const out = {};
  for (const anim of scene.animations) {
    if (!want[anim.name] || anim.channels.length === 0) continue;
    const keys = anim.channels[0].keys;
    const weightAt = (key, i) => { const j = key.values.indexOf(i); return j < 0 ? 0 : key.weights[j]; };
    out[anim.name] = {};
    names.forEach((n, i) => {
      out[anim.name][n] = want[anim.name].times.map((t) => {
        if (t <= keys[0].time) return weightAt(keys[0], i);
        const k = keys.findIndex((key) => key.time > t);
        if (k < 0) return weightAt(keys[keys.length - 1], i);
        const a = keys[k - 1], b = keys[k], s = (t - a.time) / (b.time - a.time);
        return weightAt(a, i) * (1 - s) + weightAt(b, i) * s;
      });
    });
  }
  return out;
}

test('assimp preset: assimp reads the targets and plays every clip within 1e-4 of morphkit sample', { skip: assimpSkip }, () => {
  const dir = tempDir('morphkit-engines-assimp-');
  const file = path.join(dir, 'assimp.glb');
  const built = build(...HEAD_ARGS, '--target-engine', 'assimp', '-o', file);
  assertValid(file);
  const scene = assimpImport(file);
  assert.equal(scene.status, 'loaded', scene.error);
  // Positions: each target's largest displacement as inspect reads the file.
  const info = JSON.parse(morphkit('inspect', file, '--json').stdout);
  const moved = Object.fromEntries(scene.meshes.flatMap((m) => m.targets).map((t) => [t.name, 0]));
  for (const m of scene.meshes) for (const t of m.targets) moved[t.name] = Math.max(moved[t.name], t.maxDisplacement);
  for (const t of info.meshes[0].targets)
    assert.ok(Math.abs(moved[t.name] - t.maxDisplacement) <= 1e-6, `assimp ${t.name}: ${moved[t.name]} vs ${t.maxDisplacement}`);
  const want = sampled(file), got = assimpWeights(scene, want);
  // STEP clips are LINEAR holds in the preset's output (assimp's morph keys have no interpolation
  // mode), so every clip is compared at every frame.
  assert.deepEqual(info.animations.find((a) => a.name === 'blink-step').interpolations, ['LINEAR']);
  const smooth = Object.keys(want);
  // assimp 5.2 reads a weight below 0 as 0 (its glTF importer clamps): the preset cannot change an
  // authored undershoot, so the build warns, and those clips match the sample clamped at 0.
  const undershoot = info.animations.filter((a) => a.minWeight < 0).map((a) => a.name);
  assert.deepEqual(undershoot, ['wince-catmull-rom']);
  assert.match(built.stderr, /^morphkit: warning: .*assimp\.glb: animation 'wince-catmull-rom' keys weights down to -0\.08889: assimp 5\.2\.5 misreads it: weights below 0 are read as 0/m);
  const exact = smooth.filter((c) => !undershoot.includes(c));
  const d = maxDiff(want, got, 'assimp', exact);
  console.log(`# assimp preset: largest weight difference to morphkit sample ${d.toExponential(2)} (${exact.join(', ')})`);
  assert.ok(d <= TOL, `assimp: off by ${d}`);
  const dc = maxDiff(clampedTo(want, undershoot, 0, Infinity), got, 'assimp clamped');
  const raw = maxDiff(want, got, 'assimp raw', undershoot);
  console.log(`# assimp preset, ${undershoot}: off by ${raw.toFixed(4)}, by ${dc.toExponential(2)} from the sample clamped at 0`);
  assert.ok(dc <= TOL, `assimp clamped: off by ${dc}`);
  assert.deepEqual(engineWarnings(file, 'assimp').map((l) => l.replace(/^.*?: animation/, 'animation')),
    ["animation 'wince-catmull-rom' keys weights down to -0.08889: assimp 5.2.5 misreads it: weights below 0 are read as 0; author the clip within [0, 1] (linear and Hermite keys within [0, 1] stay within it)"]);

  // Without the preset: CUBICSPLINE clips and quantized positions, measured.
  const plain = buildFor(dir, 'plain');
  const pw = sampled(plain), ps = assimpImport(plain);
  const cubic = maxDiff(pw, assimpWeights(ps, pw), 'assimp plain', ['wince-catmull-rom', 'frown-cubic']);
  const step = maxDiff(pw, assimpWeights(ps, pw), 'assimp plain', ['blink-step']);
  console.log(`# assimp without the preset: CUBICSPLINE clips off by ${cubic.toFixed(4)}; blink-step (STEP keys interpolated linearly) by ${step.toFixed(4)}`);
  assert.ok(cubic > 0.01, 'assimp read CUBICSPLINE right: revise docs/engines.md');
  assert.ok(step > 0.1, 'assimp STEP keys played as steps: revise docs/engines.md');
  assert.match(engineWarnings(plain, 'assimp').join('\n'), /animation 'blink-step' is STEP: assimp 5\.2\.5 misreads it/);
  const quantized = assimpImport(buildFor(dir, 'quantized', '--quantize'));
  const extent = (s) => Math.max(...s.meshes.map((m) => m.maxAbsCoordinate));
  console.log(`# assimp --quantize: largest |coordinate| ${extent(quantized).toFixed(1)} (float: ${extent(scene).toFixed(4)})`);
  assert.ok(extent(quantized) > 10 * extent(scene), 'assimp read KHR_mesh_quantization right: revise docs/engines.md');
  const meshopt = assimpImport(buildFor(dir, 'meshopt', '--quantize', '--compress', 'meshopt'));
  console.log(`# assimp --compress meshopt: ${meshopt.status}${meshopt.error ? `: ${meshopt.error}` : ''}`);
  assert.match(engineWarnings(plain, 'assimp').join('\n'), /CUBICSPLINE: assimp 5\.2\.5 misreads it/);
  const r = morphkit('build', ...HEAD_ARGS, '--target-engine', 'assimp', '--quantize', '-o', path.join(dir, 'x.glb'));
  assert.equal(r.code, 2, r.stderr);
  assert.match(r.stderr, /--quantize is misread by assimp 5\.2\.5/);

  // Draco: Debian's libassimp5 links libdraco, so the preset allows it. Geometry against inspect of
  // the same file (which decodes it) and against the float build; weights against the sample.
  const dracoFile = path.join(dir, 'draco.glb');
  const dracoBuilt = build(...HEAD_ARGS, '--target-engine', 'assimp', '--compress', 'draco', '-o', dracoFile);
  assertValid(dracoFile);
  assert.doesNotMatch(dracoBuilt.stderr, /KHR_draco|--compress draco/);
  assert.deepEqual(engineWarnings(dracoFile, 'assimp').map((l) => l.replace(/^.*?: animation/, 'animation')),
    engineWarnings(file, 'assimp').map((l) => l.replace(/^.*?: animation/, 'animation')));
  const ds = assimpImport(dracoFile);
  assert.equal(ds.status, 'loaded', ds.error);
  const dinfo = JSON.parse(morphkit('inspect', dracoFile, '--json').stdout);
  const dmoved = {};
  for (const m of ds.meshes) for (const t of m.targets) dmoved[t.name] = Math.max(dmoved[t.name] ?? 0, t.maxDisplacement);
  let dgeom = 0, dfloat = 0;
  for (const t of dinfo.meshes[0].targets) {
    dgeom = Math.max(dgeom, Math.abs(dmoved[t.name] - t.maxDisplacement));
    dfloat = Math.max(dfloat, Math.abs(dmoved[t.name] - info.meshes[0].targets.find((x) => x.name === t.name).maxDisplacement));
  }
  const dw = sampled(dracoFile), dgot = assimpWeights(ds, dw);
  const dweights = maxDiff(dw, dgot, 'assimp draco', exact);
  const dclamped = maxDiff(clampedTo(dw, undershoot, 0, Infinity), dgot, 'assimp draco clamped', undershoot);
  console.log(`# assimp --compress draco: target displacements within ${dgeom.toExponential(2)} of inspect of the file ` +
    `(${dfloat.toExponential(2)} of the float build); weights ${dweights.toExponential(2)} from morphkit sample (${undershoot}: ${dclamped.toExponential(2)} from it clamped at 0)`);
  assert.ok(dgeom <= 1e-6, `assimp draco geometry: ${dgeom}`);
  assert.ok(dweights <= TOL && dclamped <= TOL, `assimp draco weights: ${dweights}, ${dclamped}`);
});

// --- weights outside [0, 1] -------------------------------------------------------------------------

// glTF allows any weight; samples/timelines/exaggerate.json keys happiness to 1.5 and surprise to
// -0.5 (LINEAR, so every preset writes it as keyed). Measured: three.js plays it as keyed; Blender
// plays it within the shape keys' slider range [0, 1]; assimp reads weights below 0 as 0 and keeps
// those above 1. Each build warns about exactly what its engine misreads.
test('weights outside [0, 1]: three.js as keyed, Blender within [0, 1], assimp clamps at 0 only', () => {
  const dir = tempDir('morphkit-engines-outside-');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', path.join(ROOT, 'samples/timelines/exaggerate.json')];
  const clip = ['exaggerate-linear'];
  const file = (name) => path.join(dir, `${name}.glb`);

  build(...args, '--target-engine', 'web', '-o', file('web'));
  assertValid(file('web'));
  const want = sampled(file('web'));
  assert.ok(Math.max(...want[clip].byTarget.happiness) >= 1.5 - 1e-6 && Math.min(...want[clip].byTarget.surprise) <= -0.5 + 1e-6);
  const three = maxDiff(want, threeWeights(file('web')), 'three.js outside');
  console.log(`# weights outside [0, 1], three.js: off by ${three.toExponential(2)} from morphkit sample`);
  assert.ok(three <= TOL);

  if (haveBlender) {
    const built = build(...args, '--target-engine', 'blender', '-o', file('blender'));
    assertValid(file('blender'));
    assert.match(built.stderr, /keys weights up to 1\.5: Blender 3\.4\.1 misreads it: weights above 1 play as 1/);
    assert.match(built.stderr, /keys weights down to -0\.5: Blender 3\.4\.1 misreads it: weights below 0 play as 0/);
    const w = sampled(file('blender')), got = blenderWeights(file('blender'), w, dir);
    const raw = maxDiff(w, got, 'Blender outside'), clamped = maxDiff(clampedTo(w, clip, 0, 1), got, 'Blender outside clamped');
    console.log(`# weights outside [0, 1], Blender: off by ${raw.toFixed(4)} from morphkit sample, ${clamped.toExponential(2)} from it clamped to [0, 1]`);
    assert.ok(raw > 0.4 && clamped <= TOL, `Blender: ${raw}, ${clamped}`);
  }
  if (!assimpSkip) {
    const built = build(...args, '--target-engine', 'assimp', '-o', file('assimp'));
    assertValid(file('assimp'));
    assert.match(built.stderr, /keys weights down to -0\.5: assimp 5\.2\.5 misreads it: weights below 0 are read as 0/);
    assert.doesNotMatch(built.stderr, /weights up to 1\.5: assimp/);
    const w = sampled(file('assimp')), got = assimpWeights(assimpImport(file('assimp')), w);
    const above = maxDiff(clampedTo(w, clip, 0, Infinity), got, 'assimp outside clamped at 0');
    const both = maxDiff(clampedTo(w, clip, 0, 1), got, 'assimp outside clamped to [0, 1]');
    console.log(`# weights outside [0, 1], assimp: ${above.toExponential(2)} from morphkit sample clamped at 0; ${both.toFixed(4)} from it clamped to [0, 1]`);
    assert.ok(above <= TOL && both > 0.4, `assimp: ${above}, ${both}`);
  }
});

// --- KTX2 textures ----------------------------------------------------------------------------------

// KHR_texture_basisu files from tools/js/make_facecap_like.mjs, on a float build: one that requires
// the extension (KTX2 only, as three.js's facecap.glb) and one with a PNG fallback (extensionsUsed
// only). Measured: Blender refuses the first and loads the second; assimp drops the KTX2 textures of
// the first and keeps the fallback of the second. inspect --target-engine warns about the first only.
test('KTX2 textures: Blender and assimp misread a file that requires KHR_texture_basisu, read one with a PNG fallback', () => {
  const dir = tempDir('morphkit-engines-ktx2-');
  const plain = path.join(dir, 'plain.glb'), required = path.join(dir, 'required.glb'), fallback = path.join(dir, 'fallback.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '12', '-o', plain);
  for (const [out, extra] of [[required, []], [fallback, ['--fallback']]]) {
    const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/make_facecap_like.mjs'), ...extra, plain, out], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    assertValid(out);  // KTX2 images checked by tools/js/basisu_check.mjs
  }
  for (const engine of ['blender', 'assimp']) {
    assert.match(engineWarnings(required, engine).join('\n'), new RegExp(`KHR_texture_basisu \\(KTX2 textures, required: no PNG or JPEG fallback\\): ${engine === 'blender' ? 'Blender 3\\.4\\.1' : 'assimp 5\\.2\\.5'} misreads it`));
    assert.deepEqual(engineWarnings(fallback, engine), []);
  }
  assert.deepEqual(engineWarnings(required, 'web'), []);
  // three.js in Node (no KTX2Loader there) reads the fallback file through its PNG; the KTX2-only
  // file is read in the browser with KTX2Loader (e2e_viewer).
  assert.equal(threeLoad(fallback).meshes[0].targetCount, 6);
  const info = JSON.parse(morphkit('inspect', required, '--json').stdout);
  assert.deepEqual(info.extensionsRequired, ['KHR_texture_basisu']);

  if (haveBlender) {
    const load = (file) => {
      const times = path.join(dir, 'times.json');
      writeFileSync(times, '{}');
      const r = spawnSync('blender', ['-b', '--factory-startup', '--python', path.join(ROOT, 'tools/blender/sample_weights.py'), '--', file, times],
        { encoding: 'utf8', timeout: 300000, maxBuffer: 1 << 26 });
      return JSON.parse((r.stdout || '').split('\n').find((l) => l.startsWith('MORPHKIT_RESULT ')).slice('MORPHKIT_RESULT '.length));
    };
    const refused = load(required), loaded = load(fallback);
    console.log(`# Blender, KTX2 required: ${refused.status}${refused.error ? ` (${refused.error})` : ''}; with a PNG fallback: ${loaded.status}`);
    assert.equal(refused.status, 'error');
    assert.match(refused.error, /KHR_texture_basisu is not available/, 'Blender reads KHR_texture_basisu now: revise docs/engines.md');
    assert.equal(loaded.status, 'loaded', loaded.error);
  }
  const assimpInfo = spawnSync('assimp', ['info', required], { encoding: 'utf8' });
  if (!assimpInfo.error) {
    const embedded = (file) => Number(/Textures \(embed\.\):\s*(\d+)/.exec(spawnSync('assimp', ['info', file], { encoding: 'utf8' }).stdout)?.[1]);
    const counts = { plain: embedded(plain), required: embedded(required), fallback: embedded(fallback) };
    console.log(`# assimp info, embedded textures: ${JSON.stringify(counts)}`);
    assert.ok(counts.plain >= 1 && counts.fallback === counts.plain, JSON.stringify(counts));
    assert.equal(counts.required, 0, 'assimp keeps KTX2 textures now: revise docs/engines.md');
  }
});

// --- inspect's displacement scale ---------------------------------------------------------------------

// "max displacement" includes the scale of the node that uses the mesh; inspect says which.
const MORPH_CUBE = '/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf';
test('inspect names the node scale its max displacement includes (AnimatedMorphCube: node 0, 100)', { skip: existsSync(MORPH_CUBE) ? false : `${MORPH_CUBE} is absent (Debian's assimp-testmodels)` }, () => {
  const text = morphkit('inspect', MORPH_CUBE);
  assert.equal(text.code, 0, text.stderr);
  assert.match(text.stdout, /max displacement: POSITION deltas times node 0's scale \(100, 100, 100\)/);
  const info = JSON.parse(morphkit('inspect', MORPH_CUBE, '--json').stdout);
  assert.equal(info.meshes[0].displacementScaleNode, 0);
  assert.deepEqual(info.meshes[0].displacementScale, [100, 100, 100]);
  const d = info.meshes[0].targets[0].maxDisplacement;
  console.log(`# AnimatedMorphCube target 0: max displacement ${d.toFixed(4)} (node scale 100 included)`);
  assert.ok(Math.abs(d - 1.893) < 1e-3, `${d}`);
  const dir = tempDir('morphkit-engines-scale-');
  const file = buildFor(dir, 'head');
  assert.match(morphkit('inspect', file).stdout, /max displacement: POSITION deltas in the mesh's own units \(no node scale\)/);
});

// --- a capture take ------------------------------------------------------------------------------------

// A synthetic Live Link Face take (tools/bench/make_take.mjs: 52 channels, blinks, noise; 10 s here,
// the benchmark's 2 minutes take Blender minutes) on its 52-target grid rig. The presets fit it
// LINEAR: Blender and assimp must play it within 1e-4 of morphkit sample. The take's weights are
// clamped to [0, 1] first: the engines' own clamping of weights outside it (keys clamped before
// interpolation) is the weights-outside test's subject, not this one's. The default Hermite fit
// is measured in each (tangents: Blender computes its own handles, assimp mixes the values up).
test('a capture take: the blender and assimp presets play within 1e-4; the Hermite fit is off in both', { skip: blenderSkip || assimpSkip }, () => {
  const dir = tempDir('morphkit-engines-take-');
  const made = spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/make_take.mjs'), dir, '--seconds', '10'], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  const take = path.join(dir, 'take.csv');
  const lines = readFileSync(take, 'utf8').trim().split('\n');
  writeFileSync(take, [lines[0], ...lines.slice(1).map((l) => l.split(',').map((v, c) => (c < 2 ? v : String(Math.min(1, Math.max(0, Number(v)))))).join(','))].join('\n') + '\n');
  const args = [path.join(dir, 'rig', 'neutral.obj'), '--targets-dir', path.join(dir, 'rig'), '--capture', take];
  const file = (name) => path.join(dir, `${name}.glb`);
  for (const name of ['hermite', 'blender', 'assimp']) {
    build(...args, ...(name === 'hermite' ? [] : ['--target-engine', name]), '-o', file(name));
    assertValid(file(name));
  }
  const figures = {};
  for (const name of ['hermite', 'blender']) {
    const want = sampled(file(name)), clips = Object.keys(want);
    figures[`Blender ${name}`] = maxDiff(name === 'hermite' ? clampedTo(want, clips, 0, 1) : want, blenderWeights(file(name), want, dir), `Blender ${name}`);
  }
  for (const name of ['hermite', 'assimp']) {
    const want = sampled(file(name)), clips = Object.keys(want);
    figures[`assimp ${name}`] = maxDiff(name === 'hermite' ? clampedTo(want, clips, 0, Infinity) : want, assimpWeights(assimpImport(file(name)), want), `assimp ${name}`);
  }
  console.log(`# capture take (10 s, 52 channels, within [0, 1]; the Hermite fit against the sample clamped as each engine clamps): ${Object.entries(figures).map(([k, v]) => `${k} ${v.toExponential(2)}`).join('; ')}`);
  assert.ok(figures['Blender blender'] <= TOL && figures['assimp assimp'] <= TOL, JSON.stringify(figures));
  assert.ok(figures['Blender hermite'] > TOL && figures['assimp hermite'] > TOL, `the Hermite fit plays right now: revise docs/engines.md ${JSON.stringify(figures)}`);
  assert.match(engineWarnings(file('hermite'), 'blender').join('\n'), /is CUBICSPLINE with tangents: Blender 3\.4\.1 misreads it/);
  assert.deepEqual(engineWarnings(file('blender'), 'blender'), []);
  assert.deepEqual(engineWarnings(file('assimp'), 'assimp'), []);
});

// --- normalized weight outputs --------------------------------------------------------------------

// --weight-outputs normalized (docs/compression.md, "Compact animation"): the curves.json clips baked
// to LINEAR keys at 60 fps (which every engine here plays right when float) with their weights
// outputs stored as normalized integers (UNSIGNED_BYTE, UNSIGNED_SHORT, SHORT for the Catmull-Rom
// clip's undershoot). Each engine's weights against morphkit sample, clamped as that engine clamps
// (Blender to [0, 1], assimp at 0; measured above). What an engine misreads here its preset turns
// off (--weight-outputs float) and inspect --target-engine warns about.
test('normalized weight outputs: three.js reads them; Blender and assimp as measured; presets turn them off where misread', () => {
  const dir = tempDir('morphkit-engines-normalized-');
  const file = path.join(dir, 'normalized.glb');
  build(...HEAD_ARGS, '--bake', '60', '--weight-outputs', 'normalized', '-o', file);
  assertValid(file);
  const info = JSON.parse(morphkit('inspect', file, '--json').stdout);
  const normalized = info.animations.filter((a) => a.normalizedOutputs).map((a) => a.name);
  assert.deepEqual(normalized, info.animations.map((a) => a.name), 'every baked clip is within [-1, 1]');
  const want = sampled(file), clips = Object.keys(want);
  const three = maxDiff(want, threeWeights(file), 'three.js normalized');
  console.log(`# normalized weight outputs, three.js: off by ${three.toExponential(2)} from morphkit sample`);
  assert.ok(three <= 1e-5, `three.js: ${three}`);
  assert.deepEqual(engineWarnings(file, 'web'), []);
  if (haveBlender) {
    const got = blenderWeights(file, want, dir);
    const d = maxDiff(clampedTo(want, clips, 0, 1), got, 'Blender normalized');
    console.log(`# normalized weight outputs, Blender: off by ${d.toExponential(2)} from morphkit sample clamped to [0, 1]`);
    assert.ok(d <= TOL, `Blender: ${d}`);
    assert.ok(!engineWarnings(file, 'blender').some((w) => /as normalized integers/.test(w)));
  }
  if (!assimpSkip) {
    const got = assimpWeights(assimpImport(file), want);
    const d = maxDiff(clampedTo(want, clips, 0, Infinity), got, 'assimp normalized');
    console.log(`# normalized weight outputs, assimp: off by ${d.toExponential(2)} from morphkit sample clamped at 0`);
    assert.ok(d > 0.1, `assimp read normalized weight outputs right (${d}): revise docs/engines.md and engines.cpp`);
    assert.ok(engineWarnings(file, 'assimp').some((w) => /stores its weights as normalized integers: assimp 5\.2\.5 misreads it/.test(w)));
    const preset = path.join(dir, 'assimp.glb');
    build(...HEAD_ARGS, '--target-engine', 'assimp', '--weight-outputs', 'normalized', '-o', preset);
    assertValid(preset);
    const p = JSON.parse(morphkit('inspect', preset, '--json').stdout);
    assert.ok(p.animations.every((a) => !a.normalizedOutputs), 'the assimp preset writes float outputs');
    assert.ok(maxDiff(clampedTo(sampled(preset), Object.keys(sampled(preset)), 0, Infinity), assimpWeights(assimpImport(preset), sampled(preset)), 'assimp preset') <= TOL);
  }
});
