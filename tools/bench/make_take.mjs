// Writes a synthetic face-capture take and a small rig to play it on, for tools/bench/capture_bench.sh:
//   OUTDIR/take.csv   a Live Link Face CSV (Timecode at FPS, 52 ARKit channels, 9 rotation columns)
//   OUTDIR/rig/       neutral.obj (a 32x32 grid) and one target OBJ per ARKit channel, named the
//                     ICT way (EyeBlinkLeft -> eyeBlink_L), so the automatic mapping drives all 52.
// The curves are deterministic and capture-like: per channel a slow baseline, two or three sines
// between 0.1 and 2 Hz, blinks (a 150 ms pulse every 2-5 s) on the blink channels, and uniform
// noise of +-NOISE weight (capture jitter; the default stays below the default fit tolerance).
//   node tools/bench/make_take.mjs OUTDIR [--seconds 120] [--fps 60] [--noise 0.0002] [--clamp]
// --clamp keeps every value within [0, 1], as ARKit and Live Link Face write them (without it the
// sums of sines and blinks reach -0.3 and 1.3).
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';

import { ARKIT, ROTATIONS } from '../js/arkit.mjs';

const args = process.argv.slice(2);
const out = args[0];
if (!out) {
  console.error('usage: node tools/bench/make_take.mjs OUTDIR [--seconds 120] [--fps 60] [--noise 0.0002]');
  process.exit(2);
}
const opt = (name, def) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : def);
const seconds = opt('--seconds', 120), fps = opt('--fps', 60), noise = opt('--noise', 0.0002);
const clamp = args.includes('--clamp');

// A small deterministic generator (mulberry32): the same take every run.
let seed = 0x5eed;
const rand = () => {
  seed = (seed + 0x6d2b79f5) | 0;
  let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
  t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};

const channels = ARKIT.map((name) => {
  const sines = Array.from({ length: 2 + Math.floor(rand() * 2) }, () => ({
    f: 0.1 + rand() * 1.9, a: 0.05 + rand() * 0.15, p: rand() * 2 * Math.PI }));
  const blinks = [];
  if (name.startsWith('EyeBlink')) for (let t = 1 + rand() * 2; t < seconds; t += 2 + rand() * 3) blinks.push(t);
  return { name, base: 0.1 + rand() * 0.3, sines, blinks };
});
const value = (c, t) => {
  let v = c.base + 0.05 * Math.sin(0.05 * t + c.base * 10);
  for (const s of c.sines) v += s.a * Math.sin(2 * Math.PI * s.f * t + s.p);
  for (const b of c.blinks) if (Math.abs(t - b) < 0.15) v += 0.9 * Math.cos(((t - b) / 0.15) * Math.PI / 2) ** 2;
  v += noise * (2 * rand() - 1);
  return clamp ? Math.min(1, Math.max(0, v)) : v;
};

mkdirSync(path.join(out, 'rig'), { recursive: true });
const pad = (n) => String(n).padStart(2, '0');
const lines = [['Timecode', 'BlendShapeCount', ...ARKIT, ...ROTATIONS].join(',')];
for (let k = 0; k <= seconds * fps; k++) {
  const f = 10 * 3600 * fps + k, s = Math.floor(f / fps);
  const tc = `${pad(Math.floor(s / 3600))}:${pad(Math.floor(s / 60) % 60)}:${pad(s % 60)}:${pad(f % fps)}.000`;
  lines.push([tc, ARKIT.length, ...channels.map((c) => value(c, k / fps).toFixed(6)), ...ROTATIONS.map(() => '0')].join(','));
}
writeFileSync(path.join(out, 'take.csv'), lines.join('\n') + '\n');

// The rig: a 32 x 32 grid; target i lifts a different patch of it.
const N = 32;
const grid = (lift) => {
  const v = [];
  for (let y = 0; y <= N; y++) for (let x = 0; x <= N; x++) v.push(`v ${x / N} ${y / N} ${lift(x, y).toFixed(6)}`);
  const f = [];
  for (let y = 0; y < N; y++) for (let x = 0; x < N; x++) {
    const i = y * (N + 1) + x + 1;
    f.push(`f ${i} ${i + 1} ${i + N + 2} ${i + N + 1}`);
  }
  return `${v.join('\n')}\n${f.join('\n')}\n`;
};
writeFileSync(path.join(out, 'rig', 'neutral.obj'), grid(() => 0));
ARKIT.forEach((name, i) => {
  const side = name.endsWith('Left') ? '_L' : name.endsWith('Right') ? '_R' : '';
  const stem = name.replace(/(Left|Right)$/, '');
  const target = stem[0].toLowerCase() + stem.slice(1) + side;
  const cx = (i % 8) * 4 + 2, cy = Math.floor(i / 8) * 4 + 2;
  writeFileSync(path.join(out, 'rig', `${target}.obj`), grid((x, y) => Math.max(0, 0.05 - 0.01 * Math.hypot(x - cx, y - cy))));
});
console.log(`make_take: ${path.join(out, 'take.csv')}: ${lines.length - 1} rows x ${ARKIT.length} channels at ${fps} fps`);
