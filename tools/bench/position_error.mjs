#!/usr/bin/env node
// Position error of a compact .glb (ours or gltfpack's) against our float, uncompressed build of the
// same input, in metres (world units): base positions and morphed positions (base + each target at
// weight 1). Vertices are matched by position (gltfpack reorders, merges and splits them), node
// transforms are applied, targets are matched by name. Decoding is independent of morphkit
// (tests/e2e/glbdecode.mjs: meshoptimizer's JS decoder, KHR_mesh_quantization by hand).
//   node tools/bench/position_error.mjs REFERENCE.glb COMPRESSED.glb [--json]
import { decodeWorld, positionError } from '../../tests/e2e/glbdecode.mjs';

const args = process.argv.slice(2);
const json = args.includes('--json');
const files = args.filter((a) => a !== '--json');
if (files.length !== 2) {
  console.error('usage: position_error.mjs REFERENCE.glb COMPRESSED.glb [--json]');
  process.exit(2);
}
const [want, got] = await Promise.all(files.map(decodeWorld));
const r = positionError(got, want);
if (json) {
  console.log(JSON.stringify(r));
} else {
  const f = (x) => x.toExponential(2);
  console.log(`${files[1]}: ${r.vertices} vertices (${r.unmatched} unmatched, ${r.uncoveredReference} reference ` +
    `positions uncovered), ${r.targets} targets${r.missingTargets ? ` (${r.missingTargets} missing)` : ''}`);
  console.log(`  base:    max ${f(r.base.max)} m (per axis ${f(r.base.maxAxis)}), rms ${f(r.base.rms)}`);
  console.log(`  morphed: max ${f(r.morphed.max)} m (per axis ${f(r.morphed.maxAxis)}), rms ${f(r.morphed.rms)}`);
}
process.exit(r.unmatched || r.missingTargets ? 1 : 0);
