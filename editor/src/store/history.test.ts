import { describe, expect, it } from 'vitest';
import { emptyHistory, HISTORY_LIMIT, recorded, redone, undone } from './history';

describe('history', () => {
  it('undoes and redoes in order; a new command drops what could be redone', () => {
    let h = recorded(recorded(emptyHistory<string>(), 'a'), 'b');
    const u1 = undone(h, 'c');
    expect(u1?.snapshot).toBe('b');
    const u2 = u1 && undone(u1.history, 'b');
    expect(u2?.snapshot).toBe('a');
    expect(u2 && undone(u2.history, 'a')).toBeUndefined();
    const r = u2 && redone(u2.history, 'a');
    expect(r?.snapshot).toBe('b');
    h = recorded(r?.history ?? h, 'b');
    expect(h.future).toEqual([]);
    expect(redone(h, 'x')).toBeUndefined();
  });
  it('keeps at most HISTORY_LIMIT snapshots', () => {
    let h = emptyHistory<number>();
    for (let i = 0; i < HISTORY_LIMIT + 5; i++) h = recorded(h, i);
    expect(h.past).toHaveLength(HISTORY_LIMIT);
    expect(h.past[0]).toBe(5);
  });
});
