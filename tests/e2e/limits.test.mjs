// Limits on untrusted input (docs/limits.md), end to end: non-regular files in every input role, frame
// counts, JSON depth and range, --scale overflow, the texture policy (no byte of a refused file in
// the output), and outputs that are inputs. Every refused run exits 2/3/4 (never 1) within 20 s, names
// the file, writes no output and leaves an existing output untouched.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { writeFileSync, readFileSync, existsSync, mkdirSync, symlinkSync, linkSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { BIN, build, assertValid, tempDir } from './lib.mjs';

// 2 x 2 RGBA PNG (a valid file).
const PNG = Buffer.from(
  'iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAYAAABytg0kAAAAE0lEQVR4nGP4z8DwHwwZGP6DAQBJyAn3FGMynQAAAABJRU5ErkJggg==',
  'base64');
const OLD = 'OLD-OUTPUT-BYTES';

// Runs the CLI with a 20 s timeout (a hang is a failure, not a stuck suite).
function run(...args) {
  const r = spawnSync(BIN, args, { encoding: 'utf8', timeout: 20000, maxBuffer: 1 << 26 });
  assert.equal(r.error?.code, undefined, `morphkit ${args.join(' ')}: ${r.error?.code} (killed after 20 s?)`);
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

const obj = (lift, mtl = 'm.mtl') => `mtllib ${mtl}\n` +
  `v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 ${lift}\n` + 'vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n' +
  'usemtl skin\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n';

// A tiny textured rig in a fresh folder: neutral, one target `up`, a material library, a texture, a timeline.
function rig({ texture = 'skin.png', mtl = 'm.mtl' } = {}) {
  const dir = tempDir('morphkit-limits-');
  writeFileSync(path.join(dir, 'skin.png'), PNG);
  writeFileSync(path.join(dir, mtl), `newmtl skin\nKd 1 1 1\nmap_Kd ${texture}\n`);
  writeFileSync(path.join(dir, 'neutral.obj'), obj(0, mtl));
  writeFileSync(path.join(dir, 'up.obj'), obj(0.5, mtl));
  writeFileSync(path.join(dir, 'tl.json'), JSON.stringify({ fps: 24, clips: [{ name: 'raise', interpolation: 'hermite',
    keys: [{ frame: 0, weights: {} }, { frame: 24, weights: { up: 1 } }] }] }));
  const p = (f) => path.join(dir, f);
  return { dir, p, args: [p('neutral.obj'), '--target', `up=${p('up.obj')}`] };
}

// A refused build: expected exit code and stderr fragments; no new output, an existing one untouched.
function refusedBuild(r0, args, code, ...fragments) {
  const fresh = r0.p('fresh.glb');
  const existing = r0.p('existing.glb');
  writeFileSync(existing, OLD);
  for (const out of [fresh, existing]) {
    const r = run('build', ...args, '-o', out);
    assert.equal(r.code, code, `exit code (wanted ${code}) for ${args.join(' ')}:\n${r.stderr}`);
    assert.match(r.stderr, /^morphkit: error: /m);
    for (const f of fragments) assert.ok(r.stderr.includes(f), `stderr lacks '${f}':\n${r.stderr}`);
  }
  assert.ok(!existsSync(fresh), 'no output appears');
  assert.equal(readFileSync(existing, 'utf8'), OLD, 'the existing output is untouched');
  assert.deepEqual(readdirSync(r0.dir).filter((f) => f.startsWith('.')), [], 'no temporary file left');
}

// Non-regular files: /dev/zero, a FIFO, a folder. The reader refuses them before reading a byte.
function specials(r0) {
  const fifo = r0.p('pipe');
  spawnSync('mkfifo', [fifo]);
  mkdirSync(r0.p('folder'));
  return { '/dev/zero': '/dev/zero', fifo, folder: r0.p('folder') };
}

test('a timeline that is /dev/zero, a FIFO or a folder is an input error naming it, at once', () => {
  const r0 = rig();
  for (const [kind, file] of Object.entries(specials(r0))) {
    refusedBuild(r0, [...r0.args, '--timeline', file], 3, file, 'not a regular file');
    void kind;
  }
});

// The OBJ reader (lib/src/obj) reads the neutral, targets and mtllib through readInputText.
test('a neutral, target or mtllib that is /dev/zero, a FIFO or a folder is an input error naming it', () => {
    const r0 = rig();
    for (const file of Object.values(specials(r0))) {
      refusedBuild(r0, [file, '--target', `up=${r0.p('up.obj')}`], 3, file);
      refusedBuild(r0, [r0.p('neutral.obj'), '--target', `up=${file}`], 3, file);
      writeFileSync(r0.p('mtl-neutral.obj'), obj(0, path.relative(r0.dir, file)));
      const r = run('build', r0.p('mtl-neutral.obj'), '--allow-outside-paths', '-o', r0.p('mtl.glb'));
      assert.ok([0, 3].includes(r.code), r.stderr);
      assert.ok(r.stderr.includes(file), r.stderr);
    }
  });

test('a texture that is /dev/zero, a FIFO, a folder, a text file or a link to one embeds nothing, with a warning', () => {
  const r0 = rig();
  writeFileSync(r0.p('notes.txt'), 'MARKER-TEXT-FILE not an image');
  symlinkSync(r0.p('notes.txt'), r0.p('link.png'));
  writeFileSync(r0.p('text.png'), 'MARKER-TEXT-PNG not an image');
  const cases = { ...specials(r0), 'link.png': r0.p('link.png'), 'text.png': r0.p('text.png') };
  for (const [kind, file] of Object.entries(cases)) {
    writeFileSync(r0.p('m.mtl'), `newmtl skin\nKd 1 1 1\nmap_Kd ${file}\n`);
    const out = r0.p(`tex-${path.basename(kind)}.glb`);
    // --allow-outside-paths: /dev/zero is then refused as a device, not for its folder.
    const r = run('build', ...r0.args, '--allow-outside-paths', '-o', out);
    assert.equal(r.code, 0, `${kind}:\n${r.stderr}`);
    assert.match(r.stderr, /warning: .*texture '.*' of material 'skin' not embedded/, `${kind}:\n${r.stderr}`);
    const glb = readFileSync(out);
    assert.ok(!glb.includes('MARKER-'), `${kind}: none of its bytes are in the output`);
    assert.ok(!glb.includes('"images"'), `${kind}: no image in the output`);
    assertValid(out);
  }
});

test('map_Kd outside the folder (relative, absolute, symlink) is refused with a warning; none of its bytes enter the output', () => {
  const outside = tempDir('morphkit-outside-');
  const secret = Buffer.concat([PNG, Buffer.from('MARKER-OUTSIDE-SECRET')]);
  writeFileSync(path.join(outside, 'secret.png'), secret);
  const r0 = rig();
  symlinkSync(path.join(outside, 'secret.png'), r0.p('inside-link.png'));
  const refs = [path.relative(r0.dir, path.join(outside, 'secret.png')), path.join(outside, 'secret.png'), 'inside-link.png'];
  for (const ref of refs) {
    writeFileSync(r0.p('m.mtl'), `newmtl skin\nKd 1 1 1\nmap_Kd ${ref}\n`);
    const out = r0.p('outside.glb');
    const r = build(...r0.args, '-o', out);
    assert.match(r.stderr, /warning: .*not embedded: .*outside the input's folder/, r.stderr);
    assert.ok(r.stderr.includes('secret.png'), `the warning names the path:\n${r.stderr}`);
    assert.ok(!readFileSync(out).includes('MARKER-OUTSIDE'), `${ref}: no byte of it in the output`);
    assertValid(out);
    // Trusted on request: embedded as it is.
    const allowed = r0.p('allowed.glb');
    const a = build(...r0.args, '--allow-outside-paths', '-o', allowed);
    assert.doesNotMatch(a.stderr, /not embedded/);
    assert.ok(readFileSync(allowed).includes('MARKER-OUTSIDE'), 'with --allow-outside-paths it is embedded');
  }
});

test('a PNG named .jpg is embedded as image/png (the bytes decide), with a warning', () => {
  const r0 = rig({ texture: 'skin.jpg' });
  writeFileSync(r0.p('skin.jpg'), PNG);
  const out = r0.p('typed.glb');
  const r = build(...r0.args, '-o', out);
  assert.match(r.stderr, /is a PNG image whatever its name says; embedded as image\/png/);
  const glb = readFileSync(out);
  assert.ok(glb.includes('"mimeType":"image/png"'), 'mime type from the signature');
  assertValid(out);
});

test('sample --fps 1e9 is refused at once naming the clip; so is --bake 1e9', () => {
  const r0 = rig();
  const out = r0.p('anim.glb');
  build(...r0.args, '--timeline', r0.p('tl.json'), '-o', out);
  const s = run('sample', out, '--fps', '1e9');
  assert.equal(s.code, 2, s.stderr);
  assert.match(s.stderr, /anim\.glb: animation 'raise' .* frames, more than the limit of 100000/);
  assert.match(s.stderr, /hint: .*--max-frames/);
  assert.equal(s.stdout, '', 'nothing printed');
  const raised = run('sample', out, '--fps', '200000', '--max-frames', '300000');
  assert.equal(raised.code, 0, raised.stderr);
  assert.equal(raised.stdout.trim().split('\n').length, 1 + 200001, 'header + frames 0..200000');
  refusedBuild(r0, [...r0.args, '--timeline', r0.p('tl.json'), '--bake', '1e9'], 2, `${r0.p('tl.json')}: --bake`, "clip 'raise'", '--max-frames');
});

test('a timeline nested 10^5 deep, or holding 1e400, is an input error naming the file and line', () => {
  const r0 = rig();
  writeFileSync(r0.p('deep.json'), '{"clips":\n' + '['.repeat(100000) + ']'.repeat(100000) + '}');
  refusedBuild(r0, [...r0.args, '--timeline', r0.p('deep.json')], 3, `${r0.p('deep.json')}:2:`, 'deeper than 64');
  writeFileSync(r0.p('huge.json'), '{"clips": [{"name": "a", "interpolation": "linear", "keys": [\n' +
    '{"frame": 0, "weights": {}},\n{"frame": 1e400, "weights": {"up": 1}}]}]}');
  refusedBuild(r0, [...r0.args, '--timeline', r0.p('huge.json')], 3, `${r0.p('huge.json')}:3:`, '1e400');
  writeFileSync(r0.p('keys.json'), JSON.stringify({ clips: [{ name: 'many', interpolation: 'linear',
    keys: [0, 1, 2, 3].map((frame) => ({ frame, weights: {} })) }] }));
  refusedBuild(r0, [...r0.args, '--timeline', r0.p('keys.json'), '--max-keys', '3'], 3, "'many' has 4 keys");
});

test('--scale 1e30 on coordinates of 1e9 is a usage error naming the file and the vertex', () => {
  const r0 = rig();
  writeFileSync(r0.p('big.obj'), 'v 0 0 0\nv 1e9 0 0\nv 0 1 0\nf 1 2 3\n');
  refusedBuild(r0, [r0.p('big.obj'), '--scale', '1e30'], 2, r0.p('big.obj'), 'vertex 2', '--scale');
});

test('an output that is an input is refused, the input unchanged: neutral, target, timeline, texture, .bin, links', () => {
  const r0 = rig({ texture: 'skin.glb' });  // a texture whose name an output could have
  writeFileSync(r0.p('skin.glb'), PNG);
  // Inputs named like outputs (the reader does not care about the extension).
  writeFileSync(r0.p('n.glb'), readFileSync(r0.p('neutral.obj')));
  writeFileSync(r0.p('t.gltf'), readFileSync(r0.p('up.obj')));
  writeFileSync(r0.p('tl.glb'), readFileSync(r0.p('tl.json')));
  writeFileSync(r0.p('up.bin'), readFileSync(r0.p('up.obj')));  // a target that is the .bin of -o up.gltf
  symlinkSync(r0.p('neutral.obj'), r0.p('sym.glb'));
  linkSync(r0.p('neutral.obj'), r0.p('hard.glb'));
  const up = ['--target', `up=${r0.p('up.obj')}`];
  const cases = [
    { what: 'neutral', input: 'n.glb', args: [r0.p('n.glb'), ...up, '-o', r0.p('n.glb')] },
    { what: 'neutral, another spelling', input: 'n.glb', args: [r0.p('n.glb'), ...up, '-o', `${r0.dir}/./n.glb`] },
    { what: 'neutral via symlink', input: 'neutral.obj', args: [...r0.args, '-o', r0.p('sym.glb')] },
    { what: 'neutral via hard link', input: 'neutral.obj', args: [...r0.args, '-o', r0.p('hard.glb')] },
    { what: 'target', input: 't.gltf', args: [r0.p('neutral.obj'), '--target', `up=${r0.p('t.gltf')}`, '-o', r0.p('t.gltf')] },
    { what: 'timeline', input: 'tl.glb', args: [...r0.args, '--timeline', r0.p('tl.glb'), '-o', r0.p('tl.glb')] },
    { what: 'texture', input: 'skin.glb', args: [...r0.args, '-o', r0.p('skin.glb')] },
    { what: '.bin beside .gltf', input: 'up.bin',
      args: [r0.p('neutral.obj'), '--target', `up=${r0.p('up.bin')}`, '-o', r0.p('up.gltf')] },
  ];
  for (const c of cases) {
    const before = readFileSync(r0.p(c.input));
    const r = run('build', ...c.args);
    assert.equal(r.code, 2, `${c.what}:\n${r.stderr}`);
    assert.match(r.stderr, /error: .*: the output is the input .*: writing it would destroy that input/, c.what);
    assert.ok(r.stderr.includes(c.input), `${c.what}: names the input:\n${r.stderr}`);
    assert.ok(readFileSync(r0.p(c.input)).equals(before), `${c.what}: the input is unchanged`);
  }
  assert.ok(!existsSync(r0.p('up.gltf')), 'no .gltf written beside the refused .bin');
  assert.deepEqual(readdirSync(r0.dir).filter((f) => f.startsWith('.')), [], 'no temporary file left');
  // An input path that is not a glTF name is refused by its extension first: unchanged too.
  const before = readFileSync(r0.p('neutral.obj'));
  assert.equal(run('build', ...r0.args, '-o', r0.p('neutral.obj')).code, 2);
  assert.ok(readFileSync(r0.p('neutral.obj')).equals(before));
});

test('an output that is the MTL is refused, the MTL unchanged', () => {
    const r0 = rig({ mtl: 'lib.glb' });
    const before = readFileSync(r0.p('lib.glb'));
    const r = run('build', ...r0.args, '-o', r0.p('lib.glb'));
    assert.equal(r.code, 2, r.stderr);
    assert.ok(r.stderr.includes('lib.glb'), r.stderr);
    assert.ok(readFileSync(r0.p('lib.glb')).equals(before));
  });

test('--help of build, inspect and sample lists the limit options with defaults from Limits{}', () => {
  const b = run('build', '--help');
  for (const [opt, def] of [['--max-input-bytes', '4294967296'], ['--max-side-file-bytes', '67108864'],
    ['--max-json-depth', '64'], ['--max-coordinate', '1e\\+?30'], ['--max-frames', '100000'], ['--max-keys', '10000000']])
    assert.match(b.stdout, new RegExp(`${opt}[^\\n]*=${def}`), `build --help: ${opt} with ${def}`);
  assert.match(b.stdout, /--allow-outside-paths/);
  const s = run('sample', '--help');
  for (const opt of ['--max-input-bytes', '--max-json-depth', '--max-frames', '--max-keys', '--allow-outside-paths'])
    assert.ok(s.stdout.includes(opt), `sample --help: ${opt}`);
  const i = run('inspect', '--help');
  for (const opt of ['--max-input-bytes', '--max-json-depth', '--allow-outside-paths'])
    assert.ok(i.stdout.includes(opt), `inspect --help: ${opt}`);
});
