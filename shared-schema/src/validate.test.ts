import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { SystemSchema } from './system.js';
import { validate, validateShape } from './validate.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

describe('validateShape', () => {
  it('gives the exact path of the offending item', () => {
    const r = validateShape({
      configurations: [
        { name: 'a', config: {} },
        { name: 'b', config: {} },
        { name: 'c', config: { min_max_config: null } },
      ],
    });
    expect(r.system).toBeUndefined();
    expect(r.diagnostics.map((d) => [d.code, d.path, d.jsonPath, d.message])).toEqual([
      ['bad-value', 'configurations[2].config.min_max_config', '$.configurations[2].config.min_max_config', 'invalid value of type null'],
    ]);
  });

  it('reports Lua paths 1-based with the element line', () => {
    const text = 'return bd.system {\n  blocks = {\n    { name = "a", typ = "x" },\n  },\n}';
    const r = validateShape({ blocks: [{ name: 'a', typ: 'x' }] }, { mode: 'lua', file: 's.usc', text });
    expect(r.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["s.usc:3: blocks[1].typ: unknown key 'typ'", "s.usc:3: blocks[1]: missing key 'type'"]);
  });

  it('returns the normalized system when valid', () => {
    expect(validateShape({ blocks: {}, subsystems: { a: { load: 'a.usc' } } }).system).toEqual({ blocks: [], subsystems: { a: { load: 'a.usc' } } });
  });
});

describe('validate with a catalog', () => {
  it('checks block types and config names of the system itself', () => {
    const ds = validate(
      {
        blocks: [
          { name: 'r', type: 'ubx/random' },
          { name: 'k', type: 'ubx/nope' },
        ],
        configurations: [{ name: 'r', config: { min_max_config: { min: 0, max: 1 }, maxx: 2 } }],
      },
      catalog,
    );
    expect(ds.map((d) => [d.code, d.path, d.message])).toEqual([
      ['unknown-block-type', 'blocks[1].type', "block 'k': unknown block type 'ubx/nope'"],
      ['unknown-config', 'configurations[0].config.maxx', "block 'r' (ubx/random): unknown config 'maxx'"],
    ]);
    expect(validate({ blocks: [{ name: 'r', type: 'ubx/trig' }] }, catalog)).toEqual([]);
  });
});

describe('validateShape and the Zod schema', () => {
  it('never throw, and what validateShape accepts the Zod SystemSchema accepts too', () => {
    // Mostly well-formed, now and then junk: both sides of the implication get exercised.
    const junk = fc.jsonValue({ maxDepth: 2 });
    const mostly = <T>(good: fc.Arbitrary<T>): fc.Arbitrary<unknown> => fc.oneof({ weight: 30, arbitrary: good }, { weight: 1, arbitrary: junk });
    const name = mostly(fc.stringMatching(/^[A-Za-z_][A-Za-z0-9_-]{0,4}$/));
    const ref = mostly(fc.stringMatching(/^[a-z]{1,3}(\/[a-z]{1,3})?(\.[a-z]{1,3})?$/));
    const blockRef = mostly(fc.stringMatching(/^[a-z]{1,3}(\/[a-z]{1,3})?$/));
    const value = fc.oneof(fc.string(), fc.integer(), fc.boolean(), fc.array(fc.integer(), { minLength: 1 }));
    const raw = fc.record(
      {
        imports: mostly(fc.array(fc.string())),
        blocks: mostly(fc.uniqueArray(fc.record({ name, type: mostly(fc.string()) }), { selector: (b) => JSON.stringify(b.name), maxLength: 3 })),
        node_configurations: mostly(fc.dictionary(fc.stringMatching(/^[a-z]{1,4}$/), fc.record({ type: fc.string(), config: value }))),
        configurations: mostly(fc.array(fc.record({ name: blockRef, config: mostly(fc.dictionary(fc.string(), value)) }), { maxLength: 3 })),
        connections: mostly(fc.array(fc.record({ src: ref, tgt: ref, type: mostly(fc.string()) }), { maxLength: 3 })),
        remove: mostly(
          fc.record({ blocks: fc.array(blockRef), configurations: fc.array(fc.record({ name: blockRef, keys: fc.array(fc.string()) })) }, { requiredKeys: [] }),
        ),
        schedules: mostly(fc.array(fc.record({ trig: blockRef, plugin: fc.string() }), { maxLength: 2 })),
        subsystems: mostly(fc.dictionary(fc.stringMatching(/^[a-z]{1,4}$/), fc.oneof(fc.record({ load: fc.string() }), fc.constant({})))),
      },
      { requiredKeys: [] },
    );
    let accepted = 0;
    fc.assert(
      fc.property(raw, (r) => {
        const shape = validateShape(r);
        if (shape.system !== undefined) {
          accepted++;
          expect(SystemSchema.safeParse(shape.system).success).toBe(true);
        } else expect(shape.diagnostics.length).toBeGreaterThan(0);
      }),
      { numRuns: 500, seed: 7 },
    );
    expect(accepted).toBeGreaterThan(10);
  });
});
