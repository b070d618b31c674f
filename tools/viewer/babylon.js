// Loads ?src=URL with Babylon.js and reports what it sees: morph target names per mesh and the
// animation group names, and per target the largest world-space displacement it makes (metres for a
// file in metres, quantized or not: Babylon applies the node transform). window.babylonResult =
// { status: 'loaded'|'error', targetNames, meshes, animationNames, displacements, error };
// window.babylonSample(times) plays the clips (below). Per-target pointer clips
// (/nodes/{n}/weights/{k}) play through babylon_pointer_weights.js unless ?shims=0 (Babylon alone);
// the Layers panel plays several clips at once, each at its own weight (docs/viewer.md).
import { Engine } from '@babylonjs/core/Engines/engine.js';
import { Scene } from '@babylonjs/core/scene.js';
import { ArcRotateCamera } from '@babylonjs/core/Cameras/arcRotateCamera.js';
import { HemisphericLight } from '@babylonjs/core/Lights/hemisphericLight.js';
import { Vector3 } from '@babylonjs/core/Maths/math.vector.js';
import { Color4 } from '@babylonjs/core/Maths/math.color.js';
import { LoadAssetContainerAsync } from '@babylonjs/core/Loading/sceneLoader.js';
import '@babylonjs/loaders/glTF/index.js'; // registers the glTF/GLB loader plugin
import { MeshoptCompression } from '@babylonjs/core/Meshes/Compression/meshoptCompression.js';
import { DracoDecoder } from '@babylonjs/core/Meshes/Compression/dracoDecoder.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

// Decoders from the pinned node_modules instead of Babylon's CDN (no network here, and the same
// versions as the three.js viewer): meshoptimizer's reference decoder and Google's Draco glTF build,
// both as vendored by three.js.
window.MeshoptDecoder = MeshoptDecoder;
MeshoptCompression.Configuration.decoder.url = new URL('meshopt_global.js', import.meta.url).href;
const draco = new URL('/node_modules/three/examples/jsm/libs/draco/gltf/', location.href).href;
DracoDecoder.DefaultConfiguration = {
  wasmUrl: `${draco}draco_wasm_wrapper.js`,
  wasmBinaryUrl: `${draco}draco_decoder.wasm`,
  fallbackUrl: `${draco}draco_decoder.js`,
};

// KTX2/Basis textures (KHR_texture_basisu): Babylon's decoder module is replaced by a local one
// (babylon_ktx2.js) built on the Basis transcoder three.js vendors; nothing comes from a CDN.
import './babylon_ktx2.js';
import { registerPointerWeights } from './babylon_pointer_weights.js';
import { overlaps, overlapText, layerControls } from './layers.js';

const params = new URLSearchParams(location.search);
const shims = params.get('shims') !== '0';
if (shims) registerPointerWeights();

// The link back to the three.js viewer, on the same file (a blob: URL from a drop there works
// while the page that made it is open).
const threeLink = document.getElementById('three-link');
if (params.get('src')) threeLink.href = `index.html?${new URLSearchParams({ src: params.get('src') })}`;

const out = document.getElementById('out');
const canvas = document.getElementById('canvas');
window.babylonResult = { status: 'loading' };

async function main() {
  const src = params.get('src');
  if (!src) throw new Error('no ?src=URL given');
  const engine = new Engine(canvas, true, { preserveDrawingBuffer: true });
  const scene = new Scene(engine);
  const camera = new ArcRotateCamera('camera', Math.PI / 2, Math.PI / 2, 1, Vector3.Zero(), scene);
  camera.attachControl(canvas, true);
  new HemisphericLight('light', new Vector3(0, 1, 1), scene);
  const res = await fetch(src);
  if (!res.ok) throw new Error(`HTTP ${res.status} for ${src}`);
  const bytes = new Uint8Array(await res.arrayBuffer());
  // The file type from its name: ?name= (a blob: URL from the three.js page's drop has none), else the URL.
  const ext = /\.gltf$/i.test(params.get('name') ?? new URL(src, location.href).pathname) ? '.gltf' : '.glb';
  const container = await LoadAssetContainerAsync(bytes, scene, { pluginExtension: ext });
  container.addAllToScene();
  const meshes = [];
  const displacements = {};
  for (const m of scene.meshes) {
    const mtm = m.morphTargetManager;
    if (!mtm) continue;
    const names = [];
    m.computeWorldMatrix(true);
    const world = m.getWorldMatrix();
    const base = m.getVerticesData('position');
    const at = (arr, i) => Vector3.TransformCoordinates(new Vector3(arr[3 * i], arr[3 * i + 1], arr[3 * i + 2]), world);
    for (let i = 0; i < mtm.numTargets; i++) {
      const t = mtm.getTarget(i);
      names.push(t.name);
      const moved = t.getPositions();  // Babylon keeps absolute target positions (base + delta)
      let d = displacements[t.name] ?? 0;
      for (let v = 0; base && moved && v < base.length / 3; v++) d = Math.max(d, at(moved, v).subtract(at(base, v)).length());
      displacements[t.name] = d;
    }
    meshes.push({ name: m.name, targetNames: names });
  }
  const animationNames = scene.animationGroups.map((g) => g.name);
  for (const g of scene.animationGroups) g.stop();
  // Frame the model from the front (glTF +Z is Babylon's -Z) and draw, so a broken render path shows too.
  const { min, max } = scene.meshes.filter((m) => m.getTotalVertices() > 0).reduce((acc, m) => {
    m.computeWorldMatrix(true);
    const b = m.getBoundingInfo().boundingBox;
    return { min: Vector3.Minimize(acc.min, b.minimumWorld), max: Vector3.Maximize(acc.max, b.maximumWorld) };
  }, { min: new Vector3(Infinity, Infinity, Infinity), max: new Vector3(-Infinity, -Infinity, -Infinity) });
  if (Number.isFinite(min.x)) {
    camera.setTarget(min.add(max).scale(0.5));
    camera.radius = max.subtract(min).length() * 1.6;
    camera.minZ = camera.radius / 100;
  }
  await scene.whenReadyAsync();
  scene.render();
  engine.runRenderLoop(() => scene.render());
  // For tests (tests/e2e/viewer.test.mjs): each animation group played alone, every target's
  // influence read at `times[group]` (seconds), as { group: { target: [influence per time] } }.
  window.babylonSample = (times) => {
    const mtm = scene.meshes.find((m) => m.morphTargetManager)?.morphTargetManager;
    const out = {};
    for (const g of scene.animationGroups) {
      if (!mtm || !times[g.name]) continue;
      for (const o of scene.animationGroups) o.stop();
      const fps = g.targetedAnimations[0]?.animation.framePerSecond ?? 60;  // the loader keys frames at this rate
      g.start(false, 1, g.from, g.to);
      g.pause();
      const rows = {};
      for (let i = 0; i < mtm.numTargets; i++) rows[mtm.getTarget(i).name] = [];
      for (const t of times[g.name]) {
        g.goToFrame(Math.min(g.to, t * fps));
        for (let i = 0; i < mtm.numTargets; i++) rows[mtm.getTarget(i).name].push(mtm.getTarget(i).influence);
      }
      g.stop();
      out[g.name] = rows;
    }
    return out;
  };
  // For tests: a target's influence on every morphed mesh, then one frame drawn.
  window.babylonSetWeight = (name, w) => {
    for (const g of scene.animationGroups) g.stop();
    let found = false;
    for (const m of scene.meshes) {
      const mtm = m.morphTargetManager;
      for (let i = 0; mtm && i < mtm.numTargets; i++)
        if (mtm.getTarget(i).name === name) { mtm.getTarget(i).influence = w; found = true; }
    }
    if (!found) throw new Error(`no target "${name}"`);
    scene.render();
  };
  // For tests: per material with a base-colour texture, what Babylon made of it (a KTX2 file is
  // decoded by babylon_ktx2.js), and a way to draw without those textures, so a test can see that
  // the texture reaches the pixels.
  const albedoOf = (m) => m.albedoTexture ?? m.diffuseTexture ?? null;
  window.babylonMaterialMaps = () => scene.materials.filter(albedoOf).map((m) => {
    const t = albedoOf(m);
    return { material: m.name, ready: t.isReady(), ktx2: t.getInternalTexture()?._extension === '.ktx2' };
  });
  window.babylonDropTextures = async () => {
    for (const m of scene.materials) { if ('albedoTexture' in m) m.albedoTexture = null; if ('diffuseTexture' in m) m.diffuseTexture = null; }
    await scene.whenReadyAsync();  // the materials' shaders are rebuilt without the sampler
    scene.render();
  };
  // For tests: each material's alpha as Babylon made it from the file (alpha from baseColorFactor,
  // transparencyMode 0 opaque, 1 alpha test, 2 blend), and the background colour behind the model.
  window.babylonMaterials = () => scene.materials.filter((m) => m.name !== 'default material' || m.getBindedMeshes().length)
    .map((m) => ({ name: m.name, alpha: m.alpha, transparencyMode: m.transparencyMode ?? null,
                   alphaCutOff: m.alphaCutOff ?? null, blend: m.needAlphaBlending(), test: m.needAlphaTesting() }));
  window.babylonSetBackground = (hex) => {
    scene.clearColor = Color4.FromHexString(`${hex}ff`);
    scene.render();
  };
  buildLayers(scene);
  window.babylonResult = {
    status: 'loaded',
    pointerWeights: shims,
    targetNames: meshes[0]?.targetNames ?? [],
    meshes,
    animationNames,
    displacements,
    engine: `Babylon.js ${Engine.Version}`,
  };
}

main().catch((e) => {
  window.babylonResult = { status: 'error', error: e?.message ?? String(e) };
}).finally(() => {
  out.textContent = JSON.stringify(window.babylonResult, null, 2);
});

// ---------------------------------------------------------------------------------------------
// Layers: several animation groups at once, each with its own weight (AnimationGroup.weight; Babylon
// blends the groups that drive one influence by weight), and the overlaps between them.

const $ = (id) => document.getElementById(id);
const layerState = { on: new Map(), playing: false };  // group name -> weight, for groups switched on

function buildLayers(scene) {
  const groups = scene.animationGroups;
  // The targets each group drives, as Babylon bound it: the names of the morph targets it animates.
  const clipTargets = Object.fromEntries(groups.map((g) => [g.name, [...new Set(g.targetedAnimations
    .filter((ta) => ta.animation.targetProperty === 'influence').map((ta) => ta.target.name))]]));
  const fpsOf = (g) => g.targetedAnimations[0]?.animation.framePerSecond ?? 60;
  const duration = Math.max(0, ...groups.map((g) => g.to / fpsOf(g)));
  const managers = scene.meshes.map((m) => m.morphTargetManager).filter(Boolean);
  const named = () => {
    const out = {};
    const mtm = managers[0];
    for (let i = 0; mtm && i < mtm.numTargets; i++) out[mtm.getTarget(i).name] = mtm.getTarget(i).influence;
    return out;
  };
  // Largest difference between the first mesh's influences and any other primitive's.
  const spread = () => {
    let d = 0;
    for (const m of managers)
      for (let i = 0; i < Math.min(m.numTargets, managers[0].numTargets); i++)
        d = Math.max(d, Math.abs(m.getTarget(i).influence - managers[0].getTarget(i).influence));
    return d;
  };
  const onNames = () => groups.map((g) => g.name).filter((n) => layerState.on.has(n));
  const showOverlap = () => { $('overlap').textContent = overlapText(clipTargets, onNames()); };

  function apply() {
    for (const g of groups) {
      if (!layerState.on.has(g.name)) { g.stop(); continue; }
      if (!g.isStarted) { g.start(true, 1, g.from, g.to); if (!layerState.playing) g.pause(); }
      g.weight = layerState.on.get(g.name);
    }
    showOverlap();
  }
  function set(name, on, weight) {
    const g = groups.find((x) => x.name === name);
    if (!g) throw new Error(`no animation group "${name}"`);
    const w = weight ?? layerState.on.get(name) ?? 1;
    if (on) layerState.on.set(name, w); else layerState.on.delete(name);
    const row = document.querySelector(`[data-layer="${CSS.escape(name)}"]`);
    if (row) { row.querySelector('input[type=checkbox]').checked = !!on; row.querySelector('input[type=range]').value = String(w); }
    apply();
  }
  // Every switched-on group at t seconds (each held at its last frame after its end), one frame drawn.
  function seek(t) {
    layerState.playing = false;
    $('layers-play').textContent = 'Play';
    for (const g of groups) if (layerState.on.has(g.name)) { g.pause(); g.goToFrame(Math.min(g.to, t * fpsOf(g)), true); }
    scene.render();
    $('layers-time').value = String(t);
    $('layers-time-label').textContent = `${t.toFixed(3)} s`;
    return named();
  }
  function play() {
    layerState.playing = !layerState.playing;
    for (const g of groups) if (layerState.on.has(g.name)) { if (layerState.playing) g.play(true); else g.pause(); }
    $('layers-play').textContent = layerState.playing ? 'Pause' : 'Play';
  }

  const box = $('layer-rows');
  box.replaceChildren();
  for (const g of groups) box.append(layerControls(g.name, (on, w) => set(g.name, on, w)).row);
  $('layers-time').max = String(duration);
  $('layers-time').addEventListener('input', () => seek(Number($('layers-time').value)));
  $('layers-play').addEventListener('click', play);
  $('layers').hidden = groups.length === 0;
  showOverlap();
  window.babylonLayers = {
    clipTargets,
    // The layers' time in seconds: the furthest switched-on group's frame over its frame rate.
    get time() {
      return Math.max(0, ...groups.filter((g) => layerState.on.has(g.name))
        .map((g) => (g.animatables[0]?.masterFrame ?? g.from) / fpsOf(g)));
    },
    get playing() { return layerState.playing; },
    set,
    seek,
    play,
    overlaps: () => overlaps(clipTargets, onNames()),
    get overlapText() { return $('overlap').textContent; },
    // Each time in `times` (seconds): every target's influence, and how far the primitives are apart.
    sample(times) {
      const rows = {};
      let apart = 0;
      for (const t of times) {
        for (const [n, w] of Object.entries(seek(t))) (rows[n] ??= []).push(w);
        apart = Math.max(apart, spread());
      }
      return { rows, spread: apart };
    },
  };
}
