import { describe, expect, it } from 'vitest';
import type { System } from '../system.js';
import { dropRefsTo, mapBlockRefs, tidyRemove } from './references.js';

const ROOT: System = {
  configurations: [
    { name: 'a', config: { target: '#b', list: ['#b', 'b'] } },
    {
      name: 't',
      config: {
        chain0: [
          { b: '#b', num_steps: 1 },
          { b: '#m/x', num_steps: 2 },
        ],
        chain1: [{ b: '#b' }],
      },
    },
  ],
  connections: [
    { src: 'b.out', tgt: 'm/x.in', type: 'ubx/lfds_cyclic', config: { buffer_len: 2 } },
    { src: 'b.out', type: 'ubx/mqueue' },
    { src: 'c.o', tgt: 'a.i' },
  ],
  schedules: [{ trig: 't', plugin: 'dataflow', blocks: ['b', 'c'] }],
  remove: { blocks: ['m/y'], connections: [{ src: 'm/x.o', tgt: 'b.i' }], configurations: [{ name: 'm/x', keys: ['k'] }] },
};

describe('block references of a root', () => {
  it('renames every reference: configuration names, #values, chain entries, connection ends, schedules, removes', () => {
    const r = mapBlockRefs(ROOT, (b) => (b === 'b' ? 'bee' : b));
    expect(r.configurations).toEqual([
      { name: 'a', config: { target: '#bee', list: ['#bee', 'b'] } },
      {
        name: 't',
        config: {
          chain0: [
            { b: '#bee', num_steps: 1 },
            { b: '#m/x', num_steps: 2 },
          ],
          chain1: [{ b: '#bee' }],
        },
      },
    ]);
    expect(r.connections?.map((c) => [c.src, c.tgt])).toEqual([
      ['bee.out', 'm/x.in'],
      ['bee.out', undefined],
      ['c.o', 'a.i'],
    ]);
    expect(r.connections?.[0]).toEqual({ src: 'bee.out', tgt: 'm/x.in', type: 'ubx/lfds_cyclic', config: { buffer_len: 2 } });
    expect(r.schedules).toEqual([{ trig: 't', plugin: 'dataflow', blocks: ['bee', 'c'] }]);
    expect(r.remove?.connections).toEqual([{ src: 'm/x.o', tgt: 'bee.i' }]);
  });
  it('drops what refers to a block or to anything below a mount path', () => {
    const r = dropRefsTo(ROOT, 'm');
    expect(r.configurations?.[1]?.config['chain0']).toEqual([{ b: '#b', num_steps: 1 }]);
    expect(r.connections?.map((c) => c.src)).toEqual(['b.out', 'c.o']);
    expect(r.remove).toBeUndefined();
    const b = dropRefsTo(ROOT, 'b');
    expect(b.configurations?.[1]?.config).toEqual({ chain0: [{ b: '#m/x', num_steps: 2 }], chain1: [] });
    expect(b.schedules).toEqual([{ trig: 't', plugin: 'dataflow', blocks: ['c'] }]);
    expect(b.remove).toEqual({ blocks: ['m/y'], configurations: [{ name: 'm/x', keys: ['k'] }] });
  });
  it('tidies a remove section down to what it holds', () => {
    expect(tidyRemove({ blocks: [], connections: [] })).toBeUndefined();
    expect(tidyRemove({ blocks: ['x'], configurations: [] })).toEqual({ blocks: ['x'] });
  });
});
