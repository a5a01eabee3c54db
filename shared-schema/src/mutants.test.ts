// Mutants of every input file of every vector (each string literal
// replaced in turn, each table key renamed, as
// runtime/lua/tests/test_robustness.lua makes them),
// flattened by compose() and by the runtime's Lua flattener (one luajit
// process for all): the same flat bytes or the same first error line.
import { spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles } from './node/files.js';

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
}

function mutants(work: string): (Mutant & { name: string })[] {
  const out: (Mutant & { name: string })[] = [];
  for (const name of readdirSync(vectors).sort()) {
    const src = join(vectors, name);
    if (!statSync(src).isDirectory()) continue;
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

describe('mutants of the vectors', () => {
  if (!runnable) {
    it.skip('needs luajit, runtime/lua and examples/catalog.json: skipped', () => {});
    return;
  }
  it('give the same answer in compose() and in the runtime flattener', async () => {
    // Short paths: Lua shortens chunk names longer than about 60 characters.
    const work = mkdtempSync(join(tmpdir(), 'm-'));
    try {
      const all = mutants(work);
      const list = join(work, 'list');
      writeFileSync(list, `${all.map((m) => m.files.map((f) => join(m.dir, f)).join(',')).join('\n')}\n`);
      const r = spawnSync('luajit', [driver, luaDir, catalogPath, list], { encoding: 'utf8', maxBuffer: 1 << 28 });
      expect(r.status, r.stderr).toBe(0);
      const theirs = r.stdout.split('--end--\n').slice(0, -1);
      expect(theirs).toHaveLength(all.length);
      const catalog = CatalogSchema.parse(JSON.parse(readFileSync(catalogPath, 'utf8')));
      const differ: string[] = [];
      let knownDeviations = 0;
      for (const [i, m] of all.entries()) {
        const mine = await flattenFiles(m.files, nodeFiles(m.dir), { catalog });
        const first = mine.diagnostics.find((d) => d.severity === 'error');
        let ours = first === undefined && mine.flat !== undefined ? `OK\n${flatToJson(mine.flat)}` : `ERR\n${first === undefined ? '' : formatDiagnostic(first)}\n`;
        let expected = (theirs[i] as string).split(`${m.dir}/`).join('').split(m.dir).join('');
        // Table addresses differ between VMs; Lua's own errors differ in
        // wording between Lua 5.4 and LuaJIT (the rule book compares their
        // FILE:LINE only).
        const tables = (t: string): string => t.replace(/table: 0x[0-9a-f]+/g, 'table: 0x');
        [ours, expected] = [tables(ours), tables(expected)];
        if (first?.code === 'lua-error') [ours, expected] = [ours.replace(/^(ERR\n[^:]*:\d+:).*$/s, '$1'), expected.replace(/^(ERR\n[^:]*:\d+:).*$/s, '$1')];
        // Known runtime deviation (docs/composition-open-questions.md, 9):
        // the runtime's JSON mount names say `got table` for JSON null.
        if (ours !== expected && ours.replace(/got null\n$/, 'got table\n') === expected) {
          knownDeviations++;
          continue;
        }
        if (ours !== expected) differ.push(`${m.name}: runtime ${JSON.stringify(expected.trim().slice(0, 300))} ours ${JSON.stringify(ours.trim().slice(0, 300))}`);
      }
      if (process.env['USC_MUTANTS_REPORT'] !== undefined) writeFileSync(process.env['USC_MUTANTS_REPORT'], `${all.length} mutants\n${differ.join('\n')}\n`);
      if (knownDeviations > 0) console.log(`mutants: ${knownDeviations} of ${all.length} differ only by the known JSON null deviation`);
      expect(differ.slice(0, 10).join('\n')).toBe('');
      expect(all.length).toBeGreaterThan(2000);
    } finally {
      rmSync(work, { recursive: true, force: true });
    }
  }, 120_000);
});
