// A small glTF file that morphkit did not make, for the editing tests (edit.test.mjs): a skinned
// mesh "Face" with two primitives (one textured), three morph targets (dense with NORMAL, sparse,
// POSITION only), CUBICSPLINE and STEP weight clips, a joint rotation clip, a second morph mesh
// "Hat", a camera, extras and an extension the validator does not know. Written the way another
// exporter would, with its own layout: interleaved vertex data, min/max everywhere required.
import { writeGlb } from '../hostile/glb.mjs';

// A valid 1x1 RGBA PNG.
export const PNG = Buffer.from(
  'iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==', 'base64');

export const FACE_TARGETS = ['smile', 'blink', 'puff'];
export const IBM = [
  1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
  1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1,
];

class Bin {
  constructor() { this.parts = []; this.length = 0; this.views = []; this.accessors = []; }
  view(buf, target, stride) {
    const pad = (4 - (this.length % 4)) % 4;
    if (pad) { this.parts.push(Buffer.alloc(pad)); this.length += pad; }
    const v = { buffer: 0, byteOffset: this.length, byteLength: buf.length };
    if (target) v.target = target;
    if (stride) v.byteStride = stride;
    this.parts.push(buf); this.length += buf.length;
    this.views.push(v);
    return this.views.length - 1;
  }
  accessor(a) { this.accessors.push(a); return this.accessors.length - 1; }
  floats(values, type, { target, bounds = false } = {}) {
    const comps = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 }[type];
    const a = { bufferView: this.view(Buffer.from(new Float32Array(values).buffer), target), componentType: 5126,
      count: values.length / comps, type };
    if (bounds) Object.assign(a, minmax(values, comps));
    return this.accessor(a);
  }
  bytes() { return Buffer.concat(this.parts); }
}

function minmax(values, comps) {
  const min = Array(comps).fill(Infinity), max = Array(comps).fill(-Infinity);
  for (let i = 0; i < values.length; i++) {
    const f = Math.fround(values[i]);
    min[i % comps] = Math.min(min[i % comps], f); max[i % comps] = Math.max(max[i % comps], f);
  }
  return { min, max };
}

// A 3x3 grid (9 vertices, 8 triangles) and a quad beside it (4 vertices).
const GRID = [];
for (let y = 0; y < 3; y++) for (let x = 0; x < 3; x++) GRID.push([x * 0.5 - 0.5, y * 0.5, 0]);
const GRID_TRIS = [];
for (let y = 0; y < 2; y++) for (let x = 0; x < 2; x++) {
  const a = y * 3 + x;
  GRID_TRIS.push(a, a + 1, a + 4, a, a + 4, a + 3);
}
const QUAD = [[0.8, 0, 0], [1.2, 0, 0], [1.2, 0.4, 0], [0.8, 0.4, 0]];
const QUAD_TRIS = [0, 1, 2, 0, 2, 3];

// Per-vertex deltas of each Face target on each primitive (deterministic).
export function faceDelta(target, prim, v) {
  if (target === 0) return [0.01 * (v + 1), 0.02 * ((v % 3) - 1), 0.005 * prim];
  if (target === 1) return prim === 0 && (v === 4 || v === 7) ? [0, -0.125, 0.0625] : [0, 0, 0];
  return [0, 0, prim === 1 ? 0.05 * (v % 2) : 0.03];
}

function sparse(bin, deltas) {
  const nz = [];
  for (let i = 0; i < deltas.length / 3; i++) if (deltas[3 * i] || deltas[3 * i + 1] || deltas[3 * i + 2]) nz.push(i);
  const values = nz.flatMap((i) => [deltas[3 * i], deltas[3 * i + 1], deltas[3 * i + 2]]);
  return bin.accessor({
    componentType: 5126, count: deltas.length / 3, type: 'VEC3', ...minmax(deltas, 3),
    sparse: { count: nz.length,
      indices: { bufferView: bin.view(Buffer.from(new Uint8Array(nz).buffer)), componentType: 5121 },
      values: { bufferView: bin.view(Buffer.from(new Float32Array(values).buffer)) } },
  });
}

function primitive(bin, positions, tris, prim, material, uv) {
  const n = positions.length;
  // Interleaved POSITION + NORMAL (stride 24), as many exporters write.
  const inter = new Float32Array(n * 6);
  positions.forEach((p, i) => inter.set([...p, 0, 0, 1], i * 6));
  const iv = bin.view(Buffer.from(inter.buffer), 34962, 24);
  const pos = bin.accessor({ bufferView: iv, byteOffset: 0, componentType: 5126, count: n, type: 'VEC3',
    ...minmax(positions.flat(), 3) });
  const nrm = bin.accessor({ bufferView: iv, byteOffset: 12, componentType: 5126, count: n, type: 'VEC3' });
  const joints = bin.accessor({ bufferView: bin.view(Buffer.from(new Uint8Array(positions.flatMap((p) => [0, 1, 0, 0]))), 34962),
    componentType: 5121, count: n, type: 'VEC4' });
  const weights = bin.floats(positions.flatMap((p) => { const w = 0.25 + 0.5 * Math.min(1, Math.max(0, p[1])); return [1 - w, w, 0, 0]; }), 'VEC4', { target: 34962 });
  const attributes = { POSITION: pos, NORMAL: nrm, JOINTS_0: joints, WEIGHTS_0: weights };
  if (uv) attributes.TEXCOORD_0 = bin.floats(positions.flatMap((p) => [p[0] + 0.5, 1 - p[1]]), 'VEC2', { target: 34962 });
  const indices = bin.accessor({ bufferView: bin.view(Buffer.from(new Uint16Array(tris).buffer), 34963),
    componentType: 5123, count: tris.length, type: 'SCALAR' });
  const targets = FACE_TARGETS.map((_, t) => {
    const d = positions.flatMap((_, v) => faceDelta(t, prim, v));
    if (t === 1 && d.some((x) => x !== 0)) return { POSITION: sparse(bin, d) };
    const target = { POSITION: bin.floats(d, 'VEC3', { target: 34962, bounds: true }) };
    if (t === 0) target.NORMAL = bin.floats(positions.flatMap(() => [0, 0, 0]), 'VEC3', { target: 34962 });
    return target;
  });
  return { attributes, indices, material, targets };
}

// Writes the fixture as .glb; returns its JSON (for expectations). `vendor`: with the extension
// VENDOR_custom_data (which `targets` must assume names targets by index).
export function writeSkinnedFixture(file, { vendor = true } = {}) {
  const bin = new Bin();
  const face = { name: 'Face', primitives: [primitive(bin, GRID, GRID_TRIS, 0, 0, true), primitive(bin, QUAD, QUAD_TRIS, 1, 1, false)],
    weights: [0, 0, 0], extras: { targetNames: FACE_TARGETS, author: 'edit_fixture' } };
  const hatPos = [[0, 1, 0], [0.2, 1, 0], [0, 1.2, 0]];
  const hat = { name: 'Hat', primitives: [{
    attributes: { POSITION: bin.floats(hatPos.flat(), 'VEC3', { target: 34962, bounds: true }) },
    targets: [{ POSITION: bin.floats([0, 0.1, 0, 0, 0.1, 0, 0, 0.1, 0], 'VEC3', { target: 34962, bounds: true }) }] }],
    extras: { targetNames: ['tall'] } };
  const ibm = bin.floats(IBM, 'MAT4');
  const image = bin.view(PNG);
  // Clips: blink (CUBICSPLINE weights), talk (STEP weights + joint translation), wave (joint rotation).
  const t3 = bin.floats([0, 0.5, 1], 'SCALAR', { bounds: true });
  const cubic = [];  // per key: in (3), value (3), out (3)
  [[0, 0, 0], [0.2, 1, 0.1], [0, 0, 0]].forEach((v, k) => cubic.push(0, k === 1 ? -1 : 0.5, 0, ...v, 0, k === 0 ? 2 : 0, 0));
  const blinkOut = bin.floats(cubic, 'SCALAR');
  const stepOut = bin.floats([0, 0, 0, 1, 0, 0.5, 0, 0, 1], 'SCALAR');
  const moveOut = bin.floats([0, 1, 0, 0, 1.1, 0, 0, 1, 0], 'VEC3');
  const rotOut = bin.floats([0, 0, 0, 1, 0, 0, 0.3826834, 0.9238795, 0, 0, 0, 1], 'VEC4');
  const hatW = bin.floats([0, 1, 0], 'SCALAR');
  const json = {
    asset: { version: '2.0', generator: 'edit_fixture.mjs (not morphkit)', extras: { note: 'kept' } },
    extensionsUsed: ['VENDOR_custom_data'],
    scene: 0,
    scenes: [{ nodes: [0, 1, 3, 4], name: 'Scene' }],
    nodes: [
      { name: 'FaceNode', mesh: 0, skin: 0, extras: { keep: [1, 2, 3] } },
      { name: 'Root', children: [2], extensions: { VENDOR_custom_data: { answer: 42 } } },
      { name: 'Head', translation: [0, 1, 0] },
      { name: 'HatNode', mesh: 1, translation: [0, 0.5, 0] },
      { name: 'Cam', camera: 0, translation: [0, 0.5, 3] },
    ],
    skins: [{ joints: [1, 2], inverseBindMatrices: ibm, skeleton: 1, name: 'Rig' }],
    cameras: [{ type: 'perspective', perspective: { yfov: 0.8, znear: 0.01, aspectRatio: 1.5 } }],
    meshes: [face, hat],
    materials: [
      { name: 'skin', pbrMetallicRoughness: { baseColorTexture: { index: 0 }, baseColorFactor: [1, 0.8, 0.7, 1], metallicFactor: 0 } },
      { name: 'lips', pbrMetallicRoughness: { baseColorFactor: [0.7, 0.2, 0.2, 1], metallicFactor: 0, roughnessFactor: 0.5 } },
    ],
    textures: [{ source: 0, sampler: 0 }],
    samplers: [{ magFilter: 9729, minFilter: 9987 }],
    images: [{ bufferView: image, mimeType: 'image/png', name: 'skin' }],
    animations: [
      { name: 'blink', samplers: [{ input: t3, output: blinkOut, interpolation: 'CUBICSPLINE' }],
        channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }] },
      { name: 'talk', samplers: [{ input: t3, output: stepOut, interpolation: 'STEP' }, { input: t3, output: moveOut }],
        channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }, { sampler: 1, target: { node: 2, path: 'translation' } }] },
      { name: 'wave', samplers: [{ input: bin.floats([0, 1, 2], 'SCALAR', { bounds: true }), output: rotOut }],
        channels: [{ sampler: 0, target: { node: 2, path: 'rotation' } }] },
      { name: 'hatbob', samplers: [{ input: t3, output: hatW }], channels: [{ sampler: 0, target: { node: 3, path: 'weights' } }] },
    ],
  };
  if (!vendor) {
    delete json.extensionsUsed;
    delete json.nodes[1].extensions;
  }
  json.bufferViews = bin.views;
  json.accessors = bin.accessors;
  const body = bin.bytes();
  json.buffers = [{ byteLength: body.length }];
  writeGlb(file, json, body);
  return json;
}

// One mesh, one triangle, no morph targets yet (a file that is to get its first ones).
export function writeTriangle(file) {
  const bin = new Bin();
  const pos = [0, 0, 0, 1, 0, 0, 0, 1, 0];
  const json = {
    asset: { version: '2.0', generator: 'edit_fixture.mjs (not morphkit)' },
    scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0, name: 'Tri' }],
    meshes: [{ name: 'Tri', primitives: [{ attributes: { POSITION: bin.floats(pos, 'VEC3', { target: 34962, bounds: true }) } }] }],
  };
  json.bufferViews = bin.views;
  json.accessors = bin.accessors;
  const body = bin.bytes();
  json.buffers = [{ byteLength: body.length }];
  writeGlb(file, json, body);
  return json;
}
