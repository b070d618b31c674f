// Weight animation end to end: timelines and --frames runs built by the CLI, every output through the
// Khronos validator, played in three.js (GLTFLoader + AnimationMixer) and by `morphkit sample`, and
// compared frame by frame with weights computed here, in JS, from the formulas (seed eq. 1-5) and the
// timeline files themselves: nothing of morphkit's own curve code is reused.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, HEAD, morphkit, build, assertValid, threeLoad, tempDir } from './lib.mjs';

const EKMAN = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const TIMELINES = path.join(ROOT, 'samples', 'timelines');
const THREE_TOL = 1e-5;   // three.js vs the formulas
const SAMPLE_TOL = 1e-6;  // morphkit sample vs the formulas
const BAKE_TOL = 1e-4;    // AnimationOptions::bakeTolerance

let dir, neutral;
const targetArgs = [];

// The bundled head when it is complete, else a quad with six targets named like the Ekman set.
function makeRig() {
  const haveHead = ['neutral', ...EKMAN].every((n) => existsSync(path.join(HEAD, `${n}.obj`)));
  if (haveHead) return { neutral: path.join(HEAD, 'neutral.obj'), targetDir: HEAD };
  const quad = (z) => `v 0 0 0\nv 1 0 ${z}\nv 0 1 0\nv 1 1 ${z}\nf 1 2 4 3\n`;
  writeFileSync(path.join(dir, 'neutral.obj'), quad(0));
  EKMAN.forEach((n, i) => writeFileSync(path.join(dir, `${n}.obj`), quad((i + 1) / 10)));
  return { neutral: path.join(dir, 'neutral.obj'), targetDir: dir };
}

before(() => {
  dir = tempDir('morphkit-anim-');
  const rig = makeRig();
  neutral = rig.neutral;
  for (const n of EKMAN) targetArgs.push('--target', `${n}=${path.join(rig.targetDir, `${n}.obj`)}`);
});
after(() => rmSync(dir, { recursive: true, force: true }));

function buildGlb(name, ...args) {
  const out = path.join(dir, name);
  build(neutral, ...targetArgs, ...args, '-o', out);
  return out;
}

// --- the expected weights, from the formulas ------------------------------------------------------

const seedLinear = (t) => t;                     // eq. 2
const seedHermite = (t) => -2 * t ** 3 + 3 * t ** 2;  // eq. 4 (f2)

function pose(p) {
  const w = EKMAN.map(() => 0);
  if (typeof p === 'string') w[EKMAN.indexOf(p)] = 1;
  else for (const [k, v] of Object.entries(p ?? {})) w[EKMAN.indexOf(k)] = v;
  return w;
}

// A timeline clip as keys { t (s), w, a (in-tangent /s), b (out-tangent /s) }.
function clipKeys(clip, fps) {
  const zero = () => EKMAN.map(() => 0);
  let keys;
  if (clip.keys) {
    keys = clip.keys.map((k) => {
      const slope = pose(k.slope);
      const side = (s) => slope.map((v, i) => (s && EKMAN[i] in s ? s[EKMAN[i]] : v));
      return { t: k.frame !== undefined ? k.frame / fps : k.time, w: pose(k.weights), a: side(k.in), b: side(k.out) };
    });
  } else {
    let frame = clip.start ?? 0;
    keys = [{ t: frame / fps, w: pose(clip.from) }];
    for (const s of clip.sequence) {
      frame += s.frames;
      keys.push({ t: frame / fps, w: pose(s.to) });
      if (s.hold) { frame += s.hold; keys.push({ t: frame / fps, w: pose(s.to) }); }
    }
  }
  for (const [k, key] of keys.entries()) {
    if (clip.interpolation === 'catmull-rom') {
      const inner = k > 0 && k < keys.length - 1;
      key.a = key.b = key.w.map((_, i) => (inner ? (keys[k + 1].w[i] - keys[k - 1].w[i]) / (keys[k + 1].t - keys[k - 1].t) : 0));
    } else if (clip.interpolation !== 'cubic' || !key.a) {
      key.a = zero(); key.b = zero();
    }
  }
  return keys;
}

function evaluate(keys, interpolation, t) {
  if (t <= keys[0].t) return keys[0].w;
  if (t >= keys.at(-1).t) return keys.at(-1).w;
  let k = 0;
  while (t >= keys[k + 1].t) k++;
  const [p, q] = [keys[k], keys[k + 1]];
  if (interpolation === 'step') return p.w;
  const td = q.t - p.t, s = (t - p.t) / td;
  if (interpolation === 'linear') return p.w.map((v, i) => v + s * (q.w[i] - v));
  const [s2, s3] = [s * s, s * s * s];
  return p.w.map((v, i) => (2 * s3 - 3 * s2 + 1) * v + td * (s3 - 2 * s2 + s) * p.b[i] + (-2 * s3 + 3 * s2) * q.w[i] + td * (s3 - s2) * q.a[i]);
}

// Expected weights at frame k / fps for every clip of a timeline file.
function expectedFromTimeline(file, fps) {
  const tl = JSON.parse(readFileSync(file, 'utf8'));
  const out = {};
  for (const clip of tl.clips) {
    const keys = clipKeys(clip, tl.fps ?? 24);
    const last = Math.round(keys.at(-1).t * fps);
    out[clip.name] = Array.from({ length: last + 1 }, (_, k) => evaluate(keys, clip.interpolation, k / fps));
  }
  return out;
}

// The seed's run: target i from 0 at frame 0 to 1 at frame n (of 24 fps), by the formula alone,
// sampled at `fps`: t = (frame - first) / (last - first), frame = 24 k / fps.
function expectedSeed(n, formula, fps = 24) {
  const out = {};
  EKMAN.forEach((name, i) => {
    out[name] = Array.from({ length: Math.round((n / 24) * fps) + 1 },
      (_, k) => EKMAN.map((_, j) => (j === i ? formula(Math.min((24 * k) / fps / n, 1)) : 0)));
  });
  return out;
}

// Largest |got - expected| over every clip, frame and target; asserts the frame counts agree.
function maxError(got, expected) {
  let worst = 0;
  for (const [clip, frames] of Object.entries(expected)) {
    assert.ok(got[clip], `clip ${clip} missing; have ${Object.keys(got)}`);
    assert.equal(got[clip].length, frames.length, `clip ${clip}: frame count`);
    frames.forEach((w, k) => w.forEach((v, i) => { worst = Math.max(worst, Math.abs(got[clip][k][i] - v)); }));
  }
  return worst;
}

function sampleJson(file, ...args) {
  const r = morphkit('sample', file, '--format', 'json', ...args);
  assert.equal(r.code, 0, r.stderr);
  return Object.fromEntries(JSON.parse(r.stdout).clips.map((c) => [c.name, c.weights]));
}

const figures = { three: 0, sample: 0, threeBaked: 0, sampleBaked: 0 };

function checkPlayers(file, expected, fps, threeTol, sampleTol, key = '') {
  const three = maxError(threeLoad(file, '--sample', '--fps', String(fps)).samples, expected);
  const sample = maxError(sampleJson(file, '--fps', String(fps)), expected);
  assert.ok(three <= threeTol, `${path.basename(file)}: three.js off by ${three}`);
  assert.ok(sample <= sampleTol, `${path.basename(file)}: morphkit sample off by ${sample}`);
  figures[`three${key}`] = Math.max(figures[`three${key}`], three);
  figures[`sample${key}`] = Math.max(figures[`sample${key}`], sample);
}

// --- tests ---------------------------------------------------------------------------------------

for (const n of [24, 12, 6]) {
  for (const [interp, formula] of [['linear', seedLinear], ['hermite', seedHermite]]) {
    test(`--frames ${n} --interpolation ${interp}: the seed's formula in three.js and sample, valid glTF`, () => {
      const file = buildGlb(`frames-${interp}-${n}.glb`, '--frames', String(n), '--interpolation', interp);
      assertValid(file);
      checkPlayers(file, expectedSeed(n, formula), 24, THREE_TOL, SAMPLE_TOL);
      const baked = buildGlb(`frames-${interp}-${n}-baked.glb`, '--frames', String(n), '--interpolation', interp, '--bake', '30');
      assertValid(baked);
      checkPlayers(baked, expectedSeed(n, formula, 30), 30, BAKE_TOL + THREE_TOL, BAKE_TOL + SAMPLE_TOL, 'Baked');
    });
  }
}

const sampleFiles = readdirSync(TIMELINES).filter((f) => f.endsWith('.json')).sort();

for (const name of sampleFiles) {
  test(`samples/timelines/${name}: valid, and three.js and sample play the timeline's curves, with and without --bake`, () => {
    const timeline = path.join(TIMELINES, name);
    const file = buildGlb(name.replace('.json', '.glb'), '--timeline', timeline);
    assertValid(file);
    checkPlayers(file, expectedFromTimeline(timeline, 24), 24, THREE_TOL, SAMPLE_TOL);
    const baked = buildGlb(name.replace('.json', '-baked.glb'), '--timeline', timeline, '--bake', '30');
    assertValid(baked);
    checkPlayers(baked, expectedFromTimeline(timeline, 30), 30, BAKE_TOL + THREE_TOL, BAKE_TOL + SAMPLE_TOL, 'Baked');
  });
}

test('the seed sample timelines equal the seed formulas, and the tour visits every expression', () => {
  for (const n of [24, 12, 6]) {
    assert.ok(maxError(expectedFromTimeline(path.join(TIMELINES, `seed-linear-${n}.json`), 24), expectedSeed(n, seedLinear)) < 1e-12);
    assert.ok(maxError(expectedFromTimeline(path.join(TIMELINES, `seed-hermite-${n}.json`), 24), expectedSeed(n, seedHermite)) < 1e-12);
  }
  const tour = expectedFromTimeline(path.join(TIMELINES, 'tour-hermite.json'), 24).tour;
  assert.equal(tour.length, EKMAN.length * 24 + 12 + 1);
  EKMAN.forEach((_, i) => {
    for (let f = 24 * i + 12; f <= 24 * i + 24; f++) assert.equal(tour[f][i], 1, `hold of ${EKMAN[i]} at frame ${f}`);
  });
  // From the first hold to the last, every frame is a crossfade between two expressions: weights sum to 1.
  for (let f = 12; f <= 24 * EKMAN.length; f++) assert.ok(Math.abs(tour[f].reduce((a, b) => a + b) - 1) < 1e-12, `frame ${f}`);
});

test('sample --format csv: a header row clip,frame,time,<targets>, one row per frame', () => {
  const file = buildGlb('csv.glb', '--frames', '6');
  const r = morphkit('sample', file, '--clip', 'fear');
  assert.equal(r.code, 0, r.stderr);
  const lines = r.stdout.trim().split('\n');
  assert.equal(lines[0], `clip,frame,time,${EKMAN.join(',')}`);
  assert.equal(lines.length, 1 + 7);
  assert.match(lines[4], /^fear,3,0\.125,0,0,0\.5,0,0,0$/);
  assert.notEqual(morphkit('sample', file, '--clip', 'nope').code, 0);
});

test('same inputs, same bytes', () => {
  // --name pins the mesh name, which otherwise follows the output's file name.
  const a = buildGlb('same-a.glb', '--name', 'head', '--timeline', path.join(TIMELINES, 'curves.json'));
  const b = buildGlb('same-b.glb', '--name', 'head', '--timeline', path.join(TIMELINES, 'curves.json'));
  assert.ok(readFileSync(a).equals(readFileSync(b)));
});

const BAD = {
  'bad-json.json': ['{\n  "clips": [\n    {"name": "a" "interpolation": "linear"}\n  ]\n}', /bad-json\.json:3: column \d+: not valid JSON/],
  'bad-schema.json': ['{"clips": [{"name": "a", "interpolation": "smooth", "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {}}]}]}',
    /bad-schema\.json: \/clips\/0\/interpolation: .*"smooth"/],
  'bad-target.json': ['{"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {"hapiness": 1}}]}]}',
    /bad-target\.json: \/clips\/0\/keys\/1\/weights\/hapiness: unknown target 'hapiness'/],
  'bad-order.json': ['{"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 12, "weights": {}}, {"frame": 6, "weights": {}}]}]}',
    /bad-order\.json: \/clips\/0\/keys\/2\/frame: keys must be strictly increasing.*\(value: 6\)/],
  'bad-fps.json': ['{"fps": 0, "clips": [{"name": "a", "interpolation": "linear", "sequence": [{"to": "fear", "frames": 6}]}]}',
    /bad-fps\.json: \/fps: .*\(value: 0\)/],
};

for (const [name, [text, pattern]] of Object.entries(BAD)) {
  test(`malformed timeline ${name}: file, JSON pointer and value in the message, exit 3, no output`, () => {
    const timeline = path.join(dir, name);
    writeFileSync(timeline, text);
    const out = path.join(dir, name.replace('.json', '.glb'));
    const r = morphkit('build', neutral, ...targetArgs, '--timeline', timeline, '-o', out);
    assert.equal(r.code, 3, r.stderr);
    assert.match(r.stderr, pattern);
    assert.ok(!existsSync(out), 'no output file');
  });
}

test('--timeline and --frames together, or --bake without clips, are usage errors (exit 2)', () => {
  const out = path.join(dir, 'usage.glb');
  const both = morphkit('build', neutral, ...targetArgs, '--timeline', path.join(TIMELINES, 'curves.json'), '--frames', '6', '-o', out);
  assert.equal(both.code, 2, both.stderr);
  assert.equal(morphkit('build', neutral, ...targetArgs, '--bake', '30', '-o', out).code, 2);
  assert.ok(!existsSync(out));
});

test('figures', () => {
  console.log(`# max |error| vs formulas: three.js ${figures.three.toExponential(2)}, sample ${figures.sample.toExponential(2)}; ` +
    `baked at 30 fps: three.js ${figures.threeBaked.toExponential(2)}, sample ${figures.sampleBaked.toExponential(2)}`);
});
