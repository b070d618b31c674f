// `morphkit extract` end to end: build -> extract -> build reproduces positions, deltas and clips
// (float, dense, --quantize, meshopt; the sample head and the ICT rig), the extracted OBJs pass
// the independent delta checker, and a file morphkit did not make extracts too.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { build, assertValid, threeLoad, tempDir, morphkit, HEAD, ICT, ictSkip, ROOT as ROOT_DIR } from './lib.mjs';
import { readGlb as readGlbFile, writeGlb as writeGlbFile, readAccessor as readGlbAccessor } from '../../tools/viewer/glb.mjs';
import { readGlb, readObj, checkTarget } from './objcheck.mjs';
import { readCompactGlb, readAccessor, decodeWorld, positionError } from './glbdecode.mjs';
import { writeSkinnedFixture, PNG, FACE_TARGETS } from './edit_fixture.mjs';

const EKMAN = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const headSkip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet';
const CURVES = path.join(HEAD, '..', 'timelines', 'curves.json');

function extract(input, dir, ...args) {
  const r = morphkit('extract', input, '-o', dir, ...args);
  assert.equal(r.code, 0, `morphkit extract failed:\n${r.stderr}`);
  return r;
}

function sampled(file) {
  const r = morphkit('sample', file, '--format', 'json', '--fps', '60');
  assert.equal(r.code, 0, r.stderr);
  return JSON.parse(r.stdout).clips;
}

// Per primitive, vertex for vertex (morphkit keeps the order): base positions and every target's
// POSITION (and NORMAL) deltas, targets matched by name. Returns the largest differences.
async function compareFiles(aFile, bFile) {
  const [a, b] = [await readCompactGlb(aFile), await readCompactGlb(bFile)];
  const ma = a.json.meshes[0], mb = b.json.meshes[0];
  assert.equal(mb.primitives.length, ma.primitives.length, 'primitive count');
  assert.deepEqual([...mb.extras.targetNames].sort(), [...ma.extras.targetNames].sort(), 'target names');
  let base = 0, delta = 0, normal = 0, extent = 0;
  ma.primitives.forEach((pa, p) => {
    const pb = mb.primitives[p];
    const [xa, xb] = [readAccessor(a, pa.attributes.POSITION), readAccessor(b, pb.attributes.POSITION)];
    assert.equal(xb.length, xa.length, `primitive ${p}: vertex count`);
    for (let i = 0; i < xa.length; i++) { base = Math.max(base, Math.abs(xa[i] - xb[i])); extent = Math.max(extent, Math.abs(xa[i])); }
    ma.extras.targetNames.forEach((name, ta) => {
      const tb = mb.extras.targetNames.indexOf(name);
      const [da, db] = [readAccessor(a, pa.targets[ta].POSITION), readAccessor(b, pb.targets[tb].POSITION)];
      for (let i = 0; i < da.length; i++) delta = Math.max(delta, Math.abs(da[i] - db[i]));
      if (pa.targets[ta].NORMAL !== undefined) {
        const [na, nb] = [readAccessor(a, pa.targets[ta].NORMAL), readAccessor(b, pb.targets[tb].NORMAL)];
        for (let i = 0; i < na.length; i++) normal = Math.max(normal, Math.abs(na[i] - nb[i]));
      }
    });
  });
  return { base, delta, normal, extent };
}

function assertClipsEqual(aFile, bFile) {
  const [ca, cb] = [sampled(aFile), sampled(bFile)];
  assert.deepEqual(cb.map((c) => c.name), ca.map((c) => c.name));
  ca.forEach((clip, i) => {
    const other = cb[i];
    assert.equal(other.times.length, clip.times.length, `${clip.name}: frames`);
    clip.targets.forEach((name, t) => {
      const u = other.targets.indexOf(name);
      clip.weights.forEach((row, k) => assert.ok(Math.abs(row[t] - other.weights[k][u]) <= 1e-6,
        `${clip.name} ${name} frame ${k}: ${row[t]} vs ${other.weights[k][u]}`));
    });
  });
}

// The independent checker: base + delta of every glTF vertex of `glbFile` lands on the extracted OBJ.
function assertObjsMatch(glbFile, dir, names, scale = 1) {
  const glb = readGlb(glbFile);
  const order = glb.json.meshes[0].extras.targetNames;
  const neutral = readObj(path.join(dir, 'neutral.obj'));
  for (const name of names) {
    const r = checkTarget(glb, neutral, readObj(path.join(dir, `${name}.obj`)), order.indexOf(name), scale);
    assert.equal(r.unmatched, 0, `${name}: ${r.unmatched} vertices match no neutral position`);
    assert.ok(r.worst <= r.tol, `${name}: off by ${r.worst} (tolerance ${r.tol})`);
    assert.equal(r.unreached, 0, `${name}: ${r.unreached} positions never reached`);
  }
}

for (const [label, args] of [['float, sparse', []], ['dense', ['--sparse', 'never']]]) {
  test(`head round trip (${label}): build -> extract -> build keeps positions, deltas and every clip`, { skip: headSkip }, async () => {
    const dir = tempDir();
    const a = path.join(dir, 'a.glb'), b = path.join(dir, 'b.glb'), x = path.join(dir, 'x');
    build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', CURVES, ...args, '-o', a);
    const r = extract(a, x);
    assert.match(r.stdout, /6 targets, 5 clips/);
    assert.match(r.stdout, /rebuild with: morphkit build/);
    for (const f of ['neutral.obj', 'neutral.mtl', 'clips.json', ...EKMAN.map((e) => `${e}.obj`)])
      assert.ok(existsSync(path.join(x, f)), f);
    assert.equal(readdirSync(path.join(x, 'clips')).length, 5);
    const kinds = JSON.parse(readFileSync(path.join(x, 'clips.json'))).clips.map((c) => c.interpolation);
    assert.deepEqual(kinds, ['step', 'linear', 'cubic', 'cubic', 'hermite']);
    assertObjsMatch(a, x, EKMAN);
    build(path.join(x, 'neutral.obj'), '--targets-dir', x, '--timeline', path.join(x, 'clips.json'), ...args, '-o', b);
    assertValid(b);
    const d = await compareFiles(a, b);
    const ulp = d.extent * 2 ** -23;
    assert.ok(d.base <= ulp, `base positions differ by ${d.base} (float rounding ${ulp})`);
    assert.ok(d.delta <= 2 * ulp, `deltas differ by ${d.delta} (float rounding ${2 * ulp})`);
    assert.ok(d.normal <= 1e-6, `normal deltas differ by ${d.normal}`);
    assertClipsEqual(a, b);
    assert.deepEqual(threeLoad(b).meshes[0].targetNames, EKMAN);
  });
}

for (const [label, args] of [['--quantize', ['--quantize']], ['meshopt', ['--compress', 'meshopt']],
  ['--quantize meshopt', ['--quantize', '--compress', 'meshopt']]]) {
  test(`head round trip (${label}): within the stored precision`, { skip: headSkip }, async () => {
    const dir = tempDir();
    const ref = path.join(dir, 'ref.glb'), a = path.join(dir, 'a.glb'), b = path.join(dir, 'b.glb'), x = path.join(dir, 'x');
    const inputs = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD];
    build(...inputs, '-o', ref);
    build(...inputs, ...args, '-o', a);
    const r = extract(a, x);
    if (args.includes('--quantize')) assert.match(r.stdout, /dequantized/);
    build(path.join(x, 'neutral.obj'), '--targets-dir', x, ...args, '-o', b);
    assertValid(b);
    const json = readGlb(a).json;
    const step = args.includes('--quantize') ? json.nodes[0].scale[0] : 0;
    // The rebuilt file against the float reference: the stored precision twice at most (a step
    // when the positions were quantized, none otherwise) plus float rounding.
    const e = positionError(await decodeWorld(b), await decodeWorld(ref));
    const tol = 2 * step + 1e-6;
    assert.equal(e.unmatched, 0, 'every rebuilt vertex matches a reference vertex');
    assert.ok(e.vertices > 6000 && e.targets === 6, `${e.vertices} vertices, ${e.targets} targets compared`);
    assert.ok(e.base.maxAxis <= tol, `base error ${e.base.maxAxis} > ${tol}`);
    assert.ok(e.morphed.maxAxis <= tol + step, `morphed error ${e.morphed.maxAxis} > ${tol + step}`);
  });
}

for (const [label, args] of [['sparse', []], ['dense', ['--sparse', 'never']]]) {
  test(`ICT rig round trip (${label}): three targets at --scale 0.01, exact to float rounding`, { skip: ictSkip }, async () => {
    const dir = tempDir();
    const a = path.join(dir, 'a.glb'), b = path.join(dir, 'b.glb'), x = path.join(dir, 'x');
    const names = readdirSync(ICT).filter((f) => f.endsWith('.obj') && f !== 'generic_neutral_mesh.obj').slice(0, 3)
      .map((f) => f.slice(0, -4));
    build(path.join(ICT, 'generic_neutral_mesh.obj'), ...names.flatMap((n) => ['--target', path.join(ICT, `${n}.obj`)]),
      '--scale', '0.01', ...args, '-o', a);
    extract(a, x);
    assertObjsMatch(a, x, names);
    build(path.join(x, 'neutral.obj'), '--targets-dir', x, ...args, '-o', b);
    assertValid(b);
    const d = await compareFiles(a, b);
    assert.equal(readGlb(b).json.meshes[0].primitives.length, 12);
    assert.ok(d.base <= d.extent * 2 ** -23, `base ${d.base}`);
    assert.ok(d.delta <= d.extent * 2 ** -22, `deltas ${d.delta}`);
  });
}

test('a file morphkit did not make: two primitives, sparse targets, CUBICSPLINE and STEP clips, texture', () => {
  const dir = tempDir();
  const input = path.join(dir, 'rig.glb'), x = path.join(dir, 'x');
  writeSkinnedFixture(input);
  assertValid(input);
  const many = morphkit('extract', input, '-o', x);
  assert.equal(many.code, 2, many.stderr);
  assert.match(many.stderr, /2 meshes have morph targets/);
  assert.match(many.stderr, /0 'Face' \(3 targets\), 1 'Hat' \(1 target\)/);
  const r = extract(input, x, '--mesh', 'Face');
  assert.match(r.stdout, /2 primitives, 13 vertices, 3 targets, 2 clips/);
  assert.ok(readFileSync(path.join(x, 'skin.png')).equals(PNG), 'texture bytes as stored');
  assert.match(readFileSync(path.join(x, 'neutral.mtl'), 'utf8'), /newmtl skin\nKd 1 0.8\d* 0.7\d*\nmap_Kd skin.png/);
  const clips = JSON.parse(readFileSync(path.join(x, 'clips.json'))).clips;
  assert.deepEqual(clips.map((c) => [c.name, c.interpolation]), [['blink', 'cubic'], ['talk', 'step']]);
  assert.deepEqual(clips[0].keys[0], { time: 0, weights: {}, out: { blink: 2 } });
  // Rebuilt from the folder: valid, the same shapes and clips.
  const b = path.join(dir, 'b.glb');
  build(path.join(x, 'neutral.obj'), '--targets-dir', x, '--timeline', path.join(x, 'clips.json'), '-o', b);
  assertValid(b);
  assertObjsMatch(b, x, FACE_TARGETS);
  assert.deepEqual(threeLoad(b).meshes[0].targetNames, [...FACE_TARGETS].sort(), '--targets-dir: name order');
  const want = sampled(input).filter((c) => c.name === 'blink' || c.name === 'talk');
  const got = sampled(b);
  assert.deepEqual(got.map((c) => c.name), ['blink', 'talk']);
  want.forEach((clip, i) => clip.weights.forEach((row, k) => row.forEach((w, t) => {
    const u = got[i].targets.indexOf(clip.targets[t]);
    assert.ok(Math.abs(w - got[i].weights[k][u]) <= 1e-6, `${clip.name} frame ${k} ${clip.targets[t]}`);
  })));
  // The Hat by index.
  const h = extract(input, path.join(dir, 'hat'), '--mesh', '1');
  assert.match(h.stdout, /1 target, 1 clip\b/);
});

test('extract errors: not glTF (3), no such mesh (2)', () => {
  const dir = tempDir();
  const r = morphkit('extract', path.join(HEAD, 'neutral.obj'), '-o', path.join(dir, 'x'));
  assert.equal(r.code, 3, r.stderr);
  const input = path.join(dir, 'rig.glb');
  writeSkinnedFixture(input);
  const m = morphkit('extract', input, '-o', path.join(dir, 'x'), '--mesh', 'Nose');
  assert.equal(m.code, 2);
  assert.match(m.stderr, /no mesh named or numbered 'Nose'/);
  // A .gltf whose image sits beside it: extracting into its own folder would overwrite the image.
  const { json, bin } = readGlb(input);
  json.buffers[0].uri = 'rig.bin';
  delete json.images[0].bufferView;
  json.images[0].uri = 'skin.png';
  writeFileSync(path.join(dir, 'rig.bin'), bin);
  writeFileSync(path.join(dir, 'skin.png'), PNG);
  writeFileSync(path.join(dir, 'rig.gltf'), JSON.stringify(json));
  const over = morphkit('extract', path.join(dir, 'rig.gltf'), '-o', dir, '--mesh', 'Face');
  assert.equal(over.code, 2, over.stderr);
  assert.match(over.stderr, /skin\.png/);
  assert.ok(readFileSync(path.join(dir, 'skin.png')).equals(PNG));
  assert.ok(!existsSync(path.join(dir, 'neutral.obj')), 'nothing written');
});

test('gltfpack files (-c: meshopt, quantized, vertices merged and reordered) extract and rebuild to the same shapes', { skip: headSkip }, async () => {
  const dir = tempDir();
  const ref = path.join(dir, 'ref.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', CURVES, '-o', ref);
  for (const flags of [['-c'], ['-noq']]) {
    const packed = path.join(dir, `packed${flags.join('')}.glb`), x = path.join(dir, `x${flags.join('')}`);
    const b = path.join(dir, `b${flags.join('')}.glb`);
    const g = spawnSync('gltfpack', ['-i', ref, '-o', packed, ...flags], { encoding: 'utf8' });
    assert.equal(g.status, 0, g.stderr);
    extract(packed, x);
    build(path.join(x, 'neutral.obj'), '--targets-dir', x, '--timeline', path.join(x, 'clips.json'), '-o', b);
    assertValid(b);
    // gltfpack's own precision: 14-bit positions over the extent (-noq: float, exact).
    const e = positionError(await decodeWorld(b), await decodeWorld(ref));
    const tol = flags[0] === '-c' ? 1e-4 : 1e-6;
    assert.equal(e.unmatched, 0);
    assert.ok(e.base.maxAxis <= tol && e.morphed.maxAxis <= tol, `${flags}: base ${e.base.maxAxis}, morphed ${e.morphed.maxAxis}`);
    assertClipsEqual(packed, b);
  }
});

// A file as gltfpack and three.js's facecap.glb write them: UVs stored as unsigned shorts that the
// base colour's KHR_texture_transform dequantizes (KHR_mesh_quantization), an image named
// 'uv_texture.png', and targets out of name order. Then the same with a KTX2-only texture
// (tools/js/make_facecap_like.mjs). extract must write the dequantized UVs (within 1e-6), the
// texture under its own name (KTX2 as .ktx2, with a warning), and a rebuild command that keeps
// the file's target order.
test('facecap-like: dequantized UVs, textures by their names (KTX2 too), rebuild command in the file\'s target order', { skip: headSkip }, () => {
  const dir = tempDir();
  const plain = path.join(dir, 'plain.glb'), shuffled = path.join(dir, 'shuffled.glb'), input = path.join(dir, 'fc.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', CURVES, '-o', plain);
  const order = ['surprise', 'anger', 'sadness', 'disgust', 'happiness', 'fear'];
  assert.equal(morphkit('targets', plain, '-o', shuffled, '--reorder', order.join(',')).code, 0);
  const glb = readGlbFile(shuffled);
  const { json } = glb;
  const S = 4096, offset = [-0.125, -0.25];  // raw = (uv - offset) * S stays positive for UVs in [0, 1]
  let bin = glb.bin, uvs = [];
  const textured = (prim) => json.materials?.[prim.material]?.pbrMetallicRoughness?.baseColorTexture;
  for (const prim of json.meshes[0].primitives) {
    const acc = prim.attributes.TEXCOORD_0;
    const uv = readGlbAccessor(glb, acc);
    if (!textured(prim)) {  // no texture, no transform: its float UVs stay
      uvs.push(Array.from(uv));
      continue;
    }
    // raw = round((uv - offset) * S): what the transform (scale 1/S, then offset) maps back.
    const raw = new Uint16Array(uv.length);
    for (let i = 0; i < uv.length; i++) raw[i] = Math.round((uv[i] - offset[i % 2]) * S);
    const pad = (4 - (bin.length % 4)) % 4;
    const at = bin.length + pad;
    bin = Buffer.concat([bin, Buffer.alloc(pad), Buffer.from(raw.buffer)]);
    json.bufferViews.push({ buffer: 0, byteOffset: at, byteLength: raw.byteLength, target: 34962 });
    json.accessors.push({ bufferView: json.bufferViews.length - 1, componentType: 5123, count: uv.length / 2, type: 'VEC2' });
    prim.attributes.TEXCOORD_0 = json.accessors.length - 1;
    uvs.push(Array.from(raw, (r, i) => Math.fround(r) * Math.fround(1 / S) + Math.fround(offset[i % 2])));
  }
  assert.ok(json.meshes[0].primitives.some(textured), 'the head has a textured primitive');
  json.buffers[0].byteLength = bin.length;
  for (const m of json.materials) {
    if (!m.pbrMetallicRoughness?.baseColorTexture) continue;
    m.pbrMetallicRoughness.baseColorTexture.extensions = { KHR_texture_transform: { offset, scale: [1 / S, 1 / S] } };
    m.occlusionTexture = { index: m.pbrMetallicRoughness.baseColorTexture.index };  // an OBJ cannot carry it
  }
  json.images[0].name = 'uv_texture.png';
  json.extensionsUsed = [...new Set([...(json.extensionsUsed ?? []), 'KHR_texture_transform', 'KHR_mesh_quantization'])];
  json.extensionsRequired = [...new Set([...(json.extensionsRequired ?? []), 'KHR_mesh_quantization'])];
  writeGlbFile(input, { json, bin });
  assertValid(input);

  const x = path.join(dir, 'x');
  const r = extract(input, x);
  assert.match(r.stderr, /material \S+'s occlusion texture \(texture \d+\) is not written: the \.mtl carries the base colour only/);
  // The UVs: the transform applied (then v flipped to OBJ's convention), within 1e-6.
  const vt = readFileSync(path.join(x, 'neutral.obj'), 'utf8').split('\n').filter((l) => l.startsWith('vt ')).map((l) => l.split(' ').slice(1).map(Number));
  const want = uvs.flat();
  assert.equal(vt.length * 2, want.length);
  let uvErr = 0;
  vt.forEach(([u, v], i) => { uvErr = Math.max(uvErr, Math.abs(u - want[2 * i]), Math.abs(1 - v - want[2 * i + 1])); });
  console.log(`# facecap-like extract: ${vt.length} vt within ${uvErr.toExponential(2)} of the dequantized UVs`);
  assert.ok(uvErr <= 1e-6, `vt off by ${uvErr}`);
  // The texture under its own name, once.
  assert.ok(existsSync(path.join(x, 'uv_texture.png')), readdirSync(x).join(' '));
  assert.match(readFileSync(path.join(x, 'neutral.mtl'), 'utf8'), /map_Kd uv_texture\.png\n/);
  // The rebuild command keeps the file's order: one --target per file.
  const cmd = /rebuild with: morphkit build (.*) -o OUT\.glb/.exec(r.stdout);
  assert.ok(cmd, r.stdout);
  assert.doesNotMatch(cmd[1], /--targets-dir/);
  const rebuilt = path.join(dir, 'rebuilt.glb');
  build(...cmd[1].split(' '), '-o', rebuilt);
  assertValid(rebuilt);
  assert.deepEqual(threeLoad(rebuilt).meshes[0].targetNames, order);
  // A file whose targets are in name order gets --targets-dir.
  const y = path.join(dir, 'y');
  assert.match(extract(plain, y).stdout, /rebuild with: morphkit build \S+ --targets-dir \S+ --timeline/);

  // KTX2 only (KHR_texture_basisu, required): written as .ktx2, named in the .mtl, with a warning.
  const ktx = path.join(dir, 'ktx.glb');
  const made = spawnSync(process.execPath, [path.join(ROOT_DIR, 'tools/js/make_facecap_like.mjs'), input, ktx], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  const z = path.join(dir, 'z');
  const k = extract(ktx, z);
  assert.match(k.stderr, /image 0 of material \S+ is KTX2 \(Basis Universal\): written as skin-ktx2\.ktx2/);
  assert.equal(readFileSync(path.join(z, 'skin-ktx2.ktx2')).subarray(0, 12).toString('latin1'), '\u00abKTX 20\u00bb\r\n\u001a\n');
  assert.match(readFileSync(path.join(z, 'neutral.mtl'), 'utf8'), /map_Kd skin-ktx2\.ktx2\n/);
});
