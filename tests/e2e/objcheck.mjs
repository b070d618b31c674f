// An independent check of morph deltas: reads the .glb with its own small parser (not morphkit's,
// not three.js) and the OBJ files with a plain line parser, then verifies that base + delta of
// every glTF vertex lands on the target OBJ's position, and that every position the target's faces
// use is reached. Vertices are matched by position with a spatial hash, so no index map is needed.
import { readFileSync } from 'node:fs';

export function readGlb(file) {
  const b = readFileSync(file);
  const jsonLen = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + jsonLen).toString('utf8'));
  const binStart = 20 + jsonLen + 8;
  const bin = b.subarray(binStart, binStart + b.readUInt32LE(20 + jsonLen));
  return { json, bin };
}

const SIZES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const COMPS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };

function readView({ json, bin }, view, offset, count, comps, type) {
  const v = json.bufferViews[view];
  const size = SIZES[type];
  const stride = v.byteStride || size * comps;
  const out = new Float64Array(count * comps);
  const base = (v.byteOffset || 0) + offset;
  for (let i = 0; i < count; i++)
    for (let c = 0; c < comps; c++) {
      const at = base + i * stride + c * size;
      out[i * comps + c] = type === 5126 ? bin.readFloatLE(at) : type === 5125 ? bin.readUInt32LE(at)
        : type === 5123 ? bin.readUInt16LE(at) : type === 5121 ? bin.readUInt8(at) : NaN;
    }
  return out;
}

// Float accessor values with sparse substitution applied (the spec's rule: values replace).
export function readAccessor(glb, index) {
  const a = glb.json.accessors[index];
  const comps = COMPS[a.type];
  let out = a.bufferView === undefined ? new Float64Array(a.count * comps)
    : readView(glb, a.bufferView, a.byteOffset || 0, a.count, comps, a.componentType);
  if (a.sparse) {
    const s = a.sparse;
    const idx = readView(glb, s.indices.bufferView, s.indices.byteOffset || 0, s.count, 1, s.indices.componentType);
    const val = readView(glb, s.values.bufferView, s.values.byteOffset || 0, s.count, comps, a.componentType);
    for (let i = 0; i < s.count; i++)
      for (let c = 0; c < comps; c++) out[idx[i] * comps + c] = val[i * comps + c];
  }
  return out;
}

export function readObj(file) {
  const positions = [];
  const used = new Set();
  for (const line of readFileSync(file, 'utf8').split(/\r?\n/)) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') positions.push([+t[1], +t[2], +t[3]]);
    else if (t[0] === 'f' && t.length >= 4)
      for (const c of t.slice(1)) {
        const i = parseInt(c.split('/')[0], 10);
        used.add(i < 0 ? positions.length + i : i - 1);
      }
  }
  return { positions, used };
}

function diagonal(points) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const p of points) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// Returns { checked, worst, unreached, unmatched } for target `t` (index into targetNames).
export function checkTarget(glb, neutralObj, targetObj, t, scale) {
  const neutral = neutralObj.positions.map((p) => p.map((x) => x * scale));
  const target = targetObj.positions.map((p) => p.map((x) => x * scale));
  const tol = 1e-6 * diagonal(neutral);
  const cell = Math.max(tol * 4, 1e-12);
  const key = (p) => p.map((x) => Math.floor(x / cell)).join(',');
  const grid = new Map();
  neutral.forEach((p, i) => { const k = key(p); if (!grid.has(k)) grid.set(k, []); grid.get(k).push(i); });
  const near = (p) => {
    const [x, y, z] = p.map((v) => Math.floor(v / cell));
    const out = [];
    for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++)
      for (const i of grid.get(`${x + dx},${y + dy},${z + dz}`) || []) out.push(i);
    return out;
  };
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  const reached = new Set();
  let checked = 0, worst = 0, unmatched = 0;
  for (const prim of glb.json.meshes[0].primitives) {
    const base = readAccessor(glb, prim.attributes.POSITION);
    const delta = readAccessor(glb, prim.targets[t].POSITION);
    for (let v = 0; v < base.length / 3; v++) {
      const b = [base[3 * v], base[3 * v + 1], base[3 * v + 2]];
      const moved = [b[0] + delta[3 * v], b[1] + delta[3 * v + 1], b[2] + delta[3 * v + 2]];
      let best = Infinity, bestIndex = -1;
      for (const i of near(b)) {
        if (dist(neutral[i], b) > tol) continue;
        const e = dist(target[i], moved);
        if (e <= tol) reached.add(i);  // coincident vertices that move alike are all reached
        if (e < best) { best = e; bestIndex = i; }
      }
      checked++;
      if (bestIndex < 0) { unmatched++; continue; }
      worst = Math.max(worst, best);
    }
  }
  const unreached = [...targetObj.used].filter((i) => !reached.has(i)).length;
  return { checked, worst, tol, unreached, unmatched };
}
