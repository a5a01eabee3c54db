// compose() against the runtime's own flattener on every vector and every
// example: `build/bin/ubx-launch -c FILES -flatten` when it is built, else
// the same Lua code through `luajit runtime/lua/usc-flatten.lua` (what
// ubx-launch runs), else skipped with a message saying so.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import fc from 'fast-check';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { fileConfigKeys } from '../test-support/file-config-keys.js';
import { referenceProblems } from '../test-support/reference-checker.js';
import { unavailable } from '../test-support/unavailable.js';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles, nodeReadable } from './node/files.js';
import type { JsonValue } from './canonical.js';
import type { System } from './system.js';
import { writeUsc } from './usc-writer.js';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const launcher = process.env['UBX_LAUNCH'] ?? join(repo, 'build/bin/ubx-launch');
const flattenLua = join(repo, 'runtime/lua/usc-flatten.lua');
const catalogPath = join(repo, 'examples/catalog.json');
const hasLuajit = spawnSync('luajit', ['-v']).status === 0;

type Runner = { name: string; run: (cwd: string, files: string[]) => { ok: boolean; out: string } };

function runner(): Runner | undefined {
  if (existsSync(launcher)) {
    return {
      name: launcher,
      run: (cwd, files) => {
        const r = spawnSync(launcher, ['-c', files.join(','), '-flatten'], { cwd, encoding: 'utf8', env: { ...process.env, UBX_USC_PATH: '' } });
        return { ok: r.status === 0, out: r.status === 0 ? r.stdout : (r.stderr.split('\n')[0] ?? '') };
      },
    };
  }
  if (hasLuajit && existsSync(flattenLua) && existsSync(catalogPath)) {
    return {
      name: 'luajit runtime/lua/usc-flatten.lua',
      run: (cwd, files) => {
        const r = spawnSync('luajit', [flattenLua, '--catalog', catalogPath, files.join(',')], { cwd, encoding: 'utf8' });
        return { ok: r.status === 0, out: r.status === 0 ? r.stdout : (r.stderr.split('\n')[0] ?? '') };
      },
    };
  }
  return undefined;
}

const rt = runner();
const catalog = existsSync(catalogPath) ? CatalogSchema.parse(JSON.parse(readFileSync(catalogPath, 'utf8'))) : undefined;

const fileKeys = fileConfigKeys(catalogPath);

async function ours(cwd: string, files: string[], problems: string[] = []): Promise<{ ok: boolean; out: string }> {
  const r = await flattenFiles(files, nodeFiles(cwd), { catalog, readable: nodeReadable(cwd) });
  const first = r.diagnostics.find((d) => d.severity === 'error');
  if (first !== undefined || r.flat === undefined) return { ok: false, out: first === undefined ? '' : formatDiagnostic(first) };
  // what the reference checker (written from the rule book alone) finds wrong with it
  problems.push(...referenceProblems(files, r.files, r.flat, fileKeys));
  return { ok: true, out: flatToJson(r.flat) };
}

/** Every case: the vectors (their args) and the usc files under examples/ (alone, and systems with their deploy.usc). */
function cases(): { name: string; cwd: string; files: string[] }[] {
  const out: { name: string; cwd: string; files: string[] }[] = [];
  const vdir = join(repo, 'shared-schema/vectors');
  if (existsSync(vdir)) {
    for (const n of readdirSync(vdir).sort()) {
      const dir = join(vdir, n);
      // A vector with a catalog of its own checks compose() alone: the runtime has only its real modules (vectors.sh skips it too).
      if (!statSync(dir).isDirectory() || existsSync(join(dir, 'catalog'))) continue;
      const args = existsSync(join(dir, 'args')) ? readFileSync(join(dir, 'args'), 'utf8').trim() : 'system.usc';
      out.push({ name: `vector ${n}`, cwd: dir, files: args.split(',') });
    }
  }
  const walk = (d: string): string[] =>
    readdirSync(d)
      .sort()
      .flatMap((n) => (statSync(join(d, n)).isDirectory() ? walk(join(d, n)) : n.endsWith('.usc') || n.endsWith('.json') ? [join(d, n)] : []));
  const ex = join(repo, 'examples');
  if (existsSync(ex)) {
    // examples/out-of-tree-block imports a module built outside this tree (its
    // own catalog, docs/install.md): not in examples/catalog.json, and not on
    // the runtime's module path; packaging_out_of_tree runs it.
    const outOfTree = join(ex, 'out-of-tree-block');
    for (const f of walk(ex)) {
      if (f === catalogPath || f.startsWith(outOfTree + '/')) continue;
      const rel = relative(repo, f);
      out.push({ name: `example ${rel}`, cwd: repo, files: [rel] });
      const deploy = join(dirname(f), 'deploy.usc');
      if (!f.endsWith('deploy.usc') && existsSync(deploy)) {
        out.push({ name: `example ${rel} + deploy.usc`, cwd: repo, files: [rel, relative(repo, deploy)] });
      }
    }
  }
  return out;
}

describe('compose() against the runtime flattener', () => {
  if (rt === undefined) {
    unavailable('needs build/bin/ubx-launch (or luajit and runtime/lua/usc-flatten.lua): not found, comparison skipped');
    return;
  }
  console.log(`comparing compose() with ${rt.name}`);
  for (const c of cases()) {
    it(c.name, async () => {
      const theirs = rt.run(c.cwd, c.files);
      const problems: string[] = [];
      const mine = await ours(c.cwd, c.files, problems);
      expect(mine).toEqual(theirs);
      expect(problems).toEqual([]);
    });
  }
});

/*
 * Differential test: random three-file models, written as usc, flattened by
 * both; every flat model also held to the reference checker.
 */

const blockName = fc.constantFrom('a', 'b', 'c', 'trig');
const typeOf: Record<string, string> = { a: 'ubx/math_double', b: 'ubx/math_double', c: 'ubx/random', trig: 'ubx/trig' };

/** One level: all four blocks with their required configs, then random extras (refs may point down). */
function level(refPrefixes: readonly string[]): fc.Arbitrary<System> {
  const localRef = fc.tuple(fc.constantFrom(...refPrefixes), blockName).map(([w, n]) => `${w}${n}`);
  const base = [
    { name: 'a', config: { func: 'sin' } },
    { name: 'b', config: { func: 'cos' } },
    { name: 'c', config: { min_max_config: { min: 0, max: 5 }, loglevel: 6 } },
    { name: 'trig', config: { loglevel: 6 } },
  ];
  return fc.record({
    imports: fc.constant(['stdtypes', 'math_double', 'random', 'trig']),
    blocks: fc.constant(['a', 'b', 'c', 'trig'].map((n) => ({ name: n, type: typeOf[n] as string }))),
    configurations: fc
      .array(
        fc.tuple(fc.constantFrom(...refPrefixes), blockName).chain(([w, n]) => {
          const configs: Record<string, fc.Arbitrary<Record<string, JsonValue>>> = {
            a: fc.oneof(fc.record({ func: fc.constantFrom('sin', 'cos', 'exp') }), fc.record({ mul: fc.double({ min: -3, max: 3, noNaN: true }) })),
            c: fc.record({ min_max_config: fc.record({ min: fc.constant(0), max: fc.integer({ min: 1, max: 9 }) }) }),
            trig: fc.record({ chain0: fc.array(fc.record({ b: localRef.map((r) => `#${r}`), num_steps: fc.constant(1) }), { maxLength: 2 }) }),
          };
          return fc.record({ name: fc.constant(`${w}${n}`), config: configs[n === 'b' ? 'a' : n] as fc.Arbitrary<Record<string, JsonValue>> });
        }),
        { maxLength: 4 },
      )
      .map((extra) => [...base, ...extra]),
    connections: fc.array(
      fc
        .tuple(fc.constantFrom(...refPrefixes), fc.constantFrom('a', 'b'), fc.constantFrom(...refPrefixes), fc.constantFrom('a', 'b'))
        .map(([w1, x, w2, y]) => ({ src: `${w1}${x}.y`, tgt: `${w2}${y}.x` })),
      { maxLength: 2 },
    ),
    remove: fc.oneof(
      { weight: 10, arbitrary: fc.constant({}) },
      { weight: 1, arbitrary: fc.record({ blocks: fc.tuple(localRef).map((r) => r) }) },
      {
        weight: 1,
        arbitrary: fc.record({
          configurations: fc
            .tuple(fc.record({ name: fc.constantFrom(...refPrefixes).map((w) => `${w}trig`), keys: fc.constant(['loglevel']) }, { requiredKeys: ['name'] }))
            .map((r) => r),
        }),
      },
    ),
    schedules: fc.array(fc.record({ trig: fc.constant('trig'), plugin: fc.constant('dataflow') }), { maxLength: 1 }),
  }) as fc.Arbitrary<System>;
}

const model = fc.record({
  root: level(['', '', 's/', 's/l/']),
  mid: level(['', '', 'l/']),
  leaf: level(['']),
  unnamed: fc.boolean(),
});

describe('compose() and the runtime flattener on random models', () => {
  if (rt === undefined) {
    unavailable('needs the runtime flattener: skipped');
    return;
  }
  it('agree byte for byte or on the first error line', async () => {
    const outcomes: boolean[] = [];
    const dir = mkdtempSync(join(tmpdir(), 'usc-diff-'));
    try {
      await fc.assert(
        fc.asyncProperty(model, async (m) => {
          const root: System = { ...m.root, subsystems: m.unnamed ? [{ name: 's', load: 'mid.usc' }, { load: 'leaf.usc' }] : { s: { load: 'mid.usc' } } };
          writeFileSync(join(dir, 'system.usc'), writeUsc(root));
          writeFileSync(join(dir, 'mid.usc'), writeUsc({ ...m.mid, subsystems: { l: { load: 'leaf.usc' } } }));
          writeFileSync(join(dir, 'leaf.usc'), writeUsc(m.leaf));
          const theirs = rt.run(dir, ['system.usc']);
          const problems: string[] = [];
          const mine = await ours(dir, ['system.usc'], problems);
          expect(mine).toEqual(theirs);
          expect(problems).toEqual([]);
          outcomes.push(theirs.ok);
        }),
        { numRuns: 200, seed: 20261212 },
      );
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
    const flat = outcomes.filter((ok) => ok).length;
    console.log(`random models: ${flat} flat models and ${outcomes.length - flat} first errors agree`);
    expect(flat).toBeGreaterThan(outcomes.length / 4);
  }, 120_000);
});
