// --compress draco end to end (docs/compression.md): KHR_draco_mesh_compression for the base mesh,
// vertex order kept, targets plain. Every output passes the Khronos validator; in real headless
// Chromium (Debian's, via tools/viewer/browser.mjs) three.js's GLTFLoader + DRACOLoader (workers,
// wasm) decodes it, and its base positions and morph deltas, matched by vertex index, stay within
// Draco's quantisation bound of morphkit's own float build. --quantize with draco is refused.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, writeFileSync, statSync, rmSync } from 'node:fs';
import path from 'node:path';
import { build, assertValid, morphkit, tempDir, HEAD, ICT, ictSkip } from './lib.mjs';
import { startServer } from '../../tools/viewer/serve.mjs';
import { launch, waitLoaded } from '../../tools/viewer/browser.mjs';

const haveDraco = /draco/.test(morphkit('build', '--help').stdout || '');
const dracoSkip = haveDraco ? false : 'skipped: this morphkit has no --compress draco';
const headSkip = dracoSkip || (existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet');
const POSITION_BITS = 16; // DracoSettings::positionBits (lib/src/compress/compress.hpp)

const dir = tempDir('morphkit-draco-');
let srv, browser, page;
const pageErrors = [];

before(async () => {
  if (headSkip) return;
  srv = await startServer({ port: 0 });  // each file is added by srv.addModel (the server serves only those)
  browser = await launch({ width: 640, height: 480 });
  page = browser.page;
  page.on('pageerror', (e) => pageErrors.push(String(e?.stack ?? e)));
  await page.goto(`${srv.url}tools/viewer/index.html`);
  await page.waitForFunction(() => !!window.morphkitViewer);
});

after(async () => {
  await browser?.close();
  await srv?.close();
  rmSync(dir, { recursive: true, force: true });
});

// three.js in the page (the viewer's import map, the Draco decoder from three's addons): per
// primitive, in file order, base positions and each target's position deltas (morphTargetsRelative).
async function decodeInBrowser(file) {
  return page.evaluate(async (url) => {
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { DRACOLoader } = await import('three/addons/loaders/DRACOLoader.js');
    const loader = new GLTFLoader();
    const draco = new DRACOLoader();
    draco.setDecoderPath('/node_modules/three/examples/jsm/libs/draco/');
    loader.setDRACOLoader(draco);
    const bytes = await (await fetch(url)).arrayBuffer();
    const gltf = await loader.parseAsync(bytes, '');
    draco.dispose();
    const meshes = [];
    gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
    const read = (a) => { const out = []; for (let i = 0; i < a.count; i++) out.push(a.getX(i), a.getY(i), a.getZ(i)); return out; };
    return meshes.map((m) => {
      const g = m.geometry;
      return { base: read(g.attributes.position), deltas: (g.morphAttributes.position ?? []).map(read),
               relative: g.morphTargetsRelative, index: g.index ? Array.from(g.index.array) : null };
    });
  }, srv.addModel(file));
}

function extent(base) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < base.length; i++) { lo[i % 3] = Math.min(lo[i % 3], base[i]); hi[i % 3] = Math.max(hi[i % 3], base[i]); }
  return Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// Compares a Draco decode with the float decode, vertex by vertex: base and base + delta within
// half a quantisation step of that primitive (+ float rounding), indices identical.
function compare(got, ref, label) {
  assert.equal(got.length, ref.length, `${label}: primitive count`);
  let worst = 0, worstRatio = 0;
  got.forEach((p, k) => {
    const r = ref[k];
    assert.equal(p.base.length, r.base.length, `${label} primitive ${k}: vertex count`);
    assert.deepEqual(p.index, r.index, `${label} primitive ${k}: indices differ`);
    assert.equal(p.deltas.length, r.deltas.length, `${label} primitive ${k}: target count`);
    assert.ok(p.relative && r.relative);
    const mag = Math.max(...r.base.map(Math.abs));
    const bound = extent(r.base) / (2 ** POSITION_BITS - 1) / 2 + 8 * 1.2e-7 * mag;
    for (let i = 0; i < r.base.length; i++) {
      const e = Math.abs(p.base[i] - r.base[i]);
      worst = Math.max(worst, e);
      worstRatio = Math.max(worstRatio, e / bound);
      assert.ok(e <= bound, `${label} primitive ${k} vertex ${Math.floor(i / 3)}: base off by ${e} > ${bound}`);
      for (let t = 0; t < r.deltas.length; t++) {
        const m = Math.abs(p.base[i] + p.deltas[t][i] - (r.base[i] + r.deltas[t][i]));
        assert.ok(m <= bound + 4 * 1.2e-7 * mag, `${label} primitive ${k} target ${t} vertex ${Math.floor(i / 3)}: morphed off by ${m}`);
      }
    }
    r.deltas.forEach((d, t) => assert.deepEqual(p.deltas[t], d, `${label} primitive ${k} target ${t}: deltas are not the float build's`));
  });
  return { worst, worstRatio };
}

async function dracoMatrix(inputArgs, name) {
  const out = (m) => path.join(dir, `${name}-${m}.glb`);
  build(...inputArgs, '--sparse', 'never', '-o', out('float'));
  for (const sparse of ['never', 'auto']) {
    const r = build(...inputArgs, '--sparse', sparse, '--compress', 'draco', '-o', out(`${sparse}-draco`));
    assert.match(r.stdout, /size: input \d+ bytes, output \d+ bytes: geometry \d+ targets \d+/);
  }
  assertValid(out('never-draco'), out('auto-draco'));
  assert.ok(statSync(out('auto-draco')).size <= statSync(out('never-draco')).size, '--sparse auto larger than never');
  const ref = await decodeInBrowser(out('float'));
  for (const sparse of ['never', 'auto']) {
    const file = out(`${sparse}-draco`);
    const got = await decodeInBrowser(file);
    const r = compare(got, ref, `${name} ${sparse}-draco`);
    console.log(`# ${name} sparse ${sparse} draco: ${statSync(file).size} bytes (float ${statSync(out('float')).size}); ` +
                `worst base error ${r.worst.toExponential(3)} = ${(r.worstRatio * 100).toFixed(1)}% of the bound`);
    assert.ok(r.worst > 0, 'Draco positions should be quantised, not exact');
  }
  // The viewer loads it too, with its sliders.
  await page.goto(`${srv.url}tools/viewer/index.html?src=${encodeURIComponent(`/model/${path.basename(out('auto-draco'))}`)}`);
  const v = await waitLoaded(page, 1);
  assert.equal(v.status, 'loaded', v.error);
  // inspect reads Draco files (tinygltf decodes them) and counts the bitstream as geometry.
  const a = morphkit('inspect', out('float'), '--json'), b = morphkit('inspect', out('never-draco'), '--json');
  assert.equal(b.code, 0, b.stderr);
  const ja = JSON.parse(a.stdout), jb = JSON.parse(b.stdout);
  assert.ok(jb.extensionsUsed.includes('KHR_draco_mesh_compression'));
  assert.deepEqual(jb.meshes[0].primitives.map((p) => p.vertices), ja.meshes[0].primitives.map((p) => p.vertices));
  assert.deepEqual(jb.meshes[0].targets.map((t) => t.name), ja.meshes[0].targets.map((t) => t.name));
  assert.ok(jb.bytes.geometry < ja.bytes.geometry / 2, `Draco geometry ${jb.bytes.geometry} vs float ${ja.bytes.geometry}`);
  assert.equal(jb.bytes.targets, ja.bytes.targets, 'targets are the float build\'s plain accessors');
  assert.ok(Object.values(jb.bytes).reduce((x, y) => x + y, 0) <= jb.fileBytes);
  assert.deepEqual(pageErrors, []);
}

test('head sample --compress draco: validates, decodes in Chromium within the bound, vertex order kept', { skip: headSkip }, async () => {
  await dracoMatrix([path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD], 'head');
});

test('ICT rig --scale 0.01 --compress draco: validates, decodes in Chromium within the bound', { skip: headSkip || ictSkip }, async () => {
  await dracoMatrix([path.join(ICT, 'generic_neutral_mesh.obj'), '--targets-dir', ICT, '--scale', '0.01'], 'ict');
});

test('--compress draco with --quantize is a usage error, and nothing is written', { skip: headSkip }, () => {
  const out = path.join(dir, 'refused.glb');
  const r = morphkit('build', path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--quantize', '--compress', 'draco', '-o', out);
  assert.notEqual(r.code, 0);
  assert.match(r.stderr, /--compress draco cannot be combined with --quantize/);
  assert.equal(existsSync(out), false);
});
