// KHR_texture_basisu checks that the pinned glTF-Validator (2.0.0-dev.3.10, the newest on npm)
// does not make: it does not know the extension, so on every KTX2 image it reports
// VALUE_NOT_IN_LIST (/images/N/mimeType "image/ktx2") and IMAGE_UNRECOGNIZED_FORMAT (/images/N),
// and it never looks inside the KTX2 file. This module checks what the extension's specification
// requires (extensions/2.0/Khronos/KHR_texture_basisu/README.md, "KTX v2 Images with Basis
// Universal Supercompression"), parsing the container with the pinned npm ktx-parse, and tells
// validate.mjs which of the validator's messages it answers for. validate.mjs keeps those messages
// in its report (replacedByBasisuCheck), so nothing is hidden.
import { read as readKtx2 } from 'ktx-parse';
import { parseGlb } from '../viewer/glb.mjs';

const EXT = 'KHR_texture_basisu';
const GLB_MAGIC = 0x46546c67;
const ERROR = 0, WARNING = 1, INFO = 2;
// KTX2 / Khronos Data Format constants (KTX 2.0 specification; ktx-parse's constants.d.ts).
const SUPERCOMPRESSION = { NONE: 0, BASISLZ: 1, ZSTD: 2 };
const MODEL_ETC1S = 163, MODEL_UASTC = 166;
const CHANNEL_ETC1S = { RGB: 0, AAA: 15 }, CHANNEL_UASTC = { RGB: 0, RGBA: 3 };
const PRIMARIES_UNSPECIFIED = 0, PRIMARIES_BT709 = 1, TRANSFER_LINEAR = 1, TRANSFER_SRGB = 2;
const FLAG_ALPHA_PREMULTIPLIED = 1;
const MIPMAP_MIN_FILTERS = new Set([9984, 9985, 9986, 9987]);  // NEAREST_MIPMAP_NEAREST .. LINEAR_MIPMAP_LINEAR

// { json, bin } of a .glb or .gltf file's bytes; null when they are neither (the validator says why).
function containerOf(bytes) {
  const b = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  try {
    if (b.length >= 12 && b.readUInt32LE(0) === GLB_MAGIC) {
      const { json, bin } = parseGlb(b);
      return json && typeof json === 'object' ? { json, bin: bin.length ? bin : null } : null;
    }
    const json = JSON.parse(b.toString('utf8'));
    return json && typeof json === 'object' ? { json, bin: null } : null;
  } catch {
    return null;
  }
}

// Images used as colour data (sRGB) versus data (linear), from the materials that reference each
// texture (glTF 2.0 §3.9: base colour and emissive are sRGB, the other maps linear).
function textureUsage(json) {
  const usage = new Map();  // texture index -> Set of 'color' | 'data'
  const mark = (info, kind) => {
    if (info && Number.isInteger(info.index)) (usage.get(info.index) ?? usage.set(info.index, new Set()).get(info.index)).add(kind);
  };
  for (const m of Array.isArray(json.materials) ? json.materials : []) {
    mark(m?.pbrMetallicRoughness?.baseColorTexture, 'color');
    mark(m?.emissiveTexture, 'color');
    mark(m?.pbrMetallicRoughness?.metallicRoughnessTexture, 'data');
    mark(m?.normalTexture, 'data');
    mark(m?.occlusionTexture, 'data');
  }
  return usage;
}

// The bytes of image `index`, or a string saying why they cannot be had.
async function imageBytes(json, bin, index, readResource) {
  const image = json.images[index];
  if (typeof image.uri === 'string') {
    const data = /^data:[^,]*;base64,(.*)$/s.exec(image.uri);
    if (data) return new Uint8Array(Buffer.from(data[1], 'base64'));
    try { return await readResource(image.uri); } catch (e) { return `cannot read ${image.uri}: ${e.message}`; }
  }
  const bv = Number.isInteger(image.bufferView) ? json.bufferViews?.[image.bufferView] : undefined;
  const buffer = bv && Number.isInteger(bv.buffer) ? json.buffers?.[bv.buffer] : undefined;
  if (!bv || !buffer || !Number.isInteger(bv.byteLength) || !Number.isInteger(bv.byteOffset ?? 0)) return 'no valid bufferView';
  let data = null;
  if (typeof buffer.uri === 'string') {
    const d = /^data:[^,]*;base64,(.*)$/s.exec(buffer.uri);
    try { data = d ? new Uint8Array(Buffer.from(d[1], 'base64')) : await readResource(buffer.uri); } catch (e) { return `cannot read ${buffer.uri}: ${e.message}`; }
  } else data = bin;
  const start = bv.byteOffset ?? 0;
  if (!data || start + bv.byteLength > data.length) return 'bufferView outside its buffer';
  return data.subarray(start, start + bv.byteLength);
}

// The spec's rules for one KTX2 file. `kinds`: how materials use it ('color' / 'data');
// `wantsMips`: a referring texture's sampler minifies with mipmaps (or has no sampler).
function ktx2Messages(ktx, pointer, kinds, wantsMips) {
  const out = [];
  const say = (severity, code, message) => out.push({ code: `BASISU_${code}`, message, severity, pointer });
  const dfd = ktx.dataFormatDescriptor[0];
  if (!dfd) { say(ERROR, 'NO_DFD', 'the KTX2 file has no data format descriptor'); return out; }
  const channels = dfd.samples.map((s) => s.channelType & 0x0f);
  const same = (want) => channels.length === want.length && want.every((c, i) => channels[i] === c);
  if (dfd.colorModel === MODEL_ETC1S) {
    if (ktx.supercompressionScheme !== SUPERCOMPRESSION.BASISLZ)
      say(ERROR, 'SUPERCOMPRESSION', `ETC1S needs supercompressionScheme 1 (BasisLZ), not ${ktx.supercompressionScheme}`);
    if (!same([CHANNEL_ETC1S.RGB]) && !same([CHANNEL_ETC1S.RGB, CHANNEL_ETC1S.AAA]))
      say(ERROR, 'CHANNELS', `ETC1S channels must be [RGB] or [RGB, AAA], not [${channels}]`);
  } else if (dfd.colorModel === MODEL_UASTC) {
    if (ktx.supercompressionScheme !== SUPERCOMPRESSION.NONE && ktx.supercompressionScheme !== SUPERCOMPRESSION.ZSTD)
      say(ERROR, 'SUPERCOMPRESSION', `UASTC needs supercompressionScheme 0 (none) or 2 (Zstandard), not ${ktx.supercompressionScheme}`);
    if (!same([CHANNEL_UASTC.RGB]) && !same([CHANNEL_UASTC.RGBA]))
      say(ERROR, 'CHANNELS', `UASTC channels must be [RGB] or [RGBA], not [${channels}]`);
  } else {
    say(ERROR, 'COLOR_MODEL', `colorModel ${dfd.colorModel} is neither ETC1S (163) nor UASTC (166): not a Basis Universal texture`);
  }
  if (ktx.vkFormat !== 0) say(ERROR, 'VK_FORMAT', `vkFormat must be 0 (VK_FORMAT_UNDEFINED) for Basis Universal, not ${ktx.vkFormat}`);
  if (ktx.pixelWidth % 4 || ktx.pixelHeight % 4 || !ktx.pixelWidth || !ktx.pixelHeight)
    say(ERROR, 'DIMENSIONS', `pixelWidth and pixelHeight must be non-zero multiples of 4, not ${ktx.pixelWidth} x ${ktx.pixelHeight}`);
  if (ktx.pixelDepth !== 0 || ktx.layerCount !== 0 || ktx.faceCount !== 1)
    say(ERROR, 'NOT_2D', `a material texture must be 2D (pixelDepth 0, layerCount 0, faceCount 1), not ${ktx.pixelDepth}, ${ktx.layerCount}, ${ktx.faceCount}`);
  const text = (v) => (typeof v === 'string' ? v : v instanceof Uint8Array ? new TextDecoder().decode(v) : '').replace(/\0+$/, '');
  if ('KTXswizzle' in ktx.keyValue && text(ktx.keyValue.KTXswizzle) !== 'rgba')
    say(ERROR, 'SWIZZLE', `KTXswizzle must be "rgba" or absent, not "${text(ktx.keyValue.KTXswizzle)}"`);
  if ('KTXorientation' in ktx.keyValue && text(ktx.keyValue.KTXorientation) !== 'rd')
    say(ERROR, 'ORIENTATION', `KTXorientation must be "rd" or absent, not "${text(ktx.keyValue.KTXorientation)}"`);
  if (kinds.has('color') && (dfd.colorPrimaries !== PRIMARIES_BT709 || dfd.transferFunction !== TRANSFER_SRGB))
    say(ERROR, 'COLOR_SPACE', `colour data (base colour, emissive) needs BT.709 primaries (1) and the sRGB transfer (2), not ${dfd.colorPrimaries} and ${dfd.transferFunction}`);
  if (kinds.has('data') && (dfd.colorPrimaries !== PRIMARIES_UNSPECIFIED || dfd.transferFunction !== TRANSFER_LINEAR))
    say(ERROR, 'COLOR_SPACE', `non-colour data (normal, occlusion, metallic-roughness) needs unspecified primaries (0) and the linear transfer (1), not ${dfd.colorPrimaries} and ${dfd.transferFunction}`);
  if (dfd.flags & FLAG_ALPHA_PREMULTIPLIED)
    say(ERROR, 'PREMULTIPLIED', 'KHR_DF_FLAG_ALPHA_PREMULTIPLIED is set, which no glTF core material asks for');
  const fullPyramid = Math.floor(Math.log2(Math.max(ktx.pixelWidth, ktx.pixelHeight, 1))) + 1;
  if (wantsMips && ktx.levelCount < fullPyramid)
    say(WARNING, 'MIP_PYRAMID', `a sampler minifies with mipmaps (or the texture has none), so the image should hold a full mip pyramid: ${ktx.levelCount || 1} of ${fullPyramid} levels`);
  return out;
}

// The check on one file. Returns null when the file does not use KHR_texture_basisu; otherwise
// { messages, answers(message) }: our messages, and whether a validator message is one of the two
// it reports on a KTX2 image for want of knowing the extension (those images are checked here).
export async function checkBasisu(bytes, readResource) {
  const c = containerOf(bytes);
  if (!c || !Array.isArray(c.json.extensionsUsed) || !c.json.extensionsUsed.includes(EXT)) return null;
  const { json, bin } = c;
  const messages = [];
  const say = (severity, code, message, pointer) => messages.push({ code: `BASISU_${code}`, message, severity, pointer });
  const images = Array.isArray(json.images) ? json.images : [];
  const required = Array.isArray(json.extensionsRequired) && json.extensionsRequired.includes(EXT);
  const usage = textureUsage(json);
  const refs = new Map();  // image index -> { kinds, wantsMips }
  (Array.isArray(json.textures) ? json.textures : []).forEach((t, i) => {
    const ext = t?.extensions?.[EXT];
    if (!ext) return;
    const at = `/textures/${i}/extensions/${EXT}/source`;
    if (!Number.isInteger(ext.source) || ext.source < 0 || ext.source >= images.length) {
      say(ERROR, 'SOURCE', `source ${JSON.stringify(ext.source)} is not an image index (the file has ${images.length})`, at);
      return;
    }
    if (t.source === undefined && !required)
      say(ERROR, 'NOT_REQUIRED', `texture ${i} has no fallback source, so ${EXT} must be in extensionsRequired`, `/textures/${i}`);
    const sampler = Number.isInteger(t.sampler) ? json.samplers?.[t.sampler] : undefined;
    const r = refs.get(ext.source) ?? { kinds: new Set(), wantsMips: false };
    for (const k of usage.get(i) ?? []) r.kinds.add(k);
    r.wantsMips ||= sampler === undefined || sampler.minFilter === undefined || MIPMAP_MIN_FILTERS.has(sampler.minFilter);
    refs.set(ext.source, r);
  });
  const checked = new Set();
  for (const [index, { kinds, wantsMips }] of [...refs].sort((a, b) => a[0] - b[0])) {
    const at = `/images/${index}`, image = images[index];
    if (!image || typeof image !== 'object') { say(ERROR, 'IMAGE', `image ${index} is not an object`, at); continue; }
    if (image.mimeType !== undefined && image.mimeType !== 'image/ktx2') {
      say(ERROR, 'MIME_TYPE', `an image referenced by ${EXT} must be image/ktx2, not ${JSON.stringify(image.mimeType)}`, `${at}/mimeType`);
      continue;
    }
    const data = await imageBytes(json, bin, index, readResource);
    if (typeof data === 'string') { say(ERROR, 'IMAGE_DATA', `the KTX2 image cannot be read: ${data}`, at); continue; }
    let ktx;
    try { ktx = readKtx2(data); } catch (e) { say(ERROR, 'KTX2_INVALID', `not a valid KTX2 file: ${e.message}`, at); continue; }
    const found = ktx2Messages(ktx, at, kinds, wantsMips);
    messages.push(...found);
    checked.add(index);
    say(INFO, 'CHECKED', `${EXT} image: KTX2 ${ktx.pixelWidth} x ${ktx.pixelHeight}, ${ktx.levelCount || 1} level(s), `
      + `${ktx.dataFormatDescriptor[0]?.colorModel === MODEL_UASTC ? 'UASTC' : 'ETC1S'}; checked by tools/js/basisu_check.mjs `
      + 'because glTF-Validator does not know the extension', at);
  }
  const answers = (m) => {
    const k = /^\/images\/(\d+)(\/mimeType)?$/.exec(m.pointer ?? '');
    if (!k || !checked.has(Number(k[1]))) return false;
    return (m.code === 'VALUE_NOT_IN_LIST' && k[2] && images[Number(k[1])]?.mimeType === 'image/ktx2')
      || (m.code === 'IMAGE_UNRECOGNIZED_FORMAT' && !k[2]);
  };
  return { messages, answers };
}
