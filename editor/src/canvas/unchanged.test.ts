import { describe, expect, it } from 'vitest';
import { keepUnchanged } from './unchanged';

describe('keepUnchanged', () => {
  it('keeps the objects of equal elements and takes the changed ones', () => {
    const prev = [
      { id: 'a', p: { x: 1 } },
      { id: 'b', p: { x: 2 } },
    ];
    const next = [
      { id: 'a', p: { x: 1 } },
      { id: 'b', p: { x: 3 } },
    ];
    const out = keepUnchanged(prev, next);
    expect(out[0]).toBe(prev[0]);
    expect(out[1]).toBe(next[1]);
  });
  it('answers the same array when nothing changed, a new one when an element came or went', () => {
    const prev = [{ id: 'a', p: [1, 2] }];
    expect(keepUnchanged(prev, [{ id: 'a', p: [1, 2] }])).toBe(prev);
    expect(
      keepUnchanged(prev, [
        { id: 'a', p: [1, 2] },
        { id: 'b', p: [] },
      ]),
    ).toHaveLength(2);
    expect(keepUnchanged(prev, [])).toEqual([]);
  });
});
