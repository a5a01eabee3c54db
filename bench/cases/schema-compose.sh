#!/usr/bin/env bash
# shared-schema: compose() of generated systems (100, 1,000, 10,000 blocks,
# three levels of mounts) and reading a 1,000-block usc file in the
# sandboxed Lua VM. Prints JSON lines {"bench","metric","value","unit"};
# the 10,000/100 time-per-block ratio shows how linear compose() is.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
if [ ! -f "$root/shared-schema/dist/index.js" ]; then
  npm run build --workspace @usc/shared-schema >/dev/null
fi
cd "$root/shared-schema"
node --expose-gc --input-type=module - <<'JS'
import { compose, readModel, memoryFiles, flatToJson } from './dist/index.js';

const emit = (metric, value, unit, reference) =>
  console.log(JSON.stringify({ bench: 'schema-compose', metric, value: Number(value.toPrecision(4)), unit, reference }));

// A leaf with m blocks in a chain, a mid level mounting k leaves, a root
// mounting k mids; every level has its trig and a dataflow schedule.
function model(k, m) {
  const leaf = {
    imports: ['stdtypes', 'math_double', 'trig'],
    blocks: [...Array.from({ length: m }, (_, i) => ({ name: `f${i}`, type: 'ubx/math_double' })), { name: 'trig', type: 'ubx/trig' }],
    configurations: Array.from({ length: m }, (_, i) => ({ name: `f${i}`, config: { func: 'sin', mul: i / 2 } })),
    connections: Array.from({ length: m - 1 }, (_, i) => ({ src: `f${i}.y`, tgt: `f${i + 1}.x` })),
    schedules: [{ trig: 'trig', plugin: 'dataflow' }],
  };
  // first/last: the first and last block of a child, relative to it.
  const level = (child, first, last) => ({
    subsystems: Object.fromEntries(Array.from({ length: k }, (_, i) => [`s${i}`, { load: child }])),
    blocks: [{ name: 'trig', type: 'ubx/trig' }],
    connections: Array.from({ length: k - 1 }, (_, i) => ({ src: `s${i}/${last}.y`, tgt: `s${i + 1}/${first}.x` })),
    schedules: [{ trig: 'trig', plugin: 'dataflow' }],
  });
  const file = (path, system) => {
    const loads = {};
    for (const mnt of Object.values(system.subsystems ?? {})) loads[mnt.load] = mnt.load;
    return { path, kind: 'json', text: JSON.stringify(system), system, loads };
  };
  return {
    'root.json': file('root.json', level('mid.json', 's0/f0', `s${k - 1}/f${m - 1}`)),
    'mid.json': file('mid.json', level('leaf.json', 'f0', `f${m - 1}`)),
    'leaf.json': file('leaf.json', leaf),
  };
}

function measure(k, m, runs) {
  const files = model(k, m);
  const first = compose('root.json', files);
  if (first.flat === undefined) throw new Error(JSON.stringify(first.diagnostics));
  const blocks = first.flat.blocks.length;
  const times = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    compose('root.json', files);
    times.push(performance.now() - t0);
  }
  times.sort((a, b) => a - b);
  global.gc();
  const h0 = process.memoryUsage().heapUsed;
  const keep = compose('root.json', files);
  const heap = process.memoryUsage().heapUsed - h0;
  void flatToJson(keep.flat);
  return { blocks, ms: times[Math.floor(times.length / 2)], heap };
}

// Warm up the JIT on a mid-size model so that the first size is not penalized.
{
  const warm = model(5, 39);
  for (let i = 0; i < 20; i++) compose('root.json', warm);
}
const sizes = [
  { label: '100', k: 3, m: 10, runs: 200 },
  { label: '1000', k: 5, m: 39, runs: 40 },
  { label: '10000', k: 10, m: 98, runs: 9 },
];
const perBlock = {};
for (const s of sizes) {
  const r = measure(s.k, s.m, s.runs);
  emit(`compose_${s.label}_blocks_time`, r.ms, 'ms', 'none: median of the runs in one process');
  emit(`compose_${s.label}_blocks_heap`, r.heap / (1024 * 1024), 'MiB', 'none: heap one compose() keeps');
  perBlock[s.label] = r.ms / r.blocks;
}
emit('compose_time_per_block_ratio_10000_vs_100', perBlock['10000'] / perBlock['100'], 'ratio', 'compose() time per block at 100 blocks, same run');

// A 1,000-block usc file, read in the sandbox.
const lines = ['local bd = require("blockdiagram")', 'return bd.system {', '  imports = { "stdtypes", "math_double" },', '  blocks = {'];
for (let i = 0; i < 1000; i++) lines.push(`    { name = "f${i}", type = "ubx/math_double" },`);
lines.push('  },', '  configurations = {');
for (let i = 0; i < 1000; i++) lines.push(`    { name = "f${i}", config = { func = "sin", mul = ${i} } },`);
lines.push('  },', '  connections = {');
for (let i = 0; i < 999; i++) lines.push(`    { src = "f${i}.y", tgt = "f${i + 1}.x" },`);
lines.push('  },', '}');
const provider = memoryFiles({ 'big.usc': lines.join('\n') });
await readModel(['big.usc'], provider); // warm: the wasm module is compiled once per process
const reads = [];
for (let i = 0; i < 5; i++) {
  const t0 = performance.now();
  const r = await readModel(['big.usc'], provider);
  reads.push(performance.now() - t0);
  if (r.diagnostics.length > 0) throw new Error(JSON.stringify(r.diagnostics));
}
reads.sort((a, b) => a - b);
emit('usc_read_1000_blocks_time', reads[2], 'ms', 'none: median of 5 reads in the sandbox');
JS
