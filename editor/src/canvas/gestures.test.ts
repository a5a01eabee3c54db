import { describe, expect, it } from 'vitest';
import { clearSpot, connectCommand, dropSpot, deleteCommands, handlePair, markOverridden, markRemoved, placeNodes } from './gestures';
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

describe('a drop clear of other nodes', () => {
  const box = (id: string, x: number, y: number, width = 100, height = 50, parentId?: string) =>
    ({
      id,
      type: id.startsWith('group:') ? 'subsystem' : 'block',
      position: { x, y },
      width,
      height,
      data: {},
      ...(parentId ? { parentId } : {}),
    }) as unknown as CanvasNode;
  const size = { width: 100, height: 50 };
  /** Whether two nodes' rectangles share any area. */
  const overlap = (a: { x: number; y: number; width: number; height: number }, b: { x: number; y: number; width: number; height: number }): boolean =>
    a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
  const clearOfAll = (spot: { x: number; y: number }, nodes: CanvasNode[]): boolean =>
    nodes.filter((n) => n.parentId === undefined).every((n) => !overlap({ ...spot, ...size }, { ...n.position, width: n.width ?? 0, height: n.height ?? 0 }));

  it('keeps a free spot; ignores nested nodes (their group counts whole)', () => {
    expect(clearSpot({ x: 300, y: 0 }, size, [box('block:a', 0, 0)])).toEqual({ x: 300, y: 0 });
    expect(clearSpot({ x: 10, y: 10 }, size, [box('block:m/a', 0, 0, 100, 50, 'group:m')])).toEqual({ x: 10, y: 10 });
  });
  it('a drop onto a node goes to the nearest side clear of it (with the gap)', () => {
    // Dropped a little right of and below a's corner: right of a is 106 away, below 56 away.
    expect(clearSpot({ x: 10, y: 10 }, size, [box('block:a', 0, 0)])).toEqual({ x: 10, y: 66 });
    // Dropped near a's right edge: right of it is nearest.
    expect(clearSpot({ x: 90, y: 20 }, size, [box('block:a', 0, 0)])).toEqual({ x: 116, y: 20 });
  });
  it('a drop onto a subsystem group goes clear of the whole group', () => {
    const nodes = [box('group:m', 0, 0, 400, 300), box('block:m/x', 14, 44, 170, 80, 'group:m')];
    const spot = clearSpot({ x: 350, y: 100 }, size, nodes);
    expect(spot).toEqual({ x: 416, y: 100 });
    expect(clearOfAll(spot, nodes)).toBe(true);
  });
  it('near several nodes, the nearest free spot is chosen, whichever side', () => {
    const nodes = [box('block:a', 0, 0), box('block:b', 0, 66), box('block:c', 116, 0)];
    // Above a is 76 away; right of a is c; below b is 122 away; left of a is 126 away.
    const spot = clearSpot({ x: 10, y: 10 }, size, nodes);
    expect(spot).toEqual({ x: 10, y: -66 });
    expect(clearOfAll(spot, nodes)).toBe(true);
    // Walled in on three sides: the spot found fits the gap between nodes when it is nearest.
    const walls = [box('block:l', 0, 0, 100, 300), box('block:r', 232, 0, 100, 300), box('block:t', 0, -200, 332, 100)];
    expect(clearSpot({ x: 100, y: 50 }, size, walls)).toEqual({ x: 116, y: 50 });
  });
  it('no spot it gives overlaps, and the same drop gives the same spot', () => {
    const nodes = [box('block:a', 0, 0), box('group:g', 130, -20, 300, 200), box('block:b', 0, 80, 170, 94), box('end:0', 60, 200, 130, 44)];
    for (let x = -50; x <= 450; x += 37) {
      for (let y = -60; y <= 260; y += 29) {
        const spot = clearSpot({ x, y }, size, nodes);
        expect(clearOfAll(spot, nodes)).toBe(true);
        expect(clearSpot({ x, y }, size, [...nodes].reverse())).toEqual(spot);
      }
    }
  });
  it('a node just added is placed by its size in the graph, a group too, and a user-placed node counts where the user put it', () => {
    const nodes = [box('block:a', 0, 0), box('group:p', 0, 0, 400, 300), box('block:p/x', 14, 44, 170, 80, 'group:p')];
    // a was moved by the user to (0, 0); the group dropped at (20, 20) goes below it (its 400 x 300 size from the layout).
    expect(dropSpot(nodes, { 'block:a': { x: 0, y: 0 } }, 'group:p', { x: 20, y: 20 })).toEqual({ x: 20, y: 66 });
    expect(dropSpot(nodes, { 'block:a': { x: 500, y: 500 } }, 'group:p', { x: 20, y: 20 })).toEqual({ x: 20, y: 20 });
    expect(dropSpot(nodes, {}, 'block:none', { x: 5, y: 5 })).toEqual({ x: 5, y: 5 });
  });
});
