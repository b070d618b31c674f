#!/usr/bin/env node
// Writes a tiny hand-made glTF test asset: one triangle with 2 morph targets
// (names in mesh.extras.targetNames), mesh.weights [0, 0], and two weight
// animations: "linear" (LINEAR sampler) and "cubic" (CUBICSPLINE sampler).
//
//   node tools/js/make_fixture.mjs OUT.glb     (one binary file)
//   node tools/js/make_fixture.mjs OUT.gltf    (OUT.gltf + OUT.bin, to test external buffers)
//
// The curve data is exported so tests can evaluate the expected weights
// analytically without parsing the file.
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

export const TARGET_NAMES = ['jawOpen', 'eyeBlink_L'];

export const LINEAR = {
  times: [0, 0.5, 1.25],
  // One row of N weights per key. First and last rows differ from each other
  // and from mesh.weights, so tests can tell which one a player shows.
  values: [[0.3, 0.1], [1, 0.25], [0.2, 1]],
};

// CUBICSPLINE: per key, N in-tangents a, N values v, N out-tangents b.
// Tangents are per second (the evaluator multiplies them by the key interval).
// First in-tangent and last out-tangent are zero, as the spec recommends.
export const CUBIC = {
  times: [0, 0.75, 1.5],
  keys: [
    { a: [0, 0], v: [0.5, 0], b: [2, -1] },
    { a: [1, 0.5], v: [1, 0.5], b: [-1, 0.5] },
    { a: [0, 0], v: [0, 1], b: [0, 0] },
  ],
};

const POSITIONS = [0, 0, 0, 1, 0, 0, 0, 1, 0];
const TARGETS = [
  [0, -0.1, 0, 0, -0.1, 0, 0, 0, 0], // jawOpen: lower edge moves down
  [0, 0, 0, 0, 0, 0, 0, -0.5, 0.1], // eyeBlink_L: top vertex moves
];

function minMax(data, n) {
  const min = Array(n).fill(Infinity), max = Array(n).fill(-Infinity);
  data.forEach((x, i) => { min[i % n] = Math.min(min[i % n], x); max[i % n] = Math.max(max[i % n], x); });
  return { min: min.map(Math.fround), max: max.map(Math.fround) };
}

export function buildFixture() {
  const chunks = [];
  let byteLength = 0;
  const bufferViews = [], accessors = [];
  // Every array is float32 and starts 4-byte aligned, so no padding is needed.
  // Vertex data gets target ARRAY_BUFFER; animation data must have no target.
  function add(data, type, ncomp, { vertex = false, bounds = false } = {}) {
    const f = new Float32Array(data);
    chunks.push(Buffer.from(f.buffer));
    bufferViews.push({ buffer: 0, byteOffset: byteLength, byteLength: f.byteLength, ...(vertex ? { target: 34962 } : {}) });
    byteLength += f.byteLength;
    accessors.push({ bufferView: bufferViews.length - 1, componentType: 5126, count: f.length / ncomp, type,
      ...(bounds ? minMax(data, ncomp) : {}) });
    return accessors.length - 1;
  }
  const pos = add(POSITIONS, 'VEC3', 3, { vertex: true, bounds: true });
  const targets = TARGETS.map((t) => ({ POSITION: add(t, 'VEC3', 3, { vertex: true, bounds: true }) }));
  const linIn = add(LINEAR.times, 'SCALAR', 1, { bounds: true });
  const linOut = add(LINEAR.values.flat(), 'SCALAR', 1);
  const cubIn = add(CUBIC.times, 'SCALAR', 1, { bounds: true });
  const cubOut = add(CUBIC.keys.flatMap((k) => [...k.a, ...k.v, ...k.b]), 'SCALAR', 1);

  const anim = (name, input, output, interpolation) => ({
    name,
    samplers: [{ input, output, interpolation }],
    channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }],
  });
  const gltf = {
    asset: { version: '2.0', generator: 'morphkit tools/js/make_fixture.mjs' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ name: 'face', mesh: 0 }],
    meshes: [{
      name: 'faceMesh',
      primitives: [{ attributes: { POSITION: pos }, targets }],
      weights: [0, 0],
      extras: { targetNames: TARGET_NAMES },
    }],
    animations: [anim('linear', linIn, linOut, 'LINEAR'), anim('cubic', cubIn, cubOut, 'CUBICSPLINE')],
    buffers: [{ byteLength }],
    bufferViews,
    accessors,
  };
  return { gltf, bin: Buffer.concat(chunks) };
}

// GLB container: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros.
export function toGlb(gltf, bin) {
  const pad4 = (buf, fill) => Buffer.concat([buf, Buffer.alloc((4 - (buf.length % 4)) % 4, fill)]);
  const json = pad4(Buffer.from(JSON.stringify(gltf)), 0x20);
  const body = pad4(bin, 0);
  const chunk = (type, data) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(data.length, 0);
    h.writeUInt32LE(type, 4);
    return [h, data];
  };
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0); // 'glTF'
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + json.length + 8 + body.length, 8);
  return Buffer.concat([header, ...chunk(0x4e4f534a /* JSON */, json), ...chunk(0x004e4942 /* BIN */, body)]);
}

export function writeFixture(out) {
  const { gltf, bin } = buildFixture();
  if (out.endsWith('.gltf')) {
    const binName = path.basename(out, '.gltf') + '.bin';
    gltf.buffers[0].uri = encodeURIComponent(binName);
    writeFileSync(path.join(path.dirname(out), binName), bin);
    writeFileSync(out, JSON.stringify(gltf, null, 2) + '\n');
  } else {
    writeFileSync(out, toGlb(gltf, bin));
  }
}

if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) {
  const out = process.argv[2];
  if (!out || process.argv.length > 3) {
    console.error('usage: node tools/js/make_fixture.mjs OUT.glb|OUT.gltf');
    process.exit(2);
  }
  writeFixture(out);
}
