// Writes samples/speech/hello.azure.json: an Azure TTS viseme event list as users save it
// (docs/speech.md), for "Hello, how are you? Fine, thank you. Bye!" (the line of hello.tsv), with
// <mstts:viseme type="FacialExpression"/> blend-shape frames. No outside data: the viseme IDs and
// times are written below by hand (Microsoft's en-US viseme table), and the frames are a stand-in
// for Azure's renderer: per ID a small ARKit pose of this script's own, held for the viseme and
// smoothed over 9 frames (0.15 s), plus two blinks and two raises of the inner brows. 60 fps,
// 6 decimals, 55 values a frame (the rolls 0), 30 frames an Animation chunk. Deterministic: the
// same bytes every run.
//   node samples/speech/make_azure.mjs [OUT.json]   (default: next to this script)
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { AZURE } from '../../tools/js/arkit.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] ?? path.join(here, 'hello.azure.json');

// [ms, Azure viseme ID]: h e l o | h a w | a r | j u | f a i n | θ æ ŋ k | j u | b a i, then silence.
const VISEMES = [[0, 0], [180, 12], [260, 4], [400, 14], [520, 8], [660, 7], [820, 0], [1000, 12], [1080, 2],
  [1280, 7], [1400, 0], [1480, 2], [1640, 5], [1760, 6], [1840, 7], [2040, 0], [2300, 18], [2400, 11], [2560, 6],
  [2660, 19], [2780, 0], [2900, 17], [2980, 1], [3120, 20], [3240, 7], [3440, 0], [3500, 21], [3580, 11], [3780, 6],
  [3900, 0], [4200, 0]];
// A mouth per ID (L/R shapes both sides): rough, enough to see the line.
const POSE = {
  0: {}, 1: { jawOpen: 0.45, mouthStretch: 0.15 }, 2: { jawOpen: 0.6, mouthLowerDown: 0.2 }, 4: { jawOpen: 0.35, mouthStretch: 0.25 },
  5: { jawOpen: 0.2, mouthFunnel: 0.35 }, 6: { jawOpen: 0.15, mouthSmile: 0.35 }, 7: { jawOpen: 0.1, mouthPucker: 0.75 },
  8: { jawOpen: 0.35, mouthFunnel: 0.55 }, 11: { jawOpen: 0.5, mouthSmile: 0.2 }, 12: { jawOpen: 0.3 },
  14: { jawOpen: 0.2, tongueOut: 0.1 }, 17: { jawOpen: 0.15, tongueOut: 0.35 }, 18: { mouthRollLower: 0.6, mouthUpperUp: 0.2 },
  19: { jawOpen: 0.15, mouthStretch: 0.1 }, 20: { jawOpen: 0.25 }, 21: { mouthPress: 0.6, mouthClose: 0.2, mouthRollLower: 0.15 },
};
const FPS = 60, CHUNK = 30, SMOOTH = 4;  // frames each side of the moving average
const BLINKS = [0.9, 2.6];               // seconds: the lids' lowest point; each blink 0.2 s
const BROWS = [[0.5, 0.4], [3.7, 0.3]];  // [seconds, weight]: browInnerUp raised on 'Hello' and 'Bye', 0.6 s each

const end = VISEMES[VISEMES.length - 1][0] / 1000;
const frames = Math.round(end * FPS);
const held = [];  // the pose of the viseme sounding at each frame, one number per Azure shape
for (let k = 0; k < frames; k++) {
  const t = k / FPS;
  let id = 0;
  for (const [ms, v] of VISEMES) if (ms / 1000 <= t) id = v;
  const pose = POSE[id];
  held.push(AZURE.map((name) => pose[name] ?? pose[name.replace(/(Left|Right)$/, '')] ?? 0));
}
const blink = (t) => Math.max(0, ...BLINKS.map((b) => 1 - Math.abs(t - b) / 0.1));
const brow = (t) => Math.max(0, ...BROWS.map(([b, w]) => w * Math.max(0, 1 - ((t - b) / 0.3) ** 2) ** 2));
const shapes = held.map((_, k) => AZURE.map((name, i) => {
  if (name === 'eyeBlinkLeft' || name === 'eyeBlinkRight') return Number(blink(k / FPS).toFixed(6));
  if (name === 'browInnerUp') return Number(brow(k / FPS).toFixed(6));
  let sum = 0, n = 0;
  for (let j = Math.max(0, k - SMOOTH); j <= Math.min(frames - 1, k + SMOOTH); j++, n++) sum += held[j][i];
  return Number((sum / n).toFixed(6));
}));

const events = VISEMES.map(([ms, id]) => ({ AudioOffset: ms * 10000, VisemeId: id }));
// The frames ride on the first events, one chunk each (they keep their own clock, FrameIndex / 60 s).
for (let c = 0, first = 0; first < frames; c++, first += CHUNK)
  events[c].Animation = JSON.stringify({ FrameIndex: first, BlendShapes: shapes.slice(first, first + CHUNK) });
writeFileSync(out, JSON.stringify(events, null, 1) + '\n');
console.log(`make_azure: ${out}: ${events.length} viseme events, ${frames} frames x 55 at ${FPS} fps (${end} s)`);
