// KHR_texture_basisu in tools/js/validate.mjs (and so `morphkit validate`): the pinned
// glTF-Validator does not know the extension, so tools/js/basisu_check.mjs checks KTX2 images
// against the extension's rules and answers for the validator's two messages on each. These tests
// show that a good file passes with the validator's messages kept in the report, and that each
// rule the check makes fails a file that breaks it.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';
import { read as readKtx2, write as writeKtx2 } from 'ktx-parse';
import { encodeToKTX2 } from 'ktx2-encoder';
import { ROOT, HEAD, build, tempDir, morphkit } from './lib.mjs';
import { readGlb, writeGlb } from '../../tools/viewer/glb.mjs';

const skip = existsSync(path.join(HEAD, 'neutral.obj')) ? false : `skipped: ${HEAD} is absent`;
const dir = tempDir('morphkit-basisu-');
const good = path.join(dir, 'facecap-like.glb');

function validate(file) {
  const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/validate.mjs'), '--json', file], { encoding: 'utf8' });
  return { status: r.status, report: JSON.parse(r.stdout)[0] };
}
const codes = (report, severity) => report.issues.messages.filter((m) => m.severity === severity).map((m) => `${m.code} ${m.pointer}`).sort();

// The good file with its KTX2 image (image 0, the last bufferView) replaced, and JSON edits.
function variant(name, { ktx2, edit } = {}) {
  const glb = readGlb(good);
  if (ktx2) {
    const bv = glb.json.bufferViews[glb.json.images[0].bufferView];
    const bin = Buffer.concat([glb.bin.subarray(0, bv.byteOffset), Buffer.from(ktx2)]);
    bv.byteLength = ktx2.length;
    glb.bin = bin;
    glb.json.buffers[0].byteLength = bin.length;
  }
  edit?.(glb.json);
  const file = path.join(dir, `${name}.glb`);
  writeGlb(file, glb);
  return file;
}
const goodKtx2 = () => {
  const { json, bin } = readGlb(good);
  const bv = json.bufferViews[json.images[0].bufferView];
  return readKtx2(bin.subarray(bv.byteOffset, bv.byteOffset + bv.byteLength));
};
const solid = (w, h) => ({ width: w, height: h, data: new Uint8Array(w * h * 4).fill(200) });

test('a good KTX2 file: 0 errors, 0 warnings; the validator\'s two messages are kept as replaced, the raw validator still gives them', { skip }, async () => {
  const plain = path.join(dir, 'plain.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '12', '--quantize', '--compress', 'meshopt', '-o', plain);
  const made = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/make_facecap_like.mjs'), plain, good], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  const { status, report } = validate(good);
  assert.equal(status, 0, JSON.stringify(report.issues.messages));
  assert.deepEqual(codes(report, 0), []);
  assert.deepEqual(codes(report, 1), []);
  assert.ok(codes(report, 2).includes('BASISU_CHECKED /images/0'));
  const replaced = report.replacedByBasisuCheck.map((m) => `${m.code} ${m.pointer}`).sort();
  assert.deepEqual(replaced, ['IMAGE_UNRECOGNIZED_FORMAT /images/0', 'VALUE_NOT_IN_LIST /images/0/mimeType']);
  // What the validator itself says, unchanged: exactly those two warnings and no error.
  const raw = await validator.validateBytes(new Uint8Array(readFileSync(good)), { maxIssues: 0 });
  assert.equal(raw.issues.numErrors, 0);
  assert.deepEqual(raw.issues.messages.filter((m) => m.severity === 1).map((m) => `${m.code} ${m.pointer}`).sort(), replaced);
  // morphkit validate gives the same verdict.
  const cli = morphkit('validate', good);
  assert.equal(cli.code, 0, cli.stdout + cli.stderr);
  assert.match(cli.stdout, /facecap-like\.glb: 0 errors, 0 warnings/);
  assert.match(cli.stdout, /2 glTF-Validator message\(s\) on KTX2 images answered by the KHR_texture_basisu check/);
});

test('each KHR_texture_basisu rule fails a file that breaks it', { skip }, async () => {
  assert.ok(existsSync(good), 'made by the test above');
  const cases = [];
  // Dimensions not multiples of 4 (a 62 x 62 ETC1S image).
  const odd = await encodeToKTX2(new Uint8Array(1), { isUASTC: false, generateMipmap: true, imageDecoder: async () => solid(62, 62) });
  cases.push(['dims', { ktx2: odd }, 0, 'BASISU_DIMENSIONS /images/0']);
  // Base colour stored with the linear transfer function.
  const linear = goodKtx2();
  linear.dataFormatDescriptor[0].transferFunction = 1;
  cases.push(['linear', { ktx2: writeKtx2(linear) }, 0, 'BASISU_COLOR_SPACE /images/0']);
  // Swizzle metadata other than rgba.
  const swz = goodKtx2();
  swz.keyValue.KTXswizzle = 'bgra';
  cases.push(['swizzle', { ktx2: writeKtx2(swz) }, 0, 'BASISU_SWIZZLE /images/0']);
  // An array texture.
  const arr = goodKtx2();
  arr.layerCount = 2;
  cases.push(['array', { ktx2: writeKtx2(arr) }, 0, 'BASISU_NOT_2D /images/0']);
  // Not a KTX2 file at all.
  cases.push(['garbage', { ktx2: Buffer.from('this is not a KTX2 file, just text of some length') }, 0, 'BASISU_KTX2_INVALID /images/0']);
  // No fallback source, and the extension not required.
  cases.push(['notrequired', { edit: (j) => { j.extensionsRequired = j.extensionsRequired.filter((e) => e !== 'KHR_texture_basisu'); if (!j.extensionsRequired.length) delete j.extensionsRequired; } },
    0, 'BASISU_NOT_REQUIRED /textures/0']);
  // A source that is not an image.
  cases.push(['source', { edit: (j) => { j.textures[0].extensions.KHR_texture_basisu.source = 7; } }, 0, 'BASISU_SOURCE /textures/0/extensions/KHR_texture_basisu/source']);
  // One level only while the sampler minifies with mipmaps: a warning (the spec says SHOULD).
  const flat = await encodeToKTX2(new Uint8Array(1), { isUASTC: false, generateMipmap: false, imageDecoder: async () => solid(64, 64) });
  cases.push(['nomips', { ktx2: flat }, 1, 'BASISU_MIP_PYRAMID /images/0']);
  // Hostile JSON: the image the extension names is not an object, and a bufferView out of range.
  cases.push(['nullimage', { edit: (j) => { j.images[0] = null; } }, 0, 'BASISU_IMAGE /images/0']);
  cases.push(['badview', { edit: (j) => { j.images[0].bufferView = 9999; } }, 0, 'BASISU_IMAGE_DATA /images/0']);
  for (const [name, how, severity, expected] of cases) {
    const { status, report } = validate(variant(name, how));
    assert.equal(status, 1, `${name}: ${JSON.stringify(report.issues.messages)}`);
    assert.ok(codes(report, severity).includes(expected), `${name}: ${JSON.stringify(codes(report, severity))}`);
  }
  // morphkit validate: exit 3, the rule named as the check's, not the validator's.
  const cli = morphkit('validate', path.join(dir, 'dims.glb'));
  assert.equal(cli.code, 3, cli.stderr);
  assert.match(cli.stderr, /^morphkit: error: .*dims\.glb: KHR_texture_basisu check: \/images\/0: BASISU_DIMENSIONS: .*62 x 62/m);
  // An unreadable image is not answered for: the validator's own two warnings stay in the counts.
  const { report } = validate(path.join(dir, 'garbage.glb'));
  assert.deepEqual(report.replacedByBasisuCheck, []);
  assert.ok(codes(report, 1).includes('IMAGE_UNRECOGNIZED_FORMAT /images/0'), JSON.stringify(codes(report, 1)));
});

test('a .gltf with its .bin and an external .ktx2 image: the check reads the image beside the file', { skip }, () => {
  assert.ok(existsSync(good), 'made by the first test');
  const { json, bin } = readGlb(good);
  const image = json.images[0], bv = json.bufferViews[image.bufferView];
  writeFileSync(path.join(dir, 'skin.ktx2'), bin.subarray(bv.byteOffset, bv.byteOffset + bv.byteLength));
  writeFileSync(path.join(dir, 'split.bin'), bin);
  json.buffers[0].uri = 'split.bin';
  json.images[0] = { uri: 'skin.ktx2', mimeType: 'image/ktx2', name: image.name };  // its bufferView stays, unused
  const gltf = path.join(dir, 'split.gltf');
  writeFileSync(gltf, JSON.stringify(json));
  const { status, report } = validate(gltf);
  assert.equal(status, 0, JSON.stringify(report.issues.messages.filter((m) => m.severity <= 1)));
  assert.ok(codes(report, 2).includes('BASISU_CHECKED /images/0'));
  // The image file missing: the check says so as an error naming the file.
  writeFileSync(gltf, JSON.stringify({ ...json, images: [{ ...json.images[0], uri: 'gone.ktx2' }] }));
  const gone = validate(gltf);
  assert.equal(gone.status, 1);
  assert.ok(gone.report.issues.messages.some((m) => m.code === 'BASISU_IMAGE_DATA' && /gone\.ktx2/.test(m.message)),
    JSON.stringify(gone.report.issues.messages));
});
