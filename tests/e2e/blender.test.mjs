// Blender, the third engine the brief names: its own glTF importer (Debian 12's Blender 3.4.1, run
// in background mode by tools/blender/import_report.py) turns our targets into shape keys and our
// clips into actions. Float and --quantize files must import with the target names as shape keys
// and each shape key's world-space displacement equal to the float build's (inspect): to 1e-6 for
// float, within two grid steps quantized. meshopt and Draco files are reported, not asserted: this
// Blender's importer has no EXT_meshopt_compression, and Debian's build ships no Draco library
// (docs/compression.md, "Readers").
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { ROOT, HEAD, build, morphkit, tempDir } from './lib.mjs';

const haveBlender = !spawnSync('blender', ['--version'], { encoding: 'utf8' }).error;
const skip = haveBlender ? false : 'skipped: blender is not installed (tools/setup.sh installs it from tools/packages.txt)';

function blenderImport(file) {
  const r = spawnSync('blender', ['-b', '--factory-startup', '--python', path.join(ROOT, 'tools/blender/import_report.py'),
    '--', file], { encoding: 'utf8', timeout: 180000, maxBuffer: 1 << 26 });
  const line = (r.stdout || '').split('\n').find((l) => l.startsWith('MORPHKIT_RESULT '));  // its own line
  assert.ok(line, `no result from Blender for ${file}:\n${r.stdout}\n${r.stderr}`);
  return JSON.parse(line.slice('MORPHKIT_RESULT '.length));
}

test('Blender imports float and quantized files: targets become shape keys that move like the float build', { skip }, () => {
  const dir = tempDir('morphkit-blender-');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '12'];
  const files = {};
  for (const [name, extra] of Object.entries({ float: [], quantized: ['--quantize'],
                                               meshopt: ['--quantize', '--compress', 'meshopt'], draco: ['--compress', 'draco'] })) {
    files[name] = path.join(dir, `${name}.glb`);
    build(...args, ...extra, '-o', files[name]);
  }
  const info = JSON.parse(morphkit('inspect', files.float, '--json').stdout);
  const want = info.meshes[0].targets;
  const step = JSON.parse(morphkit('inspect', files.quantized, '--json').stdout).quantization.step;
  for (const name of ['float', 'quantized']) {
    const r = blenderImport(files[name]);
    assert.equal(r.status, 'loaded', `${name}: ${r.error}`);
    const objects = Object.values(r.shapeKeys);
    assert.ok(objects.length >= 1, `${name}: no mesh with shape keys`);
    for (const keys of objects) assert.deepEqual(keys, ['Basis', ...want.map((t) => t.name)], `${name}: shape keys`);
    const tol = name === 'quantized' ? 2 * step : 1e-6;
    for (const t of want)
      assert.ok(Math.abs(r.displacements[t.name] - t.maxDisplacement) <= tol,
        `${name} ${t.name}: Blender ${r.displacements[t.name]} vs float ${t.maxDisplacement} (tolerance ${tol})`);
    // One action per clip (Blender names it CLIP_OBJECT).
    for (const clip of info.animations)
      assert.ok(r.actions.some((a) => a.startsWith(`${clip.name}_`)), `${name}: no action for clip ${clip.name}: ${r.actions}`);
    console.log(`# Blender ${r.blender} ${name}: shape keys ${want.map((t) => `${t.name} ${r.displacements[t.name].toExponential(4)}`).join(', ')}`);
  }
  for (const name of ['meshopt', 'draco']) {
    const r = blenderImport(files[name]);
    console.log(`# Blender ${name}: ${r.status}${r.error ? `: ${r.error}` : ''}`);
  }
});

test('Blender imports an extracted-and-rebuilt file with the same shape keys and actions', { skip }, () => {
  const dir = tempDir('morphkit-blender-edit-');
  const a = path.join(dir, 'a.glb'), b = path.join(dir, 'b.glb'), x = path.join(dir, 'x');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', path.join(HEAD, '..', 'timelines', 'curves.json'),
    '-o', a);
  const r = morphkit('extract', a, '-o', x);
  assert.equal(r.code, 0, r.stderr);
  build(path.join(x, 'neutral.obj'), '--targets-dir', x, '--timeline', path.join(x, 'clips.json'), '-o', b);
  const want = blenderImport(a), got = blenderImport(b);
  assert.equal(got.status, 'loaded', got.error);
  assert.deepEqual(got.shapeKeys[Object.keys(got.shapeKeys)[0]], want.shapeKeys[Object.keys(want.shapeKeys)[0]]);
  assert.deepEqual(Object.values(got.shapeKeys)[0].slice(1), JSON.parse(morphkit('inspect', a, '--json').stdout)
    .meshes[0].targets.map((t) => t.name));
  for (const [name, d] of Object.entries(want.displacements))
    assert.ok(Math.abs(got.displacements[name] - d) <= 1e-6, `${name}: ${got.displacements[name]} vs ${d}`);
  assert.deepEqual([...got.actions].sort().map((s) => s.replace(/_[^_]*$/, '')), [...want.actions].sort().map((s) => s.replace(/_[^_]*$/, '')));
});
