// The hostile-input catalogue (issue 10, docs/testing.md): every class of input that once crashed,
// hung, exhausted memory, exited 1 or was silently accepted, with the outcome it must have now.
// Large inputs are generated into the case's temporary folder and deleted after the case.
//
// A case: { name, why, setup(ctx) -> { args, out?, protect?, absent?, cleanup? }, expect, heavy? }
//   args     the CLI arguments (verb first)
//   out      the output path of a `build` (checked: never appears on failure; an existing one untouched)
//   protect  input files that must be byte-identical afterwards
//   absent   byte strings (Buffer) that must not occur in the output (secrets, non-images)
//   expect   { code: N or [N...], error: RegExp (stderr when it fails), warn: RegExp (stderr when it
//            succeeds) }. Rejected cases must match /^morphkit: error: / and `error`, which names the
//            file and the element or line. code 0 cases must write a valid glTF file.
//   heavy    the input is large: run once (with an existing output) instead of twice
import { readdirSync, statSync, writeFileSync, mkdirSync, symlinkSync, openSync, writeSync, closeSync, readFileSync, copyFileSync, rmSync } from 'node:fs';
import { execFileSync, spawnSync } from 'node:child_process';
import path from 'node:path';
import { readGlb, writeGlb, big } from './glb.mjs';

// Two quads with texture coordinates and normals (the OBJ fixture most cases start from).
export const QUADS =
  'mtllib neutral.mtl\n' +
  'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n' +
  'vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n' +
  'vn 0 0 1\n' +
  'usemtl skin\n' +
  'f 1/1/1 2/2/1 3/3/1 4/4/1\nf 2/1/1 5/2/1 6/3/1 3/4/1\n';
export const GOOD = QUADS.replace('v 2 1 0', 'v 2 1 0.5');
export const MTL = 'newmtl skin\nKd 0.8 0.6 0.5\n';
export const TIMELINE = JSON.stringify({
  fps: 24,
  clips: [{ name: 'c', interpolation: 'linear', keys: [{ frame: 0, weights: {} }, { frame: 12, weights: { good: 1 } }] }],
});
// 8 bytes every PNG starts with.
const PNG_SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

// A FIFO nobody writes to: a reader that opens it blocking waits forever.
function fifo(p) {
  execFileSync('mkfifo', [p]);
  return p;
}

// Writes `bytes` (a string) repeated until the file has `size` bytes, in large chunks.
function writeRepeated(p, unit, size, head = '') {
  const fd = openSync(p, 'w');
  writeSync(fd, head);
  const chunk = Buffer.from(unit.repeat(Math.max(1, Math.floor((1 << 20) / unit.length))));
  let done = head.length;
  while (done < size) {
    writeSync(fd, chunk);
    done += chunk.length;
  }
  closeSync(fd);
}

// A fresh folder with the standard fixtures: neutral.obj (+ neutral.mtl), good.obj, tl.json.
function rig(ctx, { neutral = QUADS, mtl = MTL } = {}) {
  const f = (name, text) => ctx.file(name, text);
  return {
    neutral: f('neutral.obj', neutral),
    mtl: mtl === null ? path.join(ctx.dir, 'neutral.mtl') : f('neutral.mtl', mtl),  // null: the case made it
    good: f('good.obj', GOOD),
    timeline: f('tl.json', TIMELINE),
    out: path.join(ctx.dir, 'out.glb'),
  };
}

// A build case: `extra(ctx, r)` returns the arguments after the neutral.
function buildCase(name, why, expect, extra, opts = {}) {
  return {
    name, why, expect, heavy: opts.heavy,
    setup(ctx) {
      const r = rig(ctx, opts.rig ? opts.rig(ctx) : {});
      const more = extra(ctx, r) || {};
      const neutral = more.neutral || r.neutral;
      return {
        args: ['build', neutral, ...(more.args || []), '-o', more.out || r.out],
        out: more.out || r.out,
        protect: [r.neutral, r.good, r.timeline, r.mtl, ...(more.protect || [])],
        absent: more.absent || [],
        cleanup: more.cleanup,
      };
    },
  };
}

// glTF files: the CLI's own outputs (float, sparse, meshopt, draco) changed in one place.
// Every verb that reads a glTF file, run on `file`: inspect and sample, and the editing commands
// (docs/editing.md), whose outputs go to the folder `o` (made beforehand; `outDir`).
// `checkOutput`: the output must then be valid glTF (files whose input was valid).
export function readerRun(ctx, verb, file, checkOutput = true) {
  const o = path.join(ctx.dir, 'o');
  const out = (name) => (checkOutput ? { out: path.join(o, name) } : {});
  mkdirSync(o, { recursive: true });
  switch (verb) {
    case 'sample': return { args: ['sample', file, '--fps', '4'], protect: [file] };
    case 'extract': return { args: ['extract', file, '-o', path.join(o, 'x')], protect: [file], outDir: o };
    case 'animate': return { args: ['animate', file, '-o', path.join(o, 'a.glb'), '--frames', '2', '--replace-clips'],
      protect: [file], outDir: o, ...out('a.glb') };
    case 'targets': return { args: ['targets', file, '-o', path.join(o, 't.glb'), '--rename', 'good=renamed'],
      protect: [file], outDir: o, ...out('t.glb') };
    default: return { args: ['inspect', file], protect: [file] };
  }
}
export const READERS = ['inspect', 'sample', 'extract', 'animate', 'targets'];

function gltfCase(name, why, base, mutate, expect, verbs = READERS) {
  return verbs.map((verb) => ({
    name: `${verb}: ${name}`, why, expect,
    setup(ctx) {
      const { json, bin } = readGlb(ctx.base(base));
      const file = path.join(ctx.dir, `${name.replace(/[^a-z0-9]+/gi, '_')}.glb`);
      const changed = mutate(json, bin) || bin;
      writeGlb(file, json, changed);
      return readerRun(ctx, verb, file);
    },
  }));
}

const ptr = (p) => p.replace(/[/]/g, '\\/');
// The message must name the file (its base name) and the JSON pointer of the faulty element.
const namesPointer = (stem, pointer) => new RegExp(`${stem}[^\\n]*${ptr(pointer)}|${ptr(pointer)}[^\\n]*${stem}`);
const INPUT = (re) => ({ code: 3, error: re });

// Draco's or meshopt's view of the first POSITION accessor, whatever index it has.
const firstMeshoptView = (json) => json.bufferViews.findIndex((v) => v.extensions?.EXT_meshopt_compression?.mode === 'ATTRIBUTES');

// The float base file as a .gltf (`gltfName`) whose buffer is the file `binName` beside it: the
// editing commands' output-plan cases. `more(json)` may add to the JSON first.
function gltfWithBufferFile(ctx, binName, gltfName, more = () => {}) {
  const { json, bin } = readGlb(ctx.base('float'));
  const binFile = ctx.file(binName, bin);
  json.buffers[0].uri = path.basename(binName);
  more(json);
  return { src: ctx.file(gltfName, JSON.stringify(json)), binFile };
}

export function cases() {
  const list = [];
  const add = (...c) => list.push(...c.flat());

  // ---------------------------------------------------------------------------------------------
  // Memory-safety faults in the glTF reader (ASan), aborts, and internal errors on counts.
  add(gltfCase('sparse count wraps', 'heap overflow write from a sparse count whose size wraps', 'sparse',
    (j) => { const a = j.accessors.findIndex((x) => x.sparse); j.accessors[a].sparse.count = big(6148914691236517206n); },
    INPUT(/sparse_count_wraps[^\n]*\/accessors\/\d+\/sparse/)));
  add(gltfCase('accessor count wraps', 'heap overflow from count x element size wrapping', 'float',
    (j) => { j.accessors[1].count = big(6148914691236517206n); },
    INPUT(namesPointer('accessor_count_wraps', '/accessors/1'))));
  for (const [label, n] of [['2^32', 2n ** 32n], ['2^40', 2n ** 40n], ['2^62', 2n ** 62n]])
    add(gltfCase(`accessor count ${label}`, 'std::bad_alloc (exit 1) for counts of 2^32..2^62', 'float',
      (j) => { j.accessors[1].count = big(n); },
      INPUT(namesPointer(`accessor_count_2_${label.slice(2)}`, '/accessors/1'))));
  add(gltfCase('sparse count 2^40 without bufferView', 'cannot create vector on a huge sparse count', 'sparse',
    (j) => { const a = j.accessors.findIndex((x) => x.sparse); j.accessors[a].count = big(2n ** 40n); j.accessors[a].sparse.count = big(2n ** 40n); },
    INPUT(/sparse_count_2_40_without_bufferView[^\n]*\/accessors\/\d+/)));
  add(gltfCase('sparse target without bufferView, indices past count', 'heap corruption (malloc_consolidate) on a sparse target accessor without a bufferView', 'sparse',
    (j, bin) => {
      const a = j.accessors.findIndex((x) => x.sparse);
      j.accessors[a].sparse.count = j.accessors[a].count + 7;  // more sparse elements than the accessor has
    },
    INPUT(/sparse_target_without_bufferView_indices_past_count[^\n]*\/accessors\/\d+\/sparse/)));
  add(gltfCase('sparse index beyond count', 'sparse index outside the accessor', 'sparse',
    (j, bin) => {
      const a = j.accessors.findIndex((x) => x.sparse);
      const view = j.bufferViews[j.accessors[a].sparse.indices.bufferView];
      const b = Buffer.from(bin);
      b.writeUInt16LE(60000, (view.byteOffset || 0) + (j.accessors[a].sparse.indices.byteOffset || 0));
      return b;
    },
    INPUT(/sparse_index_beyond_count[^\n]*\/accessors\/\d+\/sparse/)));
  add(gltfCase('meshopt view offset wraps', 'out-of-bounds read from a meshopt view whose offset wraps', 'meshopt',
    (j) => { j.bufferViews[firstMeshoptView(j)].extensions.EXT_meshopt_compression.byteOffset = big(18446744073709551600n); },
    INPUT(/meshopt_view_offset_wraps[^\n]*\/bufferViews\/\d+/)));
  for (const stride of [0, 3])
    add(gltfCase(`meshopt byteStride ${stride}`, "meshoptimizer's assertion (SIGABRT) on byteStride 0 or 3", 'meshopt',
      (j) => { j.bufferViews[firstMeshoptView(j)].extensions.EXT_meshopt_compression.byteStride = stride; },
      INPUT(new RegExp(`meshopt_byteStride_${stride}[^\\n]*\\/bufferViews\\/\\d+`))));
  add(gltfCase('meshopt count 2^40', 'decoded size computed from an unchecked count', 'meshopt',
    (j) => { j.bufferViews[firstMeshoptView(j)].extensions.EXT_meshopt_compression.count = big(2n ** 40n); },
    INPUT(/meshopt_count_2_40[^\n]*\/bufferViews\/\d+/)));
  add(gltfCase('draco bad bufferView', 'null dereference on a Draco extension with a bad bufferView', 'draco',
    (j) => { j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView = 999; },
    INPUT(/draco_bad_bufferView[^\n]*\/meshes\/0\/primitives\/0\/extensions\/KHR_draco_mesh_compression/)));
  add(gltfCase('draco bad attribute id', 'out-of-bounds read on a Draco attribute id that does not exist', 'draco',
    (j) => { j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes.POSITION = 99; },
    INPUT(/draco_bad_attribute_id[^\n]*\/meshes\/0\/primitives\/0\/extensions\/KHR_draco_mesh_compression/)));
  add(gltfCase('draco bufferView of the wrong type', 'nlohmann type error (exit 1) on an extension member of the wrong JSON type', 'draco',
    (j) => { j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView = 'zero'; },
    INPUT(/draco_bufferView_of_the_wrong_type[^\n]*\/meshes\/0\/primitives\/0\/extensions\/KHR_draco_mesh_compression/)));
  add(gltfCase('draco attributes of the wrong type', 'nlohmann type error on an extension member of the wrong JSON type', 'draco',
    (j) => { j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes = [0, 1]; },
    INPUT(/draco_attributes_of_the_wrong_type[^\n]*\/meshes\/0\/primitives\/0\/extensions\/KHR_draco_mesh_compression/)));
  add(gltfCase('meshopt extension of the wrong type', 'nlohmann type error on an extension member of the wrong JSON type', 'meshopt',
    (j) => { j.bufferViews[firstMeshoptView(j)].extensions.EXT_meshopt_compression.byteStride = '12'; },
    INPUT(/meshopt_extension_of_the_wrong_type[^\n]*\/bufferViews\/\d+/)));
  add(gltfCase('meshopt extension is an array', 'nlohmann type error on an extension of the wrong JSON type', 'meshopt',
    (j) => { j.bufferViews[firstMeshoptView(j)].extensions.EXT_meshopt_compression = [1, 2, 3]; },
    INPUT(/meshopt_extension_is_an_array[^\n]*\/bufferViews\/\d+/)));
  add(gltfCase('bufferView past its buffer', 'view not checked against the buffer', 'float',
    (j) => { j.bufferViews[1].byteLength = big(2n ** 40n); },
    INPUT(/bufferView_past_its_buffer[^\n]*\/bufferViews\/1/)));
  add(gltfCase('animation lasting 10^12 s', 'sample of a clip lasting 10^12 s hung and took gigabytes', 'float',
    (j, bin) => {
      const input = j.accessors[j.animations[0].samplers[0].input];
      const view = j.bufferViews[input.bufferView];
      const b = Buffer.from(bin);
      b.writeFloatLE(1e12, (view.byteOffset || 0) + (input.byteOffset || 0) + 4 * (input.count - 1));
      input.max = [1e12];
      return b;
    },
    { code: [2, 3], error: /animation_lasting_10_12_s[^\n]*(frames|animations\/0)/ }, ['sample']));
  // A valid file of that shape still reads: sparse targets without a bufferView are legal glTF.
  add(gltfCase('sparse targets without bufferView (valid)', 'the legal form of the above', 'sparse', () => {},
    { code: 0 }));
  // Compressed files read and, edited, stay valid (Draco primitives and meshopt views are kept as written).
  for (const base of ['draco', 'meshopt'])
    add(gltfCase(`${base} file (valid)`, 'the editing commands keep compressed data as written', base, () => {}, { code: 0 },
      ['extract', 'animate', 'targets']));

  // glTF URIs outside the folder, and non-regular files.
  // Enough '../' to reach / from any temporary folder: the URI really names /etc/passwd.
  const UP = '../'.repeat(12);
  for (const verb of ['inspect', 'sample'])
    add({
      name: `${verb}: buffer uri ../../../etc/passwd`, why: 'glTF buffer URIs read from anywhere',
      expect: INPUT(/outside\.gltf[^\n]*(etc\/passwd|\/buffers\/0)/),
      setup(ctx) {
        const json = { asset: { version: '2.0' }, buffers: [{ uri: `${UP}etc/passwd`, byteLength: statSync('/etc/passwd').size }],  // the real size: it would load
          bufferViews: [{ buffer: 0, byteLength: 12 }],
          accessors: [{ bufferView: 0, componentType: 5126, count: 1, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 1] }],
          meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }] };
        return { args: [verb, ctx.file('sub/dir/outside.gltf', JSON.stringify(json))] };
      },
    });
  for (const verb of ['inspect', 'sample']) {
    add({ name: `${verb}: a folder`, why: "'inspect' naming a directory exited 1",
      expect: INPUT(/afolder\.glb[^\n]*(folder|director|regular)/i),
      setup(ctx) { const d = path.join(ctx.dir, 'afolder.glb'); mkdirSync(d); return { args: [verb, d] }; } });
    for (const dev of ['/dev/zero', '/dev/urandom'])
      add({ name: `${verb}: ${dev}`, why: 'a device as input hung and grew to gigabytes',
        expect: INPUT(new RegExp(`${ptr(dev)}[^\\n]*(device|regular)`)), setup: () => ({ args: [verb, dev] }) });
    add({ name: `${verb}: a FIFO`, why: 'a FIFO as input hung', expect: INPUT(/pipe\.glb[^\n]*(FIFO|pipe|regular)/i),
      setup(ctx) { return { args: [verb, fifo(path.join(ctx.dir, 'pipe.glb'))] }; } });
  }
  add({ name: 'sample --fps 1e9', why: 'sample --fps 1e9 hung and took gigabytes',
    expect: { code: [2, 3], error: /(--fps|frames)/ },
    setup(ctx) { return { args: ['sample', ctx.base('float'), '--fps', '1e9'] }; } });

  // ---------------------------------------------------------------------------------------------
  // Non-regular files as build inputs: neutral, target, timeline, mtllib, texture.
  const devices = [['/dev/zero', /\/dev\/zero[^\n]*(device|regular)/], ['/dev/urandom', /\/dev\/urandom[^\n]*(device|regular)/]];
  for (const [dev, re] of devices) {
    add(buildCase(`build: neutral ${dev}`, 'a device as the neutral hung', INPUT(re), () => ({ neutral: dev })));
    add(buildCase(`build: target ${dev}`, 'a device as a target hung', INPUT(re), () => ({ args: ['--target', dev] })));
    add(buildCase(`build: timeline ${dev}`, 'a device as the timeline hung', INPUT(re),
      (ctx, r) => ({ args: ['--target', r.good, '--timeline', dev] })));
  }
  const FIFO_RE = (stem) => new RegExp(`${stem}[^\\n]*(FIFO|pipe|regular)`, 'i');
  add(buildCase('build: neutral FIFO', 'a FIFO as the neutral hung', INPUT(FIFO_RE('fifo\\.obj')),
    (ctx) => ({ neutral: fifo(path.join(ctx.dir, 'fifo.obj')) })));
  add(buildCase('build: target FIFO', 'a FIFO as a target hung', INPUT(FIFO_RE('fifo\\.obj')),
    (ctx) => ({ args: ['--target', fifo(path.join(ctx.dir, 'fifo.obj'))] })));
  add(buildCase('build: timeline FIFO', 'a FIFO as the timeline hung', INPUT(FIFO_RE('fifo\\.json')),
    (ctx, r) => ({ args: ['--target', r.good, '--timeline', fifo(path.join(ctx.dir, 'fifo.json'))] })));
  // mtllib and map_Kd: refused (exit 3) or skipped with a warning naming the file; never a hang.
  const refuseOrWarn = (re) => ({ code: [0, 3], error: re, warn: re });
  add(buildCase('build: mtllib is a FIFO', 'a FIFO as the mtllib hung', refuseOrWarn(FIFO_RE('neutral\\.mtl')), () => ({}),
    { rig: (ctx) => { fifo(path.join(ctx.dir, 'neutral.mtl')); return { mtl: null }; } }));
  add(buildCase('build: mtllib links to /dev/zero', 'a device as the mtllib hung',
    refuseOrWarn(/zero\.mtl[^\n]*(device|regular|outside)/), (ctx, r) => {
      symlinkSync('/dev/zero', path.join(ctx.dir, 'zero.mtl'));
      return { neutral: ctx.file('zmtl.obj', QUADS.replace('neutral.mtl', 'zero.mtl')) };
    }));
  add(buildCase('build: map_Kd is a FIFO', 'a FIFO as a texture hung', refuseOrWarn(FIFO_RE('skin\\.png')), (ctx) => {
    fifo(path.join(ctx.dir, 'skin.png'));
  }, { rig: () => ({ mtl: MTL + 'map_Kd skin.png\n' }) }));
  add(buildCase('build: map_Kd links to /dev/urandom', 'a device as a texture hung',
    refuseOrWarn(/rand\.png[^\n]*(device|regular|outside)/), (ctx) => {
      symlinkSync('/dev/urandom', path.join(ctx.dir, 'rand.png'));
    }, { rig: () => ({ mtl: MTL + 'map_Kd rand.png\n' }) }));
  add(buildCase('build: map_Kd names a folder', "map_Kd naming a directory exited 1",
    refuseOrWarn(/dir\.png[^\n]*(folder|director|regular)/i), (ctx) => {
      mkdirSync(path.join(ctx.dir, 'dir.png'));
    }, { rig: () => ({ mtl: MTL + 'map_Kd dir.png\n' }) }));

  // ---------------------------------------------------------------------------------------------
  // Limits: frames, bake, nesting, numbers, big files.
  add(buildCase('build: --bake 1e9', '--bake 1e9 hung and took gigabytes', { code: [2, 3], error: /(--bake|frames)/ },
    (ctx, r) => ({ args: ['--target', r.good, '--frames', '24', '--bake', '1e9'] })));
  add(buildCase('build: clip lasting 10^12 s with --bake 24', 'bake output bounded by the frame limit',
    { code: [2, 3], error: /(tl12\.json|--bake)[^\n]*(frames|bake|keys)/ }, (ctx, r) => {
      const t = ctx.file('tl12.json', JSON.stringify({ fps: 24, clips: [{ name: 'long', interpolation: 'linear',
        keys: [{ frame: 0, weights: {} }, { time: 1e12, weights: { good: 1 } }] }] }));
      return { args: ['--target', r.good, '--timeline', t, '--bake', '24'], protect: [t] };
    }));
  add(buildCase('build: timeline with 10^5 nested brackets', 'stack overflow (SIGSEGV) in the JSON parser',
    INPUT(/deep\.json:1:[^\n]*(nest|deep|depth)/i), (ctx, r) => {
      const t = ctx.file('deep.json', '{"fps": 24, "clips": ' + '['.repeat(100000) + ']'.repeat(100000) + '}');
      return { args: ['--target', r.good, '--timeline', t], protect: [t] };
    }));
  // Rig files (docs/rig.md): read like a timeline (side-file limit, depth bound, non-regular files refused).
  const rigCase = (name, why, expect, text, opts = {}) => ({
    name, why, expect,
    setup(ctx) {
      const r = rig(ctx);
      const file = opts.fifo ? fifo(path.join(ctx.dir, 'rig.json')) : ctx.file('rig.json', text(r));
      const out = opts.out ? file : r.out;
      return { args: ['build', '--rig', file, '-o', opts.out ? path.join(ctx.dir, 'rig.json') : r.out],
        out: opts.out ? undefined : out, protect: opts.fifo ? [r.neutral, r.good] : [file, r.neutral, r.good] };
    },
  });
  add(rigCase('build: rig file with 10^5 nested brackets', 'stack overflow in the JSON parser (as timelines)',
    INPUT(/rig\.json:1:[^\n]*(nest|deep|depth)/i), () => '{"neutral": "neutral.obj", "targets": ' + '['.repeat(100000) + ']'.repeat(100000) + '}'));
  add(rigCase('build: rig file FIFO', 'a FIFO as the rig file hung', INPUT(FIFO_RE('rig\\.json')), null, { fifo: true }));
  add(rigCase('build: -o names the rig file', 'the rig file was silently replaced', { code: 2, error: /rig\.json/ },
    () => JSON.stringify({ neutral: 'neutral.obj', targets: ['good.obj'] }), { out: true }));
  add(rigCase('build: rig file with 1e400', 'a number beyond a double in a rig file',
    INPUT(/rig\.json/), () => '{"neutral": "neutral.obj", "targets": [{"name": "good@0.5", "path": "good.obj"}], "options": {"scale": 1e400}}'));
  add(buildCase('build: timeline with 1e400', 'a number 1e400 in a timeline exited 1',
    INPUT(/huge\.json:3:/), (ctx, r) => {
      const t = ctx.file('huge.json', '{"fps": 24, "clips": [{"name": "c", "interpolation": "linear", "keys": [\n' +
        '{"frame": 0, "weights": {}},\n{"frame": 1e400, "weights": {"good": 1}}]}]}\n');
      return { args: ['--target', r.good, '--timeline', t], protect: [t] };
    }));
  // Capture takes (docs/capture.md): side files read like timelines.
  add(buildCase('build: capture take with 32 million columns', 'a 64 MiB header of one-letter columns took 1.2 GB',
    INPUT(/wide\.csv:1: the header has more than 10000 columns/), (ctx, r) => {
      const t = path.join(ctx.dir, 'wide.csv');
      writeRepeated(t, ',a', 60 << 20, 'time');
      return { args: ['--target', r.good, '--capture', t], protect: [t] };
    }, { heavy: true }));
  add(buildCase('build: capture FIFO', 'a FIFO as a capture take must not hang', INPUT(FIFO_RE('fifo\\.csv')),
    (ctx, r) => ({ args: ['--target', r.good, '--capture', fifo(path.join(ctx.dir, 'fifo.csv'))] })));
  add(buildCase('build: Audio2Face take with 10^5 nested brackets', 'the JSON parser recurses per level',
    INPUT(/deep\.json:1:[^\n]*(nest|deep|depth)/i), (ctx, r) => {
      const t = ctx.file('deep.json', '{"exportFps": 30, "weightMat": ' + '['.repeat(100000) + ']'.repeat(100000) + '}');
      return { args: ['--target', r.good, '--capture', t], protect: [t] };
    }));
  add(buildCase('build: Audio2Face take with 1e400', 'a number beyond a double in a take', INPUT(/huge\.json/),
    (ctx, r) => {
      const t = ctx.file('huge.json', '{"exportFps": 30, "numFrames": 2, "facsNames": ["good"], "weightMat": [[0], [1e400]]}');
      return { args: ['--target', r.good, '--capture', t], protect: [t] };
    }));
  add(buildCase('build: capture map with 10^5 nested brackets', 'the JSON parser recurses per level',
    INPUT(/deepmap\.json:1:[^\n]*(nest|deep|depth)/i), (ctx, r) => {
      const t = ctx.file('take.csv', 'time,good\n0,0\n1,1\n');
      const m = ctx.file('deepmap.json', '{"channels": ' + '['.repeat(100000) + ']'.repeat(100000) + '}');
      return { args: ['--target', r.good, '--capture', t, '--capture-map', m], protect: [t, m] };
    }));
  add(buildCase('build: timeline capture clip outside the folder', 'a timeline must not read files beyond its folder',
    INPUT(/tlcap\.json[^\n]*\/clips\/0\/capture[^\n]*outside/), (ctx, r) => {
      const t = ctx.file('tlcap.json', JSON.stringify({ clips: [{ name: 'c', capture: '../../../../etc/passwd' }] }));
      return { args: ['--target', r.good, '--timeline', t], protect: [t] };
    }));
  // Speech files (docs/speech.md): side files read like capture takes.
  add(buildCase('build: speech FIFO', 'a FIFO as a speech file must not hang', INPUT(FIFO_RE('fifo\\.tsv')),
    (ctx, r) => ({ args: ['--target', r.good, '--speech', fifo(path.join(ctx.dir, 'fifo.tsv'))] })));
  add(buildCase('build: Azure viseme file with 10^5 nested brackets', 'the JSON parser recurses per level',
    INPUT(/deepaz\.json:1:[^\n]*(nest|deep|depth)/i), (ctx, r) => {
      const t = ctx.file('deepaz.json', '['.repeat(100000) + ']'.repeat(100000));
      return { args: ['--target', r.good, '--speech', t], protect: [t] };
    }));
  add(buildCase('build: Azure Animation string with 10^5 nested brackets', 'the string is JSON parsed again',
    INPUT(/deepanim\.json: \/0\/Animation: not valid JSON inside the string/), (ctx, r) => {
      const t = ctx.file('deepanim.json', JSON.stringify([{ AudioOffset: 0, VisemeId: 0, Animation: '['.repeat(100000) + ']'.repeat(100000) }]));
      return { args: ['--target', r.good, '--speech', t], protect: [t] };
    }));
  add(buildCase('build: Polly mark at 1e400 ms', 'a number beyond a double in a speech mark', INPUT(/far\.marks:2:/),
    (ctx, r) => {
      const t = ctx.file('far.marks', '{"time":0,"type":"viseme","value":"p"}\n{"time":1e400,"type":"viseme","value":"a"}\n');
      return { args: ['--target', r.good, '--speech', t], protect: [t] };
    }));
  add(buildCase('build: Rhubarb XML cue never closed', 'a strict reader of a fixed layout', INPUT(/open\.xml:3: <mouthCue> not closed/),
    (ctx, r) => {
      const t = ctx.file('open.xml', '<rhubarbResult>\n<mouthCues>\n<mouthCue start="0" end="1">A\n</mouthCues></rhubarbResult>\n');
      return { args: ['--target', r.good, '--speech', t], protect: [t] };
    }));
  add(buildCase('build: timeline speech clip outside the folder', 'a timeline must not read files beyond its folder',
    INPUT(/tlsp\.json[^\n]*\/clips\/0\/speech[^\n]*outside/), (ctx, r) => {
      const t = ctx.file('tlsp.json', JSON.stringify({ clips: [{ name: 'c', speech: '../../../../etc/passwd' }] }));
      return { args: ['--target', r.good, '--timeline', t], protect: [t] };
    }));
  add(buildCase('build: 200 MB mtllib', 'a 200 MB mtllib hung and took gigabytes',
    { code: [0, 3], error: /big\.mtl/, warn: null }, (ctx) => {
      const p = path.join(ctx.dir, 'big.mtl');
      writeRepeated(p, 'Kd 0.5 0.5 0.5\n', 200 << 20, 'newmtl skin\n');
      return { neutral: ctx.file('bigmtl.obj', QUADS.replace('neutral.mtl', 'big.mtl')) };
    }, { heavy: true }));
  add(buildCase('build: 30 MB MTL with a million materials', 'took 79 s and 2 GB; must build in seconds',
    { code: 0 }, (ctx) => {
      const fd = openSync(path.join(ctx.dir, 'million.mtl'), 'w');
      const n = 1000000;
      for (let start = 0; start < n; start += 50000) {
        let s = '';
        for (let i = start; i < start + 50000; ++i) s += `newmtl m${i}\nKd 0.5 0.25 0.125\n`;
        writeSync(fd, s);
      }
      closeSync(fd);
      return { neutral: ctx.file('million.obj', QUADS.replace('neutral.mtl', 'million.mtl').replace('usemtl skin', 'usemtl m999999')) };
    }, { heavy: true }));

  // Coordinates: NaN, Inf, 1e39 in the neutral or a target; --scale 1e30.
  for (const [label, value] of [['NaN', 'nan'], ['Inf', 'inf'], ['-Inf', '-inf'], ['1e39', '1e39']]) {
    const bad = QUADS.replace('v 1 0 0', `v ${value} 0 0`);  // line 3
    add(buildCase(`build: ${label} coordinate in the neutral`, 'non-finite/absurd coordinates produced files with exit 0',
      INPUT(/neutral\.obj:3:/), () => ({}), { rig: () => ({ neutral: bad }) }));
    add(buildCase(`build: ${label} coordinate in a target`, 'non-finite/absurd coordinates produced NaN deltas with exit 0',
      INPUT(/bad\.obj:3:/), (ctx) => ({ args: ['--target', ctx.file('bad.obj', bad)] })));
  }
  add(buildCase('build: --scale 1e30', '--scale 1e30 produced a file with exit 0',
    { code: [2, 3], error: /(--scale|scale)/ }, (ctx, r) => ({ args: ['--target', r.good, '--scale', '1e30'] })));

  // OBJ edge cases.
  add(buildCase('build: OBJ without vt/vn', 'UB (memcpy from null) on every OBJ without vt/vn; must build, UBSan-clean',
    { code: 0 }, (ctx) => ({ args: ['--target', ctx.file('plain_t.obj', 'v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nf 1 2 3 4\n')] }),
    { rig: () => ({ neutral: 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n' }) }));
  add(buildCase('build: face index 99999999999999999999', 'silently became the last vertex (atoi), exit 0',
    INPUT(/neutral\.obj:16:/), () => ({}), { rig: () => ({ neutral: QUADS + 'f 1 2 99999999999999999999\n' }) }));
  add(buildCase('build: face index 2^31', 'integer overflow in an index', INPUT(/neutral\.obj:16:/), () => ({}),
    { rig: () => ({ neutral: QUADS + 'f 1 2 2147483648\n' }) }));
  add(buildCase('build: one face with 100k corners', 'took 33 s to triangulate; must build in seconds', { code: 0 }, (ctx) => {
    const n = 100000;
    let s = '';
    // A star-shaped (concave) polygon in the XY plane.
    for (let i = 0; i < n; ++i) {
      const a = (2 * Math.PI * i) / n, rad = i % 2 ? 0.8 : 1;
      s += `v ${(rad * Math.cos(a)).toFixed(6)} ${(rad * Math.sin(a)).toFixed(6)} 0\n`;
    }
    s += 'f';
    for (let i = 1; i <= n; ++i) s += ` ${i}`;
    return { neutral: ctx.file('bigface.obj', s + '\n') };
  }, { heavy: true }));

  // ---------------------------------------------------------------------------------------------
  // Textures and material paths: nothing of a non-image or an outside file enters the output.
  const MARK = 'MORPHKIT-HOSTILE-SECRET-7f3a9c';
  add(buildCase('build: map_Kd links to /etc/shadow', '/etc/shadow ended up inside the GLB with exit 0',
    { code: 0, warn: /skin\.png/ }, (ctx) => {
      symlinkSync('/etc/shadow', path.join(ctx.dir, 'skin.png'));
      let secret = [];
      try { secret = [readFileSync('/etc/shadow').subarray(0, 64)]; } catch { /* not readable here: the warning still counts */ }
      return { absent: secret.filter((b) => b.length >= 8) };
    }, { rig: () => ({ mtl: MTL + 'map_Kd skin.png\n' }) }));
  add(buildCase('build: map_Kd is a non-image named .png', 'only the extension was checked, never the bytes',
    { code: 0, warn: /fake\.png/ }, (ctx) => {
      ctx.file('fake.png', `${MARK} this is not an image\n`.repeat(4));
      return { absent: [Buffer.from(MARK)] };
    }, { rig: () => ({ mtl: MTL + 'map_Kd fake.png\n' }) }));
  add(buildCase('build: map_Kd outside the folder', 'the texture path may leave the input folder',
    { code: [0, 3], warn: /secret\.png/, error: /secret\.png/ }, (ctx) => {
      const png = Buffer.concat([PNG_SIGNATURE, Buffer.from(MARK)]);
      mkdirSync(path.join(ctx.dir, 'private'));
      writeFileSync(path.join(ctx.dir, 'private', 'secret.png'), png);
      mkdirSync(path.join(ctx.dir, 'model'));
      ctx.file('model/neutral.mtl', MTL + 'map_Kd ../private/secret.png\n');
      return { neutral: ctx.file('model/neutral.obj', QUADS), out: path.join(ctx.dir, 'model', 'out.glb'),
        absent: [Buffer.from(MARK)] };
    }));
  add(buildCase('build: map_Kd symlink leaving the folder', 'symlinks were followed out of the folder',
    { code: [0, 3], warn: /link\.png/, error: /link\.png/ }, (ctx) => {
      const png = Buffer.concat([PNG_SIGNATURE, Buffer.from(MARK)]);
      mkdirSync(path.join(ctx.dir, 'private'));
      writeFileSync(path.join(ctx.dir, 'private', 'real.png'), png);
      mkdirSync(path.join(ctx.dir, 'model'));
      symlinkSync('../private/real.png', path.join(ctx.dir, 'model', 'link.png'));
      ctx.file('model/neutral.mtl', MTL + 'map_Kd link.png\n');
      return { neutral: ctx.file('model/neutral.obj', QUADS), out: path.join(ctx.dir, 'model', 'out.glb'),
        absent: [Buffer.from(MARK)] };
    }));
  add(buildCase('build: mtllib ../../../etc/passwd', 'mtllib was read from anywhere',
    { code: [0, 3], warn: /etc\/passwd/, error: /etc\/passwd/ }, (ctx) => {
      mkdirSync(path.join(ctx.dir, 'a/b/c'), { recursive: true });
      return { neutral: ctx.file('a/b/c/n.obj', QUADS.replace('neutral.mtl', `${UP}etc/passwd`)),
        out: path.join(ctx.dir, 'a/b/c/out.glb') };
    }));

  // ---------------------------------------------------------------------------------------------
  // Data loss: an input given as the output.
  const USAGE_NAMES = (stem) => ({ code: 2, error: new RegExp(stem) });
  add(buildCase('build: -o names the neutral', 'the neutral was silently replaced', USAGE_NAMES('neutral\\.obj'),
    (ctx, r) => ({ args: ['--target', r.good], out: r.neutral })));
  add(buildCase('build: -o names a target', 'a target was silently replaced', USAGE_NAMES('good\\.obj'),
    (ctx, r) => ({ args: ['--target', r.good], out: r.good })));
  add(buildCase('build: -o names the timeline', 'the timeline was silently replaced', USAGE_NAMES('tl\\.json'),
    (ctx, r) => ({ args: ['--target', r.good, '--timeline', r.timeline], out: r.timeline })));
  add(buildCase('build: -o names the mtllib', 'the MTL was silently replaced', USAGE_NAMES('neutral\\.mtl'),
    (ctx, r) => ({ args: ['--target', r.good], out: r.mtl })));
  add(buildCase('build: -o names the neutral through a symlink', 'the path resolves to an input',
    USAGE_NAMES('(alias\\.glb|neutral\\.obj)'), (ctx, r) => {
      const alias = path.join(ctx.dir, 'alias.glb');
      symlinkSync('neutral.obj', alias);
      return { args: ['--target', r.good], out: alias };
    }));
  add(buildCase('build: -o out.gltf when out.bin is an input', 'out.bin was silently overwritten',
    USAGE_NAMES('out\\.bin'), (ctx) => {
      const bin = ctx.file('out.bin', GOOD);  // a target that happens to be called out.bin
      return { args: ['--target', `t=${bin}`], out: path.join(ctx.dir, 'out.gltf'), protect: [bin] };
    }));

  // ---------------------------------------------------------------------------------------------
  // Round two (issue 24): numbers that overflowed, files read whole before any check, validate
  // reading outside the path policy.
  add(roundTwoCases(UP));
  add(roundTwoMoreCases());

  // Every input a fuzzer crashed on (tests/hostile/fuzz/<target>/), replayed through the CLI: handled
  // (exit 0, a valid file) or refused as input (exit 3, naming the file); never a crash or report.
  add(fuzzCrashCases());

  // Valid inputs still build.
  add(buildCase('build: the standard fixture (control)', 'valid input builds', { code: 0 },
    (ctx, r) => ({ args: ['--target', r.good, '--timeline', r.timeline] })));
  return list;
}

// A minimal valid .gltf (one triangle in an embedded buffer) with `images`/`buffers` appended.
function triangleGltf({ images = [], buffers = [] } = {}) {
  const tri = Buffer.alloc(36);
  [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => tri.writeFloatLE(v, 4 * i));
  return {
    asset: { version: '2.0' },
    buffers: [{ uri: `data:application/octet-stream;base64,${tri.toString('base64')}`, byteLength: 36 }, ...buffers],
    bufferViews: [{ buffer: 0, byteLength: 36 }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }], scene: 0,
    ...(images.length ? { images } : {}),
  };
}

// The round-two cases (issue 24; docs/testing.md).
function roundTwoCases(UP) {
  const list = [];
  // Mirror grid: a tolerance of 1e-30 made cell coordinates beyond int64 (UBSan: signed overflow).
  // The neutral is symmetric across x = 0, so exact partners exist and the build succeeds.
  const SYMMETRIC = QUADS.replace('v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0',
    'v -1 0 0\nv 0 0 0\nv 0 1 0\nv -1 1 0\nv 1 0 0\nv 1 1 0');
  list.push(buildCase('build: --mirror with tolerance 1e-30', 'signed overflow in the mirror hash grid (UB)', { code: 0 },
    (ctx) => ({ args: ['--target', `smile_L=${ctx.file('smile.obj', SYMMETRIC.replace('v 1 1 0', 'v 1 1 0.25'))}`,
      '--mirror', 'smile_L=smile_R,x,1e-30'] }), { rig: () => ({ neutral: SYMMETRIC }) }));
  list.push({
    name: 'build: rig mirror with center 1e308', why: '2 * center overflowed to infinity, then to int64 (UB)',
    expect: INPUT(/rig\.json[^\n]*\/operations\/0\/mirror\/center/),
    setup(ctx) {
      const r = rig(ctx);
      const file = ctx.file('rig.json', JSON.stringify({ neutral: 'neutral.obj', targets: [{ name: 'smile_L', path: 'good.obj' }],
        operations: [{ mirror: { from: 'smile_L', to: 'smile_R', axis: 'x', center: 1e308 } }] }));
      return { args: ['build', '--rig', file, '-o', r.out], out: r.out, protect: [file, r.neutral, r.good] };
    },
  });

  // Bounded before reading: the kind from the first bytes. A sparse 1.5 GB file of zeros used to be
  // read whole (6.1 GB, 30 s) before "not a glTF file".
  for (const verb of READERS)
    list.push({
      name: `${verb}: a 1.5 GB sparse file of zeros`, why: 'read whole (6.1 GB, 30 s) before any check', heavy: true,
      expect: INPUT(/zeros\.glb[^\n]*not a glTF file/),
      setup(ctx) {
        const file = path.join(ctx.dir, 'zeros.glb');
        execFileSync('truncate', ['-s', '1500M', file]);
        const r = readerRun(ctx, verb, file, false);
        return { ...r, protect: [] };  // hashing 1.5 GB would take the time the case bounds
      },
    });
  list.push({
    name: 'inspect: a GLB followed by 1.5 GB of zeros', why: 'only the length the GLB header says is read', heavy: true,
    expect: { code: 0, warn: /tail\.glb[^\n]*GLB header says \d+ bytes/ },
    setup(ctx) {
      const file = path.join(ctx.dir, 'tail.glb');
      writeFileSync(file, readFileSync(ctx.base('float')));
      execFileSync('truncate', ['-s', '1500M', file]);
      return { args: ['inspect', file] };
    },
  });
  list.push({
    name: 'inspect: a GLB header claiming more bytes than the file', why: 'a truncated GLB named as such',
    expect: INPUT(/short\.glb[^\n]*truncated/),
    setup(ctx) {
      const b = readFileSync(ctx.base('float'));
      b.writeUInt32LE(b.length + 1000, 8);
      return { args: ['inspect', ctx.file('short.glb', b)] };
    },
  });

  // validate: every byte the validator sees is read by morphkit under the path policy (regular
  // files only, size limits); a URI it refuses is an error naming the file and the pointer.
  const outsideUris = (dir) => [
    ['../../etc/passwd', `${UP}etc/passwd`],
    ['absolute /etc/passwd', '/etc/passwd'],
    ['%2e%2e', `${'%2e%2e/'.repeat(12)}etc/passwd`],
    ['backslashes', `${'..\\'.repeat(12)}etc\\passwd`],
    ['/proc/self/environ', '/proc/self/environ'],
    ['/dev/zero', '/dev/zero'],
    ['a symlink out of the folder', 'link.png', () => symlinkSync('/etc/passwd', path.join(dir, 'link.png'))],
    ['a symlink to /dev/zero', 'zero.bin', () => symlinkSync('/dev/zero', path.join(dir, 'zero.bin'))],
    ['a FIFO', 'fifo.png', () => fifo(path.join(dir, 'fifo.png'))],
    ['a folder', 'afolder.png', () => mkdirSync(path.join(dir, 'afolder.png'))],
  ];
  for (const kind of ['images', 'buffers'])
    for (const [label] of outsideUris(''))
      list.push({
        name: `validate: ${kind === 'images' ? 'image' : 'buffer'} uri ${label}`,
        why: 'validate opened any file a URI named (17 cases), grew without bound on /dev/zero, blocked on a FIFO',
        expect: INPUT(new RegExp(`outside\\.gltf[^\\n]*\\/${kind}\\/\\d\\/uri`)),
        setup(ctx) {
          const dir = path.join(ctx.dir, 'sub', 'dir');
          mkdirSync(dir, { recursive: true });
          const [, uri, make] = outsideUris(dir).find((u) => u[0] === label);
          if (make) make();
          const json = kind === 'images' ? triangleGltf({ images: [{ uri, mimeType: 'image/png' }] })
            : triangleGltf({ buffers: [{ uri, byteLength: 16 }] });
          const file = ctx.file('sub/dir/outside.gltf', JSON.stringify(json));
          return { args: ['validate', file], protect: [file] };
        },
      });
  list.push({
    name: 'validate: an image inside the folder (control)', why: 'the policy refuses only what leaves the folder',
    expect: { code: [0, 3], error: /inside\.gltf[^\n]*\/images\/0/ },
    setup(ctx) {
      ctx.file('img.png', Buffer.concat([PNG_SIGNATURE, Buffer.alloc(16)]));
      const file = ctx.file('inside.gltf', JSON.stringify(triangleGltf({ images: [{ uri: 'img.png', mimeType: 'image/png' }] })));
      return { args: ['validate', file], protect: [file] };
    },
  });
  list.push({
    name: 'validate: a 1.5 GB sparse file of zeros', why: 'the validator read it whole', heavy: true,
    expect: INPUT(/zeros\.glb[^\n]*not a glTF file/),
    setup(ctx) {
      const file = path.join(ctx.dir, 'zeros.glb');
      execFileSync('truncate', ['-s', '1500M', file]);
      return { args: ['validate', file] };
    },
  });
  // A truthful GLB over the validate limit (512 MiB): the validator would hold about three copies
  // (7.4 GB and 65 s for this one before the limit); refused from its header, before any byte is read.
  list.push({
    name: 'validate: a truthful 2.5 GB GLB (sparse)', why: 'read whole and piped to node: 65 s, 7.4 GB',
    expect: INPUT(/huge\.glb: is 2500000100 bytes, more than the 536870912 bytes validate hands[^\n]*\n[^\n]*--max-validate-bytes/),
    setup(ctx) {
      const file = path.join(ctx.dir, 'huge.glb');
      const total = 2_500_000_100;
      const json = Buffer.from(JSON.stringify({ asset: { version: '2.0' }, buffers: [{ byteLength: 2_500_000_004 }] }));
      const text = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
      const binLength = total - 12 - 8 - text.length - 8;
      const head = Buffer.alloc(12 + 8);
      head.writeUInt32LE(0x46546c67, 0), head.writeUInt32LE(2, 4), head.writeUInt32LE(total, 8);
      head.writeUInt32LE(text.length, 12), head.writeUInt32LE(0x4e4f534a, 16);
      const binHead = Buffer.alloc(8);
      binHead.writeUInt32LE(binLength, 0), binHead.writeUInt32LE(0x004e4942, 4);
      writeFileSync(file, Buffer.concat([head, text, binHead]));
      execFileSync('truncate', ['-s', String(total), file]);
      return { args: ['validate', file], protect: [file] };
    },
  });
  list.push({
    name: 'validate: a .gltf whose .bin passes the validate limit', why: 'every file a .gltf names counts toward the bytes sent',
    expect: INPUT(/pair\.gltf: \/buffers\/1\/uri: [^\n]*pair\.bin brings the file and what it names to 4136 bytes, more than the 4096 bytes/),
    setup(ctx) {
      ctx.file('pair.bin', Buffer.alloc(2048));
      const json = triangleGltf({ buffers: [{ uri: 'pair.bin', byteLength: 2048 }] });
      const text = JSON.stringify(json);
      const file = ctx.file('pair.gltf', text + ' '.repeat(2088 - text.length));
      return { args: ['validate', file, '--max-validate-bytes', '4096'], protect: [file, path.join(ctx.dir, 'pair.bin')] };
    },
  });
  list.push({
    name: 'validate: a report of 3,000 errors (over 64 KiB)', why: 'reports over 64 KiB were cut in the pipe: exit 6, "without a report"',
    expect: { code: 3, error: /many\.gltf: \/nodes\/2999\/mesh: UNRESOLVED_REFERENCE/ },
    setup(ctx) {
      const json = triangleGltf();
      json.nodes = Array.from({ length: 3000 }, () => ({ mesh: 7 }));
      json.scenes = [{ nodes: [0] }];
      const file = ctx.file('many.gltf', JSON.stringify(json));
      return { args: ['validate', file], protect: [file] };
    },
  });
  // Outputs that are inputs, or each other: --report and --write-rig were written over them.
  list.push(buildCase('build: --report names a target OBJ', 'good.obj was replaced by the JSON report, exit 0',
    { code: 2, error: /good\.obj[^\n]*destroy that input/ }, (ctx, r) => ({ args: ['--target', r.good, '--report', r.good] })));
  list.push(buildCase('build: --report names the neutral of a failing build', 'the neutral was replaced by the report (exit 3)',
    { code: 2, error: /destroy that input/ }, (ctx, r) => ({ args: ['--target', ctx.file('bad.obj', 'v 0 0 0\n'), '--report', r.neutral] })));
  list.push(buildCase('build: --write-rig names the output', 'out.glb held the rig JSON, exit 0',
    { code: 2, error: /out\.glb[^\n]*two outputs/ }, (ctx, r) => ({ args: ['--target', r.good, '--write-rig', r.out], absent: [r.out] })));
  list.push(buildCase('build: --report and --write-rig name one file', 'the rig file replaced the report',
    { code: 2, error: /two outputs/ }, (ctx, r) => {
      const both = path.join(ctx.dir, 'both.json');
      return { args: ['--target', r.good, '--report', both, '--write-rig', both], absent: [both] };
    }));
  // Found by the Python argument audit (python/tests/test_arguments.py), the same gaps in the CLI.
  list.push(buildCase('build: --report names a folder', 'out.glb was written, then exit 4 "cannot write the build report: Success"',
    { code: 4, error: /rep[^\n]*--report names a folder/ }, (ctx, r) => {
      const folder = path.join(ctx.dir, 'rep');
      mkdirSync(folder);
      return { args: ['--target', r.good, '--report', folder] };
    }));
  for (const flag of ['--timeline', '--materials', '--speech', '--capture'])
    list.push(buildCase(`build: ${flag} ""`, 'an empty path was read as "not given": exit 0, the option silently dropped',
      { code: 2, error: new RegExp(`${flag} must not (be|hold) an empty path`) }, (ctx, r) => ({ args: ['--target', r.good, flag, ''] })));
  for (const value of ['nan'])  // (inf: CLI11's range already refuses it)
    list.push({
      name: `batch: --job-timeout ${value}`, why: 'NaN passed CLI11\'s PositiveNumber and meant "no timeout"',
      expect: { code: 2, error: /--job-timeout must be zero \(none\) or a positive number of seconds/ },
      setup(ctx) {
        const r = rig(ctx);
        const manifest = ctx.file('m.jsonl', JSON.stringify({ command: 'build', neutral: 'neutral.obj', targets: ['good.obj'],
          output: 'b.glb' }) + '\n');
        return { args: ['batch', manifest, '--job-timeout', value], protect: [manifest, r.neutral, r.good] };
      },
    });
  // A "\u0000" in a path of a manifest line or a rig file: the system cut the path there and read
  // neutral.obj instead (exit 0).
  list.push({
    name: 'batch: a manifest path holding \\u0000', why: '"neutral.obj\\u0000x" was read as neutral.obj: exit 0',
    expect: { code: 2, error: /m\.jsonl:1:[^\n]*NUL byte/ },
    setup(ctx) {
      const r = rig(ctx);
      const manifest = ctx.file('m.jsonl', JSON.stringify({ command: 'build', neutral: 'neutral.obj\u0000x', targets: ['good.obj'],
        output: 'b.glb' }) + '\n');
      return { args: ['batch', manifest], protect: [manifest, r.neutral, r.good] };
    },
  });
  for (const [what, line] of [['mesh name', { name: 'a\u0000b', targets: ['good.obj'] }],
    ['target name', { targets: [{ name: 'a\u0000b', path: 'good.obj' }] }]])
    list.push({
      name: `batch: a manifest ${what} holding \\u0000`, why: 'the NUL reached the glTF JSON: exit 0',
      expect: { code: 2, error: new RegExp(`m\\.jsonl:1:[^\\n]*${what} holds a NUL byte`) },
      setup(ctx) {
        const r = rig(ctx);
        const manifest = ctx.file('m.jsonl', JSON.stringify({ command: 'build', neutral: 'neutral.obj', output: 'b.glb', ...line }) + '\n');
        return { args: ['batch', manifest], protect: [manifest, r.neutral, r.good] };
      },
    });
  list.push({
    name: 'build: a rig file path holding \\u0000', why: '"neutral.obj\\u0000x" was read as neutral.obj: exit 0',
    expect: INPUT(/neutral\.obj\\0x[^\n]*NUL byte/),
    setup(ctx) {
      const r = rig(ctx);
      const file = ctx.file('nul.rig.json', JSON.stringify({ neutral: 'neutral.obj\u0000x', targets: ['good.obj'] }));
      const out = path.join(ctx.dir, 'out.glb');
      return { args: ['build', '--rig', file, '-o', out], out, protect: [file, r.neutral, r.good] };
    },
  });
  // The names a rig's operations make: a split's half holding \u0000 reached the glTF JSON.
  list.push({
    name: 'build: a rig split into a name holding \\u0000', why: "an operation's output name was not checked for NUL",
    expect: INPUT(/nulop\.rig\.json[^\n]*\/operations\/0\/split\/into\/0[^\n]*NUL byte/),
    setup(ctx) {
      const r = rig(ctx);
      const file = ctx.file('nulop.rig.json', JSON.stringify({ neutral: 'neutral.obj', targets: ['good.obj'],
        operations: [{ split: { from: 'good', into: ['good\u0000L', 'good_R'], axis: 'x' } }] }));
      const out = path.join(ctx.dir, 'out.glb');
      return { args: ['build', '--rig', file, '-o', out], out, protect: [file, r.neutral, r.good] };
    },
  });
  // Key times beyond float range were clamped to 3.4e38 s without a word.
  list.push(buildCase('build: timeline frame 1e308', 'the key time was clamped to 3.4e38 s',
    INPUT(/far\.json[^\n]*\/clips\/0\/keys\/1\/frame/), (ctx, r) => {
      const t = ctx.file('far.json', JSON.stringify({ fps: 24, clips: [{ name: 'c', interpolation: 'linear',
        keys: [{ frame: 0, weights: {} }, { frame: 1e308, weights: { good: 1 } }] }] }));
      return { args: ['--target', r.good, '--timeline', t], protect: [t] };
    }));
  list.push(buildCase('build: capture time 1e300', 'the key time was clamped to 3.4e38 s', INPUT(/far\.csv:3:/),
    (ctx, r) => {
      const t = ctx.file('far.csv', 'time,good\n0,0\n1e300,1\n');
      return { args: ['--target', r.good, '--capture', t], protect: [t] };
    }));
  list.push(buildCase('build: --frames 12 --fps 1e-300', 'each clip lasted 1.2e301 s, clamped to 3.4e38 s',
    { code: 2, error: /--fps/ }, (ctx, r) => ({ args: ['--target', r.good, '--frames', '12', '--fps', '1e-300'] })));
  // NaN or infinity in a weight sampler: extract wrote "weights": null and exited 0.
  for (const [label, value] of [['infinity', Infinity], ['NaN', NaN]])
    list.push(...gltfCase(`weight sampler holding ${label}`, `extract wrote null for ${label} and exited 0`, 'float',
      (j, bin) => {
        const acc = j.accessors[j.animations[0].samplers[0].output];
        const view = j.bufferViews[acc.bufferView];
        const b = Buffer.from(bin);
        b.writeFloatLE(value, (view.byteOffset || 0) + (acc.byteOffset || 0));
        return b;
      }, INPUT(/accessors\/\d+[^\n]*not finite/), ['extract', 'animate', 'targets']));

  // Partial output: the .bin was renamed into place before the JSON's rename failed on the folder.
  list.push(buildCase('build: -o out.gltf naming a folder', 'exit 4 but out.bin was left behind',
    { code: 4, error: /out\.gltf[^\n]*folder/ }, (ctx, r) => {
      const out = path.join(ctx.dir, 'out.gltf');
      mkdirSync(out);
      return { args: ['--target', r.good], out };
    }));

  list.push({
    name: "extract: -o the input's folder when its buffer is named neutral.obj", why: "the input's buffer was overwritten by the neutral OBJ",
    expect: { code: 2, error: /neutral\.obj/ },
    setup(ctx) {
      const { src, binFile } = gltfWithBufferFile(ctx, 'm/neutral.obj', 'm/in.gltf');
      return { args: ['extract', src, '-o', path.join(ctx.dir, 'm')], protect: [src, binFile] };
    },
  });
  // An edit of a .gltf whose output's .bin is the input's external buffer: refused, nothing written.
  for (const verb of ['animate', 'targets'])
    list.push({
      name: `${verb}: -o X.gltf when X.bin is the input's buffer`, why: "the input's .bin was rewritten (the input no longer loaded)",
      expect: { code: 2, error: /model\.bin/ },
      setup(ctx) {
        const { src, binFile } = gltfWithBufferFile(ctx, 'model.bin', 'src.gltf');
        const out = path.join(ctx.dir, 'model.gltf');
        const edit = verb === 'animate' ? ['--frames', '2', '--replace-clips'] : ['--rename', 'good=renamed'];
        return { args: [verb, src, '-o', out, ...edit], out, protect: [src, binFile] };
      },
    });
  return list;
}

// A .glb of one triangle whose mesh has `targets` morph targets (all one zero-delta accessor),
// instanced by `nodes` nodes, and one `seconds`-long LINEAR clip whose sampler drives every node's
// weights: 94 KB for 1,000 x 1,000, yet sampling it at 24 fps is 241 million numbers.
function wideGlb(file, { targets, nodes, seconds }) {
  const tri = Buffer.alloc(36);
  [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => tri.writeFloatLE(v, 4 * i));
  const times = Buffer.alloc(8);
  times.writeFloatLE(0, 0), times.writeFloatLE(seconds, 4);
  const weights = Buffer.alloc(8 * targets);
  for (let i = 0; i < targets; ++i) weights.writeFloatLE(1, 4 * (targets + i));
  const bin = Buffer.concat([tri, Buffer.alloc(36), times, weights]);
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: bin.length }],
    bufferViews: [{ buffer: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 36 },
      { buffer: 0, byteOffset: 72, byteLength: 8 }, { buffer: 0, byteOffset: 80, byteLength: weights.length }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] },
      { bufferView: 1, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [0, 0, 0] },
      { bufferView: 2, componentType: 5126, count: 2, type: 'SCALAR', min: [0], max: [seconds] },
      { bufferView: 3, componentType: 5126, count: 2 * targets, type: 'SCALAR' }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, targets: Array.from({ length: targets }, () => ({ POSITION: 1 })) }],
      weights: new Array(targets).fill(0) }],
    nodes: Array.from({ length: nodes }, () => ({ mesh: 0 })),
    scenes: [{ nodes: Array.from({ length: nodes }, (_, i) => i) }], scene: 0,
    animations: [{ name: 'wide', samplers: [{ input: 2, output: 3, interpolation: 'LINEAR' }],
      channels: Array.from({ length: nodes }, (_, i) => ({ sampler: 0, target: { node: i, path: 'weights' } })) }],
  };
  writeGlb(file, json, bin);
  return file;
}

// A .gltf whose one buffer is a base64 data: URI of about `mb` MB: the float base file's bytes
// followed by zeros no view uses. Written in pieces, never held as one string.
function bigBase64Gltf(ctx, name, mb) {
  const { json, bin } = readGlb(ctx.base('float'));
  const pad = Buffer.alloc(3 << 20);  // 3 MiB of zeros: 4 MiB of base64 ('A'), a multiple of 3 bytes
  const head = Buffer.concat([bin, Buffer.alloc((3 - (bin.length % 3)) % 3)]);
  const pieces = Math.ceil((mb << 20) / (4 << 20));
  json.buffers[0].byteLength = head.length + pieces * pad.length;
  json.buffers[0].uri = '@URI@';
  const [before, afterUri] = JSON.stringify(json).split('@URI@');
  const file = path.join(ctx.dir, name);
  const fd = openSync(file, 'w');
  writeSync(fd, before + 'data:application/octet-stream;base64,' + head.toString('base64'));
  const chunk = pad.toString('base64');
  for (let i = 0; i < pieces; ++i) writeSync(fd, chunk);
  writeSync(fd, afterUri);
  closeSync(fd);
  return file;
}

// Round two, continued (issue 24): the remaining cases, each with its outcome.
function roundTwoMoreCases() {
  const list = [];
  // sample of a 94 KB file took 2.1 GB and 31-38 s (more than 8 GB with a 40 s clip): frames x
  // targets x nodes is now checked against --max-sample-values before any frame is made.
  for (const seconds of [10, 40])
    list.push({
      name: `sample: 1,000 nodes x 1,000 targets, a ${seconds} s clip`, why: 'sample kept 241 million numbers in memory (2.1 GB, 31-38 s)',
      expect: INPUT(/wide\.glb[^\n]*animation 'wide'[^\n]*numbers/),
      setup(ctx) {
        const file = wideGlb(path.join(ctx.dir, 'wide.glb'), { targets: 1000, nodes: 1000, seconds });
        return { args: ['sample', file], protect: [file] };
      },
    });
  // Under `ulimit -v 500000` the same file with the limit lifted exited 1 with std::bad_alloc.
  list.push({
    name: 'sample: the wide file with --max-sample-values lifted, under ulimit -v 500000', unsanitized: true,
    why: "exit 1 ('internal error: std::bad_alloc') where running out of memory is the input's size",
    expect: { code: 3, error: /out of memory: the input needs more memory than this process may use/ },
    setup(ctx) {
      const file = wideGlb(path.join(ctx.dir, 'wide.glb'), { targets: 1000, nodes: 1000, seconds: 10 });
      return { args: ['sample', file, '--max-sample-values', '1000000000000'], protect: [file], virtualKb: 500000 };
    },
  });
  list.push({
    name: 'sample: 100 nodes x 100 targets, a 1 s clip (control: the wide file is valid)',
    why: 'the same file, smaller, samples: the limit is the only refusal',
    expect: { code: 0 },
    setup(ctx) {
      const file = wideGlb(path.join(ctx.dir, 'wide.glb'), { targets: 100, nodes: 100, seconds: 1 });
      return { args: ['sample', file, '--fps', '4'], protect: [file] };
    },
  });
  // A 200 MB .gltf with a base64 buffer took 1.6 GB and 18-40 s in inspect and animate.
  for (const verb of ['inspect', 'sample', 'animate'])
    list.push({
      name: `${verb}: a 200 MB .gltf with one base64 buffer`, why: 'the base64 text was held three times over (1.6 GB, 18-40 s)',
      heavy: true, expect: { code: 0 },
      setup(ctx) {
        const file = bigBase64Gltf(ctx, 'big.gltf', 200);
        const o = path.join(ctx.dir, 'o');
        mkdirSync(o);
        if (verb === 'animate') return { args: ['animate', file, '-o', path.join(o, 'a.glb'), '--frames', '2', '--replace-clips'], protect: [file], outDir: o };
        return { args: verb === 'sample' ? ['sample', file, '--fps', '4'] : ['inspect', file], protect: [file] };
      },
    });
  // A rig file with 7,000 chained splits (556 KB) took 43 s and 1.6 GB in the campaign (1.1 s and 52 MB
  // by 2026-12-21); 100,000 of them (8.6 MB) overflowed the stack (signal 11). At most 64 chained now.
  for (const n of [7000, 100000])
    list.push({
      name: `build: rig file with ${n.toLocaleString('en')} chained splits`, why: n > 7000 ? 'the graph walk overflowed the stack (signal 11)' : 'planning took 43 s and 1.6 GB',
      expect: INPUT(/chain\.json[^\n]*\/operations\/\d+[^\n]*more than 64 chained operations/),
      setup(ctx) {
        const r = rig(ctx);
        const operations = [];
        let from = 'good';
        for (let i = 0; i < n; ++i) {
          operations.push({ split: { from, into: [`s${i}_L`, `s${i}_R`], axis: 'x', falloff: 0.5 } });
          from = `s${i}_L`;
        }
        const file = ctx.file('chain.json', JSON.stringify({ neutral: 'neutral.obj', targets: ['good.obj'], operations }));
        return { args: ['build', '--rig', file, '-o', r.out], out: r.out, protect: [file, r.neutral, r.good] };
      },
    });
  list.push({
    name: 'build: rig file with 3,000 targets, each split, and a chain of 60 (control: within the limits, linear)',
    why: 'many operations build in time linear in their count', expect: { code: 0 },
    setup(ctx) {
      const r = rig(ctx);
      const targets = [], operations = [];
      for (let i = 0; i < 3000; ++i) {
        targets.push({ name: `t${i}`, path: 'good.obj' });
        operations.push({ split: { from: `t${i}`, into: [`t${i}_L`, `t${i}_R`], axis: 'x', falloff: 0.5 } });
      }
      let from = 't0_L';
      for (let i = 0; i < 60; ++i) {
        operations.push({ split: { from, into: [`c${i}_L`, `c${i}_R`], axis: 'x', falloff: 0.5 } });
        from = `c${i}_L`;
      }
      const file = ctx.file('many.json', JSON.stringify({ neutral: 'neutral.obj', targets, operations }));
      return { args: ['build', '--rig', file, '-o', r.out], out: r.out, protect: [file, r.neutral, r.good] };
    },
  });
  // Non-UTF-8 paths exited 1 ("json type_error.316") in JSON reports, .gltf outputs and rig files.
  const ff = (ctx) => {
    const n = readFileSync(ctx.base('float'));
    writeFileSync(Buffer.from(path.join(ctx.dir, '\xff.glb'), 'latin1'), n);
    const o = path.join(ctx.dir, 'o');
    mkdirSync(o);
    return o;
  };
  list.push({
    name: 'inspect --json and sample --format json of a non-UTF-8 file name', why: 'exit 1 (json type_error.316)',
    expect: { code: 0 },
    setup(ctx) {
      ff(ctx);
      return { shell: `inspect --json $'\\xff.glb'`,
        verify: (r) => { if (JSON.parse(r.stdout).file !== '\ufffd.glb') throw new Error(`inspect --json: file is ${JSON.stringify(JSON.parse(r.stdout).file)}`); } };
    },
  });
  list.push({
    name: 'sample --format json of a non-UTF-8 file name', why: 'exit 1 (json type_error.316)', expect: { code: 0 },
    setup(ctx) { ff(ctx); return { shell: `sample --format json --fps 4 $'\\xff.glb'` }; },
  });
  for (const verb of ['build', 'animate'])
    list.push({
      name: `${verb} -o a non-UTF-8 .gltf name`, why: verb === 'build' ? 'exit 1 (json type_error.316)' : 'exit 3, blaming the input',
      expect: { code: 0 },
      setup(ctx) {
        const o = ff(ctx);
        const r = rig(ctx);
        const args = verb === 'build' ? `build ${r.neutral} --target ${r.good} --frames 2` : `animate $'\\xff.glb' --frames 2 --replace-clips`;
        return { shell: `${args} -o o/$'\\xfe.gltf'`, outDir: o,
          verify: () => {
            const names = readdirSync(Buffer.from(o, 'latin1'), { encoding: 'buffer' }).map((b) => b.toString('latin1')).sort();
            if (JSON.stringify(names) !== JSON.stringify(['\u00c3\u00be.bin', '\xfe.gltf']))
              throw new Error(`${verb}: wrote ${JSON.stringify(names)}, expected the .gltf and its .bin named in UTF-8`);
            // The JSON names its .bin in UTF-8, so the validator finds it beside a copy.
            const copy = path.join(o, 'copy.gltf');
            copyFileSync(Buffer.from(path.join(o, '\xfe.gltf'), 'latin1'), copy);
            const v = spawnSync(process.execPath, [VALIDATE, copy], { encoding: 'utf8' });
            rmSync(copy);
            if (v.status !== 0) throw new Error(`${verb}: the validator refused the .gltf:\n${v.stdout}${v.stderr}`);
          } };
      },
    });
  list.push({
    name: '--write-rig naming a rig that would hold a non-UTF-8 path', why: 'exit 1 (json type_error.316)',
    expect: { code: 4, error: /rig\.json: the rig file cannot hold a path or name that is not UTF-8/ },
    setup(ctx) {
      const r = rig(ctx);
      const fe = Buffer.from(path.join(ctx.dir, '\xfe'), 'latin1');
      mkdirSync(fe);
      for (const f of [r.neutral, r.good]) copyFileSync(f, Buffer.concat([fe, Buffer.from('/' + path.basename(f))]));
      return { shell: `build $'\\xfe/neutral.obj' --target $'\\xfe/good.obj' --write-rig rig.json -o r.glb` };
    },
  });
  // A legal 300-character target name: extract exited 4 (the file name was too long).
  list.push({
    name: 'extract: a 300-character target name', why: 'exit 4: the OBJ file name passed the 255-byte limit',
    expect: { code: 0, warn: /is written as b{200}\.obj/ },
    setup(ctx) {
      const { json, bin } = readGlb(ctx.base('float'));
      json.meshes[0].extras = { ...(json.meshes[0].extras || {}), targetNames: ['b'.repeat(300)] };
      const file = path.join(ctx.dir, 'long.glb');
      writeGlb(file, json, bin);
      const o = path.join(ctx.dir, 'o');
      mkdirSync(o);
      return { args: ['extract', file, '-o', path.join(o, 'x')], protect: [file], outDir: o,
        verify: () => { if (!readdirSync(path.join(o, 'x')).includes(`${'b'.repeat(200)}.obj`)) throw new Error('no shortened OBJ'); } };
    },
  });
  // Option ranges: --position-error 1e308 was accepted while --delta-epsilon 1e308 was refused as
  // "must be zero or positive"; both are stored as float, so both are refused the same way.
  for (const [opt, extra] of [['--position-error', ['--quantize']], ['--delta-epsilon', []]])
    list.push(buildCase(`build: ${opt} 1e308`, 'the value overflowed the float it is stored in, or was refused with the wrong rule',
      { code: 2, error: new RegExp(`${opt}[^\\n]*(3\\.4|float)`) }, (ctx, r) => ({ args: ['--target', r.good, ...extra, opt, '1e308'] })));
  // glTF JSON syntax errors gave no line, column or byte.
  list.push({
    name: 'inspect: a .gltf with a JSON syntax error on line 3', why: 'the error named no line, column or byte',
    expect: INPUT(/broken\.gltf:3: column \d+: not valid JSON/),
    setup(ctx) {
      const file = ctx.file('broken.gltf', '{\n  "asset": {"version": "2.0"},\n  "nodes": [ {"mesh": 0,, } ]\n}\n');
      return { args: ['inspect', file], protect: [file] };
    },
  });
  // A full disk (a 64 KiB tmpfs on the output folder, in a private mount namespace): exit 4 naming
  // the file and the cause, and nothing left on it, folders included (#24 item 1). The bundled
  // head (about 490 KB as a .glb) does not fit. `ulimit -f`: the same through EFBIG, not SIGXFSZ.
  const HEAD = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../samples/head');
  const headGlb = (ctx) => {
    const file = path.join(ctx.dir, 'head.glb');
    execFileSync(process.env.MORPHKIT_BIN || 'morphkit', ['build', path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD,
      '--frames', '4', '-q', '-o', file]);
    return file;
  };
  const fullDisk = (name, why, expect, make) => list.push({
    name: `${name} on a full disk`, why, expect, fullDisk: true,
    setup(ctx) {
      const mount = path.join(ctx.dir, 'disk');
      mkdirSync(mount);
      const { args, protect } = make(ctx, mount);
      return { args, protect, fullDisk: { mount, kb: 64 } };
    },
  });
  const NOSPACE = { code: 4, error: /No space left on device\n[^\n]*hint: free space on the output's file system/ };
  fullDisk('extract: the head into a folder', 'no catalogue case filled a disk; a failed extract left folders behind',
    NOSPACE, (ctx, mount) => {
      const file = headGlb(ctx);
      return { args: ['extract', file, '-o', path.join(mount, 'x')], protect: [file] };
    });
  fullDisk('build: the head as .gltf + .bin', 'the .bin and the .gltf are two outputs: neither may be left',
    NOSPACE, (ctx, mount) => ({
      args: ['build', path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', path.join(mount, 'head.gltf')], protect: [] }));
  fullDisk('animate: the head', 'an edit writes through the same temporaries', NOSPACE, (ctx, mount) => {
    const file = headGlb(ctx);
    return { args: ['animate', file, '--frames', '8', '--replace-clips', '-o', path.join(mount, 'a.glb')], protect: [file] };
  });
  list.push({
    name: 'build: the head under ulimit -f 64', why: 'SIGXFSZ would kill the process mid-write (a crash, temporaries left)',
    expect: { code: 4, error: /File too large\n[^\n]*hint: the output passes the file size/ },
    setup(ctx) {
      const out = path.join(ctx.dir, 'head.glb');
      return { args: ['build', path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '-o', out], out, fileSizeKb: 64,
        protect: [] };
    },
  });
  // extract exited 4 after writing the OBJs when x/clips.json was a folder.
  list.push({
    name: 'extract: x/clips.json is a folder', why: 'exit 4 after the OBJs were written (partial output)',
    expect: { code: 4, error: /clips\.json/ },
    setup(ctx) {
      const file = ctx.base('float');
      const o = path.join(ctx.dir, 'o');
      mkdirSync(path.join(o, 'x', 'clips.json'), { recursive: true });
      return { args: ['extract', file, '-o', path.join(o, 'x')], protect: [file], outDir: o };
    },
  });
  // A case variant of the extension: -o X.glTF writes X.bin, the input's buffer.
  list.push({
    name: "animate: -o MODEL.glTF when MODEL.bin is the input's buffer", why: 'the upper-case extension escaped the output plan',
    expect: { code: 2, error: /MODEL\.bin/ },
    setup(ctx) {
      const { src, binFile } = gltfWithBufferFile(ctx, 'MODEL.bin', 'src.gltf');
      const out = path.join(ctx.dir, 'MODEL.glTF');
      return { args: ['animate', src, '-o', out, '--frames', '2', '--replace-clips'], out, protect: [src, binFile] };
    },
  });
  // targets of a .gltf whose image is named tex.bin, to -o tex.gltf: the .bin would replace the image.
  list.push({
    name: "targets: -o tex.gltf when the input's image is tex.bin", why: "the input's image was overwritten by the output's buffer",
    expect: { code: 2, error: /tex\.bin/ },
    setup(ctx) {
      const png = Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), Buffer.alloc(32)]);
      const img = ctx.file('tex.bin', png);
      const { src } = gltfWithBufferFile(ctx, 'model.bin', 'src.gltf', (json) => { json.images = [{ uri: 'tex.bin', mimeType: 'image/png' }]; });
      const out = path.join(ctx.dir, 'tex.gltf');
      return { args: ['targets', src, '-o', out, '--rename', 'good=renamed'], out, protect: [src, img] };
    },
  });
  return list;
}

const VALIDATE = path.join(path.dirname(new URL(import.meta.url).pathname), '../../tools/js/validate.mjs');
const FUZZ_DIR = path.join(path.dirname(new URL(import.meta.url).pathname), 'fuzz');
function fuzzCrashCases() {
  const list = [];
  const files = (t) => { try { return readdirSync(path.join(FUZZ_DIR, t)).sort(); } catch { return []; } };
  const expect = (stem) => ({ code: [0, 3], error: new RegExp(stem.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')) });
  for (const f of files('obj'))
    list.push(buildCase(`fuzz obj: ${f}`, 'an OBJ a fuzzer crashed on (as neutral and target)', expect(f), (ctx) => {
      const p = ctx.file(f, readFileSync(path.join(FUZZ_DIR, 'obj', f)));
      return { neutral: p, args: ['--target', p] };
    }));
  for (const f of files('mtl'))
    list.push(buildCase(`fuzz mtl: ${f}`, 'an MTL a fuzzer crashed on', expect(f), (ctx) => {
      ctx.file(f, readFileSync(path.join(FUZZ_DIR, 'mtl', f)));
      return { neutral: ctx.file('m.obj', QUADS.replace('neutral.mtl', f)) };
    }));
  for (const f of files('timeline'))
    list.push(buildCase(`fuzz timeline: ${f}`, 'a timeline a fuzzer crashed on', expect(f), (ctx, r) => {
      const p = ctx.file(f, readFileSync(path.join(FUZZ_DIR, 'timeline', f)));
      return { args: ['--target', r.good, '--timeline', p] };
    }));
  // fuzz_gltf sets a GLB's header length to the input's length before parsing: so does the replay.
  const glbFixed = (b) => {
    if (b.length >= 12 && b.toString('latin1', 0, 4) === 'glTF') b.writeUInt32LE(b.length, 8);
    return b;
  };
  for (const f of files('gltf'))
    for (const verb of READERS)
      list.push({ name: `fuzz gltf: ${verb} ${f}`, why: 'a glTF file a fuzzer crashed on',
        // The editing commands may also refuse the file's meshes (no or several morph meshes: 2).
        expect: ['inspect', 'sample'].includes(verb) ? expect(f) : { code: [0, 2, 3] },
        setup(ctx) {
          const p = ctx.file(f, glbFixed(readFileSync(path.join(FUZZ_DIR, 'gltf', f))));
          return readerRun(ctx, verb, p, false);
        } });
  return list;
}

// The CLI's own files that the glTF cases start from, built once into `dir` by `run`.
export function baseFiles(dir, run) {
  const f = (name, text) => { const p = path.join(dir, name); writeFileSync(p, text); return p; };
  const n = f('neutral.obj', QUADS), t = f('good.obj', GOOD);
  f('neutral.mtl', MTL);
  const out = {};
  for (const [name, args] of [
    ['float', ['--frames', '4']],
    ['sparse', ['--sparse', 'always', '--frames', '4']],
    ['meshopt', ['--compress', 'meshopt', '--frames', '4']],
    ['draco', ['--compress', 'draco', '--frames', '4']],
  ]) {
    out[name] = path.join(dir, `${name}.glb`);
    run(['build', n, '--target', t, ...args, '-o', out[name]]);
  }
  return out;
}
