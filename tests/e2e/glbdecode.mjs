// An independent decoder for compact outputs: reads a .glb with its own parser (not morphkit's, not
// three.js's loader), undoes EXT_meshopt_compression with meshoptimizer's reference JS decoder,
// normalized integers (KHR_mesh_quantization) and sparse substitution, then applies the node's
// translation and scale. Returns, per primitive, base and morphed (weight 1) positions in world units.
import { readFileSync } from 'node:fs';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

const SIZES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const COMPS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };

export async function readCompactGlb(file) {
  const b = readFileSync(file);
  const jsonLen = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + jsonLen).toString('utf8'));
  const binStart = 20 + jsonLen + 8;
  const bin = b.subarray(binStart, binStart + b.readUInt32LE(20 + jsonLen));
  await MeshoptDecoder.ready;
  // Each view's decoded bytes.
  const views = json.bufferViews.map((v) => {
    const ext = v.extensions?.EXT_meshopt_compression;
    if (!ext) return Buffer.from(bin.subarray(v.byteOffset || 0, (v.byteOffset || 0) + v.byteLength));
    const out = new Uint8Array(ext.count * ext.byteStride);
    const src = new Uint8Array(bin.buffer, bin.byteOffset + (ext.byteOffset || 0), ext.byteLength);
    MeshoptDecoder.decodeGltfBuffer(out, ext.count, ext.byteStride, src, ext.mode, ext.filter || 'NONE');
    return Buffer.from(out.buffer);
  });
  return { json, views };
}

function value(buf, at, type, normalized) {
  switch (type) {
    case 5126: return buf.readFloatLE(at);
    case 5122: { const v = buf.readInt16LE(at); return normalized ? Math.max(v / 32767, -1) : v; }
    case 5123: { const v = buf.readUInt16LE(at); return normalized ? v / 65535 : v; }
    case 5120: { const v = buf.readInt8(at); return normalized ? Math.max(v / 127, -1) : v; }
    case 5121: { const v = buf.readUInt8(at); return normalized ? v / 255 : v; }
    case 5125: return buf.readUInt32LE(at);
  }
  throw new Error(`component type ${type}`);
}

function readView(glb, view, offset, count, comps, type, normalized) {
  const v = glb.json.bufferViews[view];
  const size = SIZES[type];
  const stride = v.byteStride || size * comps;
  const out = new Float64Array(count * comps);
  for (let i = 0; i < count; i++)
    for (let c = 0; c < comps; c++) out[i * comps + c] = value(glb.views[view], offset + i * stride + c * size, type, normalized);
  return out;
}

export function readAccessor(glb, index) {
  const a = glb.json.accessors[index];
  const comps = COMPS[a.type];
  const out = a.bufferView === undefined ? new Float64Array(a.count * comps)
    : readView(glb, a.bufferView, a.byteOffset || 0, a.count, comps, a.componentType, !!a.normalized);
  if (a.sparse) {
    const s = a.sparse;
    const idx = readView(glb, s.indices.bufferView, s.indices.byteOffset || 0, s.count, 1, s.indices.componentType, false);
    const val = readView(glb, s.values.bufferView, s.values.byteOffset || 0, s.count, comps, a.componentType, !!a.normalized);
    for (let i = 0; i < s.count; i++) for (let c = 0; c < comps; c++) out[idx[i] * comps + c] = val[i * comps + c];
  }
  return out;
}

// { primitives: [ { base: Float64Array, morphed: [Float64Array per target] } ], scale, translation }
export async function decodePositions(file) {
  const glb = await readCompactGlb(file);
  const node = glb.json.nodes.find((n) => n.mesh === 0);
  const t = node.translation || [0, 0, 0], s = node.scale || [1, 1, 1];
  const world = (local) => local.map((x, i) => x * s[i % 3] + t[i % 3]);
  const primitives = glb.json.meshes[0].primitives.map((prim) => {
    const local = readAccessor(glb, prim.attributes.POSITION);
    const morphed = (prim.targets || []).map((target) => {
      const d = readAccessor(glb, target.POSITION);
      return world(local.map((x, i) => x + d[i]));
    });
    return { base: world(local), morphed };
  });
  return { primitives, scale: s[0], translation: t, json: glb.json };
}

// Compares `got` to `want` (both from decodePositions) primitive by primitive, matching vertices by
// position, since compression may reorder them: every vertex of `got` needs a vertex of `want` whose
// base and every morphed position agree within `tolBase` / `tolMorphed` per axis.
export function comparePositions(got, want, tolBase, tolMorphed) {
  let worstBase = 0, worstMorphed = 0, unmatched = 0;
  got.primitives.forEach((g, p) => {
    const w = want.primitives[p];
    const n = w.base.length / 3;
    if (g.base.length !== w.base.length) { unmatched += Math.abs(g.base.length - w.base.length) / 3; return; }
    const cell = Math.max(tolBase * 4, 1e-9);
    const key = (a, i) => [0, 1, 2].map((k) => Math.floor(a[3 * i + k] / cell)).join(',');
    const grid = new Map();
    for (let i = 0; i < n; i++) { const k = key(w.base, i); if (!grid.has(k)) grid.set(k, []); grid.get(k).push(i); }
    for (let i = 0; i < n; i++) {
      const c = [0, 1, 2].map((k) => Math.floor(g.base[3 * i + k] / cell));
      let best = null;
      for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++)
        for (const j of grid.get(`${c[0] + dx},${c[1] + dy},${c[2] + dz}`) || []) {
          let eb = 0, em = 0;
          for (let k = 0; k < 3; k++) eb = Math.max(eb, Math.abs(g.base[3 * i + k] - w.base[3 * j + k]));
          g.morphed.forEach((m, t) => {
            for (let k = 0; k < 3; k++) em = Math.max(em, Math.abs(m[3 * i + k] - w.morphed[t][3 * j + k]));
          });
          if (eb <= tolBase && em <= tolMorphed && (!best || eb + em < best.eb + best.em)) best = { eb, em };
        }
      if (!best) { unmatched++; continue; }
      worstBase = Math.max(worstBase, best.eb);
      worstMorphed = Math.max(worstMorphed, best.em);
    }
  });
  return { worstBase, worstMorphed, unmatched };
}
