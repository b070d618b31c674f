// KHR_meshopt_compression is not known to the pinned glTF-Validator (2.0.0-dev.3.10): it reports
// one info, UNSUPPORTED_EXTENSION, and then cannot see the data of any compressed bufferView (their
// parent views point into a fallback buffer without bytes), so accessor bounds, index ranges and
// animation inputs go unchecked. This module gives validate.mjs a decoded copy of such a GLB:
// every KHR_meshopt_compression view decoded with npm meshoptimizer 1.3.0's MeshoptDecoder (the
// reference implementation; filters undone) into one BIN chunk, the extension removed, so the
// validator checks the data itself.
import { MeshoptDecoder } from 'meshoptimizer/decoder';
import { parseGlb } from '../viewer/glb.mjs';

const NAME = 'KHR_meshopt_compression';

function glbBytes(json, bin) {
  const pad = (buf, byte) => Buffer.concat([buf, Buffer.alloc((4 - (buf.length % 4)) % 4, byte)]);
  const j = pad(Buffer.from(JSON.stringify(json), 'utf8'), 0x20), b = pad(bin, 0);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + j.length + 8 + b.length, 8);
  const chunk = (type, data) => { const h = Buffer.alloc(8); h.writeUInt32LE(data.length, 0); h.writeUInt32LE(type, 4); return [h, data]; };
  return new Uint8Array(Buffer.concat([header, ...chunk(0x4e4f534a, j), ...chunk(0x004e4942, b)]));
}

// `bytes`: a file's bytes. Returns null when it is not a GLB using KHR_meshopt_compression with
// all data in its BIN chunk; otherwise the decoded GLB's bytes. A stream that does not decode
// throws (the caller reports it as an error).
export async function decodedKhrMeshopt(bytes) {
  const buf = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (buf.length < 12 || buf.readUInt32LE(0) !== 0x46546c67) return null;
  const { json, bin } = parseGlb(buf);
  if (!(json.extensionsUsed ?? []).includes(NAME)) return null;
  // Buffer 0 is the BIN chunk; any other must be a fallback buffer (no bytes).
  if ((json.buffers ?? []).some((b, i) => b.uri !== undefined || (i > 0 && !b.extensions?.[NAME]?.fallback))) return null;
  await MeshoptDecoder.ready;
  const parts = [];
  let size = 0;
  const views = (json.bufferViews ?? []).map((v, i) => {
    const ext = v.extensions?.[NAME];
    let data;
    if (ext) {
      if (ext.buffer !== 0) throw new Error(`bufferViews/${i}: compressed data outside the BIN chunk`);
      const src = bin.subarray(ext.byteOffset ?? 0, (ext.byteOffset ?? 0) + ext.byteLength);
      data = new Uint8Array(ext.count * ext.byteStride);
      MeshoptDecoder.decodeGltfBuffer(data, ext.count, ext.byteStride, new Uint8Array(src), ext.mode, ext.filter ?? 'NONE');
    } else {
      if (v.buffer !== 0) throw new Error(`bufferViews/${i}: plain view outside the BIN chunk`);
      data = bin.subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
    }
    size = (size + 3) & ~3;
    const out = { ...v, buffer: 0, byteOffset: size };
    parts.push({ at: size, data });
    size += data.length;
    if (out.extensions) {
      const { [NAME]: _dropped, ...rest } = out.extensions;
      if (Object.keys(rest).length) out.extensions = rest; else delete out.extensions;
    }
    return out;
  });
  const out = Buffer.alloc((size + 3) & ~3);
  for (const p of parts) out.set(p.data, p.at);
  const decoded = { ...json, bufferViews: views, buffers: [{ byteLength: out.length }] };
  for (const list of ['extensionsUsed', 'extensionsRequired']) {
    if (!decoded[list]) continue;
    decoded[list] = decoded[list].filter((e) => e !== NAME);
    if (!decoded[list].length) delete decoded[list];
  }
  return glbBytes(decoded, out);
}
