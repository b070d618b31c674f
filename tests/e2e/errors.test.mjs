// Bad input: a clear message naming the problem, a distinct non-zero exit code, and no output
// written (an existing output stays untouched).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, readFileSync, existsSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { morphkit, tempDir } from './lib.mjs';

const QUADS = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 5 6 3\n';

function setup() {
  const dir = tempDir('morphkit-errors-');
  const file = (name, text) => { const p = path.join(dir, name); writeFileSync(p, text); return p; };
  const neutral = file('neutral.obj', QUADS);
  const good = file('good.obj', QUADS.replace('v 2 1 0', 'v 2 1 0.5'));
  const out = path.join(dir, 'out.glb');
  return { dir, file, neutral, good, out };
}

// Runs a failing build and checks the message, the exit code and that nothing was written.
function assertFails(s, args, code, pattern) {
  writeFileSync(s.out, 'previous output');
  const before = readdirSync(s.dir).sort();
  const r = morphkit('build', s.neutral, ...args, '-o', s.out);
  assert.equal(r.code, code, `exit code; stderr:\n${r.stderr}`);
  assert.match(r.stderr, /^morphkit: error: /m);
  assert.match(r.stderr, pattern);
  assert.equal(readFileSync(s.out, 'utf8'), 'previous output', 'existing output was touched');
  assert.deepEqual(readdirSync(s.dir).sort(), before, 'a file was left behind');
}

test('a target with fewer positions names the file and both counts (exit 3)', () => {
  const s = setup();
  const fewer = s.file('fewer.obj', 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n');
  assertFails(s, ['--target', fewer], 3, /fewer\.obj: has 4 vertices; the neutral, neutral\.obj, has 6/);
});

test('a different face structure names the target line and the face (exit 3)', () => {
  const s = setup();
  const other = s.file('other.obj', QUADS.replace('f 2 5 6 3', 'f 2 5 3 6'));
  assertFails(s, ['--target', other], 3, /other\.obj:8: face 2 differs from the neutral's \(neutral\.obj:8\)/);
});

test('a missing target file is named (exit 3)', () => {
  const s = setup();
  assertFails(s, ['--target', path.join(s.dir, 'nope.obj')], 3, /nope\.obj: cannot open file/);
});

test('a garbage file is refused (exit 3)', () => {
  const s = setup();
  const junk = s.file('junk.obj', 'PK\u0003\u0004 this is a zip, not an OBJ\n');
  assertFails(s, ['--target', junk], 3, /junk\.obj: no mesh found/);
  const binary = s.file('binary.obj', Buffer.from([0x89, 0x50, 0x4e, 0x47, 0, 0, 0, 1]));
  assertFails(s, ['--target', binary], 3, /binary\.obj: is a binary file/);
});

test('duplicate target names are a usage error (exit 2)', () => {
  const s = setup();
  assertFails(s, ['--target', `a=${s.good}`, '--target', `a=${s.good}`], 2, /duplicate target name 'a'/);
});

test('a missing neutral, a bad extension and a bad option value are refused', () => {
  const s = setup();
  const r1 = morphkit('build', path.join(s.dir, 'missing.obj'), '-o', s.out);
  assert.equal(r1.code, 3);
  assert.match(r1.stderr, /missing\.obj: cannot open file/);
  const r2 = morphkit('build', s.neutral, '-o', path.join(s.dir, 'out.fbx'));
  assert.equal(r2.code, 2);
  assert.match(r2.stderr, /must end in \.glb or \.gltf/);
  const r3 = morphkit('build', s.neutral, '--scale', '-1', '-o', s.out);
  assert.equal(r3.code, 2);
  assert.match(r3.stderr, /--scale must be a positive number/);
  assert.ok(!existsSync(path.join(s.dir, 'out.fbx')));
});

test('a good build after all that writes the file and says what it wrote', () => {
  const s = setup();
  const r = morphkit('build', s.neutral, '--target', s.good, '-o', s.out);
  assert.equal(r.code, 0, r.stderr);
  assert.match(r.stdout, /wrote .*out\.glb: 6 vertices, 4 triangles, 1 primitive, 1 target/);
});

test('--help lists every option with its default; --version names the version', () => {
  const h = morphkit('build', '--help');
  assert.equal(h.code, 0);
  for (const opt of ['--target', '--targets-dir', '--scale', '--normals', '--sparse', '-o'])
    assert.ok(h.stdout.includes(opt), `--help lacks ${opt}`);
  assert.match(h.stdout, /--normals[^\n]*=auto/);
  assert.match(morphkit('--version').stdout, /^morphkit \d+\.\d+\.\d+/);
});
