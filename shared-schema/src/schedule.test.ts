import { describe, expect, it } from 'vitest';
import { dataflow } from './schedule.js';

const names = (r: ReturnType<typeof dataflow>): string[] => r.chain0.map((e) => e.b);

describe('dataflow', () => {
  it('runs each node after its feeders, ties in byte order', () => {
    const r = dataflow(
      ['c', 'b', 'a', 'd'],
      [
        ['c', 'a'],
        ['d', 'b'],
      ],
    );
    expect(names(r)).toEqual(['#c', '#a', '#d', '#b']);
    expect(r.ignored).toEqual([]);
    expect(r.chain0[0]).toEqual({ b: '#c', num_steps: 1 });
  });

  it('breaks a cycle at the node that sorts first and reports the ignored edges', () => {
    const r = dataflow(
      ['x', 'y', 'z'],
      [
        ['x', 'y'],
        ['y', 'z'],
        ['z', 'x'],
        ['y', 'x'],
      ],
    );
    expect(names(r)).toEqual(['#x', '#y', '#z']);
    expect(r.ignored).toEqual([
      ['y', 'x'],
      ['z', 'x'],
    ]);
  });

  it('ignores self edges, unknown nodes and duplicates', () => {
    const r = dataflow(
      ['a', 'a', 'b'],
      [
        ['a', 'a'],
        ['q', 'a'],
        ['b', 'a'],
        ['b', 'a'],
      ],
    );
    expect(names(r)).toEqual(['#b', '#a']);
    expect(dataflow([], []).chain0).toEqual([]);
  });
});
