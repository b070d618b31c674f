// Compact output end to end: {sparse never, auto} x {float, quantized} x {none, meshopt} on the
// bundled head and the real ICT rig. Every output must pass the Khronos validator, load in three.js
// with its target names, and decode (independently, tests/e2e/glbdecode.mjs) to base and morphed
// positions within the documented bound of the float output (docs/compression.md).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { statSync, existsSync } from 'node:fs';
import path from 'node:path';
import { build, assertValid, threeLoad, tempDir, morphkit, HEAD, ICT, ictSkip } from './lib.mjs';
import { spawnSync } from 'node:child_process';
import { decodePositions, comparePositions, decodeWorld, positionError, readCompactGlb, readAccessor } from './glbdecode.mjs';
import { threePositions } from '../../tools/bench/three_positions.mjs';

// Quantized storage (docs/compression.md): base POSITION non-normalized SHORT with exact integer
// min/max; target POSITION non-normalized BYTE when every component of that accessor is within
// +-127 steps, else SHORT (then some component is beyond +-127: BYTE was not possible).
function checkQuantizedStorage(json, name) {
  for (const prim of json.meshes[0].primitives) {
    const pos = json.accessors[prim.attributes.POSITION];
    assert.equal(pos.componentType, 5122, `${name}: base POSITION type`);
    assert.ok(!pos.normalized, `${name}: base POSITION must not be normalized`);
    assert.ok([...pos.min, ...pos.max].every(Number.isInteger), `${name}: POSITION min/max in integer units`);
    for (const t of prim.targets || []) {
      const d = json.accessors[t.POSITION];
      assert.ok(!d.normalized, `${name}: target POSITION must not be normalized`);
      const reach = Math.max(...d.min.map(Math.abs), ...d.max.map(Math.abs));
      assert.equal(d.componentType, reach <= 127 ? 5120 : 5122, `${name}: target POSITION type for reach ${reach}`);
      if (d.componentType === 5120 && d.bufferView !== undefined)
        assert.equal(json.bufferViews[d.bufferView].byteStride, 4, `${name}: BYTE VEC3 deltas padded to stride 4`);
    }
  }
}

const haveFlags = /--quantize/.test(morphkit('build', '--help').stdout || '');
const flagSkip = haveFlags ? false : 'skipped: this morphkit has no --quantize/--compress (see tools/cli/compress_options.hpp)';
const headSkip = flagSkip || (existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet');

const MODES = [];
for (const sparse of ['never', 'auto'])
  for (const quantize of [false, true])
    for (const compress of ['none', 'meshopt']) MODES.push({ sparse, quantize, compress });
const label = (m) => `${m.sparse}-${m.quantize ? 'q' : 'f'}-${m.compress}`;

// three.js decodes the integer (BYTE/SHORT, non-normalized) positions and morph attributes to the
// same world positions as the independent decoder, and its morph targets move something.
async function assertThreeAgrees(file, got, eps, step, name) {
  const three = await threePositions(file);
  assert.equal(three.primitives.length, got.primitives.length);
  let worst = 0, moved = 0;
  three.primitives.forEach((p, i) => {
    const q = got.primitives[i];
    p.base.forEach((x, k) => { worst = Math.max(worst, Math.abs(x - q.base[k])); });
    assert.equal(p.morphed.length, q.morphed.length);
    p.morphed.forEach((mp, t) => mp.forEach((x, k) => {
      worst = Math.max(worst, Math.abs(x - q.morphed[t][k]));
      moved = Math.max(moved, Math.abs(x - p.base[k]));
    }));
  });
  assert.ok(worst <= eps, `${name}: three.js positions differ from the decoder by ${worst}`);
  assert.ok(moved > step, `${name}: three.js morph targets do not move anything`);
}

// Each primitive's triangles as sorted keys of their stored corner positions (rotated to start at
// the smallest, so winding counts and vertex order does not): meshopt's reorder and index codec
// must give back the same triangles as the uncompressed file.
async function trianglesByPosition(file) {
  const glb = await readCompactGlb(file);
  return glb.json.meshes[0].primitives.map((p) => {
    const pos = readAccessor(glb, p.attributes.POSITION), idx = readAccessor(glb, p.indices);
    const key = (i) => `${pos[3 * i]},${pos[3 * i + 1]},${pos[3 * i + 2]}`;
    const tris = [];
    for (let t = 0; t < idx.length; t += 3) {
      const k = [key(idx[t]), key(idx[t + 1]), key(idx[t + 2])];
      let r = 0;
      for (let j = 1; j < 3; j++) if (k[j] < k[r]) r = j;
      tris.push(`${k[r]}|${k[(r + 1) % 3]}|${k[(r + 2) % 3]}`);
    }
    return tris.sort();
  });
}

async function matrix(inputArgs, expectTargets) {
  const dir = tempDir('morphkit-compress-');
  const outs = {};
  for (const m of MODES) {
    const out = path.join(dir, `${label(m)}.glb`);
    const r = build(...inputArgs, '--sparse', m.sparse, ...(m.quantize ? ['--quantize'] : []), '--compress', m.compress,
      '-o', out);
    assert.match(r.stdout, /size: input \d+ bytes, output \d+ bytes: geometry \d+ targets \d+/);
    if (m.quantize) assert.match(r.stdout, /quantization: step .*max position error/);
    outs[label(m)] = out;
  }
  assertValid(...Object.values(outs));
  const reference = await decodePositions(outs['never-f-none']);
  for (const m of MODES) {
    const file = outs[label(m)];
    assert.deepEqual(threeLoad(file).meshes[0].targetNames, expectTargets, `${label(m)}: three.js target names`);
    const got = await decodePositions(file);
    // Float: exact up to float rounding. Quantized (docs/compression.md): half a step (base), one step
    // (base + delta), step = node scale = h / (2^(bits-1) - 1) with --position-bits (default 14): positions
    // and deltas are non-normalized grid steps.
    const mag = Math.max(...reference.primitives.flatMap((p) => [...p.base].map(Math.abs)));
    const eps = 4e-7 * mag;
    const step = m.quantize ? got.scale : 0;
    const r = comparePositions(got, reference, step / 2 + eps, step + eps);
    assert.equal(r.unmatched, 0, `${label(m)}: ${r.unmatched} vertices differ from the float build beyond the bound`);
    if (m.quantize) {
      assert.ok(r.worstBase > 0, `${label(m)}: quantized output should not be exact`);
      checkQuantizedStorage(got.json, label(m));
      await assertThreeAgrees(file, got, eps, step, label(m));
    }
  }
  for (const sparse of ['never', 'auto'])
    for (const q of ['f', 'q']) {
      const plain = await trianglesByPosition(outs[`${sparse}-${q}-none`]);
      const packed = await trianglesByPosition(outs[`${sparse}-${q}-meshopt`]);
      assert.equal(packed.length, plain.length);
      packed.forEach((t, i) => assert.deepEqual(t, plain[i], `${sparse}-${q}-meshopt: primitive ${i} triangles differ`));
    }
  for (const q of ['f', 'q'])
    for (const c of ['none', 'meshopt']) {
      const auto = statSync(outs[`auto-${q}-${c}`]).size, never = statSync(outs[`never-${q}-${c}`]).size;
      assert.ok(auto <= never, `--sparse auto (${auto} bytes) larger than never (${never}) for ${q}-${c}`);
    }
  return outs;
}

test('head sample: every mode validates, loads and decodes within tolerance; auto <= never', { skip: headSkip }, async () => {
  const outs = await matrix([path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD],
    ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise']);
  assert.ok(statSync(outs['auto-q-meshopt']).size < statSync(outs['never-f-none']).size / 2);
});

test('ICT rig --scale 0.01: every mode validates, loads and decodes within tolerance; auto <= never',
  { skip: flagSkip || ictSkip }, async () => {
    const neutral = path.join(ICT, 'generic_neutral_mesh.obj');
    const r = morphkit('build', neutral, '--targets-dir', ICT, '--scale', '0.01', '-o', path.join(tempDir(), 'n.glb'));
    assert.equal(r.code, 0, r.stderr);
    const names = threeLoad(path.join(path.dirname(r.stdout.match(/wrote (\S+):/)[1]), 'n.glb')).meshes[0].targetNames;
    const outs = await matrix([neutral, '--targets-dir', ICT, '--scale', '0.01'], names);
    // The benchmark's error half (docs/compression.md): our quantized meshopt output is no less
    // accurate than gltfpack -cc applied to our float output (base and morphed, per axis and 3D).
    const gpOut = path.join(tempDir(), 'gp.glb');
    const gp = spawnSync('gltfpack', ['-cc', '-i', outs['never-f-none'], '-o', gpOut]);
    if (gp.error) return;  // gltfpack not installed: nothing to compare with
    assert.equal(gp.status, 0, String(gp.stderr));
    const ref = await decodeWorld(outs['never-f-none']);
    const ours = positionError(await decodeWorld(outs['auto-q-meshopt']), ref);
    const theirs = positionError(await decodeWorld(gpOut), ref);
    assert.equal(ours.unmatched, 0);
    for (const k of ['base', 'morphed'])
      for (const m of ['maxAxis', 'max'])
        assert.ok(ours[k][m] <= theirs[k][m], `${k} ${m}: ours ${ours[k][m]} > gltfpack's ${theirs[k][m]}`);
  });

test('ICT rig --drop-unused-texcoords: warns, drops TEXCOORD_0, welds, stays valid and within tolerance',
  { skip: flagSkip || ictSkip }, async () => {
    const dir = tempDir('morphkit-dropuv-');
    const neutral = path.join(ICT, 'generic_neutral_mesh.obj');
    const ref = path.join(dir, 'f.glb'), out = path.join(dir, 'd.glb'), kept = path.join(dir, 'k.glb');
    build(neutral, '--targets-dir', ICT, '--scale', '0.01', '-o', ref);
    build(neutral, '--targets-dir', ICT, '--scale', '0.01', '--quantize', '--compress', 'meshopt', '-o', kept);
    const r = build(neutral, '--targets-dir', ICT, '--scale', '0.01', '--quantize', '--compress', 'meshopt',
      '--drop-unused-texcoords', '-o', out);
    assert.match(r.stderr, /TEXCOORD_0 dropped from \d+ primitive\(s\).*no texture.*\d+ vertices .* welded/);
    assert.doesNotMatch(morphkit('build', neutral, '--targets-dir', ICT, '--scale', '0.01', '-o', path.join(dir, 'x.glb')).stderr,
      /TEXCOORD_0 dropped/, 'off by default');
    assertValid(out);
    const got = await decodePositions(out);
    assert.ok(got.json.meshes[0].primitives.every((p) => p.attributes.TEXCOORD_0 === undefined));
    checkQuantizedStorage(got.json, 'drop-uv');
    const count = (j) => j.meshes[0].primitives.reduce((n, p) => n + j.accessors[p.attributes.POSITION].count, 0);
    assert.ok(count(got.json) < count((await decodePositions(kept)).json), 'UV-seam vertices welded');
    const e = positionError(await decodeWorld(out), await decodeWorld(ref));
    assert.equal(e.unmatched, 0);
    // Near-coincident reference positions can go uncovered by the nearest-match rule (31 on the ICT rig
    // with or without the option): welding must not add any.
    const k = positionError(await decodeWorld(kept), await decodeWorld(ref));
    assert.ok(e.uncoveredReference <= k.uncoveredReference, `${e.uncoveredReference} > ${k.uncoveredReference}`);
    assert.ok(e.base.maxAxis <= got.scale / 2 * (1 + 1e-6) && e.morphed.maxAxis <= got.scale * (1 + 1e-6),
      `error ${e.base.maxAxis} / ${e.morphed.maxAxis} beyond the bound for step ${got.scale}`);
    assert.ok(statSync(out).size < statSync(kept).size);
  });

test('inspect counts compressed meshopt bytes, not decoded ones', { skip: headSkip }, () => {
  const dir = tempDir();
  const plain = path.join(dir, 'plain.glb'), packed = path.join(dir, 'packed.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--quantize', '-o', plain);
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--quantize', '--compress', 'meshopt', '-o', packed);
  const a = JSON.parse(morphkit('inspect', plain, '--json').stdout);
  const r = morphkit('inspect', packed, '--json');
  assert.equal(r.code, 0, r.stderr);
  const b = JSON.parse(r.stdout);
  const sum = (j) => Object.values(j.bytes).reduce((x, y) => x + y, 0);
  assert.ok(sum(b) < sum(a), `meshopt bytes ${sum(b)} not below plain ${sum(a)}`);
  assert.ok(sum(b) <= b.fileBytes);
  assert.deepEqual(b.meshes[0].targets.map((t) => t.name), a.meshes[0].targets.map((t) => t.name));
  // The decoded copy is read for displacements: close to the plain file's.
  b.meshes[0].targets.forEach((t, i) => assert.ok(Math.abs(t.maxDisplacement - a.meshes[0].targets[i].maxDisplacement) < 1e-3));
});

// --position-error E with either rounding: the grid step is E (delta) or 2E (position), every base
// and morphed position decodes within E of the float build, the build prints and records the
// measured error, and inspect reports that record.
test('head sample --position-error: both roundings stay within the error, inspect reports it', { skip: headSkip }, async () => {
  const dir = tempDir('morphkit-perr-');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD];
  const ref = path.join(dir, 'f.glb');
  build(...args, '--sparse', 'never', '-o', ref);
  const reference = await decodePositions(ref);
  const E = 5e-5;
  const sizes = {};
  for (const rounding of ['delta', 'position']) {
    const out = path.join(dir, `${rounding}.glb`);
    const r = build(...args, '--quantize', '--compress', 'meshopt', '--position-error', String(E), '--morph-rounding', rounding,
      '-o', out);
    sizes[rounding] = statSync(out).size;
    assertValid(out);
    const got = await decodePositions(out);
    const step = rounding === 'position' ? 2 * E : E;
    assert.ok(got.scale <= step && got.scale > step * (1 - 1e-6), `${rounding}: step ${got.scale}, expected ${step}`);
    const eps = 1e-7;
    const c = comparePositions(got, reference, E + eps, E + eps);
    assert.equal(c.unmatched, 0, `${rounding}: ${c.unmatched} vertices beyond ${E}`);
    if (rounding === 'position') assert.ok(c.worstMorphed <= got.scale / 2 + eps, `morphed ${c.worstMorphed} beyond half a step`);
    await assertThreeAgrees(out, got, 1e-6, got.scale, rounding);
    const printed = r.stdout.match(/max position error (\S+) \(base\), (\S+) \(morphed/);
    assert.ok(printed, r.stdout);
    const info = JSON.parse(morphkit('inspect', out, '--json').stdout);
    assert.ok(info.quantization, 'inspect reports the recorded error');
    assert.ok(Math.abs(info.quantization.step - got.scale) <= got.scale * 1e-6);
    assert.equal(info.quantization.maxBaseError.toPrecision(3), Number(printed[1]).toPrecision(3));
    assert.equal(info.quantization.maxMorphedError.toPrecision(3), Number(printed[2]).toPrecision(3));
    assert.ok(info.quantization.maxMorphedError <= E && info.quantization.maxBaseError <= E);
    // The decoder's measure never exceeds what the build recorded.
    assert.ok(c.worstBase <= info.quantization.maxBaseError + eps && c.worstMorphed <= info.quantization.maxMorphedError + eps,
      `decoded ${c.worstBase} / ${c.worstMorphed} beyond the record`);
    assert.match(morphkit('inspect', out).stdout, /quantization: step .* measured by morphkit build/);
  }
  // Position rounding needs no finer grid for the same error, so at one E it is the smaller file.
  assert.ok(sizes.position < sizes.delta, JSON.stringify(sizes));
  const bad = morphkit('build', ...args, '--quantize', '--position-error', '1e-9', '-o', path.join(dir, 'x.glb'));
  assert.equal(bad.code, 2);
  assert.match(bad.stderr, /finer than 16-bit storage.*\n.*hint: use --position-error \S+ or more/);
  assert.ok(!existsSync(path.join(dir, 'x.glb')));
  assert.match(morphkit('build', ...args, '--position-error', '1e-4', '-o', path.join(dir, 'y.glb')).stderr,
    /warning: --position-error ignored: it only applies with --quantize/);
  assert.equal(morphkit('build', ...args, '--quantize', '--position-error', '1e-4', '--position-bits', '12', '-o',
    path.join(dir, 'z.glb')).code, 2);
});

test('ICT rig --merge-materials: one primitive per written material, names kept, positions within the bound',
  { skip: flagSkip || ictSkip }, async () => {
    const dir = tempDir('morphkit-merge-');
    const neutral = path.join(ICT, 'generic_neutral_mesh.obj');
    const ref = path.join(dir, 'f.glb'), out = path.join(dir, 'm.glb');
    build(neutral, '--targets-dir', ICT, '--scale', '0.01', '-o', ref);
    const r = build(neutral, '--targets-dir', ICT, '--scale', '0.01', '--quantize', '--compress', 'meshopt',
      '--drop-unused-texcoords', '--merge-materials', '-o', out);
    assert.match(r.stderr, /materials with the same colour and texture merged \(--merge-materials\): .* into 'M_Face'.*mergedFrom; \d+ vertices they shared welded/);
    assertValid(out);
    const json = (await decodePositions(out)).json;
    const refJson = (await decodePositions(ref)).json;
    const names = (j) => j.meshes[0].primitives.flatMap((p) => [j.materials[p.material].name,
      ...(j.materials[p.material].extras?.mergedFrom || [])]);
    assert.deepEqual(names(json).sort(), names(refJson).sort(), 'every OBJ material name is kept');
    assert.ok(json.meshes[0].primitives.length < refJson.meshes[0].primitives.length);
    // Merged materials were written the same: colour, metal/rough, alpha.
    const written = (m) => JSON.stringify({ ...m, name: undefined, extras: undefined });
    const byName = Object.fromEntries(refJson.materials.map((m) => [m.name, written(m)]));
    for (const m of json.materials)
      for (const n of m.extras?.mergedFrom || []) assert.equal(byName[n], written(m), `${n} merged into ${m.name}`);
    assert.deepEqual(threeLoad(out).meshes[0].targetNames, threeLoad(ref).meshes[0].targetNames);
    const got = await decodeWorld(out);
    const e = positionError(got, await decodeWorld(ref));
    assert.equal(e.unmatched, 0);
    const step = (await decodePositions(out)).scale;
    assert.ok(e.base.maxAxis <= step / 2 * (1 + 1e-6) && e.morphed.maxAxis <= step * (1 + 1e-6));
  });

// The benchmark's goal (docs/compression.md), asserted: with --position-error set to gltfpack's own
// morphed error (lowered in 3% steps until every measure of ours is at most gltfpack's: base and
// morphed, per axis, 3D and RMS), our --quantize --compress meshopt output, on equal terms (unused
// UVs dropped, equal materials merged, as gltfpack does by default), is smaller than gltfpack -cc
// applied to our float output.
test('ICT rig: smaller than gltfpack -cc at no larger position error on every measure', { skip: flagSkip || ictSkip }, async () => {
  const dir = tempDir('morphkit-goal-');
  const neutral = path.join(ICT, 'generic_neutral_mesh.obj');
  const ref = path.join(dir, 'f.glb'), gpOut = path.join(dir, 'gp.glb');
  build(neutral, '--targets-dir', ICT, '--scale', '0.01', '-o', ref);
  const gp = spawnSync('gltfpack', ['-cc', '-i', ref, '-o', gpOut]);
  if (gp.error) return;  // gltfpack not installed: nothing to compare with
  assert.equal(gp.status, 0, String(gp.stderr));
  const want = await decodeWorld(ref);
  const theirs = positionError(await decodeWorld(gpOut), want);
  let E = theirs.morphed.maxAxis, ours, out;
  for (let tries = 0; tries < 5; tries++, E *= 0.97) {
    out = path.join(dir, `ours-${tries}.glb`);
    build(neutral, '--targets-dir', ICT, '--scale', '0.01', '--quantize', '--compress', 'meshopt', '--drop-unused-texcoords',
      '--merge-materials', '--position-error', E.toPrecision(3), '-o', out);
    ours = positionError(await decodeWorld(out), want);
    const worse = ['base', 'morphed'].some((k) => ['maxAxis', 'max', 'rms'].some((m) => ours[k][m] > theirs[k][m]));
    if (!worse) break;
  }
  assert.equal(ours.unmatched, 0);
  for (const k of ['base', 'morphed'])
    for (const m of ['maxAxis', 'max', 'rms'])
      assert.ok(ours[k][m] <= theirs[k][m], `${k} ${m}: ours ${ours[k][m]} > gltfpack's ${theirs[k][m]} (E ${E})`);
  assertValid(out);
  assert.ok(statSync(out).size < statSync(gpOut).size, `ours ${statSync(out).size} bytes >= gltfpack's ${statSync(gpOut).size}`);
});
