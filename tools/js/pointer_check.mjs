// KHR_animation_pointer checks the pinned glTF-Validator (2.0.0-dev.3.10) does not make (docs/pointer.md).
// The validator checks only that a pointer channel's target has no "node" and has "path": "pointer"
// (KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE / _PATH); it neither resolves the pointer nor
// checks the sampler against what it points at. For morph weights (the object model's
// /nodes/{n}/weights and /nodes/{n}/weights/{k}) this checks, as errors:
//   POINTER_SYNTAX            the pointer is a JSON pointer string (RFC 6901: '/' tokens, '~' only as ~0 ~1)
//   POINTER_NODE              node n exists and has a mesh
//   POINTER_TARGET_INDEX      k is a plain index below the mesh's morph target count
//   POINTER_OUTPUT_TYPE       the sampler's output is SCALAR float (the object model's weights are float)
//   POINTER_OUTPUT_COUNT      the output holds one value per key (three with CUBICSPLINE), or one per
//                             key and target for the whole array
//   POINTER_DUPLICATE_TARGET  no target (and no node's whole array) is animated twice in one animation
//   POINTER_ARRAY_AND_ELEMENT no node's weights are animated whole (a weights channel, or a pointer to the
//                             array) and by element in one animation
// Pointers to other properties are left to the engines: counted in the report, not checked.
import { parseGlb } from '../viewer/glb.mjs';

const GLB_MAGIC = 0x46546c67;

export const POINTER_CHECKS = ['POINTER_SYNTAX', 'POINTER_NODE', 'POINTER_TARGET_INDEX', 'POINTER_OUTPUT_TYPE',
  'POINTER_OUTPUT_COUNT', 'POINTER_DUPLICATE_TARGET', 'POINTER_ARRAY_AND_ELEMENT'];

function jsonOf(bytes) {
  const b = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  try {
    if (b.length >= 12 && b.readUInt32LE(0) === GLB_MAGIC) return parseGlb(b).json;
    return JSON.parse(b.toString('utf8'));
  } catch {
    return null;
  }
}

const isIndex = (s) => /^(0|[1-9][0-9]{0,8})$/.test(s);
const validSyntax = (p) => typeof p === 'string' && (p === '' || (p.startsWith('/') && !/~[^01]|~$/.test(p)));

// { node, target|null } for a weights pointer, 'bad' for /nodes/../weights.. with bad indices, null otherwise.
function weightPointer(p) {
  const m = /^\/nodes\/([^/]*)\/weights(?:\/([^/]*))?$/.exec(p);
  if (!m) return null;
  if (!isIndex(m[1]) || (m[2] !== undefined && !isIndex(m[2]))) return 'bad';
  return { node: Number(m[1]), target: m[2] === undefined ? null : Number(m[2]) };
}

// { messages, channels, weightChannels, otherPointers } or null when the file has no pointer channel.
export function checkPointers(bytes) {
  const json = jsonOf(bytes);
  if (!json || !Array.isArray(json.animations)) return null;
  const nodes = Array.isArray(json.nodes) ? json.nodes : [];
  const meshes = Array.isArray(json.meshes) ? json.meshes : [];
  const accessors = Array.isArray(json.accessors) ? json.accessors : [];
  const messages = [];
  let channels = 0, weightChannels = 0;
  const otherPointers = [];
  const error = (code, pointer, message) => messages.push({ code, message, severity: 0, pointer });
  json.animations.forEach((anim, a) => {
    const whole = new Map(), element = new Map();
    (anim?.channels ?? []).forEach((ch, c) => {
      const target = ch?.target ?? {};
      const at = `/animations/${a}/channels/${c}/target`;
      let wp = null, where = at;
      if (target.path === 'weights' && Number.isInteger(target.node)) {
        wp = { node: target.node, target: null };
      } else if (target.path === 'pointer') {
        channels++;
        where = `${at}/extensions/KHR_animation_pointer/pointer`;
        const p = target.extensions?.KHR_animation_pointer?.pointer;
        if (!validSyntax(p)) return error('POINTER_SYNTAX', where, `${JSON.stringify(p)} is not a JSON pointer`);
        wp = weightPointer(p);
        if (wp === 'bad') return error('POINTER_SYNTAX', where, `"${p}": node and target indices are plain whole numbers`);
        if (!wp) return otherPointers.push(p);
        weightChannels++;
        const node = nodes[wp.node];
        if (!node) return error('POINTER_NODE', where, `"${p}": node ${wp.node} does not exist (${nodes.length} nodes)`);
        const mesh = meshes[node.mesh];
        if (!mesh) return error('POINTER_NODE', where, `"${p}": node ${wp.node} has no mesh, so no morph weights`);
        const count = mesh.primitives?.[0]?.targets?.length ?? 0;
        if (wp.target !== null && wp.target >= count)
          return error('POINTER_TARGET_INDEX', where, `"${p}": target ${wp.target} does not exist (mesh ${node.mesh} has ${count} targets)`);
        const sampler = anim.samplers?.[ch.sampler];
        const out = accessors[sampler?.output], input = accessors[sampler?.input];
        if (!out || out.type !== 'SCALAR' || out.componentType !== 5126)
          return error('POINTER_OUTPUT_TYPE', `/animations/${a}/samplers/${ch.sampler}/output`,
            `"${p}": the output must be a SCALAR float accessor (is ${out ? `${out.type} ${out.componentType}` : 'missing'})`);
        const per = (sampler.interpolation === 'CUBICSPLINE' ? 3 : 1) * (wp.target === null ? count : 1);
        if (input && out.count !== input.count * per)
          return error('POINTER_OUTPUT_COUNT', `/animations/${a}/samplers/${ch.sampler}/output`,
            `"${p}": ${out.count} values for ${input.count} keys, expected ${input.count * per}`);
      } else {
        return;
      }
      if (wp.target === null) {
        if (whole.has(wp.node))
          return error('POINTER_DUPLICATE_TARGET', where, `node ${wp.node}'s weights are animated twice (also ${whole.get(wp.node)})`);
        whole.set(wp.node, where);
        return;
      }
      const key = `${wp.node}/${wp.target}`;
      if (element.has(key))
        return error('POINTER_DUPLICATE_TARGET', where, `target ${wp.target} of node ${wp.node} is animated twice (also ${element.get(key)})`);
      element.set(key, where);
    });
    for (const [key, where] of element) {
      const node = Number(key.split('/')[0]);
      if (whole.has(node))
        error('POINTER_ARRAY_AND_ELEMENT', where,
          `node ${node}'s weights are animated whole (${whole.get(node)}) and by element in one animation`);
    }
  });
  if (channels === 0) return null;
  return { messages, channels, weightChannels, otherPointers };
}
