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

/** check() but its "stepped by no trigger" warnings: these models have no trigger (chains.test.ts and the vectors test those). */
const checkStepped = (m: FlatModel, c = catalog): ReturnType<typeof check> => check(m, c).filter((d) => d.code !== 'unstepped-block');

describe('catalog checks', () => {
  it('passes a correct model and checks values by type', () => {
    const ok = flat({
      blocks: [{ name: 'r', type: 'ubx/random', from: '' }],
      configurations: [{ name: 'r', config: { min_max_config: { min: 0, max: 10 } }, from: { min_max_config: '' } }],
    });
    expect(checkStepped(ok)).toEqual([]);
    const bad = flat({
      blocks: [{ name: 'r', type: 'ubx/random', from: '' }],
      configurations: [{ name: 'r', config: { min_max_config: { min: 2 ** 40, max: 'x' } }, from: { min_max_config: '' } }],
    });
    expect(checkStepped(bad).map((d) => d.message)).toEqual(["block 'r' (ubx/random): config 'min_max_config': at max: expected a number (int), got string"]);
  });

  it('gives each diagnostic its subject: the block and key, or the connection by its ends', () => {
    const bad = flat({
      blocks: [
        { name: 'r', type: 'ubx/random', from: '' },
        { name: 'f', type: 'ubx/math_double', from: '' },
      ],
      configurations: [
        { name: 'r', config: { maxx: 1 }, from: { maxx: '' } },
        { name: 'f', config: { func: 3 }, from: { func: '' } },
      ],
      connections: [{ src: 'r.rnd', tgt: 'f.x', type: 'ubx/lfds_cyclic', config: { buffer_size: 1 }, from: '' }],
    });
    expect(checkStepped(bad).map((d) => [d.code, d.subject])).toEqual([
      ['unknown-config', { block: 'r', key: 'maxx' }],
      ['required-config', { block: 'r', key: 'min_max_config' }],
      ['config-value', { block: 'f', key: 'func' }],
      ['port-mismatch', { connection: { src: 'r.rnd', tgt: 'f.x' } }],
    ]);
    const ibad = flat({
      ...bad,
      blocks: [{ name: 'f', type: 'ubx/math_double', from: '' }],
      configurations: [],
      connections: [{ src: 'f.y', tgt: null, type: 'ubx/mqueue', config: { blocking: -1 }, from: '' }],
    });
    expect(checkStepped(ibad).map((d) => [d.code, d.subject])).toEqual([
      ['required-config', { block: 'f', key: 'func' }],
      ['config-value', { connection: { src: 'f.y', tgt: null }, key: 'blocking' }],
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
    expect(checkStepped(m)).toEqual([]);
    const noType = flat({ ...m, configurations: m.configurations.slice(1) });
    expect(checkStepped(noType).map((d) => d.message)).toContain("connection 'c.out' -> 'f.x': block 'c' (ubx/cconst) has no port 'out'");
  });

  it('resolves a node configuration as a length, type or count config, as the launcher sets it', () => {
    const m = flat({
      blocks: [
        { name: 'c', type: 'ubx/cconst', from: '' },
        { name: 'f', type: 'ubx/math_double', from: '' },
        { name: 'g', type: 'ubx/math_double', from: '' },
        { name: 't', type: 'ubx/trig', from: '' },
      ],
      node_configurations: {
        len: { type: 'long', config: 3, from: '' },
        elem: { type: 'char', config: 'double', from: '' },
        n: { type: 'int', config: 2, from: '' },
      },
      configurations: [
        { name: 'c', config: { type_name: '&elem', data_len: '&len', value: [1, 2, 3] }, from: { type_name: '', data_len: '', value: '' } },
        { name: 'f', config: { func: 'sin', data_len: '&len', mul: [1, 2, 3, 4] }, from: { func: '', data_len: '', mul: '' } },
        { name: 'g', config: { func: 'cos', data_len: '&len' }, from: { func: '', data_len: '' } },
        { name: 't', config: { num_chains: '&n', chain1: [{ b: '#g', num_steps: 1 }] }, from: { num_chains: '', chain1: '' } },
      ],
      connections: [
        { src: 'c.out', tgt: 'f.x', type: 'ubx/lfds_cyclic', config: {}, from: '' },
        { src: 'f.y', tgt: 'g.x', type: 'ubx/lfds_cyclic', config: {}, from: '' },
      ],
    });
    expect(checkStepped(m).map((d) => d.message)).toEqual(["block 'f' (ubx/math_double): config 'mul': at most 3 values, got 4"]);
    // Of another type: the error at the key, nothing of what it shapes.
    const other = flat({
      ...m,
      node_configurations: {
        ...m.node_configurations,
        len: { type: 'int', config: 3, from: '' },
        elem: { type: 'struct ptrig_period', config: 'double', from: '' },
      },
    });
    expect(checkStepped(other).map((d) => d.message)).toEqual([
      "block 'c' (ubx/cconst): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
      "block 'c' (ubx/cconst): config 'type_name': node configuration '&elem' is of type 'struct ptrig_period', expected 'char'",
      "block 'f' (ubx/math_double): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
      "block 'g' (ubx/math_double): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
    ]);
  });
});
