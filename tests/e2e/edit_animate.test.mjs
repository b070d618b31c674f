// `morphkit animate` end to end on a file morphkit did not make (edit_fixture.mjs: skinned, two
// primitives, sparse targets, CUBICSPLINE weights, several clips): the output validates, the old
// clips sample to the same weights, the new ones to their timeline within 1e-5 (morphkit sample and
// three.js), the skin, images and everything else are kept; and on morphkit's compact files.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { build, assertValid, threeLoad, tempDir, morphkit, HEAD } from './lib.mjs';
import { readGlb, readAccessor } from '../../tools/viewer/glb.mjs';
import { writeSkinnedFixture, PNG, IBM, FACE_TARGETS } from './edit_fixture.mjs';

const headSkip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet';

const TIMELINE = {
  fps: 24,
  clips: [
    { name: 'grin', interpolation: 'linear', keys: [{ frame: 0, weights: {} },
      { frame: 12, weights: { smile: 1, puff: 0.5 } }, { frame: 24, weights: { blink: 0.25 } }] },
    { name: 'wink', interpolation: 'hermite', keys: [{ frame: 0, weights: {} },
      { frame: 6, weights: { blink: 1 } }, { frame: 18, weights: {} }] },
  ],
};

// The timeline's own curve at `t` seconds, written from docs/timeline.md (not morphkit's code).
function expected(clip, t) {
  const keys = clip.keys.map((k) => ({ t: k.frame / TIMELINE.fps, w: FACE_TARGETS.map((n) => k.weights[n] ?? 0) }));
  if (t <= keys[0].t) return keys[0].w;
  if (t >= keys.at(-1).t) return keys.at(-1).w;
  const k = keys.findIndex((key, i) => t >= key.t && t < keys[i + 1].t);
  const s = (t - keys[k].t) / (keys[k + 1].t - keys[k].t);
  const f = clip.interpolation === 'linear' ? s : -2 * s ** 3 + 3 * s ** 2;
  return keys[k].w.map((a, i) => a + (keys[k + 1].w[i] - a) * f);
}

function sample(file, ...args) {
  const r = morphkit('sample', file, '--format', 'json', ...args);
  assert.equal(r.code, 0, r.stderr);
  return JSON.parse(r.stdout).clips;
}

function animate(...args) {
  const r = morphkit('animate', ...args);
  assert.equal(r.code, 0, `morphkit animate ${args.join(' ')}:\n${r.stderr}`);
  return r;
}

function setup() {
  const dir = tempDir();
  const input = path.join(dir, 'rig.glb');
  const json = writeSkinnedFixture(input);
  const timeline = path.join(dir, 'face.json');
  writeFileSync(timeline, JSON.stringify(TIMELINE));
  return { dir, input, json, timeline };
}

function viewBytes(glb, view) {
  const v = glb.json.bufferViews[view];
  return glb.bin.subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
}

test('animate a skinned file from another tool: valid, old clips unchanged, new clips on their timeline', () => {
  const { dir, input, json, timeline } = setup();
  assertValid(input);
  const out = path.join(dir, 'out.glb');
  const several = morphkit('animate', input, '-o', out, '--timeline', timeline);
  assert.equal(several.code, 2);
  assert.match(several.stderr, /choose one with --mesh/);
  const r = animate(input, '-o', out, '--mesh', 'Face', '--timeline', timeline);
  assert.match(r.stdout, /2 clips added to mesh 0 'Face' \(grin, wink\)/);
  assertValid(out);
  const a = readGlb(input), b = readGlb(out);

  // Everything but the appended views, accessors and animations is as written.
  for (const key of ['nodes', 'skins', 'cameras', 'materials', 'textures', 'samplers', 'images', 'scenes', 'scene',
    'extensionsUsed', 'meshes'])
    assert.deepEqual(b.json[key], json[key], key);
  assert.deepEqual(b.json.asset.extras, { note: 'kept' });
  assert.deepEqual(b.json.animations.slice(0, 4), json.animations, 'old animations as written');
  assert.deepEqual(b.json.accessors.slice(0, json.accessors.length), json.accessors);
  assert.deepEqual(b.json.bufferViews.slice(0, json.bufferViews.length), json.bufferViews);
  assert.ok(b.bin.subarray(0, a.bin.length).equals(a.bin), 'the input bytes are the output\'s first bytes');
  assert.ok(viewBytes(b, b.json.images[0].bufferView).equals(PNG), 'image bytes identical');
  // The skin: joints and inverse bind matrices equal, and three.js binds it.
  assert.deepEqual(Array.from(readAccessor(b, b.json.skins[0].inverseBindMatrices)), IBM);
  const three = threeLoad(out);
  const threeIn = threeLoad(input);
  assert.equal(three.skinned.length, 2, 'both primitives of Face are skinned meshes');
  for (const s of three.skinned) assert.equal(s.bones, 2);
  assert.deepEqual(three.skinned.map((s) => s.boneInverses), threeIn.skinned.map((s) => s.boneInverses));
  assert.deepEqual(three.animations.map((x) => x.name), ['blink', 'talk', 'wave', 'hatbob', 'grin', 'wink']);

  // Old clips: the same weights, frame for frame.
  const before = sample(input), after = sample(out);
  assert.deepEqual(after.slice(0, before.length), before);
  // New clips: the timeline's curve within 1e-5, by morphkit's spec evaluator and three.js.
  for (const clip of TIMELINE.clips) {
    const got = sample(out, '--clip', clip.name, '--fps', '60')[0];
    assert.deepEqual(got.targets, FACE_TARGETS);
    got.times.forEach((t, k) => got.weights[k].forEach((w, i) =>
      assert.ok(Math.abs(w - expected(clip, t)[i]) <= 1e-5, `${clip.name} t=${t} ${FACE_TARGETS[i]}: ${w}`)));
    const frames = threeLoad(out, '--clip', clip.name, '--fps', '24').samples[clip.name];
    frames.forEach((row, k) => row.forEach((w, i) =>
      assert.ok(Math.abs(w - expected(clip, k / 24)[i]) <= 1e-5, `three.js ${clip.name} frame ${k}`)));
  }
  // Deterministic.
  const again = path.join(dir, 'again.glb');
  animate(input, '-o', again, '--mesh', '0', '--timeline', timeline);
  assert.ok(readFileSync(again).equals(readFileSync(out)));
});

test('--replace-clips drops the mesh\'s weights channels only; a clashing name needs it', () => {
  const { dir, input, timeline } = setup();
  const clash = path.join(dir, 'clash.json');
  writeFileSync(clash, JSON.stringify({ fps: 24, clips: [{ name: 'blink', interpolation: 'step',
    keys: [{ frame: 0, weights: {} }, { frame: 3, weights: { blink: 1 } }] }] }));
  const refused = morphkit('animate', input, '-o', path.join(dir, 'no.glb'), '--mesh', 'Face', '--timeline', clash);
  assert.equal(refused.code, 2);
  assert.match(refused.stderr, /already has an animation named 'blink'/);
  assert.match(refused.stderr, /--replace-clips/);
  assert.ok(!existsSync(path.join(dir, 'no.glb')));
  const out = path.join(dir, 'replaced.glb');
  const r = animate(input, '-o', out, '--mesh', 'Face', '--timeline', clash, '--replace-clips');
  assert.match(r.stdout, /removed 2 weights channels \(1 animation left empty and dropped\)/);
  assertValid(out);
  const b = readGlb(out).json;
  assert.deepEqual(b.animations.map((x) => x.name), ['talk', 'wave', 'hatbob', 'blink']);
  const talk = b.animations[0];
  assert.deepEqual(talk.channels, [{ sampler: 0, target: { node: 2, path: 'translation' } }]);
  assert.equal(talk.samplers.length, 1);
  assert.deepEqual(sample(out, '--clip', 'hatbob'), sample(input, '--clip', 'hatbob'));
  assert.equal(sample(out, '--clip', 'blink')[0].weights.at(-1)[1], 1);
  // --keep-clips and --replace-clips exclude each other.
  const both = morphkit('animate', input, '-o', out, '--mesh', 'Face', '--timeline', timeline, '--keep-clips', '--replace-clips');
  assert.equal(both.code, 2);
});

test('a .gltf with an external .bin and image: one .glb out, the image embedded byte for byte', () => {
  const { dir, input, timeline } = setup();
  const { json, bin } = readGlb(input);
  json.buffers[0].uri = 'rig%20data.bin';
  const img = json.images[0];
  delete img.bufferView;
  delete img.mimeType;
  img.uri = 'skin.png';
  writeFileSync(path.join(dir, 'rig data.bin'), bin);
  writeFileSync(path.join(dir, 'skin.png'), PNG);
  const gltf = path.join(dir, 'rig.gltf');
  writeFileSync(gltf, JSON.stringify(json));
  const out = path.join(dir, 'out.glb');
  animate(gltf, '-o', out, '--mesh', 'Face', '--timeline', timeline);
  assertValid(out);
  const b = readGlb(out);
  assert.equal(b.json.images[0].mimeType, 'image/png');
  assert.equal(b.json.images[0].uri, undefined);
  assert.ok(viewBytes(b, b.json.images[0].bufferView).equals(PNG));
  assert.equal(b.json.buffers.length, 1);
  // .gltf output: JSON + .bin
  const outGltf = path.join(dir, 'out.gltf');
  animate(gltf, '-o', outGltf, '--mesh', 'Face', '--frames', '12', '--replace-clips');
  assert.ok(existsSync(path.join(dir, 'out.bin')));
  assertValid(outGltf);
});

test('animate morphkit\'s compact files: quantized + meshopt kept as written, --frames clips sample right', { skip: headSkip }, () => {
  const dir = tempDir();
  const a = path.join(dir, 'a.glb'), b = path.join(dir, 'b.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--quantize', '--compress', 'meshopt',
    '--timeline', path.join(HEAD, '..', 'timelines', 'tour-hermite.json'), '-o', a);
  const r = animate(a, '-o', b, '--frames', '12', '--interpolation', 'hermite');
  assert.match(r.stdout, /6 clips added/);
  assertValid(b);
  const ja = readGlb(a).json, jb = readGlb(b).json;
  assert.deepEqual(jb.extensionsUsed, ja.extensionsUsed);
  assert.deepEqual(jb.bufferViews.slice(0, ja.bufferViews.length), ja.bufferViews, 'meshopt views as written');
  assert.deepEqual(sample(b, '--clip', 'tour'), sample(a, '--clip', 'tour'));
  const happy = sample(b, '--clip', 'happiness', '--fps', '24')[0];
  const i = happy.targets.indexOf('happiness');
  happy.weights.forEach((row, k) => {
    const s = k / 12;
    assert.ok(Math.abs(row[i] - (-2 * s ** 3 + 3 * s ** 2)) <= 1e-5, `frame ${k}`);
  });
  assert.equal(threeLoad(b).animations.length, 7);
});

test('animate errors: an unknown target in the timeline (3), not glTF (3), output = input (2)', () => {
  const { dir, input } = setup();
  const bad = path.join(dir, 'bad.json');
  writeFileSync(bad, JSON.stringify({ fps: 24, clips: [{ name: 'x', interpolation: 'linear',
    keys: [{ frame: 0, weights: {} }, { frame: 3, weights: { jawOpen: 1 } }] }] }));
  const r = morphkit('animate', input, '-o', path.join(dir, 'o.glb'), '--mesh', 'Face', '--timeline', bad);
  assert.equal(r.code, 3, r.stderr);
  assert.match(r.stderr, /jawOpen/);
  const same = morphkit('animate', input, '-o', input, '--mesh', 'Face', '--frames', '3');
  assert.equal(same.code, 2, same.stderr);
  const notGltf = morphkit('animate', bad, '-o', path.join(dir, 'o.glb'), '--frames', '3');
  assert.equal(notGltf.code, 3, notGltf.stderr);
});

test('a face-capture take becomes a fitted clip of an existing file (within the fit tolerance at every row)', () => {
  const { dir, input } = setup();
  const rows = ['time,smile,blink,puff'];
  const curve = (t) => [0.5 + 0.5 * Math.sin(3 * t), Math.abs(Math.sin(7 * t)), 0.2];
  for (let i = 0; i <= 60; i++) rows.push([i / 30, ...curve(i / 30)].join(','));
  const take = path.join(dir, 'take.csv');
  writeFileSync(take, rows.join('\n') + '\n');
  const out = path.join(dir, 'cap.glb');
  const r = animate(input, '-o', out, '--mesh', 'Face', '--capture', take);
  assert.match(r.stdout, /capture .*take\.csv -> clip 'take' \(csv, 3 channels -> 3 targets\)/);
  assertValid(out);
  const clip = sample(out, '--clip', 'take', '--fps', '30')[0];
  clip.weights.forEach((row, k) => row.forEach((w, i) =>
    assert.ok(Math.abs(w - curve(k / 30)[i]) <= 1e-3 + 1e-6, `frame ${k} ${clip.targets[i]}: ${w}`)));
});
