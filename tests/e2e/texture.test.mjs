// A real map_Kd texture end to end: a small rig whose two materials use the same PNG and whose
// third has none. The image is embedded once, validates (the validator reads the PNG header),
// survives --drop-unused-texcoords on the textured primitive only, decides what --merge-materials
// merges (same image and colour), and reads back byte for byte.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { build, assertValid, threeLoad, tempDir } from './lib.mjs';
import { readCompactGlb } from './glbdecode.mjs';

// 2 x 2 RGBA PNG (a valid file: signature, IHDR, IDAT, IEND).
const PNG = Buffer.from(
  'iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAYAAABytg0kAAAAE0lEQVR4nGP4z8DwHwwZGP6DAQBJyAn3FGMynQAAAABJRU5ErkJggg==',
  'base64');

function rig(dir) {
  writeFileSync(path.join(dir, 'skin.png'), PNG);
  writeFileSync(path.join(dir, 'm.mtl'),
    'newmtl skinA\nKd 1 1 1\nmap_Kd skin.png\nnewmtl skinB\nKd 1 1 1\nmap_Kd skin.png\nnewmtl plain\nKd 0.5 0.5 0.5\n');
  const obj = (lift) => 'mtllib m.mtl\n' +
    `v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 ${lift}\nv 2 0 0\nv 2 1 0\n` +
    'vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n' +
    'usemtl skinA\nf 1/1 2/2 3/3\nusemtl skinB\nf 2/2 4/4 3/3\nusemtl plain\nf 2/2 5/1 6/3\nf 2/2 6/3 4/4\n';
  writeFileSync(path.join(dir, 'neutral.obj'), obj(0));
  writeFileSync(path.join(dir, 'up.obj'), obj(0.5));
  return [path.join(dir, 'neutral.obj'), '--target', `up=${path.join(dir, 'up.obj')}`];
}

test('map_Kd: one embedded PNG for two materials, valid, kept by --drop-unused-texcoords, merged by --merge-materials',
  async () => {
    const dir = tempDir('morphkit-texture-');
    const args = rig(dir);
    const files = {};
    const modes = {
      plain: [],
      drop: ['--drop-unused-texcoords'],
      merged: ['--drop-unused-texcoords', '--merge-materials', '--quantize', '--compress', 'meshopt'],
    };
    for (const [name, extra] of Object.entries(modes)) {
      files[name] = path.join(dir, `${name}.glb`);
      const r = build(...args, ...extra, '-o', files[name]);
      assert.doesNotMatch(r.stderr, /texture .* (not found|ignored)/, r.stderr);
    }
    assertValid(...Object.values(files));
    for (const [name, file] of Object.entries(files)) {
      const glb = await readCompactGlb(file);
      const { json, views } = glb;
      assert.equal(json.images.length, 1, `${name}: the shared PNG is embedded once`);
      assert.equal(json.images[0].mimeType, 'image/png');
      assert.ok(views[json.images[0].bufferView].equals(PNG), `${name}: the image bytes are the file's`);
      const prims = json.meshes[0].primitives.map((p) => ({ p, m: json.materials[p.material] }));
      const textured = prims.filter(({ m }) => m.pbrMetallicRoughness.baseColorTexture !== undefined);
      const untextured = prims.filter(({ m }) => m.pbrMetallicRoughness.baseColorTexture === undefined);
      assert.ok(textured.every(({ p }) => p.attributes.TEXCOORD_0 !== undefined), `${name}: textured primitives keep UVs`);
      assert.equal(untextured.length, 1);
      assert.equal(untextured[0].p.attributes.TEXCOORD_0 === undefined, name !== 'plain',
        `${name}: the untextured primitive's UVs`);
      assert.equal(textured.length, name === 'merged' ? 1 : 2);
      if (name === 'merged') assert.deepEqual(textured[0].m.extras?.mergedFrom, ['skinB']);
      assert.deepEqual(threeLoad(file).meshes[0].targetNames, ['up']);
    }
  });
