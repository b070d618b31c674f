// GLB in and out for the hostile catalogue: read a .glb the CLI built, change its JSON, write it back.
import { readFileSync, writeFileSync } from 'node:fs';

// { json, bin } of a GLB file (bin may be empty).
export function readGlb(file) {
  const b = readFileSync(file);
  if (b.toString('latin1', 0, 4) !== 'glTF') throw new Error(`${file}: not a GLB`);
  const jsonLen = b.readUInt32LE(12);
  const json = JSON.parse(b.toString('utf8', 20, 20 + jsonLen));
  let bin = Buffer.alloc(0);
  const at = 20 + jsonLen;
  if (at + 8 <= b.length) bin = b.subarray(at + 8, at + 8 + b.readUInt32LE(at));
  return { json, bin };
}

const pad4 = (buf, fill) => {
  const extra = (4 - (buf.length % 4)) % 4;
  return extra ? Buffer.concat([buf, Buffer.alloc(extra, fill)]) : buf;
};

// Writes `json` as given: numbers beyond 2^53 can be passed as strings wrapped in BigNum(...) so the
// JSON keeps every digit (JSON.stringify would round them).
export function writeGlb(file, json, bin) {
  const text = JSON.stringify(json).replace(/"BigNum\((\d+)\)"/g, '$1');
  const j = pad4(Buffer.from(text, 'utf8'), 0x20);
  const parts = [Buffer.alloc(12), Buffer.alloc(8), j];
  parts[1].writeUInt32LE(j.length, 0);
  parts[1].writeUInt32LE(0x4e4f534a, 4);  // JSON
  if (bin && bin.length) {
    const b = pad4(Buffer.from(bin), 0);
    const h = Buffer.alloc(8);
    h.writeUInt32LE(b.length, 0);
    h.writeUInt32LE(0x004e4942, 4);  // BIN
    parts.push(h, b);
  }
  const out = Buffer.concat(parts);
  out.write('glTF', 0, 'latin1');
  out.writeUInt32LE(2, 4);
  out.writeUInt32LE(out.length, 8);
  writeFileSync(file, out);
}

// An exact integer in the JSON (see writeGlb), e.g. big(2n ** 62n).
export const big = (n) => `BigNum(${BigInt(n)})`;
