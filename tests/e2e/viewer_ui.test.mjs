// The viewer pages as a user meets them (issue 25, "First use"): playback in wall time when frames
// are slow, weight boxes that show the whole value, clip controls in view with 57 targets, the link
// between the three.js and Babylon.js pages, material alpha as the file says in both engines, and
// material pointer clips (the needle plugin) playing in the three.js page. Headless Chromium
// (Debian's, through playwright-core) against pages served on 127.0.0.1 by tools/viewer/serve.mjs.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, rmSync } from 'node:fs';
import path from 'node:path';
import { HEAD, ICT, haveIct, ictSkip, build, tempDir, assertValid } from './lib.mjs';
import { startServer } from '../../tools/viewer/serve.mjs';
import { launch, waitLoaded } from '../../tools/viewer/browser.mjs';
import { readGlb, writeGlb, addWeightClip, readAccessor, evaluateSampler } from '../../tools/viewer/glb.mjs';

const EKMAN = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const skip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : `skipped: ${HEAD} is absent (samples/head not generated yet)`;
const dir = tempDir('morphkit-viewer-ui-');
const files = {};
let srv, browser, page;
const pageErrors = [];

// Appends float32 `values` to the GLB's buffer as a new SCALAR accessor; returns its index.
function addScalars(glb, values, withRange) {
  const data = Buffer.alloc(values.length * 4);
  values.forEach((x, i) => data.writeFloatLE(x, i * 4));
  const offset = Math.ceil(glb.bin.length / 4) * 4;
  glb.bin = Buffer.concat([glb.bin, Buffer.alloc(offset - glb.bin.length), data]);
  glb.json.buffers[0].byteLength = glb.bin.length;
  glb.json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: data.length });
  const acc = { bufferView: glb.json.bufferViews.length - 1, componentType: 5126, count: values.length, type: 'SCALAR' };
  if (withRange) Object.assign(acc, { min: [Math.min(...values)], max: [Math.max(...values)] });
  glb.json.accessors.push(acc);
  return glb.json.accessors.length - 1;
}

function save(name, glb) {
  files[name] = path.join(dir, `${name}.glb`);
  writeGlb(files[name], glb);
  assertValid(files[name]);
}

before(async () => {
  if (skip) return;
  files.head = path.join(dir, 'head.glb');
  build(path.join(HEAD, 'neutral.obj'), ...EKMAN.flatMap((e) => ['--target', `${e}=${path.join(HEAD, `${e}.obj`)}`]), '-o', files.head);
  const n = EKMAN.length;
  const row = (f) => Array.from({ length: n }, (_, j) => f(j));
  // Two 20 s clips: long enough that a few seconds of playback never wrap.
  const long = readGlb(files.head);
  addWeightClip(long, { name: 'long', keys: [{ t: 0, w: row(() => 0) }, { t: 20, w: row(() => 1) }] });
  addWeightClip(long, { name: 'long2', keys: [{ t: 0, w: row(() => 1) }, { t: 20, w: row(() => 0) }] });
  save('long', long);
  // 57 targets (the sample's six reused, each under its own name) and three clips.
  const many = readGlb(files.head);
  const names = Array.from({ length: 57 }, (_, i) => `t${String(i).padStart(2, '0')}_${EKMAN[i % 6]}`);
  for (const m of many.json.meshes) {
    if (!m.primitives[0].targets) continue;
    for (const p of m.primitives) p.targets = names.map((_, i) => p.targets[i % 6]);
    (m.extras ??= {}).targetNames = names;
    if (m.weights) m.weights = names.map(() => 0);
  }
  for (const c of ['a', 'b', 'c'])
    addWeightClip(many, { name: `clip_${c}`, keys: [{ t: 0, w: names.map(() => 0) }, { t: 2, w: names.map((_, i) => (i % 3) / 2) }] });
  save('many', many);
  // Every material at alpha 0.3, once per alpha mode.
  for (const mode of ['OPAQUE', 'BLEND', 'MASK']) {
    const g = readGlb(files.head);
    for (const m of g.json.materials) {
      m.pbrMetallicRoughness ??= {};
      const c = m.pbrMetallicRoughness.baseColorFactor ?? [1, 1, 1, 1];
      m.pbrMetallicRoughness.baseColorFactor = [c[0], c[1], c[2], 0.3];
      if (mode === 'OPAQUE') delete m.alphaMode; else m.alphaMode = mode;
    }
    save(`alpha_${mode}`, g);
  }
  // A clip with a KHR_animation_pointer channel on the first material's metallicFactor (the needle
  // plugin's part) beside a weights channel: 0 -> 1 -> 0.25 over 2 s.
  const ptr = readGlb(files.head);
  addWeightClip(ptr, { name: 'shine', keys: [{ t: 0, w: row(() => 0) }, { t: 1, w: row(() => 0.5) }, { t: 2, w: row(() => 0) }] });
  const anim = ptr.json.animations.at(-1);
  const input = addScalars(ptr, [0, 1, 2], true), output = addScalars(ptr, [0, 1, 0.25], false);
  anim.samplers.push({ input, output, interpolation: 'LINEAR' });
  anim.channels.push({ sampler: 1, target: { path: 'pointer', extensions: { KHR_animation_pointer: { pointer: '/materials/0/pbrMetallicRoughness/metallicFactor' } } } });
  ptr.json.extensionsUsed = [...new Set([...(ptr.json.extensionsUsed ?? []), 'KHR_animation_pointer'])];
  ptr.json.materials[0].pbrMetallicRoughness ??= {};
  save('pointer', ptr);

  if (haveIct) {
    // The ICT rig (issue 25 measured the viewer there): its own frame rate in software rendering.
    files.ict = path.join(dir, 'ict.glb');
    build(path.join(ICT, 'generic_neutral_mesh.obj'), '--targets-dir', ICT, '--scale', '0.01', '-o', files.ict);
    const ict = readGlb(files.ict);
    const k = ict.json.meshes.find((m) => m.primitives[0].targets).primitives[0].targets.length;
    addWeightClip(ict, { name: 'long', keys: [{ t: 0, w: new Array(k).fill(0) }, { t: 20, w: new Array(k).fill(1) }] });
    save('ict', ict);
  }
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

const model = (name) => srv.addModel(files[name]);
async function openViewer(name) {
  await page.goto(`${srv.url}tools/viewer/index.html?src=${encodeURIComponent(model(name))}`);
  await page.waitForFunction(() => !!window.morphkitViewer);
  const r = await waitLoaded(page, 1);
  assert.equal(r.status, 'loaded', r.error);
}
async function openBabylon(name, p = page) {
  await p.goto(`${srv.url}tools/viewer/babylon.html?src=${encodeURIComponent(model(name))}`);
  return waitBabylon(p);
}
async function waitBabylon(p = page) {
  await p.waitForFunction(() => window.babylonResult && window.babylonResult.status !== 'loading', null, { timeout: 60000 });
  const r = await p.evaluate(() => window.babylonResult);
  assert.equal(r.status, 'loaded', r.error);
  return r;
}

// Every frame made slow: a requestAnimationFrame callback, queued after the page's own, that keeps
// the page's thread busy for `ms` milliseconds; it records each frame's timestamp (the browser's
// clock for that frame) and the clip time the page had set in that frame (window.__frames).
async function slowFrames(p, ms, readTime) {
  await p.evaluate(`(() => {
    window.__frames = [];
    const read = ${readTime};
    const spin = (ts) => {
      window.__frames.push([ts, read()]);
      const end = performance.now() + ${ms};
      while (performance.now() < end);
      requestAnimationFrame(spin);
    };
    requestAnimationFrame(spin);
  })()`);
}

// Over `seconds` of playback: the clip time advanced between the first and the last frame drawn in
// that span against the frames' timestamps (frame), and against the test's own clock from the start
// to the end of the span (wall; the clip time read then lags by up to a frame or two).
async function measure(p, readTime, seconds) {
  await p.waitForTimeout(300);  // a frame or two after Play
  const read = `[performance.now(), (${readTime})(), window.__frames.length]`;
  const t0 = await p.evaluate(read);
  await p.waitForTimeout(seconds * 1000);
  const t1 = await p.evaluate(read);
  const frames = await p.evaluate(([a, b]) => window.__frames.slice(a, b), [t0[2], t1[2]]);
  const gaps = frames.slice(1).map(([t], i) => (t - frames[i][0]) / 1000);
  return { wall: (t1[0] - t0[0]) / 1000, clip: t1[1] - t0[1], frames: frames.length,
           frameSpan: (frames.at(-1)[0] - frames[0][0]) / 1000, frameClip: frames.at(-1)[1] - frames[0][1],
           meanGap: gaps.reduce((a, b) => a + b, 0) / Math.max(1, gaps.length), maxGap: Math.max(0, ...gaps) };
}

function report(label, m, speed = 1, frameTol = 0.01, requireSlow = true) {
  console.log(`# ${label}: over ${m.frames} frames (mean ${(m.meanGap * 1000).toFixed(0)} ms, longest ${(m.maxGap * 1000).toFixed(0)} ms) ` +
    `${m.frameSpan.toFixed(3)} s apart, the clip advanced ${m.frameClip.toFixed(3)} s (x${speed}: ${(m.frameClip / speed).toFixed(3)} s); ` +
    `test clock ${m.wall.toFixed(3)} s, clip ${m.clip.toFixed(3)} s (x${speed}: ${(m.clip / speed).toFixed(3)} s)`);
  // A cap of 0.1 s per frame would advance the clip 0.1 s per frame at most: frames must be slower.
  if (requireSlow) assert.ok(m.meanGap > 0.15 && m.frames >= 4, `frames were not slow (${m.meanGap} s, ${m.frames} frames)`);
  assert.ok(Math.abs(m.frameClip / speed - m.frameSpan) <= frameTol,
            `${label}: clip ${m.frameClip} s (x${speed}) over frames ${m.frameSpan} s apart`);
  // Against the test's clock: the readings lag by less than two frames each.
  const tol = 2 * m.maxGap + 0.05;
  assert.ok(Math.abs(m.clip / speed - m.wall) <= tol, `${label}: clip ${m.clip} s (x${speed}) for ${m.wall} s of wall time (tolerance ${tol} s)`);
}

test('playback keeps wall time when every frame takes 200 ms: frames are skipped, the clip is not slowed', { skip }, async () => {
  await openViewer('long');
  const clipTime = '() => window.morphkitViewer.clipTime';
  await slowFrames(page, 200, clipTime);
  await page.evaluate(() => window.morphkitViewer.play('long'));
  report('three.js, one clip at 1x', await measure(page, clipTime, 3));
  await page.evaluate(() => window.morphkitViewer.pause());
  await page.selectOption('#speed', '2');
  await page.evaluate(() => window.morphkitViewer.seek('long', 0));
  await page.evaluate(() => window.morphkitViewer.play('long'));
  report('three.js, one clip at 2x', await measure(page, clipTime, 2), 2);
  await page.evaluate(() => window.morphkitViewer.pause());
  await page.selectOption('#speed', '1');
  // Layered: two clips in one mixer.
  await page.evaluate(() => { const v = window.morphkitViewer; v.setLayer('long', true, 1); v.setLayer('long2', true, 0.5); v.seekLayers(0); v.playLayers(); });
  report('three.js, two layers', await measure(page, clipTime, 2));
  // Babylon.js's page: its scene clock is wall time too (Scene.deltaTime from performance.now(),
  // uncapped), read at its render, not at the frame's timestamp: a looser bound against the frames.
  await openBabylon('long');
  const babylonTime = '() => window.babylonLayers.time';
  await slowFrames(page, 200, babylonTime);
  await page.evaluate(() => { const L = window.babylonLayers; L.set('long', true, 1); L.set('long2', true, 0.5); L.seek(0); L.play(); });
  report('Babylon.js, two layers', await measure(page, babylonTime, 2), 1, 0.05);
  assert.deepEqual(pageErrors, []);
});

test('the ICT rig plays on wall time at its own (software-rendered) frame rate', { skip: skip || ictSkip }, async () => {
  await openViewer('ict');
  const clipTime = '() => window.morphkitViewer.clipTime';
  await slowFrames(page, 0, clipTime);  // only records the frames
  await page.evaluate(() => window.morphkitViewer.play('long'));
  report('three.js, ICT rig, one clip at 1x', await measure(page, clipTime, 4), 1, 0.01, false);
  console.log(`# ICT materials as the file says: ${(await page.textContent('#materials-info')).split('\n').join('; ')}`);
  assert.deepEqual(pageErrors, []);
});

test('weight boxes show the whole value: 0.352, -0.3521, -9.9999 fit their box; typed values kept', { skip }, async () => {
  await openViewer('head');
  const box = page.locator('input.weight[data-weight-of="happiness"]');
  const fits = () => box.evaluate((el) => {
    const cs = getComputedStyle(el);
    const ctx = document.createElement('canvas').getContext('2d');
    ctx.font = `${cs.fontStyle} ${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
    const inner = el.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
    return { value: el.value, title: el.title, text: ctx.measureText(el.value).width, inner, scroll: el.scrollWidth, client: el.clientWidth };
  });
  for (const [w, shown] of [[0.352, '0.352'], [-0.3521, '-0.3521'], [1.2345, '1.2345'], [-9.9999, '-9.9999'], [0.12345678, '0.1235']]) {
    await page.evaluate((w) => window.morphkitViewer.setWeight('happiness', w), w);
    const f = await fits();
    console.log(`# weight ${w}: box shows "${f.value}" (${f.text.toFixed(1)} px of text in ${f.inner} px; scrollWidth ${f.scroll}, clientWidth ${f.client})`);
    assert.equal(f.value, shown);
    assert.equal(Number(f.title), w, 'the tooltip holds the exact value');
    assert.ok(f.text <= f.inner, `"${f.value}" is ${f.text} px wide in a ${f.inner} px box`);
    assert.ok(f.scroll <= f.client, `"${f.value}" scrolls in its box (${f.scroll} > ${f.client})`);
  }
  // Typed by a user: the weight is the typed number, the box keeps it.
  await box.fill('0.352');
  await box.press('Enter');
  assert.equal((await page.evaluate(() => window.morphkitViewer.namedInfluences())).happiness, 0.352);
  await page.locator('#reset').focus();
  assert.equal(await box.inputValue(), '0.352');
  assert.deepEqual(pageErrors, []);
});

// Each control's box, and whether it is inside the window and the panel's visible part and is the
// element a click at its centre reaches.
async function controlsInView(ids) {
  return page.evaluate((ids) => {
    const panel = document.getElementById('panel').getBoundingClientRect();
    return ids.map((id) => {
      const el = document.getElementById(id);
      const r = el.getBoundingClientRect();
      const hit = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
      const inside = r.width > 0 && r.height > 0 && r.top >= Math.max(0, panel.top) && r.bottom <= Math.min(innerHeight, panel.bottom) &&
        r.left >= 0 && r.right <= innerWidth;
      return { id, top: Math.round(r.top), bottom: Math.round(r.bottom), inside, reachable: !!hit && (hit === el || el.contains(hit) || hit.contains(el)) };
    });
  }, ids);
}

test('57 targets: the clip controls stay in view, the target list scrolls in its own box', { skip }, async () => {
  const ids = ['clip', 'play', 'loop', 'speed', 'scrub', 'frame', 'layers-play', 'layers-time', 'filter', 'reset', 'frame-model', 'screenshot', 'babylon-link'];
  for (const [w, h] of [[1100, 800], [1280, 720]]) {
    await page.setViewportSize({ width: w, height: h });
    await openViewer('many');
    assert.equal((await page.evaluate(() => window.morphkitViewer.sliderNames())).length, 57);
    for (const scrolled of [false, true]) {
      if (scrolled) await page.evaluate(() => { const s = document.getElementById('sliders'); s.scrollTop = s.scrollHeight; });
      const boxes = await controlsInView(ids);
      const off = boxes.filter((b) => !b.inside || !b.reachable);
      console.log(`# ${w}x${h}${scrolled ? ', target list scrolled to its end' : ''}: play at y ${boxes.find((b) => b.id === 'play').top}, ` +
        `scrub at y ${boxes.find((b) => b.id === 'scrub').top}, ${ids.length - off.length}/${ids.length} controls in view`);
      assert.deepEqual(off, [], `controls out of view at ${w}x${h}`);
    }
    const lists = await page.evaluate(() => {
      const s = document.getElementById('sliders'), p = document.getElementById('panel');
      const last = s.lastElementChild.getBoundingClientRect(), box = s.getBoundingClientRect();
      return { listScrolls: s.scrollHeight > s.clientHeight, listHeight: s.clientHeight,
               panelScrolls: p.scrollHeight > p.clientHeight, lastVisible: last.top >= box.top && last.bottom <= box.bottom + 1 };
    });
    console.log(`# ${w}x${h}: target list ${lists.listHeight} px high, scrolls: ${lists.listScrolls}; panel scrolls: ${lists.panelScrolls}`);
    assert.equal(lists.panelScrolls, false, 'the panel itself does not scroll');
    assert.equal(lists.listScrolls, true);
    assert.equal(lists.lastVisible, true, 'the last target is reachable by scrolling its list');
    // The controls work where they are: a click on Play plays.
    await page.click('#play');
    await page.waitForFunction(() => window.morphkitViewer.playing);
    await page.click('#play');
  }
  await page.setViewportSize({ width: 1100, height: 800 });
  assert.deepEqual(pageErrors, []);
});

test('the three.js viewer links to the Babylon.js page on the same file, and back; a dropped file opens in a new tab', { skip }, async () => {
  await page.goto(`${srv.url}tools/viewer/index.html`);
  await page.waitForFunction(() => !!window.morphkitViewer);
  assert.equal(await page.evaluate(() => window.morphkitViewer.babylonHref), null, 'no file, no link');
  await openViewer('head');
  const names = await page.evaluate(() => window.morphkitViewer.targetNames);
  const href = await page.evaluate(() => window.morphkitViewer.babylonHref);
  assert.match(href, /\/tools\/viewer\/babylon\.html\?src=%2Fmodel%2Fhead\.glb/);
  await page.click('#babylon-link');
  const b = await waitBabylon();
  assert.equal(new URL(page.url()).pathname, '/tools/viewer/babylon.html');
  assert.deepEqual(b.targetNames, names);
  await page.click('#three-link');
  await page.waitForFunction(() => window.morphkitViewer?.status === 'loaded', null, { timeout: 60000 });
  assert.equal(new URL(page.url()).searchParams.get('src'), '/model/head.glb');
  assert.deepEqual(await page.evaluate(() => window.morphkitViewer.targetNames), names);
  // A dropped .glb: the link opens a new tab on a blob: URL of the file, which Babylon.js loads.
  const before = await page.evaluate(() => window.morphkitViewer.loadCount);
  await page.evaluate(async (url) => {
    const dt = new DataTransfer();
    dt.items.add(new File([await (await fetch(url)).arrayBuffer()], 'dropped.glb', { type: 'model/gltf-binary' }));
    for (const type of ['dragenter', 'dragover', 'drop'])
      document.getElementById('canvas').dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, model('long'));
  assert.equal((await waitLoaded(page, before + 1)).status, 'loaded');
  assert.equal(await page.getAttribute('#babylon-link', 'target'), '_blank');
  const [tab] = await Promise.all([page.context().waitForEvent('page'), page.click('#babylon-link')]);
  const dropped = await waitBabylon(tab);
  assert.match(new URL(tab.url()).searchParams.get('src'), /^blob:/);
  assert.deepEqual(dropped.targetNames, names);
  assert.deepEqual(dropped.animationNames, ['long', 'long2']);
  await tab.close();
  assert.deepEqual(pageErrors, []);
});

// The share of a change of background that reaches the pixels in the middle of the model: 0 where
// the model is opaque, 1 where it lets everything through. Reads `canvas` after `paint(hex)`.
async function seeThrough(paint, region) {
  const grab = (hex) => page.evaluate(async ({ paint, hex, region }) => {
    await (0, eval)(paint)(hex);
    const c = document.querySelector('canvas');
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const [x0, y0, x1, y1] = region ?? [0.45, 0.4, 0.55, 0.5];
    const d = ctx.getImageData(Math.round(x0 * c.width), Math.round(y0 * c.height),
                               Math.max(1, Math.round((x1 - x0) * c.width)), Math.max(1, Math.round((y1 - y0) * c.height))).data;
    return Array.from({ length: d.length / 4 }, (_, i) => (d[4 * i] + d[4 * i + 1] + d[4 * i + 2]) / 3);
  }, { paint, hex, region });
  const black = await grab('#000000'), white = await grab('#ffffff');
  const share = black.map((v, i) => (white[i] - v) / 255).sort((a, b) => a - b);
  return share[share.length >> 1];  // the median pixel
}

test('material alpha as the file says: BLEND at 0.3 lets 0.7 of the background through, MASK cuts it away, OPAQUE ignores it (three.js and Babylon.js)', { skip }, async () => {
  const want = { OPAQUE: [0, 0.03], BLEND: [0.6, 0.8], MASK: [0.97, 1] };
  for (const mode of Object.keys(want)) {
    await openViewer(`alpha_${mode}`);
    const mats = await page.evaluate(() => window.morphkitViewer.materials());
    for (const m of mats) {
      assert.equal(m.alphaMode, mode, m.name);
      assert.equal(m.transparent, mode === 'BLEND', `${m.name}: transparent`);
      assert.ok(Math.abs(m.opacity - 0.3) < 1e-6, `${m.name}: opacity ${m.opacity}`);
      assert.equal(m.alphaTest, mode === 'MASK' ? 0.5 : 0, `${m.name}: alphaTest`);
    }
    // The panel's Materials list says the same, one line per material.
    const info = (await page.textContent('#materials-info')).split('\n');
    const line = { OPAQUE: 'OPAQUE (alpha 0.3 ignored)', BLEND: 'BLEND, alpha 0.3', MASK: 'MASK, alpha 0.3, cut-off 0.5' }[mode];
    assert.deepEqual(info, mats.map((m) => `${m.name}: ${line}`));
    assert.equal(await page.textContent('#materials-summary'), `Materials: ${mats.length} ${mode}`);
    const region = await page.evaluate(() => {
      const [x0, y0, x1, y1] = window.morphkitViewer.screenBounds();
      const cx = (x0 + x1) / 2, cy = y0 + (y1 - y0) * 0.12;  // the forehead: skin only, nothing behind it
      return [cx - 0.03, cy - 0.03, cx + 0.03, cy + 0.03];
    });
    const three = await seeThrough('async (hex) => window.morphkitViewer.setBackground(hex)', region);
    const bm = await (async () => { await openBabylon(`alpha_${mode}`); return page.evaluate(() => window.babylonMaterials()); })();
    for (const m of bm.filter((x) => x.name !== 'default material')) {
      // Babylon's loader sets alpha 1 on an OPAQUE material (glTFLoader loadMaterialAlphaProperties).
      assert.ok(Math.abs(m.alpha - (mode === 'OPAQUE' ? 1 : 0.3)) < 1e-6, `Babylon ${m.name}: alpha ${m.alpha}`);
      assert.equal(m.transparencyMode, { OPAQUE: 0, MASK: 1, BLEND: 2 }[mode], `Babylon ${m.name}: transparencyMode`);
      assert.equal(m.blend, mode === 'BLEND', `Babylon ${m.name}: needAlphaBlending`);
      assert.equal(m.test, mode === 'MASK', `Babylon ${m.name}: needAlphaTesting`);
    }
    const babylon = await seeThrough('async (hex) => { window.babylonSetBackground(hex); await new Promise(requestAnimationFrame); }');
    console.log(`# ${mode}, alpha 0.3: background through the model ${three.toFixed(3)} (three.js), ${babylon.toFixed(3)} (Babylon.js); ` +
      `three.js materials: ${mats.map((m) => `${m.name} transparent=${m.transparent} opacity=${m.opacity.toFixed(2)} alphaTest=${m.alphaTest}`).join(', ')}`);
    const [lo, hi] = want[mode];
    assert.ok(three >= lo && three <= hi, `three.js ${mode}: ${three} not in [${lo}, ${hi}]`);
    assert.ok(babylon >= lo && babylon <= hi, `Babylon.js ${mode}: ${babylon} not in [${lo}, ${hi}]`);
  }
  assert.deepEqual(pageErrors, []);
});

test('a clip with a KHR_animation_pointer on a material plays in the three.js page (the needle plugin beside pointer_weights.js)', { skip }, async () => {
  await openViewer('pointer');
  const glb = readGlb(files.pointer);
  const s = glb.json.animations.at(-1).samplers[1];
  const input = readAccessor(glb, s.input), output = readAccessor(glb, s.output);
  let worst = 0;
  for (let f = 0; f <= 48; f += 4) {
    const got = await page.evaluate((f) => { window.morphkitViewer.seek('shine', f); return window.morphkitViewer.materials()[0].metalness; }, f);
    const w = evaluateSampler(input, output, 'LINEAR', 1, 0, f / 24);
    worst = Math.max(worst, Math.abs(got - w));
  }
  console.log(`# /materials/0/pbrMetallicRoughness/metallicFactor played by the page: largest difference to the sampler ${worst.toExponential(2)} over 13 frames`);
  assert.ok(worst <= 1e-6, `metalness off by ${worst}`);
  // The weights channel of the same clip still plays (pointer_weights.js and GLTFLoader's own).
  const inf = await page.evaluate(() => { window.morphkitViewer.seek('shine', 24); return window.morphkitViewer.namedInfluences(); });
  assert.ok(Math.abs(inf.happiness - 0.5) < 1e-6, JSON.stringify(inf));
  assert.deepEqual(pageErrors, []);
});
