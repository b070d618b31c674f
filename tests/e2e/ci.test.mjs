// The CLI in CI and scripts (issue 15): --quiet, --verbose, --warnings-as-errors (exit 5),
// build --report (checked against schema/build-report.schema.json and against inspect), `morphkit
// validate` (exit 3 on errors, 6 when Node.js or the module is missing), sample on a file without
// animation (exit 3), and one name for unnamed targets (target0, ...) in inspect and sample.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync, existsSync, copyFileSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { ROOT, BIN, HEAD, build, morphkit, tempDir, assertValid } from './lib.mjs';

// Debian's Python, where tools/setup.sh installs python3-jsonschema; another python3 on PATH (pyenv)
// may lack the module.
const PYTHON = existsSync('/usr/bin/python3') ? '/usr/bin/python3' : 'python3';

const NEUTRAL = path.join(HEAD, 'neutral.obj');
const HEAD_ARGS = [NEUTRAL, '--targets-dir', HEAD];

function run(env, ...args) {
  const r = spawnSync(BIN, args, { encoding: 'utf8', env: { ...process.env, ...env } });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

// The report against its JSON Schema, with Python's jsonschema (Debian python3-jsonschema).
function assertSchemaValid(reportFile) {
  const code = 'import json,sys,jsonschema\n' +
    'jsonschema.validate(json.load(open(sys.argv[2])), json.load(open(sys.argv[1])))';
  const r = spawnSync(PYTHON, ['-c', code, path.join(ROOT, 'schema/build-report.schema.json'), reportFile],
    { encoding: 'utf8' });
  assert.equal(r.status, 0, `${reportFile} does not follow schema/build-report.schema.json:\n${r.stderr}`);
}

test('--quiet drops the summary lines, --verbose adds timings; data output stays', () => {
  const dir = tempDir('morphkit-ci-');
  const out = path.join(dir, 'head.glb');
  const loud = build(...HEAD_ARGS, '--frames', '6', '-o', out);
  assert.match(loud.stdout, /^morphkit: wrote /m);
  const quiet = build(...HEAD_ARGS, '--frames', '6', '--quiet', '-o', out);
  assert.equal(quiet.stdout, '');
  assert.equal(quiet.stderr, '');
  const before = run({}, '--quiet', 'build', ...HEAD_ARGS, '-o', out);  // before the command name too
  assert.equal(before.code, 0, before.stderr);
  assert.equal(before.stdout, '');
  const verbose = build(...HEAD_ARGS, '--frames', '6', '--verbose', '-o', out);
  assert.match(verbose.stderr, /^morphkit: timings: read [\d.]+ s, encode [\d.]+ s, write [\d.]+ s.*total [\d.]+ s$/m);
  assertValid(out);
  const sampled = morphkit('sample', out, '--quiet');
  assert.equal(sampled.code, 0, sampled.stderr);
  assert.match(sampled.stdout, /^clip,frame,time,anger,/m);
});

test('--warnings-as-errors: exit 5 when a warning was printed, 0 when none', () => {
  const dir = tempDir('morphkit-ci-');
  const out = path.join(dir, 'head.glb');
  const warned = build(...HEAD_ARGS, '--position-bits', '12', '-o', out);
  assert.match(warned.stderr, /^morphkit: warning: --position-bits ignored: it only applies with --quantize$/m);
  const strict = morphkit('build', ...HEAD_ARGS, '--position-bits', '12', '--warnings-as-errors', '-o', out);
  assert.equal(strict.code, 5, strict.stderr);
  assert.match(strict.stderr, /^morphkit: error: 1 warning with --warnings-as-errors \(exit code 5\)$/m);
  assert.ok(existsSync(out), 'the output is still written');
  const clean = morphkit('build', ...HEAD_ARGS, '--warnings-as-errors', '-o', out);
  assert.equal(clean.code, 0, clean.stderr);
  // Errors keep their own code: a missing target is exit 3 with or without the switch.
  const missing = morphkit('build', NEUTRAL, '--target', path.join(dir, 'nope.obj'), '--warnings-as-errors',
    '--position-bits', '12', '-o', out);
  assert.equal(missing.code, 3, missing.stderr);
});

test('build --report: counts, bytes, warnings, timings and quantization error, as inspect reads the file', () => {
  const dir = tempDir('morphkit-ci-');
  const out = path.join(dir, 'head.glb'), report = path.join(dir, 'report.json');
  build(...HEAD_ARGS, '--frames', '12', '--quantize', '--position-bits', '14', '--report', report, '-o', out);
  assertValid(out);
  assertSchemaValid(report);
  const r = JSON.parse(readFileSync(report, 'utf8'));
  const info = JSON.parse(morphkit('inspect', out, '--json').stdout);
  assert.equal(r.ok, true);
  assert.deepEqual(r.files, [out]);
  assert.equal(r.counts.targets, info.meshes[0].targets.length);
  assert.equal(r.counts.clips, info.animations.length);
  assert.equal(r.counts.vertices, info.meshes[0].primitives.reduce((n, p) => n + p.vertices, 0));
  assert.equal(r.counts.triangles, info.meshes[0].primitives.reduce((n, p) => n + p.triangles, 0));
  assert.equal(r.bytes.output, info.fileBytes);
  assert.deepEqual(r.bytes.byCategory, info.bytes);
  assert.deepEqual(r.quantization, info.quantization);
  assert.ok(r.quantization.maxMorphedError > 0 && r.quantization.maxMorphedError <= r.quantization.step);
  assert.deepEqual(r.warnings, []);
  assert.ok(r.timings.total >= r.timings.read + r.timings.encode + r.timings.write - 1e-6);

  // A warning goes into the report; a float build has quantization null.
  build(...HEAD_ARGS, '--morph-rounding', 'position', '--report', report, '-o', out);
  assertSchemaValid(report);
  const w = JSON.parse(readFileSync(report, 'utf8'));
  assert.equal(w.quantization, null);
  assert.deepEqual(w.warnings, [{ file: '', line: 0, message: '--morph-rounding ignored: it only applies with --quantize' }]);

  // A failed build still writes its report, with the error and its exit code.
  const failed = morphkit('build', NEUTRAL, '--target', path.join(dir, 'nope.obj'), '--report', report, '-o',
    path.join(dir, 'failed.glb'));
  assert.equal(failed.code, 3, failed.stderr);
  assertSchemaValid(report);
  const f = JSON.parse(readFileSync(report, 'utf8'));
  assert.equal(f.ok, false);
  assert.equal(f.error.exitCode, 3);
  assert.match(f.error.file, /nope\.obj$/);
  assert.ok(!existsSync(path.join(dir, 'failed.glb')));

  // The report may not replace the output, nor go to a missing folder.
  const same = morphkit('build', ...HEAD_ARGS, '--report', out, '-o', out);
  assert.equal(same.code, 2, same.stderr);
  const nowhere = morphkit('build', ...HEAD_ARGS, '--report', path.join(dir, 'no/such/r.json'), '-o', out);
  assert.equal(nowhere.code, 4, nowhere.stderr);
  assert.match(nowhere.stderr, /--report names a folder that does not exist: .*no\/such/);
});

test('inspect --target-engine: what the engine misreads, as warnings (exit 5 with --warnings-as-errors)', () => {
  const dir = tempDir('morphkit-ci-');
  const cubic = path.join(dir, 'cubic.glb'), baked = path.join(dir, 'baked.glb'), hermite = path.join(dir, 'hermite.glb');
  const curves = path.join(ROOT, 'samples/timelines/curves.json');
  build(...HEAD_ARGS, '--timeline', curves, '--quantize', '-o', cubic);
  build(...HEAD_ARGS, '--timeline', curves, '--quantize', '--target-engine', 'blender', '-o', baked);
  build(...HEAD_ARGS, '--frames', '6', '--interpolation', 'hermite', '-o', hermite);
  assertValid(cubic, baked, hermite);
  // Hermite --frames clips have zero tangents at their keys: Blender plays them right (e2e_engines).
  const flat = morphkit('inspect', hermite, '--target-engine', 'blender', '--warnings-as-errors');
  assert.equal(flat.code, 0, flat.stderr);
  const web = morphkit('inspect', cubic, '--target-engine', 'web', '--warnings-as-errors');
  assert.equal(web.code, 0, web.stderr);
  const blender = morphkit('inspect', cubic, '--target-engine', 'blender', '--warnings-as-errors');
  assert.equal(blender.code, 5, blender.stderr);
  assert.match(blender.stderr, /^morphkit: warning: .*cubic\.glb: animation 'frown-cubic' is CUBICSPLINE with tangents: Blender 3\.4\.1 misreads it/m);
  assert.doesNotMatch(blender.stderr, /'crossfade'/, 'its Hermite keys have zero tangents');
  assert.match(blender.stdout, /^mesh 0 /m, 'the description is still printed');
  const assimp = morphkit('inspect', cubic, '--target-engine', 'assimp');
  assert.equal(assimp.code, 0);
  assert.match(assimp.stderr, /KHR_mesh_quantization: assimp 5\.2\.5 misreads it: KHR_mesh_quantization positions are read as garbage; rebuild without --quantize/);
  // The preset's output: no CUBICSPLINE left; the Catmull-Rom clip's undershoot, now keyed, is what
  // Blender still clamps (its one warning, which the build printed too).
  const fixed = morphkit('inspect', baked, '--target-engine', 'blender');
  assert.equal(fixed.code, 0, fixed.stderr);
  assert.deepEqual(fixed.stderr.split('\n').filter((l) => l.includes('warning')).map((l) => l.replace(/^.*?: animation/, 'animation')),
    ["animation 'wince-catmull-rom' keys weights down to -0.08889: Blender 3.4.1 misreads it: weights below 0 play as 0 " +
     "(the importer leaves the shape key's slider range at [0, 1]); author the clip within [0, 1] (linear and Hermite keys within [0, 1] stay within it)"]);
  assert.equal(morphkit('inspect', cubic, '--target-engine', 'unity').code, 2);
});

test('validate: the pinned Khronos validator with morphkit exit codes', () => {
  const dir = tempDir('morphkit-ci-');
  const good = path.join(dir, 'head.glb');
  build(...HEAD_ARGS, '--frames', '6', '-o', good);
  const ok = morphkit('validate', good);
  assert.equal(ok.code, 0, ok.stderr);
  assert.match(ok.stdout, /^morphkit: validate .*head\.glb: 0 errors, 0 warnings, \d+ infos, \d+ hints$/m);
  const verbose = morphkit('validate', '--verbose', good);
  assert.match(verbose.stderr, /^morphkit: glTF-Validator 2\.0\.0-dev\.[\d.]+ /m);

  // Errors: exit 3, each with its JSON pointer.
  const bad = path.join(dir, 'bad.gltf');
  writeFileSync(bad, JSON.stringify({ asset: { version: '2.0' }, scene: 3 }));
  const r = morphkit('validate', good, bad);
  assert.equal(r.code, 3, r.stderr);
  assert.match(r.stderr, /^morphkit: error: .*bad\.gltf: \/scene: UNRESOLVED_REFERENCE: /m);

  // Warnings are morphkit warnings: exit 0, or 5 with --warnings-as-errors.
  const warned = path.join(dir, 'warned.gltf');
  writeFileSync(warned, JSON.stringify({ asset: { version: '2.0', unexpected: 1 } }));
  const w = morphkit('validate', warned);
  assert.equal(w.code, 0, w.stderr);
  assert.match(w.stderr, /^morphkit: warning: .*warned\.gltf: glTF-Validator: \/asset\/unexpected: UNEXPECTED_PROPERTY: /m);
  assert.equal(morphkit('validate', '--warnings-as-errors', warned).code, 5);

  const missing = morphkit('validate', path.join(dir, 'nope.glb'));
  assert.equal(missing.code, 3);
  assert.match(missing.stderr, /nope\.glb: no such file/);

  // Without Node.js, or without the npm module: a message saying what to install, exit 6.
  const noNode = run({ MORPHKIT_NODE: path.join(dir, 'no-node') }, 'validate', good);
  assert.equal(noNode.code, 6, noNode.stderr);
  assert.match(noNode.stderr, /^morphkit: error: validate needs Node\.js: cannot run .*no-node/m);
  assert.match(noNode.stderr, /^morphkit: hint: install Node\.js 20/m);
  mkdirSync(path.join(dir, 'tools/js'), { recursive: true });
  copyFileSync(path.join(ROOT, 'tools/js/validate.mjs'), path.join(dir, 'tools/js/validate.mjs'));
  const noModule = run({ MORPHKIT_VALIDATOR: path.join(dir, 'tools/js/validate.mjs') }, 'validate', good);
  assert.equal(noModule.code, 6, noModule.stderr);
  assert.match(noModule.stderr, /validate needs the npm module gltf-validator/);
  assert.match(noModule.stderr, /^morphkit: hint: run 'npm ci'/m);
});

test('sample on a file without animation: a clear error, exit 3', () => {
  const dir = tempDir('morphkit-ci-');
  const out = path.join(dir, 'still.glb');
  build(...HEAD_ARGS, '-o', out);
  assertValid(out);
  const r = morphkit('sample', out);
  assert.equal(r.code, 3, r.stderr);
  assert.equal(r.stdout, '');
  assert.match(r.stderr, /^morphkit: error: .*still\.glb: the file has no animations: no morph weights to sample$/m);
  assert.match(r.stderr, /^morphkit: hint: add clips with morphkit animate, or build with --frames N/m);
});

test('unnamed targets are target0, target1, ... in inspect and in sample alike', () => {
  const dir = tempDir('morphkit-ci-');
  const named = path.join(dir, 'named.gltf');
  build(...HEAD_ARGS, '--frames', '4', '-o', named);
  const doc = JSON.parse(readFileSync(named, 'utf8'));
  const count = doc.meshes[0].primitives[0].targets.length;
  delete doc.meshes[0].extras.targetNames;
  const unnamed = path.join(dir, 'unnamed.gltf');
  writeFileSync(unnamed, JSON.stringify(doc));
  assertValid(unnamed);
  const want = Array.from({ length: count }, (_, i) => `target${i}`);
  const info = JSON.parse(morphkit('inspect', unnamed, '--json').stdout);
  assert.deepEqual(info.meshes[0].targets.map((t) => t.name), want);
  assert.match(morphkit('inspect', unnamed).stdout, /^  target 0 'target0': /m);
  const sampled = JSON.parse(morphkit('sample', unnamed, '--format', 'json').stdout);
  for (const clip of sampled.clips) assert.deepEqual(clip.targets, want);
});

test('--help shows examples and the exit codes', () => {
  const top = morphkit('--help');
  assert.match(top.stdout, /Examples:\n  morphkit build /);
  assert.match(top.stdout, /5 warnings with --warnings-as-errors, 6 a tool the command runs/);
  assert.match(morphkit('build', '--help').stdout, /--report build\.json/);
  assert.match(morphkit('validate', '--help').stdout, /morphkit validate --warnings-as-errors/);
});
