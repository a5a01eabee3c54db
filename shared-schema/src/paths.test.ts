import { describe, expect, it } from 'vitest';
import { dirName, joinPath, memoryFiles, normalizePath, resolveLoad } from './paths.js';

describe('paths', () => {
  it('normalizes as the rule book says', () => {
    expect(normalizePath('./a.usc')).toBe('a.usc');
    expect(normalizePath('a//b/./c/../d.usc')).toBe('a/b/d.usc');
    expect(normalizePath('../x/../../y')).toBe('../../y');
    expect(normalizePath('/a/../../b')).toBe('/b');
    expect(dirName('a/b.usc')).toBe('a');
    expect(dirName('b.usc')).toBe('');
    expect(joinPath('lib', '../x.usc')).toBe('x.usc');
    expect(normalizePath('./')).toBe('');
  });

  it('resolves bd.load relative to the caller, then along the search path', () => {
    const files = memoryFiles({ 'lib/a.usc': 'A', 'sys/b.usc': 'B', 'lib/b.usc': 'LB' });
    expect(resolveLoad('a.usc', 'lib/root.usc', files)).toEqual({ path: 'lib/a.usc', text: 'A' });
    expect(resolveLoad('b.usc', 'root.usc', files, ['', 'sys', 'lib'])).toEqual({ path: 'sys/b.usc', text: 'B' });
    expect(resolveLoad('c.usc', 'root.usc', files, ['sys'])).toBeUndefined();
  });
});
