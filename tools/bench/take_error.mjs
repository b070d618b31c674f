// The largest |played weight - captured weight| of a glTF file against the Live Link Face take it
// was built from, at every row of the take, for every channel that a target of the same name
// (make_take.mjs's naming: EyeBlinkLeft -> eyeBlink_L) plays. The file is played by
// `morphkit sample` at BETWEEN times the take's rate (any tool's file: morphkit's or gltfpack's).
// Also the largest overshoot: at the BETWEEN - 1 points strictly between each pair of rows, how far
// the played weight leaves the two rows' range (0 when the curve stays between its neighbours).
//   node tools/bench/take_error.mjs TAKE.csv FILE.glb [--fps 60] [--between 5]   (MORPHKIT_BIN overrides the binary)
import { readFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const [takeFile, glb] = process.argv.slice(2);
const args = process.argv.slice(2);
const fps = args.includes('--fps') ? Number(args[args.indexOf('--fps') + 1]) : 60;
const between = args.includes('--between') ? Number(args[args.indexOf('--between') + 1]) : 5;
const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const BIN = process.env.MORPHKIT_BIN || path.join(ROOT, 'build', 'morphkit');

const lines = readFileSync(takeFile, 'utf8').trim().split('\n');
const header = lines[0].split(',');
const rows = lines.slice(1).map((l) => l.split(','));
const targetOf = (name) => {
  const side = name.endsWith('Left') ? '_L' : name.endsWith('Right') ? '_R' : '';
  const stem = name.replace(/(Left|Right)$/, '');
  return stem[0].toLowerCase() + stem.slice(1) + side;
};
const r = spawnSync(BIN, ['sample', glb, '--format', 'json', '--fps', String(fps * between)], { encoding: 'utf8', maxBuffer: 1 << 30 });
if (r.status !== 0) {
  console.error(r.stderr);
  process.exit(1);
}
const clip = JSON.parse(r.stdout).clips[0];
if (clip.weights.length < (rows.length - 1) * between + 1) throw new Error(`${glb}: ${clip.weights.length} frames for ${rows.length} rows`);
let worst = { error: 0, row: 0, channel: '' }, over = { excess: 0, at: 0, channel: '' }, channels = 0;
header.forEach((name, c) => {
  const i = clip.targets.indexOf(targetOf(name));
  if (c < 2 || i < 0) return;
  channels++;
  rows.forEach((row, k) => {
    const v = Number(row[c]);
    const e = Math.abs(clip.weights[k * between][i] - v);
    if (e > worst.error) worst = { error: e, row: k, channel: name };
    if (k + 1 === rows.length) return;
    const w = Number(rows[k + 1][c]), lo = Math.min(v, w), hi = Math.max(v, w);
    for (let m = 1; m < between; m++) {
      const p = clip.weights[k * between + m][i], excess = Math.max(lo - p, p - hi, 0);
      if (excess > over.excess) over = { excess, at: (k * between + m) / (fps * between), channel: name };
    }
  });
});
console.log(JSON.stringify({ file: glb, rows: rows.length, channels, maxError: worst.error, at: worst.row / fps, channel: worst.channel,
  between, maxOvershoot: over.excess, overshootAt: over.at, overshootChannel: over.channel }));
