import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { CatalogSchema, compose, readModel, type FlatModel } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { BLOCK_IN, BLOCK_OUT, inHandle, layerColumns, layoutFlat, outHandle, type BlockNodeData, type CanvasGraph, type CanvasNode } from './layout';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(path.join(examples, 'catalog.json'), 'utf8')));

async function flatOf(file: string): Promise<FlatModel> {
  const provider = {
    read: (p: string) => {
      try {
        return readFileSync(path.join(examples, p), 'utf8');
      } catch {
        return undefined;
      }
    },
  };
  const read = await readModel([file], provider);
  const { flat } = compose(read.roots, read.files, { catalog });
  if (flat === undefined) throw new Error(`${file} does not compose`);
  return flat;
}

const node = (g: CanvasGraph, id: string): CanvasNode => {
  const n = g.nodes.find((x) => x.id === id);
  if (n === undefined) throw new Error(`no node ${id}`);
  return n;
};

/** A node's position on the canvas (React Flow positions children relative to their parent). */
const absolute = (g: CanvasGraph, n: CanvasNode): { x: number; y: number } => {
  const parent = n.parentId === undefined ? undefined : node(g, n.parentId);
  const p = parent === undefined ? { x: 0, y: 0 } : absolute(g, parent);
  return { x: p.x + n.position.x, y: p.y + n.position.y };
};

/** Every handle a node offers, as React Flow looks them up by id. */
const handles = (n: CanvasNode): Set<string> => {
  if (n.type === 'end' || (n.type === 'subsystem' && n.data.collapsed)) return new Set([BLOCK_IN, BLOCK_OUT]);
  if (n.type !== 'block') return new Set();
  const d = n.data as BlockNodeData;
  return new Set([...d.inputs.map((p) => inHandle(p.name)), ...d.outputs.map((p) => outHandle(p.name)), ...(d.blockHandles ? [BLOCK_IN, BLOCK_OUT] : [])]);
};

const ids = (cols: { id: string }[][]) => cols.map((c) => c.map((i) => i.id));
const items = (...names: string[]) => names.map((id) => ({ id }));

describe('layerColumns', () => {
  it('puts each item one column past what feeds it, independent items in the first column', () => {
    expect(
      ids(
        layerColumns(items('c', 'b', 'a', 'z'), [
          ['a', 'b'],
          ['b', 'c'],
          ['a', 'c'],
        ]),
      ),
    ).toEqual([['a', 'z'], ['b'], ['c']]);
  });
  it('breaks a feedback loop on its input side: the item fed from outside the loop comes first', () => {
    const flows: [string, string][] = [
      ['setpoint', 'controller'],
      ['controller', 'actuator'],
      ['actuator', 'plant'],
      ['plant', 'controller'],
      ['plant', 'plant'],
    ];
    expect(ids(layerColumns(items('actuator', 'controller', 'plant', 'setpoint'), flows))).toEqual([['setpoint'], ['controller'], ['actuator'], ['plant']]);
  });
  it('orders a column by the rows that feed it', () => {
    const flows: [string, string][] = [
      ['a', 'y'],
      ['b', 'x'],
    ];
    expect(ids(layerColumns(items('a', 'b', 'x', 'y'), flows))).toEqual([
      ['a', 'b'],
      ['y', 'x'],
    ]);
  });
  it('ignores flows to unknown items and repeated flows', () => {
    expect(
      ids(
        layerColumns(items('a', 'b'), [
          ['a', 'b'],
          ['a', 'b'],
          ['a', 'ghost'],
        ]),
      ),
    ).toEqual([['a'], ['b']]);
  });
});

describe('layoutFlat', () => {
  it('draws the PID loop: a node per block, its catalog ports, a small node per mqueue end, an edge per connection', async () => {
    const g = layoutFlat(await flatOf('flat/pid/system.usc'), catalog);
    expect(g.nodes.filter((n) => n.type === 'block').map((n) => n.id)).toEqual(
      ['actuator', 'controller', 'plant', 'setpoint', 'trig', 'y0'].map((b) => `block:${b}`),
    );
    expect(g.nodes.filter((n) => n.type === 'end').map((n) => n.data)).toEqual(Array(3).fill({ type: 'ubx/mqueue', label: 'mqueue' }));
    expect(g.edges).toHaveLength(10);
    const pid = node(g, 'block:controller').data as BlockNodeData;
    expect(pid.inputs).toEqual([
      { name: 'msr', type: 'double', len: 1 },
      { name: 'des', type: 'double', len: 1 },
    ]);
    expect(pid.outputs).toEqual([{ name: 'out', type: 'double', len: 1 }]);
    const y0 = node(g, 'block:y0').data as BlockNodeData;
    expect([y0.kind, y0.blockHandles]).toEqual(['iblock', true]);
    for (const e of g.edges) {
      expect(handles(node(g, e.source)).has(e.sourceHandle as string), `${e.id} source ${e.sourceHandle}`).toBe(true);
      expect(handles(node(g, e.target)).has(e.targetHandle as string), `${e.id} target ${e.targetHandle}`).toBe(true);
    }
  });

  it('runs a feedback connection back under both of its nodes; forward ones are plain edges', async () => {
    const g = layoutFlat(await flatOf('flat/pid/system.usc'), catalog);
    const byEnds = (src: string, tgt: string) => g.edges.find((e) => e.data?.src === src && e.data?.tgt === tgt);
    const bottom = (id: string) => absolute(g, node(g, id)).y + (node(g, id).height as number);
    for (const [src, tgt] of [
      ['plant.out', 'controller.msr'],
      ['plant.out', 'plant.msr'],
    ] as const) {
      const e = byEnds(src, tgt);
      expect(e?.type).toBe('feedback');
      expect(e?.data?.below).toBeGreaterThan(Math.max(bottom(e?.source as string), bottom(e?.target as string)));
    }
    expect(byEnds('setpoint.out', 'controller.des')?.type).toBeUndefined();
    expect(byEnds('controller.out', 'actuator.in')?.type).toBeUndefined();
  });

  it('lays a chain out left to right, and gives the same answer every time', async () => {
    const flat = await flatOf('composition/removal.usc');
    const g = layoutFlat(flat, catalog);
    const x = (id: string) => absolute(g, node(g, id)).x;
    expect(x('block:pipe/ramp')).toBeLessThan(x('block:pipe/sine'));
    expect(x('block:pipe/sine')).toBeLessThan(x('block:pipe/sat'));
    expect(layoutFlat(structuredClone(flat), catalog)).toEqual(g);
  });

  it('keeps the blocks of one layer from overlapping', async () => {
    const g = layoutFlat(await flatOf('flat/pid/system.usc'), catalog);
    const boxes = g.nodes.map((n) => ({ id: n.id, ...absolute(g, n), w: n.width as number, h: n.height as number }));
    for (const a of boxes)
      for (const b of boxes) {
        if (a.id >= b.id) continue;
        const apart = a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
        expect(apart, `${a.id} overlaps ${b.id}`).toBe(true);
      }
  });

  it('groups the blocks of named subsystems by mount path, nested, parents first, children inside', async () => {
    const g = layoutFlat(await flatOf('composition/deep_composition.usc'), catalog);
    const groups = g.nodes.filter((n) => n.type === 'subsystem');
    expect(groups.map((n) => [n.id, n.parentId, n.data])).toEqual([
      ['group:left', undefined, { path: 'left', label: 'left', collapsed: false, blocks: 0 }],
      ['group:left/a', 'group:left', { path: 'left/a', label: 'a', collapsed: false, blocks: 0 }],
      ['group:left/b', 'group:left', { path: 'left/b', label: 'b', collapsed: false, blocks: 0 }],
      ['group:right', undefined, { path: 'right', label: 'right', collapsed: false, blocks: 0 }],
      ['group:right/a', 'group:right', { path: 'right/a', label: 'a', collapsed: false, blocks: 0 }],
      ['group:right/b', 'group:right', { path: 'right/b', label: 'b', collapsed: false, blocks: 0 }],
    ]);
    const leaf = node(g, 'block:left/a/rnd');
    expect(leaf.parentId).toBe('group:left/a');
    expect((leaf.data as BlockNodeData).from).toBe('left/a');
    expect(node(g, 'block:rnd').parentId).toBeUndefined();
    const index = new Map(g.nodes.map((n, i) => [n.id, i]));
    for (const n of g.nodes) {
      if (n.parentId === undefined) continue;
      expect(index.get(n.parentId)).toBeLessThan(index.get(n.id) as number);
      const p = node(g, n.parentId);
      expect(n.position.x).toBeGreaterThanOrEqual(0);
      expect(n.position.y).toBeGreaterThan(0);
      expect(n.position.x + (n.width as number)).toBeLessThanOrEqual(p.width as number);
      expect(n.position.y + (n.height as number)).toBeLessThanOrEqual(p.height as number);
    }
  });

  it('draws a collapsed subsystem as one node: what it holds hidden, edges into it at its handles, edges inside it dropped', async () => {
    const g = layoutFlat(await flatOf('composition/deep_composition.usc'), catalog, { collapsed: ['right', 'right/a', 'left/a'] });
    expect(g.nodes.filter((n) => n.type === 'subsystem').map((n) => [n.id, n.data])).toEqual([
      ['group:left', { path: 'left', label: 'left', collapsed: false, blocks: 0 }],
      ['group:left/a', { path: 'left/a', label: 'a', collapsed: true, blocks: 1 }],
      ['group:left/b', { path: 'left/b', label: 'b', collapsed: false, blocks: 0 }],
      ['group:right', { path: 'right', label: 'right', collapsed: true, blocks: 4 }],
    ]);
    expect(g.nodes.some((n) => n.id.startsWith('block:right/') || n.id === 'block:left/a/rnd')).toBe(false);
    expect(g.edges.map((e) => [e.source, e.sourceHandle, e.target, e.targetHandle])).toEqual([
      ['block:left/rnd', 'out:rnd', 'group:left/a', BLOCK_IN],
      ['block:rnd', 'out:rnd', 'group:right', BLOCK_IN],
    ]);
    for (const e of g.edges) {
      expect(handles(node(g, e.source)).has(e.sourceHandle as string)).toBe(true);
      expect(handles(node(g, e.target)).has(e.targetHandle as string)).toBe(true);
    }
  });

  it('places a group after the group that feeds it', async () => {
    const g = layoutFlat(await flatOf('composition/computed_schedule.usc'), catalog);
    const x = (id: string) => node(g, id).position.x;
    expect(x('block:ramp')).toBeLessThan(x('group:first'));
    expect(x('group:first')).toBeLessThan(x('group:second'));
  });

  it('without a catalog shows the ports connections use, untyped', () => {
    const flat: FlatModel = {
      version: 1,
      imports: [],
      blocks: [
        { name: 'a', type: 'mine/x', from: '' },
        { name: 'b', type: 'mine/y', from: '' },
      ],
      node_configurations: {},
      configurations: [],
      connections: [{ src: 'a.o', tgt: 'b.i', type: 'ubx/lfds_cyclic', config: {}, from: '' }],
    };
    const g = layoutFlat(flat, undefined);
    expect((node(g, 'block:a').data as BlockNodeData).outputs).toEqual([{ name: 'o', type: null, len: 1 }]);
    expect((node(g, 'block:b').data as BlockNodeData).inputs).toEqual([{ name: 'i', type: null, len: 1 }]);
    expect((node(g, 'block:a').data as BlockNodeData).kind).toBe('unknown');
    expect(g.edges.map((e) => [e.source, e.sourceHandle, e.target, e.targetHandle])).toEqual([['block:a', 'out:o', 'block:b', 'in:i']]);
  });
});

describe('layoutFlat with node configurations', () => {
  it('shapes ports by what a `&name` length config resolves to, as the runtime does', () => {
    const vector = path.resolve(examples, '../shared-schema/vectors/catalog-node-config-len/expected.json');
    const flat = JSON.parse(readFileSync(vector, 'utf8')) as FlatModel;
    const sin = node(layoutFlat(flat, catalog), 'block:sin').data as BlockNodeData;
    expect(sin.inputs.find((p) => p.name === 'x')?.len).toBe(3);
    expect(sin.outputs.find((p) => p.name === 'y')?.len).toBe(3);
  });
});
