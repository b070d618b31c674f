// Writes a large synthetic rig from the ICT face: the neutral plus COUNT target OBJs, each a
// different blend of the real expressions (only the `v` lines change), optionally triangle-only
// (every polygon fanned, as ARKit-style exports are). For scale tests and benchmarks.
//   node tools/bench/make_rig.mjs OUTDIR [--count 52] [--triangles] [--ict DIR]
import { readFileSync, writeFileSync, mkdirSync, readdirSync, copyFileSync } from 'node:fs';
import path from 'node:path';

function parse(file) {
  const lines = readFileSync(file, 'utf8').split(/\r?\n/);
  const v = [];
  for (const l of lines) if (l.startsWith('v ')) v.push(l.slice(2).trim().split(/\s+/).map(Number));
  return { lines, v };
}

function fan(line) {
  const c = line.trim().split(/\s+/).slice(1);
  if (c.length <= 3) return [line];
  const out = [];
  for (let i = 1; i + 1 < c.length; i++) out.push(`f ${c[0]} ${c[i]} ${c[i + 1]}`);
  return out;
}

// The neutral's text with its `v` lines replaced by `positions` (and faces fanned if asked).
function render(lines, positions, triangles) {
  const out = [];
  let k = 0;
  for (const l of lines) {
    if (l.startsWith('v ')) {
      const p = positions[k++];
      out.push(`v ${p[0].toFixed(6)} ${p[1].toFixed(6)} ${p[2].toFixed(6)}`);
    } else if (triangles && l.startsWith('f ')) out.push(...fan(l));
    else out.push(l);
  }
  return out.join('\n') + '\n';
}

export function makeRig(outDir, { count = 52, triangles = false, ict }) {
  mkdirSync(outDir, { recursive: true });
  const neutralFile = path.join(ict, 'generic_neutral_mesh.obj');
  const neutral = parse(neutralFile);
  const shapes = readdirSync(ict).filter((f) => f.endsWith('.obj') && f !== 'generic_neutral_mesh.obj').sort()
    .map((f) => parse(path.join(ict, f)).v);
  writeFileSync(path.join(outDir, 'neutral.obj'), render(neutral.lines, neutral.v, triangles));
  for (const f of readdirSync(ict).filter((n) => n.endsWith('.mtl'))) copyFileSync(path.join(ict, f), path.join(outDir, f));
  const names = [];
  for (let t = 0; t < count; t++) {
    // Target t: shape (t mod S) at full weight plus a third of the next one, so every target differs.
    const a = shapes[t % shapes.length], b = shapes[(t + 1 + Math.floor(t / shapes.length)) % shapes.length];
    const wa = 1, wb = 1 / 3;
    const pos = neutral.v.map((n, i) => n.map((x, c) => x + wa * (a[i][c] - x) + wb * (b[i][c] - x)));
    const name = `shape${String(t).padStart(2, '0')}`;
    writeFileSync(path.join(outDir, `${name}.obj`), render(neutral.lines, pos, triangles));
    names.push(name);
  }
  return { neutral: path.join(outDir, 'neutral.obj'), names };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const args = process.argv.slice(2);
  const opt = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : dflt; };
  if (!args[0] || args[0].startsWith('--')) {
    console.error('usage: make_rig.mjs OUTDIR [--count N] [--triangles] [--ict DIR]');
    process.exit(2);
  }
  const r = makeRig(args[0], {
    count: Number(opt('--count', 52)), triangles: args.includes('--triangles'),
    ict: opt('--ict', path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../../shared/data/ict-facekit')),
  });
  console.log(`wrote ${r.names.length} targets and ${r.neutral}`);
}
