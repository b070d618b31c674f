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
import { decodePositions, comparePositions, decodeWorld, positionError } from './glbdecode.mjs';

const haveFlags = /--quantize/.test(morphkit('build', '--help').stdout || '');
const flagSkip = haveFlags ? false : 'skipped: this morphkit has no --quantize/--compress (see tools/cli/compress_options.hpp)';
const headSkip = flagSkip || (existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet');

const MODES = [];
for (const sparse of ['never', 'auto'])
  for (const quantize of [false, true])
    for (const compress of ['none', 'meshopt']) MODES.push({ sparse, quantize, compress });
const label = (m) => `${m.sparse}-${m.quantize ? 'q' : 'f'}-${m.compress}`;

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
    // (base + delta), step = node scale / 32767 = h / (2^(bits-1) - 1) with --position-bits (default 14).
    const mag = Math.max(...reference.primitives.flatMap((p) => [...p.base].map(Math.abs)));
    const eps = 4e-7 * mag;
    const step = m.quantize ? got.scale / 32767 : 0;
    const r = comparePositions(got, reference, step / 2 + eps, step + eps);
    assert.equal(r.unmatched, 0, `${label(m)}: ${r.unmatched} vertices differ from the float build beyond the bound`);
    if (m.quantize) assert.ok(r.worstBase > 0, `${label(m)}: quantized output should not be exact`);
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
