import { stepOrder, type FlatModel } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { layoutFlat, type CanvasNode } from './layout';
import { markSteps, stepBadge, triggerEdges } from './triggerMarks';

const entry = (b: string) => ({ b: `#${b}`, num_steps: 1 });
// robot_cart's shape: the top trig steps cart_tj and the subsystem's trig, which steps its two blocks.
const FLAT: FlatModel = {
  version: 1,
  imports: [],
  node_configurations: {},
  connections: [],
  blocks: [
    { name: 'basic/kin', type: 'ubx/kinematics', from: 'basic' },
    { name: 'basic/robot_drv', type: 'ubx/robot_sim', from: 'basic' },
    { name: 'basic/trig', type: 'ubx/trig', from: 'basic' },
    { name: 'cart_tj', type: 'ubx/cart_trajgen', from: '' },
    { name: 'trig', type: 'ubx/trig', from: '' },
  ],
  configurations: [
    { name: 'basic/trig', config: { chain0: [entry('basic/robot_drv'), entry('basic/kin')] }, from: { chain0: 'basic' } },
    { name: 'trig', config: { chain0: [entry('cart_tj'), entry('basic/trig')] }, from: { chain0: '' } },
  ],
};
const order = stepOrder(FLAT, undefined);
const steps = (nodes: CanvasNode[]) =>
  Object.fromEntries(nodes.flatMap((n) => (n.type === 'block' && n.data.step !== undefined ? [[n.data.name, n.data.step]] : [])));

describe('the step order on the canvas', () => {
  it('numbers each stepped block by its place in a cycle of the top trig; the top trig has none', () => {
    expect(steps(markSteps(layoutFlat(FLAT, undefined).nodes, order))).toEqual({ cart_tj: '1', 'basic/trig': '2', 'basic/robot_drv': '3', 'basic/kin': '4' });
    expect(stepBadge(order, 'basic/kin')?.title).toBe('step 4 of a cycle of trig');
  });
  it('names the top trigger when there are several', () => {
    const two = stepOrder(
      {
        ...FLAT,
        blocks: [...FLAT.blocks, { name: 't2', type: 'ubx/trig', from: '' }],
        configurations: [...FLAT.configurations, { name: 't2', config: { chain0: [entry('cart_tj')] }, from: { chain0: '' } }],
      },
      undefined,
    );
    expect(stepBadge(two, 'cart_tj')?.text).toBe('t2·1, trig·1');
  });
  it('draws one dotted edge per relation, to the collapsed subsystem that hides an end, none inside it', () => {
    const open = triggerEdges(layoutFlat(FLAT, undefined).nodes, order, []);
    expect(open.map((e) => [e.source, e.target, e.sourceHandle, e.targetHandle])).toEqual([
      ['block:basic/trig', 'block:basic/robot_drv', 'steps', 'stepped'],
      ['block:basic/trig', 'block:basic/kin', 'steps', 'stepped'],
      ['block:trig', 'block:cart_tj', 'steps', 'stepped'],
      ['block:trig', 'block:basic/trig', 'steps', 'stepped'],
    ]);
    expect(open.every((e) => e.selectable === false && e.deletable === false && e.className === 'trigger-relation')).toBe(true);
    const collapsed = triggerEdges(layoutFlat(FLAT, undefined, { collapsed: ['basic'] }).nodes, order, ['basic']);
    expect(collapsed.map((e) => [e.source, e.target, e.targetHandle, e.ariaLabel])).toEqual([
      ['block:trig', 'block:cart_tj', 'stepped', 'trigger trig steps cart_tj'],
      ['block:trig', 'group:basic', 'in', 'trigger trig steps basic/trig'],
    ]);
  });
});
