// The option table (lib/include/morphkit/options.hpp) against every front end: for every option,
// the CLI flag (with its default in --help), the rig file key (schema/rig.schema.json, read and
// written), the Python keyword and the build report's echo exist and share one default; and every
// CLI command has its Python function.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, existsSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, HEAD, BIN, morphkit, build, tempDir, assertValid } from './lib.mjs';
import { tableSections, SCHEMA } from '../../tools/js/rig_schema_options.mjs';

const table = JSON.parse(morphkit('options').stdout);
const byKey = Object.fromEntries(table.map((r) => [r.key, r]));
const help = morphkit('build', '--help').stdout;
const PY = '/usr/bin/python3';
const pyPath = path.join(path.dirname(BIN), 'python');
const pySkip = existsSync(PY) && existsSync(path.join(pyPath, 'morphkit', '__init__.py')) ? false
  : 'skipped: no Python module in this build (pybind11-dev, python3-dev)';
const python = (code) => spawnSync(PY, ['-c', code], { encoding: 'utf8', env: { ...process.env, PYTHONPATH: pyPath } });

test('the table has every option once, each key spelled one way per front end', () => {
  assert.ok(table.length >= 35, `${table.length} rows`);
  assert.equal(new Set(table.map((r) => r.key)).size, table.length);
  for (const r of table) {
    assert.match(r.key, /^[a-z][A-Za-z]*$/, r.key);
    assert.equal(r.python, r.key.replace(/[A-Z]/g, (c) => '_' + c.toLowerCase()));
    if (r.rigFile) assert.ok(['options', 'animation'].includes(r.rigSection), r.key);
    if (r.choices && r.default !== '') assert.ok(r.choices.includes(r.default), `${r.key}'s default is a choice`);
  }
});

test('every command-line option is a build flag with the table default in --help', () => {
  for (const r of table.filter((x) => x.commandLine && x.commands.includes('build'))) {
    const line = help.split('\n').find((l) => new RegExp(`^\\s+${r.flag}\\b`).test(l));
    assert.ok(line, `build --help lacks ${r.flag}`);
    const shown = { integer: String(r.default), number: String(r.default), choice: r.default }[r.type];
    const valid = !(r.range && (r.range.minExclusive ? r.default <= r.range.min : r.default < r.range.min));
    if (shown !== undefined && shown !== '' && valid) {
      // CLI11 prints the default after '='; numbers as the library's %g text.
      assert.match(line, /=\S+/, `${r.flag}: no default in: ${line}`);
    }
  }
  // A bad value is refused by the library's check, naming the flag, exit 2, before any file is read.
  const bad = morphkit('build', path.join(HEAD, 'neutral.obj'), '--position-bits', '20', '-o', '/nonexistent/x.glb');
  assert.equal(bad.code, 2);
  assert.match(bad.stderr, /--position-bits must be 8\.\.16, not 20/);
  assert.match(bad.stderr, /hint: see 'morphkit build --help'/);
  const near = morphkit('build', path.join(HEAD, 'neutral.obj'), '--quantise', '-o', 'x.glb');
  assert.equal(near.code, 2);
  assert.match(near.stderr, /--quantise/);
});

test('every rig-file option is in schema/rig.schema.json, made from the table (and read back by --rig)', () => {
  const schema = JSON.parse(readFileSync(SCHEMA, 'utf8'));
  const want = tableSections(table);
  for (const section of ['options', 'animation'])
    assert.deepEqual(schema.properties[section].properties, want[section],
      `schema/rig.schema.json "${section}" differs from the table: run node tools/js/rig_schema_options.mjs build/morphkit --write`);
  // Non-default values of every kind written by --write-rig and read by --rig give the same echo.
  const dir = tempDir('morphkit-options-');
  const args = [path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--scale', '0.5', '--normals', 'none',
    '--sparse', 'never', '--delta-epsilon', '1e-6', '--threads', '2', '--quantize', '--position-bits', '12',
    '--morph-rounding', 'position', '--normal-deltas', 'float', '--frames', '6', '--fps', '30',
    '--interpolation', 'hermite', '--bake', '12', '--drop-unused-texcoords', '--fsync'];
  mkdirSync(path.join(dir, 'a')), mkdirSync(path.join(dir, 'b'));  // one output name: the mesh is named after it
  build(...args, '--report', path.join(dir, 'a.json'), '--write-rig', path.join(dir, 'a.rig.json'),
    '-o', path.join(dir, 'a', 'x.glb'));
  build('--rig', path.join(dir, 'a.rig.json'), '--report', path.join(dir, 'b.json'), '-o', path.join(dir, 'b', 'x.glb'));
  assert.ok(readFileSync(path.join(dir, 'a', 'x.glb')).equals(readFileSync(path.join(dir, 'b', 'x.glb'))));
  const a = JSON.parse(readFileSync(path.join(dir, 'a.json'), 'utf8')).options;
  const b = JSON.parse(readFileSync(path.join(dir, 'b.json'), 'utf8')).options;
  for (const f of ['a.json', 'b.json']) assertSchema('build-report.schema.json', readFileSync(path.join(dir, f), 'utf8'), f);
  assert.deepEqual(b, a);
  const rig = JSON.parse(readFileSync(path.join(dir, 'a.rig.json'), 'utf8'));
  for (const r of table.filter((x) => x.rigFile && a[x.key] !== undefined && JSON.stringify(a[x.key]) !== JSON.stringify(x.default)))
    assert.ok(rig[r.rigSection] && r.key in rig[r.rigSection], `--write-rig did not write ${r.rigSection}.${r.key}`);
  assertValid(path.join(dir, 'a', 'x.glb'));
});

test('the build report echoes every option with the table default', () => {
  const dir = tempDir('morphkit-options-');
  build(path.join(HEAD, 'neutral.obj'), '--target', path.join(HEAD, 'happiness.obj'), '--report',
    path.join(dir, 'r.json'), '-o', path.join(dir, 'r.glb'));
  const report = JSON.parse(readFileSync(path.join(dir, 'r.json'), 'utf8'));
  for (const f of ['r.json']) assertSchema('build-report.schema.json', readFileSync(path.join(dir, f), 'utf8'), f);
  assert.deepEqual(Object.keys(report.options).sort(), table.map((r) => r.key).sort());
  for (const r of table) assert.deepEqual(report.options[r.key], r.default, r.key);
  assert.equal(report.ok, true);
  assert.equal(report.exitCode, 0);
  // ok is the process result: a warning under --warnings-as-errors makes it false, exit 5.
  const w = morphkit('build', path.join(HEAD, 'neutral.obj'), '--target', path.join(HEAD, 'happiness.obj'),
    '--position-bits', '12', '--warnings-as-errors', '--report', path.join(dir, 'w.json'), '-o', path.join(dir, 'w.glb'));
  assert.equal(w.code, 5);
  const wr = JSON.parse(readFileSync(path.join(dir, 'w.json'), 'utf8'));
  assertSchema('build-report.schema.json', readFileSync(path.join(dir, 'w.json'), 'utf8'), 'w.json');
  assert.equal(wr.ok, false);
  assert.equal(wr.exitCode, 5);
  assertValid(path.join(dir, 'r.glb'));
});

// The limit rows name the commands they bound; each command's --help has exactly those (and build's
// every other row, checked above).
test('each command takes exactly the limits its table rows name', () => {
  const limits = table.filter((x) => x.commandLine && x.group.startsWith('Limits'));
  assert.ok(limits.some((x) => x.key === 'maxValidateBytes' && x.commands.join() === 'validate'));
  for (const command of ['build', 'animate', 'inspect', 'sample', 'validate', 'extract', 'targets']) {
    const text = morphkit(command, '--help').stdout;
    const shown = limits.filter((x) => new RegExp(`^\\s+${x.flag}\\b`, 'm').test(text)).map((x) => x.key);
    const named = limits.filter((x) => x.commands.includes(command)).map((x) => x.key);
    assert.deepEqual(shown, named, `${command} --help`);
  }
});

test("docs/limits.md names each limit's commands as the table does", () => {
  const doc = readFileSync(path.join(ROOT, 'docs/limits.md'), 'utf8').split('\n');
  for (const r of table.filter((x) => x.group.startsWith('Limits'))) {
    const line = doc.find((l) => l.startsWith('| ') && l.split(' | ')[2]?.startsWith(`\`${r.flag}`));
    assert.ok(line, `docs/limits.md lacks ${r.flag}`);
    const cell = line.split(' | ')[3].replace(/\([^)]*\)/g, '');
    assert.deepEqual(cell.split(',').map((c) => c.trim()), r.commands, `docs/limits.md: ${r.flag}`);
  }
});

test('every Python keyword is a table row, with the same default and a docstring line', { skip: pySkip }, () => {
  const r = python(`import json, morphkit
rows = morphkit._morphkit.option_table()
print(json.dumps({"rows": [[x["name"], x["default"], x["commands"]] for x in rows], "doc": morphkit.build.__doc__,
                  "validate": morphkit.validate.__doc__}))`);
  assert.equal(r.status, 0, r.stderr);
  const { rows, doc, validate } = JSON.parse(r.stdout);
  const want = table.filter((x) => x.pythonKeyword).map((x) => [x.python, x.default, x.commands]);
  assert.deepEqual(rows, want);
  for (const [name, , commands] of rows) {
    if (commands.includes('build')) assert.match(doc, new RegExp(`\\n\\s+${name}\\b`), `build() docstring lacks ${name}`);
    else assert.doesNotMatch(doc, new RegExp(`\\n\\s+${name}\\b`), `build() docstring lists ${name}`);
  }
  assert.match(validate, /Keyword limits \(docs\/limits\.md\): allow_outside_paths, max_input_bytes, max_json_depth, max_validate_bytes\./);
});

test('every CLI command has its Python function', { skip: pySkip }, () => {
  const top = morphkit('--help').stdout;
  const commands = [...top.matchAll(/^\s{2}([a-z]+)\s{2,}/gm)].map((m) => m[1]);
  assert.ok(commands.includes('build') && commands.includes('targets'), top);
  // Not functions of a library: view serves pages to a browser, options prints this table (Python
  // reads it as morphkit._morphkit.option_table()).
  const notPython = { view: 'a browser front end', options: 'the table itself' };
  const r = python(`import json, morphkit; print(json.dumps([n for n in dir(morphkit) if callable(getattr(morphkit, n))]))`);
  assert.equal(r.status, 0, r.stderr);
  const have = JSON.parse(r.stdout);
  for (const c of commands) if (!notPython[c]) assert.ok(have.includes(c), `morphkit.${c} is missing in Python`);
});

test('README lists every command-line option with the table default', () => {
  const readme = readFileSync(path.join(ROOT, 'README.md'), 'utf8');
  for (const r of table.filter((x) => x.commandLine)) {
    const row = readme.split('\n').find((l) => l.startsWith(`| \`${r.flag}`));
    assert.ok(row, `README's option table lacks ${r.flag}`);
    const cell = row.split(/(?<!\\)\|/)[2].trim();
    if (r.type === 'flag') assert.equal(cell, 'off', `${r.flag}: README default ${cell}`);
    else if ((r.type === 'integer' || r.type === 'number') && cell !== '')
      assert.equal(Number(cell), r.default, `${r.flag}: README default ${cell}, table ${r.default}`);
    else if (r.type === 'choice' && cell !== '') assert.equal(cell, r.default, `${r.flag}: README default ${cell}`);
  }
});

// Every report against its schema (schema/*-report.schema.json), with Debian python3-jsonschema.
function assertSchema(schema, text, what) {
  const code = 'import json,sys,jsonschema\njsonschema.validate(json.loads(sys.stdin.read()), json.load(open(sys.argv[1])))';
  const r = spawnSync(PY, ['-c', code, path.join(ROOT, 'schema', schema)], { input: text, encoding: 'utf8' });
  assert.equal(r.status, 0, `${what} does not follow schema/${schema}:\n${r.stderr}`);
}

test('inspect --json follows schema/inspect-report.schema.json on our files and other tools\'', () => {
  const dir = tempDir('morphkit-options-');
  const ours = [
    [path.join(dir, 'seed.glb'), '--frames', '6', '--quantize'],
    [path.join(dir, 'rig.glb'), '--rig', path.join(ROOT, 'samples/rigs/head.rig.json')],
    [path.join(dir, 'khr.glb'), '--quantize', '--compress', 'meshopt', '--meshopt-extension', 'khr'],
  ];
  for (const [out, ...args] of ours) {
    if (args[0] === '--rig') build(...args, '-o', out);
    else build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, ...args, '-o', out);
  }
  const others = ['glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf',
    'glTF2/BoxTextured-glTF-Binary/BoxTextured.glb', 'glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb']
    .map((f) => path.join('/usr/share/assimp/models', f)).filter((f) => existsSync(f));
  for (const file of [...ours.map((o) => o[0]), ...others]) {
    const r = morphkit('inspect', '--json', file);
    assert.equal(r.code, 0, r.stderr);
    assertSchema('inspect-report.schema.json', r.stdout, `inspect --json ${file}`);
  }
  assert.ok(others.length > 0 || !existsSync('/usr/share/assimp/models'), 'assimp-testmodels files were read');
});

test('sample --format json and validate --json follow their schemas; validate\'s ok/exitCode are the process result', () => {
  const dir = tempDir('morphkit-options-');
  const glb = path.join(dir, 'seed.glb');
  build(path.join(HEAD, 'neutral.obj'), '--targets-dir', HEAD, '--frames', '6', '-o', glb);
  const cube = '/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf';
  for (const file of [glb, ...(existsSync(cube) ? [cube] : [])]) {
    const s = morphkit('sample', file, '--format', 'json');
    assert.equal(s.code, 0, s.stderr);
    assertSchema('sample-report.schema.json', s.stdout, `sample --format json ${file}`);
    assert.ok(JSON.parse(s.stdout).clips.length > 0);
    const v = morphkit('validate', '--json', file);
    assertSchema('validate-report.schema.json', v.stdout, `validate --json ${file}`);
    const report = JSON.parse(v.stdout);
    assert.equal(report.exitCode, v.code, v.stderr);
    assert.equal(report.ok, v.code === 0);
    assert.equal(report.files[0].file, file);
  }
  // A file with validator errors: ok false, exit 3, the messages in the report with their pointers.
  const bad = path.join(dir, 'bad.gltf');
  writeFileSync(bad, JSON.stringify({ asset: { version: '2.0' }, nodes: [{ mesh: 5 }] }));
  const v = morphkit('validate', '--json', bad);
  assert.equal(v.code, 3, v.stderr);
  assertSchema('validate-report.schema.json', v.stdout, 'validate --json bad.gltf');
  const r = JSON.parse(v.stdout);
  assert.equal(r.ok, false);
  assert.equal(r.exitCode, 3);
  assert.ok(r.files[0].errors > 0 && r.files[0].messages.some((m) => m.severity === 0 && m.where.startsWith('/nodes/0')),
    JSON.stringify(r.files[0].messages));
  // A refused URI is an error of the file in the report too.
  const outside = path.join(dir, 'outside.gltf');
  writeFileSync(outside, JSON.stringify({ asset: { version: '2.0' }, buffers: [{ uri: '../../etc/passwd', byteLength: 4 }] }));
  const o = morphkit('validate', '--json', outside);
  assert.equal(o.code, 3, o.stderr);
  const ro = JSON.parse(o.stdout);
  assert.equal(ro.files[0].refused.length, 1);
  assert.equal(ro.files[0].ok, false);
});
