import { describe, expect, it } from 'vitest';
import { mergeCatalogs, parseCatalog } from './catalogs';

describe('catalogs', () => {
  it('parses a catalog and says why a text is none', () => {
    expect(parseCatalog('{"version":1,"blocks":[]}')).toEqual({ catalog: { version: 1, types: [], blocks: [] } });
    expect(parseCatalog('{"version":2,"blocks":[]}')).toMatchObject({ problem: expect.stringContaining('not a block catalog') });
    expect(parseCatalog('{')).toMatchObject({ problem: expect.any(String) });
  });
  it('merges the own catalog over the base: same names replaced, new ones added', () => {
    const base = {
      version: 1 as const,
      types: [{ name: 'int', kind: 'basic' }],
      blocks: [{ type: 'a', kind: 'cblock' as const, attrs: [], ports: [], configs: [], doc: 'old' }],
    };
    const own = {
      version: 1 as const,
      types: [],
      blocks: [
        { type: 'a', kind: 'cblock' as const, attrs: [], ports: [], configs: [], doc: 'new' },
        { type: 'b', kind: 'iblock' as const, attrs: [], ports: [], configs: [] },
      ],
    };
    const m = mergeCatalogs(base, own);
    expect(m.blocks.map((b) => [b.type, b.doc])).toEqual([
      ['a', 'new'],
      ['b', undefined],
    ]);
    expect(m.types).toEqual(base.types);
  });
});
