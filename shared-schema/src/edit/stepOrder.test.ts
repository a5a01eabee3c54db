import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import { stepOrder } from './stepOrder.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));

const chain = (...blocks: (string | [string, number])[]) =>
  blocks.map((b) => (typeof b === 'string' ? { b: `#${b}`, num_steps: 1 } : { b: `#${b[0]}`, num_steps: b[1] }));
const model = (blocks: [string, string][], chains: Record<string, ReturnType<typeof chain>>): FlatModel => ({
  version: 1,
  imports: [],
  node_configurations: {},
  connections: [],
  blocks: blocks.map(([name, type]) => ({ name, type, from: name.includes('/') ? name.slice(0, name.lastIndexOf('/')) : '' })),
  configurations: Object.entries(chains).map(([name, c]) => ({ name, config: { chain0: c }, from: { chain0: '' } })),
});

describe('stepOrder', () => {
  it('numbers the blocks one cycle of the top trig steps, following the trigs it steps in place (robot_cart)', () => {
    const flat = model(
      [
        ['trig', 'ubx/trig'],
        ['cart_tj', 'ubx/cart_trajgen'],
        ['basic/trig', 'ubx/trig'],
        ['basic/robot_drv', 'ubx/robot_sim'],
        ['basic/kin', 'ubx/kinematics'],
      ],
      { trig: chain('cart_tj', 'basic/trig'), 'basic/trig': chain('basic/robot_drv', 'basic/kin') },
    );
    const order = stepOrder(flat, catalog);
    expect(order.tops).toEqual(['trig']);
    expect(order.relations).toEqual([
      { trig: 'basic/trig', block: 'basic/robot_drv', num_steps: 1 },
      { trig: 'basic/trig', block: 'basic/kin', num_steps: 1 },
      { trig: 'trig', block: 'cart_tj', num_steps: 1 },
      { trig: 'trig', block: 'basic/trig', num_steps: 1 },
    ]);
    expect(Object.fromEntries([...order.steps].map(([b, at]) => [b, at.map((p) => `${p.top}:${p.index}`)]))).toEqual({
      cart_tj: ['trig:1'],
      'basic/trig': ['trig:2'],
      'basic/robot_drv': ['trig:3'],
      'basic/kin': ['trig:4'],
    });
  });
  it('gives a block stepped by two tops a position under each; an entry is one position whatever its num_steps', () => {
    const flat = model(
      [
        ['a', 'ubx/random'],
        ['b', 'ubx/random'],
        ['t1', 'ubx/trig'],
        ['t2', 'ubx/trig'],
      ],
      { t2: chain(['b', 3], 'a'), t1: chain('a') },
    );
    const order = stepOrder(flat, catalog);
    expect(order.tops).toEqual(['t1', 't2']);
    expect(order.steps.get('a')).toEqual([
      { top: 't1', index: 1 },
      { top: 't2', index: 2 },
    ]);
    expect(order.steps.get('b')).toEqual([{ top: 't2', index: 1 }]);
    expect(order.relations.find((r) => r.block === 'b')?.num_steps).toBe(3);
  });
  it('follows a cycle of trigs once, and a model without triggers has no steps', () => {
    const cyclic = model(
      [
        ['top', 'ubx/trig'],
        ['x', 'ubx/trig'],
        ['y', 'ubx/trig'],
      ],
      { top: chain('x'), x: chain('y'), y: chain('x') },
    );
    expect([...stepOrder(cyclic, catalog).steps].map(([b, at]) => [b, at.map((p) => p.index)])).toEqual([
      ['x', [1, 3]],
      ['y', [2]],
    ]);
    expect(stepOrder(model([['a', 'ubx/random']], {}), catalog)).toEqual({ tops: [], relations: [], steps: new Map() });
  });
});
