#!/usr/bin/env node
// A facecap-like test file (three.js's facecap.glb has 52 ARKit targets, a KTX2/Basis texture and
// meshopt-compressed, quantized geometry): takes a .glb morphkit built with --quantize --compress
// meshopt and gives every material one KTX2 (Basis Universal ETC1S, KHR_texture_basisu, no PNG
// fallback) base-colour texture, encoded here by the pinned npm ktx2-encoder from a procedural
// 64 x 64 skin-like pattern. The PNG it replaces stays in the buffer, unused (a validator info).
// With --fallback the textures keep their PNG as `source` and get the KTX2 through the extension,
// listed in extensionsUsed only: the extension's way to serve readers that lack it.
//   node tools/js/make_facecap_like.mjs [--fallback] IN.glb OUT.glb
import { encodeToKTX2 } from 'ktx2-encoder';
import { readGlb, writeGlb } from '../viewer/glb.mjs';

const args = process.argv.slice(2);
const fallback = args.includes('--fallback');
const [input, output] = args.filter((a) => a !== '--fallback');
if (!input || !output) {
  console.error('usage: node tools/js/make_facecap_like.mjs [--fallback] IN.glb OUT.glb');
  process.exit(2);
}

// Warm skin with darker freckle-like spots on a 16-pixel lattice and a vertical gradient.
const W = 64, H = 64, rgba = new Uint8Array(W * H * 4);
for (let y = 0; y < H; y++)
  for (let x = 0; x < W; x++) {
    const spot = ((x % 16) - 8) ** 2 + ((y % 16) - 8) ** 2 < 6 ? 0.75 : 1;
    const shade = (0.85 + 0.15 * (y / H)) * spot;
    const i = 4 * (y * W + x);
    rgba.set([Math.round(225 * shade), Math.round(170 * shade), Math.round(140 * shade), 255], i);
  }
const ktx2 = Buffer.from(await encodeToKTX2(new Uint8Array(1), {
  isUASTC: false, generateMipmap: true,  // morphkit's sampler minifies with mipmaps: a full pyramid (KHR_texture_basisu SHOULD)
  imageDecoder: async () => ({ width: W, height: H, data: rgba }),
}));

const glb = readGlb(input);
const { json } = glb;
const offset = Math.ceil(glb.bin.length / 4) * 4;
const bin = Buffer.concat([glb.bin, Buffer.alloc(offset - glb.bin.length), ktx2]);
json.buffers[0].byteLength = bin.length;
json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: ktx2.length });
json.images = [...(json.images ?? []), { bufferView: json.bufferViews.length - 1, mimeType: 'image/ktx2', name: 'skin-ktx2' }];
json.samplers ??= [{ magFilter: 9729, minFilter: 9729, wrapS: 10497, wrapT: 10497 }];
const ktx2Image = json.images.length - 1;
if (fallback) {
  // Every texture keeps its PNG source; readers of the extension take the KTX2 instead.
  if (!json.textures?.length) throw new Error(`${input}: --fallback needs a file with textures`);
  for (const t of json.textures) t.extensions = { ...(t.extensions ?? {}), KHR_texture_basisu: { source: ktx2Image } };
  json.extensionsUsed = [...new Set([...(json.extensionsUsed ?? []), 'KHR_texture_basisu'])];
} else {
  json.textures = [{ sampler: 0, extensions: { KHR_texture_basisu: { source: ktx2Image } } }];
  // The old PNG texture is gone: its image would be unused, so it goes too (its bytes stay, unused).
  json.images = [json.images[ktx2Image]];
  json.textures[0].extensions.KHR_texture_basisu.source = 0;
  for (const m of json.materials) (m.pbrMetallicRoughness ??= {}).baseColorTexture = { index: 0 };
  for (const key of ['extensionsUsed', 'extensionsRequired'])
    json[key] = [...new Set([...(json[key] ?? []), 'KHR_texture_basisu'])];
}
writeGlb(output, { json, bin });
console.log(`make_facecap_like: ${output}: KTX2 ${ktx2.length} bytes, ${json.materials.length} materials${fallback ? ', PNG fallback kept' : ''}`);
