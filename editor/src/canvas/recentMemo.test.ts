import { describe, expect, it } from 'vitest';
import { recentMemo } from './recentMemo';

describe('recentMemo', () => {
  it('answers the value made for the same inputs (by identity) among the last calls, and makes it again once forgotten', () => {
    const memo = recentMemo<{ n: number }>(2);
    const a = {};
    const b = {};
    const c = {};
    let made = 0;
    const make = () => ({ n: ++made });
    const first = memo([a, 1], make);
    expect(memo([a, 1], make)).toBe(first);
    const second = memo([b, 1], make);
    expect(memo([a, 1], make)).toBe(first);
    expect(memo([{}, 1], make)).not.toBe(first);
    memo([c, 1], make);
    expect(memo([b, 1], make)).not.toBe(second);
    expect(memo([a, 2], make).n).toBe(made);
  });
});
