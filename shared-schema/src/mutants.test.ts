// Mutants of every input file of every vector (each string literal
// replaced in turn, each table key renamed, as
// runtime/lua/tests/test_robustness.lua makes them),
// flattened by compose() and by the runtime's Lua flattener (one luajit
// process for all): the same flat bytes or the same first error line; and
// every flat model they make holds the reference checker's properties
// (test-support/reference-checker.ts, written from the rule book alone).
import { spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { fileConfigKeys } from '../test-support/file-config-keys.js';
import { referenceProblems } from '../test-support/reference-checker.js';
import { unavailable } from '../test-support/unavailable.js';
import type { JsonValue } from './canonical.js';
import { CatalogSchema, type Catalog } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles, nodeReadable } from './node/files.js';
import { normalizePath } from './paths.js';
import type { System } from './system.js';
import { writeUsc } from './usc-writer.js';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '../..');
const vectors = join(repo, 'shared-schema/vectors');
const luaDir = join(repo, 'runtime/lua');
const catalogPath = join(repo, 'examples/catalog.json');
const driver = join(here, '../test-support/flatten-many.lua');
const runnable = spawnSync('luajit', ['-v']).status === 0 && existsSync(join(luaDir, 'blockdiagram.lua')) && existsSync(catalogPath);

const REPLACEMENTS = {
  usc: ['5', '{}', '{ 1, x = 2 }', '"#nope"', '"&nope"', '"a.b.c"', 'nil', '""'],
  json: ['5', '{}', '[1]', 'null', '"#nope"', '"&nope"', '"a.b.c"', '""', 'true'],
};

interface Mutant {
  dir: string;
  files: string[];
  name: string;
}

function mutants(work: string): Mutant[] {
  const out: Mutant[] = [];
  for (const name of readdirSync(vectors).sort()) {
    const src = join(vectors, name);
    // a vector with a catalog of its own is for compose() alone (the runtime has only its real modules)
    if (!statSync(src).isDirectory() || existsSync(join(src, 'catalog'))) continue;
    const args = existsSync(join(src, 'args')) ? readFileSync(join(src, 'args'), 'utf8').trim().split(',') : ['system.usc'];
    const inputs = readdirSync(src).filter((f) => (f.endsWith('.usc') || f.endsWith('.json')) && f !== 'expected.json');
    for (const file of inputs.sort()) {
      const kind = file.endsWith('.json') ? 'json' : 'usc';
      const text = readFileSync(join(src, file), 'utf8');
      const spots: { a: number; b: number; key: boolean }[] = [];
      for (const m of text.matchAll(/"[^"\n]*"/g)) spots.push({ a: m.index, b: m.index + m[0].length, key: false });
      if (kind === 'usc') for (const m of text.matchAll(/[A-Za-z_][A-Za-z0-9_]*(?= = )/g)) spots.push({ a: m.index, b: m.index + m[0].length, key: true });
      const reps = REPLACEMENTS[kind];
      const replacement = (i: number): string => {
        const s = spots[i] as (typeof spots)[number];
        return s.key ? `${text.slice(s.a, s.b)}_x` : (reps[(i + 1) % reps.length] as string);
      };
      const write = (chosen: number[], label: string): void => {
        let mutated = text;
        for (const i of [...chosen].sort((x, y) => (spots[y] as (typeof spots)[number]).a - (spots[x] as (typeof spots)[number]).a)) {
          const s = spots[i] as (typeof spots)[number];
          mutated = mutated.slice(0, s.a) + replacement(i) + mutated.slice(s.b);
        }
        const dir = join(work, String(out.length));
        cpSync(src, dir, { recursive: true });
        writeFileSync(join(dir, file), mutated);
        out.push({ dir, files: args, name: `${name} ${file} ${label}` });
      };
      spots.forEach((_, i) => write([i], `#${i}: ${replacement(i)}`));
      // Pairs far apart in the file: which error comes first.
      for (let i = 0; i + 5 < spots.length; i += 3) {
        const j = spots.length - 1 - (i % 7);
        if (j > i && (spots[j] as (typeof spots)[number]).a > (spots[i] as (typeof spots)[number]).b) write([i, j], `#${i}+#${j}`);
      }
    }
  }
  return out;
}

/** The runtime's answers for many models, one luajit process (test-support/flatten-many.lua). */
function runtimeAnswers(work: string, models: readonly Mutant[]): string[] {
  const list = join(work, 'list');
  writeFileSync(list, `${models.map((m) => m.files.map((f) => join(m.dir, f)).join(',')).join('\n')}\n`);
  const r = spawnSync('luajit', [driver, luaDir, catalogPath, list], { encoding: 'utf8', maxBuffer: 1 << 28 });
  expect(r.status, r.stderr).toBe(0);
  const answers = r.stdout.split('--end--\n').slice(0, -1);
  expect(answers).toHaveLength(models.length);
  // Paths are given to the runtime absolute: make them relative as ours are.
  return answers.map((a, i) =>
    a
      .split(`${(models[i] as Mutant).dir}/`)
      .join('')
      .split((models[i] as Mutant).dir)
      .join(''),
  );
}

const fileKeys = fileConfigKeys(catalogPath);

/**
 * Our answer in the driver's form, normalized where the VMs may differ,
 * and what the reference checker finds wrong with our flat model (when
 * there is one).
 */
async function ourAnswer(m: Mutant, catalog: Catalog): Promise<{ answer: string; luaError: boolean; problems: string[] }> {
  const mine = await flattenFiles(m.files, nodeFiles(m.dir), { catalog, readable: nodeReadable(m.dir) });
  const first = mine.diagnostics.find((d) => d.severity === 'error');
  const answer =
    first === undefined && mine.flat !== undefined ? `OK\n${flatToJson(mine.flat)}` : `ERR\n${first === undefined ? '' : formatDiagnostic(first)}\n`;
  const problems = mine.flat === undefined ? [] : referenceProblems(m.files.map(normalizePath), mine.files, mine.flat, fileKeys);
  return { answer, luaError: first?.code === 'lua-error', problems: problems.map((p) => `${m.name}: ${p}`) };
}

/**
 * Compares both answers: table addresses differ between VMs, and Lua's own
 * errors differ in wording between the sandbox's Lua 5.1 and LuaJIT (the rule book
 * compares their FILE:LINE only). Returns 'same' or 'differ'.
 */
function compare(ours: { answer: string; luaError: boolean }, theirs: string): 'same' | 'differ' {
  const tables = (t: string): string => t.replace(/table: 0x[0-9a-f]+/g, 'table: 0x');
  let a = tables(ours.answer);
  let b = tables(theirs);
  if (ours.luaError) [a, b] = [a.replace(/^(ERR\n[^:]*:\d+:).*$/s, '$1'), b.replace(/^(ERR\n[^:]*:\d+:).*$/s, '$1')];
  return a === b ? 'same' : 'differ';
}

const catalog = runnable ? CatalogSchema.parse(JSON.parse(readFileSync(catalogPath, 'utf8'))) : undefined;

describe('mutants of the vectors', () => {
  if (!runnable || catalog === undefined) {
    unavailable('needs luajit, runtime/lua and examples/catalog.json: skipped');
    return;
  }
  it('give the same answer in compose() and in the runtime flattener', async () => {
    // Short paths: Lua shortens chunk names longer than about 60 characters.
    const work = mkdtempSync(join(tmpdir(), 'm-'));
    try {
      const all = mutants(work);
      const theirs = runtimeAnswers(work, all);
      const differ: string[] = [];
      const wrong: string[] = [];
      let checked = 0;
      for (const [i, m] of all.entries()) {
        const ours = await ourAnswer(m, catalog);
        if (ours.answer.startsWith('OK')) checked++;
        wrong.push(...ours.problems);
        const c = compare(ours, theirs[i] as string);
        if (c === 'differ')
          differ.push(
            `${m.name}: runtime ${JSON.stringify((theirs[i] as string).trim().slice(0, 300))} ours ${JSON.stringify(ours.answer.trim().slice(0, 300))}`,
          );
      }
      if (process.env['USC_MUTANTS_REPORT'] !== undefined) writeFileSync(process.env['USC_MUTANTS_REPORT'], `${all.length} mutants\n${differ.join('\n')}\n`);
      console.log(`mutants: ${all.length}, ${checked} flat models held to the reference checker`);
      expect(differ.slice(0, 10).join('\n')).toBe('');
      expect(wrong.slice(0, 10)).toEqual([]);
      expect(all.length).toBeGreaterThan(2000);
      expect(checked).toBeGreaterThan(100);
    } finally {
      rmSync(work, { recursive: true, force: true });
    }
  }, 600_000); // a bound for a loaded machine (it took 100-210 s beside a parallel build), not a speed check

  it('agree on the catalog checks of random config values', async () => {
    const work = mkdtempSync(join(tmpdir(), 'c-'));
    try {
      const models = configModels(work, 400);
      const theirs = runtimeAnswers(work, models);
      const differ: string[] = [];
      const wrong: string[] = [];
      let flat = 0;
      for (const [i, m] of models.entries()) {
        const ours = await ourAnswer(m, catalog);
        wrong.push(...ours.problems);
        if (ours.answer.startsWith('OK')) flat++;
        if (compare(ours, theirs[i] as string) === 'differ') {
          differ.push(
            `${m.name}: runtime ${JSON.stringify((theirs[i] as string).trim().slice(0, 200))} ours ${JSON.stringify(ours.answer.trim().slice(0, 200))}`,
          );
        }
      }
      console.log(`config values: ${models.length} models, ${flat} flat, the rest the same first error`);
      expect(differ.slice(0, 10).join('\n')).toBe('');
      expect(wrong.slice(0, 10)).toEqual([]);
    } finally {
      rmSync(work, { recursive: true, force: true });
    }
  }, 600_000);
});

/** Models with one block of each of some types, random config values (a fixed seed). */
function configModels(work: string, n: number): Mutant[] {
  const values: JsonValue[] = [
    0,
    1,
    -1,
    3,
    0.5,
    -2.5,
    2 ** 31,
    2 ** 32,
    2 ** 40,
    2 ** 63,
    1e300,
    'sin',
    '',
    'SCHED_FIFO',
    'x'.repeat(70),
    true,
    false,
    [1, 2, 3],
    [0.5],
    ['a'],
    {},
    { min: 0, max: 5 },
    { min: -1, mx: 2 },
    { sec: 1, usec: 0.5 },
    { sec: 1, usec: 2 },
    [{ b: '#f' }],
    [{ b: '#f', num_steps: 1, every: 2 }],
    [{ b: 'f' }],
    [{ b: '#f', measure: 1 }],
    [{ b: '#f', x: 1 }],
    '#f',
    '&lim',
    '&per',
    [1, 'a'],
  ];
  const types = ['ubx/random', 'ubx/ptrig', 'ubx/trig', 'ubx/math_double', 'ubx/cconst', 'ubx/pid', 'ubx/ramp_double', 'ubx/saturation_double', 'ubx/mqueue'];
  const protos = new Map((catalog?.blocks ?? []).map((b) => [b.type, b]));
  let seed = 12345;
  const rnd = (k: number): number => {
    seed = (seed * 1103515245 + 12345) % 2 ** 31;
    return seed % k;
  };
  const pick = <T>(xs: readonly T[]): T => xs[rnd(xs.length)] as T;
  const out: Mutant[] = [];
  for (let i = 0; i < n; i++) {
    const type = pick(types);
    const proto = protos.get(type);
    const names = (proto?.configs ?? []).map((c) => (c.count_config !== undefined ? `${c.name}${rnd(2)}` : c.name));
    const config: Record<string, JsonValue> = {};
    for (let k = 0, m = 1 + rnd(3); k < m; k++) config[rnd(10) === 0 ? 'nope' : pick(names)] = pick(values);
    if (type === 'ubx/cconst' && rnd(2) === 0) config['type_name'] = pick(['double', 'int', 'doubel', 'struct random_config', 'char']);
    const system: System = {
      imports: ['stdtypes', 'random', 'ptrig', 'trig', 'math_double', 'cconst', 'pid', 'ramp_double', 'saturation_double', 'mqueue', 'lfds_cyclic'],
      blocks: [
        { name: 'b', type },
        { name: 'f', type: 'ubx/math_double' },
        { name: 'g', type: 'ubx/math_double' },
      ],
      node_configurations: {
        lim: { type: 'struct random_config', config: pick<JsonValue>([{ min: 0, max: 1 }, { min: 0.5 }, 3]) },
        per: { type: 'struct ptrig_period', config: { sec: 1, usec: 0 } },
      },
      configurations: [
        { name: 'b', config },
        { name: 'f', config: { func: 'sin' } },
        { name: 'g', config: { func: 'cos' } },
      ],
      connections: [
        { src: 'f.y', tgt: 'g.x', config: rnd(2) === 0 ? {} : { [pick(['buffer_len', 'type_name', 'data_len', 'allow_partial', 'nope'])]: pick(values) } },
      ],
    };
    const dir = join(work, String(i));
    mkdirSync(dir);
    writeFileSync(join(dir, 'system.usc'), writeUsc(system));
    out.push({ dir, files: ['system.usc'], name: `config model ${i} (${type} ${JSON.stringify(config).slice(0, 80)})` });
  }
  return out;
}
