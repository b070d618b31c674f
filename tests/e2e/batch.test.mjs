// `morphkit batch` (docs/batch.md): 40 jobs of the batch sample (tools/batch_sample.mjs), five of
// them broken (a bad OBJ line, a missing file, a bad option, a line that is not JSON, a path outside
// the manifest's folder), run with --jobs 2. Every good output passes the Khronos validator and is
// the bytes a plain `morphkit build` of the same job gives; every broken job is in the report with
// its file and line; a second run skips every good job; changing one input rebuilds only its job.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync, appendFileSync, mkdirSync, cpSync, statSync, existsSync } from 'node:fs';
import path from 'node:path';
import { ROOT, morphkit, build, assertValid, tempDir } from './lib.mjs';

const PY = '/usr/bin/python3';

// Each text (one JSON document) against schema/NAME, with Debian python3-jsonschema.
function assertSchema(schema, texts, what) {
  const code = 'import json,sys,jsonschema\ns=json.load(open(sys.argv[1]))\n' +
    'for i,l in enumerate(sys.stdin.read().splitlines()):\n  jsonschema.validate(json.loads(l), s)';
  const r = spawnSync(PY, ['-c', code, path.join(ROOT, 'schema', schema)], { input: texts.join('\n'), encoding: 'utf8' });
  assert.equal(r.status, 0, `${what} does not follow schema/${schema}:\n${r.stderr}`);
}

const readReport = (file) => readFileSync(file, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
const flagOf = (key) => '--' + key.replace(/[A-Z]/g, (c) => '-' + c.toLowerCase());

// The sample: 35 variants (one expression each, to stay fast) and a line per variant, then the
// broken lines at fixed places. Returns the manifest's path and its lines.
function makeSample(dir) {
  const gen = spawnSync(process.execPath, [path.join(ROOT, 'tools/batch_sample.mjs'), dir, '--variants', '35',
    '--expressions', '1'], { encoding: 'utf8' });
  assert.equal(gen.status, 0, gen.stderr);
  const manifest = path.join(dir, 'manifest.jsonl');
  const lines = readFileSync(manifest, 'utf8').trim().split('\n');
  // A target with a malformed number on its line 10.
  cpSync(path.join(dir, 'heads/h001'), path.join(dir, 'heads/bad'), { recursive: true });
  const target = path.join(dir, 'heads/bad/anger.obj');
  const text = readFileSync(target, 'utf8').split('\n');
  assert.match(text[9], /^v /);
  text[9] = 'v 1,5 0 0';
  writeFileSync(target, text.join('\n'));
  writeFileSync(path.join(dir, '..', `outside-${path.basename(dir)}.obj`), readFileSync(path.join(dir, 'heads/h001/neutral.obj')));
  const broken = {
    6: JSON.stringify({ command: 'build', neutral: 'heads/bad/neutral.obj', targetsDir: 'heads/bad', output: 'out/bad.glb' }),
    12: JSON.stringify({ command: 'build', neutral: 'heads/h002/gone.obj', targets: ['heads/h002/anger.obj'], output: 'out/gone.glb' }),
    18: JSON.stringify({ command: 'build', neutral: 'heads/h003/neutral.obj', output: 'out/opt.glb', options: { positionBit: 12 } }),
    24: '{"command": "build", "neutral": oops',
    30: JSON.stringify({ command: 'build', neutral: `../outside-${path.basename(dir)}.obj`, output: 'out/outside.glb' }),
  };
  for (const at of Object.keys(broken).map(Number).sort((a, b) => a - b)) lines.splice(at - 1, 0, broken[at]);
  writeFileSync(manifest, lines.join('\n') + '\n');
  return { manifest, lines, broken };
}

test('batch: 40 jobs with --jobs 2, broken ones reported, outputs valid and as built alone, incremental', () => {
  const dir = tempDir('morphkit-batch-');
  const { manifest, lines, broken } = makeSample(dir);
  assert.equal(lines.length, 40);
  const good = lines.map((l, i) => [i + 1, l]).filter(([n]) => !broken[n]).map(([n, l]) => [n, JSON.parse(l)]);
  assertSchema('batch-manifest.schema.json', good.map(([, l]) => JSON.stringify(l)), 'the manifest\'s good lines');

  const report1 = path.join(dir, 'r1.jsonl');
  const r = morphkit('batch', manifest, '--jobs', '2', '--report', report1);
  assert.notEqual(r.code, 0, 'a batch with failed jobs does not exit 0');
  assert.match(r.stderr, /35 ok, 0 skipped, 5 failed \(lines 6, 12, 18, 24, 30\)/);
  const rep = readReport(report1);
  assertSchema('batch-report-line.schema.json', readFileSync(report1, 'utf8').trim().split('\n'), 'r1.jsonl');
  assert.deepEqual(rep.map((j) => j.line), lines.map((_, i) => i + 1), 'one report line per manifest line, in order');
  for (const j of rep) assert.equal(j.status, broken[j.line] ? 'failed' : 'ok', `line ${j.line}: ${j.message}`);
  const byLine = Object.fromEntries(rep.map((j) => [j.line, j]));
  // Each broken job names the file and line at fault.
  assert.match(byLine[6].message, /^heads\/bad\/anger\.obj:10: /);
  assert.equal(byLine[6].exitCode, 3);
  assert.match(byLine[12].message, /heads\/h002\/gone\.obj/);
  assert.equal(byLine[12].exitCode, 3);
  for (const n of [18, 24, 30]) {
    assert.ok(byLine[n].message.startsWith(`${manifest}:${n}: `), byLine[n].message);
    assert.equal(byLine[n].exitCode, 2);
  }
  assert.match(byLine[18].message, /"positionBit" is not an option of build/);
  assert.match(byLine[18].error.advice, /did you mean "positionBits"/);
  assert.match(byLine[24].message, /not a JSON object/);
  assert.match(byLine[30].message, /outside the input's folder/);
  assert.ok(!existsSync(path.join(dir, 'out/bad.glb')), 'no half-written output of a failed job');

  // Every good output is valid, and is what `morphkit build` alone makes of the same request.
  const outputs = good.map(([, l]) => path.join(dir, l.output));
  assertValid(...outputs);
  const alone = path.join(dir, 'alone');
  mkdirSync(alone);
  for (const [n, l] of good) {  // every one of them: a build of one expression takes ~0.1 s
    const flags = Object.entries(l.options).flatMap(([k, v]) => (v === true ? [flagOf(k)] : [flagOf(k), String(v)]));
    const out = path.join(alone, path.basename(l.output));
    build(path.join(dir, l.neutral), '--targets-dir', path.join(dir, l.targetsDir), ...flags, '-o', out);
    assert.ok(readFileSync(out).equals(readFileSync(path.join(dir, l.output))), `line ${n}: batch and build differ`);
  }

  // A second run skips every good job and leaves its output untouched.
  const mtimes = outputs.map((f) => statSync(f).mtimeMs);
  const report2 = path.join(dir, 'r2.jsonl');
  morphkit('batch', manifest, '--jobs', '2', '--report', report2);
  for (const j of readReport(report2)) assert.equal(j.status, broken[j.line] ? 'failed' : 'skipped', `line ${j.line}`);
  assert.deepEqual(outputs.map((f) => statSync(f).mtimeMs), mtimes);

  // One input changed: only its job runs again.
  const [changedLine, changed] = good[7];
  appendFileSync(path.join(dir, changed.neutral), '# edited\n');
  const report3 = path.join(dir, 'r3.jsonl');
  morphkit('batch', manifest, '--jobs', '2', '--report', report3);
  for (const j of readReport(report3)) {
    const want = broken[j.line] ? 'failed' : j.line === changedLine ? 'ok' : 'skipped';
    assert.equal(j.status, want, `line ${j.line}`);
  }

  // --force runs it all again, --line only the lines named; the bytes stay the same.
  const before = readFileSync(outputs[0]);
  const one = morphkit('batch', manifest, '--line', '1', '--force', '--report', path.join(dir, 'r4.jsonl'));
  assert.equal(one.code, 0, one.stderr);
  const r4 = readReport(path.join(dir, 'r4.jsonl'));
  assert.deepEqual(r4.map((j) => [j.line, j.status]), [[1, 'ok']]);
  assert.ok(readFileSync(outputs[0]).equals(before));
});

test('batch: a job over its memory or time limit is failed and the batch goes on', () => {
  const dir = tempDir('morphkit-batch-');
  const gen = spawnSync(process.execPath, [path.join(ROOT, 'tools/batch_sample.mjs'), dir, '--variants', '2',
    '--expressions', '1'], { encoding: 'utf8' });
  assert.equal(gen.status, 0, gen.stderr);
  const manifest = path.join(dir, 'manifest.jsonl');
  // A 400 x 400 grid (24 MB of OBJ) needs far more than 32 MiB of address space; a one-target
  // sample head builds in under 20 MiB (measured: docs/batch.md).
  const grid = spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/make_grid.mjs'), path.join(dir, 'grid'),
    '--side', '400'], { encoding: 'utf8' });
  assert.equal(grid.status, 0, grid.stderr);
  const lines = readFileSync(manifest, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  lines[0] = { command: 'build', neutral: 'grid/neutral.obj', output: 'out/grid.glb' };
  lines[1].options.threads = 1;
  writeFileSync(manifest, lines.map((l) => JSON.stringify(l)).join('\n') + '\n');
  const report = path.join(dir, 'r.jsonl');
  const r = morphkit('batch', manifest, '--jobs', '2', '--job-memory', '32', '--report', report);
  assert.equal(r.code, 1, r.stderr);
  const [mem, ok] = readReport(report);
  assert.equal(mem.status, 'failed');
  assert.equal(mem.exitCode, 1);
  assert.match(mem.message, /ran out of memory under the job's limit of 32 MiB/);
  assert.equal(ok.status, 'ok', 'the other job still ran');
  assertValid(path.join(dir, ok.output));
  assert.ok(!existsSync(path.join(dir, mem.output)), 'no output of the failed job');
  // A time limit no build meets: both killed, both failed, the parent reports them.
  const t = morphkit('batch', manifest, '--jobs', '2', '--force', '--job-timeout', '0.001', '--report', report);
  assert.equal(t.code, 1, t.stderr);
  for (const j of readReport(report)) assert.match(j.message, /took longer than the job's time limit of 0.001 s/);
  assert.match(t.stderr, /0 ok, 0 skipped, 2 failed \(lines 1, 2\)/);
});

test('batch: extract, animate and targets lines, on a batch\'s outputs', () => {
  const dir = tempDir('morphkit-batch-');
  const gen = spawnSync(process.execPath, [path.join(ROOT, 'tools/batch_sample.mjs'), dir, '--variants', '2',
    '--expressions', '1'], { encoding: 'utf8' });
  assert.equal(gen.status, 0, gen.stderr);
  assert.equal(morphkit('batch', path.join(dir, 'manifest.jsonl')).code, 0);
  const edits = [
    { command: 'extract', input: 'out/j001.glb', output: 'extracted/j001' },
    { command: 'animate', input: 'out/j002.glb', output: 'edited/anim.glb', replaceClips: true, options: { frames: 12 } },
    { command: 'targets', input: 'out/j001.glb', output: 'edited/renamed.glb', rename: ['anger=angry'] },
  ];
  const manifest = path.join(dir, 'edits.jsonl');
  writeFileSync(manifest, edits.map((l) => JSON.stringify(l)).join('\n') + '\n');
  assertSchema('batch-manifest.schema.json', edits.map((l) => JSON.stringify(l)), 'edits.jsonl');
  const report = path.join(dir, 'edits-report.jsonl');
  const r = morphkit('batch', manifest, '--jobs', '2', '--report', report);
  assert.equal(r.code, 0, r.stderr);
  assertSchema('batch-report-line.schema.json', readFileSync(report, 'utf8').trim().split('\n'), 'edits-report.jsonl');
  assert.deepEqual(readReport(report).map((j) => [j.command, j.status]), [['extract', 'ok'], ['animate', 'ok'], ['targets', 'ok']]);
  assert.ok(existsSync(path.join(dir, 'extracted/j001/neutral.obj')));
  assertValid(path.join(dir, 'edited/anim.glb'), path.join(dir, 'edited/renamed.glb'));
  const again = morphkit('batch', manifest, '--report', report);
  assert.equal(again.code, 0, again.stderr);
  assert.deepEqual(readReport(report).map((j) => j.status), ['skipped', 'skipped', 'skipped']);
});

test('batch: a manifest with no valid line exits 2', () => {
  const dir = tempDir('morphkit-batch-');
  const manifest = path.join(dir, 'm.jsonl');
  writeFileSync(manifest, 'not json\n{"command": "bild", "output": "a.glb"}\n');
  const r = morphkit('batch', manifest);
  assert.equal(r.code, 2);
  assert.match(r.stderr, /m\.jsonl:1: the line is not a JSON object/);
  assert.match(r.stderr, /m\.jsonl:2: "bild" is not a batch command/);
  assert.match(r.stderr, /did you mean "build"/);
});

test('batch: what inputs name in turn counts (a timeline\'s capture take, a .gltf\'s buffer)', () => {
  const dir = tempDir('morphkit-batch-');
  const gen = spawnSync(process.execPath, [path.join(ROOT, 'tools/batch_sample.mjs'), dir, '--variants', '1',
    '--expressions', '1'], { encoding: 'utf8' });
  assert.equal(gen.status, 0, gen.stderr);
  writeFileSync(path.join(dir, 'take.csv'), 'time,anger\n0,0\n0.5,0.8\n1,0\n');
  writeFileSync(path.join(dir, 'tl.json'), JSON.stringify({ clips: [{ name: 'take', capture: 'take.csv' }] }));
  const lines = [
    { command: 'build', neutral: 'heads/h001/neutral.obj', targetsDir: 'heads/h001', output: 'out/take.gltf',
      options: { timeline: 'tl.json' } },
  ];
  const manifest = path.join(dir, 'm.jsonl');
  writeFileSync(manifest, lines.map((l) => JSON.stringify(l)).join('\n') + '\n');
  const edit = path.join(dir, 'e.jsonl');
  writeFileSync(edit, JSON.stringify({ command: 'extract', input: 'out/take.gltf', output: 'x' }) + '\n');
  const report = path.join(dir, 'r.jsonl');
  const statuses = (m) => {
    const r = morphkit('batch', m, '--report', report);
    assert.equal(r.code, 0, r.stderr);
    return readReport(report).map((j) => j.status);
  };
  assert.deepEqual(statuses(manifest), ['ok']);
  assert.deepEqual(statuses(edit), ['ok']);
  assert.deepEqual(statuses(manifest), ['skipped']);
  assert.deepEqual(statuses(edit), ['skipped']);
  // The take changes: the build runs again; its .bin changes with it, so the extract runs again too.
  writeFileSync(path.join(dir, 'take.csv'), 'time,anger\n0,0\n0.5,0.6\n1,0\n');
  assert.deepEqual(statuses(manifest), ['ok']);
  assert.deepEqual(statuses(edit), ['ok']);
  assert.deepEqual(statuses(edit), ['skipped']);
});
