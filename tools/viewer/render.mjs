#!/usr/bin/env node
// Pictures of a .glb from the viewer page in headless Chromium (WebGL2 on SwiftShader):
//
//   node tools/viewer/render.mjs FILE --out PNG [--targets all|neutral,NAME,...]          contact sheet
//   node tools/viewer/render.mjs FILE --out PNG --clip NAME [--frames 0,12,24|--count N]  clip strip
//   options: --size PX (tile, default 320)  --cols N  --fit LO,HI (part of the model's height to
//            fill a tile, default 0,1)  --yaw DEG (camera turn, default 0)  --title TEXT
//
// A contact sheet has the neutral and each target at weight 1, labelled; a strip has the clip's
// frames (at the clip's extras.fps, default 24), labelled with frame number and weights.
import { writeFileSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer } from './serve.mjs';
import { launch, waitLoaded } from './browser.mjs';

function usage(msg) {
  if (msg) console.error(`render: ${msg}`);
  console.error('usage: node tools/viewer/render.mjs FILE --out PNG [--targets all|neutral,NAME,...] ' +
                '[--clip NAME [--frames K,K,...|--count N]] [--size PX] [--cols N] [--fit LO,HI] [--yaw DEG] [--title TEXT]');
  process.exit(2);
}

const opts = { file: null, out: null, targets: 'all', clip: null, frames: null, count: 8, size: 320, cols: 0,
               fit: [0, 1], yaw: 0, title: null };
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; i++) {
  const a = argv[i], next = () => { if (i + 1 >= argv.length) usage(`${a} needs a value`); return argv[++i]; };
  if (a === '--out' || a === '-o') opts.out = next();
  else if (a === '--targets') opts.targets = next();
  else if (a === '--clip') opts.clip = next();
  else if (a === '--frames') opts.frames = next().split(',').map(Number);
  else if (a === '--count') opts.count = Number(next());
  else if (a === '--size') opts.size = Number(next());
  else if (a === '--cols') opts.cols = Number(next());
  else if (a === '--fit') opts.fit = next().split(',').map(Number);
  else if (a === '--yaw') opts.yaw = Number(next());
  else if (a === '--title') opts.title = next();
  else if (a.startsWith('-')) usage(`unknown option ${a}`);
  else if (!opts.file) opts.file = a;
  else usage('only one FILE');
}
if (!opts.file || !opts.out) usage('FILE and --out are required');
if (!(opts.size >= 64 && opts.size <= 2048)) usage('--size must be 64..2048');
if (opts.frames && opts.frames.some((k) => !Number.isInteger(k) || k < 0)) usage('--frames takes frame numbers');
if (opts.fit.length !== 2 || opts.fit.some((x) => !Number.isFinite(x))) usage('--fit takes LO,HI');

const srv = await startServer({ file: opts.file, port: 0 });
const browser = await launch({ width: opts.size, height: opts.size });
let status = 0;
try {
  const { page } = browser;
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  await page.goto(`${srv.viewerUrl}&render=1&size=${opts.size}`);
  const r = await waitLoaded(page, 1);
  if (r.status !== 'loaded') throw new Error(`the viewer could not load ${opts.file}: ${r.error}`);
  const dataUrl = await page.evaluate(async (o) => {
    const v = window.morphkitViewer;
    v.frameModel({ fit: o.fit, yaw: o.yaw });
    const tiles = []; // { label, sub, draw() }
    if (o.clip) {
      const clip = v.clips.find((c) => c.name === o.clip);
      if (!clip) throw new Error(`no clip "${o.clip}"; clips: ${v.clips.map((c) => c.name).join(', ') || '(none)'}`);
      const frames = o.frames ?? Array.from({ length: o.count }, (_, i) => Math.round((i * clip.frames) / Math.max(1, o.count - 1)));
      for (const k of frames) {
        tiles.push({ label: `frame ${k}`, set: () => v.seek(clip.name, Math.min(k, clip.frames)),
                     sub: () => Object.entries(v.namedInfluences()).filter(([, w]) => w > 0.005)
                                  .map(([n, w]) => `${n} ${w.toFixed(2)}`).join(', ') || 'neutral' });
      }
      o.heading = o.title ?? `${clip.name}: ${clip.frames} frames at ${clip.fps} fps, ${clip.interpolation}${clip.curve ? ` (${clip.curve})` : ''}`;
    } else {
      const names = o.targets === 'all' ? ['neutral', ...v.targetNames] : o.targets.split(',');
      for (const n of names) {
        if (n !== 'neutral' && !v.targetNames.includes(n)) throw new Error(`no target "${n}"`);
        tiles.push({ label: n, set: () => { v.reset(); if (n !== 'neutral') v.setWeight(n, 1); }, sub: () => (n === 'neutral' ? 'all weights 0' : 'weight 1') });
      }
      o.heading = o.title;
    }
    const S = o.size, cols = o.cols || (o.clip ? tiles.length : Math.min(tiles.length, 4)), rows = Math.ceil(tiles.length / cols);
    const labelH = 38, headH = o.heading ? 30 : 0;
    const sheet = document.createElement('canvas');
    sheet.width = cols * S;
    sheet.height = headH + rows * (S + labelH);
    const ctx = sheet.getContext('2d');
    ctx.fillStyle = '#1e1f22';
    ctx.fillRect(0, 0, sheet.width, sheet.height);
    if (o.heading) {
      ctx.fillStyle = '#e8e8ea';
      ctx.font = '15px "DejaVu Sans", sans-serif';
      ctx.fillText(o.heading, 10, 20);
    }
    tiles.forEach((t, i) => {
      t.set();
      v.renderNow();
      const x = (i % cols) * S, y = headH + Math.floor(i / cols) * (S + labelH);
      ctx.drawImage(v.canvas, x, y, S, S);
      ctx.fillStyle = '#e8e8ea';
      ctx.font = 'bold 14px "DejaVu Sans", sans-serif';
      ctx.fillText(t.label, x + 8, y + S + 16);
      ctx.fillStyle = '#a9acb3';
      ctx.font = '11px "DejaVu Sans", sans-serif';
      ctx.fillText(t.sub(), x + 8, y + S + 31, S - 16);
    });
    return sheet.toDataURL('image/png');
  }, opts);
  if (pageErrors.length) throw new Error(`page errors: ${pageErrors.join('; ')}`);
  mkdirSync(path.dirname(path.resolve(opts.out)), { recursive: true });
  writeFileSync(opts.out, Buffer.from(dataUrl.split(',')[1], 'base64'));
  console.log(`render: wrote ${opts.out}`);
} catch (e) {
  console.error(`render: ${e.message ?? e}`);
  status = 1;
} finally {
  await browser.close();
  await srv.close();
}
process.exit(status);
