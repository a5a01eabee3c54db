import { describe, expect, it } from 'vitest';
import { CanonicalJsonError, canonicalJson, compareBytes } from './canonical.js';

describe('canonicalJson', () => {
  it('sorts keys, writes empty containers as {} and numbers as String(n)', () => {
    expect(canonicalJson({ b: 1, a: [], c: {}, d: [0.5, 1e21, 1e-7, -0, 3] })).toBe('{"a":{},"b":1,"c":{},"d":[0.5,1e+21,1e-7,0,3]}');
  });

  it('escapes strings as JSON.stringify does and writes null ends', () => {
    expect(canonicalJson({ s: 'a"b\\\n\u0001é', t: null, u: undefined })).toBe('{"s":"a\\"b\\\\\\n\\u0001é","t":null}');
  });

  it('refuses NaN and infinities with the JSON path', () => {
    expect(() => canonicalJson({ a: [1, NaN] })).toThrow(CanonicalJsonError);
    expect(() => canonicalJson({ a: [1, Infinity] })).toThrow('$.a[1]');
  });

  it('orders keys by UTF-8 bytes, not UTF-16 units', () => {
    const astral = '\u{1F600}';
    const highBmp = '\uFF01';
    expect(compareBytes(highBmp, astral)).toBeLessThan(0);
    expect(canonicalJson({ [astral]: 1, [highBmp]: 2, a: 3 })).toBe(`{"a":3,"${highBmp}":2,"${astral}":1}`);
    expect(compareBytes('ab', 'a')).toBeGreaterThan(0);
    expect(compareBytes('a', 'a')).toBe(0);
  });
});
