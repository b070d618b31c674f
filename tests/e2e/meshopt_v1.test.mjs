// KHR_meshopt_compression against the reference (issue 26): every stream type morphkit writes,
// encoded by morphkit (tests/meshopt_v1_tool.cpp: the vertex codec v1 of meshopt_v1_encode.cpp and
// the index codec), must decode BIT-EXACTLY with npm meshoptimizer 1.3.0's MeshoptDecoder (wasm)
// and its reference JavaScript decoder (meshopt_decoder_reference.js); and what npm meshoptimizer
// 1.3.0's MeshoptEncoder writes (vertex codec versions 0 and 1, every level, index codecs, the four
// filters) must decode with morphkit's KHR reader path exactly as the wasm decoder decodes it.
// Then a whole build with --meshopt-extension khr: Khronos validator, three.js r187, `inspect`.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { writeFileSync, readFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { MeshoptDecoder } from 'meshoptimizer/decoder';
import { MeshoptEncoder } from 'meshoptimizer/encoder';
import { ROOT, tempDir, build, morphkit, assertValid, threeLoad, HEAD } from './lib.mjs';

const { MeshoptDecoder: ReferenceDecoder } = await import(
  path.join(ROOT, 'node_modules/meshoptimizer/meshopt_decoder_reference.js'));
await MeshoptDecoder.ready;
await MeshoptEncoder.ready;

const TOOL = process.env.MESHOPT_V1_TOOL || path.join(ROOT, 'build/tests/meshopt_v1_tool');
const toolSkip = existsSync(TOOL) ? false : `skipped: ${TOOL} not built (target meshopt_v1_tool)`;

// A deterministic generator (xorshift32): the same streams every run.
function rng(seed) {
  let s = seed >>> 0 || 1;
  return () => { s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0; return s; };
}

// Streams shaped like morphkit's outputs, `count` elements of `stride` bytes.
function makeStream(kind, count, stride, seed) {
  const r = rng(seed), b = new Uint8Array(count * stride), dv = new DataView(b.buffer);
  for (let i = 0; i < count; i++) {
    const e = i * stride;
    for (let k = 0; k + 1 < stride; k += 2) {
      if (kind === 'positions') dv.setUint16(e + k, 8000 + Math.round(3000 * Math.sin(0.01 * i + k)) + (r() % 7), true);
      else if (kind === 'morphDeltas') dv.setInt16(e + k, (r() % 41) - 20, true);
      else if (kind === 'sparseDeltas') dv.setInt16(e + k, r() % 13 === 0 ? (r() % 200) - 100 : 0, true);
      else if (kind === 'normals') { b[e + k] = r() % 255; b[e + k + 1] = r() % 255; }
      else if (kind === 'random') dv.setUint16(e + k, r() & 0xffff, true);
    }
    if (kind === 'animation')  // float key times and weights: smooth floats
      for (let k = 0; k + 3 < stride; k += 4) dv.setFloat32(e + k, i / 30 + k * 0.25 + (r() % 3) * 1e-4, true);
  }
  return b;
}

// Runs the C++ tool over a list of jobs; returns its stdout lines (one per failed job).
function runTool(dir, jobs) {
  const file = path.join(dir, `jobs-${Math.random().toString(36).slice(2)}.json`);
  writeFileSync(file, JSON.stringify(jobs));
  const r = spawnSync(TOOL, [file], { encoding: 'utf8' });
  return { code: r.status, failures: r.stdout.split('\n').filter(Boolean), stderr: r.stderr };
}

const bytesEqual = (a, b) => a.length === b.length && Buffer.compare(Buffer.from(a), Buffer.from(b)) === 0;

const KINDS = ['positions', 'normals', 'morphDeltas', 'sparseDeltas', 'animation', 'random'];
const STRIDES = [4, 8, 12, 16, 20, 24, 32, 36, 48, 60, 64];
// 0 and 1; odd counts; groups of 16 and blocks of 256 (and of 128, 64: strides 64, 128...) edges.
const COUNTS = [0, 1, 3, 15, 16, 17, 63, 64, 65, 127, 128, 129, 255, 256, 257, 1001];

test('morphkit v1 vertex streams decode bit-exactly with npm meshoptimizer 1.3.0 (wasm and reference JS)',
  { skip: toolSkip }, () => {
    const dir = tempDir('morphkit-v1-');
    const cases = [];
    let seed = 1;
    for (const kind of KINDS)
      for (const stride of STRIDES)
        for (const count of COUNTS) {
          const raw = makeStream(kind, count, stride, seed++);
          const name = `${kind}-${stride}-${count}`;
          writeFileSync(path.join(dir, `${name}.raw`), raw);
          cases.push({ name, kind, count, stride, raw });
        }
    // Animation outputs keep one key's weights per element (--weight-outputs normalized: 52 ARKit
    // targets at 16 bits are 104 bytes), up to the codec's 256-byte stride.
    for (const stride of [104, 128, 256])
      for (const count of [1, 17, 257]) {
        const raw = makeStream('animation', count, stride, seed++);
        const name = `animation-${stride}-${count}`;
        writeFileSync(path.join(dir, `${name}.raw`), raw);
        cases.push({ name, kind: 'animation', count, stride, raw });
      }
    const r = runTool(dir, cases.map((c) => ({ op: 'encode', mode: 'ATTRIBUTES', count: c.count, stride: c.stride,
      in: path.join(dir, `${c.name}.raw`), out: path.join(dir, `${c.name}.v1`) })));
    assert.equal(r.code, 0, r.failures.join('\n') + r.stderr);
    let ours = 0, theirs = 0;
    for (const c of cases) {
      const stream = new Uint8Array(readFileSync(path.join(dir, `${c.name}.v1`)));
      assert.equal(stream[0], 0xa1, `${c.name}: header byte`);
      const wasm = new Uint8Array(c.count * c.stride);
      MeshoptDecoder.decodeVertexBuffer(wasm, c.count, c.stride, stream);
      assert.ok(bytesEqual(wasm, c.raw), `${c.name}: the wasm decoder's bytes differ from the input`);
      const ref = new Uint8Array(c.count * c.stride);
      ReferenceDecoder.decodeVertexBuffer(ref, c.count, c.stride, stream.slice());
      assert.ok(bytesEqual(ref, c.raw), `${c.name}: the reference decoder's bytes differ from the input`);
      if (c.count > 0) {
        ours += stream.length;
        theirs += MeshoptEncoder.encodeVertexBufferLevel(c.raw, c.count, c.stride, 3, 1).length;
      }
    }
    // Not a requirement of the format, a note for the size work: ours against theirs at level 3.
    console.log(`# v1 streams: morphkit ${ours} bytes, meshoptimizer 1.3.0 level 3 ${theirs} bytes (${cases.length} streams)`);
  });

test('npm meshoptimizer 1.3.0 encodings (v0/v1, levels 0-3) decode in morphkit exactly as its wasm decoder does',
  { skip: toolSkip }, () => {
    const dir = tempDir('morphkit-v1-');
    const jobs = [], expect = [];
    let seed = 1000;
    for (const kind of KINDS)
      for (const stride of [4, 8, 12, 16, 32, 64])
        for (const count of [1, 17, 256, 257, 1001])
          for (const [version, level] of [[0, 2], [1, 0], [1, 1], [1, 2], [1, 3]]) {
            const raw = makeStream(kind, count, stride, seed++);
            const stream = MeshoptEncoder.encodeVertexBufferLevel(raw, count, stride, level, version);
            assert.equal(stream[0], 0xa0 | version);
            const name = `${kind}-${stride}-${count}-v${version}-l${level}`;
            writeFileSync(path.join(dir, `${name}.bin`), stream);
            jobs.push({ op: 'decode', mode: 'ATTRIBUTES', count, stride, in: path.join(dir, `${name}.bin`),
              out: path.join(dir, `${name}.out`) });
            expect.push({ name, raw });
          }
    // Index streams: TRIANGLES (16- and 32-bit) and INDICES from npm's encoder.
    const r0 = rng(5);
    for (const [count, size] of [[3, 4], [3, 2], [300, 4], [3000, 2], [3000, 4]]) {
      const idx = new Uint32Array(count);
      for (let i = 0; i < count; i++) idx[i] = Math.floor(i / 2) + (r0() % 5);  // local, strip-like reuse
      for (const mode of ['TRIANGLES', 'INDICES']) {
        const typed = size === 2 ? new Uint16Array(idx) : idx;
        const source = new Uint8Array(typed.buffer);
        const stream = mode === 'TRIANGLES' ? MeshoptEncoder.encodeIndexBuffer(source, count, size)
          : MeshoptEncoder.encodeIndexSequence(source, count, size);
        const wasm = new Uint8Array(count * size);
        MeshoptDecoder.decodeGltfBuffer(wasm, count, size, stream, mode);
        const name = `${mode}-${count}-${size}`;
        writeFileSync(path.join(dir, `${name}.bin`), stream);
        jobs.push({ op: 'decode', mode, count, stride: size, in: path.join(dir, `${name}.bin`), out: path.join(dir, `${name}.out`) });
        expect.push({ name, raw: wasm });
      }
    }
    // Filters: npm's filter encoders, then v1; compared with the wasm decoder's filtered output.
    const r1 = rng(77);
    const unit = (n, comps) => {  // unit vectors / quaternions / colours in [0, 1]
      const f = new Float32Array(n * 4);
      for (let i = 0; i < n; i++) {
        let l = 0;
        for (let k = 0; k < comps; k++) { f[4 * i + k] = (r1() % 2001) / 1000 - 1; l += f[4 * i + k] ** 2; }
        for (let k = 0; k < comps; k++) f[4 * i + k] /= Math.sqrt(l) || 1;
      }
      return f;
    };
    const filters = [
      ['OCTAHEDRAL', 4, () => MeshoptEncoder.encodeFilterOct(unit(500, 3), 500, 4, 8)],
      ['OCTAHEDRAL', 8, () => MeshoptEncoder.encodeFilterOct(unit(500, 3), 500, 8, 12)],
      ['QUATERNION', 8, () => MeshoptEncoder.encodeFilterQuat(unit(500, 4), 500, 8, 12)],
      ['EXPONENTIAL', 12, () => MeshoptEncoder.encodeFilterExp(new Float32Array(1500).map((_, i) => Math.sin(i) * 100), 500, 12, 15)],
      ['COLOR', 4, () => MeshoptEncoder.encodeFilterColor(new Float32Array(2000).map(() => (r1() % 1001) / 1000), 500, 4, 8)],
      ['COLOR', 8, () => MeshoptEncoder.encodeFilterColor(new Float32Array(2000).map(() => (r1() % 1001) / 1000), 500, 8, 12)],
    ];
    const filterCases = [];
    for (const [filter, stride, make] of filters) {
      const filtered = make();
      const stream = MeshoptEncoder.encodeVertexBufferLevel(filtered, 500, stride, 2, 1);
      const wasm = new Uint8Array(500 * stride);
      MeshoptDecoder.decodeVertexBuffer(wasm, 500, stride, stream, filter);
      const name = `filter-${filter}-${stride}`;
      writeFileSync(path.join(dir, `${name}.bin`), stream);
      jobs.push({ op: 'decode', mode: 'ATTRIBUTES', filter, count: 500, stride, in: path.join(dir, `${name}.bin`),
        out: path.join(dir, `${name}.out`) });
      filterCases.push({ name, filter, stride, wasm });
    }
    const r = runTool(dir, jobs);
    assert.equal(r.code, 0, r.failures.join('\n') + r.stderr);
    for (const e of expect)
      assert.ok(bytesEqual(readFileSync(path.join(dir, `${e.name}.out`)), e.raw), `${e.name}: morphkit decodes other bytes`);
    // The extension specifies filter results to one unit in the last place, except EXPONENTIAL: exact.
    for (const c of filterCases) {
      const ours = readFileSync(path.join(dir, `${c.name}.out`));
      const width = c.filter === 'EXPONENTIAL' ? 4 : c.stride / 4;
      let worst = 0, differing = 0;
      for (let i = 0; i < ours.length; i += width) {
        const a = width === 1 ? ours[i] : width === 2 ? ours.readUInt16LE(i) : ours.readUInt32LE(i);
        const b = width === 1 ? c.wasm[i] : width === 2 ? c.wasm[i] | (c.wasm[i + 1] << 8)
          : (c.wasm[i] | (c.wasm[i + 1] << 8) | (c.wasm[i + 2] << 16) | (c.wasm[i + 3] << 24)) >>> 0;
        const signedDiff = width === 4 ? (a === b ? 0 : Infinity)
          : Math.abs(((a << (32 - 8 * width)) >> (32 - 8 * width)) - ((b << (32 - 8 * width)) >> (32 - 8 * width)));
        const unsignedDiff = Math.abs(a - b);
        const d = c.filter === 'COLOR' ? unsignedDiff : signedDiff;
        if (d > 0) differing++;
        worst = Math.max(worst, d);
      }
      console.log(`# ${c.name}: ${differing} components differ from the wasm decoder, by at most ${worst}`);
      assert.ok(worst <= (c.filter === 'EXPONENTIAL' ? 0 : 1), `${c.name}: off by ${worst}`);
    }
  });

test('morphkit TRIANGLES streams decode the same in npm meshoptimizer 1.3.0 and morphkit', { skip: toolSkip }, () => {
  const dir = tempDir('morphkit-v1-');
  const r0 = rng(11), jobs = [], cases = [];
  for (const count of [3, 30, 3000]) {
    const idx = new Uint32Array(count);
    for (let i = 0; i < count; i++) idx[i] = Math.floor(i / 3) + (r0() % 4);
    writeFileSync(path.join(dir, `t${count}.raw`), new Uint8Array(idx.buffer));
    jobs.push({ op: 'encode', mode: 'TRIANGLES', count, stride: 4, in: path.join(dir, `t${count}.raw`), out: path.join(dir, `t${count}.enc`) });
    jobs.push({ op: 'decode', mode: 'TRIANGLES', count, stride: 4, in: path.join(dir, `t${count}.enc`), out: path.join(dir, `t${count}.dec`) });
    cases.push({ count, idx });
  }
  const r = runTool(dir, jobs);
  assert.equal(r.code, 0, r.failures.join('\n') + r.stderr);
  for (const { count, idx } of cases) {
    const stream = new Uint8Array(readFileSync(path.join(dir, `t${count}.enc`)));
    assert.equal(stream[0], 0xe1);
    const wasm = new Uint8Array(count * 4), ref = new Uint8Array(count * 4);
    MeshoptDecoder.decodeIndexBuffer(wasm, count, 4, stream);
    ReferenceDecoder.decodeIndexBuffer(ref, count, 4, stream.slice());
    const ours = readFileSync(path.join(dir, `t${count}.dec`));
    assert.ok(bytesEqual(wasm, ours), `${count}: wasm and morphkit differ`);
    assert.ok(bytesEqual(ref, ours), `${count}: reference and morphkit differ`);
    // The codec may rotate a triangle (abc -> bca, winding kept): compare with the input up to rotation.
    const got = new Uint32Array(wasm.buffer);
    for (let t = 0; t < count; t += 3) {
      const [a, b, c] = idx.slice(t, t + 3), g = got.slice(t, t + 3).join(',');
      assert.ok([[a, b, c], [b, c, a], [c, a, b]].some((x) => x.join(',') === g), `triangle ${t / 3}: ${g}`);
    }
  }
});

// A whole build with --meshopt-extension khr (the flag is the library's BuildOptions::meshoptExtension).
const haveKhrFlag = /--meshopt-extension/.test(morphkit('build', '--help').stdout || '');
const buildSkip = !haveKhrFlag ? 'skipped: this morphkit has no --meshopt-extension'
  : existsSync(path.join(HEAD, 'neutral.obj')) ? false : 'samples/head not generated yet';

test('--meshopt-extension khr: valid, loads in three.js r187 with the weights of `morphkit sample`, reads back',
  { skip: buildSkip }, () => {
    const dir = tempDir('morphkit-khr-');
    const timeline = path.join(HEAD, '..', 'timelines', 'demo.json');
    const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--timeline', timeline, '--name', 'head',
      '--quantize', '--compress', 'meshopt'];
    const ext = path.join(dir, 'ext.glb'), khr = path.join(dir, 'khr.glb'), khr2 = path.join(dir, 'khr2.glb');
    build(...args, '-o', ext);
    build(...args, '--meshopt-extension', 'khr', '--threads', '1', '-o', khr);
    build(...args, '--meshopt-extension', 'khr', '--threads', '2', '-o', khr2);
    assert.ok(readFileSync(khr).equals(readFileSync(khr2)), '--threads 1 and 2 differ');
    assertValid(khr);
    const json = JSON.parse(readFileSync(khr).subarray(20, 20 + readFileSync(khr).readUInt32LE(12)));
    assert.ok(json.extensionsRequired.includes('KHR_meshopt_compression'));
    assert.ok(!JSON.stringify(json).includes('EXT_meshopt_compression'));
    assert.ok(json.bufferViews.some((v) => v.extensions?.KHR_meshopt_compression?.mode === 'ATTRIBUTES'));
    const sizes = [ext, khr].map((f) => readFileSync(f).length);
    console.log(`# samples/head + demo timeline: EXT ${sizes[0]} bytes, KHR ${sizes[1]} bytes`);
    assert.ok(sizes[1] < sizes[0], `KHR (${sizes[1]}) is not smaller than EXT (${sizes[0]})`);
    // morphkit reads its own KHR file as it reads the EXT one.
    const sample = (f) => morphkit('sample', f, '--format', 'json');
    const [se, sk] = [ext, khr].map(sample);
    assert.equal(sk.code, 0, sk.stderr);
    assert.deepEqual(JSON.parse(sk.stdout).clips, JSON.parse(se.stdout).clips,
      'sampled weights of the KHR file differ from the EXT file');
    const inspect = JSON.parse(morphkit('inspect', khr, '--json').stdout);
    assert.ok(inspect.extensionsUsed.includes('KHR_meshopt_compression'));
    // three.js r187 (its bundled meshopt decoder) against `morphkit sample`, within 1e-5.
    const fps = 24;
    const three = threeLoad(khr, '--sample', '--fps', String(fps));
    const expected = Object.fromEntries(JSON.parse(morphkit('sample', khr, '--format', 'json', '--fps', String(fps)).stdout)
      .clips.map((c) => [c.name, c.weights]));
    let worst = 0;
    for (const [clip, frames] of Object.entries(expected)) {
      assert.ok(three.samples[clip], `clip ${clip} missing in three.js`);
      assert.equal(three.samples[clip].length, frames.length, `clip ${clip}: frame count`);
      frames.forEach((w, k) => w.forEach((v, i) => { worst = Math.max(worst, Math.abs(three.samples[clip][k][i] - v)); }));
    }
    console.log(`# three.js vs morphkit sample on the KHR file: largest weight difference ${worst}`);
    assert.ok(worst <= 1e-5, `three.js weights off by ${worst}`);
    assert.equal(three.meshes[0].targetNames.length, inspect.meshes[0].targets.length);
  });

// The morph-aware options of issue 26 (docs/compression.md): bounded rounding keeps every base and
// morphed position within --position-error (3D); --normal-delta-error keeps every morphed normal
// within max(its bound, the plain rounding's error); the file is smaller; every KHR view decodes to
// the same bytes in npm meshoptimizer 1.3.0's wasm decoder, its reference JS decoder and morphkit.
const haveBounded = /bounded/.test(morphkit('build', '--help').stdout || '');
test('--morph-rounding bounded and --normal-delta-error: within their bounds, smaller, every view decodes the same',
  { skip: buildSkip || (!haveBounded && 'skipped: no --morph-rounding bounded') || toolSkip }, async () => {
    const { decodeWorld, positionError } = await import('./glbdecode.mjs');
    const dir = tempDir('morphkit-bounded-');
    const base = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--name', 'head'];
    const ref = path.join(dir, 'ref.glb');
    build(...base, '--sparse', 'never', '-o', ref);
    const E = 2e-4;  // samples/head units (about 0.25 across): 0.2 mm if metres
    const khr = ['--quantize', '--compress', 'meshopt', '--meshopt-extension', 'khr', '--position-error', String(E)];
    const files = {};
    for (const [name, threads, extra] of [['delta', 1, []], ['bounded', 1, ['--morph-rounding', 'bounded']],
      ['normals', 1, ['--morph-rounding', 'bounded', '--normal-delta-error', '1']],
      ['normals2', 2, ['--morph-rounding', 'bounded', '--normal-delta-error', '1']]]) {
      files[name] = path.join(dir, `${name}.glb`);
      build(...base, ...khr, ...extra, '--threads', String(threads), '-o', files[name]);
    }
    assert.ok(readFileSync(files.normals).equals(readFileSync(files.normals2)), '--threads 1 and 2 differ');
    assertValid(files.bounded, files.normals);
    const want = await decodeWorld(ref);
    const errors = {};
    for (const name of ['delta', 'bounded', 'normals']) {
      const r = positionError(await decodeWorld(files[name]), want);
      assert.equal(r.unmatched, 0, `${name}: unmatched vertices`);
      errors[name] = Math.max(r.base.max, r.morphed.max);
    }
    const size = (f) => readFileSync(f).length;
    console.log(`# samples/head at E ${E}: delta ${size(files.delta)} bytes (3D error ${errors.delta.toExponential(3)}), ` +
      `bounded ${size(files.bounded)} (${errors.bounded.toExponential(3)}), + normal-delta-error 1: ${size(files.normals)}`);
    // Bounded: the largest 3D error of base and morphed positions within E (float32 decoding aside).
    assert.ok(errors.bounded <= E * (1 + 1e-5), `bounded: 3D error ${errors.bounded} > ${E}`);
    assert.ok(errors.normals <= E * (1 + 1e-5));
    assert.ok(size(files.normals) < size(files.bounded), '--normal-delta-error saved nothing');
    // Normals: per vertex within max(1 degree, the rounding's own error), so the largest is too
    // (plus ~0.01 degree: decoders may round the octahedral filter one unit differently).
    const nerr = (f) => JSON.parse(spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/normal_error.mjs'), ref, f, '--json'],
      { encoding: 'utf8' }).stdout);
    const [plain, bounded] = [nerr(files.bounded), nerr(files.normals)];
    console.log(`# morphed normals, degrees: rounded max ${plain.morphed.max.toFixed(3)} mean ${plain.morphed.mean.toFixed(3)}; ` +
      `--normal-delta-error 1 max ${bounded.morphed.max.toFixed(3)} mean ${bounded.morphed.mean.toFixed(3)}`);
    assert.ok(bounded.morphed.max <= Math.max(1, plain.morphed.max) + 0.05);
    assert.ok(Math.abs(bounded.base.max - plain.base.max) < 1e-9, 'base normals changed');
    // Every compressed view: morphkit's decoder, the wasm decoder and the reference JS decoder agree.
    const bytes = readFileSync(files.normals);
    const json = JSON.parse(bytes.subarray(20, 20 + bytes.readUInt32LE(12)));
    const binAt = 20 + bytes.readUInt32LE(12) + 8;
    const jobs = [], views = [];
    json.bufferViews.forEach((v, i) => {
      const e = v.extensions?.KHR_meshopt_compression;
      if (!e) return;
      const src = bytes.subarray(binAt + (e.byteOffset ?? 0), binAt + (e.byteOffset ?? 0) + e.byteLength);
      writeFileSync(path.join(dir, `view${i}.bin`), src);
      jobs.push({ op: 'decode', mode: e.mode, filter: e.filter ?? 'NONE', count: e.count, stride: e.byteStride,
        in: path.join(dir, `view${i}.bin`), out: path.join(dir, `view${i}.raw`) });
      views.push({ i, e, src: new Uint8Array(src) });
    });
    const r = runTool(dir, jobs);
    assert.equal(r.code, 0, r.failures.join('\n') + r.stderr);
    for (const { i, e, src } of views) {
      const wasm = new Uint8Array(e.count * e.byteStride), refd = new Uint8Array(e.count * e.byteStride);
      MeshoptDecoder.decodeGltfBuffer(wasm, e.count, e.byteStride, src, e.mode, e.filter ?? 'NONE');
      ReferenceDecoder.decodeGltfBuffer(refd, e.count, e.byteStride, src.slice(), e.mode, e.filter ?? 'NONE');
      const ours = new Uint8Array(readFileSync(path.join(dir, `view${i}.raw`)));
      if (e.filter === 'OCTAHEDRAL') {  // the extension allows one unit in the last place (int8 here)
        const within1 = (a, b) => a.every((x, k) => Math.abs(((x << 24) >> 24) - ((b[k] << 24) >> 24)) <= 1);
        assert.ok(within1(wasm, refd) && within1(ours, wasm), `view ${i} (OCTAHEDRAL): decoders differ by more than 1`);
        continue;
      }
      assert.ok(bytesEqual(wasm, refd), `view ${i} (${e.mode}): wasm and reference decoders differ`);
      assert.ok(bytesEqual(ours, wasm), `view ${i} (${e.mode}): morphkit and wasm decoders differ`);
    }
    assert.ok(views.some((v) => v.e.filter === 'OCTAHEDRAL'), 'no octahedral view checked');
  });

test('corrupt KHR_meshopt_compression streams: exit 3 naming the bufferView, no crash', { skip: buildSkip }, async () => {
  const { readGlb, writeGlb } = await import('../../tools/viewer/glb.mjs');
  const dir = tempDir('morphkit-khr-');
  const good = path.join(dir, 'good.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--quantize', '--compress', 'meshopt',
    '--meshopt-extension', 'khr', '-o', good);
  const glb = readGlb(good);
  const v = glb.json.bufferViews.findIndex((x) => x.extensions?.KHR_meshopt_compression?.mode === 'ATTRIBUTES');
  const ext = glb.json.bufferViews[v].extensions.KHR_meshopt_compression;
  const at = ext.byteOffset ?? 0;
  const cases = {
    header: (g) => { g.bin[at] = 0xa5; },
    channelMode: (g) => { g.bin[at + ext.byteLength - 1] = 0x07; },
    truncated: (g) => { g.json.bufferViews[v].extensions.KHR_meshopt_compression.byteLength = ext.byteLength - 40; },
    countLies: (g) => {
      const e = g.json.bufferViews[v].extensions.KHR_meshopt_compression;
      e.count += 64;
      g.json.bufferViews[v].byteLength = e.count * e.byteStride;
      const fb = g.json.buffers[g.json.bufferViews[v].buffer];
      fb.byteLength += 64 * e.byteStride;
    },
  };
  for (const [name, corrupt] of Object.entries(cases)) {
    const g = readGlb(good);
    corrupt(g);
    const file = path.join(dir, `${name}.glb`);
    writeGlb(file, g);
    for (const cmd of ['inspect', 'sample']) {
      const r = morphkit(cmd, file);
      assert.equal(r.code, 3, `${name} ${cmd}: exit ${r.code}\n${r.stderr}`);
      assert.match(r.stderr, new RegExp(`/bufferViews/${v}/extensions/KHR_meshopt_compression`), `${name}: ${r.stderr}`);
    }
  }
});

test('edit commands read KHR files: animate, targets and extract; outputs valid', { skip: buildSkip }, () => {
  const dir = tempDir('morphkit-khr-');
  const khr = path.join(dir, 'khr.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--name', 'head', '--quantize', '--compress', 'meshopt',
    '--meshopt-extension', 'khr', '-o', khr);
  const animated = path.join(dir, 'animated.glb');
  let r = morphkit('animate', khr, '-o', animated, '--timeline', path.join(HEAD, '..', 'timelines', 'demo.json'));
  assert.equal(r.code, 0, r.stderr);
  const renamed = path.join(dir, 'renamed.glb');
  r = morphkit('targets', khr, '-o', renamed, '--rename', 'anger=rage');
  assert.equal(r.code, 0, r.stderr);
  assertValid(animated, renamed);
  assert.ok(JSON.parse(morphkit('inspect', renamed, '--json').stdout).meshes[0].targets.some((t) => t.name === 'rage'));
  const out = path.join(dir, 'extracted');
  r = morphkit('extract', khr, '-o', out);
  assert.equal(r.code, 0, r.stderr);
  assert.ok(existsSync(path.join(out, 'anger.obj')), r.stdout + r.stderr);
});
