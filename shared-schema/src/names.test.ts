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
