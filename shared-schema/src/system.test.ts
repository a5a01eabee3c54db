import { describe, expect, it } from 'vitest';
import { normalizeSystem, SystemSchema, systemMounts } from './system.js';

describe('SystemSchema', () => {
  it('accepts every key of composition.md section 1', () => {
    const r = SystemSchema.safeParse({
      imports: ['stdtypes'],
      subsystems: { basic: { load: 'robot_basic.usc' }, inline: { blocks: [] } },
      blocks: [{ name: 'cart_tj', type: 'cartesian_trajgen' }],
      node_configurations: { shared_limits: { type: 'struct limits', config: { vmax: 0.5 } } },
      configurations: [{ name: 'basic/kin', config: { model: 'robot_model2.urdf' } }],
      connections: [{ src: 'cart_tj.state', type: 'ubx/mqueue' }],
      remove: { blocks: ['basic/logger'], connections: [{ src: 'a.b', tgt: 'c.d' }], configurations: [{ name: 'basic/kin', keys: ['debug'] }] },
      schedules: [{ trig: 'trig', plugin: 'dataflow' }],
    });
    expect(r.success).toBe(true);
    expect(SystemSchema.safeParse({}).success).toBe(true);
  });

  it('refuses unknown keys everywhere', () => {
    expect(SystemSchema.safeParse({ blokcs: [] }).success).toBe(false);
    expect(SystemSchema.safeParse({ blocks: [{ name: 'a', type: 't', typo: 1 }] }).success).toBe(false);
    expect(SystemSchema.safeParse({ remove: { block: [] } }).success).toBe(false);
  });

  it('lists mounts of both forms and normalizes them', () => {
    expect(systemMounts({ subsystems: { b: { load: 'b.usc' }, a: {} } }).map((m) => m.name)).toEqual(['a', 'b']);
    expect(normalizeSystem({ subsystems: [{ name: 'b', load: 'b.usc' }, { load: 'u.usc' }] })).toEqual({
      subsystems: [{ load: 'u.usc' }, { name: 'b', load: 'b.usc' }],
    });
    expect(normalizeSystem({ subsystems: { b: { load: 'b.usc' } } })).toEqual(normalizeSystem({ subsystems: [{ name: 'b', load: 'b.usc' }] }));
  });
});
