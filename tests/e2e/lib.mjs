// Shared helpers for the end-to-end tests: run the CLI, validate outputs with the Khronos
// validator, load them in three.js. Each helper runs the real tool in a subprocess.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const BIN = process.env.MORPHKIT_BIN || path.join(ROOT, 'build', 'morphkit');
export const SHARED = process.env.MORPHKIT_SHARED || path.resolve(ROOT, '../shared');
export const ICT = path.join(SHARED, 'data', 'ict-facekit');
export const HEAD = path.join(ROOT, 'samples', 'head');

export function tempDir(prefix = 'morphkit-') {
  return mkdtempSync(path.join(tmpdir(), prefix));
}

// Runs `morphkit ARGS...`; returns { code, stdout, stderr }.
export function morphkit(...args) {
  const r = spawnSync(BIN, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

// Asserts the build succeeded and returns its result.
export function build(...args) {
  const r = morphkit('build', ...args);
  assert.equal(r.code, 0, `morphkit build ${args.join(' ')} failed:\n${r.stderr}`);
  return r;
}

// Asserts the Khronos validator reports 0 errors and 0 warnings for every file.
export function assertValid(...files) {
  const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/validate.mjs'), ...files], { encoding: 'utf8' });
  assert.equal(r.status, 0, `glTF-Validator:\n${r.stdout}${r.stderr}`);
}

// three.js GLTFLoader in Node (tools/js/three_load.mjs): the parsed JSON report.
export function threeLoad(file, ...args) {
  const r = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/three_load.mjs'), file, ...args],
    { encoding: 'utf8', maxBuffer: 1 << 28 });
  assert.equal(r.status, 0, `three.js could not load ${file}:\n${r.stderr}`);
  return JSON.parse(r.stdout);
}

export const haveIct = existsSync(path.join(ICT, 'generic_neutral_mesh.obj'));
export const ictSkip = haveIct ? false : `skipped: ${ICT} is absent (real-rig tests need ../shared/data/ict-facekit)`;

// `morphkit sample --format json` at `fps`: { clip: { times, byTarget: { name: [w per frame] } } }.
export function sampleByTarget(file, fps) {
  const r = morphkit('sample', file, '--fps', String(fps), '--format', 'json');
  if (r.code !== 0) throw new Error(`morphkit sample ${file} exited ${r.code}:\n${r.stderr}`);
  const out = {};
  for (const c of JSON.parse(r.stdout).clips) {
    const byTarget = {};
    c.targets.forEach((t, i) => { byTarget[t] = c.weights.map((row) => row[i]); });
    out[c.name] = { times: c.times, byTarget };
  }
  return out;
}
