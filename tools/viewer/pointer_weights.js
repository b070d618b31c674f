// Per-target morph weight clips for three.js: a GLTFLoader plugin that plays KHR_animation_pointer
// channels on `/nodes/{n}/weights/{k}` (one float, the glTF object model's morph weight k of node n)
// and on `/nodes/{n}/weights` (the whole array, as a `weights` channel). three.js 0.187's loader
// skips pointer channels, and @needle-tools/three-animation-pointer 1.0.7 maps only the whole array
// (on a multi-primitive mesh only for SkinnedMesh children): docs/pointer.md, measured in
// tests/e2e/pointer.test.mjs. Copy this one file next to your code; it needs only 'three'.
//
//   import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
//   import { PointerWeightsPlugin } from './pointer_weights.js';
//   const loader = new GLTFLoader();
//   loader.register((parser) => new PointerWeightsPlugin(parser));
//   // optional, for pointers to other properties (materials, lights, ...):
//   // loader.register((parser) => new GLTFAnimationPointerExtension(parser));
//
// Each weight channel becomes a NumberKeyframeTrack `<mesh>.morphTargetInfluences[k]` (or
// `<mesh>.morphTargetInfluences`) on every primitive mesh of the node, with STEP, LINEAR or
// CUBICSPLINE as GLTFLoader makes its own weights tracks (its cubic-spline interpolant), so clips
// layer in an AnimationMixer: each action drives only the targets its clip owns. Every other channel
// of the animation is left to the next loader in line (the needle plugin if registered, else
// GLTFLoader itself), and its tracks join the same clip.
import { AnimationClip, InterpolateDiscrete, InterpolateLinear, NumberKeyframeTrack } from 'three';

const NAME = 'KHR_animation_pointer_weights';
const WEIGHT_POINTER = /^\/nodes\/(0|[1-9]\d*)\/weights(?:\/(0|[1-9]\d*))?$/;
const INTERPOLATION = { STEP: InterpolateDiscrete, LINEAR: InterpolateLinear, CUBICSPLINE: InterpolateLinear };

// { node, index } for a weight pointer channel (index undefined for the whole array), else null.
export function weightPointerOf(channel) {
  const t = channel.target ?? {};
  const pointer = t.path === 'pointer' ? t.extensions?.KHR_animation_pointer?.pointer : undefined;
  const m = typeof pointer === 'string' ? WEIGHT_POINTER.exec(pointer) : null;
  return m ? { node: Number(m[1]), index: m[2] === undefined ? undefined : Number(m[2]) } : null;
}

export class PointerWeightsPlugin {
  constructor(parser) {
    this.name = NAME;
    this.parser = parser;
  }

  // GLTFLoader asks its plugins for an animation in registration order, and the first answer wins;
  // the needle plugin answers for every animation, so this plugin must ask first whatever order the
  // page registered them in.
  beforeRoot() {
    const plugins = this.parser.plugins;
    const others = Object.entries(plugins).filter(([name]) => name !== NAME);
    for (const [name] of others) delete plugins[name];
    plugins[NAME] = this;
    for (const [name, plugin] of others) plugins[name] = plugin;
    return null;
  }

  loadAnimation(index) {
    const json = this.parser.json;
    const def = json.animations[index];
    const mine = def.channels.filter((c) => weightPointerOf(c) && def.samplers[c.sampler]);
    if (mine.length === 0) return null;
    // The other channels, loaded by the next handler on a copy of the animation without ours (each
    // handler reads json.animations[index] before its first await, so the swap is only seen there).
    const rest = { ...def, channels: def.channels.filter((c) => !mine.includes(c)) };
    json.animations[index] = rest;
    let others;
    try {
      others = this._nextLoadAnimation(index);
    } finally {
      json.animations[index] = def;
    }
    return Promise.all([others, ...mine.map((c) => this._tracks(def, c))]).then(([clip, ...tracks]) => {
      const out = clip ?? new AnimationClip(def.name ? def.name : `animation_${index}`, undefined, []);
      out.tracks.push(...tracks.flat());
      out.resetDuration();
      return out;
    });
  }

  _nextLoadAnimation(index) {
    const plugins = Object.values(this.parser.plugins);
    for (const plugin of plugins.slice(plugins.indexOf(this) + 1)) {
      const result = plugin.loadAnimation && plugin.loadAnimation(index);
      if (result) return result;
    }
    return this.parser.loadAnimation(index);
  }

  // One track per primitive mesh of the node that has morph targets (a multi-primitive mesh loads as a
  // Group of Meshes, as GLTFLoader's own weights tracks assume).
  async _tracks(def, channel) {
    const { node: nodeIndex, index } = weightPointerOf(channel);
    const sampler = def.samplers[channel.sampler];
    const [node, input, output] = await Promise.all([
      this.parser.getDependency('node', nodeIndex),
      this.parser.getDependency('accessor', sampler.input),
      this.parser.getDependency('accessor', sampler.output),
    ]);
    const meshes = [node, ...(node.isGroup ? node.children : [])].filter((o) => o.morphTargetInfluences);
    const mode = sampler.interpolation ?? 'LINEAR';
    const values = this.parser._getArrayFromAccessor(output);  // normalized integers to floats, as GLTFLoader does
    return meshes.filter((m) => index === undefined || index < m.morphTargetInfluences.length).map((mesh) => {
      // By index, not name: PropertyBinding reads "[k]" as a target name first, so a target named
      // with another target's index would be taken for that one (a warning names it).
      const name = mesh.name ? mesh.name : mesh.uuid;
      const dict = mesh.morphTargetDictionary ?? {};
      if (index !== undefined && dict[String(index)] !== undefined && dict[String(index)] !== index)
        console.warn(`THREE.${NAME}: ${name}: target ${index} is bound by name to target ${dict[String(index)]}, named "${index}"`);
      const property = index === undefined ? 'morphTargetInfluences' : `morphTargetInfluences[${index}]`;
      const track = new NumberKeyframeTrack(`${name}.${property}`, input.array, values, INTERPOLATION[mode]);
      if (mode === 'CUBICSPLINE') this.parser._createCubicSplineTrackInterpolant(track);
      return track;
    });
  }
}
