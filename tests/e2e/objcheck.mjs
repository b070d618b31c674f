// An independent check of morph deltas: reads the .glb with a small parser of its own (tools/viewer/glb.mjs, not morphkit's,
// not three.js) and the OBJ files with a plain line parser, then verifies that base + delta of
// every glTF vertex lands on the target OBJ's position, and that every position the target's faces
// use is reached. Vertices are matched by position with a spatial hash, so no index map is needed.
import { readFileSync } from 'node:fs';
import { readGlb, readAccessor } from '../../tools/viewer/glb.mjs';

// The GLB side comes from tools/viewer/glb.mjs (its own reader, independent of the C++ code).
export { readGlb, readAccessor };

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
