// Writes a generated grid rig for benchmarks: SIDE x SIDE vertices (v/vt/vn, quads, one material),
// plus COUNT localized targets (a bump over a disc covering about 6% of the grid; every target moves
// a different disc; only `v` lines change, so the targets' normals equal the neutral's).
//   node tools/bench/make_grid.mjs OUTDIR [--side 448] [--count 0]
// 448 x 448 = 200,704 vertices (29 MB of OBJ per file); 1000 x 1000 = 1M.
import { mkdirSync, openSync, writeSync, closeSync } from 'node:fs';
import path from 'node:path';

const f6 = (x) => x.toFixed(6);

// Lines joined into blocks of ~4 MB, so no single string gets huge.
function writeLines(fd, n, line) {
  let block = '';
  for (let i = 0; i < n; i++) {
    block += line(i);
    if (block.length > 4 << 20) { writeSync(fd, block); block = ''; }
  }
  if (block) writeSync(fd, block);
}

function writeObj(file, side, z, tail) {
  const fd = openSync(file, 'w');
  writeSync(fd, 'mtllib grid.mtl\no grid\n');
  writeLines(fd, side * side, (i) => {
    const x = (i % side) / (side - 1), y = Math.floor(i / side) / (side - 1);
    return `v ${f6(x)} ${f6(y)} ${f6(z(i))}\n`;
  });
  writeSync(fd, tail);
  closeSync(fd);
}

function tailText(side) {
  const out = [];
  let block = '';
  for (let i = 0; i < side * side; i++) {
    block += `vt ${f6((i % side) / (side - 1))} ${f6(Math.floor(i / side) / (side - 1))}\n`;
    if (block.length > 4 << 20) { out.push(block); block = ''; }
  }
  for (let i = 0; i < side * side; i++) block += 'vn 0.000000 0.000000 1.000000\n';
  block += 'usemtl skin\n';
  for (let r = 0; r + 1 < side; r++)
    for (let c = 0; c + 1 < side; c++) {
      const a = r * side + c + 1, b = a + 1, d = a + side, e = d + 1;
      block += `f ${a}/${a}/${a} ${b}/${b}/${b} ${e}/${e}/${e} ${d}/${d}/${d}\n`;
      if (block.length > 4 << 20) { out.push(block); block = ''; }
    }
  out.push(block);
  return out.join('');
}

const args = process.argv.slice(2);
const opt = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? Number(args[i + 1]) : dflt; };
if (!args[0] || args[0].startsWith('--')) {
  console.error('usage: make_grid.mjs OUTDIR [--side 448] [--count 0]');
  process.exit(2);
}
const dir = args[0], side = opt('--side', 448), count = opt('--count', 0);
mkdirSync(dir, { recursive: true });
const fd = openSync(path.join(dir, 'grid.mtl'), 'w');
writeSync(fd, 'newmtl skin\nKd 0.8 0.6 0.5\n');
closeSync(fd);
const tail = tailText(side);
writeObj(path.join(dir, 'neutral.obj'), side, () => 0, tail);
for (let t = 0; t < count; t++) {
  // Disc centre on a 7 x 8 lattice over the grid; radius 0.14 (about 6% of the area).
  const cx = 0.1 + 0.8 * ((t % 7) / 6), cy = 0.1 + 0.8 * ((Math.floor(t / 7) % 8) / 7), r = 0.14;
  writeObj(path.join(dir, `shape${String(t).padStart(2, '0')}.obj`), side, (i) => {
    const x = (i % side) / (side - 1), y = Math.floor(i / side) / (side - 1);
    const d2 = ((x - cx) ** 2 + (y - cy) ** 2) / (r * r);
    return d2 < 1 ? 0.05 * (1 - d2) ** 2 : 0;
  }, tail);
}
console.log(`wrote ${dir}/neutral.obj (${side * side} vertices) and ${count} targets`);
