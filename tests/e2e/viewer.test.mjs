// The browser viewer (tools/viewer) in real headless Chromium (Debian's chromium through
// playwright-core): drag and drop, sliders, pixels, clips against an independent glTF sampler
// and `morphkit sample`, error panel, the ICT rig, Babylon.js on the same file, `morphkit view`.
// Pages are served on 127.0.0.1 by tools/viewer/serve.mjs and closed when the tests end.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import path from 'node:path';
import { ROOT, BIN, HEAD, ICT, ictSkip, build, morphkit, tempDir, assertValid, sampleByTarget } from './lib.mjs';
import { startServer } from '../../tools/viewer/serve.mjs';
import { launch, waitLoaded } from '../../tools/viewer/browser.mjs';
import { readGlb, writeGlb, addWeightClip, sampleWeights } from '../../tools/viewer/glb.mjs';

const EKMAN = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const headSkip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : `skipped: ${HEAD} is absent (samples/head not generated yet)`;
const help = morphkit('build', '--help').stdout ?? '';
const haveFrames = /--frames/.test(help);
const haveTimeline = /--timeline/.test(help);
const CURVES = path.join(ROOT, 'samples/timelines/curves.json');
// Subcommands the CLI lists (an unknown one with --help would print the top-level help).
const commands = (morphkit('--help').stdout ?? '').split('\n').map((l) => /^  (\w+)\s/.exec(l)?.[1]).filter(Boolean);
const haveSample = commands.includes('sample');
const haveView = commands.includes('view');

const dir = tempDir('morphkit-viewer-');
const files = {};   // name -> path inside `dir`, all served under /model/NAME
let srv, browser, page;
const pageErrors = [];

function targetNamesOf(file) {
  return readGlb(file).json.meshes[0].extras?.targetNames ?? [];
}

before(async () => {
  // Fail loudly without Chromium: tools/setup.sh installs it.
  if (!headSkip) {
    files.head = path.join(dir, 'head.glb');
    build(path.join(HEAD, 'neutral.obj'), ...EKMAN.flatMap((e) => ['--target', `${e}=${path.join(HEAD, `${e}.obj`)}`]),
          ...(haveFrames ? ['--frames', '24', '--interpolation', 'hermite'] : []), '-o', files.head);
    // The clips to check: the sample timeline with every curve kind (step, linear, catmull-rom,
    // cubic, hermite) when the CLI takes --timeline, plus two clips written by the test itself
    // (LINEAR, and CUBICSPLINE with non-zero tangents), so playback is checked whatever the CLI has.
    let base = files.head;
    if (haveTimeline && existsSync(CURVES)) {
      base = path.join(dir, 'curves.glb');
      build(path.join(HEAD, 'neutral.obj'), ...EKMAN.flatMap((e) => ['--target', `${e}=${path.join(HEAD, `${e}.obj`)}`]),
            '--timeline', CURVES, '-o', base);
    }
    const glb = readGlb(base);
    const n = EKMAN.length;
    const ramp = (f) => Array.from({ length: n }, (_, j) => f(j));
    addWeightClip(glb, { name: 'viewer_linear', interpolation: 'LINEAR', curve: 'linear', fps: 24, keys: [
      { t: 0, w: ramp(() => 0) }, { t: 0.5, w: ramp((j) => (j + 1) / n) }, { t: 1.25, w: ramp((j) => (j % 2) * 0.3) }] });
    addWeightClip(glb, { name: 'viewer_cubic', interpolation: 'CUBICSPLINE', curve: 'cubic', fps: 30, keys: [
      { t: 0, w: ramp(() => 0), b: ramp((j) => 0.5 + j * 0.1) },
      { t: 0.7, w: ramp((j) => 1 - j / n), a: ramp(() => -0.4), b: ramp(() => 0.8) },
      { t: 1.5, w: ramp(() => 0.25), a: ramp((j) => j * 0.2) }] });
    files.animated = path.join(dir, 'animated.glb');
    writeGlb(files.animated, glb);
    // Corrupt inputs: garbage bytes, a truncated GLB, a GLB whose JSON is not JSON.
    files.garbage = path.join(dir, 'garbage.glb');
    writeFileSync(files.garbage, Buffer.from('this is not a glTF file at all\n'.repeat(40)));
    files.truncated = path.join(dir, 'truncated.glb');
    writeFileSync(files.truncated, readFileSync(files.head).subarray(0, 4000));
    files.badjson = path.join(dir, 'badjson.glb');
    const b = Buffer.from(readFileSync(files.head));
    b.write('{"asset": {"version": "2.0"', 20, 'utf8'); // clobbers the start of the JSON chunk
    writeFileSync(files.badjson, b);
  }
  // The server serves only the files it is given: model(name) adds each one (srv.addModel).
  srv = await startServer({ port: 0 });
  browser = await launch({ width: 1100, height: 800 });
  page = browser.page;
  page.on('pageerror', (e) => pageErrors.push(String(e?.stack ?? e)));
});

after(async () => {
  await browser?.close();
  await srv?.close();
  rmSync(dir, { recursive: true, force: true });
});

const model = (name) => srv.addModel(files[name]);  // -> '/model/NAME'

// Opens the viewer (fresh page state) and, with `src`, waits for that load.
async function openViewer(src) {
  await page.goto(`${srv.url}tools/viewer/index.html${src ? `?src=${encodeURIComponent(src)}` : ''}`);
  await page.waitForFunction(() => !!window.morphkitViewer);
  if (src) return waitLoaded(page, 1);
  return null;
}

// A synthetic drop: the page fetches the bytes, wraps them in a File inside a DataTransfer and
// dispatches dragenter/dragover/drop on the canvas, as a user's drag from the desktop does.
async function dropFile(url, name) {
  const before = await page.evaluate(() => window.morphkitViewer.loadCount);
  await page.evaluate(async ({ url, name }) => {
    const bytes = await (await fetch(url)).arrayBuffer();
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], name, { type: 'model/gltf-binary' }));
    const target = document.getElementById('canvas');
    for (const type of ['dragenter', 'dragover', 'drop'])
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, { url, name });
  return waitLoaded(page, before + 1);
}

// Pixels of the face region (top 60% of the model's projected box), kept in the page.
async function snapshot(key) {
  return page.evaluate((key) => {
    const v = window.morphkitViewer;
    v.renderNow();
    const c = v.canvas;
    const [x0, y0, x1, y1] = v.screenBounds();
    const rx = Math.floor(x0 * c.width), ry = Math.floor(y0 * c.height);
    const rw = Math.max(1, Math.floor((x1 - x0) * c.width)), rh = Math.max(1, Math.floor((y1 - y0) * 0.6 * c.height));
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    (window.__snaps ??= {})[key] = ctx.getImageData(rx, ry, rw, rh).data;
    return { region: [rx, ry, rw, rh], canvas: [c.width, c.height] };
  }, key);
}
async function compare(a, b) {
  return page.evaluate(([a, b]) => {
    const p = window.__snaps[a], q = window.__snaps[b];
    let sum = 0, changed = 0, max = 0;
    for (let i = 0; i < p.length; i += 4) {
      const d = Math.max(Math.abs(p[i] - q[i]), Math.abs(p[i + 1] - q[i + 1]), Math.abs(p[i + 2] - q[i + 2]));
      sum += d; if (d > 8) changed++; if (d > max) max = d;
    }
    const n = p.length / 4;
    return { meanAbs: sum / n, changedFraction: changed / n, maxAbs: max };
  }, [a, b]);
}

test('1. dropping the sample .glb: one slider per target, named as the file\'s targetNames', { skip: headSkip }, async () => {
  await openViewer();
  const r = await dropFile(model('head'), 'head.glb');
  assert.equal(r.status, 'loaded', `load failed: ${r.error}`);
  const expected = targetNamesOf(files.head);
  assert.deepEqual(expected, EKMAN);
  const sliders = await page.evaluate(() => window.morphkitViewer.sliderNames());
  assert.deepEqual(sliders, expected);
  const labels = await page.$$eval('#sliders label', (ls) => ls.map((l) => l.textContent));
  assert.deepEqual(labels, expected);
  assert.equal(await page.locator('#sliders input[type=range]').count(), expected.length);
  assert.equal(await page.isVisible('#filter'), false, 'the filter box is for 50+ targets');
  assert.deepEqual(pageErrors, []);
});

test('with 50+ targets a filter box narrows the sliders', { skip: headSkip }, async () => {
  // 54 targets: the sample's six accessors reused nine times, with their own names.
  const glb = readGlb(files.head);
  const names = Array.from({ length: 54 }, (_, i) => `t${String(i).padStart(2, '0')}_${EKMAN[i % 6]}`);
  for (const prim of glb.json.meshes[0].primitives) prim.targets = names.map((_, i) => prim.targets[i % 6]);
  glb.json.meshes[0].extras.targetNames = names;
  delete glb.json.meshes[0].weights;
  delete glb.json.animations;
  files.many = path.join(dir, 'many.glb');
  writeGlb(files.many, glb);
  const r = await openViewer(model('many'));
  assert.equal(r.status, 'loaded', r.error);
  assert.equal(await page.isVisible('#filter'), true);
  await page.fill('#filter', 'happi');
  const shown = await page.$$eval('#sliders .slider', (rows) => rows.filter((x) => !x.hidden).map((x) => x.dataset.name));
  assert.deepEqual(shown, names.filter((n) => n.includes('happi')));
  assert.deepEqual(pageErrors, []);
});

test('2. "happiness" slider at 1 changes the face; back to 0 restores it', { skip: headSkip }, async () => {
  await openViewer(model('head'));
  const region = await snapshot('neutral');
  // Drive the real <input type=range> as a user would (fill sets the value and fires input).
  const slider = page.locator('#sliders input[data-target="happiness"]');
  await slider.fill('1');
  assert.equal((await page.evaluate(() => window.morphkitViewer.namedInfluences())).happiness, 1);
  await snapshot('happy');
  const d1 = await compare('neutral', 'happy');
  console.log(`# happiness=1 vs neutral, face region ${JSON.stringify(region.region)} of ${region.canvas}: ` +
              `mean |diff| ${d1.meanAbs.toFixed(3)}, changed ${(d1.changedFraction * 100).toFixed(2)}%, max ${d1.maxAbs}`);
  assert.ok(d1.changedFraction > 0.01 && d1.meanAbs > 0.3, `face barely changed: ${JSON.stringify(d1)}`);
  await slider.fill('0');
  await snapshot('back');
  const d0 = await compare('neutral', 'back');
  console.log(`# happiness back to 0 vs neutral: mean |diff| ${d0.meanAbs.toFixed(4)}, max ${d0.maxAbs}`);
  assert.ok(d0.maxAbs <= 2, `not restored: ${JSON.stringify(d0)}`);
  // Reset clears every weight.
  await slider.fill('0.7');
  await page.click('#reset');
  assert.ok(Object.values(await page.evaluate(() => window.morphkitViewer.namedInfluences())).every((w) => w === 0));
  assert.deepEqual(pageErrors, []);
});

test('3. seeking a clip to frame k gives the glTF sampler\'s weights (and morphkit sample\'s)', { skip: headSkip }, async () => {
  await openViewer(model('animated'));
  const clips = await page.evaluate(() => window.morphkitViewer.clips);
  const glb = readGlb(files.animated);
  const expected = sampleWeights(glb);
  assert.deepEqual(clips.map((c) => c.name), expected.map((c) => c.name));
  // The clip's interpolation is shown: sampler mode and extras.curve.
  await page.selectOption('#clip', { label: 'viewer_cubic' });
  assert.match(await page.textContent('#clip-info'), /CUBICSPLINE, curve cubic/);
  assert.match(await page.textContent('#clip-info'), /at 30 fps/);

  let worst = 0;
  const check = (label, got, want) => {
    assert.equal(got.length, want.length, `${label}: ${got.length} weights, expected ${want.length}`);
    got.forEach((w, i) => {
      const e = Math.abs(w - want[i]);
      worst = Math.max(worst, e);
      assert.ok(e <= 1e-4, `${label}: weight ${i} is ${w}, expected ${want[i]}`);
    });
  };
  for (const clip of expected) {
    // Play first (it must run), then seek every frame and read the mesh's morphTargetInfluences.
    await page.evaluate((name) => window.morphkitViewer.play(name), clip.name);
    await page.waitForTimeout(150);
    const frames = clip.rows.map((_, k) => k);
    const got = await page.evaluate(({ name, frames }) => frames.map((k) => {
      window.morphkitViewer.seek(name, k);
      return window.morphkitViewer.influences();
    }), { name: clip.name, frames });
    got.forEach((row, k) => check(`${clip.name} frame ${k}`, row, clip.rows[k]));
    // The scrub bar and the frame label follow a seek.
    const k = Math.floor(frames.length / 2);
    await page.evaluate(({ name, k }) => window.morphkitViewer.seek(name, k), { name: clip.name, k });
    assert.equal(await page.inputValue('#scrub'), String(k));
    assert.match(await page.textContent('#frame'), new RegExp(`^frame ${k} / ${frames.length - 1}`));
  }
  console.log(`# clips ${expected.map((c) => `${c.name} (${c.mode}, ${c.rows.length} frames)`).join(', ')}: ` +
              `max |three.js - glTF sampler| ${worst.toExponential(2)}`);

  if (haveFrames) {
    // head.glb was built with --frames 24 --interpolation hermite: clip j goes 0 -> 1 on target j,
    // w = 3s^2 - 2s^3 with s = k/24; the viewer must show exactly that.
    await openViewer(model('head'));
    const seed = sampleWeights(readGlb(files.head));
    assert.deepEqual(seed.map((c) => c.name), EKMAN);
    for (const clip of seed) {
      const viewer = await page.evaluate(({ name, n }) => Array.from({ length: n }, (_, k) =>
        (window.morphkitViewer.seek(name, k), window.morphkitViewer.influences())), { name: clip.name, n: clip.rows.length });
      assert.equal(clip.rows.length, 25);
      viewer.forEach((row, k) => check(`${clip.name} frame ${k} (viewer)`, row, clip.rows[k]));
      const j = EKMAN.indexOf(clip.name);
      clip.rows.forEach((row, k) => {
        const s = k / (clip.rows.length - 1);
        assert.ok(Math.abs(row[j] - (3 * s * s - 2 * s * s * s)) <= 1e-4, `${clip.name} frame ${k}: hermite formula`);
      });
    }
  }
  if (haveSample) {
    const r = morphkit('sample', files.animated, '--format', 'json');
    assert.equal(r.code, 0, r.stderr);
    const rep = JSON.parse(r.stdout);
    await openViewer(model('animated'));
    let sworst = 0, sampled = 0;
    for (const sc of rep.clips ?? []) {
      // { name, fps, duration, targets: [names], times: [s], weights: [[w per target] per frame] }
      const rows = sc.weights, names = sc.targets;
      assert.ok(Array.isArray(rows) && Array.isArray(names), `unexpected morphkit sample JSON: ${Object.keys(sc)}`);
      const got = await page.evaluate(({ name, n }) => Array.from({ length: n }, (_, k) =>
        (window.morphkitViewer.seek(name, k), window.morphkitViewer.namedInfluences())), { name: sc.name, n: rows.length });
      assert.equal(got.length, clips.find((c) => c.name === sc.name).frames + 1, `${sc.name}: frame count`);
      rows.forEach((want, k) => names.forEach((n, i) => {
        const e = Math.abs(got[k][n] - want[i]);
        sworst = Math.max(sworst, e);
        assert.ok(e <= 1e-4, `${sc.name} frame ${k} ${n}: viewer ${got[k][n]}, morphkit sample ${want[i]}`);
      }));
      sampled += rows.length;
    }
    assert.equal(rep.clips.length, expected.length, 'morphkit sample: one entry per clip');
    console.log(`# ${sampled} frames of ${rep.clips.length} clips: max |three.js - morphkit sample| ${sworst.toExponential(2)}`);
  } else {
    console.log('# morphkit sample not available yet: compared against the independent sampler only');
  }
  assert.deepEqual(pageErrors, []);
});

test('4. a corrupt file shows the error panel with a message and raises no page error', { skip: headSkip }, async () => {
  await openViewer();
  const errorsBefore = pageErrors.length;
  let count = 0;
  for (const name of ['garbage', 'truncated', 'badjson']) {
    // Dropped, and through ?src=.
    const r = await dropFile(model(name), `${name}.glb`);
    assert.equal(r.status, 'error', `${name} loaded?`);
    assert.equal(await page.isVisible('#error'), true, `${name}: no error panel`);
    const msg = await page.textContent('#error-message');
    assert.match(msg, new RegExp(`^${name}\\.glb: .{8,}`), `${name}: message "${msg}"`);
    console.log(`# ${name}.glb: ${msg}`);
    count++;
  }
  const r = await openViewer(model('truncated'));
  assert.equal(r.status, 'error');
  assert.equal(await page.isVisible('#error'), true);
  const r404 = await openViewer('/model/missing.glb');
  assert.equal(r404.status, 'error');
  assert.match(await page.textContent('#error-message'), /404/);
  // A good file after a bad one clears the panel.
  assert.equal((await dropFile(model('head'), 'head.glb')).status, 'loaded');
  assert.equal(await page.isVisible('#error'), false);
  assert.equal(count, 3);
  assert.deepEqual(pageErrors.slice(errorsBefore), [], 'uncaught page errors');
});

test('5. the ICT rig loads with its ten sliders', { skip: ictSkip }, async () => {
  files.ict = path.join(dir, 'ict.glb');
  build(path.join(ICT, 'generic_neutral_mesh.obj'), '--targets-dir', ICT, '--scale', '0.01', '-o', files.ict);
  const expected = targetNamesOf(files.ict);
  assert.equal(expected.length, 10);
  const r = await openViewer(model('ict'));
  assert.equal(r.status, 'loaded', r.error);
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.sliderNames()), expected);
  // A slider moves the real mesh too.
  await snapshot('ict0');
  await page.locator('#sliders input[data-target="jawOpen"]').fill('1');
  await snapshot('ict1');
  const d = await compare('ict0', 'ict1');
  console.log(`# ICT jawOpen=1 vs neutral: mean |diff| ${d.meanAbs.toFixed(3)}, changed ${(d.changedFraction * 100).toFixed(2)}%`);
  assert.ok(d.changedFraction > 0.005, JSON.stringify(d));
  assert.deepEqual(pageErrors, []);
});

test('Babylon.js loads the same file: same target names and animation names', { skip: headSkip }, async () => {
  const three = await openViewer(model('animated'));
  assert.equal(three.status, 'loaded');
  const threeNames = await page.evaluate(() => ({ targets: window.morphkitViewer.targetNames,
                                                  clips: window.morphkitViewer.clips.map((c) => c.name) }));
  await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(model('animated'))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  const bab = await page.evaluate(() => window.babylonResult);
  assert.equal(bab.status, 'loaded', bab.error);
  const { json } = readGlb(files.animated);
  assert.deepEqual(bab.targetNames, json.meshes[0].extras.targetNames);
  for (const m of bab.meshes) assert.deepEqual(m.targetNames, bab.targetNames, `${m.name}: targets differ`);
  assert.deepEqual(bab.animationNames, json.animations.map((a) => a.name));
  assert.deepEqual(bab.targetNames, threeNames.targets);
  assert.deepEqual(bab.animationNames, threeNames.clips);
  console.log(`# ${bab.engine}: ${bab.meshes.length} morphed meshes, targets ${bab.targetNames.join(',')}, animations ${bab.animationNames.join(',')}`);
  assert.deepEqual(pageErrors, []);
});

// The sample head's eyes (samples/head/eyes.png, map_Kd of the eyes material, written by
// tools/headgen): iris and pupil pixels must show in three.js (the viewer) and in Babylon.js. The
// control is the same file with the eyes' baseColorTexture removed: its eyes render plain white, so
// a texture path that drops the image fails. "Iris pixels": blue above red by 20 or more, green
// above red (skin is red above blue; the sclera grey).
async function irisPixels(selector) {
  const d = await canvasPixels(selector);  // defined below
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i + 2] >= d[i] + 20 && d[i + 1] > d[i]) n++;
  return n;
}

test('the sample head\'s eyes: iris and pupil from samples/head/eyes.png show in three.js and Babylon.js', { skip: headSkip }, async () => {
  const textured = path.join(dir, 'eyes.glb'), blank = path.join(dir, 'eyes-blank.glb');
  build(path.join(HEAD, 'neutral.obj'), '-o', textured);
  const glb = readGlb(textured);
  const eyes = glb.json.materials.find((m) => m.name === 'eyes');
  assert.ok(eyes?.pbrMetallicRoughness?.baseColorTexture, 'the eyes material has a base colour texture');
  const image = glb.json.images[glb.json.textures[eyes.pbrMetallicRoughness.baseColorTexture.index].source];
  const view = glb.json.bufferViews[image.bufferView];
  assert.ok(glb.bin.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength)
    .equals(readFileSync(path.join(HEAD, 'eyes.png'))), 'the embedded image is samples/head/eyes.png');
  delete eyes.pbrMetallicRoughness.baseColorTexture;
  writeGlb(blank, glb);
  const counts = {};
  for (const [name, file] of [['textured', textured], ['blank', blank]]) {
    const r = await openViewer(srv.addModel(file));
    assert.equal(r.status, 'loaded', r.error);
    counts[`three ${name}`] = await irisPixels('canvas');
    await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
    await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
    assert.equal(await page.evaluate(() => window.babylonResult.status), 'loaded');
    counts[`babylon ${name}`] = await irisPixels('#canvas');
  }
  console.log(`# iris pixels: ${JSON.stringify(counts)}`);
  for (const engine of ['three', 'babylon'])
    assert.ok(counts[`${engine} textured`] >= 20 + 2 * counts[`${engine} blank`], `${engine}: ${JSON.stringify(counts)}`);
  assert.deepEqual(pageErrors, []);
});

// Pixels of the whole canvas, in Node, as a Buffer of RGBA (the page's canvas drawn into a 2D one).
async function canvasPixels(selector) {
  const b64 = await page.evaluate((selector) => {
    window.morphkitViewer?.renderNow();
    const c = document.querySelector(selector);
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let s = '';
    for (let i = 0; i < d.length; i += 8192) s += String.fromCharCode(...d.subarray(i, i + 8192));
    return btoa(s);
  }, selector);
  return Buffer.from(b64, 'base64');
}
function changedFraction(a, b) {
  let changed = 0;
  for (let i = 0; i < a.length; i += 4)
    if (Math.max(Math.abs(a[i] - b[i]), Math.abs(a[i + 1] - b[i + 1]), Math.abs(a[i + 2] - b[i + 2])) > 8) changed++;
  return changed / (a.length / 4);
}

// A facecap-like file (three.js's facecap.glb: KTX2/Basis texture, meshopt, quantized targets),
// made by tools/js/make_facecap_like.mjs with the pinned npm ktx2-encoder. It validates with 0
// errors and 0 warnings: the KTX2 image is checked by tools/js/basisu_check.mjs, which answers for
// the two messages the validator (2.0.0-dev.3.10, unaware of KHR_texture_basisu) gives on it
// (tests/e2e/basisu.test.mjs).
test('a facecap-like file (KTX2 texture, meshopt, quantized targets) loads in three.js; pixels follow a weight', { skip: headSkip }, async () => {
  const plain = path.join(dir, 'fc-plain.glb'), file = path.join(dir, 'facecap-like.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '12', '--quantize', '--compress', 'meshopt',
    '-o', plain);
  const made = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/make_facecap_like.mjs'), plain, file], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  const v = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/validate.mjs'), '--json', file], { encoding: 'utf8' });
  const issues = JSON.parse(v.stdout)[0].issues;
  assert.equal(v.status, 0, v.stdout);
  assert.deepEqual(issues.messages.filter((m) => m.severity <= 1), []);
  const r = await openViewer(srv.addModel(file));
  assert.equal(r.status, 'loaded', r.error);
  const maps = await page.evaluate(() => window.morphkitViewer.materialMaps());
  assert.ok(maps.length >= 5 && maps.every((m) => m.compressed && m.width === 64 && m.height === 64), JSON.stringify(maps));
  const before = await canvasPixels('canvas');
  await page.evaluate(() => window.morphkitViewer.setWeight('surprise', 1));
  const after = await canvasPixels('canvas');
  const d = changedFraction(before, after);
  console.log(`# facecap-like in three.js: ${maps.length} KTX2 maps; surprise=1 changes ${(d * 100).toFixed(2)}% of the pixels`);
  assert.ok(d > 0.005, `surprise=1 changed ${d}`);
  assert.deepEqual(pageErrors, []);
});

// Babylon.js reads the same file through babylon_ktx2.js (its KTX2 decoder module, replaced by one
// on the Basis transcoder three.js vendors, docs/viewer.md): the maps are decoded KTX2, they reach
// the pixels (drawing without them changes the picture), a weight moves the pixels, and nothing is
// requested from outside the server.
test('Babylon.js: the facecap-like KTX2 file loads, its texture shows, pixels follow a weight, nothing from a CDN', { skip: headSkip }, async () => {
  const file = path.join(dir, 'facecap-like.glb');
  assert.ok(existsSync(file), 'made by the facecap-like test above');
  const external = [];
  const onRequest = (r) => { if (!r.url().startsWith(srv.url) && !r.url().startsWith('blob:') && !r.url().startsWith('data:')) external.push(r.url()); };
  page.on('request', onRequest);
  await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  const r = await page.evaluate(() => window.babylonResult);
  assert.equal(r.status, 'loaded', r.error);
  const maps = await page.evaluate(() => window.babylonMaterialMaps());
  assert.ok(maps.length >= 5 && maps.every((m) => m.ready && m.ktx2), JSON.stringify(maps));
  // What babylon_ktx2.js decoded: the 64 x 64 image with its full pyramid (7 levels), once per texture.
  const decoded = await page.evaluate(() => window.babylonKtx2Decoded);
  assert.ok(decoded.length >= 1 && decoded.every((d) => d.width === 64 && d.height === 64 && d.levels === 7), JSON.stringify(decoded));
  await page.evaluate(() => window.babylonSetWeight('surprise', 0));
  const before = await canvasPixels('#canvas');
  await page.evaluate(() => window.babylonSetWeight('surprise', 1));
  const after = await canvasPixels('#canvas');
  const moved = changedFraction(before, after);
  await page.evaluate(() => window.babylonDropTextures());
  const untextured = changedFraction(after, await canvasPixels('#canvas'));
  page.off('request', onRequest);
  console.log(`# facecap-like in Babylon.js: ${maps.length} KTX2 maps; surprise=1 changes ${(moved * 100).toFixed(2)}% of the pixels, `
    + `drawing without the KTX2 maps ${(untextured * 100).toFixed(2)}%`);
  assert.ok(moved > 0.005, `surprise=1 changed ${moved}`);
  assert.ok(untextured > 0.02, `the KTX2 texture changes only ${untextured} of the pixels`);
  assert.deepEqual(external, []);
  assert.deepEqual(pageErrors, []);
});

test('Babylon.js: pixels follow a weight on a quantized, meshopt-compressed file', { skip: headSkip }, async () => {
  const file = path.join(dir, 'fc-plain.glb');
  await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  assert.equal(await page.evaluate(() => window.babylonResult.status), 'loaded');
  await page.evaluate(() => window.babylonSetWeight('surprise', 0));
  const before = await canvasPixels('#canvas');
  await page.evaluate(() => window.babylonSetWeight('surprise', 1));
  const after = await canvasPixels('#canvas');
  const d = changedFraction(before, after);
  console.log(`# Babylon.js: surprise=1 changes ${(d * 100).toFixed(2)}% of the pixels`);
  assert.ok(d > 0.005, `surprise=1 changed ${d}`);
  assert.deepEqual(pageErrors, []);
});

test('viewer controls: typed weights (outside [0, 1] too), space plays and pauses, camera presets, PNG screenshot', { skip: headSkip }, async () => {
  const r = await openViewer(model('animated'));
  assert.equal(r.status, 'loaded');
  const names = await page.evaluate(() => window.morphkitViewer.targetNames);
  const k = names.indexOf('surprise');
  const box = page.locator('input.weight[data-weight-of="surprise"]');
  const before = await canvasPixels('canvas');
  for (const w of ['1.5', '-0.5']) {
    await box.fill(w);
    await box.press('Enter');
    assert.equal((await page.evaluate(() => window.morphkitViewer.influences()))[k], Number(w), `typed ${w}`);
    const d = changedFraction(before, await canvasPixels('canvas'));
    assert.ok(d > 0.005, `surprise=${w} changed ${d}`);
  }
  await page.evaluate(() => window.morphkitViewer.reset());
  // Space: play, then pause (focus on the page, not a box).
  await page.locator('#canvas').click();
  assert.equal(await page.evaluate(() => window.morphkitViewer.playing), false);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.morphkitViewer.playing), true);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.morphkitViewer.playing), false);
  // Typing a space in a weight box does not toggle playback.
  await box.focus();
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.morphkitViewer.playing), false);
  // Camera presets: front looks along -Z, profile from +X, three-quarter between.
  const pos = {};
  for (const view of ['front', 'three-quarter', 'profile']) {
    await page.locator(`[data-view="${view}"]`).click();
    pos[view] = await page.evaluate(() => window.morphkitViewer.cameraPosition());
  }
  const target = await page.evaluate(() => window.morphkitViewer.cameraTarget());
  const yaw = (p) => Math.atan2(p[0] - target[0], p[2] - target[2]) * 180 / Math.PI;
  const yaws = Object.fromEntries(Object.entries(pos).map(([v, p]) => [v, yaw(p)]));
  for (const [view, want] of [['front', 0], ['three-quarter', 35], ['profile', 90]])
    assert.ok(Math.abs(yaws[view] - want) < 1, `${view}: yaw ${yaws[view]}`);
  // Screenshot: a PNG of the canvas's size.
  const url = await page.evaluate(() => window.morphkitViewer.screenshotUrl());
  const png = Buffer.from(url.replace(/^data:image\/png;base64,/, ''), 'base64');
  assert.equal(png.subarray(1, 4).toString('latin1'), 'PNG');
  const [cw, ch] = await page.evaluate(() => [window.morphkitViewer.canvas.width, window.morphkitViewer.canvas.height]);
  assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], [cw, ch]);
  const download = page.waitForEvent('download');
  await page.locator('#screenshot').click();
  assert.match((await download).suggestedFilename(), /^animated\.png$/);
  assert.deepEqual(pageErrors, []);
});

test('a .gltf dropped with its .bin and image loads; dropped alone, it fails with a message', { skip: headSkip }, async () => {
  const sub = path.join(dir, 'multi');
  spawnSync('mkdir', ['-p', sub]);
  const gltf = path.join(sub, 'split.gltf');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '6', '-o', gltf);
  const json = JSON.parse(readFileSync(gltf, 'utf8'));
  const eyes = json.images.findIndex((i) => i.name === 'eyes');
  delete json.images[eyes].bufferView;
  json.images[eyes].uri = 'eyes.png';
  writeFileSync(gltf, JSON.stringify(json));
  writeFileSync(path.join(sub, 'eyes.png'), readFileSync(path.join(HEAD, 'eyes.png')));
  const url = srv.addModel(gltf);
  const base = url.slice(0, url.lastIndexOf('/') + 1);
  await openViewer(null);
  const drop = async (names) => {
    const before = await page.evaluate(() => window.morphkitViewer.loadCount);
    await page.evaluate(async ({ base, names }) => {
      const dt = new DataTransfer();
      for (const n of names) dt.items.add(new File([await (await fetch(base + n)).arrayBuffer()], n));
      const target = document.getElementById('canvas');
      for (const type of ['dragenter', 'dragover', 'drop'])
        target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, { base, names });
    return waitLoaded(page, before + 1);
  };
  const alone = await drop(['split.gltf']);
  assert.equal(alone.status, 'error');
  assert.match(alone.error, /^split\.gltf: /);
  const all = await drop(['eyes.png', 'split.gltf', 'split.bin']);
  assert.equal(all.status, 'loaded', all.error);
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.targetNames), EKMAN);
  const maps = await page.evaluate(() => window.morphkitViewer.materialMaps());
  assert.ok(maps.some((m) => m.material === 'eyes' && m.width === 64 && m.height === 128), JSON.stringify(maps));
  assert.deepEqual(pageErrors, []);
});

// The web preset's output (docs/engines.md) in Babylon.js: every clip of curves.json (step, linear,
// Catmull-Rom, cubic, Hermite) played by Babylon's AnimationGroups, each target's influence within
// 1e-4 of `morphkit sample` at every frame; quantized and meshopt-compressed, as the web preset allows.
test('Babylon.js plays the web preset\'s clips within 1e-4 of morphkit sample, weights outside [0, 1] too', { skip: headSkip || !haveSample }, async () => {
  // The third file stores its weights outputs as normalized integers (--weight-outputs normalized:
  // UNSIGNED_BYTE, UNSIGNED_SHORT, SHORT and float clips; docs/engines.md).
  for (const [name, timeline, ...extra] of [['curves', CURVES], ['exaggerate', path.join(ROOT, 'samples/timelines/exaggerate.json')],
    ['curves-normalized', CURVES, '--weight-outputs', 'normalized']]) {
    const file = path.join(dir, `bab-web-${name}.glb`);
    build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', timeline, '--target-engine', 'web',
      '--quantize', '--compress', 'meshopt', ...extra, '-o', file);
    if (extra.length) {
      assertValid(file);
      const info = JSON.parse(morphkit('inspect', file, '--json').stdout);
      assert.ok(info.animations.filter((a) => a.normalizedOutputs).length >= 3, 'normalized outputs written');
    }
    const r = morphkit('sample', file, '--fps', '24', '--format', 'json');
    assert.equal(r.code, 0, r.stderr);
    const want = JSON.parse(r.stdout).clips;
    await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
    await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
    const bab = await page.evaluate(() => window.babylonResult);
    assert.equal(bab.status, 'loaded', bab.error);
    const got = await page.evaluate((t) => window.babylonSample(t), Object.fromEntries(want.map((c) => [c.name, c.times])));
    let worst = 0, lo = Infinity, hi = -Infinity;
    for (const c of want) {
      assert.ok(got[c.name], `Babylon: no clip ${c.name}`);
      c.targets.forEach((t, i) => c.weights.forEach((row, k) => {
        worst = Math.max(worst, Math.abs(got[c.name][t][k] - row[i]));
        lo = Math.min(lo, got[c.name][t][k]); hi = Math.max(hi, got[c.name][t][k]);
      }));
    }
    console.log(`# ${bab.engine}, web preset (quantized, meshopt), ${name}.json: largest weight difference to morphkit sample `
      + `${worst.toExponential(2)}; weights played from ${lo.toFixed(4)} to ${hi.toFixed(4)}`);
    assert.ok(worst <= 1e-4, `Babylon off by ${worst}`);
    if (name === 'exaggerate') assert.ok(lo <= -0.5 + 1e-4 && hi >= 1.5 - 1e-4, `Babylon played ${lo}..${hi}`);
  }
  assert.deepEqual(pageErrors, []);
});

// Layered playback (docs/viewer.md, "Layers"): samples/timelines/au/layers.json plus a "squint" clip
// that shares AU07_lid_tighten with "blink", built with --animation-channels pointer. Both pages
// switch blink (weight 1) and squint (weight 0.5) on, name the overlap, and play each target as the
// engine's mixer defines it: a target one clip drives follows it times its weight (the rest is the
// influence at rest, 0), a target both drive gets the weighted average (1 x blink + 0.5 x squint) / 1.5.
test('layers: two clips switched on, each with its own weight; the page names their overlap; weights as the mixer blends them', { skip: headSkip || !haveSample }, async () => {
  const timeline = JSON.parse(readFileSync(path.join(ROOT, 'samples/timelines/au/layers.json'), 'utf8'));
  timeline.clips.push({ name: 'squint', interpolation: 'linear', targets: ['AU06_cheek_raise', 'AU07_lid_tighten'], keys: [
    { frame: 0, weights: {} }, { frame: 12, weights: { AU06_cheek_raise: 0.8, AU07_lid_tighten: 0.6 } }, { frame: 36, weights: {} }] });
  delete timeline.$schema;
  const tl = path.join(dir, 'layers-overlap.json');
  writeFileSync(tl, JSON.stringify(timeline));
  const file = path.join(dir, 'layers-overlap.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', path.join(HEAD, 'au'), '--timeline', tl, '--animation-channels', 'pointer', '-o', file);
  assertValid(file);
  const want = sampleByTarget(file, 24);
  const frames = Math.max(want.blink.times.length, want.squint.times.length);
  const at = (clip, t, k) => { const w = want[clip].byTarget[t]; return w[Math.min(k, w.length - 1)]; };
  const expected = (name, k) => {
    if (name === 'AU07_lid_tighten') return (1 * at('blink', name, k) + 0.5 * at('squint', name, k)) / 1.5;
    if (name === 'AU06_cheek_raise') return 0.5 * at('squint', name, k);
    if (name === 'AU05_upper_lid_raise') return at('blink', name, k);
    return 0;
  };
  const worstOf = (rows) => {
    let worst = 0;
    for (const [name, ws] of Object.entries(rows)) for (let k = 0; k < frames; k++) worst = Math.max(worst, Math.abs(ws[k] - expected(name, k)));
    return worst;
  };
  const overlapWant = 'blink and squint overlap on AU07_lid_tighten';

  // three.js: the checkboxes clicked, squint's weight slider moved to 0.5.
  const st = await openViewer(srv.addModel(file));
  assert.equal(st.status, 'loaded', st.error);
  const clipTargets = await page.evaluate(() => window.morphkitViewer.clipTargets);
  assert.deepEqual(clipTargets.squint, ['AU06_cheek_raise', 'AU07_lid_tighten']);
  assert.deepEqual(clipTargets.blink, ['AU05_upper_lid_raise', 'AU07_lid_tighten']);
  assert.equal(await page.textContent('#overlap'), 'no clip on');
  await page.check('[data-layer="blink"] input[type=checkbox]');
  assert.equal(await page.textContent('#overlap'), 'blink alone');
  await page.check('[data-layer="squint"] input[type=checkbox]');
  await page.$eval('[data-layer="squint"] input[type=range]', (el) => { el.value = '0.5'; el.dispatchEvent(new Event('input')); });
  assert.equal(await page.textContent('#overlap'), overlapWant);
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.layers), [{ name: 'blink', weight: 1 }, { name: 'squint', weight: 0.5 }]);
  const three = await page.evaluate((n) => {
    const v = window.morphkitViewer, rows = {};
    let spread = 0;
    for (let k = 0; k < n; k++) {
      for (const [t, w] of Object.entries(v.seekLayers(k / 24))) (rows[t] ??= []).push(w);
      spread = Math.max(spread, v.primitiveSpread());
    }
    return { rows, spread };
  }, frames);
  const d3 = worstOf(three.rows);
  console.log(`# viewer (three.js) layers blink 1 + squint 0.5: largest difference to the mixer's blend of morphkit sample ${d3.toExponential(2)} over ${frames} frames`);
  assert.ok(d3 <= 1e-5, `three.js layers off by ${d3}`);
  assert.equal(three.spread, 0);
  assert.ok(Math.max(...three.rows.AU07_lid_tighten) > 0.5, 'the overlapped target moves');
  // Seeking a single clip leaves layered mode: the boxes clear and the clip plays alone, at weight 1.
  await page.evaluate(() => window.morphkitViewer.seek('squint', 12));
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.layers), []);
  assert.equal(await page.isChecked('[data-layer="blink"] input[type=checkbox]'), false);
  const single = await page.evaluate(() => window.morphkitViewer.namedInfluences());
  assert.ok(Math.abs(single.AU07_lid_tighten - want.squint.byTarget.AU07_lid_tighten[12]) < 1e-6, `squint alone: ${single.AU07_lid_tighten}`);

  // Babylon.js: the same two groups through its page's hooks.
  await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
  await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
  const bab = await page.evaluate(() => window.babylonResult);
  assert.equal(bab.status, 'loaded', bab.error);
  await page.check('[data-layer="blink"] input[type=checkbox]');
  await page.check('[data-layer="squint"] input[type=checkbox]');
  await page.$eval('[data-layer="squint"] input[type=range]', (el) => { el.value = '0.5'; el.dispatchEvent(new Event('input')); });
  assert.equal(await page.textContent('#overlap'), overlapWant);
  const times = Array.from({ length: frames }, (_, k) => k / 24);
  const b = await page.evaluate((t) => window.babylonLayers.sample(t), times);
  const db = worstOf(b.rows);
  console.log(`# viewer (${bab.engine}) layers blink 1 + squint 0.5: largest difference to the mixer's blend of morphkit sample ${db.toExponential(2)}`);
  assert.ok(db <= 1e-5, `Babylon layers off by ${db}`);
  assert.equal(b.spread, 0);
  assert.deepEqual(pageErrors, []);
});

// A second engine on the compact outputs: KHR_mesh_quantization (integer positions, BYTE/SHORT
// deltas, the grid in the node transform), EXT_meshopt_compression and KHR_draco_mesh_compression,
// with Babylon's decoders served from the pinned node_modules (tools/viewer/babylon.js). Babylon's
// per-target world displacement must match the float build's (inspect): within one grid step when
// quantized (delta rounding: a morphed position is within one step), float-exact for Draco (its
// targets are the float deltas).
test('Babylon.js plays quantized, meshopt and Draco files: same names, displacements match the float build',
  { skip: headSkip }, async () => {
    const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD];
    const modes = { float: [], quantized: ['--quantize'], meshopt: ['--quantize', '--compress', 'meshopt'],
                    draco: ['--compress', 'draco'] };
    const files = {};
    for (const [name, extra] of Object.entries(modes)) {
      files[name] = path.join(dir, `bab-${name}.glb`);
      assert.equal(morphkit('build', ...args, ...extra, '-o', files[name]).code, 0, name);
    }
    const want = JSON.parse(morphkit('inspect', files.float, '--json').stdout).meshes[0].targets;
    const step = JSON.parse(morphkit('inspect', files.quantized, '--json').stdout).quantization.step;
    const results = {};
    for (const [name, file] of Object.entries(files)) {
      await page.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(srv.addModel(file))}`);
      await page.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 90000 });
      results[name] = await page.evaluate(() => window.babylonResult);
      assert.equal(results[name].status, 'loaded', `${name}: ${results[name].error}`);
      assert.deepEqual(results[name].targetNames, want.map((t) => t.name), name);
    }
    for (const t of want)
      for (const name of Object.keys(files)) {
        const got = results[name].displacements[t.name];
        const tol = name === 'quantized' || name === 'meshopt' ? 2 * step : 1e-6;
        assert.ok(Math.abs(got - t.maxDisplacement) <= tol, `${name} ${t.name}: Babylon ${got} vs float ${t.maxDisplacement} (tolerance ${tol})`);
        assert.ok(got > 100 * step, `${name} ${t.name}: the target hardly moves in Babylon (${got})`);
      }
    console.log(`# Babylon displacement, meshopt vs float: ${want.map((t) => `${t.name} ${results.meshopt.displacements[t.name].toExponential(4)}/${t.maxDisplacement.toExponential(4)}`).join(', ')}`);
    assert.deepEqual(pageErrors, []);
  });

// Runs a server command, reads the URL it prints, checks the page and the model, then stops it.
async function checkServerCommand(cmd, args, file) {
  const child = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env } });
  const killer = setTimeout(() => child.kill('SIGKILL'), 30000); // bounded lifetime, whatever happens
  try {
    let out = '', err = '';
    child.stderr.on('data', (d) => { err += d; });
    const url = await new Promise((resolve, reject) => {
      child.stdout.on('data', (d) => { out += d; const m = /(http:\/\/127\.0\.0\.1:\d+\/\S*)/.exec(out); if (m) resolve(m[1]); });
      child.on('exit', (code) => reject(new Error(`exited ${code} before printing a URL:\n${out}${err}`)));
    });
    const page = await fetch(url);
    assert.equal(page.status, 200);
    assert.match(await page.text(), /morphkit viewer/);
    const src = new URL(url).searchParams.get('src');
    const bytes = Buffer.from(await (await fetch(new URL(src, url))).arrayBuffer());
    assert.ok(bytes.equals(readFileSync(file)), 'served model differs from the file');
    assert.equal((await fetch(new URL('/node_modules/three/build/three.module.js', url))).status, 200);
    assert.equal((await fetch(new URL('/package.json', url))).status, 404, 'serves only the viewer, engines and model');
    const passwd = await fetch(new URL('/model/..%2F..%2Fetc%2Fpasswd', url));
    assert.equal(passwd.status, 404, 'only the allow-list is served (tests/e2e/viewer_server.test.mjs has the rest)');
    assert.doesNotMatch(await passwd.text(), /root:/);
    return url;
  } finally {
    clearTimeout(killer);
    child.kill('SIGTERM');
  }
}

test('serve.mjs serves the page, three.js and the file on 127.0.0.1 only', { skip: headSkip }, async () => {
  const url = await checkServerCommand(process.execPath, [path.join(ROOT, 'tools/viewer/serve.mjs'), files.head, '--port', '0', '--no-open'], files.head);
  assert.match(url, /^http:\/\/127\.0\.0\.1:/);
});

test('morphkit view FILE --no-open prints a working URL', { skip: headSkip || (haveView ? false : 'skipped: this morphkit has no view command yet') }, async () => {
  await checkServerCommand(BIN, ['view', files.head, '--port', '0', '--no-open'], files.head);
});

// meshopt (EXT_meshopt_compression, via gltfpack -cc) and Draco (KHR_draco_mesh_compression, via
// draco_transcoder, which refuses morph targets, so on a target-less build) load with the decoders
// from three's addons, served locally.
const which = (tool) => ['/usr/bin', '/usr/local/bin'].map((d) => path.join(d, tool)).find((p) => existsSync(p));
const compressSkip = headSkip || (which('gltfpack') && which('draco_transcoder') ? false
  : 'skipped: needs gltfpack and draco_transcoder (Debian packages gltfpack, draco)');
test('meshopt- and Draco-compressed files load', { skip: compressSkip }, async () => {
  const run = (cmd, ...args) => {
    const r = spawnSync(cmd, args, { encoding: 'utf8' });
    assert.equal(r.status, 0, `${cmd} ${args.join(' ')}:\n${r.stdout}${r.stderr}`);
  };
  files.meshopt = path.join(dir, 'meshopt.glb');
  run(which('gltfpack'), '-i', files.head, '-o', files.meshopt, '-cc');
  files.plain = path.join(dir, 'plain.glb');
  build(path.join(HEAD, 'neutral.obj'), '-o', files.plain);
  files.draco = path.join(dir, 'draco.glb');
  run(which('draco_transcoder'), '-i', files.plain, '-o', files.draco);
  assert.ok(readGlb(files.meshopt).json.extensionsUsed.includes('EXT_meshopt_compression'));
  assert.ok(readGlb(files.draco).json.extensionsUsed.includes('KHR_draco_mesh_compression'));

  const m = await openViewer(model('meshopt'));
  assert.equal(m.status, 'loaded', m.error);
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.sliderNames()), EKMAN);
  await snapshot('m0');
  await page.locator('#sliders input[data-target="happiness"]').fill('1');
  await snapshot('m1');
  assert.ok((await compare('m0', 'm1')).changedFraction > 0.005, 'meshopt file: happiness changes nothing');
  const d = await openViewer(model('draco'));
  assert.equal(d.status, 'loaded', d.error);
  const drawn = await page.evaluate(() => window.morphkitViewer.screenBounds());
  assert.ok(drawn && drawn[2] - drawn[0] > 0.1, `Draco file: model not on screen ${drawn}`);
  assert.deepEqual(pageErrors, []);
});
