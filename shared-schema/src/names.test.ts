import { describe, expect, it } from 'vitest';
import { isValidName, joinFqn } from './names.js';

describe('names', () => {
  it('accepts the block-name grammar and refuses the rest', () => {
    expect(isValidName('cart_tj')).toBe(true);
    expect(isValidName('_x-1')).toBe(true);
    expect(isValidName('1abc')).toBe(false);
    expect(isValidName('a/b')).toBe(false);
    expect(isValidName('')).toBe(false);
  });

  it('joins a mount path and a name into a full name', () => {
    expect(joinFqn('', 'trig')).toBe('trig');
    expect(joinFqn('basic', 'kin')).toBe('basic/kin');
    expect(joinFqn('sub11/sub21', 'rnd')).toBe('sub11/sub21/rnd');
  });
});

import { isAtOrBelow, isBlockRef, parsePortRef, pathDepth } from './names.js';

describe('references', () => {
  it('parses block and port references', () => {
    expect(isBlockRef('basic/kin')).toBe(true);
    expect(isBlockRef('basic//kin')).toBe(false);
    expect(parsePortRef('basic/kin.cmd_vel')).toEqual({ block: 'basic/kin', port: 'cmd_vel' });
    expect(parsePortRef('fifo')).toEqual({ block: 'fifo', port: undefined });
    expect(parsePortRef('a.b.c')).toBeUndefined();
    expect(parsePortRef('a.')).toBeUndefined();
  });

  it('measures mount paths', () => {
    expect(pathDepth('')).toBe(0);
    expect(pathDepth('a/b')).toBe(2);
    expect(isAtOrBelow('a/b', 'a')).toBe(true);
    expect(isAtOrBelow('ab', 'a')).toBe(false);
    expect(isAtOrBelow('x', '')).toBe(true);
  });
});
