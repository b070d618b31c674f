#!/usr/bin/env node
// Load a .glb/.gltf with three.js GLTFLoader in plain Node and print what an
// engine sees: meshes, morph target names, animations, and optionally the
// morph weights the AnimationMixer produces frame by frame.
//
//   node tools/js/three_load.mjs FILE [--sample] [--fps F] [--clip NAME] [--animation-pointer] [--pointer-weights] [--layered]
//
// --animation-pointer registers @needle-tools/three-animation-pointer (KHR_animation_pointer,
// docs/pointer.md); --pointer-weights registers tools/viewer/pointer_weights.js, the shim that plays
// /nodes/{n}/weights/{k} channels (both may be given, registered in the order given); --layered also plays every clip at once, in one
// mixer, each action at weight 1, as "samples['*layered*']".
//
// Output (stdout, JSON):
//   { "file", "meshes": [ { "name", "targetNames", "targetCount", "vertexCount", "primitives", "consistent" } ],
//     "animations": [ { "name", "duration", "tracks" } ],
//     "skinned": [ { "name", "bones", "boneInverses" } ],        // every SkinnedMesh (one per primitive)
//     "samples": { clipName: [ [w0, w1, ...] per frame ] },   // only with --sample
//     "sampledNodes": { clipName: nodeName },                   // only with --sample
//     "primitiveSpread": { clipName: d },  // only with --sample: largest difference, over frames and
//                                          // targets, between the sampled mesh and any other morphed mesh
//     "warnings": [ "THREE.GLTFLoader: ..." ] }
// Exit status: 0 loaded, 1 load failed, 2 usage error or unreadable file.
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { AnimationMixer, LoopOnce, PropertyBinding, Texture } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

function usage(msg) {
  if (msg) console.error(`three_load: ${msg}`);
  console.error('usage: node tools/js/three_load.mjs FILE [--sample] [--fps F] [--clip NAME] [--animation-pointer] [--pointer-weights] [--layered]');
  process.exit(2);
}

const opts = { file: null, sample: false, fps: 24, clip: null, pointer: false, pointerWeights: false, plugins: [], layered: false };
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === '--sample') opts.sample = true;
  else if (a === '--fps') opts.fps = Number(argv[++i]);
  else if (a === '--clip') opts.clip = argv[++i];
  else if (a === '--animation-pointer') { opts.pointer = true; opts.plugins.push(a); }
  else if (a === '--pointer-weights') { opts.pointerWeights = true; opts.plugins.push(a); }
  else if (a === '--layered') opts.layered = opts.sample = true;
  else if (a.startsWith('--')) usage(`unknown option ${a}`);
  else if (opts.file === null) opts.file = a;
  else usage('only one FILE');
}
if (!opts.file) usage('no input file');
if (!(opts.fps > 0)) usage('--fps needs a positive number');
if (opts.clip === undefined) usage('--clip needs a name');
if (opts.clip !== null) opts.sample = true;

// three.js reports recoverable problems (bad targetNames length, unknown
// extension, ...) with console.warn/error. Collect THREE.* messages into the
// JSON so stdout stays pure JSON and callers can assert on them; anything else
// still goes to stderr, so no real error is hidden.
const warnings = [];
for (const level of ['warn', 'error']) {
  const orig = console[level].bind(console);
  console[level] = (...args) => {
    const text = args.map(String).join(' ');
    if (text.startsWith('THREE.')) warnings.push(text);
    else orig(...args);
  };
}

let bytes;
try {
  bytes = readFileSync(opts.file);
} catch (e) {
  console.error(`three_load: ${opts.file}: cannot read: ${e.message}`);
  process.exit(2);
}
const dir = path.dirname(path.resolve(opts.file));

// Buffers: three's FileLoader cannot work in Node 20 (its fetch rejects file:
// URLs, and for data: URIs it streams progress through the DOM-only
// ProgressEvent, a ReferenceError). So buffers with a uri are read here, from
// a data: URI or a file relative to the asset; the GLB body (buffer 0, no uri)
// keeps the loader's own path.
function readUri(uri) {
  const m = /^data:[^,]*?(;base64)?,(.*)$/s.exec(uri);
  if (m) return m[1] ? Buffer.from(m[2], 'base64') : Buffer.from(decodeURIComponent(m[2]), 'latin1');
  return readFileSync(path.resolve(dir, decodeURIComponent(uri)));
}
const toArrayBuffer = (b) => b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);

const loader = new GLTFLoader();
loader.setMeshoptDecoder(MeshoptDecoder);
loader.register((parser) => {
  const loadBuffer = parser.loadBuffer.bind(parser);
  parser.loadBuffer = async (index) => {
    const uri = parser.json.buffers[index].uri;
    return uri === undefined ? loadBuffer(index) : toArrayBuffer(readUri(uri));
  };
  // No DOM here, so images cannot be decoded (TextureLoader needs document,
  // ImageBitmapLoader createImageBitmap). Images are irrelevant to morph checks
  // (the validator checks them), so every image source becomes an empty
  // Texture; GLTFLoader's own sampler/material wiring still runs on it.
  parser.loadImageSource = () => Promise.resolve(new Texture());
  return { name: 'morphkit_node_resources' };
});

// In the order given: the shim puts itself first either way (a test checks both orders).
for (const plugin of new Set(opts.plugins)) {
  if (plugin === '--pointer-weights') {
    const { PointerWeightsPlugin } = await import('../viewer/pointer_weights.js');
    loader.register((parser) => new PointerWeightsPlugin(parser));
  } else {
    const { GLTFAnimationPointerExtension } = await import('@needle-tools/three-animation-pointer');
    loader.register((parser) => new GLTFAnimationPointerExtension(parser));
  }
}

let gltf;
try {
  gltf = await loader.parseAsync(toArrayBuffer(bytes), dir + path.sep);
} catch (e) {
  console.error(`three_load: ${opts.file}: GLTFLoader failed: ${e?.stack ?? e}`);
  process.exit(1);
}

// Target names in index order. morphTargetDictionary maps name -> index; a
// duplicated name collapses, so missing indices show up as null.
function targetNames(mesh) {
  const names = new Array(mesh.morphTargetInfluences?.length ?? 0).fill(null);
  for (const [name, i] of Object.entries(mesh.morphTargetDictionary ?? {})) names[i] = name;
  return names;
}

// One entry per glTF mesh. getDependencies('mesh') returns the loader's
// originals in glTF order: a Mesh for one primitive, a Group of Meshes for more.
const meshObjects = await gltf.parser.getDependencies('mesh');
const meshes = meshObjects.map((obj, i) => {
  const prims = obj.isMesh ? [obj] : obj.children.filter((c) => c.isMesh);
  const names = prims.length ? targetNames(prims[0]) : [];
  const same = (p) => JSON.stringify(targetNames(p)) === JSON.stringify(names);
  return {
    name: gltf.parser.json.meshes[i].name ?? null,
    targetNames: names,
    targetCount: names.length,
    vertexCount: prims.reduce((n, p) => n + (p.geometry.attributes.position?.count ?? 0), 0),
    primitives: prims.length,
    consistent: prims.every(same),
  };
});

function firstMorphed() {
  let found = null;
  gltf.scene.traverse((o) => { if (!found && o.isMesh && o.morphTargetInfluences?.length) found = o; });
  return found;
}
const morphed = [];
gltf.scene.traverse((o) => { if (o.isMesh && o.morphTargetInfluences?.length) morphed.push(o); });
// How far the other morphed meshes (a multi-primitive mesh's other primitives) are from `target`.
function spread(target) {
  let d = 0;
  for (const m of morphed)
    if (m.morphTargetInfluences.length === target.morphTargetInfluences.length)
      m.morphTargetInfluences.forEach((w, i) => { d = Math.max(d, Math.abs(w - target.morphTargetInfluences[i])); });
  return d;
}

// glTF animation names need not be unique; make the keys of "samples" unique.
const clipKeys = [];
for (const clip of gltf.animations) {
  let key = clip.name;
  for (let n = 2; clipKeys.includes(key); n++) key = `${clip.name}#${n}`;
  clipKeys.push(key);
}
const animations = gltf.animations.map((clip, i) => ({ name: clipKeys[i], duration: clip.duration, tracks: clip.tracks.length }));

// Skinned meshes as three.js bound them: bone count and the inverse bind matrices it will use.
const skinned = [];
gltf.scene.traverse((o) => {
  if (o.isSkinnedMesh) skinned.push({ name: o.name, bones: o.skeleton.bones.length,
    boneInverses: o.skeleton.boneInverses.map((m) => Array.from(m.elements)) });
});

const out = { file: opts.file, meshes, animations, skinned };

if (opts.sample) {
  const chosen = opts.clip === null ? clipKeys : [opts.clip];
  if (opts.clip !== null && !clipKeys.includes(opts.clip)) {
    console.error(`three_load: no clip "${opts.clip}"; clips: ${JSON.stringify(clipKeys)}`);
    process.exit(2);
  }
  out.samples = {};
  out.sampledNodes = {};
  out.primitiveSpread = {};
  for (const key of chosen) {
    const clip = gltf.animations[clipKeys.indexOf(key)];
    // Sample the object driven by the clip's first weights track (for a
    // multi-primitive mesh all child meshes get identical tracks).
    const track = clip.tracks.find((t) => t.name.endsWith('.morphTargetInfluences'));
    if (!track && !opts.pointer && !opts.pointerWeights) continue;
    // Pointer tracks name their node their own way: the first mesh with morph targets is sampled.
    const nodeName = track ? PropertyBinding.parseTrackName(track.name).nodeName : firstMorphed().name;
    const target = track ? PropertyBinding.findNode(gltf.scene, nodeName) : firstMorphed();
    // A fresh mixer per clip: no state (paused/finished actions, blending with
    // another clip) leaks from one clip into the next.
    const mixer = new AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    // LoopOnce + clampWhenFinished: at t >= duration the action holds the last
    // key instead of wrapping to t=0 (LoopRepeat) or being disabled (no clamp).
    action.setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const frames = [];
    let apart = 0;
    const last = Math.round(clip.duration * opts.fps);
    for (let k = 0; k <= last; k++) {
      // Once a LoopOnce action reaches its end, clampWhenFinished pauses it,
      // and a paused action ignores later setTime calls (it stays at time 0).
      // reset() un-pauses it, so every frame is independent of the previous.
      action.reset();
      // setTime zeroes the action time and advances by t: each frame is
      // evaluated at exactly k/fps, with no accumulated rounding.
      mixer.setTime(k / opts.fps);
      frames.push(Array.from(target.morphTargetInfluences));
      apart = Math.max(apart, spread(target));
    }
    mixer.stopAllAction();
    mixer.uncacheRoot(gltf.scene);
    out.samples[key] = frames;
    out.sampledNodes[key] = nodeName;
    out.primitiveSpread[key] = apart;
  }
}
// Every clip at once in one mixer (each action at full weight), as an engine layers clips.
if (opts.layered) {
  const target = firstMorphed();
  const mixer = new AnimationMixer(gltf.scene);
  const actions = gltf.animations.map((clip) => {
    const action = mixer.clipAction(clip);
    action.setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    return action;
  });
  const duration = Math.max(...gltf.animations.map((c) => c.duration));
  const frames = [];
  let apart = 0;
  for (let k = 0; k <= Math.round(duration * opts.fps); k++) {
    for (const a of actions) a.reset();
    mixer.setTime(k / opts.fps);
    frames.push(Array.from(target.morphTargetInfluences));
    apart = Math.max(apart, spread(target));
  }
  out.samples['*layered*'] = frames;
  out.primitiveSpread['*layered*'] = apart;
}
out.warnings = warnings;
// Indented, but each array of numbers (one frame of weights) on one line.
const text = JSON.stringify(out, null, 2).replace(/\[\s+([-+\d.e,\s]+?)\s+\]/g, (_, nums) => `[${nums.split(/,\s+/).join(', ')}]`);
console.log(text);
