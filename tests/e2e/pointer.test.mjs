// Per-target clips (KHR_animation_pointer, docs/pointer.md, issue 28). Three clips on the sample
// head's action units (samples/timelines/au/layers.json: a blink on the lids, talking on the jaw and
// lips, a worried brow), built with --animation-channels pointer: every output through the Khronos
// validator and tools/js/pointer_check.mjs; `morphkit sample` gives each clip's own targets and holds
// every other at its default; bad pointer files are refused (exit 3) with the JSON pointer named.
// Engines, measured (docs/engines.md): three.js 0.187.0 with @needle-tools/three-animation-pointer
// 1.0.7, Babylon.js 9.33.1 (headless Chromium), Blender 3.4.1 and assimp 5.2.5 are each asked to play
// the clips; none of them plays a /nodes/{n}/weights/{k} channel (each test asserts what it saw, so a
// version that learns to play them fails here and the table is updated from the new figure).
// With the viewer's shims (tools/viewer/pointer_weights.js for three.js, babylon_pointer_weights.js
// for Babylon.js) both play each clip within 1e-5 of `morphkit sample` at every frame, on every
// primitive, and all three clips at once (each at weight 1) give each target its own clip's weight.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, BIN, HEAD, build, morphkit, tempDir, assertValid, threeLoad, sampleByTarget } from './lib.mjs';
import { readGlb, writeGlb } from '../../tools/viewer/glb.mjs';

const TOL = 1e-5;
const FPS = 24;
const AU = path.join(HEAD, 'au');
const LAYERS = path.join(ROOT, 'samples/timelines/au/layers.json');
const ARGS = [path.join(HEAD, 'neutral.obj'), '--targets-dir', AU, '--timeline', LAYERS];
const dir = tempDir('morphkit-pointer-');
const OWNED = {
  blink: ['AU05_upper_lid_raise', 'AU07_lid_tighten'],
  talk: ['AU26_jaw_drop', 'AU20_lip_stretch', 'AU23_lip_tighten'],
  worry: ['AU01_inner_brow_raise', 'AU04_brow_lower', 'AU15_lip_corner_depress'],
};

function pointerBuild(name, ...extra) {
  const file = path.join(dir, `${name}.glb`);
  build(...ARGS, '--animation-channels', 'pointer', ...extra, '-o', file);
  assertValid(file);
  return file;
}

const sampled = (file) => sampleByTarget(file, FPS);

function maxDiff(want, got, label) {
  let worst = 0;
  for (const [name, w] of Object.entries(want)) {
    assert.ok(got[name], `${label}: no target ${name}`);
    for (let k = 0; k < w.length; k++) {
      assert.ok(k < got[name].length, `${label} ${name}: ${got[name].length} frames, want ${w.length}`);
      worst = Math.max(worst, Math.abs(got[name][k] - w[k]));
    }
  }
  return worst;
}

let file;
test('pointer build: one channel per owned target, KHR_animation_pointer used, validator and pointer check clean', () => {
  file = pointerBuild('layers');
  const { json } = readGlb(file);
  assert.ok(json.extensionsUsed.includes('KHR_animation_pointer'));
  assert.ok(!(json.extensionsRequired ?? []).includes('KHR_animation_pointer'));
  const names = json.meshes[0].extras.targetNames;
  assert.deepEqual(json.meshes[0].weights, names.map(() => 0));  // undriven targets: defined, 0
  for (const anim of json.animations) {
    const pointers = anim.channels.map((c) => {
      assert.equal(c.target.path, 'pointer');
      assert.equal(c.target.node, undefined);
      return c.target.extensions.KHR_animation_pointer.pointer;
    });
    assert.deepEqual(pointers, OWNED[anim.name].map((t) => `/nodes/0/weights/${names.indexOf(t)}`).sort(
      (a, b) => Number(a.split('/').pop()) - Number(b.split('/').pop())), anim.name);
    for (const s of anim.samplers) assert.equal(json.accessors[s.output].type, 'SCALAR');
  }
  const r = morphkit('inspect', file, '--json');
  assert.equal(r.code, 0, r.stderr);
  const counts = Object.fromEntries(JSON.parse(r.stdout).animations.map((a) => [a.name, a.pointerChannels]));
  assert.deepEqual(counts, { blink: 2, talk: 3, worry: 3 });
  const v = morphkit('validate', file);
  assert.equal(v.code, 0, v.stderr);
  assert.match(v.stdout + v.stderr, /8 KHR_animation_pointer channels \(8 on morph weights\).*0 errors/);
});

test('sample: each clip drives its own targets, every other target stays at mesh.weights (0)', () => {
  const want = sampled(file);
  const weights = path.join(dir, 'weights.glb');
  build(...ARGS, '-o', weights);
  assertValid(weights);
  const shared = sampled(weights);
  for (const [clip, { byTarget }] of Object.entries(want)) {
    assert.equal(byTarget.AU26_jaw_drop.length, shared[clip].byTarget.AU26_jaw_drop.length);
    for (const [t, w] of Object.entries(byTarget)) {
      // The shared-key build of the same timeline plays the same weights on the clip's targets...
      if (OWNED[clip].includes(t)) assert.ok(maxDiff({ [t]: shared[clip].byTarget[t] }, { [t]: w }, clip) < 1e-6, `${clip} ${t}`);
      else assert.ok(w.every((x) => x === 0), `${clip} ${t} is not the clip's but moves`);
    }
    assert.ok(OWNED[clip].some((t) => byTarget[t].some((x) => x > 0.1)), `${clip} moves nothing`);
  }
  // The pointer file's animation is smaller: every flat target of a clip is gone.
  const bytes = (f) => JSON.parse(morphkit('inspect', f, '--json').stdout).bytes.animation;
  console.log(`# animation bytes: weights ${bytes(weights)}, pointer ${bytes(file)}`);
  assert.ok(bytes(file) < bytes(weights));
});

test('--bake 30 per channel, and --frames clips own their target', () => {
  const baked = pointerBuild('baked', '--bake', '30');
  const { json } = readGlb(baked);
  const talk = json.animations.find((a) => a.name === 'talk');
  assert.ok(talk.samplers.every((s) => s.interpolation === 'LINEAR'));
  // At the bake's own instants (30 fps) each channel is within the bake tolerance (1e-4) of the curve.
  const at30 = (f) => {
    const r = morphkit('sample', f, '--fps', '30', '--format', 'json', '--clip', 'talk');
    assert.equal(r.code, 0, r.stderr);
    const c = JSON.parse(r.stdout).clips[0];
    return Object.fromEntries(c.targets.map((t, i) => [t, c.weights.map((row) => row[i])]));
  };
  const d = maxDiff(at30(file), at30(baked), 'baked talk');
  console.log(`# --bake 30 per channel, clip talk: largest difference to the curve at 30 fps ${d.toExponential(2)}`);
  assert.ok(d <= 1.01e-4, `baked talk off by ${d}`);
  const frames = path.join(dir, 'frames.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', AU, '--frames', '12', '--animation-channels', 'pointer', '-o', frames);
  assertValid(frames);
  const f = readGlb(frames).json;
  assert.equal(f.animations.length, 12);
  assert.ok(f.animations.every((a, i) => a.channels.length === 1 &&
    a.channels[0].target.extensions.KHR_animation_pointer.pointer === `/nodes/0/weights/${i}`));
});

// The largest weight a clip keys: what an engine that plays nothing of it is off by.
const peak = (want, clip) => Math.max(...Object.values(want[clip].byTarget).flat());

// All clips at once: each target follows the clip that owns it (held at its last key after the clip
// ends, as a clamped action and a group at its last frame do); a target no clip owns stays 0.
function layeredWant(want, names) {
  const frames = Math.max(...Object.values(want).map((c) => c.times.length));
  const out = Object.fromEntries(names.map((n) => [n, new Array(frames).fill(0)]));
  for (const [clip, targets] of Object.entries(OWNED))
    for (const t of targets) {
      const w = want[clip].byTarget[t];
      out[t] = out[t].map((_, k) => w[Math.min(k, w.length - 1)]);
    }
  return out;
}
const longestTimes = (want) => Object.values(want).reduce((a, c) => (c.times.length > a.length ? c.times : a), []);

// three.js frames as { target: [weight per frame] } for one clip key of three_load's samples.
const threeByTarget = (r, key) => Object.fromEntries(r.meshes[0].targetNames.map((n, i) => [n, r.samples[key].map((f) => f[i])]));

test('three.js + @needle-tools/three-animation-pointer 1.0.7: tracks made, weights not played (measured)', () => {
  const want = sampled(file);
  const r = threeLoad(file, '--sample', '--fps', String(FPS), '--animation-pointer', '--layered');
  const names = r.meshes[0].targetNames;
  const got = (clip) => Object.fromEntries(names.map((n, i) => [n, r.samples[clip].map((f) => f[i])]));
  for (const clip of Object.keys(OWNED)) {
    const a = r.animations.find((x) => x.name === clip);
    assert.equal(a.tracks, OWNED[clip].length, `${clip}: one track per pointer channel`);
    const d = maxDiff(want[clip].byTarget, got(clip), `three.js ${clip}`);
    console.log(`# three.js + plugin, clip ${clip}: ${a.tracks} tracks, largest difference to morphkit sample ${d.toFixed(4)} ` +
      `(the clip keys up to ${peak(want, clip)})`);
    // The plugin maps only /nodes/{n}/weights (whole) to morphTargetInfluences: ".nodes.NAME.weights.K"
    // binds to nothing, and the influences stay 0.
    assert.ok(Object.values(got(clip)).flat().every((x) => x === 0), `three.js ${clip} now plays weights: update docs/engines.md`);
  }
  assert.ok(r.samples['*layered*'].flat().every((x) => x === 0), 'three.js layered now plays weights');
});

test('three.js + tools/viewer/pointer_weights.js: each clip within 1e-5 of morphkit sample on every primitive, and all three layered', () => {
  const want = sampled(file);
  const r = threeLoad(file, '--sample', '--fps', String(FPS), '--pointer-weights', '--layered');
  assert.equal(r.meshes[0].primitives, 5, 'the sample head is a multi-primitive mesh (a Group in three.js)');
  for (const clip of Object.keys(OWNED)) {
    const a = r.animations.find((x) => x.name === clip);
    // One track per channel per primitive.
    assert.equal(a.tracks, OWNED[clip].length * r.meshes[0].primitives, clip);
    const d = maxDiff(want[clip].byTarget, threeByTarget(r, clip), `three.js + shim ${clip}`);
    const interp = readGlb(file).json.animations.find((x) => x.name === clip).samplers[0].interpolation;
    console.log(`# three.js 0.187.0 + pointer_weights.js, clip ${clip} (${interp}): largest difference to morphkit sample ` +
      `${d.toExponential(2)} over ${want[clip].times.length} frames; primitives apart by ${r.primitiveSpread[clip]}`);
    assert.ok(d <= TOL, `three.js + shim ${clip} off by ${d}`);
    assert.equal(r.primitiveSpread[clip], 0, `${clip}: every primitive plays the same weights`);
  }
  const names = r.meshes[0].targetNames;
  const layered = { '*layered*': { byTarget: layeredWant(want, names) } };
  const d = maxDiff(layered['*layered*'].byTarget, threeByTarget(r, '*layered*'), 'three.js layered');
  console.log(`# three.js + pointer_weights.js, blink + talk + worry in one mixer (each action weight 1): ` +
    `largest difference to each target's own clip ${d.toExponential(2)} over ${r.samples['*layered*'].length} frames`);
  assert.ok(d <= TOL, `three.js layered off by ${d}`);
  assert.equal(r.primitiveSpread['*layered*'], 0);
});

test('three.js: the shim and @needle-tools/three-animation-pointer together, in either order; a whole-array pointer plays too', () => {
  // A material pointer on blink (the needle plugin's part) beside its two weight channels (the shim's).
  const j = structuredClone(readGlb(file).json);
  j.animations[0].channels.push({ sampler: 0, target: { path: 'pointer', extensions: { KHR_animation_pointer: {
    pointer: '/materials/0/pbrMetallicRoughness/metallicFactor' } } } });
  const both = path.join(dir, 'with-material.glb');
  writeGlb(both, { json: j, bin: readGlb(file).bin });
  assertValid(both);
  const want = sampled(file);
  for (const order of [['--pointer-weights', '--animation-pointer'], ['--animation-pointer', '--pointer-weights']]) {
    const r = threeLoad(both, '--sample', '--fps', String(FPS), ...order);
    const blink = r.animations.find((a) => a.name === 'blink');
    assert.equal(blink.tracks, 2 * 5 + 1, `${order}: the shim's 10 weight tracks and the plugin's material track`);
    for (const clip of Object.keys(OWNED)) {
      const d = maxDiff(want[clip].byTarget, threeByTarget(r, clip), `${order} ${clip}`);
      assert.ok(d <= TOL, `${order.join(' ')} ${clip} off by ${d}`);
    }
  }
  // A pointer to the whole array (/nodes/0/weights) is read as a weights channel: the shared-key build,
  // each weights channel rewritten as that pointer (CUBICSPLINE talk included).
  const weights = path.join(dir, 'weights-for-array.glb'), array = path.join(dir, 'array-pointer.glb');
  build(...ARGS, '-o', weights);
  const w = readGlb(weights);
  for (const a of w.json.animations)
    for (const c of a.channels) c.target = { path: 'pointer', extensions: { KHR_animation_pointer: { pointer: `/nodes/${c.target.node}/weights` } } };
  w.json.extensionsUsed = [...(w.json.extensionsUsed ?? []), 'KHR_animation_pointer'];
  writeGlb(array, w);
  assertValid(array);
  const wantArray = sampled(weights);
  const r = threeLoad(array, '--sample', '--fps', String(FPS), '--pointer-weights');
  for (const clip of Object.keys(OWNED)) {
    const d = maxDiff(wantArray[clip].byTarget, threeByTarget(r, clip), `array pointer ${clip}`);
    console.log(`# three.js + pointer_weights.js, /nodes/0/weights pointer, clip ${clip}: largest difference ${d.toExponential(2)}`);
    assert.ok(d <= TOL, `array pointer ${clip} off by ${d}`);
  }
});

test('three.js without the plugin: no tracks (measured)', () => {
  const r = threeLoad(file);
  console.log(`# three.js 0.187.0 alone: ${r.animations.map((a) => `${a.name} ${a.tracks} tracks`).join(', ')}`);
  assert.ok(r.animations.every((a) => a.tracks === 0));
});

let browser, srv;
after(async () => { await browser?.close(); await srv?.close(); });

test('Babylon.js 9.33.1: every /nodes/0/weights/K channel skipped as an invalid pointer (measured)', async () => {
  const { startServer } = await import('../../tools/viewer/serve.mjs');
  const { launch } = await import('../../tools/viewer/browser.mjs');
  srv = await startServer({ port: 0 });
  browser = await launch({ width: 400, height: 300 });
  const page = browser.page;
  const logs = [];
  page.on('console', (m) => logs.push(m.text()));
  // ?shims=0: Babylon alone, without the viewer's babylon_pointer_weights.js.
  await page.goto(`${srv.url}tools/viewer/babylon.html?shims=0&src=${encodeURIComponent(srv.addModel(file))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  const res = await page.evaluate(() => window.babylonResult);
  assert.equal(res.status, 'loaded', res.error);
  const want = sampled(file);
  const times = Object.fromEntries(Object.entries(want).map(([c, v]) => [c, v.times]));
  const got = await page.evaluate((t) => window.babylonSample(t), times);
  const skipped = logs.filter((l) => /KHR_animation_pointer\/pointer: Invalid pointer \(\/nodes\/0\/weights\/\d+\) skipped/.test(l));
  console.log(`# ${res.engine}: ${skipped.length} of 8 pointer channels skipped ("${skipped[0]?.replace(/^BJS - \[[^\]]*\]: /, '')}")`);
  assert.equal(skipped.length, 8);
  for (const clip of Object.keys(OWNED)) {
    const d = maxDiff(want[clip].byTarget, got[clip], `Babylon ${clip}`);
    console.log(`# ${res.engine}, clip ${clip}: largest difference to morphkit sample ${d.toFixed(4)}`);
    assert.ok(Object.values(got[clip]).flat().every((x) => x === 0), `Babylon ${clip} now plays weights: update docs/engines.md`);
  }
});

test('Babylon.js + tools/viewer/babylon_pointer_weights.js: each clip within 1e-5 of morphkit sample, and all three layered', async () => {
  const page = browser.page;
  const logs = [];
  page.on('console', (m) => logs.push(m.text()));
  await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  const res = await page.evaluate(() => window.babylonResult);
  assert.equal(res.status, 'loaded', res.error);
  assert.equal(res.pointerWeights, true);
  assert.deepEqual(logs.filter((l) => /Invalid pointer/.test(l)), []);
  assert.equal(res.meshes.length, 5, 'one Babylon mesh per primitive');
  const want = sampled(file);
  const times = Object.fromEntries(Object.entries(want).map(([c, v]) => [c, v.times]));
  const got = await page.evaluate((t) => window.babylonSample(t), times);
  const clipTargets = await page.evaluate(() => window.babylonLayers.clipTargets);
  for (const clip of Object.keys(OWNED)) {
    assert.deepEqual(clipTargets[clip].slice().sort(), OWNED[clip].slice().sort(), `${clip}: the targets Babylon bound`);
    const d = maxDiff(want[clip].byTarget, got[clip], `Babylon + shim ${clip}`);
    console.log(`# ${res.engine} + babylon_pointer_weights.js, clip ${clip}: largest difference to morphkit sample ${d.toExponential(2)}`);
    assert.ok(d <= TOL, `Babylon + shim ${clip} off by ${d}`);
  }
  const layered = await page.evaluate((t) => {
    for (const n of ['blink', 'talk', 'worry']) window.babylonLayers.set(n, true, 1);
    return { ...window.babylonLayers.sample(t), overlap: window.babylonLayers.overlapText };
  }, longestTimes(want));
  const d = maxDiff(layeredWant(want, res.targetNames), layered.rows, 'Babylon layered');
  console.log(`# ${res.engine} + babylon_pointer_weights.js, blink + talk + worry at once (each group weight 1): ` +
    `largest difference to each target's own clip ${d.toExponential(2)}; primitives apart by ${layered.spread}`);
  assert.ok(d <= TOL, `Babylon layered off by ${d}`);
  assert.equal(layered.spread, 0, 'every primitive plays the same weights');
  assert.equal(layered.overlap, 'no overlap: each target is driven by one clip');
});

const haveBlender = !spawnSync('blender', ['--version'], { encoding: 'utf8' }).error;
test('Blender 3.4.1: the file imports, no clip (measured)', { skip: haveBlender ? false : 'blender is not installed' }, () => {
  const times = path.join(dir, 'times.json');
  writeFileSync(times, JSON.stringify(Object.fromEntries(Object.entries(sampled(file)).map(([c, v]) => [c, v.times]))));
  const r = spawnSync('blender', ['-b', '--factory-startup', '--python', path.join(ROOT, 'tools/blender/sample_weights.py'),
    '--', file, times], { encoding: 'utf8', timeout: 300000, maxBuffer: 1 << 26 });
  const line = (r.stdout || '').split('\n').find((l) => l.startsWith('MORPHKIT_RESULT '));
  assert.ok(line, r.stdout + r.stderr);
  const result = JSON.parse(line.slice('MORPHKIT_RESULT '.length));
  console.log(`# Blender ${result.blender}: ${result.status}, clips ${JSON.stringify(Object.keys(result.clips))}`);
  assert.equal(result.status, 'loaded');
  assert.deepEqual(Object.keys(result.clips), []);
});

const ASSIMP = path.join(path.dirname(BIN), 'morphkit_assimp_weights');
test('assimp 5.2.5: three animations, no morph channel (measured)', { skip: existsSync(ASSIMP) ? false : `${ASSIMP} is absent` }, () => {
  const r = spawnSync(ASSIMP, [file], { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(r.status, 0, r.stdout + r.stderr);
  const anims = JSON.parse(r.stdout).animations;
  console.log(`# assimp: ${anims.map((a) => `${a.name} ${a.channels.length} morph channels`).join(', ')}`);
  assert.deepEqual(anims.map((a) => a.channels.length), [0, 0, 0]);
});

// Bad input: every case is refused by sample and inspect with exit 3, naming the JSON pointer.
test('bad pointer files: missing node or target, non-SCALAR output, a target twice, weights mixed with a pointer', () => {
  const base = readGlb(file);
  const cases = [
    ['node', (j) => { j.animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer = '/nodes/7/weights/0'; },
      /\/animations\/0\/channels\/0\/target\/extensions\/KHR_animation_pointer\/pointer: "\/nodes\/7\/weights\/0": node 7 does not exist/],
    ['target', (j) => { j.animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer = '/nodes/0/weights/40'; },
      /pointer: "\/nodes\/0\/weights\/40": target 40 does not exist \(mesh 0 has 12 targets\)/],
    ['ubyte', (j) => { Object.assign(j.accessors[j.animations[0].samplers[0].output], { componentType: 5121, normalized: true }); },
      /\/animations\/0\/channels\/0\/target\/extensions\/KHR_animation_pointer\/pointer: .*SCALAR float/],
    ['twice', (j) => { j.animations[0].channels[1].target.extensions.KHR_animation_pointer.pointer =
      j.animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer; }, /animates the same target twice/],
    ['mixed', (j) => { j.animations[0].channels.push({ sampler: 0, target: { node: 0, path: 'weights' } }); },
      /node 0's weights are animated whole .* and by element in one animation/],
  ];
  for (const [name, edit, message] of cases) {
    const j = structuredClone(base.json);
    edit(j);
    const bad = path.join(dir, `bad-${name}.glb`);
    writeGlb(bad, { json: j, bin: base.bin });
    for (const cmd of ['sample', 'inspect']) {
      const r = morphkit(cmd, bad);
      assert.equal(r.code, 3, `${cmd} ${name}: ${r.stderr}`);
      assert.match(r.stderr, message, `${cmd} ${name}`);
    }
    const v = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/validate.mjs'), bad], { encoding: 'utf8' });
    assert.equal(v.status, 1, `pointer_check must fail ${name}:\n${v.stdout}`);
    assert.match(v.stdout, /error: POINTER_/);
  }
});

test('a hand-written pointer file without node.weights or mesh.weights samples at 0, another property is kept and reported', () => {
  const j = structuredClone(readGlb(file).json);
  delete j.meshes[0].weights;
  j.animations[0].channels.push({ sampler: 0, target: { path: 'pointer', extensions: { KHR_animation_pointer: {
    pointer: '/materials/0/pbrMetallicRoughness/metallicFactor' } } } });
  const f = path.join(dir, 'hand.glb');
  writeGlb(f, { json: j, bin: readGlb(file).bin });
  assertValid(f);
  const s = sampled(f);
  assert.ok(s.blink.byTarget.AU26_jaw_drop.every((x) => x === 0));
  assert.ok(s.blink.byTarget.AU07_lid_tighten.some((x) => x === 1));
  const r = morphkit('inspect', f, '--json');
  assert.equal(r.code, 0, r.stderr);
  assert.deepEqual(JSON.parse(r.stdout).animations[0].otherPointers, ['/materials/0/pbrMetallicRoughness/metallicFactor']);
  // The defaults' order: mesh.weights holds a target no channel drives, node.weights overrides it.
  const jaw = readGlb(file).json.meshes[0].extras.targetNames.indexOf('AU26_jaw_drop');
  const withDefaults = (meshW, nodeW) => {
    const k = structuredClone(readGlb(file).json);
    k.meshes[0].weights = k.meshes[0].weights.map((_, i) => (i === jaw ? meshW : 0));
    if (nodeW !== undefined) k.nodes[0].weights = k.meshes[0].weights.map((_, i) => (i === jaw ? nodeW : 0));
    const g = path.join(dir, `defaults-${nodeW}.glb`);
    writeGlb(g, { json: k, bin: readGlb(file).bin });
    assertValid(g);
    return sampled(g).blink.byTarget.AU26_jaw_drop;
  };
  assert.ok(withDefaults(0.25).every((x) => Math.abs(x - 0.25) < 1e-7), 'mesh.weights holds an undriven target');
  assert.ok(withDefaults(0.25, 0.75).every((x) => Math.abs(x - 0.75) < 1e-7), 'node.weights overrides mesh.weights');
});

test('targets --remove moves each pointer with its target and drops a removed target\'s channel; animate writes pointer clips', () => {
  const moved = path.join(dir, 'removed.glb');
  const r = morphkit('targets', file, '--remove', 'AU02_outer_brow_raise', '--remove', 'AU05_upper_lid_raise', '-o', moved);
  assert.equal(r.code, 0, r.stderr);
  assert.match(r.stderr, /animation 'blink': the channel on removed target 3 \(\/nodes\/0\/weights\/3\) is dropped/);
  assertValid(moved);
  const before = sampled(file), after = sampled(moved);
  for (const [clip, targets] of Object.entries(OWNED))
    for (const t of targets.filter((x) => x !== 'AU05_upper_lid_raise'))
      assert.deepEqual(after[clip].byTarget[t], before[clip].byTarget[t], `${clip} ${t} after the remove`);
  const weights = path.join(dir, 'plain.glb'), animated = path.join(dir, 'animated.glb');
  build(...ARGS, '-o', weights);
  const a = morphkit('animate', weights, '--timeline', LAYERS, '--replace-clips', '--animation-channels', 'pointer', '-o', animated);
  assert.equal(a.code, 0, a.stderr);
  assertValid(animated);
  const got = sampled(animated);
  for (const clip of Object.keys(OWNED)) assert.deepEqual(got[clip].byTarget, before[clip].byTarget, clip);
});

test('--target-engine presets write weights channels; inspect --target-engine warns on a pointer file', () => {
  for (const engine of ['web', 'blender', 'assimp']) {
    const out = path.join(dir, `preset-${engine}.glb`);
    const r = build(...ARGS, '--animation-channels', 'pointer', '--target-engine', engine, '--verbose', '-o', out);
    assert.match(r.stderr, /animation-channels weights/, `${engine}: the preset says what it set`);
    assertValid(out);
    const { json } = readGlb(out);
    assert.ok(!(json.extensionsUsed ?? []).includes('KHR_animation_pointer'), engine);
    assert.ok(json.animations.every((a) => a.channels.every((c) => c.target.path === 'weights')), engine);
    const w = morphkit('inspect', file, '--target-engine', engine);
    assert.equal(w.code, 0, w.stderr);
    assert.match(w.stderr, /animation 'blink' has 2 KHR_animation_pointer weight channels: .* misreads it/, engine);
  }
});
