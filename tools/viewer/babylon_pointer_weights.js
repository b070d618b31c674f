// Per-target morph weight clips for Babylon.js: makes Babylon's own KHR_animation_pointer loader
// play channels on `/nodes/{n}/weights/{k}` (one float, morph weight k of node n in the glTF object
// model). Babylon.js 9.33.1 resolves such a pointer to the node's morph weights but has no animation
// "interpolation" for it, so it skips each one ("Invalid pointer (/nodes/0/weights/3) skipped"):
// docs/pointer.md, measured in tests/e2e/pointer.test.mjs. Copy this one file next to your code and
// call registerPointerWeights() once, before loading:
//
//   import '@babylonjs/loaders/glTF/index.js';
//   import { registerPointerWeights } from './babylon_pointer_weights.js';
//   registerPointerWeights();
//
// Each channel becomes one FLOAT animation of `influence` on morph target k of every primitive of
// the node's mesh (as Babylon's own `weights` channels do), STEP, LINEAR and CUBICSPLINE keys built
// by Babylon's loader, so animation groups layer: each drives only the targets its clip owns.
//
// Why not only SetInterpolationForKey("/nodes/{}/weights/{}", ...): an interpolation is one shared
// list for every k, and its buildAnimations(node, name, fps, keys) is given the node but not k.
// So the pointer's converter (GLTFPathToObjectConverter, exported by @babylonjs/loaders) is wrapped:
// for such a pointer with no interpolation of Babylon's own it returns one that knows k. A Babylon
// that learns these pointers keeps its own (the wrapper steps aside).
import { Animation } from '@babylonjs/core/Animations/animation.js';
import { GLTFPathToObjectConverter } from '@babylonjs/loaders/glTF/2.0/Extensions/gltfPathToObjectConverter.js';
import { AnimationPropertyInfo } from '@babylonjs/loaders/glTF/2.0/glTFLoaderAnimation.js';

const WEIGHT_POINTER = /^\/nodes\/(0|[1-9]\d*)\/weights\/(0|[1-9]\d*)$/;

// One SCALAR output per key (three per key for CUBICSPLINE: Babylon's loader reads them by stride).
class TargetWeightPropertyInfo extends AnimationPropertyInfo {
  constructor(index) {
    super(Animation.ANIMATIONTYPE_FLOAT, 'influence', (_node, source, offset, scale) => source[offset] * scale, () => 1);
    this.index = index;
  }

  // `node` is the loader's glTF node; its primitives are the Babylon meshes, each with a morph target
  // manager of its own (the same fields Babylon's WeightAnimationPropertyInfo reads).
  buildAnimations(node, name, fps, keys) {
    const out = [];
    for (const mesh of node._primitiveBabylonMeshes ?? []) {
      const target = mesh.morphTargetManager?.getTarget(this.index);
      if (!target) continue;
      const animation = this._buildAnimation(name, fps, keys.map((k) => ({ ...k })));
      target.animations.push(animation);
      out.push({ babylonAnimatable: target, babylonAnimation: animation });
    }
    return out;
  }
}

let registered = false;
export function registerPointerWeights() {
  if (registered) return;
  registered = true;
  const convert = GLTFPathToObjectConverter.prototype.convert;
  GLTFPathToObjectConverter.prototype.convert = function convertWithTargetWeights(path) {
    const result = convert.call(this, path);
    const m = WEIGHT_POINTER.exec(path);
    if (!m || result.info?.interpolation) return result;
    return { object: result.object, info: { ...result.info, interpolation: [new TargetWeightPropertyInfo(Number(m[2]))] } };
  };
}
