import { describe, expect, it } from 'vitest';
import { connectCommand, deleteCommands, handlePair, markOverridden, markRemoved, placeNodes, rootBoxes } from './gestures';
import { layoutFlat, type CanvasNode } from './layout';

describe('canvas gestures', () => {
  it('a drag from an output handle to an input handle is a connect of BLOCK.PORT ends', () => {
    expect(connectCommand({ source: 'block:a', sourceHandle: 'out:rnd', target: 'block:m/b', targetHandle: 'in:seed' })).toEqual({
      kind: 'connect',
      src: 'a.rnd',
      tgt: 'm/b.seed',
    });
    expect(connectCommand({ source: 'block:a', sourceHandle: 'out:rnd', target: 'block:dump', targetHandle: 'in' })).toEqual({
      kind: 'connect',
      src: 'a.rnd',
      tgt: 'dump',
    });
    expect(connectCommand({ source: 'group:m', sourceHandle: 'out', target: 'block:b', targetHandle: 'in:x' })).toBeUndefined();
    expect(connectCommand({ source: 'block:a', sourceHandle: 'in:x', target: 'block:b', targetHandle: 'in:x' })).toBeUndefined();
    // A drag may start at the input: the pair is still source first.
    expect(connectCommand(handlePair({ nodeId: 'block:b', id: 'in:seed', type: 'target' }, { nodeId: 'block:a', id: 'out:rnd', type: 'source' }))).toEqual({
      kind: 'connect',
      src: 'a.rnd',
      tgt: 'b.seed',
    });
  });
  it('deleting a selection deletes blocks, unmounts subsystems, and the connections not going along', () => {
    const edges = [
      { source: 'block:a', target: 'block:b', data: { src: 'a.o', tgt: 'b.i', type: undefined } },
      { source: 'block:c', target: 'block:d', data: { src: 'c.o', tgt: 'd.i', type: undefined } },
    ];
    expect(deleteCommands([{ id: 'block:a' }, { id: 'group:m' }, { id: 'block:m/x' }, { id: 'end:0' }], edges)).toEqual([
      { kind: 'deleteBlock', name: 'a' },
      { kind: 'unmount', name: 'm' },
      { kind: 'deleteConnection', src: 'c.o', tgt: 'd.i' },
    ]);
  });
  it('places root-level nodes where the user put them; nested ones stay laid out and fixed', () => {
    const node = (id: string, parentId?: string) =>
      ({
        id,
        type: id.startsWith('group:') ? 'subsystem' : 'block',
        position: { x: 1, y: 1 },
        data: {},
        ...(parentId ? { parentId } : {}),
      }) as unknown as CanvasNode;
    const placed = placeNodes([node('block:a'), node('group:m'), node('block:m/b', 'group:m'), node('block:c')], {
      'block:a': { x: 50, y: 60 },
      'block:m/b': { x: 9, y: 9 },
    });
    expect(placed.map((n) => [n.id, n.position, n.draggable])).toEqual([
      ['group:m', { x: 1, y: 1 }, true],
      ['block:a', { x: 50, y: 60 }, true],
      ['block:m/b', { x: 1, y: 1 }, false],
      ['block:c', { x: 1, y: 1 }, true],
    ]);
  });
});

describe('removed elements', () => {
  it('marks the blocks and connections a root removes, keeping the rest', () => {
    const flat = {
      version: 1 as const,
      imports: [],
      node_configurations: {},
      configurations: [],
      blocks: [
        { name: 'm/a', type: 'x', from: 'm' },
        { name: 'm/b', type: 'x', from: 'm' },
        { name: 'c', type: 'x', from: '' },
      ],
      connections: [
        { src: 'm/a.o', tgt: 'm/b.i', type: 'ubx/lfds_cyclic', config: {}, from: 'm' },
        { src: 'm/b.o', tgt: 'c.i', type: 'ubx/lfds_cyclic', config: {}, from: '' },
      ],
    };
    const g = markRemoved(layoutFlat(flat, undefined), { flat, blocks: ['m/a'], connections: [{ src: 'm/a.o', tgt: 'm/b.i' }] });
    expect(g.nodes.filter((n) => n.type === 'block').map((n) => [n.id, n.type === 'block' && n.data.removed === true])).toEqual([
      ['block:c', false],
      ['block:m/a', true],
      ['block:m/b', false],
    ]);
    expect(g.edges.map((e) => [e.ariaLabel, e.className])).toEqual([
      ['removed connection m/a.o -> m/b.i', 'removed'],
      ['connection m/b.o -> c.i', undefined],
    ]);
  });
});

describe('overridden blocks', () => {
  it('marks a block whose configuration is set above its own system', () => {
    const flat = {
      version: 1 as const,
      imports: [],
      node_configurations: {},
      connections: [],
      blocks: [
        { name: 'm/a', type: 'x', from: 'm' },
        { name: 'm/b', type: 'x', from: 'm' },
      ],
      configurations: [
        { name: 'm/a', config: { k: 1 }, from: { k: '' } },
        { name: 'm/b', config: { k: 1 }, from: { k: 'm' } },
      ],
    };
    const g = markOverridden(layoutFlat(flat, undefined), flat);
    expect(g.nodes.filter((n) => n.type === 'block').map((n) => [n.id, n.type === 'block' && n.data.overridden === true])).toEqual([
      ['block:m/a', true],
      ['block:m/b', false],
    ]);
  });
});

describe('root-level boxes for drop placement', () => {
  it('are the root-level nodes, where the user put them, as plain boxes', () => {
    const node = (id: string, x: number, parentId?: string) =>
      ({
        id,
        type: id.startsWith('group:') ? 'subsystem' : 'block',
        position: { x, y: 0 },
        width: 100,
        height: 50,
        data: {},
        ...(parentId ? { parentId } : {}),
      }) as unknown as CanvasNode;
    const boxes = rootBoxes([node('block:a', 0), node('group:p', 200), node('block:p/x', 14, 'group:p')], { 'block:a': { x: 7, y: 9 } });
    expect(boxes).toEqual([
      { id: 'group:p', x: 200, y: 0, width: 100, height: 50 },
      { id: 'block:a', x: 7, y: 9, width: 100, height: 50 },
    ]);
  });
});
