// Real-world OBJ edge cases (Debian's assimp-testmodels: UTF-16 files, no final newline, 936-corner
// faces, concave polygons, vertex colours, odd number formats, Latin-1 names). Each one either builds
// a file the validator accepts or is refused as bad input (exit 3) with a message: never a crash,
// never an internal error.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, existsSync } from 'node:fs';
import path from 'node:path';
import { morphkit, assertValid, tempDir } from './lib.mjs';

const DIR = '/usr/share/assimp/models/OBJ';
const files = existsSync(DIR) ? readdirSync(DIR).filter((f) => /\.obj$/i.test(f)).sort() : [];

test('assimp OBJ edge cases build or are refused cleanly', { skip: files.length ? false : `${DIR} absent (tools/setup.sh installs assimp-testmodels)` }, () => {
  const out = path.join(tempDir(), 'out.glb');
  let built = 0;
  for (const f of files) {
    const obj = path.join(DIR, f);
    const r = morphkit('build', obj, '--target', `self=${obj}`, '-o', out);
    assert.ok(r.code === 0 || r.code === 3, `${f}: exit ${r.code}\n${r.stderr}`);
    if (r.code === 0) { assertValid(out); built++; }
    else assert.match(r.stderr, /^morphkit: error: .*\.obj/m, `${f}: the error names the file`);
  }
  assert.ok(built >= files.length / 2, `only ${built} of ${files.length} built`);
});
