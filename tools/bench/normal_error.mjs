#!/usr/bin/env node
// Shading error of a compact .glb (ours or gltfpack's) against our float, uncompressed build of the
// same input: the angle, in degrees, between each vertex's normal and the reference's, for the base
// mesh and for every target at weight 1 (morphed normal = normalize(base normal + normal delta), as
// three.js and Babylon.js compute it). Vertices are matched by base position (within 1 mm), and
// among reference vertices at that position (hard edges, seams) the one whose base normal is
// nearest; targets by name. Decoding is independent of morphkit (tests/e2e/glbdecode.mjs).
// Not a test: a bench tool (docs/compression.md, issue 26). Prints max, 99.9th percentile and mean.
//   node tools/bench/normal_error.mjs REFERENCE.glb COMPRESSED.glb [--json]
import { readCompactGlb, readAccessor } from '../../tests/e2e/glbdecode.mjs';

const args = process.argv.slice(2);
const json = args.includes('--json');
const files = args.filter((a) => a !== '--json');
if (files.length !== 2) {
  console.error('usage: normal_error.mjs REFERENCE.glb COMPRESSED.glb [--json]');
  process.exit(2);
}

// Positions (node transform applied: a uniform scale and a translation, as ours and gltfpack's
// files have), unit normals, and per target name the unit morphed normals, pooled over primitives.
async function decode(file) {
  const glb = await readCompactGlb(file);
  const pos = [], nrm = [], morphed = {};
  for (const node of glb.json.nodes ?? []) {
    if (node.mesh === undefined) continue;
    if (node.rotation || node.matrix) throw new Error(`${file}: a node rotation is not handled here`);
    const s = node.scale ?? [1, 1, 1], t = node.translation ?? [0, 0, 0];
    const mesh = glb.json.meshes[node.mesh];
    const names = mesh.extras?.targetNames;
    for (const prim of mesh.primitives) {
      const p = readAccessor(glb, prim.attributes.POSITION), n = readAccessor(glb, prim.attributes.NORMAL);
      const count = p.length / 3, start = pos.length / 3;
      for (let i = 0; i < 3 * count; i++) pos.push(p[i] * s[i % 3] + t[i % 3]);
      const unit = (v, i) => { const l = Math.hypot(v[3 * i], v[3 * i + 1], v[3 * i + 2]) || 1; return [v[3 * i] / l, v[3 * i + 1] / l, v[3 * i + 2] / l]; };
      for (let i = 0; i < count; i++) nrm.push(...unit(n, i));
      (prim.targets ?? []).forEach((target, k) => {
        const name = names?.[k] ?? `#${k}`;
        const arr = (morphed[name] ??= []);
        while (arr.length < start * 3) arr.push(NaN);
        const d = target.NORMAL === undefined ? new Float64Array(3 * count) : readAccessor(glb, target.NORMAL);
        const m = n.map((x, i) => x + d[i]);
        for (let i = 0; i < count; i++) arr.push(...unit(m, i));
      });
    }
  }
  for (const v of Object.values(morphed)) while (v.length < pos.length) v.push(NaN);
  return { pos, nrm, morphed, count: pos.length / 3 };
}

const angle = (a, i, b, j) => {
  const c = a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
  return (Math.acos(Math.max(-1, Math.min(1, c))) * 180) / Math.PI;
};
const [want, got] = await Promise.all(files.map(decode));
const cell = 1e-3, key = (x, y, z) => `${Math.floor(x / cell)},${Math.floor(y / cell)},${Math.floor(z / cell)}`;
const grid = new Map();
for (let j = 0; j < want.count; j++) {
  const k = key(want.pos[3 * j], want.pos[3 * j + 1], want.pos[3 * j + 2]);
  if (!grid.has(k)) grid.set(k, []);
  grid.get(k).push(j);
}
const names = Object.keys(want.morphed).filter((k) => got.morphed[k]);
const base = [], morph = [];
let unmatched = 0;
for (let i = 0; i < got.count; i++) {
  const c = [0, 1, 2].map((k) => Math.floor(got.pos[3 * i + k] / cell));
  let best = null;
  for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++)
    for (const j of grid.get(`${c[0] + dx},${c[1] + dy},${c[2] + dz}`) ?? []) {
      const dist = Math.hypot(...[0, 1, 2].map((k) => got.pos[3 * i + k] - want.pos[3 * j + k]));
      if (dist > 1e-4) continue;  // 0.1 mm: far above any quantisation step, below vertex spacing
      const a = angle(got.nrm, i, want.nrm, j);
      if (!best || a < best.a) best = { j, a };
    }
  if (!best) { unmatched++; continue; }
  base.push(best.a);
  for (const n of names) if (!Number.isNaN(want.morphed[n][3 * best.j])) morph.push(angle(got.morphed[n], i, want.morphed[n], best.j));
}
const stats = (v) => {
  const s = Float64Array.from(v).sort();
  const at = (q) => (s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : 0);
  return { count: s.length, max: s.length ? s[s.length - 1] : 0, p999: at(0.999), p99: at(0.99), mean: s.reduce((a, x) => a + x, 0) / (s.length || 1),
    over5: s.filter((x) => x > 5).length };
};
const r = { vertices: got.count, unmatched, targets: names.length, base: stats(base), morphed: stats(morph) };
if (json) console.log(JSON.stringify(r));
else {
  const f = (x) => x.toFixed(3);
  console.log(`${files[1]}: ${r.vertices} vertices (${unmatched} unmatched), ${r.targets} targets; normal angle error, degrees:`);
  for (const k of ['base', 'morphed'])
    console.log(`  ${k.padEnd(8)} max ${f(r[k].max)}, 99.9% ${f(r[k].p999)}, 99% ${f(r[k].p99)}, mean ${f(r[k].mean)} (${r[k].over5} of ${r[k].count} over 5 degrees)`);
}
process.exit(unmatched ? 1 : 0);
