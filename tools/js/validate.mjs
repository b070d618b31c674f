#!/usr/bin/env node
// Validate .glb/.gltf files with the Khronos glTF-Validator (npm gltf-validator).
//
//   node tools/js/validate.mjs [--json] FILE...
//
// Exit status: 0 if every file has 0 errors and 0 warnings, 1 otherwise,
// 2 on a usage error or a file that cannot be read.
// Infos and hints are counted but never fail a file.
//
// KHR_texture_basisu (KTX2 textures) is not known to the pinned validator: basisu_check.mjs checks
// those images against the extension's rules instead, and the validator's two messages on each
// such image (mimeType not in its list, format not recognised) are moved out of the counts into
// the report's replacedByBasisuCheck, listed in the text output too. KHR_meshopt_compression files
// are also validated decoded (applyKhrMeshoptCheck below).
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';
import { checkBasisu } from './basisu_check.mjs';
import { decodedKhrMeshopt } from './meshopt_khr_check.mjs';

const SEVERITY = ['error', 'warning', 'info', 'hint']; // validator's numeric severities 0..3

function usage(msg) {
  if (msg) console.error(`validate: ${msg}`);
  console.error('usage: node tools/js/validate.mjs [--json] FILE...');
  process.exit(2);
}

const args = process.argv.slice(2);
const json = args.includes('--json');
const files = args.filter((a) => a !== '--json');
for (const a of files) if (a.startsWith('--')) usage(`unknown option ${a}`);
if (files.length === 0) usage('no input files');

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

let status = 0;
const reports = [];
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate: ${file}: cannot read: ${e.message}`);
    status = 2;
    continue;
  }
  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: file,
      externalResourceFunction: resourceReader(file),
      maxIssues: 0, // 0 = unlimited; the default (100) would hide issues in big files
      writeTimestamp: false, // keep --json output reproducible
    });
  } catch (e) {
    // The promise rejects when the format cannot even be detected (e.g. an
    // empty or garbage file): that is an invalid asset, not a usage error.
    report = { uri: file, rejected: String(e), issues: { numErrors: 1, numWarnings: 0, numInfos: 0, numHints: 0, messages: [] } };
  }
  if (!report.rejected) await applyBasisuCheck(report, bytes, resourceReader(file));
  if (!report.rejected) await applyKhrMeshoptCheck(report, bytes, file);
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
  for (const m of is.messages) {
    if (m.severity > 1) continue; // infos/hints: counted above, listed only with --json
    // JSON issues carry a JSON pointer, GLB/binary issues a byte offset instead.
    const where = m.pointer ?? (m.offset !== undefined ? `@${m.offset}` : '-');
    console.log(`  ${SEVERITY[m.severity]}: ${m.code} ${where}: ${m.message}`);
  }
}
if (json) console.log(JSON.stringify(reports, null, 2));
process.exit(status);
