#!/usr/bin/env node
// A batch sample (docs/batch.md): N characters made from the bundled head (samples/head) with
// varied proportions (each variant scales x, y and z by its own factors within +-8 %, neutral and
// targets alike, so they still correspond) and the same expression targets, plus a manifest that
// builds them.
//
//   node tools/batch_sample.mjs OUTDIR [--variants N] [--jobs M] [--expressions K]
//
// OUTDIR/heads/hNNN/ holds each variant (neutral.obj, .mtl, eyes.png, one OBJ per expression);
// OUTDIR/manifest.jsonl has M build lines (default N): line j builds variant j mod N into
// out/jNNN.glb, with one of five option sets (frames, quantize, meshopt; (j + j div N) mod 5), so
// M > N builds each variant several ways.
// --expressions K keeps the first K expressions in name order (default: all 6). Deterministic:
// the same arguments write the same bytes.
import { readFileSync, writeFileSync, mkdirSync, copyFileSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const HEAD = path.join(ROOT, 'samples', 'head');
const OPTION_SETS = [
  { frames: 24 },
  { frames: 24, quantize: true },
  { frames: 12, interpolation: 'linear' },
  { frames: 48 },
  { quantize: true, compress: 'meshopt' },
];

function parseArgs(argv) {
  const args = { out: '', variants: 10, jobs: 0, expressions: 0 };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--variants') args.variants = Number(argv[++i]);
    else if (a === '--jobs') args.jobs = Number(argv[++i]);
    else if (a === '--expressions') args.expressions = Number(argv[++i]);
    else if (!args.out && !a.startsWith('-')) args.out = a;
    else throw new Error(`unknown argument ${a}`);
  }
  if (!args.out || !(args.variants >= 1)) {
    throw new Error('usage: node tools/batch_sample.mjs OUTDIR [--variants N] [--jobs M] [--expressions K]');
  }
  if (!args.jobs) args.jobs = args.variants;
  return args;
}

// A variant's three scale factors, from a small deterministic generator (mulberry32).
function proportions(index) {
  let t = (index * 0x9e3779b9) >>> 0;
  const next = () => {
    t = (t + 0x6d2b79f5) >>> 0;
    let r = Math.imul(t ^ (t >>> 15), 1 | t);
    r ^= r + Math.imul(r ^ (r >>> 7), 61 | r);
    return ((r ^ (r >>> 14)) >>> 0) / 4294967296;
  };
  return [1 + 0.16 * (next() - 0.5), 1 + 0.16 * (next() - 0.5), 1 + 0.16 * (next() - 0.5)];
}

// The OBJ with `v` scaled and `vn` transformed as normals are (inverse scale, renormalised); the
// same number formats as headgen's (5 decimals for positions, 4 for normals).
function scaled(text, [sx, sy, sz]) {
  return text.split('\n').map((line) => {
    if (line.startsWith('v ')) {
      const [, x, y, z] = line.split(/\s+/).map(Number);
      return `v ${(x * sx).toFixed(5)} ${(y * sy).toFixed(5)} ${(z * sz).toFixed(5)}`;
    }
    if (line.startsWith('vn ')) {
      const [, x, y, z] = line.split(/\s+/).map(Number);
      const n = [x / sx, y / sy, z / sz];
      const len = Math.hypot(...n) || 1;
      return `vn ${(n[0] / len).toFixed(4)} ${(n[1] / len).toFixed(4)} ${(n[2] / len).toFixed(4)}`;
    }
    return line;
  }).join('\n');
}

const args = parseArgs(process.argv.slice(2));
let expressions = readdirSync(HEAD).filter((f) => f.endsWith('.obj') && f !== 'neutral.obj').sort();
if (args.expressions) expressions = expressions.slice(0, args.expressions);
const sources = Object.fromEntries(['neutral.obj', ...expressions].map((f) => [f, readFileSync(path.join(HEAD, f), 'utf8')]));
const pad = (n) => String(n).padStart(3, '0');
for (let v = 1; v <= args.variants; ++v) {
  const dir = path.join(args.out, 'heads', `h${pad(v)}`);
  mkdirSync(dir, { recursive: true });
  const s = proportions(v);
  for (const [file, text] of Object.entries(sources)) writeFileSync(path.join(dir, file), scaled(text, s));
  for (const side of ['neutral.mtl', 'eyes.png']) copyFileSync(path.join(HEAD, side), path.join(dir, side));
}
const lines = [];
for (let j = 0; j < args.jobs; ++j) {
  const variant = `heads/h${pad((j % args.variants) + 1)}`;
  const options = OPTION_SETS[(j + Math.floor(j / args.variants)) % OPTION_SETS.length];
  lines.push(JSON.stringify({ command: 'build', neutral: `${variant}/neutral.obj`, targetsDir: variant,
    output: `out/j${pad(j + 1)}.glb`, options }));
}
mkdirSync(path.join(args.out, 'out'), { recursive: true });
writeFileSync(path.join(args.out, 'manifest.jsonl'), lines.join('\n') + '\n');
console.log(`batch_sample: ${args.variants} variants (${expressions.length} expressions each), ` +
  `${args.jobs} jobs in ${path.join(args.out, 'manifest.jsonl')}`);
