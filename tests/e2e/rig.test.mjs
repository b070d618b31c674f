// Rig authoring end to end (docs/rig.md): rig files on the sample head built by the CLI, every output
// through the Khronos validator, and three.js's morphed positions (GLTFLoader + AnimationMixer +
// Mesh.getVertexPosition, the CPU form of its morph shader) against the rig's formulas evaluated
// from the driver curves. The driver curves and the target deltas come from plain builds of the same
// files without the rig, also played in three.js: nothing is read back from our intermediate data.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { AnimationMixer, LoopOnce, Texture, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { ROOT, HEAD, ICT, ictSkip, morphkit, build, assertValid, tempDir } from './lib.mjs';

const AU = path.join(HEAD, 'au');
const NEUTRAL = path.join(HEAD, 'neutral.obj');
const SAMPLES = 1000;  // instants per clip

async function loadThree(file) {
  const b = readFileSync(file);
  const loader = new GLTFLoader();
  loader.register((parser) => {
    parser.loadImageSource = () => Promise.resolve(new Texture());
    return { name: 'morphkit_rig_test' };
  });
  const gltf = await loader.parseAsync(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength), '');
  const meshes = [];
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  return { gltf, meshes, names: meshes[0].geometry.userData.targetNames ?? Object.keys(meshes[0].morphTargetDictionary) };
}

// Weights per instant of clip `name`, as three.js's mixer sets them (LoopOnce, clamped; as three_load.mjs).
function weightsAt(three, name, times) {
  const clip = three.gltf.animations.find((c) => c.name === name);
  assert.ok(clip, `no clip ${name}`);
  const mixer = new AnimationMixer(three.gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const out = times.map((t) => {
    action.reset();
    mixer.setTime(t);
    return Array.from(three.meshes[0].morphTargetInfluences);
  });
  mixer.stopAllAction();
  mixer.uncacheRoot(three.gltf.scene);
  return out;
}

function clipTimes(three, name) {
  const d = three.gltf.animations.find((c) => c.name === name).duration;
  return Array.from({ length: SAMPLES }, (_, k) => (d * k) / (SAMPLES - 1));
}

// Every vertex of every primitive morphed by three.js with `weights` (one per target), flattened.
function morphed(three, weights) {
  const v = new Vector3(), out = [];
  for (const mesh of three.meshes) {
    mesh.morphTargetInfluences.splice(0, weights.length, ...weights);
    const n = mesh.geometry.attributes.position.count;
    for (let i = 0; i < n; i++) {
      mesh.getVertexPosition(i, v);
      out.push(v.x, v.y, v.z);
    }
  }
  return out;
}

// Base positions and each target's delta (morphed at weight 1 minus base), by target name.
function deltas(three) {
  const zero = three.names.map(() => 0);
  const base = morphed(three, zero), out = { base };
  three.names.forEach((name, i) => {
    const w = zero.slice();
    w[i] = 1;
    out[name] = morphed(three, w).map((x, k) => x - base[k]);
  });
  return out;
}

// base + sum of weight * delta, in double.
function combine(d, terms) {
  const out = d.base.slice();
  for (const [w, delta] of terms) if (w !== 0) for (let k = 0; k < out.length; k++) out[k] += w * delta[k];
  return out;
}

function maxDiff(a, b) {
  assert.equal(a.length, b.length);
  let worst = 0;
  for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k] - b[k]));
  return worst;
}

// Maya's in-between weight of shape j (1..M) at driver weight w, nodes [0, ..., 1].
function hat(nodes, j, w) {
  let p = 0;
  while (p + 2 < nodes.length && w >= nodes[p + 1]) p++;
  const x0 = nodes[p], x1 = nodes[p + 1];
  if (j === p + 1) return (w - x0) / (x1 - x0);
  if (j === p && p > 0) return (x1 - w) / (x1 - x0);
  return 0;
}

function writeJson(file, value) {
  writeFileSync(file, JSON.stringify(value, null, 2));
  return file;
}

const timeline = (clips) => ({ fps: 24, clips });
const key = (frame, weights, extra = {}) => ({ frame, weights, ...extra });

test('in-betweens: three.js morphed positions equal Maya\'s in-between formula from the driver at 1000 instants per clip, within 1e-5', async () => {
  const dir = tempDir('morphkit-rig-ib-');
  const tl = writeJson(path.join(dir, 'tl.json'), timeline([
    { name: 'catmull', interpolation: 'catmull-rom', keys: [key(0, {}), key(10, { happiness: 0.5 }), key(20, { happiness: 1.1 }),
      key(30, { happiness: 0.2, surprise: 1 }), key(40, { happiness: 0.9 }), key(48, { happiness: -0.1 })] },
    { name: 'linear', interpolation: 'linear', keys: [key(0, {}), key(12, { happiness: 1 }), key(24, { happiness: 0.5 }),
      key(36, { happiness: 0.75, surprise: 0.5 }), key(48, {})] },
    { name: 'cubic', interpolation: 'cubic', keys: [key(0, {}, { slope: { happiness: 3 } }),
      key(24, { happiness: 0.6 }, { slope: { happiness: -4 } }), key(48, { happiness: 1 })] },
    { name: 'step', interpolation: 'step', keys: [key(0, { happiness: 0.2 }), key(12, { happiness: 0.65 }), key(24, { happiness: 1 }), key(36, {})] },
  ]));
  const rig = writeJson(path.join(dir, 'rig.json'), {
    neutral: NEUTRAL,
    targets: [path.join(HEAD, 'happiness.obj'), { name: 'happiness@0.3', path: path.join(AU, 'AU12_lip_corner_pull.obj') },
      { name: 'happiness@0.7', path: path.join(AU, 'AU06_cheek_raise.obj') }, path.join(HEAD, 'surprise.obj')],
    animation: { timeline: tl },
  });
  const out = path.join(dir, 'rig.glb'), plain = path.join(dir, 'plain.glb');
  const r = build('--rig', rig, '-o', out);
  assert.match(r.stdout, /rig: inbetween happiness -> happiness@0\.3, happiness@0\.7, happiness; \d+ keys, exact, max weight error/);
  // The same files without the rig: the driver curve and the deltas, as three.js plays them.
  build(NEUTRAL, '--target', path.join(HEAD, 'happiness.obj'), '--target', path.join(HEAD, 'surprise.obj'),
    '--target', `h3=${path.join(AU, 'AU12_lip_corner_pull.obj')}`, '--target', `h7=${path.join(AU, 'AU06_cheek_raise.obj')}`,
    '--timeline', tl, '-o', plain);
  assertValid(out, plain);
  const [R, P] = [await loadThree(out), await loadThree(plain)];
  assert.deepEqual(R.names, ['happiness@0.3', 'happiness@0.7', 'happiness', 'surprise']);
  const d = deltas(P);
  const nodes = [0, 0.3, 0.7, 1];
  let worstPos = 0, worstWeight = 0, beyond = 0;
  for (const clip of ['catmull', 'linear', 'cubic', 'step']) {
    const times = clipTimes(P, clip);
    const wr = weightsAt(R, clip, times), wp = weightsAt(P, clip, times);
    times.forEach((t, s) => {
      const w = wp[s][0];
      if (w > 1 || w < 0) beyond++;
      const f = [1, 2, 3].map((j) => hat(nodes, j, w));
      f.forEach((x, j) => { worstWeight = Math.max(worstWeight, Math.abs(wr[s][j] - x)); });
      worstWeight = Math.max(worstWeight, Math.abs(wr[s][3] - wp[s][1]));
      if (s % 10 === 0 || clip === 'catmull') {  // positions: every instant of one clip, every tenth of the others
        const expected = combine(d, [[f[0], d.h3], [f[1], d.h7], [f[2], d.happiness], [wp[s][1], d.surprise]]);
        worstPos = Math.max(worstPos, maxDiff(morphed(R, wr[s]), expected));
      }
    });
  }
  console.log(`# in-betweens: max |weight - formula| ${worstWeight.toExponential(2)}, max |position - formula| ` +
    `${worstPos.toExponential(2)} m; ${beyond} instants with the driver outside [0, 1]`);
  assert.ok(beyond > 0, 'the test should drive the in-betweens beyond [0, 1] too');
  assert.ok(worstWeight <= 1e-5, `weights off by ${worstWeight}`);
  assert.ok(worstPos <= 1e-5, `positions off by ${worstPos}`);
});

test('correctives: three.js morphed positions equal sculpt - drivers weighted by product or min, within tolerance', async () => {
  const dir = tempDir('morphkit-rig-corr-');
  const tl = writeJson(path.join(dir, 'tl.json'), timeline([
    { name: 'both', interpolation: 'hermite', keys: [key(0, {}), key(18, { jawDrop: 1, lip: 0.5 }), key(30, { jawDrop: 0.4, lip: 1 }), key(48, {})] },
    { name: 'one', interpolation: 'linear', keys: [key(0, { jawDrop: 0.7 }), key(20, { jawDrop: 0.7, lip: 1 }), key(40, { jawDrop: 0.7, lip: 0.2 })] },
    { name: 'lin2', interpolation: 'linear', keys: [key(0, {}), key(24, { jawDrop: 1, lip: 0.3 }), key(48, { jawDrop: 0.2, lip: 1 })] },
  ]));
  const targets = [{ name: 'jawDrop', path: path.join(AU, 'AU26_jaw_drop.obj') }, { name: 'lip', path: path.join(AU, 'AU12_lip_corner_pull.obj') },
    { name: 'fix', path: path.join(AU, 'AU20_lip_stretch.obj') }];
  const plain = path.join(dir, 'plain.glb');
  build(NEUTRAL, ...targets.flatMap((t) => ['--target', `${t.name}=${t.path}`]), '--timeline', tl, '-o', plain);
  const P = await loadThree(plain), d = deltas(P);
  const corr = d.fix.map((x, k) => x - d.jawDrop[k] - d.lip[k]);
  const corrMax = corr.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  for (const combineMode of ['product', 'min']) {
    const rig = writeJson(path.join(dir, `${combineMode}.json`), {
      neutral: NEUTRAL, targets, animation: { timeline: tl },
      operations: [{ corrective: { shape: 'fix', drivers: ['jawDrop', 'lip'], combine: combineMode } }],
    });
    const out = path.join(dir, `${combineMode}.glb`);
    const r = build('--rig', rig, '-o', out);
    assertValid(out);
    const line = r.stdout.match(/rig: corrective jawDrop\+lip -> fix; (\d+) keys, (exact|fitted), max weight error (\S+)/);
    assert.ok(line, r.stdout);
    assert.equal(line[2], combineMode === 'min' ? 'exact' : 'fitted');  // a product of two changing drivers is fitted
    const R = await loadThree(out);
    let worstWeight = 0, worstPos = 0;
    for (const clip of ['both', 'one', 'lin2']) {
      const times = clipTimes(P, clip), wr = weightsAt(R, clip, times), wp = weightsAt(P, clip, times);
      let clipWorst = 0;
      times.forEach((t, s) => {
        const [a, b] = wp[s];
        const c = combineMode === 'min' ? Math.min(a, b) : a * b;
        clipWorst = Math.max(clipWorst, Math.abs(wr[s][2] - c));
        if (s % 10 === 0) {
          const expected = combine(d, [[a, d.jawDrop], [b, d.lip], [c, corr]]);
          worstPos = Math.max(worstPos, maxDiff(morphed(R, wr[s]), expected));
        }
      });
      // One driver held constant: exact (only float storage is left).
      if (clip === 'one') assert.ok(clipWorst <= 1e-6, `${combineMode} ${clip}: ${clipWorst}`);
      worstWeight = Math.max(worstWeight, clipWorst);
    }
    console.log(`# corrective ${combineMode}: max |weight - formula| ${worstWeight.toExponential(2)} (tolerance 1e-4), ` +
      `max |position - formula| ${worstPos.toExponential(2)} m, reported ${line[3]}, ${line[1]} keys`);
    assert.ok(worstWeight <= 1e-4 + 1e-6, `${combineMode}: weights off by ${worstWeight}`);
    assert.ok(worstPos <= (1e-4 + 1e-6) * corrMax + 1e-6, `${combineMode}: positions off by ${worstPos}`);
  }
  // With all drivers at 1 the morphed head is the sculpt.
  const R = await loadThree(path.join(dir, 'product.glb'));
  const sculpt = combine(d, [[1, d.fix]]);
  assert.ok(maxDiff(morphed(R, [1, 1, 1]), sculpt) <= 1e-6);
});

test('split and mirror on the symmetric head: halves sum to the source, a mirror of a mirror is the source', async () => {
  const dir = tempDir('morphkit-rig-split-');
  const rig = writeJson(path.join(dir, 'rig.json'), {
    neutral: NEUTRAL,
    targets: [path.join(HEAD, 'happiness.obj'), { name: 'smile', path: path.join(HEAD, 'happiness.obj') }],
    operations: [
      { split: { from: 'smile', into: ['smile_L', 'smile_R'], axis: 'x', falloff: 0.02 } },
      { mirror: { from: 'smile_L', to: 'mirror_R', axis: 'x', tolerance: 2e-5 } },
      { mirror: { from: 'mirror_R', to: 'mirror_L', axis: 'x', tolerance: 2e-5 } },
    ],
  });
  const out = path.join(dir, 'rig.glb');
  const r = build('--rig', rig, '-o', out);
  assert.match(r.stdout, /rig: split smile -> smile_L, smile_R/);
  assertValid(out);
  const R = await loadThree(out), d = deltas(R);
  // A split's halves take its source's place; a mirrored target follows its source.
  assert.deepEqual(R.names, ['happiness', 'smile_L', 'mirror_R', 'mirror_L', 'smile_R']);
  const sum = d.smile_L.map((x, k) => x + d.smile_R[k]);
  const both = morphed(R, [0, 1, 0, 0, 1]), whole = morphed(R, [1, 0, 0, 0, 0]);
  const moved = d.smile_L.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  assert.ok(moved > 1e-3, 'the left half moves');
  assert.ok(maxDiff(sum, d.happiness) <= 1e-7, `halves sum off by ${maxDiff(sum, d.happiness)}`);
  assert.ok(maxDiff(both, whole) <= 1e-7);
  // Left of the band (x < -falloff/2) the left half is still; right of it, the right half is.
  const base = d.base;
  for (let k = 0; k < base.length; k += 3) {
    if (base[k] < -0.0101) for (let c = 0; c < 3; c++) assert.equal(d.smile_L[k + c], 0);
    if (base[k] > 0.0101) for (let c = 0; c < 3; c++) assert.equal(d.smile_R[k + c], 0);
  }
  const identity = maxDiff(d.mirror_L, d.smile_L), mirrored = maxDiff(d.mirror_R, d.smile_R);
  console.log(`# mirror of mirror vs source ${identity.toExponential(2)} m; mirror of the left half vs the right half ${mirrored.toExponential(2)} m`);
  assert.ok(identity <= 1e-9, `mirror of mirror off by ${identity}`);
  assert.ok(mirrored <= 1e-4, `the head's halves are symmetric: ${mirrored}`);
  const inspect = morphkit('inspect', out);
  assert.match(inspect.stdout, /target 1 'smile_L': .*; split of smile \(x > 0, falloff 0\.02\)/);
  assert.match(inspect.stdout, /target 2 'mirror_R': .*; mirror of smile_L \(across x = 0\)/);
  const json = JSON.parse(morphkit('inspect', out, '--json').stdout);
  assert.equal(json.meshes[0].targets[2].derived.op, 'mirror');
});

test('samples/rigs/head.rig.json: an in-between, a corrective, splits and a mirror; valid, reported, in inspect', () => {
  const dir = tempDir('morphkit-rig-sample-');
  const out = path.join(dir, 'head-rig.glb');
  const r = build('--rig', path.join(ROOT, 'samples/rigs/head.rig.json'), '-o', out);
  for (const op of ['inbetween happiness', 'corrective jawDrop\\+lipCornerPull_L', 'split browRaise', 'mirror lipCornerPull_L'])
    assert.match(r.stdout, new RegExp(`rig: ${op} -> `));
  assertValid(out);
  // Same inputs, same bytes, whatever the thread count.
  mkdirSync(path.join(dir, '1')); mkdirSync(path.join(dir, '2'));
  const one = path.join(dir, '1', 'x.glb'), two = path.join(dir, '2', 'x.glb');  // the stem names the mesh
  build('--rig', path.join(ROOT, 'samples/rigs/head.rig.json'), '--threads', '1', '-o', one);
  build('--rig', path.join(ROOT, 'samples/rigs/head.rig.json'), '--threads', '2', '-o', two);
  assert.ok(readFileSync(one).equals(readFileSync(two)));
  const inspect = morphkit('inspect', out).stdout;
  assert.match(inspect, /'happiness@0\.5': .*; inbetween of happiness/);
  assert.match(inspect, /'jawDrop\+lipCornerPull_L': .*; corrective of jawDrop\+lipCornerPull_L \(product\), fitted curves, max weight error \d/);
  assert.match(inspect, /'happiness': .*; inbetween of happiness \(driver weight 1; in-betweens at 0\.5\), exact curves, max weight error/);
  const extras = JSON.parse(morphkit('inspect', out, '--json').stdout).meshes[0].targets.find((t) => t.name === 'happiness@0.5').derived;
  assert.equal(extras.fitted, false);
  assert.ok(extras.maxWeightError < 1e-5, `in-between weight error in the extras: ${extras.maxWeightError}`);
});

test('--write-rig writes the rig of a command line; --rig builds the same bytes from it', () => {
  const dir = tempDir('morphkit-rig-write-');
  mkdirSync(path.join(dir, 'a')); mkdirSync(path.join(dir, 'b'));
  const rigFile = path.join(dir, 'written.rig.json');
  build(NEUTRAL, '--targets-dir', AU, '--target', `smile=${path.join(HEAD, 'happiness.obj')}`, '--scale', '0.5',
    '--sparse', 'never', '--frames', '12', '--interpolation', 'hermite', '--quantize', '-o', path.join(dir, 'a', 'x.glb'), '--write-rig', rigFile);
  const written = JSON.parse(readFileSync(rigFile, 'utf8'));
  assert.equal(written.neutral, path.relative(dir, NEUTRAL));
  assert.equal(written.options.scale, 0.5);
  assert.equal(written.options.quantize, true);
  build('--rig', rigFile, '-o', path.join(dir, 'b', 'x.glb'));
  assert.ok(readFileSync(path.join(dir, 'a', 'x.glb')).equals(readFileSync(path.join(dir, 'b', 'x.glb'))));
  // What a rig file cannot hold is refused before anything is written; so is overwriting an input.
  const take = path.join(dir, 'take.csv');
  writeFileSync(take, 'time,jawOpen\n0,0\n0.5,1\n1,0\n');
  const refused = morphkit('build', NEUTRAL, '--targets-dir', AU, '--capture', take, '--trim', '0:0.5',
    '-o', path.join(dir, 'c.glb'), '--write-rig', path.join(dir, 'c.json'));
  assert.equal(refused.code, 2, refused.stderr);
  assert.match(refused.stderr, /--trim is set, and a rig file cannot hold it/);
  assert.ok(!existsSync(path.join(dir, 'c.glb')) && !existsSync(path.join(dir, 'c.json')));
  // The operations on the command line: the same build as their rig file.
  mkdirSync(path.join(dir, 'e')); mkdirSync(path.join(dir, 'f'));
  const ops = ['--target', path.join(HEAD, 'happiness.obj'), '--target', `happiness@0.5=${path.join(AU, 'AU12_lip_corner_pull.obj')}`,
    '--target', `jaw=${path.join(AU, 'AU26_jaw_drop.obj')}`, '--target', `fix=${path.join(HEAD, 'fear.obj')}`,
    '--target', `smile=${path.join(HEAD, 'happiness.obj')}`, '--inbetweens', '--split', 'smile=hL,hR,0.02',
    '--mirror', 'hL=hM,x,2e-5', '--corrective', 'fix=jaw+hL,min', '--frames', '12'];
  const cli = build(NEUTRAL, ...ops, '-o', path.join(dir, 'e', 'x.glb'), '--write-rig', path.join(dir, 'ops.json'));
  assert.match(cli.stdout, /rig: corrective jaw\+hL -> fix; \d+ keys, exact/);
  const opsRig = JSON.parse(readFileSync(path.join(dir, 'ops.json'), 'utf8'));
  assert.deepEqual(opsRig.operations.map((o) => Object.keys(o)[0]), ['split', 'mirror', 'corrective']);
  build('--rig', path.join(dir, 'ops.json'), '-o', path.join(dir, 'f', 'x.glb'));
  assert.ok(readFileSync(path.join(dir, 'e', 'x.glb')).equals(readFileSync(path.join(dir, 'f', 'x.glb'))));
  assertValid(path.join(dir, 'e', 'x.glb'));
  const badOp = morphkit('build', NEUTRAL, '--target', path.join(HEAD, 'happiness.obj'), '--split', 'happiness=onlyone',
    '-o', path.join(dir, 'g.glb'));
  assert.equal(badOp.code, 2);
  assert.match(badOp.stderr, /--split 'happiness=onlyone' is not FROM=LEFT,RIGHT/);
  const badName = morphkit('build', NEUTRAL, '--target', path.join(HEAD, 'happiness.obj'), '--corrective', 'happiness=nope+x',
    '-o', path.join(dir, 'g.glb'));
  assert.equal(badName.code, 2);
  assert.match(badName.stderr, /--corrective happiness=nope\+x\/drivers\/0: unknown target 'nope'/);
  assert.ok(!existsSync(path.join(dir, 'g.glb')));
  const self = morphkit('build', '--rig', rigFile, '-o', path.join(dir, 'd.glb'), '--write-rig', rigFile);
  assert.equal(self.code, 2, self.stderr);
  assert.ok(!existsSync(path.join(dir, 'd.glb')));
});

test('bad rig files: a clear error with the JSON pointer, exit 3 (2 for a command-line misuse), nothing written', () => {
  const dir = tempDir('morphkit-rig-bad-');
  const happy = path.join(HEAD, 'happiness.obj'), au12 = path.join(AU, 'AU12_lip_corner_pull.obj');
  const cases = [
    ['unknown target', { targets: [happy, { name: 'fix', path: au12 }],
      operations: [{ corrective: { shape: 'fix', drivers: ['nope', 'happiness'] } }] },
      /rig\.json: \/operations\/0\/corrective\/drivers\/0: unknown target 'nope'/],
    ['weight outside (0, 1)', { targets: [happy, { name: 'happiness@1.2', path: au12 }] },
      /\/targets\/1: in-between 'happiness@1\.2': weight 1\.2 is not inside \(0, 1\)/],
    ['weight 0', { targets: [happy, { name: 'happiness@0', path: au12 }] }, /\/targets\/1: .*not inside \(0, 1\)/],
    ['duplicate in-between weight', { targets: [happy, { name: 'happiness@0.5', path: au12 }, { name: 'happiness@.50', path: happy }] },
      /\/targets\/2: in-between 'happiness@\.50' duplicates 'happiness@0\.5'/],
    ['cycle', { targets: [happy], operations: [{ mirror: { from: 'a', to: 'b' } }, { mirror: { from: 'b', to: 'a' } }] },
      /\/operations\/\d\/mirror\/to: cycle of derived targets: /],
    ['one-driver corrective', { targets: [happy, { name: 'fix', path: au12 }],
      operations: [{ corrective: { shape: 'fix', drivers: ['happiness'] } }] },
      /\/operations\/0\/corrective\/drivers: corrective 'fix' names 1 driver\(s\); a combination shape needs at least 2/],
    ['schema violation', { targets: [happy], operations: [{ split: { from: 'happiness', into: ['a'] } }] },
      /\/operations\/0\/split\/into: does not match the rig schema/],
    ['schema violation (unknown member)', { targets: [happy], options: { scael: 2 } }, /\/options: does not match the rig schema/],
    ['asymmetric mirror', { targets: [happy], operations: [{ mirror: { from: 'happiness', to: 'm', tolerance: 1e-9 } }] },
      /\/operations\/0\/mirror: mirror 'happiness' -> 'm': \d+ of 6330 vertices have no mirror vertex within 1e-09 \(first: vertex \d+ at/],
  ];
  for (const [what, body, message] of cases) {
    const rig = writeJson(path.join(dir, 'rig.json'), { neutral: NEUTRAL, ...body });
    const out = path.join(dir, 'out.glb');
    const r = morphkit('build', '--rig', rig, '-o', out);
    assert.equal(r.code, 3, `${what}: exit ${r.code}\n${r.stderr}`);
    assert.match(r.stderr, message, what);
    assert.match(r.stderr, /morphkit: hint: /, `${what}: says what to do`);
    assert.ok(!existsSync(out), `${what}: nothing written`);
  }
  // A mirror whose unmatched vertices are zeroed warns instead.
  const zero = writeJson(path.join(dir, 'zero.json'), { neutral: NEUTRAL, targets: [happy],
    operations: [{ mirror: { from: 'happiness', to: 'm', tolerance: 1e-9, unmatched: 'zero' } }] });
  const z = build('--rig', zero, '-o', path.join(dir, 'zero.glb'));
  assert.match(z.stderr, /warning: .*have no mirror vertex.*they get no delta/);
  assertValid(path.join(dir, 'zero.glb'));
  // The timeline animates the rig's controls, not the in-between shapes.
  const tl = writeJson(path.join(dir, 'tl.json'), timeline([{ name: 'c', interpolation: 'linear', keys: [key(0, {}), key(10, { 'happiness@0.5': 1 })] }]));
  const ib = writeJson(path.join(dir, 'ib.json'), { neutral: NEUTRAL, targets: [happy, { name: 'happiness@0.5', path: au12 }], animation: { timeline: tl } });
  const t = morphkit('build', '--rig', ib, '-o', path.join(dir, 'ib.glb'));
  assert.equal(t.code, 3);
  assert.match(t.stderr, /unknown target 'happiness@0\.5'/);
  // Options the rig file holds are refused on the command line with --rig (usage, exit 2).
  const u = morphkit('build', '--rig', zero, '--scale', '2', '-o', path.join(dir, 'u.glb'));
  assert.equal(u.code, 2);
  assert.match(u.stderr, /--scale is not taken with a rig file: the rig file holds it/);
  // Keys the rig adds count against --max-keys.
  const keys = morphkit('build', '--rig', path.join(ROOT, 'samples/rigs/head.rig.json'), '--max-keys', '10', '-o', path.join(dir, 'k.glb'));
  assert.equal(keys.code, 3);
  // 12 since the capture fitter keeps curves within the rows' range (issue 25): the corrective's
  // fitted curve takes one more key.
  assert.match(keys.stderr, /clip 'jaw and smile' has 12 keys with the rig's in-betweens and correctives, more than the limit of 10/);
  assert.ok(!existsSync(path.join(dir, 'k.glb')));
  const none = morphkit('build', '-o', path.join(dir, 'n.glb'));
  assert.equal(none.code, 2);
  assert.match(none.stderr, /needs the neutral OBJ, or --rig/);
});

test('ICT subset: an in-between and a corrective on the real rig; valid, three.js against the formulas', { skip: ictSkip }, async () => {
  const dir = tempDir('morphkit-rig-ict-');
  const neutral = path.join(ICT, 'generic_neutral_mesh.obj'), f = (n) => path.join(ICT, `${n}.obj`);
  const tl = writeJson(path.join(dir, 'tl.json'), timeline([
    { name: 'talk', interpolation: 'catmull-rom', keys: [key(0, {}), key(8, { jawOpen: 0.6, mouthSmile_L: 0.3 }),
      key(16, { jawOpen: 0.2, mouthSmile_L: 1 }), key(24, { jawOpen: 1, mouthSmile_L: 0.5 }), key(36, {})] },
    { name: 'open', interpolation: 'linear', keys: [key(0, {}), key(12, { jawOpen: 1, mouthSmile_L: 0.8 }), key(24, {})] },
  ]));
  // Stand-ins from the subset: mouthFrown_L as jawOpen's in-between, noseSneer_L as the combination sculpt.
  const targets = [f('jawOpen'), f('mouthSmile_L'), { name: 'jawOpen@0.4', path: f('mouthFrown_L') },
    { name: 'jawOpen+mouthSmile_L', path: f('noseSneer_L') }];
  const rig = writeJson(path.join(dir, 'rig.json'), { neutral, targets, options: { scale: 0.01 }, animation: { timeline: tl },
    operations: [{ corrective: { shape: 'jawOpen+mouthSmile_L', drivers: ['jawOpen', 'mouthSmile_L'] } }] });
  const out = path.join(dir, 'rig.glb'), plain = path.join(dir, 'plain.glb');
  const r = build('--rig', rig, '-o', out);
  assert.match(r.stdout, /rig: inbetween jawOpen -> jawOpen@0\.4, jawOpen; \d+ keys, exact/);
  build(neutral, '--target', f('jawOpen'), '--target', f('mouthSmile_L'), '--target', `half=${f('mouthFrown_L')}`,
    '--target', `sculpt=${f('noseSneer_L')}`, '--scale', '0.01', '--timeline', tl, '-o', plain);
  assertValid(out, plain);
  const [R, P] = [await loadThree(out), await loadThree(plain)];
  assert.deepEqual(R.names, ['jawOpen@0.4', 'jawOpen', 'mouthSmile_L', 'jawOpen+mouthSmile_L']);
  const d = deltas(P), corr = d.sculpt.map((x, k) => x - d.jawOpen[k] - d.mouthSmile_L[k]);
  let worstIb = 0, worstCorr = 0, worstPos = 0;
  for (const clip of ['talk', 'open']) {
    const times = clipTimes(P, clip), wr = weightsAt(R, clip, times), wp = weightsAt(P, clip, times);
    times.forEach((t, s) => {
      const [w, smile] = wp[s], nodes = [0, 0.4, 1];
      const fi = [hat(nodes, 1, w), hat(nodes, 2, w)], c = w * smile;
      worstIb = Math.max(worstIb, Math.abs(wr[s][0] - fi[0]), Math.abs(wr[s][1] - fi[1]));
      worstCorr = Math.max(worstCorr, Math.abs(wr[s][3] - c));
      if (s % 25 === 0) {
        const expected = combine(d, [[fi[0], d.half], [fi[1], d.jawOpen], [smile, d.mouthSmile_L], [c, corr]]);
        worstPos = Math.max(worstPos, maxDiff(morphed(R, wr[s]), expected));
      }
    });
  }
  console.log(`# ICT: in-between weights ${worstIb.toExponential(2)}, corrective weight ${worstCorr.toExponential(2)}, positions ${worstPos.toExponential(2)} m`);
  assert.ok(worstIb <= 1e-5);
  assert.ok(worstCorr <= 1e-4 + 1e-6);
  const corrMax = corr.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  assert.ok(worstPos <= 1e-5 + (1e-4 + 1e-6) * corrMax, `positions off by ${worstPos}`);
});
