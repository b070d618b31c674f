// morphkit viewer: load a .glb/.gltf, drive each morph target with a slider, play its weight clips.
// Plain ES modules, three.js from the project's node_modules through the page's import map.
// Test and render hook: window.morphkitViewer (see the bottom of this file and docs/viewer.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { KTX2Loader } from 'three/addons/loaders/KTX2Loader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
import { GLTFAnimationPointerExtension } from '@needle-tools/three-animation-pointer';
import { PointerWeightsPlugin } from './pointer_weights.js';
import { overlaps, overlapText, layerControls } from './layers.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const renderMode = params.has('render');
const FILTER_AT = 50; // a filter box appears from this many targets on

// ---------------------------------------------------------------------------------------------
// Scene

const canvas = $('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(renderMode ? 1 : Math.min(window.devicePixelRatio, 2));
renderer.outputColorSpace = THREE.SRGBColorSpace;
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x3a3d44);
const camera = new THREE.PerspectiveCamera(30, 1, 0.001, 1000);
camera.position.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x444450, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 2.2);
key.position.set(0.6, 0.8, 1.0);
scene.add(key);
const fill = new THREE.DirectionalLight(0xb0c4ff, 0.7);
fill.position.set(-1, 0.2, 0.6);
scene.add(fill);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = !renderMode;

if (renderMode) {
  document.body.classList.add('render');
  const size = Number(params.get('size')) || 512;
  const stage = $('stage');
  stage.style.width = `${size}px`;
  stage.style.height = `${size}px`;
}

function resize() {
  const w = canvas.clientWidth || 1, h = canvas.clientHeight || 1;
  if (canvas.width !== Math.round(w * renderer.getPixelRatio()) || canvas.height !== Math.round(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
  }
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}

// ---------------------------------------------------------------------------------------------
// Loader: meshopt, Draco and KTX2/Basis decoders from three's addons, served locally (nothing from
// a CDN). A multi-file drop maps a .gltf's relative URIs to the dropped files (urlModifier below).

const manager = new THREE.LoadingManager();
const loader = new GLTFLoader(manager);
loader.setMeshoptDecoder(MeshoptDecoder);
const draco = new DRACOLoader(manager);
draco.setDecoderPath(new URL('libs/draco/', import.meta.resolve('three/addons/')).href);
loader.setDRACOLoader(draco);
const ktx2 = new KTX2Loader(manager);
ktx2.setTranscoderPath(new URL('libs/basis/', import.meta.resolve('three/addons/')).href);
ktx2.detectSupport(renderer);
loader.setKTX2Loader(ktx2);
// Per-target clips (KHR_animation_pointer on /nodes/{n}/weights/{k}): three.js skips them alone.
// Pointers to anything else (materials, lights, node transforms) go to the needle plugin; the
// weights plugin puts itself first, whatever the order here (pointer_weights.js).
loader.register((parser) => new PointerWeightsPlugin(parser));
loader.register((parser) => new GLTFAnimationPointerExtension(parser));
let droppedFiles = null;  // Map: file name -> blob: URL, for the .gltf being loaded from a drop
manager.setURLModifier((url) => {
  if (!droppedFiles || /^(data|blob):/.test(url)) return url;
  const name = decodeURIComponent(url.split(/[\\/]/).pop());
  return droppedFiles.get(name) ?? url;
});

// ---------------------------------------------------------------------------------------------
// State

const state = {
  status: 'empty',     // empty | loading | loaded | error
  loadCount: 0,        // increments on every finished load (ok or failed)
  fileName: null,
  gltf: null,
  root: null,
  morphMeshes: [],     // every THREE.Mesh with morph targets
  targetNames: [],     // union over morph meshes, in index order
  clips: [],           // { clip, name, fps, frames, interpolation, curve, action }
  current: -1,         // index into clips
  playing: false,
  mixer: null,
  lastError: null,
  weights: [],         // slider values (used when no clip drives the mesh)
  layers: new Map(),   // layered mode: clip index -> weight, for the clips switched on
  layersPlaying: false,
  layerTime: 0,        // seconds, the layers' time bar
  clipTargets: {},     // clip name -> names of the targets its tracks drive
  frameCount: 0,       // frames drawn by the animation loop (the tests read it)
  playFrom: null,      // performance.now() of the last Play, until the next frame counts from it
  babylonUrl: null,    // what the Babylon.js link opens (a blob: URL for a dropped file)
};
const timer = new THREE.Timer();

function setStatus(text) { $('status').textContent = text; }

function showError(message) {
  state.lastError = message;
  $('error-message').textContent = message;
  $('error').hidden = false;
}
function hideError() { $('error').hidden = true; }
$('error-close').addEventListener('click', hideError);

function clearModel() {
  if (state.mixer) { state.mixer.stopAllAction(); state.mixer.uncacheRoot(state.root); }
  if (state.root) {
    scene.remove(state.root);
    state.root.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      for (const m of [].concat(o.material ?? [])) m.dispose?.();
    });
  }
  Object.assign(state, { gltf: null, root: null, morphMeshes: [], targetNames: [], clips: [], current: -1,
                         playing: false, mixer: null, weights: [], layers: new Map(), layersPlaying: false, layerTime: 0, clipTargets: {} });
  $('sliders').replaceChildren();
  $('layer-rows').replaceChildren();
  $('clip').replaceChildren();
  $('materials-info').textContent = '';
  $('materials').hidden = true;
  $('targets-section').hidden = true;
  $('clips-section').hidden = true;
}

function parse(buffer, resourcePath) {
  return new Promise((resolve, reject) => {
    try {
      loader.parse(buffer, resourcePath, resolve, (e) => reject(e instanceof Error ? e : new Error(String(e))));
    } catch (e) {
      reject(e);
    }
  });
}

// The "Same file in Babylon.js" link: babylon.html?src=URL (and &name= for the file type), the same
// tab for a file loaded by URL (its page links back), a new tab for a dropped file (a blob: URL
// lives only as long as this page). `link` null: nothing Babylon's page can load (a .gltf dropped
// with its side files), the link is off and says why.
function setBabylonLink(link, why = 'open a file first') {
  const a = $('babylon-link');
  if (state.babylonUrl?.startsWith('blob:')) URL.revokeObjectURL(state.babylonUrl);
  state.babylonUrl = link?.src ?? null;
  if (!link) {
    a.href = 'babylon.html';
    a.setAttribute('aria-disabled', 'true');
    a.title = why;
    a.removeAttribute('target');
    return;
  }
  const q = new URLSearchParams({ src: link.src });
  if (link.name) q.set('name', link.name);
  a.href = `babylon.html?${q}`;
  a.removeAttribute('aria-disabled');
  a.title = `load ${link.name ?? link.src} in the Babylon.js page`;
  if (link.newTab) a.target = '_blank'; else a.removeAttribute('target');
}

// Loads one file. `source` is a label for messages; `resourcePath` resolves a .gltf's side files;
// `link` is what the Babylon.js link opens once it has loaded (setBabylonLink).
async function loadBuffer(buffer, source, resourcePath = '', link = null, why = undefined) {
  clearModel();
  setBabylonLink(null);
  hideError();
  state.status = 'loading';
  state.lastError = null;
  state.fileName = source;
  setStatus(`loading ${source}…`);
  try {
    if (!(buffer instanceof ArrayBuffer) || buffer.byteLength === 0) throw new Error('the file is empty');
    const gltf = await parse(buffer, resourcePath);
    install(gltf);
    state.status = 'loaded';
    setBabylonLink(link, why);
    setStatus(`${source}: ${state.targetNames.length} targets, ${state.clips.length} clips`);
  } catch (e) {
    clearModel();
    state.status = 'error';
    const msg = (e && e.message) ? e.message : String(e);
    showError(`${source}: ${msg}`);
    setStatus(`${source}: failed to load`);
  } finally {
    state.loadCount++;
    renderNow();
  }
}

async function loadUrl(url) {
  const abs = new URL(url, location.href);
  const label = decodeURIComponent(abs.pathname.split('/').pop() || abs.href);
  let buffer;
  try {
    const res = await fetch(abs);
    if (!res.ok) throw new Error(`HTTP ${res.status} ${res.statusText} for ${abs.href}`);
    buffer = await res.arrayBuffer();
  } catch (e) {
    clearModel();
    state.status = 'error';
    showError(`${label}: cannot fetch: ${e.message}`);
    setStatus(`${label}: failed to load`);
    state.loadCount++;
    return;
  }
  const src = abs.origin === location.origin ? abs.pathname + abs.search : abs.href;
  await loadBuffer(buffer, label, new URL('.', abs).href, { src, name: label });
}

// Several files at once (a .gltf with its .bin and images, or a folder's files): the .glb/.gltf
// among them loads, its relative URIs resolved to the other files by name.
async function loadFiles(files) {
  const list = [...files];
  const main = list.find((f) => /\.(gltf|glb)$/i.test(f.name));
  if (!main) {
    showError(`none of ${list.map((f) => f.name).join(', ')} is a .glb or .gltf file`);
    state.loadCount++;
    return;
  }
  if (list.length === 1) return loadFile(main);
  const why = 'the Babylon.js page loads files by URL: serve the .gltf (morphkit view FILE) to open it there';
  const urls = new Map(list.map((f) => [f.name, URL.createObjectURL(f)]));
  droppedFiles = urls;
  try {
    await loadFile(main, why);
  } finally {
    droppedFiles = null;
    for (const u of urls.values()) URL.revokeObjectURL(u);
  }
}

// `why`: the file came with side files, which the Babylon.js page cannot be given (no link, `why`).
async function loadFile(file, why = undefined) {
  let buffer;
  try {
    buffer = await file.arrayBuffer();
  } catch (e) {
    state.status = 'error';
    showError(`${file.name}: cannot read: ${e.message}`);
    state.loadCount++;
    return;
  }
  const link = why ? null : { src: URL.createObjectURL(file), name: file.name, newTab: true };
  await loadBuffer(buffer, file.name, '', link, why);
  if (state.babylonUrl !== link?.src && link) URL.revokeObjectURL(link.src);  // the load failed
}

// ---------------------------------------------------------------------------------------------
// Model setup

function install(gltf) {
  const root = gltf.scene || gltf.scenes?.[0];
  if (!root) throw new Error('the file has no scene');
  state.gltf = gltf;
  state.root = root;
  scene.add(root);
  root.traverse((o) => {
    if (o.isMesh && o.morphTargetInfluences && o.morphTargetInfluences.length) state.morphMeshes.push(o);
  });
  for (const mesh of state.morphMeshes) {
    const names = meshTargetNames(mesh);
    for (const n of names) if (!state.targetNames.includes(n)) state.targetNames.push(n);
  }
  state.weights = state.targetNames.map(() => 0);
  applyWireframe();
  buildSliders();
  buildClips(gltf);
  showMaterials();
  frameModel();
}

// Each material as three.js made it from the file: GLTFLoader turns alphaMode BLEND into a
// transparent material (opacity = baseColorFactor's alpha, times the texture's), MASK into an
// alphaTest at alphaCutoff (0.5 by default), and OPAQUE ignores the alpha. The panel lists them, so
// a see-through material is explained by the file, not guessed.
function materialStates() {
  const json = state.gltf?.parser?.json ?? {};
  const assoc = state.gltf?.parser?.associations;
  const out = new Map();
  state.root?.traverse((o) => {
    for (const m of [].concat(o.material ?? [])) {
      const index = assoc?.get(m)?.materials;
      const def = json.materials?.[index] ?? {};
      const key = index ?? m.uuid;
      if (out.has(key)) continue;
      out.set(key, {
        name: m.name || def.name || `material ${index ?? '?'}`,
        index: index ?? null,
        alphaMode: def.alphaMode ?? 'OPAQUE',
        alpha: def.pbrMetallicRoughness?.baseColorFactor?.[3] ?? 1,
        alphaCutoff: def.alphaMode === 'MASK' ? (def.alphaCutoff ?? 0.5) : null,
        transparent: m.transparent, opacity: m.opacity, alphaTest: m.alphaTest, depthWrite: m.depthWrite,
        metalness: m.metalness ?? null,
      });
    }
  });
  return [...out.values()];
}

function showMaterials() {
  const lines = materialStates().map((m) => `${m.name}: ${m.alphaMode}` +
    (m.alphaMode === 'OPAQUE' ? (m.alpha < 1 ? ` (alpha ${m.alpha} ignored)` : '') :
      m.alphaMode === 'MASK' ? `, alpha ${m.alpha}, cut-off ${m.alphaCutoff}` : `, alpha ${m.alpha}`));
  const modes = {};
  for (const m of materialStates()) modes[m.alphaMode] = (modes[m.alphaMode] ?? 0) + 1;
  $('materials-summary').textContent = `Materials: ${Object.entries(modes).map(([k, n]) => `${n} ${k}`).join(', ')}`;
  $('materials-info').textContent = lines.join('\n');
  $('materials').hidden = lines.length === 0;
}

// Names in index order (morphTargetDictionary maps name -> index; three falls back to the index
// as the name when the file has no extras.targetNames).
function meshTargetNames(mesh) {
  const names = new Array(mesh.morphTargetInfluences.length).fill(null);
  for (const [name, i] of Object.entries(mesh.morphTargetDictionary ?? {})) names[i] = name;
  return names.map((n, i) => n ?? String(i));
}

// Fits the camera on the model, looking along -Z (the head faces +Z). `fit` = [lo, hi]: the part
// of the model's height to fill the view (0 = bottom, 1 = top); `yaw` turns the camera (degrees).
function frameModel({ fit = [0, 1], yaw = 0 } = {}) {
  if (!state.root) return;
  resize();
  const box = new THREE.Box3().setFromObject(state.root);
  if (box.isEmpty()) return;
  const size = box.getSize(new THREE.Vector3());
  const lo = box.min.y + size.y * fit[0], hi = box.min.y + size.y * fit[1];
  const center = new THREE.Vector3((box.min.x + box.max.x) / 2, (lo + hi) / 2, (box.min.z + box.max.z) / 2);
  const fov = THREE.MathUtils.degToRad(camera.fov);
  const fitH = (hi - lo) / 2 / Math.tan(fov / 2);
  const fitW = size.x / 2 / Math.tan(fov / 2) / camera.aspect;
  const dist = Math.max(fitH, fitW) * 1.15 + size.z / 2;
  camera.near = dist / 100;
  camera.far = dist * 100;
  const a = THREE.MathUtils.degToRad(yaw);
  camera.position.set(center.x + dist * Math.sin(a), center.y, center.z + dist * Math.cos(a));
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
}

function buildSliders() {
  const box = $('sliders');
  const n = state.targetNames.length;
  $('targets-section').hidden = n === 0;
  $('target-count').textContent = `(${n})`;
  $('filter').hidden = n < FILTER_AT;
  $('filter').value = '';
  state.targetNames.forEach((name, i) => {
    const row = document.createElement('div');
    row.className = 'slider';
    row.dataset.name = name;
    const id = `w${i}`;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = name;
    label.title = name;
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', id, min: '0', max: '1', step: '0.01', value: '0' });
    input.dataset.target = name;
    // The box takes any weight (glTF allows values outside [0, 1]); the slider covers [0, 1].
    const box2 = document.createElement('input');
    Object.assign(box2, { type: 'number', step: '0.01', value: '0' });
    box2.className = 'weight';
    box2.setAttribute('aria-label', `${name} weight`);
    box2.dataset.weightOf = name;  // not data-target: that names the slider (the tests find it so)
    input.addEventListener('input', () => setWeight(name, Number(input.value)));
    box2.addEventListener('change', () => {
      const w = Number(box2.value);
      if (box2.value.trim() !== '' && Number.isFinite(w)) setWeight(name, w);
      else syncSliders();
    });
    row.append(label, input, box2);
    box.append(row);
  });
}

$('filter').addEventListener('input', () => {
  const q = $('filter').value.trim().toLowerCase();
  for (const row of $('sliders').children) row.hidden = q !== '' && !row.dataset.name.toLowerCase().includes(q);
});

// A weight as its box shows it: rounded to 4 decimals, no trailing zeros (0.352, -0.3521, 1.5);
// the box's tooltip holds the exact value.
function formatWeight(w) {
  const r = Math.round(w * 1e4) / 1e4;
  return String(Object.is(r, -0) ? 0 : r);
}

function syncSliders() {
  const inf = namedInfluences();
  for (const row of $('sliders').children) {
    const w = inf[row.dataset.name] ?? 0;
    const input = row.querySelector('input[type=range]'), box = row.querySelector('input.weight');
    if (document.activeElement !== input) input.value = String(w);
    if (document.activeElement !== box) { box.value = formatWeight(w); box.title = String(w); }
  }
}

// Sets a target's weight on every mesh that has it. Stops a clip that would override it.
function setWeight(name, w) {
  const i = state.targetNames.indexOf(name);
  if (i < 0) throw new Error(`no target "${name}"`);
  stopClip();
  state.weights[i] = w;
  applyWeights();
  syncSliders();
  return true;
}

function resetWeights() {
  stopClip();
  state.weights.fill(0);
  applyWeights();
  syncSliders();
}
$('reset').addEventListener('click', resetWeights);

function applyWeights() {
  for (const mesh of state.morphMeshes) {
    const dict = mesh.morphTargetDictionary ?? {};
    state.targetNames.forEach((name, i) => {
      const k = dict[name] ?? (Number.isInteger(Number(name)) ? Number(name) : undefined);
      if (k !== undefined && k < mesh.morphTargetInfluences.length) mesh.morphTargetInfluences[k] = state.weights[i];
    });
  }
}

function namedInfluences() {
  const out = {};
  for (const mesh of state.morphMeshes) {
    meshTargetNames(mesh).forEach((n, k) => { if (!(n in out)) out[n] = mesh.morphTargetInfluences[k]; });
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Clips

function buildClips(gltf) {
  const json = gltf.parser?.json ?? {};
  state.mixer = new THREE.AnimationMixer(state.root);
  state.clips = gltf.animations.map((clip, i) => {
    const ja = json.animations?.[i] ?? {};
    const extras = ja.extras ?? {};
    const fps = Number(extras.fps) > 0 ? Number(extras.fps) : 24;
    const modes = [...new Set((ja.samplers ?? []).map((s) => s.interpolation ?? 'LINEAR'))];
    return {
      clip,
      name: clip.name || `animation ${i}`,
      fps,
      frames: Math.round(clip.duration * fps),
      interpolation: modes.join(', ') || 'LINEAR',
      curve: typeof extras.curve === 'string' ? extras.curve : null,
      action: null,
    };
  });
  const sel = $('clip');
  state.clips.forEach((c, i) => {
    const opt = document.createElement('option');
    opt.value = String(i);
    opt.textContent = c.name;
    sel.append(opt);
  });
  $('clips-section').hidden = state.clips.length === 0;
  if (state.clips.length) selectClip(0);
  buildLayers();
}

function clipIndex(c) {
  if (typeof c === 'number') return c;
  const i = state.clips.findIndex((x) => x.name === c);
  if (i < 0) throw new Error(`no clip "${c}"`);
  return i;
}

function actionOf(c) {
  if (!c.action) {
    c.action = state.mixer.clipAction(c.clip);
    c.action.clampWhenFinished = true;
  }
  c.action.setLoop($('loop').checked ? THREE.LoopRepeat : THREE.LoopOnce, Infinity);
  c.action.timeScale = Number($('speed').value) || 1;
  return c.action;
}

function selectClip(i) {
  if (i === state.current) return;
  stopClip();
  state.current = i;
  $('clip').value = String(i);
  const c = state.clips[i];
  $('scrub').max = String(c.frames);
  $('scrub').value = '0';
  const curve = c.curve ? `, curve ${c.curve}` : '';
  $('clip-info').textContent = `${c.clip.duration.toFixed(3)} s, ${c.frames} frames at ${c.fps} fps; ${c.interpolation}${curve}`;
  updateFrameLabel(0);
}
$('clip').addEventListener('change', () => selectClip(Number($('clip').value)));

function stopClip() {
  exitLayers();
  state.playing = false;
  $('play').textContent = 'Play';
  for (const c of state.clips) if (c.action) c.action.stop();
  // stop() hands the bindings back, which restores the influences the clip found; re-apply ours.
  applyWeights();
}

function play(c = state.current) {
  const i = clipIndex(c);
  selectClip(i);
  const clip = state.clips[i];
  exitLayers();
  const action = actionOf(clip);
  action.setEffectiveWeight(1);
  for (const o of state.clips) if (o !== clip && o.action) o.action.stop();
  if (!action.isRunning() && action.time >= clip.clip.duration) action.reset();
  action.paused = false;
  action.enabled = true;
  action.play();
  state.playing = true;
  state.playFrom = performance.now();
  $('play').textContent = 'Pause';
  return true;
}

function pause() {
  const c = state.clips[state.current];
  if (c?.action) c.action.paused = true;
  state.playing = false;
  $('play').textContent = 'Play';
}

// Shows frame `frame` of clip `c` (at the clip's fps) and holds it: the mixer evaluates the
// clip at exactly frame / fps seconds.
function seek(c, frame) {
  const i = clipIndex(c);
  selectClip(i);
  const clip = state.clips[i];
  exitLayers();
  const action = actionOf(clip);
  action.setEffectiveWeight(1);
  for (const o of state.clips) if (o !== clip && o.action) o.action.stop();
  action.enabled = true;
  action.play();
  action.paused = true;        // a paused action adds no time on update
  action.time = Math.min(Math.max(frame / clip.fps, 0), clip.clip.duration);
  state.mixer.update(0);
  state.playing = false;
  $('play').textContent = 'Play';
  $('scrub').value = String(frame);
  updateFrameLabel(frame);
  syncSliders();
  renderNow();
  return true;
}

function updateFrameLabel(frame) {
  const c = state.clips[state.current];
  if (!c) return;
  $('frame').textContent = `frame ${frame} / ${c.frames} (${(frame / c.fps).toFixed(3)} s)`;
}

$('play').addEventListener('click', () => (state.playing ? pause() : play()));
$('scrub').addEventListener('input', () => seek(state.current, Number($('scrub').value)));
$('loop').addEventListener('change', () => { const c = state.clips[state.current]; if (c?.action) actionOf(c); });
$('speed').addEventListener('change', () => { const c = state.clips[state.current]; if (c?.action) actionOf(c); });

// ---------------------------------------------------------------------------------------------
// Layers: several clips at once in the one mixer, each action at its own effective weight. Where
// two clips drive one target the mixer averages them by weight; the page lists those overlaps.
// Playing or seeking a single clip, or moving a target slider, leaves layered mode.

// The targets each clip's tracks drive, as three.js bound them ("mesh.morphTargetInfluences[k]" or
// the whole "mesh.morphTargetInfluences").
function trackTargets(clip) {
  const names = new Set();
  for (const track of clip.tracks) {
    const { nodeName, propertyName, propertyIndex } = THREE.PropertyBinding.parseTrackName(track.name);
    if (propertyName !== 'morphTargetInfluences') continue;
    const mesh = THREE.PropertyBinding.findNode(state.root, nodeName);
    if (!mesh?.morphTargetInfluences) continue;
    const meshNames = meshTargetNames(mesh);
    if (propertyIndex === undefined) meshNames.forEach((n) => names.add(n));
    else names.add(/^\d+$/.test(propertyIndex) ? meshNames[Number(propertyIndex)] : propertyIndex);
  }
  return state.targetNames.filter((n) => names.has(n));
}

function buildLayers() {
  state.clipTargets = Object.fromEntries(state.clips.map((c) => [c.name, trackTargets(c.clip)]));
  const box = $('layer-rows');
  state.clips.forEach((c, i) => {
    const { row, label, weight } = layerControls(c.name, (on, w) => setLayer(i, on, w));
    label.title = `${c.name}: ${state.clipTargets[c.name].join(', ')}`;
    const out = document.createElement('output');  // the slider's value, shown beside it
    out.textContent = '1';
    weight.addEventListener('input', () => { out.textContent = weight.value; });
    row.append(out);
    box.append(row);
  });
  $('layers-time').max = String(Math.max(0, ...state.clips.map((c) => c.clip.duration)));
  showOverlap();
}

const layerNames = () => state.clips.filter((_, i) => state.layers.has(i)).map((c) => c.name);
function showOverlap() { $('overlap').textContent = overlapText(state.clipTargets, layerNames()); }

function layerRow(i) { return $('layer-rows').children[i]; }

// Switches clip `c` on (at `weight`, else its last weight, else 1) or off in layered mode.
function setLayer(c, on, weight) {
  const i = clipIndex(c);
  const w = weight ?? state.layers.get(i) ?? 1;
  if (!Number.isFinite(w)) throw new Error(`weight ${weight} is not a number`);
  if (on && state.layers.size === 0) {
    // Entering layered mode: the single clip stops.
    state.playing = false;
    $('play').textContent = 'Play';
    for (const o of state.clips) if (o.action) o.action.stop();
  }
  if (on) state.layers.set(i, w); else state.layers.delete(i);
  const row = layerRow(i);
  row.querySelector('input[type=checkbox]').checked = !!on;
  row.querySelector('input[type=range]').value = String(w);
  row.querySelector('output').textContent = String(w);
  const clip = state.clips[i];
  if (on) {
    const a = actionOf(clip);
    a.enabled = true;
    a.setEffectiveWeight(w);
    if (!state.layersPlaying) a.setLoop(THREE.LoopOnce, 1);  // held at the time bar, as seekLayers does
    if (!a.isScheduled()) { a.play(); a.time = Math.min(state.layerTime, clip.clip.duration); }
    a.paused = !state.layersPlaying;
  } else if (clip.action) {
    clip.action.stop();
  }
  if (state.layers.size === 0) { state.layersPlaying = false; $('layers-play').textContent = 'Play layers'; applyWeights(); }
  state.mixer.update(0);
  showOverlap();
  syncSliders();
  renderNow();
  return true;
}

function exitLayers() {
  if (state.layers.size === 0) return;
  for (const i of [...state.layers.keys()]) {
    const row = layerRow(i);
    row.querySelector('input[type=checkbox]').checked = false;
    state.clips[i].action?.stop();
  }
  state.layers.clear();
  state.layersPlaying = false;
  $('layers-play').textContent = 'Play layers';
  showOverlap();
}

// Every switched-on clip at `t` seconds, each held at its last frame after its end; returns the
// named influences.
function seekLayers(t) {
  state.layersPlaying = false;
  $('layers-play').textContent = 'Play layers';
  state.layerTime = t;
  for (const [i] of state.layers) {
    const c = state.clips[i];
    const a = actionOf(c);
    a.setLoop(THREE.LoopOnce, 1);  // a seek past the end holds the last frame (a repeating action would wrap)
    a.enabled = true;
    a.paused = true;
    a.time = Math.min(Math.max(t, 0), c.clip.duration);
  }
  state.mixer.update(0);
  $('layers-time').value = String(t);
  $('layers-time-label').textContent = `${t.toFixed(3)} s`;
  syncSliders();
  renderNow();
  return namedInfluences();
}

function playLayers() {
  if (state.layers.size === 0) return false;
  state.layersPlaying = !state.layersPlaying;
  state.playFrom = performance.now();
  for (const [i] of state.layers) {
    const c = state.clips[i];
    const a = actionOf(c);
    if (state.layersPlaying && a.time >= c.clip.duration && !$('loop').checked) a.time = 0;
    a.enabled = true;
    a.paused = !state.layersPlaying;
  }
  $('layers-play').textContent = state.layersPlaying ? 'Pause layers' : 'Play layers';
  return true;
}
$('layers-play').addEventListener('click', playLayers);
$('layers-time').addEventListener('input', () => seekLayers(Number($('layers-time').value)));

// ---------------------------------------------------------------------------------------------
// View

function applyWireframe() {
  const on = $('wireframe').checked;
  state.root?.traverse((o) => { for (const m of [].concat(o.material ?? [])) m.wireframe = on; });
}
$('wireframe').addEventListener('change', () => { applyWireframe(); renderNow(); });
$('frame-model').addEventListener('click', () => frameModel());

// Camera presets: the head faces +Z; three-quarter and profile turn the camera towards +X.
const VIEWS = { front: 0, 'three-quarter': 35, profile: 90 };
function setView(name) {
  if (!(name in VIEWS)) throw new Error(`no view "${name}"`);
  frameModel({ yaw: VIEWS[name] });
  renderNow();
}
for (const b of document.querySelectorAll('[data-view]')) b.addEventListener('click', () => setView(b.dataset.view));

// Screenshot: the canvas as drawn, as a PNG download named after the file.
function screenshotUrl() {
  renderNow();
  return canvas.toDataURL('image/png');
}
$('screenshot').addEventListener('click', () => {
  const a = document.createElement('a');
  a.href = screenshotUrl();
  a.download = `${(state.fileName ?? 'morphkit').replace(/\.(glb|gltf)$/i, '')}.png`;
  a.click();
});

// Space plays or pauses the clip (not while typing in a box).
document.addEventListener('keydown', (e) => {
  if (e.code !== 'Space' && e.key !== ' ') return;
  const t = e.target;
  if (t instanceof HTMLInputElement && t.type !== 'range' && t.type !== 'checkbox') return;
  if (t instanceof HTMLSelectElement || t instanceof HTMLTextAreaElement || t instanceof HTMLButtonElement) return;
  if (state.current < 0) return;
  e.preventDefault();
  if (state.playing) pause(); else play();
});

// The model's bounding box projected to the canvas: [x0, y0, x1, y1] in 0..1, y down.
function screenBounds() {
  if (!state.root) return null;
  const box = new THREE.Box3().setFromObject(state.root);
  if (box.isEmpty()) return null;
  let x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  for (let c = 0; c < 8; c++) {
    const p = new THREE.Vector3(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z);
    p.project(camera);
    const x = (p.x + 1) / 2, y = (1 - p.y) / 2;
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  return [Math.max(0, x0), Math.max(0, y0), Math.min(1, x1), Math.min(1, y1)];
}

function renderNow() {
  resize();
  renderer.render(scene, camera);
}

// The clip's clock is wall time: each frame advances it by the time since the last frame (times
// the speed), however long that was, so a slow frame skips frames instead of slowing the clip
// (with a cap of 0.1 s per step, 20 s of wall time at 4 frames/s advanced a clip only 8 s).
// A hidden tab draws no frames; on its return the clip is where wall time puts it.
function tick(timestamp) {
  timer.update(timestamp);
  let dt = timer.getDelta();
  // The first step after Play counts from the click, not from the frame before it.
  if (state.playFrom !== null) { dt = Math.max(0, Math.min(dt, (timestamp - state.playFrom) / 1000)); state.playFrom = null; }
  state.frameCount++;
  if (state.layersPlaying && state.mixer) {
    state.mixer.update(dt);
    state.layerTime = Math.max(0, ...[...state.layers.keys()].map((i) => state.clips[i].action?.time ?? 0));
    $('layers-time').value = String(state.layerTime);
    $('layers-time-label').textContent = `${state.layerTime.toFixed(3)} s`;
    syncSliders();
  }
  if (state.playing && state.mixer) {
    state.mixer.update(dt);
    const c = state.clips[state.current];
    const t = c.action?.time ?? 0;
    const frame = Math.round(t * c.fps);
    $('scrub').value = String(frame);
    updateFrameLabel(frame);
    syncSliders();
    if (c.action && c.action.paused) { state.playing = false; $('play').textContent = 'Play'; } // LoopOnce ended
  }
  controls.update();
  renderNow();
}
if (!renderMode) renderer.setAnimationLoop(tick);
window.addEventListener('resize', () => { resize(); if (renderMode) renderNow(); });

// ---------------------------------------------------------------------------------------------
// Inputs: file picker, drag and drop, ?src=URL

$('file').addEventListener('change', () => {
  if ($('file').files.length) loadFiles($('file').files);
});
let dragDepth = 0;
document.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth++; $('drop-hint').hidden = false; });
document.addEventListener('dragleave', () => { if (--dragDepth <= 0) { dragDepth = 0; $('drop-hint').hidden = true; } });
document.addEventListener('dragover', (e) => { e.preventDefault(); if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy'; });
document.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop-hint').hidden = true;
  const files = e.dataTransfer?.files;
  if (files?.length) loadFiles(files);
  else showError('the drop held no file');
});

// ---------------------------------------------------------------------------------------------
// Hook for tests and the picture renderer (tools/viewer/render.mjs).

window.morphkitViewer = {
  get ready() { return state.status === 'loaded'; },
  get status() { return state.status; },
  get loadCount() { return state.loadCount; },
  get lastError() { return state.lastError; },
  get fileName() { return state.fileName; },
  get targetNames() { return [...state.targetNames]; },
  get clips() {
    return state.clips.map((c) => ({ name: c.name, fps: c.fps, frames: c.frames, duration: c.clip.duration,
                                     interpolation: c.interpolation, curve: c.curve }));
  },
  sliderNames: () => [...document.querySelectorAll('#sliders input[type=range]')].map((i) => i.dataset.target),
  setWeight,
  reset: resetWeights,
  play,
  pause,
  seek,
  // Layered mode (docs/viewer.md, "Layers").
  setLayer,
  seekLayers,
  playLayers,
  get layers() { return [...state.layers].map(([i, weight]) => ({ name: state.clips[i].name, weight })); },
  get layersPlaying() { return state.layersPlaying; },
  get clipTargets() { return structuredClone(state.clipTargets); },
  overlaps: () => overlaps(state.clipTargets, layerNames()),
  get overlapText() { return $('overlap').textContent; },
  // Largest difference between the first morph mesh's influences and any other's (a multi-primitive
  // mesh's primitives must agree).
  primitiveSpread() {
    const [first, ...rest] = state.morphMeshes;
    let d = 0;
    for (const m of rest)
      for (let k = 0; k < Math.min(m.morphTargetInfluences.length, first.morphTargetInfluences.length); k++)
        d = Math.max(d, Math.abs(m.morphTargetInfluences[k] - first.morphTargetInfluences[k]));
    return d;
  },
  // The first morph mesh's morphTargetInfluences, in its index order.
  influences: () => Array.from(state.morphMeshes[0]?.morphTargetInfluences ?? []),
  namedInfluences,
  loadUrl,
  loadFile,
  loadFiles,
  setView,
  views: Object.keys(VIEWS),
  screenshotUrl,
  get playing() { return state.playing; },
  // The selected clip's time in seconds (the layers' time in layered mode), frames drawn so far,
  // the Babylon.js link's target, each material's alpha state (materialStates) and the background.
  get clipTime() {
    if (state.layers.size) return state.layerTime;
    return state.clips[state.current]?.action?.time ?? 0;
  },
  get frameCount() { return state.frameCount; },
  get babylonHref() { return $('babylon-link').getAttribute('aria-disabled') === 'true' ? null : $('babylon-link').href; },
  materials: materialStates,
  setBackground(color) { scene.background = new THREE.Color(color); renderNow(); },
  cameraPosition: () => camera.position.toArray(),
  cameraTarget: () => controls.target.toArray(),
  // Per material with a base-colour map: what three made of it (a KTX2 file: a CompressedTexture).
  materialMaps() {
    const out = [];
    state.root?.traverse((o) => {
      for (const m of [].concat(o.material ?? []))
        if (m.map) out.push({ material: m.name, compressed: !!m.map.isCompressedTexture,
                              width: m.map.image?.width ?? 0, height: m.map.image?.height ?? 0 });
    });
    return out;
  },
  setWireframe(on) { $('wireframe').checked = !!on; applyWireframe(); renderNow(); },
  frameModel,
  screenBounds,
  renderNow,
  canvas,
};

if (params.get('src')) loadUrl(params.get('src'));
else renderNow();
