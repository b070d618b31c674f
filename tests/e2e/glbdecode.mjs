// An independent decoder for compact outputs: reads a .glb with the test-side reader
// (tools/viewer/glb.mjs: not morphkit's, not three.js's loader), undoes EXT_/KHR_meshopt_compression with meshoptimizer's reference JS decoder,
// normalized integers (KHR_mesh_quantization) and sparse substitution, then applies the node's
// translation and scale. Returns, per primitive, base and morphed (weight 1) positions in world units.
import { readGlb } from '../../tools/viewer/glb.mjs';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

const SIZES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const COMPS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };

export async function readCompactGlb(file) {
  const { json, bin } = readGlb(file);  // the plain container reader the viewer tests use too
  await MeshoptDecoder.ready;
  // Each view's decoded bytes.
  const views = json.bufferViews.map((v) => {
    const ext = v.extensions?.EXT_meshopt_compression ?? v.extensions?.KHR_meshopt_compression;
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

// Column-major 4x4 world matrices of every node (TRS or matrix, parents applied).
function worldMatrices(json) {
  const nodes = json.nodes || [];
  const mul = (a, b) => {
    const o = new Array(16).fill(0);
    for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
    return o;
  };
  const local = (n) => {
    if (n.matrix) return n.matrix;
    const [x, y, z, w] = n.rotation || [0, 0, 0, 1], [sx, sy, sz] = n.scale || [1, 1, 1], t = n.translation || [0, 0, 0];
    return [(1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0,
      2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0,
      2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0, t[0], t[1], t[2], 1];
  };
  const parent = new Array(nodes.length).fill(-1);
  nodes.forEach((n, i) => (n.children || []).forEach((c) => { parent[c] = i; }));
  const world = new Array(nodes.length);
  const get = (i) => world[i] || (world[i] = parent[i] < 0 ? local(nodes[i]) : mul(get(parent[i]), local(nodes[i])));
  return nodes.map((_, i) => get(i));
}

// Every vertex of every mesh instance in world units, whatever the writer (ours, gltfpack): pooled
// across primitives (gltfpack merges them), targets keyed by name (mesh.extras.targetNames, else
// "#i"). Returns { base: Float64Array (3 per vertex), morphed: { name: Float64Array }, count }.
export async function decodeWorld(file) {
  const glb = await readCompactGlb(file);
  const mats = worldMatrices(glb.json);
  const base = [], morphed = {};
  (glb.json.nodes || []).forEach((node, ni) => {
    if (node.mesh === undefined) return;
    const mesh = glb.json.meshes[node.mesh], m = mats[ni];
    const names = mesh.extras?.targetNames;
    const xf = (l, i) => [0, 1, 2].map((r) => m[r] * l[3 * i] + m[4 + r] * l[3 * i + 1] + m[8 + r] * l[3 * i + 2] + m[12 + r]);
    for (const prim of mesh.primitives) {
      if (prim.extensions?.KHR_draco_mesh_compression) throw new Error(`${file}: Draco is not decoded here`);
      const local = readAccessor(glb, prim.attributes.POSITION);
      const n = local.length / 3, start = base.length / 3;
      for (let i = 0; i < n; i++) base.push(...xf(local, i));
      (prim.targets || []).forEach((target, t) => {
        const name = names?.[t] ?? `#${t}`;
        if (!morphed[name]) morphed[name] = [];
        const arr = morphed[name];
        while (arr.length < start * 3) arr.push(NaN);  // a primitive without this target
        const d = target.POSITION === undefined ? new Float64Array(n * 3) : readAccessor(glb, target.POSITION);
        const moved = local.map((x, i) => x + d[i]);
        for (let i = 0; i < n; i++) arr.push(...xf(moved, i));
      });
    }
  });
  const out = { base: Float64Array.from(base), morphed: {}, count: base.length / 3 };
  for (const [k, v] of Object.entries(morphed)) {
    while (v.length < base.length) v.push(NaN);
    out.morphed[k] = Float64Array.from(v);
  }
  return out;
}

// Position error of `got` against the float reference `want` (both from decodeWorld), in world
// units; writers reorder, merge and split vertices, so vertices are matched by position within
// `radius`. Base error: distance to the nearest reference base position (per axis and in 3D, each
// its own minimum). Morphed error: against the reference vertex that fits best overall (smallest
// max of base and morphed per-axis error; for the 3D maximum, the one that fits best in 3D), so two
// distinct vertices closer than the quantisation step are not confused. Per-axis maxima (what
// docs/compression.md bounds) plus Euclidean max and RMS.
export function positionError(got, want, radius = 1e-3) {
  const names = Object.keys(want.morphed).filter((k) => got.morphed[k]);
  const cell = radius;
  const key = (x, y, z) => `${Math.floor(x / cell)},${Math.floor(y / cell)},${Math.floor(z / cell)}`;
  const grid = new Map();
  for (let j = 0; j < want.count; j++) {
    const k = key(want.base[3 * j], want.base[3 * j + 1], want.base[3 * j + 2]);
    if (!grid.has(k)) grid.set(k, []);
    grid.get(k).push(j);
  }
  const r = { vertices: got.count, targets: names.length, missingTargets: Object.keys(want.morphed).length - names.length,
    unmatched: 0, base: { maxAxis: 0, max: 0, rms: 0 }, morphed: { maxAxis: 0, max: 0, rms: 0 } };
  let sumB = 0, sumM = 0, nM = 0;
  const covered = new Uint8Array(want.count);
  const errs = (a, i, b, j) => {
    let ax = 0, e2 = 0;
    for (let k = 0; k < 3; k++) { const d = Math.abs(a[3 * i + k] - b[3 * j + k]); ax = Math.max(ax, d); e2 += d * d; }
    return [ax, e2];
  };
  for (let i = 0; i < got.count; i++) {
    const c = [0, 1, 2].map((k) => Math.floor(got.base[3 * i + k] / cell));
    let best = null;
    for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++)
      for (const j of grid.get(`${c[0] + dx},${c[1] + dy},${c[2] + dz}`) || []) {
        const [bAx, b2] = errs(got.base, i, want.base, j);
        if (Math.sqrt(b2) > radius) continue;
        let mAx = 0, mMax2 = 0, mSum2 = 0;
        for (const n of names) {
          const [ax, e2] = errs(got.morphed[n], i, want.morphed[n], j);
          mAx = Math.max(mAx, ax); mMax2 = Math.max(mMax2, e2); mSum2 += e2;
        }
        const score = Math.max(bAx, mAx);
        if (!best || score < best.score) best = { j, score, mAx, mMax2, mSum2, bAx: best?.bAx, b2: best?.b2, score3: best?.score3, m3: best?.m3 };
        // Base error: to the nearest reference base position, per axis and in 3D (each its own minimum).
        best.bAx = Math.min(best.bAx ?? Infinity, bAx);
        best.b2 = Math.min(best.b2 ?? Infinity, b2);
        // The 3D morphed error likewise from the vertex that fits best in 3D: near the bound, the
        // best per-axis fit can be a neighbour (a coincident or close vertex) with a larger 3D error.
        const score3 = Math.max(b2, mMax2);
        if (best.score3 === undefined || score3 < best.score3) { best.score3 = score3; best.m3 = mMax2; }
      }
    if (!best) { r.unmatched++; continue; }
    covered[best.j] = 1;
    r.base.maxAxis = Math.max(r.base.maxAxis, best.bAx);
    r.base.max = Math.max(r.base.max, Math.sqrt(best.b2));
    r.morphed.maxAxis = Math.max(r.morphed.maxAxis, best.mAx);
    r.morphed.max = Math.max(r.morphed.max, Math.sqrt(best.m3));
    sumB += best.b2; sumM += best.mSum2; nM += names.length;
  }
  const matched = got.count - r.unmatched;
  r.base.rms = matched ? Math.sqrt(sumB / matched) : 0;
  r.morphed.rms = nM ? Math.sqrt(sumM / nM) : 0;
  // Reference positions no output vertex stands for (vertices at the same position count once).
  const seen = new Set();
  for (let j = 0; j < want.count; j++) if (covered[j]) seen.add(`${want.base[3 * j]},${want.base[3 * j + 1]},${want.base[3 * j + 2]}`);
  let uncovered = 0;
  const counted = new Set();
  for (let j = 0; j < want.count; j++) {
    const k = `${want.base[3 * j]},${want.base[3 * j + 1]},${want.base[3 * j + 2]}`;
    if (!seen.has(k) && !counted.has(k)) { counted.add(k); uncovered++; }
  }
  r.uncoveredReference = uncovered;
  return r;
}
