// Runs the hostile-input catalogue (cases.mjs) against the CLI in MORPHKIT_BIN (release or ASan
// build; ctest sets it). Each run: under a 20 s wall-clock limit (killed after), peak RSS measured by
// /usr/bin/time, no signal, no sanitizer report, never exit 1; rejected cases exit with the expected
// code and a message naming the file and element; no output appears and an existing one is untouched.
// Environment: MORPHKIT_HOSTILE_ONLY=REGEX runs only matching cases; MORPHKIT_HOSTILE_RSS_MB
// (default 1024) is the memory bound; MORPHKIT_HOSTILE_TIMEOUT (seconds, default 20).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, readdirSync, existsSync, lstatSync, statSync, rmSync, openSync, readSync, closeSync } from 'node:fs';
import { createHash } from 'node:crypto';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { cases, baseFiles } from './cases.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const BIN = process.env.MORPHKIT_BIN || path.join(ROOT, 'build', 'morphkit');
const TIMEOUT = Number(process.env.MORPHKIT_HOSTILE_TIMEOUT || 20);
const RSS_MB = Number(process.env.MORPHKIT_HOSTILE_RSS_MB || 1024);
const ONLY = process.env.MORPHKIT_HOSTILE_ONLY ? new RegExp(process.env.MORPHKIT_HOSTILE_ONLY) : null;
const TIME = existsSync('/usr/bin/time') ? '/usr/bin/time' : null;
const SANITIZER = /(AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|MemorySanitizer)/;

// One CLI run: { code, signal, stdout, stderr, seconds, rssMb }. `timeout` (coreutils) kills the
// whole process group at the limit; /usr/bin/time reports the peak RSS of everything below it.
// `shell`: the arguments as a bash word list instead (for file names that are not UTF-8, which a JS
// string cannot carry: $'\\xff.glb'); bash execs the CLI, so the limits measure the CLI alone.
// `virtualKb`: run under `ulimit -v` (not for a sanitizer build, which reserves terabytes of address space).
// `fileSizeKb`: under `ulimit -f`. `fullDisk` ({ mount, kb }): a tmpfs of kb KiB is mounted on the
// folder `mount` in a private mount namespace (unshare -m, or -rm) for the run; what is left in it after
// the run is returned as `left` (the mount is gone once the namespace ends).
const quoted = (a) => `'${a.replace(/'/g, "'\\''")}'`;
function run(args, cwd, { shell, virtualKb, fileSizeKb, fullDisk } = {}) {
  const mem = path.join(tmpdir(), `morphkit-hostile-rss-${process.pid}`);
  const leftFile = path.join(tmpdir(), `morphkit-hostile-left-${process.pid}`);
  if (!shell && (virtualKb || fileSizeKb || fullDisk)) shell = args.map(quoted).join(' ');
  const limit = (virtualKb ? `ulimit -v ${virtualKb}; ` : '') + (fileSizeKb ? `ulimit -f ${fileSizeKb}; ` : '');
  const body = fullDisk
    ? `mount -t tmpfs -o size=${fullDisk.kb}k tmpfs ${quoted(fullDisk.mount)} || exit 90; ${limit}"$0" ${shell}; rc=$?; ` +
      `find ${quoted(fullDisk.mount)} -mindepth 1 > ${quoted(leftFile)}; exit $rc`
    : `${limit}exec "$0" ${shell}`;
  const argv = shell ? ['timeout', '-s', 'KILL', String(TIMEOUT), ...(fullDisk ? ['unshare', ...UNSHARE] : []), 'bash', '-c', body, BIN]
    : ['timeout', '-s', 'KILL', String(TIMEOUT), BIN, ...args];
  const cmd = TIME ? [TIME, '-f', '%M', '-o', mem, ...argv] : argv;
  const t0 = process.hrtime.bigint();
  const r = spawnSync(cmd[0], cmd.slice(1), { cwd, encoding: 'utf8', maxBuffer: 1 << 28,
    env: { ...process.env, ASAN_OPTIONS: process.env.ASAN_OPTIONS || 'detect_leaks=1:abort_on_error=0:exitcode=99' } });
  const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
  let rssMb = 0, signal = r.signal;
  if (TIME && existsSync(mem)) {
    const text = readFileSync(mem, 'utf8');
    const m = text.match(/Command terminated by signal (\d+)/);
    if (m) signal = `signal ${m[1]}`;
    rssMb = Number(text.trim().split('\n').pop()) / 1024;
    rmSync(mem, { force: true });
  }
  // timeout(1): 137 = killed at the limit; 128+N = the CLI died of signal N.
  if (!signal && r.status >= 128) signal = r.status === 137 ? 'killed at the time limit' : `signal ${r.status - 128}`;
  let left;
  if (fullDisk) {
    assert.notEqual(r.status, 90, `cannot mount a tmpfs on ${fullDisk.mount}:\n${r.stderr}`);
    left = readFileSync(leftFile, 'utf8').split('\n').filter(Boolean);
    rmSync(leftFile, { force: true });
  }
  return { code: r.status, signal, stdout: r.stdout, stderr: r.stderr, seconds, rssMb, left };
}

// In 16 MiB blocks: a protected input may be larger than readFileSync's 2 GiB.
function sha(p) {
  const h = createHash('sha256'), block = Buffer.alloc(16 << 20), fd = openSync(p, 'r');
  try {
    for (let n; (n = readSync(fd, block, 0, block.length, null)) > 0;) h.update(block.subarray(0, n));
  } finally {
    closeSync(fd);
  }
  return h.digest('hex');
}
const isRegular = (p) => { try { return lstatSync(p).isFile(); } catch { return false; } };
// Every path under `dir`, as bytes (a case may make names that are not UTF-8), shown as UTF-8 where
// they are and as Latin-1 where not.
const UTF8 = new TextDecoder('utf-8', { fatal: true });
const shown = (b) => { try { return UTF8.decode(b); } catch { return b.toString('latin1'); } };
const listing = (dir) => {
  const out = [];
  const walk = (d) => {
    for (const e of readdirSync(d, { withFileTypes: true, encoding: 'buffer' })) {
      const p = Buffer.concat([d, Buffer.from('/'), e.name]);
      out.push(shown(p));
      if (e.isDirectory()) walk(p);
    }
  };
  walk(Buffer.from(dir));
  return out.sort();
};

function assertSane(r, what) {
  const tail = `\n--- stderr ---\n${r.stderr.slice(0, 4000)}`;
  assert.ok(!r.signal, `${what}: ${r.signal} after ${r.seconds.toFixed(1)} s${tail}`);
  assert.ok(r.seconds < TIMEOUT, `${what}: took ${r.seconds.toFixed(1)} s (limit ${TIMEOUT} s)`);
  assert.doesNotMatch(r.stderr, SANITIZER, `${what}: sanitizer report${tail}`);
  assert.notEqual(r.code, 1, `${what}: exit 1 (internal error) where an input/usage error belongs${tail}`);
  assert.notEqual(r.code, 99, `${what}: sanitizer exit${tail}`);
  if (TIME) assert.ok(r.rssMb < RSS_MB, `${what}: peak memory ${r.rssMb.toFixed(0)} MB (limit ${RSS_MB} MB)`);
}

function assertValidGltf(file) {
  const v = spawnSync(process.execPath, [path.join(ROOT, 'tools/js/validate.mjs'), file], { encoding: 'utf8' });
  assert.equal(v.status, 0, `glTF-Validator on ${file}:\n${v.stdout}${v.stderr}`);
}

// Checks one run against the case's expectation. Returns 'ok' | 'rejected'.
function check(c, s, r, label) {
  const what = `${c.name} (${label})`;
  assertSane(r, what);
  const codes = [].concat(c.expect.code);
  const tail = `\n--- stderr ---\n${r.stderr.slice(0, 4000)}`;
  assert.ok(codes.includes(r.code), `${what}: exit ${r.code}, expected ${codes.join(' or ')}${tail}`);
  if (r.code === 0) {
    if (c.expect.warn) assert.match(r.stderr, new RegExp(`^morphkit: warning: .*(${c.expect.warn.source})`, 'm'), `${what}: warning`);
    if (s.out) {
      assert.ok(existsSync(s.out), `${what}: exit 0 but no output`);
      const bytes = readFileSync(s.out);
      for (const secret of s.absent || [])
        assert.equal(bytes.indexOf(secret), -1, `${what}: the output contains bytes it must not (${secret.toString('latin1', 0, 16)}...)`);
      assertValidGltf(s.out);
    }
    return 'ok';
  }
  assert.match(r.stderr, /^morphkit: error: /m, `${what}: no 'morphkit: error:' line${tail}`);
  if (c.expect.error) assert.match(r.stderr, c.expect.error, `${what}: message does not name the file and element${tail}`);
  return 'rejected';
}

const bases = {};
let baseDir = null;
function base(name) {
  if (!baseDir) {
    baseDir = mkdtempSync(path.join(tmpdir(), 'morphkit-hostile-base-'));
    Object.assign(bases, baseFiles(baseDir, (args) => {
      const r = spawnSync(BIN, args, { encoding: 'utf8' });
      assert.equal(r.status, 0, `base file: morphkit ${args.join(' ')}\n${r.stderr}`);
    }));
  }
  return bases[name];
}

const SANITIZED = spawnSync('grep', ['-q', '__asan_init', BIN]).status === 0;
// Full-disk cases mount a small tmpfs in a private mount namespace (util-linux unshare): as root a
// mount namespace alone, else inside a user namespace where the kernel allows one. null: neither.
const UNSHARE = [['-m'], ['-rm']].find((flags) => spawnSync('unshare', [...flags, 'bash', '-c',
  'd=$(mktemp -d) && mount -t tmpfs -o size=64k tmpfs "$d"; r=$?; umount "$d" 2>/dev/null; rmdir "$d"; exit $r']).status === 0) || null;
const MOUNTS = UNSHARE !== null;
for (const c of cases()) {
  if (ONLY && !ONLY.test(c.name)) continue;
  const skip = c.unsanitized && SANITIZED ? 'ulimit -v cannot bound a sanitizer build'
    : c.fullDisk && !MOUNTS ? 'cannot mount a tmpfs in a private mount namespace here (unshare -m or -rm)' : false;
  test(c.name, { skip }, () => {
    const dir = mkdtempSync(path.join(tmpdir(), 'morphkit-hostile-'));
    const ctx = {
      dir, base,
      file(name, text) { const p = path.join(dir, name); mkdirSync(path.dirname(p), { recursive: true }); writeFileSync(p, text); return p; },
    };
    try {
      const s = c.setup(ctx);
      const protect = (s.protect || []).filter(isRegular);
      const before = new Map(protect.map((p) => [p, sha(p)]));
      const outIsInput = s.out && existsSync(s.out);  // -o naming an input (or a link to one)
      const runs = [];
      if (s.out && !outIsInput && !c.heavy) runs.push('no output yet');
      if (s.out && !outIsInput) runs.push('existing output');
      if (!runs.length) runs.push('run');
      for (const label of runs) {
        if (label === 'existing output') writeFileSync(s.out, 'previous output\n');
        const listed = listing(dir);
        const r = run(s.args, dir, s);
        if (s.fullDisk) assert.deepEqual(r.left, [], `${c.name} (${label}): left on the full disk`);
        const outcome = check(c, s, r, label);
        if (s.verify) s.verify(r);  // the case's own checks of what it wrote (e.g. under a non-UTF-8 name)
        for (const [p, h] of before) assert.equal(sha(p), h, `${c.name} (${label}): input ${path.basename(p)} was changed`);
        if (outcome === 'rejected' && s.out) {
          if (label === 'existing output')
            assert.equal(readFileSync(s.out, 'utf8'), 'previous output\n', `${c.name}: the existing output was touched`);
          else if (!outIsInput)
            assert.ok(!existsSync(s.out), `${c.name}: an output appeared although the build failed`);
        }
        // An editing command that succeeded may write into its own folder (s.outDir) only.
        const kept = (p) => outcome === 'rejected' || !s.outDir || !p.startsWith(s.outDir + path.sep);
        if (outcome === 'rejected' || !s.out)
          assert.deepEqual(listing(dir).filter(kept), listed.filter(kept), `${c.name} (${label}): files appeared or vanished in the folder`);
        if (outcome === 'ok' && s.out) {
          // Only the output (and a .gltf's .bin) may appear: no temporary file left behind.
          const outputs = new Set([s.out, s.out.replace(/\.gltf$/, '.bin')]);
          assert.deepEqual(listing(dir).filter((p) => !outputs.has(p)), listed.filter((p) => !outputs.has(p)),
            `${c.name} (${label}): files other than the output appeared`);
          if (label === 'no output yet') rmSync(s.out, { force: true });
        }
      }
    } finally {
      rmSync(dir, { recursive: true, force: true });  // generated inputs can be hundreds of MB
    }
  });
}

after(() => { if (baseDir) rmSync(baseDir, { recursive: true, force: true }); });
