// Writes a synthetic Azure TTS blend-shape stream for tools/bench/speech_bench.sh (docs/speech.md):
// a JSON array of viseme events, one every 0.5 s, each with an Animation string of 30 frames at
// 60 fps of 55 values (the 52 ARKit shapes in Azure's order, then headRoll, leftEyeRoll,
// rightEyeRoll). The curves are deterministic and speech-like: per shape a baseline and two or three
// sines between 0.5 and 6 Hz (a jaw at syllable rate), values in [0, 1], 6 decimals as Azure writes.
//   node tools/bench/make_azure.mjs OUT.json [--seconds 600]
import { writeFileSync } from 'node:fs';

const args = process.argv.slice(2);
const out = args[0];
if (!out) {
  console.error('usage: node tools/bench/make_azure.mjs OUT.json [--seconds 600]');
  process.exit(2);
}
const seconds = args.includes('--seconds') ? Number(args[args.indexOf('--seconds') + 1]) : 600;
const FPS = 60, CHUNK = 30;

let seed = 0x5eed;  // mulberry32: the same stream every run
const rand = () => {
  seed = (seed + 0x6d2b79f5) | 0;
  let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
  t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};
const shapes = Array.from({ length: 55 }, () => ({ base: 0.05 + 0.2 * rand(),
  sines: Array.from({ length: 2 + Math.floor(rand() * 2) }, () => ({ f: 0.5 + 5.5 * rand(), a: 0.03 + 0.12 * rand(), p: 6.28 * rand() })) }));
const value = (s, t) => Math.min(1, Math.max(0, s.sines.reduce((v, w) => v + w.a * Math.sin(6.283185307 * w.f * t + w.p), s.base)));

const frames = seconds * FPS;
const events = [];
for (let first = 0; first < frames; first += CHUNK) {
  const blend = [];
  for (let k = first; k < Math.min(frames, first + CHUNK); k++) blend.push(shapes.map((s) => Number(value(s, k / FPS).toFixed(6))));
  events.push({ AudioOffset: Math.round((first / FPS) * 1e7), VisemeId: Math.floor(rand() * 22),
    Animation: JSON.stringify({ FrameIndex: first, BlendShapes: blend }) });
}
events.push({ AudioOffset: Math.round(seconds * 1e7), VisemeId: 0, Animation: '' });
writeFileSync(out, JSON.stringify(events));
console.log(`make_azure: ${out}: ${frames} frames x 55 values at ${FPS} fps in ${events.length} events`);
