import { describe, expect, it } from 'vitest';
import { mountableExamples, paletteGroups } from './paletteGroups';

const block = (type: string, module: string, doc = '') => ({ type, module, kind: 'cblock' as const, attrs: [], ports: [], configs: [], doc });
const catalog = {
  version: 1 as const,
  types: [],
  blocks: [block('ubx/trig', 'trig'), block('ubx/random', 'random', 'uniform random numbers'), block('ubx/ptrig', 'ptrig'), block('my/x', 'random')],
};

describe('paletteGroups', () => {
  it('groups the block types by module, both sorted', () => {
    expect(paletteGroups(catalog, '').map(([m, bs]) => [m, bs.map((b) => b.type)])).toEqual([
      ['ptrig', ['ubx/ptrig']],
      ['random', ['my/x', 'ubx/random']],
      ['trig', ['ubx/trig']],
    ]);
  });
  it('searches type, module and doc', () => {
    expect(paletteGroups(catalog, 'TRIG').map(([m]) => m)).toEqual(['ptrig', 'trig']);
    expect(paletteGroups(catalog, 'uniform').flatMap(([, bs]) => bs.map((b) => b.type))).toEqual(['ubx/random']);
    expect(paletteGroups(undefined, '')).toEqual([]);
  });
  it('offers the example systems to mount, not deploy files', () => {
    expect(mountableExamples(['a/system.usc', 'a/deploy.usc', 'b.json', 'c/x.usc'])).toEqual(['a/system.usc', 'c/x.usc']);
  });
});
