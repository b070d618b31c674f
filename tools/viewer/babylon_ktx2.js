// Babylon.js reads KTX2 through a decoder module (babylon.ktx2Decoder.js and its wasm
// transcoders) that Babylon fetches from its CDN. That module is not an npm package we can pin
// (neither @babylonjs/ktx2decoder nor babylonjs-ktx2decoder is on the registry this project
// installs from), and offline the CDN fetch waits forever. This file is the module instead:
// Babylon's KhronosTextureContainer2 takes any object with a KTX2Decoder class whose decode()
// returns the decoded levels, and the decoding itself is Binomial's Basis Universal transcoder,
// the one three.js vendors (three/examples/jsm/libs/basis), served locally by serve.mjs: the
// transcoder Babylon's own module also wraps for ETC1S (msc_basis_transcoder).
//
// Every level is transcoded to RGBA8, which every WebGL device can sample; Babylon's module picks
// a GPU format (BC7, ASTC, ETC) when the device has one, which saves GPU memory (not compared here).
// Decoding runs on the page's thread (DefaultNumWorkers = 0): a worker would need the module as
// a script URL, and a face texture decodes in milliseconds.
import { KhronosTextureContainer2 } from '@babylonjs/core/Misc/khronosTextureContainer2.js';

const BASIS_DIR = new URL('/node_modules/three/examples/jsm/libs/basis/', location.href).href;
const RGBA32 = 13;        // basist::transcoder_texture_format::cTFRGBA32
const GL_RGBA8 = 0x8058;  // what KhronosTextureContainer2 takes as "uncompressed RGBA"
const KHR_DF_TRANSFER_SRGB = 2;

let basis = null;  // Promise of the initialised transcoder module
function loadBasis() {
  basis ??= (async () => {
    await new Promise((resolve, reject) => {
      const s = document.createElement('script');
      s.src = `${BASIS_DIR}basis_transcoder.js`;
      s.onload = resolve;
      s.onerror = () => reject(new Error(`KTX2: could not load the Basis transcoder from ${s.src}`));
      document.head.appendChild(s);
    });
    const res = await fetch(`${BASIS_DIR}basis_transcoder.wasm`);
    if (!res.ok) throw new Error(`KTX2: HTTP ${res.status} for basis_transcoder.wasm`);
    const wasmBinary = await res.arrayBuffer();
    const module = await new Promise((resolve) => {
      const m = { wasmBinary, onRuntimeInitialized: () => resolve(m) };
      window.BASIS(m);
    });
    module.initializeBasis();
    return module;
  })();
  return basis;
}

// Every file decoded, for tests (window.babylonKtx2Decoded): Babylon's upload of uncompressed levels
// leaves the texture's width and height at the last level's, so they cannot be read back from it.
const decoded = [];
window.babylonKtx2Decoded = decoded;

class KTX2Decoder {
  // data: the .ktx2 file's bytes. Returns what KhronosTextureContainer2._createTexture uploads.
  async decode(data) {
    const { KTX2File } = await loadBasis();
    const file = new KTX2File(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    try {
      if (!file.isValid()) throw new Error('KTX2: not a valid KTX2 file, or not Basis Universal (ETC1S/UASTC)');
      if ((file.getLayers() || 1) > 1 || file.getFaces() > 1) throw new Error('KTX2: array and cube textures are not supported');
      if (!file.startTranscoding()) throw new Error('KTX2: the Basis transcoder could not start on this file');
      const mipmaps = [];
      for (let level = 0; level < file.getLevels(); level++) {
        const info = file.getImageLevelInfo(level, 0, 0);
        const dst = new Uint8Array(file.getImageTranscodedSizeInBytes(level, 0, 0, RGBA32));
        if (!file.transcodeImage(dst, level, 0, 0, RGBA32, 0, -1, -1))
          throw new Error(`KTX2: level ${level} could not be transcoded`);
        mipmaps.push({ data: dst, width: info.origWidth, height: info.origHeight });
      }
      decoded.push({ width: file.getWidth(), height: file.getHeight(), levels: mipmaps.length });
      return {
        width: file.getWidth(),
        height: file.getHeight(),
        transcodedFormat: GL_RGBA8,
        mipmaps,
        isInGammaSpace: file.getDFDTransferFunc() === KHR_DF_TRANSFER_SRGB,
        hasAlpha: file.getHasAlpha(),
        transcoderName: 'Basis Universal (three.js libs/basis) to RGBA8',
      };
    } finally {
      file.close();
      file.delete();
    }
  }
}

// KhronosTextureContainer2 looks for a global KTX2DECODER when it is built with a worker count,
// as Babylon's glTF loader builds it; with no workers it uses the module in this thread. The CDN
// URLs are pointed at the local server too, so nothing can be fetched from outside.
window.KTX2DECODER = { KTX2Decoder, MSCTranscoder: {}, WASMMemoryManager: {} };
KhronosTextureContainer2.DefaultNumWorkers = 0;
for (const key of Object.keys(KhronosTextureContainer2.URLConfig))
  KhronosTextureContainer2.URLConfig[key] = `${BASIS_DIR}unused-${key}`;
