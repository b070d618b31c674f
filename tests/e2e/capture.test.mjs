// Capture takes end to end (docs/capture.md): synthetic takes in every format, written here from
// known curves, built onto the ICT rig's ARKit-style targets (plus jawLeft/jawRight, to catch a
// reader that goes by column position: Live Link Face writes JawRight before JawLeft). Every
// output goes through the validator; `morphkit sample` and three.js (AnimationMixer) must both
// reproduce every captured row of every target within the fit tolerance. Every bad take or map is
// refused with the file, the row (line) and the column named, exit 3, and no output written.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { ICT, ictSkip, haveIct, morphkit, build, assertValid, threeLoad, tempDir } from './lib.mjs';

import { ARKIT, ROTATIONS } from '../../tools/js/arkit.mjs';  // Live Link Face's column order
const ICT_TARGETS = ['browInnerUp_L', 'browInnerUp_R', 'eyeBlink_L', 'eyeBlink_R', 'jawOpen', 'mouthFrown_L',
  'mouthFrown_R', 'mouthSmile_L', 'mouthSmile_R', 'noseSneer_L'];
// The automatic rules' answer, written out by hand: target -> ARKit channel (BrowInnerUp drives both sides).
const EXPECTED_SOURCE = {
  browInnerUp_L: 'BrowInnerUp', browInnerUp_R: 'BrowInnerUp', eyeBlink_L: 'EyeBlinkLeft', eyeBlink_R: 'EyeBlinkRight',
  jawLeft: 'JawLeft', jawOpen: 'JawOpen', jawRight: 'JawRight', mouthFrown_L: 'MouthFrownLeft',
  mouthFrown_R: 'MouthFrownRight', mouthSmile_L: 'MouthSmileLeft', mouthSmile_R: 'MouthSmileRight',
  noseSneer_L: 'NoseSneerLeft',
};
const TOL = 1e-3;          // the default --fit-tolerance
const EVAL_SLACK = 1e-6;   // a player's time k/fps against the take's own time arithmetic, float weights

// Known curves: smooth, distinct per channel, overshooting [0, 1] a little (never clamped).
const wave = (c, t) => 0.5 + 0.55 * Math.sin(0.9 * t * (1 + 0.1 * c) + c) * Math.cos(0.23 * t + 0.5 * c);
const arkitValue = (name, t) => wave(ARKIT.indexOf(name), t);

let dir, targetsDir, neutral;
const figures = {};

before(() => {
  dir = tempDir('morphkit-capture-');
  if (!haveIct) return;
  neutral = path.join(ICT, 'generic_neutral_mesh.obj');
  targetsDir = path.join(dir, 'targets');
  mkdirSync(targetsDir);
  for (const t of ICT_TARGETS) symlinkSync(path.join(ICT, `${t}.obj`), path.join(targetsDir, `${t}.obj`));
  // Two more targets named like ARKit's jaw sideways channels (any same-topology shape will do).
  symlinkSync(path.join(ICT, 'mouthSmile_L.obj'), path.join(targetsDir, 'jawLeft.obj'));
  symlinkSync(path.join(ICT, 'mouthSmile_R.obj'), path.join(targetsDir, 'jawRight.obj'));
});
after(() => {
  rmSync(dir, { recursive: true, force: true });
  if (Object.keys(figures).length) console.log('capture figures:', JSON.stringify(figures));
});

const g = (v) => v.toPrecision(9);
const pad = (n, w = 2) => String(n).padStart(w, '0');

// Live Link Face: Timecode HH:MM:SS:FF.fff at 60 fps, starting at 14:03:07:12 (the clip starts at 0).
function liveLinkTake(seconds, fps = 60) {
  const rows = [['Timecode', 'BlendShapeCount', ...ARKIT, ...ROTATIONS].join(',')];
  const start = ((14 * 60 + 3) * 60 + 7) * fps + 12;
  const times = [];
  for (let k = 0; k <= seconds * fps; k++) {
    const f = start + k, s = Math.floor(f / fps);
    const tc = `${pad(Math.floor(s / 3600))}:${pad(Math.floor(s / 60) % 60)}:${pad(s % 60)}:${pad(f % fps)}.000`;
    const t = k / fps;
    times.push(t);
    rows.push([tc, 61, ...ARKIT.map((n) => g(arkitValue(n, t))), ...ROTATIONS.map(() => '0.05')].join(','));
  }
  return { text: rows.join('\r\n') + '\r\n', times, fps };
}

// Generic CSV: other spellings the rules must match, another order, a `time` column in the middle.
const GENERIC = { 'blendShape1.EyeBlinkLeft': 'EyeBlinkLeft', eye_blink_R: 'EyeBlinkRight', JAWOPEN: 'JawOpen',
  mouthSmileL: 'MouthSmileLeft', 'mouth-smile-right': 'MouthSmileRight', browInnerUp: 'BrowInnerUp',
  mouthFrown_Left: 'MouthFrownLeft', MouthFrownRight: 'MouthFrownRight', noseSneerLeft: 'NoseSneerLeft',
  jawLeft: 'JawLeft', JawRight: 'JawRight' };
function genericTake(seconds, fps, frameColumn) {
  const names = Object.keys(GENERIC);
  const header = frameColumn ? ['frame', ...names] : [...names.slice(0, 3), 'time', ...names.slice(3)];
  const rows = [header.join(',')];
  const times = [];
  for (let k = 0; k <= seconds * fps; k++) {
    const t = k / fps;
    times.push(t);
    const v = Object.fromEntries(names.map((n) => [n, g(arkitValue(GENERIC[n], t))]));
    rows.push(header.map((h) => (h === 'frame' ? String(100 + k) : h === 'time' ? g(2.5 + t) : v[h])).join(','));
  }
  return { text: rows.join('\n') + '\n', times, fps };
}

// Audio2Face JSON: camelCase ARKit names.
function a2fTake(seconds, fps) {
  const names = ARKIT.map((n) => n[0].toLowerCase() + n.slice(1));
  const times = [], weightMat = [];
  for (let k = 0; k <= seconds * fps; k++) {
    times.push(k / fps);
    weightMat.push(ARKIT.map((n) => Number(g(arkitValue(n, k / fps)))));
  }
  const doc = { exportFps: fps, trackPath: '/World/audio2face/PlayerStreaming', numPoses: names.length,
    numFrames: weightMat.length, facsNames: names, weightMat };
  return { text: JSON.stringify(doc), times, fps };
}

function write(name, take) {
  const file = path.join(dir, name);
  writeFileSync(file, take.text);
  return file;
}

function buildCapture(out, ...args) {
  const file = path.join(dir, out);
  const r = build(neutral, '--targets-dir', targetsDir, ...args, '-o', file);
  assertValid(file);
  return { file, stdout: r.stdout, stderr: r.stderr };
}

// Sampled weights per clip, with the file's target order.
function sampled(file, clip, fps) {
  const r = morphkit('sample', file, '--format', 'json', '--clip', clip, '--fps', String(fps));
  assert.equal(r.code, 0, r.stderr);
  const c = JSON.parse(r.stdout).clips[0];
  return { targets: c.targets, weights: c.weights };
}

// Largest |played - expected| over every row and target, expected from the source curves.
function maxError(weights, targets, take, expected) {
  assert.equal(weights.length, take.times.length, 'one sampled frame per captured row');
  let worst = 0;
  take.times.forEach((t, k) => targets.forEach((name, i) => {
    worst = Math.max(worst, Math.abs(weights[k][i] - expected(name, t)));
  }));
  return worst;
}

const autoExpected = (name, t) => arkitValue(EXPECTED_SOURCE[name], t);

// Between rows: `morphkit sample` at BETWEEN times the take's rate plays BETWEEN - 1 points strictly
// between each pair of rows; none may leave the two rows' range by more than the tolerance (a
// Hermite segment that overshoots shows values the performer never made). Returns the largest excess.
const BETWEEN = 5;
function overshoot(file, clip, take, expected, tol) {
  const s = sampled(file, clip, take.fps * BETWEEN);
  assert.ok(s.weights.length >= (take.times.length - 1) * BETWEEN + 1, `${clip}: ${s.weights.length} frames`);
  let worst = { excess: 0 };
  for (let k = 0; k + 1 < take.times.length; k++) {
    s.targets.forEach((name, i) => {
      const a = expected(name, take.times[k]), b = expected(name, take.times[k + 1]);
      for (let m = 1; m < BETWEEN; m++) {
        const w = s.weights[k * BETWEEN + m][i];
        const excess = Math.max(Math.min(a, b) - w, w - Math.max(a, b), 0);
        if (excess > worst.excess) worst = { excess, name, at: (k * BETWEEN + m) / (take.fps * BETWEEN), w, rows: [a, b] };
      }
    });
  }
  assert.ok(worst.excess <= tol + EVAL_SLACK,
    `${clip}: ${worst.name} plays ${worst.w} at ${worst.at} s, outside its rows' [${worst.rows}] by ${worst.excess} (tolerance ${tol})`);
  return worst.excess;
}

function checkPlayers(file, clip, take, expected, tol, key) {
  const between = overshoot(file, clip, take, expected, tol);
  const s = sampled(file, clip, take.fps);
  assert.deepEqual([...s.targets].sort(), Object.keys(EXPECTED_SOURCE).sort());
  const sampleErr = maxError(s.weights, s.targets, take, expected);
  const three = threeLoad(file, '--clip', clip, '--fps', String(take.fps));
  const threeErr = maxError(three.samples[clip], three.meshes[0].targetNames, take, expected);
  assert.ok(sampleErr <= tol + EVAL_SLACK, `${clip}: morphkit sample off by ${sampleErr} (tolerance ${tol})`);
  assert.ok(threeErr <= tol + EVAL_SLACK, `${clip}: three.js off by ${threeErr} (tolerance ${tol})`);
  figures[key] = { sample: sampleErr, three: threeErr, overshoot: between };
  return s;
}

// "N rows -> K keys" from the build's report line for `clip`.
function keysOf(stdout, clip) {
  const m = new RegExp(`clip '${clip}' .*?(\\d+) rows -> (\\d+) keys, max error ([\\d.e-]+)`).exec(stdout);
  assert.ok(m, `no fit report for ${clip} in:\n${stdout}`);
  return { rows: Number(m[1]), keys: Number(m[2]), maxError: Number(m[3]) };
}

test('Live Link Face take: hermite, linear and none fits within tolerance in sample and three.js; keys fall', { skip: ictSkip }, () => {
  const take = liveLinkTake(4);
  const csv = write('llf_take.csv', take);
  const counts = {};
  for (const fit of ['hermite', 'linear', 'none']) {
    const r = buildCapture(`llf-${fit}.glb`, '--capture', csv, '--fit', fit);
    assert.match(r.stderr, /head and eye rotation columns ignored.*HeadYaw/);
    assert.match(r.stderr, /capture channels reach no target: .*TongueOut/);
    const rep = keysOf(r.stdout, 'llf_take');
    assert.equal(rep.rows, take.times.length);
    assert.ok(rep.maxError <= TOL, `reported max error ${rep.maxError}`);
    counts[fit] = rep.keys;
    const s = checkPlayers(r.file, 'llf_take', take, autoExpected, fit === 'none' ? 1e-6 : TOL, `llf-${fit}`);
    // The column-order trap: jawLeft plays JawLeft (column 19), not JawRight (column 18).
    const jl = s.targets.indexOf('jawLeft'), jr = s.targets.indexOf('jawRight');
    const k = 90, t = take.times[k];
    assert.ok(Math.abs(s.weights[k][jl] - arkitValue('JawLeft', t)) <= TOL + EVAL_SLACK);
    assert.ok(Math.abs(arkitValue('JawLeft', t) - arkitValue('JawRight', t)) > 0.05, 'the two curves differ here');
    // One channel, two targets: browInnerUp_L and _R both play BrowInnerUp.
    const bl = s.targets.indexOf('browInnerUp_L'), br = s.targets.indexOf('browInnerUp_R');
    assert.ok(Math.abs(s.weights[k][bl] - s.weights[k][br]) <= 2 * TOL);
  }
  assert.equal(counts.none, take.times.length);
  assert.ok(counts.hermite * 4 < take.times.length, `hermite: ${counts.hermite} keys for ${take.times.length} rows`);
  assert.ok(counts.hermite < counts.linear, `hermite ${counts.hermite} vs linear ${counts.linear} keys`);
  figures.llfKeys = { rows: take.times.length, ...counts };
});

// Blinks as Live Link Face records them: the lids rest at exactly 0, close in 3 rows, hold, open
// in 10 (values to 4 decimals, as the app writes them). The rest-then-rise corners are where
// least-squares tangents dipped below 0 between rows (issue 25: eyeBlink_L at -0.063 on a real take).
function blinkValue(t) {
  const starts = [0.4, 1.3, 1.75, 2.9, 3.4];
  for (const b of starts) {
    const u = t - b;
    if (u > 0 && u < 0.05) return 1 - Math.cos((u / 0.05) * Math.PI / 2);
    if (u >= 0.05 && u < 0.1) return 1;
    if (u >= 0.1 && u < 0.27) return Math.cos(((u - 0.1) / 0.17) * Math.PI / 2) ** 2;
  }
  return 0;
}
const blinkExpected = (name, t) => (name.startsWith('eyeBlink') ? Number((name === 'eyeBlink_L' ? blinkValue(t)
  : 0.31 + 0.6 * blinkValue(t - 0.03)).toFixed(4)) : autoExpected(name, t));
function blinkTake(seconds, fps = 60) {
  const take = liveLinkTake(seconds, fps);
  const header = take.text.split('\r\n')[0].split(',');
  const cl = header.indexOf('EyeBlinkLeft'), cr = header.indexOf('EyeBlinkRight');
  const lines = take.text.trim().split('\r\n').map((line, k) => {
    if (k === 0) return line;
    const f = line.split(','), t = take.times[k - 1];
    f[cl] = String(blinkExpected('eyeBlink_L', t));
    f[cr] = String(blinkExpected('eyeBlink_R', t));
    return f.join(',');
  });
  return { ...take, text: lines.join('\r\n') + '\r\n' };
}

test('blinks: the hermite fit plays within the neighbouring rows between rows, within tolerance at rows', { skip: ictSkip }, () => {
  const take = blinkTake(4);
  const csv = write('blinks.csv', take);
  const r = buildCapture('blinks.glb', '--capture', csv, '--fit', 'hermite');
  const rep = keysOf(r.stdout, 'blinks');
  assert.ok(rep.maxError <= TOL, `reported max error ${rep.maxError}`);
  checkPlayers(r.file, 'blinks', take, blinkExpected, TOL, 'blinks-hermite');
  // The rests stay at rest: no played value below 0 for eyeBlink_L, at any of the points played.
  const s = sampled(r.file, 'blinks', take.fps * BETWEEN), i = s.targets.indexOf('eyeBlink_L');
  const lowest = Math.min(...s.weights.map((w) => w[i]));
  assert.ok(lowest >= -TOL - EVAL_SLACK, `eyeBlink_L plays ${lowest}`);
  figures.blinks = { rows: take.times.length, keys: rep.keys, lowestEyeBlinkL: lowest };
});

test('generic CSV (time and frame columns), Audio2Face JSON: one clip per --capture, named after the file', { skip: ictSkip }, () => {
  const takes = {
    generic_time: genericTake(3, 30, false),
    generic_frame: genericTake(3, 24, true),
    a2f_take: a2fTake(3, 30),
  };
  const files = {
    generic_time: write('generic_time.csv', takes.generic_time),
    generic_frame: write('generic_frame.csv', takes.generic_frame),
    a2f_take: write('a2f_take.json', takes.a2f_take),
  };
  const r = buildCapture('multi.glb', '--capture', files.generic_time, '--capture', files.generic_frame, '--fps', '24',
    '--capture', files.a2f_take, '--fit-tolerance', '0.0005');
  assert.match(r.stdout, /1 clips|3 clips/);
  assert.match(r.stdout, /generic_time' \(csv, 11 channels -> 12 targets\)/);
  assert.match(r.stdout, /a2f_take' \(a2f, /);
  for (const [clip, take] of Object.entries(takes)) {
    assert.ok(keysOf(r.stdout, clip).maxError <= 0.0005);
    checkPlayers(r.file, clip, take, autoExpected, 0.0005, clip);
  }
});

test('--capture-map: gains, two targets from one channel, ignore; --trim and --clip-name', { skip: ictSkip }, () => {
  const take = liveLinkTake(4);
  const csv = write('mapped.csv', take);
  const map = path.join(dir, 'map.json');
  writeFileSync(map, JSON.stringify({
    channels: { BrowInnerUp: [{ target: 'browInnerUp_L', gain: 1 }, { target: 'browInnerUp_R', gain: 0.5 }],
      JawRight: 'jawLeft', JawLeft: { target: 'jawRight', gain: -1 } },
    ignore: ['TongueOut'],
  }));
  const r = buildCapture('mapped.glb', '--capture', csv, '--capture-map', map, '--clip-name', 'speech', '--trim', '1:3');
  assert.doesNotMatch(r.stderr, /TongueOut/);
  const trimmed = { times: take.times.filter((t) => t >= 1 - 1e-9 && t <= 3 + 1e-9).map((t) => t - 1), fps: 60 };
  const expected = (name, t) => ({
    browInnerUp_R: 0.5 * arkitValue('BrowInnerUp', t + 1),
    jawLeft: arkitValue('JawRight', t + 1),
    jawRight: -arkitValue('JawLeft', t + 1),
  }[name] ?? autoExpected(name, t + 1));
  checkPlayers(r.file, 'speech', trimmed, expected, TOL, 'mapped');
});

test('a timeline holds an authored clip and a capture clip, in file order', { skip: ictSkip }, () => {
  const take = liveLinkTake(2);
  write('tl_take.csv', take);
  const timeline = path.join(dir, 'timeline.json');
  writeFileSync(timeline, JSON.stringify({ fps: 30, clips: [
    { name: 'blink', interpolation: 'hermite', keys: [{ frame: 0, weights: {} }, { frame: 6, weights: { eyeBlink_L: 1 } }] },
    { name: 'captured', capture: 'tl_take.csv', fit: 'linear', fitTolerance: 0.002 },
  ] }));
  const r = buildCapture('timeline.glb', '--timeline', timeline);
  const three = threeLoad(r.file);
  assert.deepEqual(three.animations.map((a) => a.name), ['blink', 'captured']);
  assert.ok(keysOf(r.stdout, 'captured').maxError <= 0.002);
  checkPlayers(r.file, 'captured', take, autoExpected, 0.002, 'timeline');
});

// --- bad input -----------------------------------------------------------------------------------

function refuse(name, text, expect, ...extra) {
  const take = path.join(dir, name);
  writeFileSync(take, text);
  const out = path.join(dir, `bad-${name}.glb`);
  const r = morphkit('build', neutral, '--targets-dir', targetsDir, '--capture', take, ...extra, '-o', out);
  assert.equal(r.code, 3, `${name}: exit ${r.code}\n${r.stderr}`);
  for (const re of expect) assert.match(r.stderr, re, `${name}:\n${r.stderr}`);
  assert.equal(existsSync(out), false, `${name}: an output was written`);
}

const HEAD = 'time,JawOpen,EyeBlinkLeft\n0,0,0\n0.1,0.5,0.5\n';
test('bad takes: each refused with file, row (line) and column; exit 3; nothing written', { skip: ictSkip }, () => {
  refuse('ragged.csv', `${HEAD}0.2,0.5\n`, [/ragged\.csv:4: ragged row: 2 fields.*'EyeBlinkLeft'/]);
  refuse('text.csv', `${HEAD}0.2,abc,0\n`, [/text\.csv:4: column 'JawOpen': 'abc' is not a finite number/]);
  refuse('nan.csv', `${HEAD}0.2,0,NaN\n`, [/nan\.csv:4: column 'EyeBlinkLeft': 'NaN'/]);
  refuse('dup.csv', `${HEAD}0.1,0,0\n`, [/dup\.csv:4: column 'time': data row 3 .*not after the previous row/]);
  refuse('back.csv', `${HEAD}0.05,0,0\n`, [/back\.csv:4: column 'time': .*strictly increase/]);
  refuse('notime.csv', 'seconds,JawOpen\n0,0\n1,1\n', [/notime\.csv:1: no 'time' or 'frame' column/]);
  refuse('empty.csv', 'time,JawOpen\n', [/empty\.csv:1: the take has no rows/]);
  refuse('llf.csv', 'Timecode,BlendShapeCount,JawOpen\n00:00:00:00.000,1,0\n00:00:00:75.000,1,1\n',
    [/llf\.csv:3: column 'Timecode': '00:00:00:75.000' is not a timecode/]);
  refuse('a2f.json', JSON.stringify({ exportFps: 30, numFrames: 2, facsNames: ['jawOpen', 'eyeBlinkLeft'],
    weightMat: [[0, 0], [0.5, 'x']] }), [/a2f\.json: \/weightMat\/1\/1: frame 1, pose 'eyeBlinkLeft'/]);
});

test('bad maps: an unknown target or channel names the map and the entry; --strict refuses unmapped channels', { skip: ictSkip }, () => {
  const map = (name, doc) => {
    const file = path.join(dir, name);
    writeFileSync(file, JSON.stringify(doc));
    return file;
  };
  refuse('m1.csv', HEAD, [/badtarget\.json: \/channels\/JawOpen: unknown target 'jawOpn'/, /hint: targets: /],
    '--capture-map', map('badtarget.json', { channels: { JawOpen: 'jawOpn' } }));
  refuse('m2.csv', HEAD, [/badchannel\.json: \/channels\/JawOpan: unknown channel 'JawOpan'/, /hint: the take .* has channels: JawOpen, EyeBlinkLeft/],
    '--capture-map', map('badchannel.json', { channels: { JawOpan: 'jawOpen' } }));
  refuse('m3.csv', HEAD, [/schema\.json: \/channels\/JawOpen: does not match the capture-map schema/],
    '--capture-map', map('schema.json', { channels: { JawOpen: { gain: 2 } } }));
  refuse('m4.csv', HEAD, [/m4\.csv: --strict: 10 targets are driven by no channel/], '--strict');
});
