import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema, configNames, findBlockType, hasAttr, portShape } from './catalog.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

describe('block catalog', () => {
  it('reads the runtime catalog', () => {
    const ptrig = findBlockType(catalog, 'ubx/ptrig')!;
    expect(hasAttr(ptrig, 'active')).toBe(true);
    expect(hasAttr(findBlockType(catalog, 'ubx/trig')!, 'active')).toBe(false);
  });

  it('applies the dynamics: count_config, type_config, len_config', () => {
    const trig = findBlockType(catalog, 'ubx/trig')!;
    expect(configNames(trig, {}).has('chain0')).toBe(true);
    expect(configNames(trig, { num_chains: 2 }).has('chain1')).toBe(true);
    expect(configNames(trig, {}).has('chain1')).toBe(false);
    const cconst = findBlockType(catalog, 'ubx/cconst')!;
    expect(configNames(cconst, {}).has('value')).toBe(false);
    expect(configNames(cconst, { type_name: 'double' }).has('value')).toBe(true);
    const out = cconst.ports.find((p) => p.name === 'out')!;
    expect(portShape(out, 'out', {})).toBeUndefined();
    expect(portShape(out, 'out', { type_name: 'double', data_len: 3 })).toEqual({ type: 'double', len: 3 });
  });

  it('refuses a catalog of another version', () => {
    expect(CatalogSchema.safeParse({ version: 2, blocks: [] }).success).toBe(false);
  });
});
