import { describe, expect, it } from 'vitest';
import { printable } from './printable.js';

describe('printable', () => {
  it('writes control characters as \\ddd and leaves the rest', () => {
    expect(printable('a\u001b[31mred\u0007\n\tb')).toBe('a\\027[31mred\\007\\010\\009b');
    expect(printable('\u0000\u007f\u009b x é ✓')).toBe('\\000\\127\\194\\155 x é ✓');
    expect(printable(printable('\u001b'))).toBe('\\027');
  });
});
