import { describe, expect, it } from 'vitest';
import { joinFileValue } from './fileConfigs.js';
import type { System } from './system.js';

// The same cases as runtime/lua/tests/test_compose.lua's "file configs: the path rule".
describe('the path rule of input files (rule book 4.9)', () => {
  it('joins the folder of the file as the loader reached it with the value, normalized', () => {
    expect(joinFileValue('lib/arm.usc', 'models/a.urdf')).toBe('lib/models/a.urdf');
    expect(joinFileValue('arm.usc', './models/../a.urdf')).toBe('a.urdf');
    expect(joinFileValue('../lib/arm.usc', '../m.urdf')).toBe('../m.urdf');
    expect(joinFileValue('/opt/lib/arm.usc', 'm.urdf')).toBe('/opt/lib/m.urdf');
    expect(joinFileValue('/arm.usc', '../../m.urdf')).toBe('/m.urdf');
    expect(joinFileValue('a//b/./c.usc', 'm//x.urdf')).toBe('a/b/m/x.urdf');
  });
});

describe('rootInputFiles', () => {
  it('lists the input files the root itself names relatively, where the served tree holds them', async () => {
    const { readFileSync } = await import('node:fs');
    const { CatalogSchema } = await import('./catalog.js');
    const { rootInputFiles } = await import('./fileConfigs.js');
    const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../examples/catalog.json', import.meta.url), 'utf8')));
    const flat = {
      version: 1 as const,
      imports: [],
      blocks: [
        { name: 'basic/kin', type: 'ubx/kinematics', from: 'basic' },
        { name: 'k2', type: 'ubx/kinematics', from: '' },
      ],
      node_configurations: {},
      configurations: [],
      connections: [],
    };
    const root: System = {
      configurations: [
        { name: 'basic/kin', config: { model: './models/arm6.urdf', num_joints: 6 } },
        { name: 'k2', config: { model: '/abs/m.urdf' } },
      ],
    };
    expect(rootInputFiles(root, 'robot/robot_cart.usc', flat, catalog)).toEqual([{ path: 'models/arm6.urdf', served: 'robot/models/arm6.urdf' }]);
  });
});
