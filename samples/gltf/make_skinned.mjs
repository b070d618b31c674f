#!/usr/bin/env node
// Writes samples/gltf/skinned.glb, the small skinned character the editing examples use (README,
// docs/editing.md): the e2e editing fixture (tests/e2e/edit_fixture.mjs) as another exporter would
// write it, without its vendor extension. A mesh "Face" (two primitives, one textured) with the
// targets smile, blink, puff on a two-joint skin, a mesh "Hat" with one target, a camera, and the
// clips blink (CUBICSPLINE weights), talk (STEP weights and a joint translation), wave (a joint
// rotation) and hatbob. Deterministic:   node samples/gltf/make_skinned.mjs
import { fileURLToPath } from 'node:url';
import { writeSkinnedFixture } from '../../tests/e2e/edit_fixture.mjs';

writeSkinnedFixture(fileURLToPath(new URL('skinned.glb', import.meta.url)), { vendor: false });
