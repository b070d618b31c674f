// The doc test (docs/testing.md, "The doc test"): every shell block of README.md and docs/*.md runs
// as a user would copy it, so a command that fails when copied fails ctest (e2e_docs).
//
// - Shell blocks are fences tagged sh, bash, shell or console (console: only `$ ` lines run). An
//   untagged fence whose first line reads like a command is an error: tag it.
// - Each block runs with `bash -euo pipefail` in a fresh temp folder that holds a copy of what the
//   earlier blocks of the same doc left (so a doc can build a file and edit it further down) and
//   links that stand in for a checkout: samples/ and tools/ (the repository's), ict/ (the ICT rig at
//   ${MORPHKIT_SHARED:-../shared}/data/ict-facekit). The one rewrite: `build/morphkit` and
//   `morphkit` as a command become "$MORPHKIT_BIN".
// - Markers, HTML comments right before a block: `<!-- doc-test: skip (reason) -->` skips it;
//   `<!-- doc-test: skip-lines "TEXT" (reason) -->` drops its commands that contain TEXT;
//   `<!-- doc-test: file NAME -->` before a non-shell block writes that block to NAME in the
//   folder of every shell block of the doc. Every skip is printed with its reason.
// - A block with a command naming ict/ is skipped (and printed) when the ICT rig is absent.
// - Every .glb/.gltf a block writes goes through the Khronos validator (assertValid).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, readdirSync, writeFileSync, mkdirSync, symlinkSync, cpSync, lstatSync, existsSync, rmSync } from 'node:fs';
import path from 'node:path';

import { ROOT, BIN, ICT, haveIct, tempDir, assertValid } from './lib.mjs';

const SHELL = new Set(['sh', 'bash', 'shell', 'console']);
const DOCS = ['README.md', ...readdirSync(path.join(ROOT, 'docs')).filter((f) => f.endsWith('.md')).sort().map((f) => `docs/${f}`)];
// `morphkit` or `build/morphkit` where a command word stands (not morphkit::, import morphkit, .../morphkit).
const COMMAND = /(^|[\s;&|(`])(?:build\/)?morphkit(?=\s|$)/gm;
const NAMES_ICT = /(^|[\s='"])ict(\/|\s|$)/;
const LOOKS_LIKE_COMMAND = /^(\$ |(build\/)?morphkit\s|node\s|tools\/|cmake\s|[A-Z_]+=\S*\s)/;
const MARKER = /^<!--\s*doc-test:\s*(.*?)\s*-->$/;

// Blocks of one markdown file: { doc, line, lang, text, markers: [string] }.
function blocks(doc) {
  const lines = readFileSync(path.join(ROOT, doc), 'utf8').split('\n');
  const out = [];
  for (let i = 0; i < lines.length; i++) {
    const open = /^(```+|~~~+)\s*([\w+-]*)\s*$/.exec(lines[i]);
    if (!open) continue;
    const fence = open[1];
    let j = i + 1;
    while (j < lines.length && !lines[j].startsWith(fence)) j++;
    const markers = [];
    for (let k = i - 1; k >= 0 && (lines[k].trim() === '' || MARKER.test(lines[k].trim())); k--)
      if (lines[k].trim()) markers.unshift(MARKER.exec(lines[k].trim())[1]);
    out.push({ doc, line: i + 1, lang: open[2].toLowerCase(), text: lines.slice(i + 1, j).join('\n'), markers });
    i = j;
  }
  return out;
}

// A block's logical commands: lines joined at trailing backslashes (comment lines are commands too,
// harmless to bash). console blocks keep their `$ ` lines only.
function commands(block) {
  let lines = block.text.split('\n');
  if (block.lang === 'console') lines = lines.filter((l) => l.startsWith('$ ')).map((l) => l.slice(2));
  const out = [];
  for (let i = 0; i < lines.length; i++) {
    let cmd = lines[i];
    while (/\\$/.test(lines[i]) && i + 1 < lines.length) cmd += `\n${lines[++i]}`;
    if (cmd.trim()) out.push(cmd);
  }
  return out;
}

// The markers of a block, parsed: { skip, skipLines: [{ text, reason }], file }.
function parseMarkers(block) {
  const m = { skip: null, skipLines: [], file: null };
  for (const s of block.markers) {
    let r;
    if ((r = /^skip\s+\((.+)\)$/.exec(s))) m.skip = r[1];
    else if ((r = /^skip-lines\s+"([^"]+)"\s+\((.+)\)$/.exec(s))) m.skipLines.push({ text: r[1], reason: r[2] });
    else if ((r = /^file\s+(\S+)$/.exec(s)) && !path.isAbsolute(r[1]) && !r[1].split('/').includes('..')) m.file = r[1];
    else throw new Error(`${block.doc}:${block.line}: unknown doc-test marker '${s}' (skip (REASON), skip-lines "TEXT" (REASON), file NAME: a relative path)`);
  }
  return m;
}

const all = DOCS.flatMap(blocks);
const shell = all.filter((b) => SHELL.has(b.lang));
const counts = { found: shell.length, ran: 0, skipped: 0, skippedIct: 0, skippedCommands: 0 };

test('every command block is tagged as shell, and the README says build/morphkit', () => {
  const untagged = all.filter((b) => b.lang === '' && LOOKS_LIKE_COMMAND.test(b.text.split('\n').find((l) => l.trim()) ?? ''));
  assert.deepEqual(untagged.map((b) => `${b.doc}:${b.line}`), [], 'untagged blocks that read like commands: tag them ```sh (or ```text for output)');
  const bare = shell.filter((b) => b.doc === 'README.md').flatMap((b) => commands(b).filter((c) => /^morphkit\s/.test(c)).map((c) => `README.md:${b.line}: ${c}`));
  assert.deepEqual(bare, [], 'README commands run build/morphkit (morphkit is not on PATH in a checkout)');
  for (const b of all) parseMarkers(b);
  const fileOnShell = shell.filter((b) => parseMarkers(b).file);
  assert.deepEqual(fileOnShell.map((b) => `${b.doc}:${b.line}`), [], 'file markers belong before non-shell blocks');
});

// What the folder of every shell block of a doc holds besides the doc's own outputs.
function prepare(dir, files) {
  mkdirSync(dir, { recursive: true });
  for (const [name, target] of [['samples', path.join(ROOT, 'samples')], ['tools', path.join(ROOT, 'tools')], ['ict', ICT]]) {
    if (!existsSync(path.join(dir, name)) && existsSync(target)) symlinkSync(target, path.join(dir, name));
  }
  for (const [name, text] of files) {
    mkdirSync(path.dirname(path.join(dir, name)), { recursive: true });
    writeFileSync(path.join(dir, name), `${text}\n`);
  }
}

// .glb/.gltf files under dir (links not followed): relative path -> "mtime size".
function gltfFiles(dir, rel = '', out = new Map()) {
  for (const e of readdirSync(path.join(dir, rel), { withFileTypes: true })) {
    const p = path.join(rel, e.name);
    if (e.isDirectory()) gltfFiles(dir, p, out);
    else if (e.isFile() && /\.(glb|gltf)$/.test(e.name)) {
      const st = lstatSync(path.join(dir, p));
      out.set(p, `${st.mtimeMs} ${st.size}`);
    }
  }
  return out;
}

const env = { ...process.env, MORPHKIT_BIN: BIN,
  // The validator `morphkit validate` runs: this checkout's (a binary built elsewhere finds its own).
  MORPHKIT_VALIDATOR: process.env.MORPHKIT_VALIDATOR || path.join(ROOT, 'tools/js/validate.mjs') };
const workRoot = tempDir('morphkit-docs-');
let unfinished = 0;  // blocks that started and did not pass: their folders are kept (the message names them)
after(() => { if (!unfinished) rmSync(workRoot, { recursive: true, force: true }); });

for (const doc of DOCS) {
  const docBlocks = all.filter((b) => b.doc === doc);
  const files = docBlocks.filter((b) => !SHELL.has(b.lang)).map((b) => [parseMarkers(b).file, b.text]).filter(([f]) => f);
  let previous = null;
  for (const block of docBlocks.filter((b) => SHELL.has(b.lang))) {
    const name = `${doc}:${block.line} (${block.lang})`;
    const markers = parseMarkers(block);
    const needsIct = !haveIct && commands(block).some((c) => !/^\s*#/.test(c) && NAMES_ICT.test(c));
    const skip = markers.skip ?? (needsIct ? `it uses the ICT rig, absent here (${ICT})` : null);
    if (skip) {
      if (markers.skip) counts.skipped++;
      else counts.skippedIct++;
      console.log(`# doc-test: skipped ${name}: ${skip}`);
      test(name, { skip }, () => {});
      continue;
    }
    test(name, { timeout: 120_000 }, () => {
      unfinished++;
      const kept = [];
      for (const cmd of commands(block)) {
        const rule = markers.skipLines.find((s) => cmd.includes(s.text));
        if (rule) {
          counts.skippedCommands++;
          console.log(`# doc-test: ${name}: skipped command (${rule.reason}): ${cmd.replace(/\s*\\\n\s*/g, ' ')}`);
        } else kept.push(cmd);
      }
      for (const s of markers.skipLines)
        assert.ok(commands(block).some((c) => c.includes(s.text)), `${name}: skip-lines "${s.text}" matches no command`);
      const dir = path.join(workRoot, `${doc.replace(/\W/g, '_')}-${block.line}`);
      if (previous) cpSync(previous, dir, { recursive: true, verbatimSymlinks: true });
      prepare(dir, files);
      previous = dir;
      const script = kept.join('\n').replace(COMMAND, '$1"$MORPHKIT_BIN"');
      const before = gltfFiles(dir);
      const started = Date.now();
      const r = spawnSync('bash', ['-euo', 'pipefail', '-c', script], { cwd: dir, env, encoding: 'utf8', maxBuffer: 1 << 28 });
      const seconds = ((Date.now() - started) / 1000).toFixed(1);
      assert.equal(r.status, 0, `${name} failed (exit ${r.status}) in ${dir}:\n--- script\n${script}\n--- stdout\n${r.stdout.slice(-4000)}\n--- stderr\n${r.stderr.slice(-4000)}`);
      const written = [...gltfFiles(dir)].filter(([f, stamp]) => before.get(f) !== stamp).map(([f]) => f);
      if (written.length) assertValid(...written.map((f) => path.join(dir, f)));
      counts.ran++;
      unfinished--;
      const run = kept.filter((c) => !/^\s*#/.test(c)).length;
      console.log(`# doc-test: ran ${name}: ${run} commands in ${seconds} s, validated ${written.length} glTF files${written.length ? `: ${written.join(', ')}` : ''}`);
    });
  }
}

test('summary', () => {
  console.log(`# doc-test: ${counts.found} shell blocks in ${DOCS.length} files: ${counts.ran} ran, ${counts.skipped} skipped by a marker, ${counts.skippedIct} skipped for want of the ICT rig, ${counts.skippedCommands} commands skipped in blocks that ran`);
  assert.ok(counts.ran > 0);
});

// The committed samples the docs use are what their generators write (a changed generator or
// fixture means regenerating the sample: the commands in the messages).
test('samples/gltf/skinned.glb and samples/capture/take.csv match their generators', () => {
  const dir = tempDir('morphkit-docs-samples-');
  const glb = spawnSync(process.execPath, ['--input-type=module', '-e',
    `import { writeSkinnedFixture } from ${JSON.stringify(path.join(ROOT, 'tests/e2e/edit_fixture.mjs'))};
     writeSkinnedFixture(${JSON.stringify(path.join(dir, 'skinned.glb'))}, { vendor: false });`], { encoding: 'utf8' });
  assert.equal(glb.status, 0, glb.stderr);
  assert.ok(readFileSync(path.join(dir, 'skinned.glb')).equals(readFileSync(path.join(ROOT, 'samples/gltf/skinned.glb'))),
    'samples/gltf/skinned.glb is stale: node samples/gltf/make_skinned.mjs');
  const take = spawnSync(process.execPath, [path.join(ROOT, 'tools/bench/make_take.mjs'), dir, '--seconds', '3'], { encoding: 'utf8' });
  assert.equal(take.status, 0, take.stderr);
  assert.ok(readFileSync(path.join(dir, 'take.csv')).equals(readFileSync(path.join(ROOT, 'samples/capture/take.csv'))),
    'samples/capture/take.csv is stale: node tools/bench/make_take.mjs DIR --seconds 3, then copy DIR/take.csv');
  rmSync(dir, { recursive: true, force: true });
});
