// `morphkit targets` end to end: a sculpt round trip (extract -> edit an OBJ -> --replace/--add),
// --remove, --rename (and a JSON map), --reorder, with every clip remapped so that it keeps driving
// the same shapes; outputs valid; correspondence errors name the OBJ and face; nothing written.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, existsSync, statSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { build, assertValid, threeLoad, tempDir, morphkit, HEAD, ROOT } from './lib.mjs';
import { readGlb, readObj, checkTarget } from './objcheck.mjs';
import { readCompactGlb, readAccessor } from './glbdecode.mjs';
import { writeSkinnedFixture, writeTriangle, PNG, FACE_TARGETS } from './edit_fixture.mjs';

const headSkip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet';

function run(cmd, ...args) {
  const r = morphkit(cmd, ...args);
  assert.equal(r.code, 0, `morphkit ${cmd} ${args.join(' ')}:\n${r.stderr}`);
  return r;
}

// Every clip's weights by target name: { clip: { target: [w per frame] } }.
function weightsByName(file) {
  const r = morphkit('sample', file, '--format', 'json', '--fps', '30');
  assert.equal(r.code, 0, r.stderr);
  const out = {};
  for (const c of JSON.parse(r.stdout).clips) {
    out[c.name] = {};
    c.targets.forEach((t, i) => { out[c.name][t] = c.weights.map((row) => row[i]); });
  }
  return out;
}

// An OBJ like `file` with every `v` line moved by `move(index, [x, y, z])`.
function sculpt(file, out, move) {
  let i = 0;
  const text = readFileSync(file, 'utf8').split('\n').map((line) => {
    if (!line.startsWith('v ')) return line;
    const p = line.split(/\s+/).slice(1).map(Number);
    return `v ${move(i++, p).join(' ')}`;
  }).join('\n');
  writeFileSync(out, text);
  return out;
}

function setup(options) {
  const dir = tempDir();
  const input = path.join(dir, 'rig.glb');
  const json = writeSkinnedFixture(input, options);
  const x = path.join(dir, 'x');
  run('extract', input, '-o', x, '--mesh', 'Face');
  return { dir, input, json, x };
}

function assertShape(file, x, objFile, name) {
  const glb = readGlb(file);
  const t = glb.json.meshes[0].extras.targetNames.indexOf(name);
  const r = checkTarget(glb, readObj(path.join(x, 'neutral.obj')), readObj(objFile), t, 1);
  assert.equal(r.unmatched, 0);
  assert.ok(r.worst <= r.tol, `${name}: off by ${r.worst}`);
}

test('sculpt round trip on another tool\'s file: --replace and --add, clips remapped, skin and image kept', () => {
  const { dir, input, json, x } = setup();
  const smile2 = sculpt(path.join(x, 'smile.obj'), path.join(dir, 'smile2.obj'), (i, p) => [p[0], p[1] + (i === 4 ? 0.2 : 0), p[2]]);
  const frown = sculpt(path.join(x, 'neutral.obj'), path.join(dir, 'frown.obj'), (i, p) => [p[0], p[1] - 0.01 * i, p[2]]);
  const out = path.join(dir, 'out.glb');
  const r = run('targets', input, '-o', out, '--mesh', 'Face', '--replace', `smile=${smile2}`, '--add', `frown=${frown}`);
  assert.match(r.stdout, /3 -> 4 targets \(smile, blink, puff, frown\), 2 weights samplers remapped/);
  assertValid(out);
  assertShape(out, x, smile2, 'smile');
  assertShape(out, x, frown, 'frown');
  assertShape(out, x, path.join(x, 'puff.obj'), 'puff');
  const b = readGlb(out).json;
  for (const p of b.meshes[0].primitives) assert.equal(p.targets.length, 4);
  assert.deepEqual(b.meshes[0].weights, [0, 0, 0, 0]);
  assert.equal(b.meshes[0].extras.author, 'edit_fixture', 'other mesh extras kept');
  for (const key of ['nodes', 'skins', 'images', 'materials', 'cameras']) assert.deepEqual(b[key], json[key], key);
  const bin = readGlb(out).bin, v = b.bufferViews[b.images[0].bufferView];
  assert.ok(bin.subarray(v.byteOffset, v.byteOffset + v.byteLength).equals(PNG));
  // Clips drive the same shapes; the new target's column is 0.
  const before = weightsByName(input), after = weightsByName(out);
  for (const clip of ['blink', 'talk']) {
    for (const t of FACE_TARGETS) assert.deepEqual(after[clip][t], before[clip][t], `${clip}/${t}`);
    assert.ok(after[clip].frown.every((w) => w === 0));
  }
  assert.deepEqual(after.hatbob, before.hatbob);
  const three = threeLoad(out);
  assert.deepEqual(three.meshes[0].targetNames, ['smile', 'blink', 'puff', 'frown']);
  assert.equal(three.meshes[0].consistent, true);
  assert.equal(three.skinned.length, 2);
});

test('--remove, --rename, --rename-map and --reorder keep every clip on the same shapes', () => {
  const { dir, input } = setup({ vendor: false });
  const map = path.join(dir, 'arkit.json');
  writeFileSync(map, JSON.stringify({ smile: 'mouthSmileLeft', blink: 'eyeBlinkLeft' }));
  const out = path.join(dir, 'out.glb');
  run('targets', input, '-o', out, '--mesh', 'Face', '--rename-map', map, '--rename', 'puff=cheekPuff',
    '--reorder', 'cheekPuff,eyeBlinkLeft,mouthSmileLeft');
  assertValid(out);
  const b = readGlb(out).json;
  assert.deepEqual(b.meshes[0].extras.targetNames, ['cheekPuff', 'eyeBlinkLeft', 'mouthSmileLeft']);
  const before = weightsByName(input), after = weightsByName(out);
  const renamed = { smile: 'mouthSmileLeft', blink: 'eyeBlinkLeft', puff: 'cheekPuff' };
  for (const clip of ['blink', 'talk'])
    for (const [from, to] of Object.entries(renamed)) assert.deepEqual(after[clip][to], before[clip][from], `${clip}/${to}`);
  const removed = path.join(dir, 'removed.glb');
  const r = run('targets', input, '-o', removed, '--mesh', 'Face', '--remove', 'blink');
  assert.match(r.stdout, /3 -> 2 targets \(smile, puff\)/);
  assertValid(removed);
  const w = weightsByName(removed);
  assert.deepEqual(Object.keys(w.blink), ['smile', 'puff']);
  assert.deepEqual(w.talk.puff, before.talk.puff);
  assert.deepEqual(w.blink.smile, before.blink.smile);
});

test('reordered targets keep their deltas', async () => {
  const { dir, input } = setup({ vendor: false });
  const out = path.join(dir, 'out.glb');
  run('targets', input, '-o', out, '--mesh', 'Face', '--reorder', 'puff,smile,blink');
  const [a, b] = [await readCompactGlb(input), await readCompactGlb(out)];
  a.json.meshes[0].primitives.forEach((pa, p) => {
    const pb = b.json.meshes[0].primitives[p];
    FACE_TARGETS.forEach((name, t) => {
      const u = ['puff', 'smile', 'blink'].indexOf(name);
      assert.deepEqual(Array.from(readAccessor(b, pb.targets[u].POSITION)), Array.from(readAccessor(a, pa.targets[t].POSITION)));
    });
  });
  assert.deepEqual(b.json.nodes, a.json.nodes);
});

test('targets errors: unknown names (2), a shape that does not correspond (3), nothing written', () => {
  const { dir, input, x } = setup();
  const out = path.join(dir, 'out.glb');
  const unknown = morphkit('targets', input, '-o', out, '--mesh', 'Face', '--remove', 'jawOpen');
  assert.equal(unknown.code, 2);
  assert.match(unknown.stderr, /no target of that name/);
  assert.match(unknown.stderr, /smile, blink, puff/);
  const partial = morphkit('targets', input, '-o', out, '--mesh', 'Face', '--reorder', 'smile,blink');
  assert.equal(partial.code, 2);
  // An extension morphkit does not know may name targets by index: no edit may move them.
  for (const edit of [['--remove', 'puff'], ['--reorder', 'puff,smile,blink']]) {
    const moved = morphkit('targets', input, '-o', out, '--mesh', 'Face', ...edit);
    assert.equal(moved.code, 2, moved.stderr);
    assert.match(moved.stderr, /VENDOR_custom_data', which may name morph targets by index/);
  }
  // A face with other corners.
  const bad = path.join(dir, 'bad.obj');
  const lines = readFileSync(path.join(x, 'neutral.obj'), 'utf8').split('\n');
  const f = lines.findIndex((l) => l.startsWith('f '));
  lines[f] = 'f 1/1/1 3/3/3 2/2/2';
  writeFileSync(bad, lines.join('\n'));
  const r = morphkit('targets', input, '-o', out, '--mesh', 'Face', '--add', `bad=${bad}`);
  assert.equal(r.code, 3, r.stderr);
  assert.match(r.stderr, new RegExp(`${bad.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}:${f + 1}:`));
  const none = morphkit('targets', input, '-o', out, '--mesh', 'Face');
  assert.equal(none.code, 2);
  assert.ok(!existsSync(out));
});

test('head: a target added back from its extracted OBJ equals the one built from it', { skip: headSkip }, async () => {
  const dir = tempDir();
  const six = path.join(dir, 'six.glb'), five = path.join(dir, 'five.glb'), x = path.join(dir, 'x');
  const names = ['anger', 'disgust', 'fear', 'happiness', 'sadness'];
  build(path.join(HEAD, 'neutral.obj'), ...names.map((n) => ['--target', path.join(HEAD, `${n}.obj`)]).flat(),
    '--target', path.join(HEAD, 'surprise.obj'), '-o', six);
  build(path.join(HEAD, 'neutral.obj'), ...names.map((n) => ['--target', path.join(HEAD, `${n}.obj`)]).flat(), '-o', five);
  run('extract', six, '-o', x);
  const out = path.join(dir, 'added.glb');
  run('targets', five, '-o', out, '--add', `surprise=${path.join(x, 'surprise.obj')}`);
  assertValid(out);
  const [a, b] = [await readCompactGlb(six), await readCompactGlb(out)];
  let worst = 0, extent = 0;
  a.json.meshes[0].primitives.forEach((pa, p) => {
    const da = readAccessor(a, pa.targets[5].POSITION), db = readAccessor(b, b.json.meshes[0].primitives[p].targets[5].POSITION);
    const base = readAccessor(a, pa.attributes.POSITION);
    for (let i = 0; i < da.length; i++) { worst = Math.max(worst, Math.abs(da[i] - db[i])); extent = Math.max(extent, Math.abs(base[i])); }
  });
  assert.ok(worst <= extent * 2 ** -22, `surprise deltas differ by ${worst}`);
  assert.deepEqual(threeLoad(out).meshes[0].targetNames, [...names, 'surprise']);
});

test('quantized head: a target added from its extracted OBJ moves like the one built quantized', { skip: headSkip }, () => {
  const dir = tempDir();
  const q2 = path.join(dir, 'q2.glb'), q3 = path.join(dir, 'q3.glb'), x = path.join(dir, 'x');
  const t = (n) => ['--target', path.join(HEAD, `${n}.obj`)];
  build(path.join(HEAD, 'neutral.obj'), ...t('anger'), ...t('fear'), '--quantize', '-o', q2);
  build(path.join(HEAD, 'neutral.obj'), ...t('anger'), ...t('fear'), ...t('surprise'), '--quantize', '-o', q3);
  assert.match(run('extract', q3, '-o', x).stdout, /dequantized/);
  const out = path.join(dir, 'added.glb');
  run('targets', q2, '-o', out, '--add', `surprise=${path.join(x, 'surprise.obj')}`);
  assertValid(out);
  const inspect = (f) => JSON.parse(run('inspect', f, '--json').stdout);
  const want = inspect(q3), got = inspect(out);
  const step = want.quantization.step;
  assert.deepEqual(got.meshes[0].targets.map((x) => x.name), ['anger', 'fear', 'surprise']);
  const [a, b] = [want.meshes[0].targets[2].maxDisplacement, got.meshes[0].targets[2].maxDisplacement];
  assert.ok(Math.abs(a - b) <= step * 1e-3, `surprise moves ${b}, built quantized ${a} (step ${step})`);
});

test('a file with one mesh and no targets: extract its neutral, sculpt, --add its first target', () => {
  const dir = tempDir();
  const input = path.join(dir, 'tri.glb'), x = path.join(dir, 'x');
  writeTriangle(input);
  assert.match(run('extract', input, '-o', x).stdout, /1 primitive, 3 vertices, 0 targets, 0 clips/);
  const up = sculpt(path.join(x, 'neutral.obj'), path.join(dir, 'up.obj'), (i, p) => [p[0], p[1], p[2] + (i === 2 ? 0.5 : 0)]);
  const out = path.join(dir, 'out.glb');
  run('targets', input, '-o', out, '--add', `up=${up}`);
  assertValid(out);
  const b = readGlb(out).json;
  assert.deepEqual(b.meshes[0].extras.targetNames, ['up']);
  assertShape(out, x, up, 'up');
  assert.deepEqual(threeLoad(out).meshes[0].targetNames, ['up']);
  const animated = path.join(dir, 'anim.glb');
  run('animate', out, '-o', animated, '--frames', '6');
  assertValid(animated);
});

// A facecap-like file (quantized, meshopt, a KTX2 texture: tools/js/make_facecap_like.mjs), every
// target renamed by --rename-map: the edit keeps every index, so the file keeps its size (within
// 1 %: only names change) and its weights samplers keep their accessors and encoding.
test('--rename-map on a facecap-like file: size within 1 %, weights samplers as they were, clips unchanged', { skip: headSkip }, () => {
  const dir = tempDir();
  const q = path.join(dir, 'q.glb'), input = path.join(dir, 'facecap.glb'), out = path.join(dir, 'renamed.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', path.join(HEAD, '..', 'timelines', 'curves.json'),
    '--quantize', '--compress', 'meshopt', '-o', q);
  const made = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/make_facecap_like.mjs'), q, input], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  const map = path.join(dir, 'arkit.json');
  const names = { anger: 'browDown_L', disgust: 'noseSneer_L', fear: 'eyeWide_L', happiness: 'mouthSmile_L',
    sadness: 'mouthFrown_L', surprise: 'browInnerUp' };
  writeFileSync(map, JSON.stringify(names));
  const r = run('targets', input, '-o', out, '--rename-map', map);
  // A long list of names goes on its own lines under the summary, in order.
  assert.match(r.stdout, /6 -> 6 targets, 0 weights samplers remapped; in order:\n  browDown_L, noseSneer_L, eyeWide_L, mouthSmile_L, mouthFrown_L, browInnerUp\n/);
  assertValid(out);
  const [a, b] = [statSync(input).size, statSync(out).size];
  console.log(`# targets --rename-map on a facecap-like file: ${a} -> ${b} bytes (${((b / a - 1) * 100).toFixed(2)} %)`);
  assert.ok(Math.abs(b - a) <= 0.01 * a, `${a} -> ${b} bytes`);
  const ja = readGlb(input).json, jb = readGlb(out).json;
  assert.deepEqual(jb.animations.map((x) => x.samplers), ja.animations.map((x) => x.samplers), 'the same sampler accessors');
  assert.equal(jb.accessors.length, ja.accessors.length, 'no accessor appended');
  const before = weightsByName(input), after = weightsByName(out);
  for (const clip of Object.keys(before))
    for (const [from, to] of Object.entries(names)) assert.deepEqual(after[clip][to], before[clip][from], `${clip}/${to}`);
});

// --reorder and --remove write each weights sampler's new output over its old one (a plain float
// accessor read by that sampler alone), so the file does not grow and no accessor is appended.
test('--reorder keeps the file size and the accessor count; --remove does not grow the file', () => {
  const dir = tempDir();
  const input = path.join(dir, 'in.glb'), re = path.join(dir, 're.glb'), rm = path.join(dir, 'rm.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', path.join(HEAD, '..', 'timelines', 'curves.json'), '-o', input);
  const names = readGlb(input).json.meshes[0].extras.targetNames;
  const order = [...names].reverse();
  run('targets', input, '-o', re, '--reorder', order.join(','));
  run('targets', input, '-o', rm, '--remove', names[0]);
  assertValid(re, rm);
  const [a, b, c] = [input, re, rm].map((f) => statSync(f).size);
  console.log(`# targets --reorder: ${a} -> ${b} bytes; --remove: ${a} -> ${c} bytes`);
  // The binary chunk keeps its length exactly; only the JSON text may differ by a few bytes.
  assert.equal(readGlb(re).bin.length, readGlb(input).bin.length, '--reorder: the same buffer bytes');
  assert.ok(readGlb(rm).bin.length <= readGlb(input).bin.length, '--remove: no buffer growth');
  assert.ok(Math.abs(b - a) <= 64 && c <= a + 64, `${a} -> ${b} / ${c} bytes`);
  assert.equal(readGlb(re).json.accessors.length, readGlb(input).json.accessors.length, 'no accessor appended');
  const before = weightsByName(input), after = weightsByName(re), removed = weightsByName(rm);
  for (const clip of Object.keys(before))
    for (const name of names) {
      assert.deepEqual(after[clip][name], before[clip][name], `${clip}/${name} reordered`);
      if (name !== names[0]) assert.deepEqual(removed[clip][name], before[clip][name], `${clip}/${name} after --remove`);
    }
});
