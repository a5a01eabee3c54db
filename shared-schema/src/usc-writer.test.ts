import { cpSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { JsonValue } from './canonical.js';
import { CatalogSchema } from './catalog.js';
import { memoryFiles } from './paths.js';
import { normalizeSystem, SystemSchema, type System } from './system.js';
import { readModel } from './usc-reader.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles } from './node/files.js';
import { luaString, writeJsonModel, writeUsc } from './usc-writer.js';
import { validateShape } from './validate.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

async function readBack(text: string): Promise<System> {
  const r = await readModel(['system.usc'], memoryFiles({ 'system.usc': text, 'lib/x.usc': 'return bd.system {}' }));
  expect(r.diagnostics).toEqual([]);
  return r.files['system.usc']!.system;
}

describe('usc writer', () => {
  it('writes readable Lua with a stable layout', () => {
    const text = writeUsc({
      imports: ['stdtypes'],
      subsystems: { b: { load: 'lib/x.usc' }, a: { blocks: [] } },
      blocks: [{ name: 'rnd', type: 'ubx/random' }],
      configurations: [{ name: 'rnd', config: { min_max_config: { min: 0, max: 10 }, 'odd key': 'x"y' } }],
      connections: [{ src: 'rnd.rnd', type: 'ubx/mqueue' }],
    });
    expect(text).toBe(`local bd = require("blockdiagram")

return bd.system {
  imports = { "stdtypes" },
  subsystems = {
    a = bd.system {
      blocks = {},
    },
    b = bd.load("lib/x.usc"),
  },
  blocks = {
    { name = "rnd", type = "ubx/random" },
  },
  configurations = {
    { name = "rnd", config = { min_max_config = { max = 10, min = 0 }, ["odd key"] = "x\\"y" } },
  },
  connections = {
    { src = "rnd.rnd", type = "ubx/mqueue" },
  },
}
`);
  });

  it('escapes control characters so that Lua reads them back', () => {
    expect(luaString('a\u0001\n\\')).toBe('"a\\001\\n\\\\"');
  });

  it('round-trips generated systems through the sandboxed reader', async () => {
    await fc.assert(
      fc.asyncProperty(systemArb, async (system) => {
        expect(validateShape(system).diagnostics).toEqual([]);
        expect(SystemSchema.safeParse(system).success).toBe(true);
        const back = await readBack(writeUsc(system));
        expect(normalizeSystem(back)).toEqual(normalizeSystem(system));
      }),
      { numRuns: 40 },
    );
  });
});

const name = fc.stringMatching(/^[A-Za-z_][A-Za-z0-9_-]{0,6}$/);
const text = fc.string({ unit: 'binary', maxLength: 8 });
const hashFree = text.filter((s) => !s.startsWith('#'));
const leaf: fc.Arbitrary<JsonValue> = fc.oneof(
  hashFree,
  fc.boolean(),
  fc.double({ noNaN: true, noDefaultInfinity: true }),
  fc.integer(),
  name.map((n) => `#${n}`),
);
const value: fc.Arbitrary<JsonValue> = fc.letrec<{ v: JsonValue }>((tie) => ({
  v: fc.oneof(
    { depthSize: 'small', withCrossShrink: true },
    leaf,
    fc.array(tie('v'), { minLength: 1, maxLength: 3 }),
    fc.dictionary(text, tie('v'), { minKeys: 1, maxKeys: 3 }),
  ),
})).v;
const configMap = fc.dictionary(text, value, { maxKeys: 3 });
const ref = fc.array(name, { minLength: 1, maxLength: 2 }).map((p) => p.join('/'));
const port = fc.tuple(ref, fc.option(name, { nil: undefined })).map(([b, p]) => (p === undefined ? b : `${b}.${p}`));

const systemArb: fc.Arbitrary<System> = fc.letrec<{ s: System }>((tie) => ({
  s: fc.record(
    {
      imports: fc.array(name, { maxLength: 3 }),
      subsystems: fc.oneof(
        fc.dictionary(name, fc.oneof(fc.constant({ load: 'lib/x.usc' }), tie('s')), { maxKeys: 2 }),
        fc.array(fc.record({ load: fc.constant('lib/x.usc') }), { maxLength: 2 }),
      ),
      blocks: fc.uniqueArray(fc.record({ name, type: fc.constantFrom('ubx/random', 'ubx/trig', 'my type') }), {
        selector: (b) => b.name,
        maxLength: 3,
      }),
      node_configurations: fc.dictionary(name, fc.record({ type: name, config: value }), { maxKeys: 2 }),
      configurations: fc.array(fc.record({ name: ref, config: configMap }), { maxLength: 3 }),
      connections: fc.array(
        fc.record({ src: port, tgt: port, type: fc.option(name, { nil: undefined }), config: fc.option(configMap, { nil: undefined }) }).map((c) => {
          const out: Record<string, unknown> = { src: c.src, tgt: c.tgt };
          if (c.type !== undefined) out['type'] = c.type;
          if (c.config !== undefined) out['config'] = c.config;
          return out as System['connections'] extends (infer T)[] | undefined ? T : never;
        }),
        { maxLength: 3 },
      ),
      remove: fc.record(
        {
          blocks: fc.array(ref, { maxLength: 2 }),
          connections: fc.array(fc.record({ src: port, tgt: port }), { maxLength: 2 }),
          configurations: fc.array(
            fc.record(
              {
                name: ref,
                keys: fc.array(
                  text.filter((s) => s !== ''),
                  { minLength: 1, maxLength: 2 },
                ),
              },
              { requiredKeys: ['name'] },
            ),
            { maxLength: 2 },
          ),
        },
        { requiredKeys: [] },
      ),
      schedules: fc.array(
        fc.record({ trig: ref, plugin: fc.constant('dataflow'), blocks: fc.array(ref, { minLength: 1, maxLength: 2 }) }, { requiredKeys: ['trig', 'plugin'] }),
        { maxLength: 2 },
      ),
    },
    { requiredKeys: [] },
  ),
})).s;

describe('usc writer on the vectors', () => {
  it('rewrites every input file of every vector without changing the flat model', async () => {
    const vectors = resolve(dirname(fileURLToPath(import.meta.url)), '../vectors');
    const work = mkdtempSync(join(tmpdir(), 'usc-rewrite-'));
    let checked = 0;
    try {
      for (const name of readdirSync(vectors).sort()) {
        const src = join(vectors, name);
        if (!statSync(src).isDirectory() || !existsSync(join(src, 'expected.json'))) continue;
        const dir = join(work, name);
        cpSync(src, dir, { recursive: true });
        const args = existsSync(join(src, 'args')) ? readFileSync(join(src, 'args'), 'utf8').trim().split(',') : ['system.usc'];
        const read = await readModel(args, nodeFiles(dir));
        expect(read.diagnostics).toEqual([]);
        for (const f of Object.values(read.files)) {
          writeFileSync(join(dir, f.path), f.kind === 'usc' ? writeUsc(f.system) : writeJsonModel(f.system));
        }
        // with the catalog the vector is made with (it resolves input file paths, rule book 4.9): its own `catalog` file, else the examples'
        const own = existsSync(join(src, 'catalog')) ? resolve(src, readFileSync(join(src, 'catalog'), 'utf8').trim()) : undefined;
        const cat = own === undefined ? catalog : CatalogSchema.parse(JSON.parse(readFileSync(own, 'utf8')));
        const r = await flattenFiles(args, nodeFiles(dir), { catalog: cat });
        expect(r.flat === undefined ? r.diagnostics : flatToJson(r.flat), name).toEqual(readFileSync(join(src, 'expected.json'), 'utf8'));
        checked++;
      }
    } finally {
      rmSync(work, { recursive: true, force: true });
    }
    expect(checked).toBeGreaterThan(20);
  });
});
