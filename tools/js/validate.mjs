#!/usr/bin/env node
// Validate .glb/.gltf files with the Khronos glTF-Validator (npm gltf-validator).
//
//   node tools/js/validate.mjs [--json] FILE...
//   node tools/js/validate.mjs --json --stdin < BUNDLE      (what `morphkit validate` runs)
//
// Exit status: 0 if every file has 0 errors and 0 warnings, 1 otherwise,
// 2 on a usage error or a file that cannot be read.
// Infos and hints are counted but never fail a file.
//
// --stdin: the files and every external file they name come on stdin, read and checked by morphkit
// (path policy, regular files only, size limits: docs/limits.md); this script then opens no file of
// the input at all. The bundle: one JSON line {"files": [{"uri", "size", "resources": [{"uri",
// "size"} | {"uri", "refused"}]}]}, then each file's bytes followed by its resources' bytes.
// Without --stdin, FILE's side files are read beside it, as given: for trusted files (the tests').
//
// KHR_texture_basisu (KTX2 textures) is not known to the pinned validator: basisu_check.mjs checks
// those images against the extension's rules instead, and the validator's two messages on each
// such image (mimeType not in its list, format not recognised) are moved out of the counts into
// the report's replacedByBasisuCheck, listed in the text output too. KHR_meshopt_compression files
// are also validated decoded (applyKhrMeshoptCheck below). KHR_animation_pointer channels: the
// validator checks only their target's node and path; pointer_check.mjs checks the pointers to morph
// weights (syntax, node, target index, SCALAR float output, duplicates), its findings counted as the
// validator's, and the report's pointerCheck says what was checked.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';
import { checkBasisu } from './basisu_check.mjs';
import { decodedKhrMeshopt } from './meshopt_khr_check.mjs';
import { checkPointers, POINTER_CHECKS } from './pointer_check.mjs';

const SEVERITY = ['error', 'warning', 'info', 'hint']; // validator's numeric severities 0..3

function usage(msg) {
  if (msg) console.error(`validate: ${msg}`);
  console.error('usage: node tools/js/validate.mjs [--json] FILE...');
  process.exit(2);
}

const args = process.argv.slice(2);
const json = args.includes('--json');
const fromStdin = args.includes('--stdin');
const files = args.filter((a) => a !== '--json' && a !== '--stdin');
for (const a of files) if (a.startsWith('--')) usage(`unknown option ${a}`);
if (fromStdin && files.length) usage('--stdin takes no FILE');
if (!fromStdin && files.length === 0) usage('no input files');

// Resolve external resources (.bin buffers, image files) relative to the asset,
// so a .gltf with side files is validated as a whole. data: URIs never reach
// this function: the validator decodes them itself.
function resourceReader(file) {
  const dir = path.dirname(path.resolve(file));
  return async (uri) => new Uint8Array(await readFile(path.resolve(dir, decodeURIComponent(uri))));
}

async function applyBasisuCheck(report, bytes, readResource) {
  let basisu;
  try {
    basisu = await checkBasisu(bytes, readResource);
  } catch (e) {
    // A fault in the check itself must not hide the validator's verdict: it is one more error.
    basisu = { messages: [{ code: 'BASISU_CHECK_FAILED', message: `the KHR_texture_basisu check failed: ${e.message}`, severity: 0 }], answers: () => false };
  }
  if (!basisu) return;
  const is = report.issues;
  report.replacedByBasisuCheck = is.messages.filter(basisu.answers);
  is.messages = is.messages.filter((m) => !basisu.answers(m)).concat(basisu.messages);
  const count = (sev) => is.messages.filter((m) => m.severity === sev).length;
  [is.numErrors, is.numWarnings, is.numInfos, is.numHints] = [0, 1, 2, 3].map(count);
}

// KHR_meshopt_compression is not known to the pinned validator either (one info,
// UNSUPPORTED_EXTENSION, and the compressed views' data unchecked): the file's decoded copy
// (meshopt_khr_check.mjs, npm meshoptimizer 1.3.0's decoder) is validated too, and its errors and
// warnings count for the file, marked "(decoded copy)".
async function applyKhrMeshoptCheck(report, bytes, file) {
  let decoded;
  try {
    decoded = await decodedKhrMeshopt(bytes);
  } catch (e) {
    decoded = e;
  }
  if (decoded === null) return;
  const is = report.issues;
  if (decoded instanceof Error) {
    is.messages.push({ code: 'KHR_MESHOPT_DECODE_FAILED', message: `KHR_meshopt_compression data does not decode: ${decoded.message}`, severity: 0 });
  } else {
    const copy = await validator.validateBytes(decoded, { uri: file, maxIssues: 0, writeTimestamp: false });
    report.khrMeshoptDecodedCopy = { numErrors: copy.issues.numErrors, numWarnings: copy.issues.numWarnings };
    for (const m of copy.issues.messages)
      if (m.severity <= 1) is.messages.push({ ...m, message: `(decoded copy) ${m.message}` });
  }
  const count = (sev) => is.messages.filter((m) => m.severity === sev).length;
  [is.numErrors, is.numWarnings, is.numInfos, is.numHints] = [0, 1, 2, 3].map(count);
}

function applyPointerCheck(report, bytes) {
  const r = checkPointers(bytes);
  if (!r) return;
  const is = report.issues;
  is.messages = is.messages.concat(r.messages);
  report.pointerCheck = { channels: r.channels, weightChannels: r.weightChannels, otherPointers: r.otherPointers,
    checks: POINTER_CHECKS, errors: r.messages.length };
  const count = (sev) => is.messages.filter((m) => m.severity === sev).length;
  [is.numErrors, is.numWarnings, is.numInfos, is.numHints] = [0, 1, 2, 3].map(count);
}

// The bundle on stdin (see the top): [{ uri, bytes, readResource }], every byte already read.
// Each file's bytes go straight into an array of the size the header gives, so node holds one copy
// of them (the validator makes its own: docs/limits.md), not the chunks and their concatenation.
async function stdinInputs() {
  const chunks = process.stdin[Symbol.asyncIterator]();
  let pending = Buffer.alloc(0);
  const more = async () => {
    const { value, done } = await chunks.next();
    if (done) usage('--stdin: the bundle is shorter than its header says');
    pending = value;
  };
  const head = [];
  for (;;) {
    const { value, done } = await chunks.next();
    if (done) usage('--stdin: no bundle header');
    pending = value;
    const nl = pending.indexOf(0x0a);
    if (nl < 0) { head.push(pending); continue; }
    head.push(pending.subarray(0, nl));
    pending = pending.subarray(nl + 1);
    break;
  }
  const header = JSON.parse(Buffer.concat(head).toString('utf8'));
  const take = async (n) => {
    const out = new Uint8Array(n);
    for (let at = 0; at < n;) {
      if (pending.length === 0) await more();
      const k = Math.min(n - at, pending.length);
      out.set(pending.subarray(0, k), at);
      pending = pending.subarray(k);
      at += k;
    }
    return out;
  };
  const inputs = [];
  for (const f of header.files) {
    const bytes = await take(f.size);
    const resources = new Map();
    for (const r of f.resources) resources.set(r.uri, r.refused === undefined ? await take(r.size) : new Error(r.refused));
    // Only what morphkit read: any other URI, or a refused one, is not loaded (the validator reports it).
    const readResource = async (uri) => {
      const r = resources.get(uri);
      if (r instanceof Uint8Array) return r;
      throw r || new Error(`${uri}: not read by morphkit`);
    };
    inputs.push({ uri: f.uri, bytes, readResource });
  }
  return inputs;
}

async function fileInputs() {
  const out = [];
  for (const file of files) {
    try {
      out.push({ uri: file, bytes: new Uint8Array(await readFile(file)), readResource: resourceReader(file) });
    } catch (e) {
      console.error(`validate: ${file}: cannot read: ${e.message}`);
      status = 2;
    }
  }
  return out;
}

let status = 0;
const reports = [];
for (const { uri: file, bytes, readResource } of fromStdin ? await stdinInputs() : await fileInputs()) {
  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: file,
      externalResourceFunction: readResource,
      maxIssues: 0, // 0 = unlimited; the default (100) would hide issues in big files
      writeTimestamp: false, // keep --json output reproducible
    });
  } catch (e) {
    // The promise rejects when the format cannot even be detected (e.g. an
    // empty or garbage file): that is an invalid asset, not a usage error.
    report = { uri: file, rejected: String(e), issues: { numErrors: 1, numWarnings: 0, numInfos: 0, numHints: 0, messages: [] } };
  }
  if (!report.rejected) await applyBasisuCheck(report, bytes, readResource);
  if (!report.rejected) await applyKhrMeshoptCheck(report, bytes, file);
  if (!report.rejected) applyPointerCheck(report, bytes);
  reports.push(report);
  const is = report.issues;
  if (is.numErrors > 0 || is.numWarnings > 0) status = Math.max(status, 1);
  if (json) continue;
  console.log(`validate: ${file}: ${is.numErrors} errors, ${is.numWarnings} warnings, ${is.numInfos} infos, ${is.numHints} hints`);
  if (report.rejected) console.log(`  error: validator rejected the file: ${report.rejected}`);
  for (const m of report.replacedByBasisuCheck ?? [])
    console.log(`  replaced: ${m.code} ${m.pointer} (the validator does not know KHR_texture_basisu; the image is checked by basisu_check.mjs)`);
  if (report.khrMeshoptDecodedCopy)
    console.log('  KHR_meshopt_compression: info UNSUPPORTED_EXTENSION (the validator does not know it); the decoded copy was validated too');
  if (report.pointerCheck)
    console.log(`  KHR_animation_pointer: ${report.pointerCheck.channels} pointer channels (${report.pointerCheck.weightChannels} on morph weights) ` +
      'checked by pointer_check.mjs (the validator checks only their target node and path)');
  for (const m of is.messages) {
    if (m.severity > 1) continue; // infos/hints: counted above, listed only with --json
    // JSON issues carry a JSON pointer, GLB/binary issues a byte offset instead.
    const where = m.pointer ?? (m.offset !== undefined ? `@${m.offset}` : '-');
    console.log(`  ${SEVERITY[m.severity]}: ${m.code} ${where}: ${m.message}`);
  }
}
// Not process.exit: it would cut a report larger than the pipe's 64 KiB buffer (node writes to
// pipes asynchronously); the process ends once stdout is drained.
if (json) process.stdout.write(JSON.stringify(reports, null, 2) + '\n');
process.exitCode = status;
