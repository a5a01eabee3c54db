// gen-editor-system.mjs: writes a nested composition for the editor's page
// benchmark (bench/cases/editor-scale.sh) and its e2e scale tests.
//   node gen-editor-system.mjs LEAF_BLOCKS DIR NAME  -> DIR/NAME.usc, DIR/NAME/level2.usc ... level4.usc
// The root mounts FAN copies of level 2, which mounts FAN of level 3, which
// mounts FAN leaves (5x5x5: 125 leaves, 156 systems). A leaf holds
// LEAF_BLOCKS ubx/random blocks chained rnd -> seed; every system has a trig
// stepping its blocks or its children's trigs, and each level chains its
// children (the last random of one into the first of the next). The root's
// loads name `NAME/level2.usc`, so the root can be opened from disk with the
// rest served under NAME/. LEAF_BLOCKS 8 gives 1,000 random blocks (1,156 with
// the trigs), 32 gives 4,000. Prints the block and connection counts.
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';

const FAN = 5;
const DEPTH = 4;

export function generate(leafBlocks, name) {
  const files = {};
  const head = ['local bd = require("blockdiagram")', 'return bd.system {'];
  const rnd = (i) => `r${i}`;
  // The path of the first and last random block below a level `below` levels above the leaves.
  const first = (below) => `${'c0/'.repeat(below)}${rnd(0)}`;
  const last = (below) => `${`c${FAN - 1}/`.repeat(below)}${rnd(leafBlocks - 1)}`;
  const leaf = [...head, '  imports = { "stdtypes", "random", "trig", "lfds_cyclic" },', '  blocks = {'];
  for (let i = 0; i < leafBlocks; i++) leaf.push(`    { name = "${rnd(i)}", type = "ubx/random" },`);
  leaf.push('    { name = "trig", type = "ubx/trig" },', '  },', '  configurations = {');
  for (let i = 0; i < leafBlocks; i++) leaf.push(`    { name = "${rnd(i)}", config = { min_max_config = { min = ${i}, max = ${i + 100} } } },`);
  leaf.push(`    { name = "trig", config = { chain0 = { ${Array.from({ length: leafBlocks }, (_, i) => `{ b = "#${rnd(i)}" }`).join(', ')} } } },`);
  leaf.push('  },', '  connections = {');
  for (let i = 0; i + 1 < leafBlocks; i++) leaf.push(`    { src = "${rnd(i)}.rnd", tgt = "${rnd(i + 1)}.seed" },`);
  leaf.push('  },', '}', '');
  files[`${name}/level${DEPTH}.usc`] = leaf.join('\n');
  for (let level = DEPTH - 1; level >= 1; level--) {
    const below = DEPTH - level - 1;
    const load = level === 1 ? `${name}/level2.usc` : `level${level + 1}.usc`;
    const lines = [...head, '  imports = { "stdtypes", "random", "trig", "lfds_cyclic" },', '  subsystems = {'];
    for (let c = 0; c < FAN; c++) lines.push(`    c${c} = bd.load("${load}"),`);
    lines.push('  },', '  blocks = { { name = "trig", type = "ubx/trig" } },', '  configurations = {');
    lines.push(`    { name = "trig", config = { chain0 = { ${Array.from({ length: FAN }, (_, c) => `{ b = "#c${c}/trig" }`).join(', ')} } } },`);
    lines.push('  },', '  connections = {');
    for (let c = 0; c + 1 < FAN; c++) lines.push(`    { src = "c${c}/${last(below)}.rnd", tgt = "c${c + 1}/${first(below)}.seed" },`);
    lines.push('  },', '}', '');
    files[level === 1 ? `${name}.usc` : `${name}/level${level}.usc`] = lines.join('\n');
  }
  let systems = 0;
  for (let l = 0, w = 1; l < DEPTH; l++, w *= FAN) systems += w;
  const leaves = FAN ** (DEPTH - 1);
  const blocks = leaves * leafBlocks + systems;
  const connections = leaves * (leafBlocks - 1) + (systems - leaves) * (FAN - 1);
  return { files, blocks, connections };
}

if (process.argv[1] !== undefined && path.resolve(process.argv[1]) === path.resolve(new URL(import.meta.url).pathname)) {
  const [leafArg, dir, name] = process.argv.slice(2);
  const leafBlocks = Number(leafArg);
  if (!Number.isInteger(leafBlocks) || leafBlocks < 2 || dir === undefined || name === undefined || !/^[a-z_][a-z0-9_]*$/.test(name)) {
    console.error('usage: node gen-editor-system.mjs LEAF_BLOCKS(>=2) DIR NAME(a usc name)');
    process.exit(1);
  }
  const g = generate(leafBlocks, name);
  for (const [file, text] of Object.entries(g.files)) {
    mkdirSync(path.dirname(path.join(dir, file)), { recursive: true });
    writeFileSync(path.join(dir, file), text);
  }
  console.log(`${g.blocks} ${g.connections}`);
}
