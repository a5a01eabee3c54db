import { describe, expect, it } from 'vitest';
import { isNameTaken, isOwnBlock, mountNames, withImports } from './context.js';

const flat = {
  version: 1 as const,
  imports: [],
  node_configurations: {},
  configurations: [],
  connections: [],
  blocks: [
    { name: 'a', type: 'x', from: '' },
    { name: 'u', type: 'x', from: '' },
  ],
};

describe('edit context', () => {
  it('tells own blocks from those an unnamed merge brings, and knows the mounts in either form', () => {
    const root = { blocks: [{ name: 'a', type: 'x' }], subsystems: [{ load: 'merged.usc' }, { name: 'm', load: 'm.usc' }] };
    expect([isOwnBlock(root, 'a'), isOwnBlock(root, 'u')]).toEqual([true, false]);
    expect(mountNames(root)).toEqual(['m']);
    expect(mountNames({ subsystems: { p: { load: 'p.usc' }, q: { blocks: [] } } })).toEqual(['p', 'q']);
    expect(['a', 'u', 'm', 'z'].map((n) => isNameTaken({ root, flat }, n))).toEqual([true, true, true, false]);
  });
  it('adds imports once, in the order written', () => {
    expect(withImports({ imports: ['trig'] }, ['random', 'trig', 'random', ''])).toEqual({ imports: ['trig', 'random'] });
    const same = { imports: ['trig'] };
    expect(withImports(same, ['trig'])).toBe(same);
  });
});
