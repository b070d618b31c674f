// Inputs as users have them (issue 25 item 4): --exclude for --targets-dir, a folder of symlinks to a
// rig kept elsewhere, --materials FILE.json, and a capture take that drives no target (an error).
// Each output goes through the Khronos validator.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, readFileSync, mkdirSync, symlinkSync, readdirSync, existsSync, unlinkSync } from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { HEAD, BIN, build, morphkit, assertValid, tempDir } from './lib.mjs';

// The JSON chunk of a .glb.
function glbJson(file) {
  const b = readFileSync(file);
  const len = b.readUInt32LE(12);
  return JSON.parse(b.subarray(20, 20 + len).toString('utf8'));
}

const NEUTRAL = path.join(HEAD, 'neutral.obj');

test('--exclude: identity-like files of a --targets-dir left out; one that leaves none is an error', () => {
  const dir = tempDir();
  for (const f of readdirSync(HEAD).filter((f) => f.endsWith('.obj')))
    symlinkSync(path.join(HEAD, f), path.join(dir, f));
  symlinkSync(path.join(HEAD, 'anger.obj'), path.join(dir, 'identity000.obj'));
  symlinkSync(path.join(HEAD, 'fear.obj'), path.join(dir, 'identity001.obj'));
  const out = path.join(dir, 'out.glb');
  build(NEUTRAL, '--targets-dir', dir, '--exclude', 'identity*', '-o', out);
  const names = glbJson(out).meshes[0].extras.targetNames;
  assert.deepEqual(names, ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise']);
  assertValid(out);
  const all = morphkit('build', NEUTRAL, '--targets-dir', dir, '-o', out);
  assert.equal(all.code, 0);
  assert.equal(glbJson(out).meshes[0].extras.targetNames.length, 8, 'without --exclude both identity files are targets');
  const none = morphkit('build', NEUTRAL, '--targets-dir', dir, '--exclude', '*.obj', '-o', path.join(dir, 'none.glb'));
  assert.equal(none.code, 3, none.stderr);
  assert.match(none.stderr, /--exclude leaves no target/);
  assert.ok(!existsSync(path.join(dir, 'none.glb')));
  const alone = morphkit('build', NEUTRAL, '--exclude', 'x*', '-o', path.join(dir, 'alone.glb'));
  assert.equal(alone.code, 2, 'exclude without --targets-dir is a usage error');
});

test('a folder of symlinks to the sample head builds like the head itself (mtllib and texture followed)', () => {
  const dir = tempDir();
  for (const f of readdirSync(HEAD)) if (!f.startsWith('au')) symlinkSync(path.join(HEAD, f), path.join(dir, f));
  const direct = path.join(dir, 'direct.glb'), linked = path.join(dir, 'linked.glb');
  build(NEUTRAL, '--targets-dir', HEAD, '-o', direct);
  const r = build(path.join(dir, 'neutral.obj'), '--targets-dir', dir, '-o', linked);
  assert.doesNotMatch(r.stderr, /refused|white|not embedded/, r.stderr);
  const a = glbJson(direct), b = glbJson(linked);
  assert.equal(b.meshes[0].primitives.length, a.meshes[0].primitives.length);
  assert.deepEqual(b.materials, a.materials);
  assert.equal(b.images?.length ?? 0, a.images?.length ?? 0, 'the texture behind the link is embedded');
  assert.ok((a.images?.length ?? 0) > 0);
  assertValid(linked);
});

test('--materials: alpha, alpha mode, double-sided and colour by MTL name; unknown names warn, or fail with --strict', () => {
  const dir = tempDir();
  const file = path.join(dir, 'materials.json');
  writeFileSync(file, JSON.stringify({
    materials: {
      eyes: { alpha: 0.25, doubleSided: true },
      teeth: { alphaMode: 'MASK', alphaCutoff: 0.3 },
      lips: { baseColor: [0.5, 0.1, 0.1] },
      nosuch: { alpha: 0.5 },
    },
  }));
  const out = path.join(dir, 'out.glb');
  const r = build(NEUTRAL, '--targets-dir', HEAD, '--materials', file, '-o', out);
  assert.match(r.stderr, /1 material of the file not in the mesh: nosuch \(ignored\)/);
  const byName = Object.fromEntries(glbJson(out).materials.map((m) => [m.name, m]));
  assert.equal(byName.eyes.alphaMode, 'BLEND');
  assert.equal(byName.eyes.pbrMetallicRoughness.baseColorFactor[3], 0.25);
  assert.equal(byName.eyes.doubleSided, true);
  assert.ok(byName.eyes.pbrMetallicRoughness.baseColorTexture, 'the MTL texture is kept');
  assert.equal(byName.teeth.alphaMode, 'MASK');
  assert.equal(byName.teeth.alphaCutoff, 0.3);
  assert.deepEqual(byName.lips.pbrMetallicRoughness.baseColorFactor, [0.5, 0.1, 0.1, 1]);
  assert.equal(byName.skin.alphaMode, undefined, 'materials the file does not name stay as the MTL says');
  assertValid(out);

  const strict = morphkit('build', NEUTRAL, '--targets-dir', HEAD, '--materials', file, '--strict', '-o', path.join(dir, 's.glb'));
  assert.equal(strict.code, 3, strict.stderr);
  assert.match(strict.stderr, /materials\.json.*--strict: 1 material of the file not in the mesh: nosuch/);
  assert.ok(!existsSync(path.join(dir, 's.glb')));

  writeFileSync(file, JSON.stringify({ materials: { eyes: { alpha: 2 } } }));
  const bad = morphkit('build', NEUTRAL, '--materials', file, '-o', path.join(dir, 'b.glb'));
  assert.equal(bad.code, 3, bad.stderr);
  assert.match(bad.stderr, /materials\.json.*\/materials\/eyes\/alpha/);
  writeFileSync(file, JSON.stringify({ materials: { eyes: { texture: '../../etc/passwd' } } }));
  const outside = morphkit('build', NEUTRAL, '--materials', file, '-o', path.join(dir, 'o.glb'));
  assert.equal(outside.code, 3, outside.stderr);
  assert.match(outside.stderr, /\/materials\/eyes\/texture: .*outside/);
});

test('a capture take that drives no target is an error naming the take, not an empty clip', () => {
  const dir = tempDir();
  const take = path.join(dir, 'other-rig.csv');
  writeFileSync(take, 'time,fooBar,bazQux\n0,0.1,0.2\n0.1,0.3,0.4\n');
  const out = path.join(dir, 'out.glb');
  const r = morphkit('build', NEUTRAL, '--targets-dir', HEAD, '--capture', take, '-o', out);
  assert.equal(r.code, 3, r.stderr);
  assert.match(r.stderr, /other-rig\.csv: the take drives no target: none of its 2 channels \(fooBar, bazQux\)/);
  assert.ok(!existsSync(out));
});

test('names holding terminal control sequences are printed escaped on a terminal, raw to a pipe', () => {
  const dir = tempDir();
  const out = path.join(dir, 'esc.glb');
  const evil = 'smile\u001b[2J\u001b]52;c;ZXZpbA\u0007\u009b31m';  // no '=': NAME=PATH
  build(NEUTRAL, '--target', `${evil}=${path.join(HEAD, 'happiness.obj')}`, '-o', out);
  // script(1) gives the command a pseudo-terminal for stdout and stderr.
  const r = spawnSync('script', ['-qec', `${JSON.stringify(BIN)} inspect ${JSON.stringify(out)}`, '/dev/null'],
    { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.ok(!/[\u001b\u0007\u009b]/.test(r.stdout), 'no raw ESC, BEL or CSI reaches the terminal');
  assert.match(r.stdout, /target 0 'smile\\x1b\[2J\\x1b\]52;c;ZXZpbA\\x07\\u009b31m'/);
  const piped = morphkit('inspect', out);
  assert.ok(piped.stdout.includes(evil), 'a pipe gets the name as it is');
});

// Linux file names are bytes: names that are not UTF-8 cannot come from a JS string, so bash makes them.
function sh(dir, script) {
  return spawnSync('bash', ['-c', script], { cwd: dir, encoding: 'latin1', env: { ...process.env, M: BIN, HEAD } });
}

test('paths that are not UTF-8: .gltf outputs, JSON reports and rig files never exit 1', () => {
  const dir = tempDir();
  // -o \xff.gltf: the .bin and the mesh named after the stem read as Latin-1 (UTF-8 "\u00ff"), so
  // the JSON names the .bin in UTF-8 and the validator can resolve it.
  let r = sh(dir, `"$M" build "$HEAD/neutral.obj" --target "$HEAD/anger.obj" --frames 2 -o $'\\xff.gltf' && cp $'\\xff.gltf' out.gltf`);
  assert.equal(r.status, 0, r.stderr);
  const doc = JSON.parse(readFileSync(path.join(dir, 'out.gltf'), 'utf8'));
  assert.equal(doc.buffers[0].uri, '\u00ff.bin');
  assert.ok(existsSync(path.join(dir, '\u00ff.bin')), 'the .bin is written under its UTF-8 name');
  assert.equal(doc.meshes[0].name, '\u00ff');
  assertValid(path.join(dir, 'out.gltf'));
  r = sh(dir, `"$M" inspect --json $'\\xff.gltf' > inspect.json && "$M" sample --format json $'\\xff.gltf' --fps 4 > /dev/null`);
  assert.equal(r.status, 0, r.stderr);
  assert.equal(JSON.parse(readFileSync(path.join(dir, 'inspect.json'), 'utf8')).file, '\ufffd.gltf');
  // A rig file cannot hold such a path: a clean output error, no file.
  r = sh(dir, `mkdir $'\\xfe' && cp "$HEAD/neutral.obj" "$HEAD/anger.obj" $'\\xfe'/ && "$M" build $'\\xfe/neutral.obj' --target $'\\xfe/anger.obj' --write-rig rig.json -o r.glb`);
  assert.equal(r.status, 4, r.stderr);
  assert.match(r.stderr, /rig\.json: the rig file cannot hold a path or name that is not UTF-8/);
  assert.ok(!existsSync(path.join(dir, 'rig.json')));
});

test('extract: a legal 300-character target name is written under a shortened file name, with a warning', () => {
  const dir = tempDir();
  const long = 'brow_' + 'x'.repeat(295);
  const glb = path.join(dir, 'long.glb');
  build(NEUTRAL, '--target', `${long}=${path.join(HEAD, 'anger.obj')}`, '--frames', '4', '-o', glb);
  const r = morphkit('extract', glb, '-o', path.join(dir, 'x'));
  assert.equal(r.code, 0, r.stderr);
  const stem = long.slice(0, 200);
  assert.match(r.stderr, new RegExp(`target '${long}' is written as ${stem}\\.obj`));
  assert.ok(existsSync(path.join(dir, 'x', `${stem}.obj`)));
});

test('--targets-dir: a symlink loop, a dangling link or a device named .obj is an error naming it; --exclude skips it', () => {
  const dir = tempDir();
  symlinkSync(path.join(HEAD, 'anger.obj'), path.join(dir, 'anger.obj'));
  const out = path.join(dir, 'o.glb');
  for (const [name, make, why] of [
    ['loop.obj', () => symlinkSync('loop.obj', path.join(dir, 'loop.obj')), /loop\.obj: cannot be read: Too many levels of symbolic links/],
    ['zero.obj', () => symlinkSync('/dev/zero', path.join(dir, 'zero.obj')), /zero\.obj: is not a regular file/],
    ['gone.obj', () => symlinkSync('nowhere.obj', path.join(dir, 'gone.obj')), /gone\.obj: cannot be read: No such file/],
  ]) {
    make();
    const r = morphkit('build', NEUTRAL, '--targets-dir', dir, '-o', out);
    assert.equal(r.code, 3, `${name}: ${r.stderr}`);
    assert.match(r.stderr, why);
    assert.ok(!existsSync(out));
    const skipped = morphkit('build', NEUTRAL, '--targets-dir', dir, '--exclude', name, '-o', out);
    assert.equal(skipped.code, 0, skipped.stderr);
    unlinkSync(path.join(dir, name));  // one bad entry at a time: the folder's order is the file system's
    unlinkSync(out);
  }
});

test('view -- -x.glb: the file reaches the server after "--", so a name starting with "-" is a file, not an option', () => {
  const dir = tempDir();
  writeFileSync(path.join(dir, '-x.glb'), 'not really a glb');
  // A stand-in for node that records its arguments.
  const stub = path.join(dir, 'node-stub');
  writeFileSync(stub, `#!/bin/sh\nprintf '%s\\n' "$@" > "${path.join(dir, 'args.txt')}"\n`, { mode: 0o755 });
  const r = spawnSync(BIN, ['view', '--no-open', '--', '-x.glb'], { cwd: dir, encoding: 'utf8', env: { ...process.env, MORPHKIT_NODE: stub } });
  assert.equal(r.status, 0, r.stderr);
  const args = readFileSync(path.join(dir, 'args.txt'), 'utf8').trim().split('\n');
  assert.deepEqual(args.slice(1), ['--no-open', '--', '-x.glb']);
  assert.match(args[0], /serve\.mjs$/);
  // The server itself takes the name after "--" as the file (here a missing one: exit 3 naming it).
  const serve = spawnSync(process.execPath, [args[0], '--no-open', '--', '-missing.glb'], { cwd: dir, encoding: 'utf8', timeout: 20000 });
  assert.equal(serve.status, 3, serve.stderr);
  assert.match(serve.stderr, /-missing\.glb: cannot read/);
});
