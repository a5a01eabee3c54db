import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { validate, validateShape } from './validate.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

describe('validateShape', () => {
  it('gives the exact path of the offending item', () => {
    const r = validateShape({ configurations: [{ name: 'a', config: {} }, { name: 'b', config: {} }, { name: 'c', config: { min_max_config: null } }] });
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
