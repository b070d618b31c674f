#!/usr/bin/env node
// Where the bytes of a meshopt-compressed .glb go (ours or gltfpack's, EXT or KHR): bytes stored in
// the BIN chunk per role (base POSITION / NORMAL / TEXCOORD_0, indices, every target's POSITION and
// NORMAL deltas, animation inputs and outputs, images), the JSON chunk, and for each role the
// storage (component type, stride, codec version, filter) and the bits its integers use (the
// largest |value| per component, as signed or unsigned bits). Not a test: a bench tool (issue 26).
//   node tools/bench/meshopt_breakdown.mjs FILE.glb [FILE2.glb ...] [--targets] [--json]
// --targets: one row per morph target (POSITION and NORMAL) as well. A view that holds several
// accessors (morphkit merges views by role) is split between them by re-encoding each accessor's
// slice alone with npm meshoptimizer 1.3.0's encoder (v1, level 3 for KHR v1 views, v0 for others),
// scaled to the view's stored bytes: an estimate, marked "~".
import { MeshoptDecoder } from 'meshoptimizer/decoder';
import { MeshoptEncoder } from 'meshoptimizer/encoder';
import { readFileSync } from 'node:fs';
import { parseGlb } from '../viewer/glb.mjs';

const args = process.argv.slice(2);
const perTarget = args.includes('--targets');
const asJson = args.includes('--json');
const files = args.filter((a) => !a.startsWith('--'));
if (!files.length) {
  console.error('usage: meshopt_breakdown.mjs FILE.glb [FILE2.glb ...] [--targets] [--json]');
  process.exit(2);
}
const SIZES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE = { 5120: 'i8', 5121: 'u8', 5122: 'i16', 5123: 'u16', 5125: 'u32', 5126: 'f32' };
const COMPS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const READ = { 5120: 'readInt8', 5121: 'readUInt8', 5122: 'readInt16LE', 5123: 'readUInt16LE', 5125: 'readUInt32LE' };

await MeshoptDecoder.ready;
await MeshoptEncoder.ready;

function extOf(view) {
  const e = view.extensions ?? {};
  if (e.KHR_meshopt_compression) return { name: 'KHR', ...e.KHR_meshopt_compression };
  if (e.EXT_meshopt_compression) return { name: 'EXT', ...e.EXT_meshopt_compression };
  return null;
}

// Role of every accessor: base:ATTR, target:ATTR (with the target's name), indices, anim:input,
// anim:output.
function roles(json) {
  const role = new Map();
  const set = (a, r, target) => { if (a !== undefined && !role.has(a)) role.set(a, { role: r, target }); };
  for (const mesh of json.meshes ?? []) {
    const names = mesh.extras?.targetNames ?? [];
    for (const p of mesh.primitives) {
      set(p.indices, 'indices');
      for (const [k, a] of Object.entries(p.attributes ?? {})) set(a, `base:${k}`);
      (p.targets ?? []).forEach((t, i) => {
        for (const [k, a] of Object.entries(t)) set(a, `target:${k}`, names[i] ?? `#${i}`);
      });
    }
  }
  for (const anim of json.animations ?? [])
    for (const s of anim.samplers) { set(s.input, 'anim:input'); set(s.output, 'anim:output'); }
  return role;
}

// Bits the integers of an accessor need: signed types as two's complement, max over components.
function bitsOf(acc, data, stride) {
  if (!READ[acc.componentType]) return null;
  const comps = COMPS[acc.type], size = SIZES[acc.componentType];
  const buf = Buffer.from(data.buffer, data.byteOffset, data.byteLength);
  let maxAbs = 0, zero = 0;
  for (let i = 0; i < acc.count; i++) {
    let allZero = true;
    for (let c = 0; c < comps; c++) {
      const v = buf[READ[acc.componentType]]((acc.byteOffset ?? 0) + i * stride + c * size);
      maxAbs = Math.max(maxAbs, Math.abs(v));
      if (v !== 0) allZero = false;
    }
    zero += allZero;
  }
  const signed = acc.componentType === 5120 || acc.componentType === 5122;
  const bits = maxAbs === 0 ? 0 : Math.ceil(Math.log2(maxAbs + 1)) + (signed ? 1 : 0);
  return { maxAbs, bits, zeroElements: zero };
}

function breakdown(file) {
  const bytes = readFileSync(file);
  const { json, bin } = parseGlb(bytes, file);
  const jsonBytes = bytes.readUInt32LE(12);
  const role = roles(json);
  const views = json.bufferViews ?? [];
  const decoded = views.map((v) => {
    const ext = extOf(v);
    if (!ext) return bin.subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
    const out = new Uint8Array(ext.count * ext.byteStride);
    const src = new Uint8Array(bin.subarray(ext.byteOffset ?? 0, (ext.byteOffset ?? 0) + ext.byteLength));
    MeshoptDecoder.decodeGltfBuffer(out, ext.count, ext.byteStride, src, ext.mode, ext.filter ?? 'NONE');
    return out;
  });
  const stored = views.map((v) => { const e = extOf(v); return e ? e.byteLength : v.byteLength; });
  const version = views.map((v, i) => {
    const e = extOf(v);
    if (!e) return 'plain';
    const h = bin[e.byteOffset ?? 0];
    return `${e.name} ${e.mode === 'ATTRIBUTES' ? `v${h & 15}` : e.mode.toLowerCase()}${e.filter && e.filter !== 'NONE' ? ' ' + e.filter.toLowerCase() : ''}`;
  });
  // Accessors per view, to split shared views.
  const byView = new Map();
  (json.accessors ?? []).forEach((a, i) => {
    if (a.bufferView === undefined) return;
    if (!byView.has(a.bufferView)) byView.set(a.bufferView, []);
    byView.get(a.bufferView).push(i);
  });
  const share = new Map();  // accessor -> [bytes, estimated]
  for (const [v, list] of byView) {
    const uniq = [...new Set(list.map((a) => `${json.accessors[a].byteOffset ?? 0}`))];
    if (list.length === 1 || uniq.length === 1) { for (const a of list) share.set(a, [stored[v] / list.length, false]); continue; }
    const e = extOf(views[v]);
    const stride = e?.byteStride ?? views[v].byteStride;
    const est = list.map((a) => {
      const acc = json.accessors[a];
      if (!e || e.mode !== 'ATTRIBUTES' || !stride) return acc.count;
      const slice = decoded[v].subarray(acc.byteOffset ?? 0, (acc.byteOffset ?? 0) + acc.count * stride);
      const ver = version[v].includes('v1') ? 1 : 0;
      return MeshoptEncoder.encodeVertexBufferLevel(new Uint8Array(slice), acc.count, stride, ver ? 3 : 2, ver).length;
    });
    const sum = est.reduce((x, y) => x + y, 0) || 1;
    list.forEach((a, k) => share.set(a, [(stored[v] * est[k]) / sum, true]));
  }
  // Rows per role (and per target).
  const rows = new Map();
  const row = (key) => {
    if (!rows.has(key)) rows.set(key, { key, bytes: 0, raw: 0, estimated: false, storage: new Set(), bits: 0, zero: 0, count: 0, accessors: 0 });
    return rows.get(key);
  };
  const counted = new Set();
  (json.accessors ?? []).forEach((acc, a) => {
    if (acc.bufferView === undefined) return;
    const r = role.get(a) ?? { role: 'other' };
    const keys = [r.role];
    if (perTarget && r.target !== undefined) keys.push(`${r.role} ${r.target}`);
    const v = acc.bufferView;
    const e = extOf(views[v]);
    const stride = e?.byteStride ?? views[v].byteStride ?? SIZES[acc.componentType] * COMPS[acc.type];
    const b = bitsOf(acc, decoded[v], stride);
    const [bytes, est] = share.get(a);
    for (const key of keys) {
      const x = row(key);
      x.bytes += bytes;
      x.raw += acc.count * stride;
      x.estimated ||= est;
      x.storage.add(`${TYPE[acc.componentType]}${acc.normalized ? 'n' : ''}x${COMPS[acc.type]} s${stride} ${version[v]}`);
      if (b) { x.bits = Math.max(x.bits, b.bits); x.zero += b.zeroElements; }
      x.count += acc.count;
      x.accessors += 1;
    }
    counted.add(v);
  });
  views.forEach((v, i) => { if (!counted.has(i)) { const x = row('other (images...)'); x.bytes += stored[i]; x.raw += v.byteLength; } });
  const total = bytes.length;
  return { file, total, json: jsonBytes, bin: bin.length, rows: [...rows.values()].map((x) => ({ ...x, storage: [...x.storage] })) };
}

const results = files.map(breakdown);
if (asJson) {
  console.log(JSON.stringify(results, null, 1));
} else {
  for (const r of results) {
    console.log(`${r.file}: ${r.total} bytes (JSON ${r.json}, BIN ${r.bin})`);
    console.log(`  ${'role'.padEnd(34)} ${'bytes'.padStart(9)} ${'raw'.padStart(9)} ${'bits'.padStart(4)} ${'zero el.'.padStart(9)}  storage`);
    const order = (k) => (k.startsWith('base') ? 0 : k === 'indices' ? 1 : k.startsWith('target:POSITION') ? 2 : k.startsWith('target') ? 3 : k.startsWith('anim') ? 4 : 5);
    const sorted = r.rows.sort((a, b) => order(a.key) - order(b.key) || a.key.localeCompare(b.key));
    for (const x of sorted)
      console.log(`  ${x.key.padEnd(34)} ${((x.estimated ? '~' : '') + Math.round(x.bytes)).padStart(9)} ${String(x.raw).padStart(9)} ` +
        `${String(x.bits).padStart(4)} ${String(x.zero).padStart(9)}  ${x.storage.join('; ')}`);
  }
}
