#!/usr/bin/env node
// Base and morphed (weight 1) positions of every primitive of mesh 0 as three.js's GLTFLoader decodes
// them (in Node, GLB only, meshopt via three's MeshoptDecoder), in world units: the loader's own
// handling of KHR_mesh_quantization (normalized or not, BYTE/SHORT morph attributes) and
// morphTargetsRelative, with the node's world matrix applied. Same shape as glbdecode.mjs's
// decodePositions, so the two can be compared.
//   node tools/bench/three_positions.mjs FILE.glb   (prints a summary)
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Texture, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

export async function threePositions(file) {
  const b = readFileSync(file);
  const loader = new GLTFLoader();
  loader.setMeshoptDecoder(MeshoptDecoder);
  loader.register((parser) => {
    parser.loadImageSource = () => Promise.resolve(new Texture());  // no DOM: images are irrelevant here
    return { name: 'morphkit_positions' };
  });
  const gltf = await loader.parseAsync(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength), '');
  gltf.scene.updateMatrixWorld(true);
  const meshes = [];
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  const v = new Vector3();
  const primitives = meshes.map((mesh) => {
    const g = mesh.geometry, pos = g.attributes.position, n = pos.count;
    const world = (get) => {
      const out = new Float64Array(n * 3);
      for (let i = 0; i < n; i++) {
        get(i, v);
        v.applyMatrix4(mesh.matrixWorld);
        out[3 * i] = v.x; out[3 * i + 1] = v.y; out[3 * i + 2] = v.z;
      }
      return out;
    };
    const base = world((i, o) => o.fromBufferAttribute(pos, i));
    const morphed = (g.morphAttributes.position || []).map((d) => world((i, o) => {
      o.fromBufferAttribute(pos, i);
      const m = new Vector3().fromBufferAttribute(d, i);
      return g.morphTargetsRelative ? o.add(m) : o.copy(m);
    }));
    return { base, morphed };
  });
  return { primitives };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const r = await threePositions(process.argv[2]);
  console.log(`${r.primitives.length} primitives, ${r.primitives.reduce((s, p) => s + p.base.length / 3, 0)} vertices, ` +
    `${r.primitives[0]?.morphed.length ?? 0} targets`);
}
