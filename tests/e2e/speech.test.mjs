// Speech in end to end (docs/speech.md): one line of cues written in every input format (Rhubarb
// TSV, JSON and XML, Polly speech marks, Azure viseme IDs) plus Azure blend-shape frames, built onto
// the ICT rig (ARKit-named targets, through the built-in viseme mixes), onto the sample head's ARKit
// shapes (samples/head/arkit: the mixes, and the 15 visemes made from them) and onto its action units
// (through a speech map); and the committed talking sample (samples/speech, as tools/demo.sh builds
// it). Each file goes through the Khronos validator; three.js
// (AnimationMixer) plays it: at each cue's midpoint the driven targets are at their mapped weights
// within the fit tolerance, everywhere the weights stay in [0, 1] (within it), and no weight changes
// faster than the narrowest crossfade allows. Bad files exit 3 naming the file and line, writing nothing.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { ICT, HEAD, ROOT, ictSkip, haveIct, morphkit, build, assertValid, threeLoad, tempDir } from './lib.mjs';
import { AZURE } from '../../tools/js/arkit.mjs';
import { readCompactGlb, readAccessor } from './glbdecode.mjs';

const TOL = 1e-3;            // the default --fit-tolerance
const SLACK = 1e-6;          // float weights and times
const FPS = 200;             // three.js frames: every cue time below is a multiple of 0.01 s, so midpoints are frames
const ATTACK = 0.07, RELEASE = 0.08;  // the defaults

// The line: rest, "aa", a short closure (30 ms, under the attack), "oo", "eh", rest.
// Per cue: Rhubarb shape, Polly value, Azure ID (all the same Oculus viseme), start, end.
const CUES = [
  ['X', 'sil', 0, 0.0, 0.1], ['D', 'a', 2, 0.1, 0.3], ['A', 'p', 21, 0.3, 0.33], ['F', 'u', 7, 0.33, 0.6],
  ['C', 'e', 4, 0.6, 0.8], ['X', 'sil', 0, 0.8, 1.0],
];
// docs/speech.md's tables: Rhubarb's shapes onto the Oculus visemes, and the Oculus visemes as ARKit
// mixes (with the rigs' _L/_R names). Each rig's expected poses below are these restricted to its targets.
const RHUBARB = { A: { PP: 1 }, B: { kk: 0.5, SS: 0.5 }, C: { E: 1 }, D: { aa: 1 }, E: { O: 1 }, F: { U: 1 }, G: { FF: 1 },
  H: { nn: 1 }, X: { sil: 1 } };
const LR = (name, w) => ({ [`${name}_L`]: w, [`${name}_R`]: w });
const ARKIT_MIX = {
  sil: {}, PP: { ...LR('mouthPress', 0.6), mouthRollLower: 0.2, mouthRollUpper: 0.1 },
  FF: { mouthRollLower: 0.7, ...LR('mouthUpperUp', 0.2), jawOpen: 0.05 },
  TH: { jawOpen: 0.15, tongueOut: 0.4, ...LR('mouthLowerDown', 0.15) },
  DD: { jawOpen: 0.2, ...LR('mouthStretch', 0.15), ...LR('mouthLowerDown', 0.1) },
  kk: { jawOpen: 0.3, ...LR('mouthStretch', 0.2) }, CH: { jawOpen: 0.15, mouthFunnel: 0.5, mouthShrugUpper: 0.2 },
  SS: { jawOpen: 0.08, ...LR('mouthStretch', 0.35), ...LR('mouthSmile', 0.15) }, nn: { jawOpen: 0.18, ...LR('mouthStretch', 0.1) },
  RR: { jawOpen: 0.15, mouthFunnel: 0.35, mouthPucker: 0.25 },
  aa: { jawOpen: 0.6, mouthFunnel: 0.1, ...LR('mouthLowerDown', 0.15) },
  E: { jawOpen: 0.35, ...LR('mouthStretch', 0.3), ...LR('mouthSmile', 0.1) },
  I: { jawOpen: 0.2, ...LR('mouthSmile', 0.35), ...LR('mouthStretch', 0.2) },
  O: { jawOpen: 0.4, mouthFunnel: 0.6, mouthPucker: 0.1 }, U: { jawOpen: 0.12, mouthPucker: 0.8, mouthFunnel: 0.3 },
};
const OCULUS15 = Object.keys(ARKIT_MIX);
const restrict = (pose, targets) => Object.fromEntries(Object.entries(pose).filter(([n]) => targets.includes(n)));
// Rhubarb shape -> target weights on a rig: through the ARKit mixes (the targets it has), or onto
// its viseme_* targets (rule 1 of docs/speech.md).
const arkitPoses = (targets) => Object.fromEntries(Object.entries(RHUBARB).map(([shape, mix]) => [shape,
  Object.entries(mix).reduce((pose, [v, w]) => {
    for (const [n, x] of Object.entries(restrict(ARKIT_MIX[v], targets))) pose[n] = (pose[n] ?? 0) + w * x;
    return pose;
  }, {})]));
const visemePoses = () => Object.fromEntries(Object.entries(RHUBARB).map(([shape, mix]) =>
  [shape, Object.fromEntries(Object.entries(mix).map(([v, w]) => [`viseme_${v}`, w]))]));
const closure = (shape) => Object.keys(RHUBARB[shape]).some((v) => v === 'PP' || v === 'FF');

const ICT_TARGETS = ['browInnerUp_L', 'browInnerUp_R', 'eyeBlink_L', 'eyeBlink_R', 'jawOpen', 'mouthFrown_L',
  'mouthFrown_R', 'mouthSmile_L', 'mouthSmile_R', 'noseSneer_L'];
const ICT_POSES = arkitPoses(ICT_TARGETS);  // jawOpen and mouthSmile_L/R of the mixes
// The sample head's ARKit shapes: every OBJ of samples/head/arkit but the neutral.
const HEAD_ARKIT = path.join(HEAD, 'arkit');
const HEAD_ARKIT_TARGETS = existsSync(HEAD_ARKIT) ?
  readdirSync(HEAD_ARKIT).filter((f) => f.endsWith('.obj') && f !== 'neutral.obj').map((f) => f.slice(0, -4)) : [];
const headArkitSkip = HEAD_ARKIT_TARGETS.length ? false : 'samples/head/arkit is absent';
const HEAD_ARKIT_POSES = arkitPoses(HEAD_ARKIT_TARGETS);

// The sample head's action units have no ARKit names: a map puts the visemes on them.
const HEAD_AUS = ['AU12_lip_corner_pull', 'AU20_lip_stretch', 'AU23_lip_tighten', 'AU26_jaw_drop'];
const HEAD_MAP = { oculus: {
  aa: { AU26_jaw_drop: 0.8 }, PP: { AU23_lip_tighten: 1 }, U: { AU23_lip_tighten: 0.4, AU26_jaw_drop: 0.2 },
  E: { AU20_lip_stretch: 0.5, AU26_jaw_drop: 0.4 }, sil: {},
} };
const HEAD_MAP_POSES = Object.fromEntries(['X', 'D', 'A', 'F', 'C'].map((shape) => [shape, HEAD_MAP.oculus[Object.keys(RHUBARB[shape])[0]]]));

let dir, ictArgs, headArgs;
const headArkitArgs = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD_ARKIT];
const figures = {};

before(() => {
  dir = tempDir('morphkit-speech-');
  if (haveIct) {
    const targets = path.join(dir, 'ict');
    mkdirSync(targets);
    for (const t of ICT_TARGETS) symlinkSync(path.join(ICT, `${t}.obj`), path.join(targets, `${t}.obj`));
    ictArgs = [path.join(ICT, 'generic_neutral_mesh.obj'), '--targets-dir', targets];
  }
  if (HEAD_AUS.every((a) => existsSync(path.join(HEAD, 'au', `${a}.obj`))))
    headArgs = [path.join(HEAD, 'neutral.obj'), ...HEAD_AUS.flatMap((a) => ['--target', `${a}=${path.join(HEAD, 'au', `${a}.obj`)}`])];
  writeFileSync(path.join(dir, 'head-map.json'), JSON.stringify(HEAD_MAP));
});
after(() => {
  rmSync(dir, { recursive: true, force: true });
  if (Object.keys(figures).length) console.log('speech figures:', JSON.stringify(figures));
});

const write = (name, text) => { const p = path.join(dir, name); writeFileSync(p, text); return p; };
const f2 = (t) => t.toFixed(2);

// Each format's file, and the cues as the reader will see them (Polly and Azure give starts only:
// their last cue lasts 0.1 s).
const FORMATS = {
  'rhubarb-tsv': () => write('line.tsv', CUES.map((c) => `${f2(c[3])}\t${c[0]}`).join('\n') + `\n${f2(1.0)}\tX\n`),
  'rhubarb-json': () => write('line.json', JSON.stringify({ metadata: { soundFile: 'line.wav', duration: 1.0 },
    mouthCues: CUES.map((c) => ({ start: c[3], end: c[4], value: c[0] })) }, null, 2)),
  'rhubarb-xml': () => write('line.xml', '<?xml version="1.0" encoding="utf-8"?>\n<rhubarbResult>\n  <metadata>\n' +
    '    <soundFile>line.wav</soundFile>\n    <duration>1.00</duration>\n  </metadata>\n  <mouthCues>\n' +
    CUES.map((c) => `    <mouthCue start="${f2(c[3])}" end="${f2(c[4])}">${c[0]}</mouthCue>\n`).join('') +
    '  </mouthCues>\n</rhubarbResult>\n'),
  polly: () => write('line.marks', [{ time: 0, type: 'sentence', start: 0, end: 5, value: 'Hello' },
    ...CUES.flatMap((c, i) => [...(i === 1 ? [{ time: 100, type: 'word', start: 0, end: 5, value: 'Hello' }] : []),
      { time: Math.round(c[3] * 1000), type: 'viseme', value: c[1] }])].map((m) => JSON.stringify(m)).join('\n') + '\n'),
  azure: () => write('line.azure.json', JSON.stringify(CUES.map((c) => ({ AudioOffset: Math.round(c[3] * 1e7), VisemeId: c[2] })))),
};
const cuesOf = (format) => CUES.map((c, i) => ({ shape: c[0], start: c[3],
  end: (format === 'polly' || format === 'azure') && i === CUES.length - 1 ? c[3] + 0.1 : c[4] }));

// Builds the speech file onto a rig; returns the file, the report line's figures and what three.js plays.
function buildSpeech(rigArgs, out, file, ...extra) {
  const glb = path.join(dir, out);
  const r = build(...rigArgs, '--speech', file, ...extra, '-o', glb);
  assertValid(glb);
  const clip = path.basename(file).replace(/\.[^.]*$/, '');
  const m = new RegExp(`speech .* -> clip '${clip}' \\(([\\w-]+), (\\d+) cues -> (\\d+) targets\\): fit hermite, ` +
    `(\\d+) rows -> (\\d+) keys, max error ([\\d.e-]+)`).exec(r.stdout);
  assert.ok(m, `no speech report line in:\n${r.stdout}`);
  const report = { format: m[1], cues: Number(m[2]), targets: Number(m[3]), rows: Number(m[4]), keys: Number(m[5]), maxError: Number(m[6]) };
  assert.ok(report.maxError <= TOL, `reported max error ${report.maxError}`);
  assert.ok(report.keys < report.rows, `${report.rows} rows -> ${report.keys} keys`);
  const three = threeLoad(glb, '--clip', clip, '--fps', String(FPS));
  return { glb, report, r, names: three.meshes[0].targetNames, frames: three.samples[clip] };
}

// The checks of the issue, on what three.js plays. `poses`: Rhubarb shape -> target -> weight;
// `others`: targets another clip layered under the speech drives (not checked at the midpoints).
function checkPlayed(played, cues, poses, key, others = []) {
  const { names, frames } = played;
  const at = (t) => frames[Math.round(t * FPS)];
  let worstMid = 0;
  for (const c of cues) {
    const long = c.end - c.start >= Math.max(ATTACK, RELEASE) || closure(c.shape);
    if (!long) continue;
    const pose = poses[c.shape];
    const w = at((c.start + c.end) / 2);
    names.forEach((n, i) => {
      if (others.includes(n)) return;
      const want = pose[n] ?? 0;
      const err = Math.abs(w[i] - want);
      worstMid = Math.max(worstMid, err);
      assert.ok(err <= TOL + SLACK, `${key}: ${n} is ${w[i]} at the midpoint of ${c.shape} (${c.start}-${c.end} s), mapped ${want}`);
    });
  }
  // Range, and rate: a smoothstep of width w moves at most 1.5 / w per unit of weight per second;
  // the narrowest crossfade is the attack, the release or the shortest closure (its ramps are cut
  // to its length); the largest weight step is the largest difference between two poses.
  const narrowest = Math.min(ATTACK, RELEASE, ...cues.filter((c) => closure(c.shape)).map((c) => c.end - c.start));
  const used = [...new Set(cues.map((c) => poses[c.shape]))];
  let maxStep = 0;
  for (const a of [{}, ...used]) for (const b of used)  // {}: the rest before and after the line
    for (const n of names) maxStep = Math.max(maxStep, Math.abs((a[n] ?? 0) - (b[n] ?? 0)));
  const bound = 1.5 * maxStep / narrowest;
  let fastest = 0;
  frames.forEach((w, k) => w.forEach((v, i) => {
    assert.ok(v >= -TOL - SLACK && v <= 1 + TOL + SLACK, `${key}: ${names[i]} plays ${v} at ${k / FPS} s`);
    if (k > 0 && !others.includes(names[i])) fastest = Math.max(fastest, Math.abs(v - frames[k - 1][i]) * FPS);
  }));
  // Between two frames the fitted curve may also take up the tolerance at each end.
  assert.ok(fastest <= bound + 2 * TOL * FPS, `${key}: a weight changes at ${fastest}/s, the crossfades allow ${bound}/s`);
  figures[key] = { midpointError: worstMid, fastest: Number(fastest.toFixed(2)), bound: Number(bound.toFixed(2)) };
}

for (const format of Object.keys(FORMATS)) {
  test(`${format} -> a clip on the ICT rig: mapped weights at cue midpoints, range and rate bounded in three.js`, { skip: ictSkip }, () => {
    const played = buildSpeech(ictArgs, `ict-${format}.glb`, FORMATS[format]());
    assert.equal(played.report.format, format);  // found by content
    assert.equal(played.report.cues, CUES.length);
    assert.equal(played.report.targets, 3);      // jawOpen, mouthSmile_L, mouthSmile_R
    assert.match(played.r.stderr, /ARKit targets of the built-in viseme mixes are not in the rig/);
    checkPlayed(played, cuesOf(format), ICT_POSES, `ict-${format}`);
  });

  test(`${format} -> a clip on the sample head's action units through a speech map`, { skip: headArgs ? false : 'the sample head is incomplete' }, () => {
    const played = buildSpeech(headArgs, `head-${format}.glb`, FORMATS[format](),
      '--speech-map', path.join(dir, 'head-map.json'), '--speech-format', format);
    assert.equal(played.report.targets, 3);      // AU20, AU23, AU26 (the map leaves AU12 alone)
    checkPlayed(played, cuesOf(format), HEAD_MAP_POSES, `head-${format}`);
  });

  // (Its own viseme targets, made with --add-visemes, are played by the talking sample's test below.)
  test(`${format} -> a clip on the sample head's ARKit shapes through the full built-in mixes`, { skip: headArkitSkip }, () => {
    const played = buildSpeech(headArkitArgs, `head-arkit-${format}.glb`, FORMATS[format]());
    assert.equal(played.report.format, format);
    const driven = new Set(CUES.flatMap((c) => Object.keys(HEAD_ARKIT_POSES[c[0]])));
    assert.equal(played.report.targets, driven.size);  // every ARKit name of the cues' mixes is on the head
    assert.doesNotMatch(played.r.stderr, /not in the rig/);
    checkPlayed(played, cuesOf(format), HEAD_ARKIT_POSES, `head-arkit-${format}`);
  });
}

// Azure blend-shape frames: 60 fps, jawOpen, the smiles and the left blink known curves (by Azure's
// order, tools/js/arkit.mjs); the frames drive the ARKit targets, on the ICT rig and the sample head.
const AZURE_CURVES = { jawOpen: (k) => 0.5 + 0.4 * Math.sin(k / 9), mouthSmileLeft: (k) => 0.3 + 0.2 * Math.cos(k / 13),
  mouthSmileRight: (k) => 0.3 + 0.2 * Math.cos(k / 13), eyeBlinkLeft: (k) => 0.5 - 0.5 * Math.cos(k / 7) };
// eyeBlinkLeft -> eyeBlink_L; jawLeft and mouthLeft are whole ARKit names (the side is the shape).
const rigName = (azure) => /^(jaw|mouth)(Left|Right)$/.test(azure) ? azure : azure.replace(/Left$/, '_L').replace(/Right$/, '_R');
for (const [rig, rigArgs, skip] of [['the ICT rig', () => ictArgs, ictSkip], ['the sample head', () => headArkitArgs, headArkitSkip]]) {
  test(`Azure blend-shape frames drive the ARKit targets of ${rig} directly, within the tolerance at every frame`, { skip }, () => {
    const frame = (k) => AZURE.map((n, i) => AZURE_CURVES[n] ? AZURE_CURVES[n](k) : i >= 52 ? 0.2 : 0);
    const events = [];
    for (let chunk = 0; chunk < 4; chunk++) {
      const first = chunk * 30;
      const shapes = Array.from({ length: 30 }, (_, j) => frame(first + j).map((v) => Number(v.toFixed(6))));
      events.push({ AudioOffset: Math.round(first / 60 * 1e7), VisemeId: chunk ? 2 : 0,
        Animation: JSON.stringify({ FrameIndex: first, BlendShapes: shapes }) });
    }
    events.push({ AudioOffset: 2 * 1e7, VisemeId: 0, Animation: '' });
    const file = write('frames.azure.json', JSON.stringify(events));
    const key = rig === 'the ICT rig' ? 'ict' : 'head';
    const glb = path.join(dir, `${key}-frames.glb`);
    const r = build(...rigArgs(), '--speech', file, '-o', glb);
    assertValid(glb);
    assert.match(r.stderr, /headRoll, leftEyeRoll, rightEyeRoll ignored/);
    assert.equal((r.stderr.match(/headRoll/g) ?? []).length, 1, 'one warning for the rolls');
    const three = threeLoad(glb, '--clip', 'frames.azure', '--fps', '60');
    const names = three.meshes[0].targetNames;
    let worst = 0;
    three.samples['frames.azure'].forEach((w, k) => {
      for (const [n, f] of Object.entries(AZURE_CURVES)) worst = Math.max(worst, Math.abs(w[names.indexOf(rigName(n))] - f(k)));
    });
    assert.ok(worst <= TOL + 1e-5, `three.js off by ${worst}`);
    figures[`${key}-azure-frames`] = { error: worst };
  });
}

test('bad speech files exit 3 naming the file and line or pointer, and write nothing', { skip: ictSkip }, () => {
  const cases = [
    ['bad.tsv', '0.00\tX\n0.10\tD\n0.20\tZ\n0.30\tX\n', /bad\.tsv:3: unknown rhubarb viseme 'Z'/],
    ['back.tsv', '0.00\tX\n0.20\tD\n0.10\tC\n0.30\tX\n', /back\.tsv:3: .*times go backwards/],
    ['none.marks', '{"time":0,"type":"word","value":"Hi"}\n', /none\.marks:1: no viseme events/],
    ['q.marks', '{"time":0,"type":"viseme","value":"p"}\n{"time":50,"type":"viseme","value":"Q"}\n', /q\.marks:2: unknown polly viseme 'Q'/],
    ['id.json', '[{"AudioOffset": 0, "VisemeId": 22}]', /id\.json: \/0: unknown azure viseme '22'/],
    ['short.json', JSON.stringify([{ AudioOffset: 0, VisemeId: 0, Animation: JSON.stringify({ FrameIndex: 0, BlendShapes: [[0.1, 0.2]] }) }]),
      /short\.json: \/0\/Animation\/BlendShapes\/0: frame 0 has 2 values, not 55/],
  ];
  for (const [name, text, message] of cases) {
    const out = path.join(dir, `${name}.glb`);
    const r = morphkit('build', ...ictArgs, '--speech', write(name, text), '-o', out);
    assert.equal(r.code, 3, `${name}: exit ${r.code}\n${r.stderr}`);
    assert.match(r.stderr, message);
    assert.ok(!existsSync(out), `${name}: an output was written`);
  }
  // A file that drives no target: visemes onto a rig with neither viseme nor ARKit mouth targets.
  const out = path.join(dir, 'nothing.glb');
  const r = morphkit('build', path.join(ICT, 'generic_neutral_mesh.obj'), '--target', `eyeBlink_L=${path.join(ICT, 'eyeBlink_L.obj')}`,
    '--speech', FORMATS['rhubarb-tsv'](), '-o', out);
  assert.equal(r.code, 3, r.stderr);
  assert.match(r.stderr, /line\.tsv:1: the speech drives no target/);
  assert.ok(!existsSync(out));
  // A map naming a target the rig lacks: a warning, an error with --strict.
  const map = write('typo-map.json', JSON.stringify({ rhubarb: { D: { jawOpn: 0.6 } } }));
  const lax = morphkit('build', ...ictArgs, '--speech', FORMATS['rhubarb-tsv'](), '--speech-map', map, '-o', path.join(dir, 'typo.glb'));
  assert.equal(lax.code, 0, lax.stderr);
  assert.match(lax.stderr, /typo-map\.json: \/rhubarb\/D: target 'jawOpn' is not in the rig/);
  const strictOut = path.join(dir, 'typo-strict.glb');
  const strict = morphkit('build', ...ictArgs, '--speech', FORMATS['rhubarb-tsv'](), '--speech-map', map, '--strict', '-o', strictOut);
  assert.equal(strict.code, 3, strict.stderr);
  assert.match(strict.stderr, /typo-map\.json: --strict: \/rhubarb\/D: target 'jawOpn'/);
  assert.ok(!existsSync(strictOut));
});

test('a timeline speech clip over a blink clip: speech on the mouth, the blink on the eyes, in one clip', { skip: ictSkip }, () => {
  FORMATS['rhubarb-tsv']();
  const timeline = write('talk.timeline.json', JSON.stringify({ fps: 30, clips: [
    { name: 'blink', interpolation: 'linear', keys: [{ frame: 0, weights: {} }, { frame: 15, weights: { eyeBlink_L: 1, jawOpen: 0.9 } },
      { frame: 30, weights: {} }] },
    { name: 'talk', speech: 'line.tsv', over: 'blink' },
  ] }));
  const glb = path.join(dir, 'talk.glb');
  build(...ictArgs, '--timeline', timeline, '-o', glb);
  assertValid(glb);
  const three = threeLoad(glb, '--clip', 'talk', '--fps', String(FPS));
  const names = three.meshes[0].targetNames;
  const w = three.samples.talk[Math.round(0.2 * FPS)];  // D's midpoint; the blink is at 0.4 of its way up
  assert.ok(Math.abs(w[names.indexOf('eyeBlink_L')] - 0.4) <= TOL + SLACK, `eyeBlink_L ${w[names.indexOf('eyeBlink_L')]}`);
  assert.ok(Math.abs(w[names.indexOf('jawOpen')] - 0.6) <= TOL + SLACK, `jawOpen ${w[names.indexOf('jawOpen')]} (speech wins)`);
  const e = three.samples.talk[Math.round(0.5 * FPS)];  // the blink's peak, during F
  assert.ok(Math.abs(e[names.indexOf('eyeBlink_L')] - 1) <= TOL + SLACK);
});

// --- combine and --add-visemes (docs/rig.md, docs/speech.md) -------------------------------------

const ICT_MIX = Object.fromEntries(OCULUS15.map((v) => [v, restrict(ARKIT_MIX[v], ICT_TARGETS)]));

// Per target name, per primitive: its POSITION and NORMAL deltas as stored (float).
async function targetDeltas(glb) {
  const g = await readCompactGlb(glb);
  const mesh = g.json.meshes[0];
  const names = mesh.extras.targetNames;
  const out = {};
  names.forEach((n, t) => {
    out[n] = mesh.primitives.map((p) => ({ pos: readAccessor(g, p.targets[t].POSITION),
      nrm: p.targets[t].NORMAL === undefined ? null : readAccessor(g, p.targets[t].NORMAL) }));
  });
  return { deltas: out, extras: mesh.extras };
}

// Per viseme target, the largest displacement (in the rig's units) of the vertices `inRegion(x, y, z)`
// accepts (neutral positions) and of all the others.
async function visemeDisplacement(glb, deltas, inRegion) {
  const g = await readCompactGlb(glb);
  const neutral = g.json.meshes[0].primitives.map((p) => readAccessor(g, p.attributes.POSITION));
  const out = {};
  for (const v of OCULUS15) {
    const name = `viseme_${v}`;
    let inside = 0, outside = 0;
    deltas[name].forEach((prim, p) => {
      for (let i = 0; i < prim.pos.length; i += 3) {
        const d = Math.hypot(prim.pos[i], prim.pos[i + 1], prim.pos[i + 2]);
        if (inRegion(neutral[p][i], neutral[p][i + 1], neutral[p][i + 2])) inside = Math.max(inside, d);
        else outside = Math.max(outside, d);
      }
    });
    out[name] = { inside, outside };
  }
  return out;
}

// Each stored float equals the mix summed in double and rounded once to float.
function assertExactMix(deltas, name, mix) {
  let compared = 0;
  deltas[name].forEach((prim, p) => {
    for (const key of ['pos', 'nrm']) {
      if (!prim[key]) continue;
      for (let i = 0; i < prim[key].length; i++) {
        let sum = 0;
        for (const [src, w] of Object.entries(mix)) sum += w * deltas[src][p][key][i];
        assert.equal(prim[key][i], Math.fround(sum), `${name} ${key} primitive ${p} component ${i}`);
        compared++;
      }
    }
  });
  return compared;
}

test('combine: deltas are the weighted sum exactly (float); --add-visemes oculus moves the mouth for each viseme the rig can make',
  { skip: ictSkip }, async () => {
    const glb = path.join(dir, 'ict-visemes.glb');
    const r = build(...ictArgs, '--combine', 'mix=0.6*jawOpen+0.25*mouthSmile_L+-0.1*eyeBlink_L', '--add-visemes', 'oculus',
      '--sparse', 'never', '-o', glb);
    assertValid(glb);
    assert.match(r.stdout, /rig: combine mix = 0\.6\*jawOpen \+ 0\.25\*mouthSmile_L \+ -0\.1\*eyeBlink_L/);
    assert.match(r.stderr, /viseme_PP\): the rig has no mouthPressLeft/);
    const { deltas, extras } = await targetDeltas(glb);
    const compared = assertExactMix(deltas, 'mix', { jawOpen: 0.6, mouthSmile_L: 0.25, eyeBlink_L: -0.1 });
    assert.ok(compared > 26719 * 3, `${compared} components compared`);
    assert.deepEqual(extras.derivedTargets.mix, { op: 'combine', from: ['jawOpen', 'mouthSmile_L', 'eyeBlink_L'],
      detail: '0.6*jawOpen + 0.25*mouthSmile_L + -0.1*eyeBlink_L' });
    // The 15 visemes: each the documented mix of what the rig has, exactly; its displacement measured.
    const displacement = {};
    const moved = await visemeDisplacement(glb, deltas, () => true);
    for (const v of OCULUS15) {
      const name = `viseme_${v}`;
      assert.ok(deltas[name], `no ${name}`);
      assertExactMix(deltas, name, ICT_MIX[v]);
      assert.equal(extras.derivedTargets[name].op, 'combine');
      const max = moved[name].inside;
      displacement[name] = Number(max.toPrecision(4));
      if (Object.keys(ICT_MIX[v]).length) assert.ok(max > 0.01, `${name} moves ${max}`);
      else assert.equal(max, 0, `${name}: the ICT subset has none of its shapes`);
    }
    console.log('viseme max displacement on the ICT rig (cm):', JSON.stringify(displacement));
    // A viseme clip then drives the rig's own viseme targets (rule (a) of docs/speech.md).
    const talk = path.join(dir, 'ict-talk-visemes.glb');
    const t = build(...ictArgs, '--add-visemes', 'oculus', '--speech', FORMATS['rhubarb-tsv'](), '-o', talk);
    assertValid(talk);
    assert.match(t.stdout, /speech .* -> clip 'line' \(rhubarb-tsv, 6 cues -> 5 targets\)/);  // viseme_sil, aa, PP, U, E
    // --write-rig holds the combines, the recipe and the speech options; --rig builds the same file.
    const rigFile = path.join(dir, 'talk.rig.json'), again = path.join(dir, 'ict-talk-visemes-rig.glb');
    build(...ictArgs, '--combine', 'mix=0.5*jawOpen+mouthSmile_L', '--add-visemes', 'oculus', '--speech', FORMATS['rhubarb-tsv'](),
      '--speech-attack', '0.05', '--name', 'face', '-o', talk, '--write-rig', rigFile);
    build('--rig', rigFile, '-o', again);
    assert.ok(readFileSync(talk).equals(readFileSync(again)), '--rig of the written rig file gives other bytes');
  });

test('targets --combine and --add-visemes on an existing file: the same exact sums, recorded in derivedTargets', { skip: ictSkip }, async () => {
  const plain = path.join(dir, 'ict-plain.glb');
  build(...ictArgs, '--sparse', 'never', '-o', plain);
  const edited = path.join(dir, 'ict-edited.glb');
  const r = morphkit('targets', plain, '--combine', 'wide=0.5*mouthSmile_L+0.5*mouthSmile_R', '--add-visemes', 'oculus', '-o', edited);
  assert.equal(r.code, 0, r.stderr);
  assertValid(edited);
  const { deltas, extras } = await targetDeltas(edited);
  assertExactMix(deltas, 'wide', { mouthSmile_L: 0.5, mouthSmile_R: 0.5 });
  for (const v of OCULUS15) assertExactMix(deltas, `viseme_${v}`, ICT_MIX[v]);
  assert.equal(extras.derivedTargets.viseme_aa.detail, '0.6*jawOpen');
  const bad = morphkit('targets', plain, '--combine', 'x=0.5*nope', '-o', path.join(dir, 'bad-edit.glb'));
  assert.equal(bad.code, 2, bad.stderr);
  assert.match(bad.stderr, /no target named 'nope'/);
});

test('--add-visemes oculus on the sample head: the 15 visemes are the documented mixes exactly, each but sil moves the mouth and only it',
  { skip: headArkitSkip }, async () => {
    const glb = path.join(dir, 'head-visemes.glb');
    const r = build(...headArkitArgs, '--add-visemes', 'oculus', '--sparse', 'never', '-o', glb);
    assertValid(glb);
    assert.doesNotMatch(r.stderr, /the rig has no/);  // every ARKit name of the recipe is on the head
    const { deltas } = await targetDeltas(glb);
    for (const v of OCULUS15) assertExactMix(deltas, `viseme_${v}`, restrict(ARKIT_MIX[v], HEAD_ARKIT_TARGETS));
    // The mouth region: below the nose's base (y < -0.03 m; the mouth slit is at -0.0615, the eyes at +0.0045).
    const moved = await visemeDisplacement(glb, deltas, (x, y) => y < -0.03);
    const mm = {};
    for (const [name, { inside, outside }] of Object.entries(moved)) {
      mm[name] = Number((inside * 1000).toFixed(2));
      assert.equal(outside, 0, `${name} moves a vertex above the mouth region by ${outside} m`);
      if (name === 'viseme_sil') assert.equal(inside, 0, 'viseme_sil is the rest pose');
      else assert.ok(inside > 0.001, `${name} moves the mouth region by ${inside} m only`);
    }
    console.log('viseme max displacement of the mouth region on the sample head (mm):', JSON.stringify(mm));
  });

// --- the committed talking sample (tools/demo.sh, README) ------------------------------------------

const SPEECH = path.join(ROOT, 'samples', 'speech');
const TALK_RIG = path.join(ROOT, 'samples', 'rigs', 'talk.rig.json');
const talkSkip = existsSync(TALK_RIG) && !headArkitSkip ? false : 'samples/rigs/talk.rig.json or samples/head/arkit is absent';

// Rhubarb TSV as docs/speech.md reads it: each line starts a cue lasting until the next; the last marks the end.
function rhubarbCues(text) {
  const rows = text.trim().split('\n').map((l) => l.split('\t')).map(([t, shape]) => ({ t: Number(t), shape }));
  return rows.slice(0, -1).map((r, i) => ({ shape: r.shape, start: r.t, end: rows[i + 1].t }));
}

test('samples/speech/make_azure.mjs writes the committed hello.azure.json, byte for byte', { skip: talkSkip }, () => {
  const again = path.join(dir, 'hello.azure.json');
  const r = spawnSync(process.execPath, [path.join(SPEECH, 'make_azure.mjs'), again], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.ok(readFileSync(again).equals(readFileSync(path.join(SPEECH, 'hello.azure.json'))), 'run node samples/speech/make_azure.mjs');
});

test('the talking sample (samples/rigs/talk.rig.json): the Rhubarb clip plays the viseme targets, the Azure clip its frames', { skip: talkSkip }, () => {
  // The rig lists every ARKit shape of samples/head/arkit (a new headgen shape must be added to it).
  const rig = JSON.parse(readFileSync(TALK_RIG, 'utf8'));
  assert.deepEqual(rig.targets.map((t) => path.basename(t, '.obj')).sort(), [...HEAD_ARKIT_TARGETS].sort());
  const glb = path.join(dir, 'talk.glb');
  const r = build('--rig', TALK_RIG, '-o', glb);
  assertValid(glb);
  const cues = rhubarbCues(readFileSync(path.join(SPEECH, 'hello.tsv'), 'utf8'));
  assert.ok(cues.length >= 20 && new Set(cues.map((c) => c.shape)).size === 9, 'hello.tsv uses all nine Rhubarb shapes');
  assert.match(r.stdout, new RegExp(`clip 'hello' \\(rhubarb-tsv, ${cues.length} cues -> \\d+ targets\\)`));
  const three = threeLoad(glb, '--clip', 'hello', '--fps', String(FPS));
  const names = three.meshes[0].targetNames;
  checkPlayed({ names, frames: three.samples.hello }, cues, visemePoses(), 'talk-hello', ['eyeBlink_L', 'eyeBlink_R']);
  // hello-azure: at each 60 fps frame every ARKit target the head has is at the frame's value.
  const events = JSON.parse(readFileSync(path.join(SPEECH, 'hello.azure.json'), 'utf8'));
  const frames = events.filter((e) => e.Animation).flatMap((e) => JSON.parse(e.Animation).BlendShapes);
  const played = threeLoad(glb, '--clip', 'hello-azure', '--fps', '60').samples['hello-azure'];
  let worst = 0, compared = 0;
  frames.forEach((f, k) => AZURE.slice(0, 52).forEach((n, i) => {
    const t = names.indexOf(rigName(n));
    if (t < 0 || !played[k]) return;
    worst = Math.max(worst, Math.abs(played[k][t] - f[i]));
    compared++;
  }));
  assert.ok(compared >= frames.length * HEAD_ARKIT_TARGETS.length, `${compared} weights compared`);
  assert.ok(worst <= TOL + 1e-5, `hello-azure off by ${worst}`);
  figures['talk-hello-azure'] = { frames: frames.length, error: worst };
});
