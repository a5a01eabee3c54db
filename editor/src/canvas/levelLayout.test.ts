import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { CatalogSchema, compose, readModel, type FlatModel } from '@usc/shared-schema';
import ELK from 'elkjs/lib/elk.bundled.js';
import { describe, expect, it } from 'vitest';
import { EDGE_Z, layoutFlat, NODE_Z, portRowY, type BlockNode, type CanvasEdge, type CanvasNode } from './layout';
import { levelKey, placeLevels, type LevelItem, type LevelPlacement } from './levelLayout';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(path.join(examples, 'catalog.json'), 'utf8')));
const elk = new ELK();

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

/** The graph laid out by ELK: the levels layoutFlat asks for, placed, then laid out again with them. */
async function laidOut(flat: FlatModel, pinned?: Record<string, { x: number; y: number }>) {
  const first = layoutFlat(flat, catalog, { pinned, placement: () => undefined });
  const placed = new Map<string, LevelPlacement>(await placeLevels(elk, first.pending));
  return { first, placed, graph: layoutFlat(flat, catalog, { pinned, placement: (k) => placed.get(k) }) };
}

const overlapping = (nodes: readonly CanvasNode[]): string[] =>
  nodes.flatMap((a, i) =>
    nodes
      .slice(i + 1)
      .filter(
        (b) =>
          a.parentId === b.parentId &&
          a.position.x < b.position.x + (b.width ?? 0) &&
          b.position.x < a.position.x + (a.width ?? 0) &&
          a.position.y < b.position.y + (b.height ?? 0) &&
          b.position.y < a.position.y + (a.height ?? 0),
      )
      .map((b) => `${a.id} over ${b.id}`),
  );

describe('levelKey', () => {
  const item = (id: string, width = 170): LevelItem => ({ id, width, height: 80, ports: [{ id: 'in:x', side: 'WEST', y: 67 }] });
  it('does not depend on the order of the items and changes with their sizes', () => {
    expect(levelKey([item('block:a'), item('block:b')], [])).toBe(levelKey([item('block:b'), item('block:a')], []));
    expect(levelKey([item('block:a'), item('block:b', 200)], [])).not.toBe(levelKey([item('block:a'), item('block:b')], []));
  });
});

describe('placeLevels and layoutFlat', () => {
  it('lays out a subsystem file mounted four times once: one level for the links, one for the root', async () => {
    const { first, graph } = await laidOut(await flatOf('composition/rndchain.usc'));
    expect(first.pending.map((l) => l.key).length).toBe(2);
    expect(graph.pending).toEqual([]);
    expect(overlapping(graph.nodes)).toEqual([]);
    // The four link groups are of one size, their contents at the same places.
    const groups = graph.nodes.filter((n) => n.type === 'subsystem');
    expect(new Set(groups.map((g) => `${g.width}x${g.height}`)).size).toBe(1);
    const inner = (g: string) => graph.nodes.filter((n) => n.parentId === g).map((n) => [n.id.replace(g.slice('group:'.length), ''), n.position]);
    expect(inner('group:link2')).toEqual(inner('group:link1'));
  });

  it('routes a connection between two blocks of a level from port to port, the route relative to the source handle', async () => {
    const { graph } = await laidOut(await flatOf('flat/pid/system.usc'));
    expect(overlapping(graph.nodes)).toEqual([]);
    const routed = graph.edges.filter((e) => e.type === 'routed');
    expect(routed.length).toBeGreaterThan(0);
    for (const e of routed) {
      const route = e.data?.route ?? [];
      expect(route[0]).toEqual({ x: 0, y: 0 });
      // Orthogonal: every leg is horizontal or vertical.
      for (let i = 1; i < route.length; i++) {
        const [a, b] = [route[i - 1], route[i]] as [{ x: number; y: number }, { x: number; y: number }];
        expect(Math.abs(a.x - b.x) < 0.5 || Math.abs(a.y - b.y) < 0.5).toBe(true);
      }
    }
  });

  it('leaves the nodes the user placed out, and moves the laid-out ones clear of them', async () => {
    const flat = await flatOf('flat/pid/system.usc');
    const free = await laidOut(flat);
    const controller = free.graph.nodes.find((n) => n.id === 'block:controller') as CanvasNode;
    // trig put over the controller: the others go clear of it.
    const pinned = { 'block:trig': { ...controller.position } };
    const { graph } = await laidOut(flat, pinned);
    const placed = graph.nodes.filter((n) => n.parentId === undefined).map((n) => (n.id in pinned ? { ...n, position: pinned[n.id as 'block:trig'] } : n));
    expect(overlapping(placed)).toEqual([]);
    expect(placed.find((n) => n.id === 'block:trig')?.position).toEqual(controller.position);
  });

  it('runs a loop back across a subsystem below its whole box, clear of the routes inside it; a node the user placed is where its loops go from', async () => {
    const flat = await flatOf('robot/robot_cart.usc');
    const { graph } = await laidOut(flat);
    const absolute = (id: string): { x: number; y: number; bottom: number } => {
      const n = graph.nodes.find((m) => m.id === id) as CanvasNode;
      const p = n.parentId === undefined ? { x: 0, y: 0 } : absolute(n.parentId);
      return { x: p.x + n.position.x, y: p.y + n.position.y, bottom: p.y + n.position.y + (n.height ?? 0) };
    };
    const edge = (label: string): CanvasEdge => graph.edges.find((e) => e.ariaLabel === label) as CanvasEdge;
    const loop = edge('connection cart_tj.cmd_vel -> basic/kin.cmd_ee_twist');
    expect(loop.type).toBe('feedback');
    expect(loop.data?.below).toBeGreaterThan(absolute('group:basic').bottom);
    // The loop inside basic (kin back to robot_drv) is ELK's, its lowest leg inside the group: 8 px or more apart.
    const inner = edge('connection basic/kin.cmd_jntvel -> basic/robot_drv.cmd_jntvel');
    expect(inner.type).toBe('routed');
    // Its route is relative to its source handle, kin's cmd_jntvel row.
    const kinNode = graph.nodes.find((n) => n.id === 'block:basic/kin') as BlockNode;
    const handleY = absolute(kinNode.id).y + portRowY(kinNode.data.outputs.findIndex((p) => p.name === 'cmd_jntvel'));
    const lowest = handleY + Math.max(...(inner.data?.route ?? []).map((p) => p.y));
    expect(lowest).toBeLessThan(absolute('group:basic').bottom);
    expect((loop.data?.below ?? 0) - lowest).toBeGreaterThanOrEqual(8);

    // cart_tj placed by the user above everything, further right: the loop still starts at it and runs below both.
    const moved = { 'block:cart_tj': { x: 900, y: -300 }, 'block:trig': absolute('block:trig'), 'group:basic': absolute('group:basic') };
    const again = (await laidOut(flat, moved)).graph.edges.find((e) => e.ariaLabel === loop.ariaLabel) as CanvasEdge;
    expect(again.type).toBe('feedback');
    expect(again.data?.below).toBeGreaterThan(absolute('group:basic').bottom);
  });

  it('stacks subsystems (by depth) under every edge, and every edge under every block', async () => {
    const { graph } = await laidOut(await flatOf('robot/robot_cart.usc'));
    const z = (id: string): number | undefined => graph.nodes.find((n) => n.id === id)?.zIndex;
    expect(z('group:basic')).toBe(0);
    expect(graph.edges.every((e) => e.zIndex === EDGE_Z)).toBe(true);
    expect(['block:trig', 'block:cart_tj', 'block:basic/kin', 'block:basic/robot_drv'].map(z)).toEqual([NODE_Z, NODE_Z, NODE_Z, NODE_Z]);
    expect(EDGE_Z).toBeLessThan(NODE_Z);
  });
});
