import { describe, expect, it } from 'vitest';
import { exportedRoot } from './exportRoot.js';

describe('exportedRoot', () => {
  it("writes a root's relative loads as paths in the served tree, so UBX_USC_PATH finds them wherever the export is put", () => {
    const root = { subsystems: { basic: { load: 'robot_basic.usc' }, up: { load: '../flat/pid/system.usc' }, abs: { load: '/x/y.usc' } } };
    expect(exportedRoot(root, 'robot/robot_cart.usc').subsystems).toEqual({
      basic: { load: 'robot/robot_basic.usc' },
      up: { load: 'flat/pid/system.usc' },
      abs: { load: '/x/y.usc' },
    });
    expect(exportedRoot({ subsystems: [{ name: 'a', load: 'b.usc' }] }, 'd/r.usc').subsystems).toEqual([{ name: 'a', load: 'd/b.usc' }]);
    // a root at the top of the tree is written as it is
    const top = { subsystems: { basic: { load: 'robot/robot_basic.usc' } } };
    expect(exportedRoot(top, 'untitled.usc')).toBe(top);
  });
});
