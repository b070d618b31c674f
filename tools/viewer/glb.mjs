// Small GLB helpers for the viewer's tests and renderer (Node): read and write a .glb, read
// accessors, evaluate a weights sampler per glTF 2.0 (Appendix C), and add a weight clip to a file.
// Independent of the C++ code on purpose: the tests compare the browser against this.
import { readFileSync, writeFileSync } from 'node:fs';

const GLB_MAGIC = 0x46546c67, JSON_CHUNK = 0x4e4f534a, BIN_CHUNK = 0x004e4942;

export function readGlb(file) {
  return parseGlb(readFileSync(file), file);
}

// The same from a .glb file's bytes (a Buffer); `file` names it in errors.
export function parseGlb(b, file = '<glb>') {
  if (b.length < 20 || b.readUInt32LE(0) !== GLB_MAGIC) throw new Error(`${file}: not a GLB file`);
  let at = 12, json = null, bin = Buffer.alloc(0);
  while (at + 8 <= b.length) {
    const len = b.readUInt32LE(at), type = b.readUInt32LE(at + 4);
    const data = b.subarray(at + 8, at + 8 + len);
    if (type === JSON_CHUNK) json = JSON.parse(data.toString('utf8'));
    else if (type === BIN_CHUNK) bin = Buffer.from(data);
    at += 8 + len;
  }
  if (!json) throw new Error(`${file}: GLB without a JSON chunk`);
  return { json, bin };
}

export function writeGlb(file, { json, bin }) {
  const pad = (buf, byte) => Buffer.concat([buf, Buffer.alloc((4 - (buf.length % 4)) % 4, byte)]);
  const j = pad(Buffer.from(JSON.stringify(json), 'utf8'), 0x20);
  const b = pad(bin, 0);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(GLB_MAGIC, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + j.length + (b.length ? 8 + b.length : 0), 8);
  const chunk = (type, data) => { const h = Buffer.alloc(8); h.writeUInt32LE(data.length, 0); h.writeUInt32LE(type, 4); return [h, data]; };
  writeFileSync(file, Buffer.concat([header, ...chunk(JSON_CHUNK, j), ...(b.length ? chunk(BIN_CHUNK, b) : [])]));
}

const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const READ = {
  5126: [4, (b, o) => b.readFloatLE(o), 1],
  5121: [1, (b, o) => b.readUInt8(o), 255],
  5123: [2, (b, o) => b.readUInt16LE(o), 65535],
  5120: [1, (b, o) => b.readInt8(o), 127],
  5122: [2, (b, o) => b.readInt16LE(o), 32767],
  5125: [4, (b, o) => b.readUInt32LE(o), 1],
};

// Accessor `index` as a flat array of numbers (normalized integers mapped to [0,1] / [-1,1]).
export function readAccessor({ json, bin }, index) {
  const a = json.accessors[index];
  const comps = COMPONENTS[a.type];
  // `count` elements of `n` components from a bufferView (+ offset), normalized per the accessor.
  const view = (viewIndex, offset, count, n, type, normalized) => {
    const [sz, rd, nm] = READ[type];
    const v = json.bufferViews[viewIndex];
    const stride = v.byteStride || sz * n;
    const base = (v.byteOffset || 0) + offset;
    const values = new Float64Array(count * n);
    for (let i = 0; i < count; i++)
      for (let c = 0; c < n; c++) {
        const x = rd(bin, base + i * stride + c * sz);
        values[i * n + c] = normalized ? Math.max(x / nm, -1) : x;
      }
    return values;
  };
  const out = a.bufferView === undefined ? new Float64Array(a.count * comps)  // no bufferView: zeros
    : view(a.bufferView, a.byteOffset || 0, a.count, comps, a.componentType, a.normalized);
  if (a.sparse) {  // sparse values replace elements of the base array (glTF 2.0, "Sparse Accessors")
    const s = a.sparse;
    const idx = view(s.indices.bufferView, s.indices.byteOffset || 0, s.count, 1, s.indices.componentType, false);
    const val = view(s.values.bufferView, s.values.byteOffset || 0, s.count, comps, a.componentType, a.normalized);
    for (let i = 0; i < s.count; i++)
      for (let c = 0; c < comps; c++) out[idx[i] * comps + c] = val[i * comps + c];
  }
  return out;
}

// Weight `i` of a sampler with `n` weights per key at `t` seconds, glTF 2.0 Appendix C; clamped
// outside the keys. CUBICSPLINE output holds (in-tangent, value, out-tangent) per key.
export function evaluateSampler(input, output, mode, n, i, t) {
  const last = input.length - 1;
  const value = (k) => (mode === 'CUBICSPLINE' ? output[(3 * k + 1) * n + i] : output[k * n + i]);
  if (t <= input[0]) return value(0);
  if (t >= input[last]) return value(last);
  let k = 0;
  while (k < last - 1 && t >= input[k + 1]) k++;
  const td = input[k + 1] - input[k];
  const s = (t - input[k]) / td;
  if (mode === 'STEP') return value(k);
  if (mode === 'LINEAR') return value(k) * (1 - s) + value(k + 1) * s;
  const b = output[(3 * k + 2) * n + i], a = output[(3 * (k + 1)) * n + i];
  const s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * value(k) + td * (s3 - 2 * s2 + s) * b + (-2 * s3 + 3 * s2) * value(k + 1) + td * (s3 - s2) * a;
}

// The weights every animation's first weights channel gives at `frame / fps`:
// { name, fps, duration, node, rows: [[w...] per frame 0..round(duration*fps)] }.
export function sampleWeights(glb) {
  const { json } = glb;
  return (json.animations ?? []).map((anim, idx) => {
    const ch = anim.channels.find((c) => c.target.path === 'weights');
    if (!ch) return null;
    const s = anim.samplers[ch.sampler];
    const input = readAccessor(glb, s.input), output = readAccessor(glb, s.output);
    const mode = s.interpolation ?? 'LINEAR';
    const keys = input.length;
    const n = output.length / keys / (mode === 'CUBICSPLINE' ? 3 : 1);
    const fps = Number(anim.extras?.fps) > 0 ? Number(anim.extras.fps) : 24;
    const duration = input[keys - 1];
    const rows = [];
    for (let k = 0; k <= Math.round(duration * fps); k++) {
      const row = [];
      for (let i = 0; i < n; i++) row.push(evaluateSampler(input, output, mode, n, i, k / fps));
      rows.push(row);
    }
    return { name: anim.name ?? `animation ${idx}`, fps, duration, node: ch.target.node, mode, rows };
  }).filter(Boolean);
}

// Adds an animation with one weights channel on the first node with a morphed mesh.
// keys: [{ t, w: [n weights], a?: [n in-tangents], b?: [n out-tangents] }] (tangents: CUBICSPLINE).
export function addWeightClip(glb, { name, interpolation = 'LINEAR', keys, fps = 24, curve }) {
  const { json } = glb;
  const node = json.nodes.findIndex((nd) => nd.mesh !== undefined && json.meshes[nd.mesh].primitives[0].targets?.length);
  if (node < 0) throw new Error('no node with a morphed mesh');
  const n = json.meshes[json.nodes[node].mesh].primitives[0].targets.length;
  const times = keys.map((k) => k.t);
  const values = [];
  for (const k of keys) {
    if (interpolation === 'CUBICSPLINE') values.push(...(k.a ?? new Array(n).fill(0)), ...k.w, ...(k.b ?? new Array(n).fill(0)));
    else values.push(...k.w);
  }
  const addFloats = (arr, type, minmax) => {
    const data = Buffer.alloc(arr.length * 4);
    arr.forEach((x, i) => data.writeFloatLE(x, i * 4));
    const offset = Math.ceil(glb.bin.length / 4) * 4;
    glb.bin = Buffer.concat([glb.bin, Buffer.alloc(offset - glb.bin.length), data]);
    json.buffers[0].byteLength = glb.bin.length;
    json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: data.length });
    const acc = { bufferView: json.bufferViews.length - 1, componentType: 5126, count: arr.length / COMPONENTS[type], type };
    if (minmax) { acc.min = [Math.min(...arr)]; acc.max = [Math.max(...arr)]; }
    json.accessors.push(acc);
    return json.accessors.length - 1;
  };
  const input = addFloats(times, 'SCALAR', true);
  const output = addFloats(values, 'SCALAR', false);
  json.animations ??= [];
  json.animations.push({
    name,
    samplers: [{ input, output, interpolation }],
    channels: [{ sampler: 0, target: { node, path: 'weights' } }],
    extras: { fps, ...(curve ? { curve } : {}) },
  });
  return glb;
}
