#!/usr/bin/env node
// Plots one captured channel, the fitted curve a glTF player evaluates from the built file, and the
// file's keys, as an SVG rendered to PNG by headless Chromium (docs/capture.md, README figure).
// The curve is evaluated here, in JS, from the file's sampler per glTF 2.0 Appendix C (no morphkit code).
//   node tools/plot_capture.mjs TAKE.csv FILE.glb --channel EyeBlinkLeft --target eyeBlink_L
//        [--from 0] [--to 8] [--timecode-fps 60] [--tolerance 0.001] [--title TEXT] -o OUT.png [--svg OUT.svg]
import { readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

const argv = process.argv.slice(2);
const opt = (name, def) => (argv.includes(name) ? argv[argv.indexOf(name) + 1] : def);
const [takeFile, glbFile] = argv.filter((a, i) => !a.startsWith('-') && (i === 0 || !argv[i - 1].startsWith('-')));
const channel = opt('--channel'), target = opt('--target'), out = opt('-o');
if (!takeFile || !glbFile || !channel || !target || !out) {
  console.error('usage: node tools/plot_capture.mjs TAKE.csv FILE.glb --channel NAME --target NAME [--from S] [--to S] -o OUT.png');
  process.exit(2);
}
const tcFps = Number(opt('--timecode-fps', 60)), tol = Number(opt('--tolerance', 0.001));

// --- the take: rows (time from the first row, value) of one column -------------------------------
function readTake(file) {
  const lines = readFileSync(file, 'utf8').replace(/^\uFEFF/, '').trim().split(/\r?\n/);
  const header = lines[0].split(',').map((h) => h.trim());
  const c = header.indexOf(channel);
  if (c < 0) throw new Error(`${file}: no column ${channel}`);
  const tc = header.findIndex((h) => h.toLowerCase() === 'timecode');
  const ti = header.findIndex((h) => h.toLowerCase() === 'time');
  const timeOf = (cells) => {
    if (tc < 0) return Number(cells[ti]);
    const [h, m, s, f] = cells[tc].replace(';', ':').split(':').map(Number);
    return (h * 60 + m) * 60 + s + f / tcFps;
  };
  const rows = lines.slice(1).map((l) => l.split(',')).map((cells) => [timeOf(cells), Number(cells[c])]);
  const t0 = rows[0][0];
  return rows.map(([t, v]) => [t - t0, v]);
}

// --- the file: key times, and the weight of one target, per glTF ---------------------------------
function readGlb(file) {
  const b = readFileSync(file);
  const jsonLen = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + jsonLen).toString('utf8'));
  const bin = b.subarray(20 + jsonLen + 8);
  const floats = (a) => {
    const acc = json.accessors[a], view = json.bufferViews[acc.bufferView];
    if (acc.componentType !== 5126) throw new Error('plot_capture reads float samplers only');
    const off = (view.byteOffset ?? 0) + (acc.byteOffset ?? 0);
    return new Float32Array(bin.buffer.slice(bin.byteOffset + off, bin.byteOffset + off + acc.count * 4));
  };
  const names = json.meshes[0].extras.targetNames;
  const i = names.indexOf(target);
  if (i < 0) throw new Error(`${file}: no target ${target}`);
  const sampler = json.animations[0].samplers[0];
  return { input: floats(sampler.input), output: floats(sampler.output), mode: sampler.interpolation ?? 'LINEAR',
    n: names.length, i, name: json.animations[0].name };
}

function evaluate({ input, output, mode, n, i }, t) {
  const cubic = mode === 'CUBICSPLINE';
  const v = (k) => output[(cubic ? 3 * k + 1 : k) * n + i];
  if (t <= input[0]) return v(0);
  if (t >= input[input.length - 1]) return v(input.length - 1);
  let k = 0;
  while (t >= input[k + 1]) k++;
  const td = input[k + 1] - input[k], s = (t - input[k]) / td;
  if (mode === 'STEP') return v(k);
  if (!cubic) return v(k) * (1 - s) + v(k + 1) * s;
  const b = output[(3 * k + 2) * n + i], a = output[(3 * k + 3) * n + i], s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v(k) + td * (s3 - 2 * s2 + s) * b + (-2 * s3 + 3 * s2) * v(k + 1) + td * (s3 - s2) * a;
}

const take = readTake(takeFile);
const glb = readGlb(glbFile);
const from = Number(opt('--from', 0)), to = Number(opt('--to', take[take.length - 1][0]));
const rows = take.filter(([t]) => t >= from && t <= to);
const keys = Array.from(glb.input).map((t, k) => [t, glb.output[(glb.mode === 'CUBICSPLINE' ? 3 * k + 1 : k) * glb.n + glb.i]])
  .filter(([t]) => t >= from && t <= to);
const worst = Math.max(...rows.map(([t, v]) => Math.abs(evaluate(glb, t) - v)));

// --- SVG ------------------------------------------------------------------------------------------
const W = 1200, H = 440, L = 70, R = 20, T = 70, B = 50;
const vs = rows.map(([, v]) => v);
const lo = Math.min(0, ...vs) - 0.05, hi = Math.max(1, ...vs) + 0.05;
const x = (t) => L + ((t - from) / (to - from)) * (W - L - R);
const y = (v) => T + ((hi - v) / (hi - lo)) * (H - T - B);
const curve = [];
for (let p = 0; p <= 2400; p++) {
  const t = from + ((to - from) * p) / 2400;
  curve.push(`${x(t).toFixed(1)},${y(evaluate(glb, t)).toFixed(1)}`);
}
const grid = [];
for (let v = Math.ceil(lo * 4) / 4; v <= hi; v += 0.25)
  grid.push(`<line x1="${L}" x2="${W - R}" y1="${y(v)}" y2="${y(v)}" stroke="#e4e4e4"/><text x="${L - 8}" y="${y(v) + 4}" text-anchor="end">${v.toFixed(2)}</text>`);
for (let t = Math.ceil(from); t <= to; t += 1)
  grid.push(`<line y1="${T}" y2="${H - B}" x1="${x(t)}" x2="${x(t)}" stroke="#eeeeee"/><text x="${x(t)}" y="${H - B + 18}" text-anchor="middle">${t} s</text>`);
const title = opt('--title', `${channel} -> ${target}: ${rows.length} captured rows, ${keys.length} ${glb.mode} keys, ` +
  `max error ${worst.toExponential(2)} (tolerance ${tol})`);
const svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="DejaVu Sans, sans-serif" font-size="13">
<rect width="${W}" height="${H}" fill="white"/>
${grid.join('\n')}
<text x="${L}" y="28" font-size="15">${title}</text>
${rows.map(([t, v]) => `<circle cx="${x(t).toFixed(1)}" cy="${y(v).toFixed(1)}" r="2" fill="#9a9a9a"/>`).join('')}
<polyline points="${curve.join(' ')}" fill="none" stroke="#1f5fbf" stroke-width="1.6"/>
${keys.map(([t, v]) => `<circle cx="${x(t).toFixed(1)}" cy="${y(v).toFixed(1)}" r="4" fill="none" stroke="#d0342c" stroke-width="1.6"/>`).join('')}
<g transform="translate(${L},${T - 26})">
<circle cx="6" cy="-4" r="2.5" fill="#9a9a9a"/><text x="16" y="0">captured rows (weight)</text>
<line x1="200" x2="218" y1="-4" y2="-4" stroke="#1f5fbf" stroke-width="1.6"/><text x="224" y="0">fitted curve, as a glTF player evaluates it</text>
<circle cx="530" cy="-4" r="4" fill="none" stroke="#d0342c" stroke-width="1.6"/><text x="540" y="0">keys (shared by all targets of the clip)</text></g>
</svg>`;
if (opt('--svg')) writeFileSync(opt('--svg'), svg);

const profile = mkdtempSync(path.join(tmpdir(), 'morphkit-plot-'));
try {
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/lib/chromium/chromium', headless: true, viewport: { width: W, height: H },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run'],
  });
  const page = await ctx.newPage();
  await page.setContent(`<html><body style="margin:0">${svg}</body></html>`);
  await page.screenshot({ path: out, clip: { x: 0, y: 0, width: W, height: H } });
  await ctx.close();
} finally {
  rmSync(profile, { recursive: true, force: true });
}
console.log(`plot_capture: ${out}: ${title}`);
