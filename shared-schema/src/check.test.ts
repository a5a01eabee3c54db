import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { check, configFor } from './check.js';
import type { FlatModel } from './flat.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

const flat = (over: Partial<FlatModel>): FlatModel => ({
  version: 1,
  imports: ['stdtypes', 'random', 'trig', 'math_double', 'lfds_cyclic', 'cconst'],
  blocks: [],
  node_configurations: {},
  configurations: [],
  connections: [],
  ...over,
});

describe('catalog checks', () => {
  it('passes a correct model and checks values by type', () => {
    const ok = flat({
      blocks: [{ name: 'r', type: 'ubx/random', from: '' }],
      configurations: [{ name: 'r', config: { min_max_config: { min: 0, max: 10 } }, from: { min_max_config: '' } }],
    });
    expect(check(ok, catalog)).toEqual([]);
    const bad = flat({
      blocks: [{ name: 'r', type: 'ubx/random', from: '' }],
      configurations: [{ name: 'r', config: { min_max_config: { min: 2 ** 40, max: 'x' } }, from: { min_max_config: '' } }],
    });
    expect(check(bad, catalog).map((d) => d.message)).toEqual([
      "block 'r' (ubx/random): config 'min_max_config': at max: expected a number (int), got string",
    ]);
  });

  it('resolves counted configs and dynamic ports', () => {
    const trig = catalog.blocks.find((b) => b.type === 'ubx/trig')!;
    expect(configFor(trig, 'chain1', { num_chains: 2 })?.name).toBe('chain');
    expect(configFor(trig, 'chain01', { num_chains: 2 })).toBeUndefined();
    const m = flat({
      blocks: [
        { name: 'c', type: 'ubx/cconst', from: '' },
        { name: 'f', type: 'ubx/math_double', from: '' },
      ],
      configurations: [
        { name: 'c', config: { type_name: 'double', value: 1 }, from: { type_name: '', value: '' } },
        { name: 'f', config: { func: 'sin' }, from: { func: '' } },
      ],
      connections: [{ src: 'c.out', tgt: 'f.x', type: 'ubx/lfds_cyclic', config: {}, from: '' }],
    });
    expect(check(m, catalog)).toEqual([]);
    const noType = flat({ ...m, configurations: m.configurations.slice(1) });
    expect(check(noType, catalog).map((d) => d.message)).toContain("connection 'c.out' -> 'f.x': block 'c' (ubx/cconst) has no port 'out'");
  });
});
