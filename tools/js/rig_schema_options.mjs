// The rig file schema's "options" and "animation" members, made from the library's option table
// (`morphkit options`, lib/include/morphkit/options.hpp), so the schema and the table cannot drift:
//   node tools/js/rig_schema_options.mjs BIN --check   # exit 1 and the differences when they differ
//   node tools/js/rig_schema_options.mjs BIN --write   # rewrite schema/rig.schema.json's two members
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const SCHEMA = path.join(root, 'schema/rig.schema.json');

// One table row as a JSON Schema property (the help text is the description).
export function propertyOf(row) {
  const p = { description: row.rigHelp };
  switch (row.type) {
    case 'flag': p.type = 'boolean'; break;
    case 'integer': p.type = 'integer'; p.minimum = row.range.min; p.maximum = row.range.max; break;
    case 'number':
      p.type = 'number';
      p[row.range.minExclusive ? 'exclusiveMinimum' : 'minimum'] = row.range.min;
      p.maximum = row.range.max;
      break;
    case 'choice': p.enum = row.choices; break;
    case 'pathList': p.type = 'array'; p.items = { type: 'string', minLength: 1 }; break;
    default: p.type = 'string'; p.minLength = 1;
  }
  const d = row.default;
  const valid = !(row.type === 'number' && row.range.minExclusive && d <= row.range.min) &&
    !(row.type === 'integer' && d < row.range.min) && !(typeof d === 'string' && d === '') &&
    !(Array.isArray(d) && d.length === 0);
  if (valid) p.default = d;
  return p;
}

export function tableSections(rows) {
  const sections = { options: {}, animation: {} };
  for (const row of rows.filter((r) => r.rigFile)) sections[row.rigSection][row.key] = propertyOf(row);
  return sections;
}

function main() {
  const [bin, mode] = process.argv.slice(2);
  const r = spawnSync(bin, ['options'], { encoding: 'utf8' });
  if (r.status !== 0) { process.stderr.write(r.stderr); process.exit(2); }
  const sections = tableSections(JSON.parse(r.stdout));
  const schema = JSON.parse(readFileSync(SCHEMA, 'utf8'));
  const diffs = [];
  for (const [name, props] of Object.entries(sections)) {
    const have = JSON.stringify(schema.properties[name].properties), want = JSON.stringify(props);
    if (have !== want) diffs.push(`${name}: schema ${have}\n  table  ${want}`);
    schema.properties[name].properties = props;
  }
  if (mode === '--write') {
    writeFileSync(SCHEMA, JSON.stringify(schema, null, 2) + '\n');
    console.log(`rig_schema_options: wrote ${SCHEMA}`);
  } else if (diffs.length) {
    console.error(`rig_schema_options: schema/rig.schema.json differs from the option table:\n${diffs.join('\n')}`);
    process.exit(1);
  }
}

if (process.argv[1] === fileURLToPath(import.meta.url)) main();
