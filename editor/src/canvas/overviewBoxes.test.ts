import { describe, expect, it } from 'vitest';
import type { CanvasNode } from './layout';
import { boxesOf, hitTest } from './overviewBoxes';

const group = {
  id: 'group:m',
  type: 'subsystem',
  position: { x: 100, y: 50 },
  width: 400,
  height: 300,
  data: { path: 'm', label: 'm', collapsed: false, blocks: 1 },
} as CanvasNode;
const inner = {
  id: 'block:m/a',
  type: 'block',
  parentId: 'group:m',
  position: { x: 20, y: 40 },
  width: 170,
  height: 90,
  selected: true,
  data: {
    name: 'm/a',
    label: 'a',
    type: 'ubx/random',
    from: 'm',
    kind: 'cblock',
    inputs: [{ name: 'seed', type: 'unsigned int', len: 1 }],
    outputs: [],
    blockHandles: false,
    overridden: true,
  },
} as CanvasNode;

describe('boxesOf and hitTest', () => {
  it('places a child relative to its parent and keeps what it shows', () => {
    const [g, a] = boxesOf([group, inner]);
    expect(g).toMatchObject({ id: 'group:m', x: 100, y: 50, kind: 'subsystem' });
    expect(a).toMatchObject({ id: 'block:m/a', x: 120, y: 90, width: 170, selected: true, overridden: true, inherited: true });
    expect(a?.handles.get('in:seed')).toBe(67);
  });
  it('hits the innermost box: a block before the subsystem around it, the subsystem beside it, nothing outside', () => {
    const boxes = boxesOf([group, inner]);
    expect(hitTest(boxes, 130, 100)?.id).toBe('block:m/a');
    expect(hitTest(boxes, 450, 300)?.id).toBe('group:m');
    expect(hitTest(boxes, 10, 10)).toBeUndefined();
  });
});
