// The flat model as React Flow nodes and edges: one node per block (its
// ports from the catalog), a small node per iblock end a connection declares
// by type (an mqueue), one group node per named subsystem (by mount path,
// nested), one edge per connection. The layout is deterministic: inside each
// group its items (blocks, end nodes, child groups) are put in layers by
// dataflow, left to right (see layerColumns), each group sized to hold them.
import {
  compareBytes,
  findBlockType,
  parsePortRef,
  portShape,
  shapingConfig,
  type Catalog,
  type CatalogBlock,
  type ConfigMap,
  type FlatModel,
} from '@usc/shared-schema';
import type { Edge, Node } from '@xyflow/react';
import {
  cachedPlacement,
  GROUP_HEADER,
  GROUP_PAD,
  levelKey,
  type LevelEdge,
  type LevelGraph,
  type LevelItem,
  type LevelPlacement,
  type LevelPort,
  type Point,
} from './levelLayout';

/** One port as the canvas shows it; `type` null: the catalog does not know it. */
export interface PortView {
  name: string;
  type: string | null;
  len: number;
}

export type BlockNodeData = {
  /** Full name (fqn). */
  name: string;
  label: string;
  type: string;
  /** Mount path of the declaring system ("" is the root). */
  from: string;
  kind: 'cblock' | 'iblock' | 'unknown';
  inputs: PortView[];
  outputs: PortView[];
  /** Connections attach to the block itself (an iblock end): handles `in` and `out`. */
  blockHandles: boolean;
  /** Taken away by a remove entry of the root (drawn as removed, see gestures.markRemoved). */
  removed?: boolean;
  /** Some of its configuration is set above its own system (see gestures.markOverridden). */
  overridden?: boolean;
  /** Where a cycle of its top trigger steps it (`3`, `trig·3`), and said in words (see triggerMarks.markSteps). */
  step?: string;
  stepTitle?: string;
};
/** A subsystem: expanded, it holds its nodes; collapsed, it stands for them (`blocks` of them) with one handle each side. */
export type GroupNodeData = { path: string; label: string; collapsed: boolean; blocks: number };
export type EndNodeData = { type: string; label: string };

export type BlockNode = Node<BlockNodeData, 'block'>;
export type GroupNode = Node<GroupNodeData, 'subsystem'>;
export type EndNode = Node<EndNodeData, 'end'>;
export type CanvasNode = BlockNode | GroupNode | EndNode;
/**
 * `route`: for an edge ELK routed (type `routed`), its points from the source handle to the target handle, relative to
 * the source handle; `below`: for a feedback edge not routed by ELK (type `feedback`, its target not right of its
 * source), the canvas y it runs back along, under both nodes.
 */
export type CanvasEdgeData = { src: string | null; tgt: string | null; type: string | undefined; below?: number; route?: readonly Point[] };
export type CanvasEdge = Edge<CanvasEdgeData>;

// Geometry shared with the node components (they draw handles at these rows).
export const BLOCK_WIDTH = 170;
export const BLOCK_HEADER = 58;
export const PORT_ROW = 18;
export const SMALL_WIDTH = 130;
export const SMALL_HEIGHT = 44;
/** Width of one character of a port label (12 px monospace) and of the `from ...` line (11 px), with some slack. */
const PORT_CHAR = 7.5;
const FROM_CHAR = 6.4;
/** Room beside the labels: the padding on both sides and the gap between an input's and an output's label. */
const PORT_PAD = 10;
const PORT_GAP = 20;
const LAYER_GAP = 56;
const ROW_GAP = 18;
const FEEDBACK_DROP = 14;
/** The least distance between the horizontal runs of two edges that share an x range (so each can be clicked). */
const FEEDBACK_SPREAD = 8;
/** How far a feedback edge runs straight out of and into its handles (FeedbackEdge draws it so). */
export const FEEDBACK_LEAD = 16;

/**
 * The stacking order, explicit (React Flow's `zIndexMode="manual"`): subsystem groups by depth at the bottom, every
 * edge above every group (an edge inside a subsystem is drawn over its box), every block and end node above every
 * edge, so no edge, nor its hit area, ever covers a block: a click on a block reaches it.
 */
export const EDGE_Z = 1000;
export const NODE_Z = 2000;

export const blockNodeId = (name: string): string => `block:${name}`;
export const groupNodeId = (path: string): string => `group:${path}`;
export const inHandle = (port: string): string => `in:${port}`;
export const outHandle = (port: string): string => `out:${port}`;
export const BLOCK_IN = 'in';
export const BLOCK_OUT = 'out';

/** An iblock without ports is drawn small, its handles on the node itself. */
export function isSmallBlock(b: BlockNodeData): boolean {
  return b.kind === 'iblock' && b.inputs.length + b.outputs.length === 0;
}

/** An edge's accessible name: `connection SRC -> TGT`, `-` for an absent end. */
export function connectionLabel(src: string | null, tgt: string | null): string {
  return `connection ${src ?? '-'} -> ${tgt ?? '-'}`;
}

/** Where a port row's centre is, from the top of its block node. */
export function portRowY(index: number): number {
  return BLOCK_HEADER + index * PORT_ROW + PORT_ROW / 2;
}

function mountOf(name: string): string {
  const i = name.lastIndexOf('/');
  return i === -1 ? '' : name.slice(0, i);
}

function leafOf(name: string): string {
  return name.slice(name.lastIndexOf('/') + 1);
}

/** The catalog's ports of a block type, with the shape its configuration gives them. */
export function catalogPorts(block: CatalogBlock | undefined, config: ConfigMap | undefined, dir: 'in' | 'out'): PortView[] {
  const out: PortView[] = [];
  for (const p of block?.ports ?? []) {
    const shape = portShape(p, dir, config);
    if (shape !== undefined) out.push({ name: p.name, type: shape.type, len: shape.len });
  }
  return out;
}

/**
 * A block node's width: its port rows hold the longest input label beside the longest output label, and its `from`
 * line (with `· overridden`) fits on one line; at least BLOCK_WIDTH.
 */
export function blockWidth(b: Pick<BlockNodeData, 'inputs' | 'outputs' | 'from'>): number {
  const longest = (ports: readonly PortView[]): number => Math.max(0, ...ports.map((p) => p.name.length));
  const ports = 2 * PORT_PAD + PORT_GAP + PORT_CHAR * (longest(b.inputs) + longest(b.outputs));
  const from = 2 * PORT_PAD + FROM_CHAR * `${b.from === '' ? 'root' : `from ${b.from}`} · overridden`.length;
  return Math.ceil(Math.max(BLOCK_WIDTH, ports, from));
}

/** A block node's height for `rows` port rows (at least one): the header, the rows, a margin. */
function blockHeight(rows: number): number {
  return portRowY(Math.max(rows, 1)) + PORT_ROW / 2 + 6;
}

interface Item {
  id: string;
  width: number;
  height: number;
  /** Its handles as ELK sees them (an expanded group's are found per level, where connections cross its border). */
  ports: LevelPort[];
  /** For an expanded group: its own items, laid out inside it. */
  group?: Level;
  /** For a collapsed group: its mount path. */
  collapsed?: string;
}

interface Level {
  path: string;
  items: Item[];
}

/**
 * Columns of items, left to right: each item after the items that feed it.
 * Items are taken as in Kahn's algorithm, the ready one first in byte order;
 * in a cycle, the item fed by the most items already taken goes first (so a
 * feedback loop reads from its input side), its other inputs count as back
 * edges. An item's column is one past the furthest column feeding it
 * forward; within a column, items are ordered by the mean row of what feeds
 * them (fewer crossings), then by the order taken.
 */
export function layerColumns<T extends { id: string }>(items: readonly T[], flows: readonly (readonly [string, string])[]): T[][] {
  const ids = items.map((i) => i.id).sort(compareBytes);
  const preds = new Map<string, Set<string>>(ids.map((id) => [id, new Set()]));
  const succs = new Map<string, Set<string>>(ids.map((id) => [id, new Set()]));
  for (const [a, b] of flows) {
    if (a === b || !preds.has(a) || !preds.has(b)) continue;
    preds.get(b)?.add(a);
    succs.get(a)?.add(b);
  }
  const rank = new Map<string, number>();
  const waiting = new Map(ids.map((id) => [id, preds.get(id)?.size ?? 0]));
  const ready = ids.filter((id) => waiting.get(id) === 0);
  while (rank.size < ids.length) {
    let next = ready.shift();
    if (next === undefined) {
      let best = -1;
      for (const id of ids) {
        if (rank.has(id)) continue;
        const fed = [...(preds.get(id) ?? [])].filter((p) => rank.has(p)).length;
        if (fed > best) [best, next] = [fed, id];
      }
    }
    const id = next as string;
    if (rank.has(id)) continue;
    rank.set(id, rank.size);
    for (const s of succs.get(id) ?? []) {
      const left = (waiting.get(s) ?? 0) - 1;
      waiting.set(s, left);
      if (left === 0 && !rank.has(s)) {
        const at = ready.findIndex((r) => compareBytes(s, r) < 0);
        ready.splice(at === -1 ? ready.length : at, 0, s);
      }
    }
  }
  const order = [...ids].sort((a, b) => (rank.get(a) ?? 0) - (rank.get(b) ?? 0));
  const column = new Map<string, number>();
  for (const id of order) {
    let c = 0;
    for (const p of preds.get(id) ?? []) if ((rank.get(p) ?? 0) < (rank.get(id) ?? 0)) c = Math.max(c, (column.get(p) ?? 0) + 1);
    column.set(id, c);
  }
  const byId = new Map(items.map((i) => [i.id, i]));
  const columns: T[][] = [];
  for (const id of order) (columns[column.get(id) ?? 0] ??= []).push(byId.get(id) as T);
  const row = new Map<string, number>();
  return columns
    .filter((c) => c !== undefined)
    .map((col) => {
      const key = new Map(
        col.map((it, i) => {
          const fed = [...(preds.get(it.id) ?? [])].filter((p) => row.has(p)).map((p) => row.get(p) as number);
          return [it.id, fed.length === 0 ? i : fed.reduce((a, b) => a + b, 0) / fed.length];
        }),
      );
      const sorted = [...col].sort((a, b) => (key.get(a.id) as number) - (key.get(b.id) as number) || (rank.get(a.id) as number) - (rank.get(b.id) as number));
      sorted.forEach((it, i) => row.set(it.id, i));
      return sorted;
    });
}

export interface CanvasGraph {
  nodes: CanvasNode[];
  edges: CanvasEdge[];
}

/** The graph, and the levels ELK has not laid out yet (drawn by layerColumns meanwhile), children first. */
export interface LaidOutGraph extends CanvasGraph {
  pending: LevelGraph[];
}

export interface LayoutOptions {
  /** Mount paths of the subsystems drawn collapsed. */
  collapsed?: readonly string[] | undefined;
  /** Where the user placed root-level nodes (the layout sidecar): left out of the layout, they move no other node. */
  pinned?: Readonly<Record<string, Point>> | undefined;
  /** ELK's placement of a level by its key (levelLayout.ts); omitted: the memo of ELK's results. */
  placement?: ((key: string) => LevelPlacement | undefined) | undefined;
}

/**
 * Nodes and edges of `flat`; `catalog` gives ports and block kinds (without it blocks show no ports). Each level (the
 * root, each expanded subsystem) is placed as ELK placed a level of its key, or, until ELK has, in columns
 * (layerColumns). Pure, given the placements.
 */
export function layoutFlat(flat: FlatModel, catalog: Catalog | undefined, options: LayoutOptions = {}): LaidOutGraph {
  const configs = new Map(flat.configurations.map((c) => [c.name, c.config]));
  const blocks = new Map<string, BlockNodeData>();
  for (const b of flat.blocks) {
    const cat = catalog && findBlockType(catalog, b.type);
    // ports are shaped by the values the runtime sets (`&name` resolved)
    const raw = configs.get(b.name);
    const config = cat !== undefined && raw !== undefined ? shapingConfig(flat, cat, raw).config : raw;
    blocks.set(b.name, {
      name: b.name,
      label: leafOf(b.name),
      type: b.type,
      from: b.from,
      kind: cat?.kind ?? 'unknown',
      inputs: catalogPorts(cat, config, 'in'),
      outputs: catalogPorts(cat, config, 'out'),
      blockHandles: cat?.kind === 'iblock',
    });
  }

  // Node ids per element, the mount path each lives at, and the edges.
  const mountOfNode = new Map<string, string>();
  for (const name of blocks.keys()) mountOfNode.set(blockNodeId(name), mountOf(name));
  const ends: EndNode[] = [];
  const edges: CanvasEdge[] = [];
  /** The node and handle of a connection end, adding a port the catalog lacks (shown untyped). */
  const attach = (ref: string, dir: 'in' | 'out'): { node: string; handle: string } | undefined => {
    const parsed = parsePortRef(ref);
    const block = parsed && blocks.get(parsed.block);
    if (parsed === undefined || block === undefined) return undefined;
    if (parsed.port === undefined) {
      block.blockHandles = true;
      return { node: blockNodeId(parsed.block), handle: dir === 'in' ? BLOCK_IN : BLOCK_OUT };
    }
    const ports = dir === 'in' ? block.inputs : block.outputs;
    if (!ports.some((p) => p.name === parsed.port)) ports.push({ name: parsed.port, type: null, len: 1 });
    return { node: blockNodeId(parsed.block), handle: dir === 'in' ? inHandle(parsed.port) : outHandle(parsed.port) };
  };
  /** A small node for a connection's missing end (its iblock, e.g. an mqueue), beside the block of the other end. */
  const endNode = (i: number, type: string, beside: string, dir: 'in' | 'out'): { node: string; handle: string } => {
    const id = `end:${i}`;
    ends.push({ id, type: 'end', position: { x: 0, y: 0 }, data: { type, label: leafOf(type) }, width: SMALL_WIDTH, height: SMALL_HEIGHT });
    mountOfNode.set(id, mountOfNode.get(beside) ?? '');
    return { node: id, handle: dir === 'in' ? BLOCK_IN : BLOCK_OUT };
  };
  flat.connections.forEach((c, i) => {
    const declared = { src: c.src === null ? undefined : attach(c.src, 'out'), tgt: c.tgt === null ? undefined : attach(c.tgt, 'in') };
    if ((c.src !== null && declared.src === undefined) || (c.tgt !== null && declared.tgt === undefined)) return;
    const other = declared.src ?? declared.tgt;
    if (other === undefined) return;
    const type = c.type ?? 'iblock';
    const src = declared.src ?? endNode(i, type, other.node, 'out');
    const tgt = declared.tgt ?? endNode(i, type, other.node, 'in');
    edges.push({
      id: `edge:${i}`,
      source: src.node,
      sourceHandle: src.handle,
      target: tgt.node,
      targetHandle: tgt.handle,
      data: { src: c.src, tgt: c.tgt, type: c.type },
      ariaLabel: connectionLabel(c.src, c.tgt),
      zIndex: EDGE_Z,
    });
  });

  /** A node's size and handles: a block's port rows (inputs left, outputs right), an iblock's or end's handles at its middle. */
  const itemOf = (id: string): Item => {
    const b = id.startsWith('block:') ? blocks.get(id.slice('block:'.length)) : undefined;
    const middle = (height: number): LevelPort[] => [
      { id: BLOCK_IN, side: 'WEST', y: height / 2 },
      { id: BLOCK_OUT, side: 'EAST', y: height / 2 },
    ];
    if (b === undefined || isSmallBlock(b)) return { id, width: SMALL_WIDTH, height: SMALL_HEIGHT, ports: middle(SMALL_HEIGHT) };
    const height = blockHeight(Math.max(b.inputs.length, b.outputs.length));
    const ports: LevelPort[] = [
      ...b.inputs.map((p, i): LevelPort => ({ id: inHandle(p.name), side: 'WEST', y: portRowY(i) })),
      ...b.outputs.map((p, i): LevelPort => ({ id: outHandle(p.name), side: 'EAST', y: portRowY(i) })),
      ...(b.blockHandles ? middle(height) : []),
    ];
    return { id, width: blockWidth(b), height, ports };
  };

  // The tree of mount paths, each level with its direct items.
  const levels = new Map<string, Level>();
  const levelOf = (path: string): Level => {
    let l = levels.get(path);
    if (l === undefined) {
      l = { path, items: [] };
      levels.set(path, l);
      if (path !== '') levelOf(mountOf(path)).items.push({ id: groupNodeId(path), width: 0, height: 0, ports: [], group: l });
    }
    return l;
  };
  levelOf('');
  const collapsed = new Set(options.collapsed ?? []);
  /** The outermost collapsed subsystem at or above `path`. */
  const collapsedAt = (path: string): string | undefined => {
    for (let i = path.indexOf('/'); ; i = path.indexOf('/', i + 1)) {
      const prefix = i === -1 ? path : path.slice(0, i);
      if (collapsed.has(prefix)) return prefix;
      if (i === -1) return undefined;
    }
  };
  /** The node that shows node `id`: itself, or the collapsed subsystem it is hidden in. */
  const shownAs = new Map<string, string>();
  const hiddenBlocks = new Map<string, number>();
  for (const [id, path] of mountOfNode) {
    const c = path === '' ? undefined : collapsedAt(path);
    if (c === undefined) {
      levelOf(path).items.push(itemOf(id));
      continue;
    }
    const gid = groupNodeId(c);
    shownAs.set(id, gid);
    const height = SMALL_HEIGHT + 8;
    const ports: LevelPort[] = [
      { id: BLOCK_IN, side: 'WEST', y: height / 2 },
      { id: BLOCK_OUT, side: 'EAST', y: height / 2 },
    ];
    if (!hiddenBlocks.has(c)) levelOf(mountOf(c)).items.push({ id: gid, width: BLOCK_WIDTH, height, ports, collapsed: c });
    hiddenBlocks.set(c, (hiddenBlocks.get(c) ?? 0) + (id.startsWith('block:') ? 1 : 0));
  }

  /** The item of `level` that holds node `id` (itself, or the group of the subsystem it lives in). */
  const itemAt = (level: Level, id: string): string | undefined => {
    const path = mountOfNode.get(id) ?? '';
    if (path === level.path) return id;
    const prefix = level.path === '' ? '' : `${level.path}/`;
    if (!path.startsWith(prefix)) return undefined;
    const child = path.slice(prefix.length).split('/')[0] as string;
    return groupNodeId(prefix + child);
  };

  // Each edge is laid out at one level: where its ends' mount paths meet (above, both ends are in one item; below,
  // one end is outside).
  const meet = (a: string, b: string): string => {
    if (a === b) return a;
    const as = a === '' ? [] : a.split('/');
    const bs = b === '' ? [] : b.split('/');
    let i = 0;
    while (i < as.length && i < bs.length && as[i] === bs[i]) i++;
    return as.slice(0, i).join('/');
  };
  const edgesAt = new Map<string, CanvasEdge[]>();
  for (const e of edges) {
    const at = meet(mountOfNode.get(e.source) ?? '', mountOfNode.get(e.target) ?? '');
    const list = edgesAt.get(at);
    if (list === undefined) edgesAt.set(at, [e]);
    else list.push(e);
  }

  const positions = new Map<string, Point>();
  const pending: LevelGraph[] = [];
  const pendingKeys = new Set<string>();
  const placementOf = options.placement ?? cachedPlacement;
  const pinned = options.pinned ?? {};
  /** ELK's route of an edge between two items of one level (blocks, ends), relative to that level's origin, and where ELK put its source. */
  const routes = new Map<string, { points: readonly Point[]; source: Point }>();
  /** A node id relative to the mount path `path` (`block:c0/r1` at `c0` is `block:r1`). */
  const relativeTo = (path: string, id: string): string => {
    const colon = id.indexOf(':');
    const name = id.slice(colon + 1);
    return path !== '' && name.startsWith(`${path}/`) ? id.slice(0, colon + 1) + name.slice(path.length + 1) : id;
  };
  /** Lays out a level's items from (x0, y0); returns the extent they take and the level's key. */
  const place = (level: Level, x0: number, y0: number): { width: number; height: number; key: string } => {
    const childKeys = new Map<string, string>();
    for (const it of level.items) {
      if (it.group === undefined) continue;
      const inner = place(it.group, GROUP_PAD, GROUP_HEADER + GROUP_PAD / 2);
      it.width = inner.width + 2 * GROUP_PAD;
      it.height = inner.height + GROUP_HEADER + GROUP_PAD;
      it.ports = [];
      childKeys.set(it.id, inner.key);
    }
    // Nodes the user placed are not laid out: they stay where they were put, and moving one moves no other.
    const laid = level.items.filter((it) => !(level.path === '' && it.id in pinned));
    const byId = new Map(laid.map((it) => [it.id, it]));
    const rel = (id: string): string => relativeTo(level.path, id);
    /** The port of item `it` that an edge's end at node `node`, handle `handle` goes through. */
    const portAt = (it: Item, node: string, handle: string | null | undefined, side: 'WEST' | 'EAST'): string => {
      if (it.group === undefined) return it.collapsed !== undefined ? (side === 'WEST' ? BLOCK_IN : BLOCK_OUT) : (handle ?? '');
      const id = `${side === 'WEST' ? 'i' : 'o'}:${relativeTo(it.group.path, node)}.${handle ?? ''}`;
      if (!it.ports.some((p) => p.id === id)) it.ports.push({ id, side });
      return id;
    };
    const flows: [string, string][] = [];
    const levelEdges: LevelEdge[] = [];
    const direct = new Map<string, string>();
    const taken = new Set<string>();
    for (const e of edgesAt.get(level.path) ?? []) {
      const a = itemAt(level, e.source);
      const b = itemAt(level, e.target);
      const ia = a === undefined ? undefined : byId.get(a);
      const ib = b === undefined ? undefined : byId.get(b);
      if (ia === undefined || ib === undefined || a === b) continue;
      flows.push([ia.id, ib.id]);
      const sourcePort = portAt(ia, e.source, e.sourceHandle, 'EAST');
      const targetPort = portAt(ib, e.target, e.targetHandle, 'WEST');
      let id = `${rel(ia.id)}|${sourcePort}|${rel(ib.id)}|${targetPort}`;
      while (taken.has(id)) id += "'";
      taken.add(id);
      levelEdges.push({ id, source: rel(ia.id), sourcePort, target: rel(ib.id), targetPort });
      if (ia.id === e.source && ib.id === e.target) direct.set(e.id, id);
    }
    const levelItems: LevelItem[] = laid.map((it) => ({ id: rel(it.id), width: it.width, height: it.height, ports: it.ports, child: childKeys.get(it.id) }));
    const key = levelKey(levelItems, levelEdges);
    // A node the user placed is where they put it (its edges, a loop's run below it, follow that place).
    for (const it of level.items) if (!byId.has(it.id)) positions.set(it.id, pinned[it.id] ?? { x: x0, y: y0 });
    const placement = placementOf(key);
    if (placement !== undefined) {
      for (const it of laid) {
        const p = placement.positions[rel(it.id)] ?? { x: 0, y: 0 };
        positions.set(it.id, { x: x0 + p.x, y: y0 + p.y });
      }
      for (const [edge, id] of direct) {
        const route = placement.routes[id];
        const source = placement.positions[id.slice(0, id.indexOf('|'))];
        if (route !== undefined && source !== undefined) routes.set(edge, { points: route, source });
      }
      return { width: placement.width, height: placement.height, key };
    }
    if (!pendingKeys.has(key)) {
      pendingKeys.add(key);
      pending.push({ key, items: levelItems, edges: levelEdges });
    }
    // Until ELK has laid it out: in columns by dataflow.
    const columns = layerColumns(laid, flows);
    let x = x0;
    let height = 0;
    for (const column of columns) {
      let y = y0;
      for (const it of column) {
        positions.set(it.id, { x, y });
        y += it.height + ROW_GAP;
      }
      height = Math.max(height, y - ROW_GAP - y0);
      x += Math.max(...column.map((i) => i.width)) + LAYER_GAP;
    }
    return { width: Math.max(0, x - LAYER_GAP - x0), height, key };
  };
  const root = levelOf('');
  place(root, 0, 0);
  clearOfPinned(root.items, positions, pinned);

  // Parents before their children, as React Flow wants them.
  const nodes: CanvasNode[] = [];
  const endById = new Map(ends.map((e) => [e.id, e]));
  const emit = (level: Level): void => {
    const parentId = level.path === '' ? undefined : groupNodeId(level.path);
    const depth = level.path === '' ? 0 : level.path.split('/').length;
    const sorted = [...level.items].sort((a, b) => (a.id < b.id ? -1 : a.id > b.id ? 1 : 0));
    for (const it of sorted) {
      const position = positions.get(it.id) ?? { x: 0, y: 0 };
      const parent = parentId === undefined ? {} : { parentId, extent: 'parent' as const };
      if (it.group !== undefined || it.collapsed !== undefined) {
        const path = it.group?.path ?? (it.collapsed as string);
        const data = { path, label: leafOf(path), collapsed: it.group === undefined, blocks: it.group === undefined ? (hiddenBlocks.get(path) ?? 0) : 0 };
        nodes.push({
          id: it.id,
          type: 'subsystem',
          position,
          ...parent,
          data,
          width: it.width,
          height: it.height,
          style: { width: it.width, height: it.height },
          zIndex: depth,
        });
        if (it.group !== undefined) emit(it.group);
      } else if (it.id.startsWith('block:')) {
        nodes.push({
          id: it.id,
          type: 'block',
          position,
          ...parent,
          data: blocks.get(it.id.slice('block:'.length)) as BlockNodeData,
          width: it.width,
          height: it.height,
          zIndex: NODE_Z,
        });
      } else {
        nodes.push({ ...(endById.get(it.id) as EndNode), position, ...parent, zIndex: NODE_Z });
      }
    }
  };
  emit(levelOf(''));
  // Edges into a collapsed subsystem end at its handles; edges inside one are not drawn.
  const shown: CanvasEdge[] = [];
  for (const e of edges) {
    const source = shownAs.get(e.source);
    const target = shownAs.get(e.target);
    if (source === undefined && target === undefined) shown.push({ ...e });
    else if (source !== target)
      shown.push({
        ...e,
        ...(source === undefined ? {} : { source, sourceHandle: BLOCK_OUT }),
        ...(target === undefined ? {} : { target, targetHandle: BLOCK_IN }),
      });
  }
  // An edge ELK routed follows its route; one whose target is not right of its source runs back under both nodes.
  const boxes = new Map<string, Box>();
  for (const n of nodes) {
    const p = n.parentId === undefined ? undefined : boxes.get(n.parentId);
    const x = (p?.left ?? 0) + n.position.x;
    const y = (p?.top ?? 0) + n.position.y;
    boxes.set(n.id, { left: x, top: y, bottom: y + (n.height ?? 0), right: x + (n.width ?? 0) });
  }
  /** The horizontal runs drawn so far (ELK's routes, feedback edges placed), which a feedback edge keeps clear of. */
  const runs: Run[] = [];
  const loops: CanvasEdge[] = [];
  for (const e of shown) {
    const route = routes.get(e.id);
    const first = route?.points[0];
    if (route !== undefined && first !== undefined && e.source !== e.target) {
      e.type = 'routed';
      e.data = { ...(e.data as CanvasEdgeData), route: route.points.map((p) => ({ x: p.x - first.x, y: p.y - first.y })) };
      const s = boxes.get(e.source);
      if (s !== undefined) runs.push(...horizontalRuns(route.points, { x: s.left - route.source.x, y: s.top - route.source.y }));
      continue;
    }
    const s = boxes.get(e.source);
    const t = boxes.get(e.target);
    if (s === undefined || t === undefined || t.left >= s.right) continue;
    loops.push(e);
  }
  /** The mount path of the level a node is laid out at. */
  const levelPathOf = (id: string): string => (id.startsWith('group:') ? mountOf(id.slice('group:'.length)) : (mountOfNode.get(id) ?? ''));
  for (const e of loops) {
    const s = boxes.get(e.source) as Box;
    const t = boxes.get(e.target) as Box;
    // Below the items of the level where its ends meet that hold them (a subsystem's whole box, so it runs clear of the
    // routes inside it), and of every item of that level it would pass through, on a run no other edge takes.
    const level = levels.get(meet(levelPathOf(e.source), levelPathOf(e.target)));
    const holders = (level?.items ?? []).map((it) => boxes.get(it.id)).filter((b): b is Box => b !== undefined);
    const holding = (b: Box): Box => holders.find((h) => h.left <= b.left && h.right >= b.right && h.top <= b.top && h.bottom >= b.bottom) ?? b;
    const from = t.left - FEEDBACK_LEAD;
    const to = s.right + FEEDBACK_LEAD;
    const below = clearRun(Math.max(holding(s).bottom, holding(t).bottom) + FEEDBACK_DROP, from, to, holders, runs);
    runs.push({ y: below, from, to });
    e.type = 'feedback';
    e.data = { ...(e.data as CanvasEdgeData), below };
  }
  return { nodes, edges: shown, pending };
}

interface Box {
  left: number;
  top: number;
  right: number;
  bottom: number;
}

/** A horizontal stretch of an edge, in canvas coordinates. */
interface Run {
  y: number;
  from: number;
  to: number;
}

/** The horizontal stretches of an ELK route, moved by `by` (from its level's frame to the canvas). */
function horizontalRuns(route: readonly Point[], by: Point): Run[] {
  const out: Run[] = [];
  for (let i = 1; i < route.length; i++) {
    const a = route[i - 1] as Point;
    const b = route[i] as Point;
    if (Math.abs(a.y - b.y) < 1) out.push({ y: a.y + by.y, from: Math.min(a.x, b.x) + by.x, to: Math.max(a.x, b.x) + by.x });
  }
  return out;
}

/**
 * The first y at or below `y` where a horizontal run from `from` to `to` passes through none of `boxes` (with the drop's
 * margin) and keeps FEEDBACK_SPREAD from every run of `runs` it shares an x range with.
 */
function clearRun(y: number, from: number, to: number, boxes: readonly Box[], runs: readonly Run[]): number {
  for (let at = y, tries = 0; tries < 1000; tries++) {
    const box = boxes.find((b) => b.left < to && b.right > from && b.top - FEEDBACK_DROP < at && b.bottom + FEEDBACK_DROP > at);
    if (box !== undefined) {
      at = box.bottom + FEEDBACK_DROP;
      continue;
    }
    const run = runs.find((r) => r.from < to && r.to > from && Math.abs(r.y - at) < FEEDBACK_SPREAD);
    if (run === undefined) return at;
    at = run.y + FEEDBACK_SPREAD;
  }
  return y;
}

/** The gap kept between laid-out root-level nodes and the ones the user placed (less than a drop keeps: a node dropped clear of the others moves none). */
const PINNED_GAP = 8;

/**
 * Root-level nodes the layout placed go below the ones the user placed when any of them would cover one (a ptrig
 * merged beside a trig the user moved, a block added without a drop into a system built by drops): the layout's
 * arrangement is kept, shifted as a whole.
 */
function clearOfPinned(items: readonly Item[], positions: Map<string, Point>, pinned: Readonly<Record<string, Point>>): void {
  const rect = (it: Item, at: Point | undefined) => ({ x: at?.x ?? 0, y: at?.y ?? 0, w: it.width, h: it.height });
  const fixed = items.filter((it) => it.id in pinned).map((it) => rect(it, pinned[it.id]));
  const auto = items.filter((it) => !(it.id in pinned)).map((it) => ({ id: it.id, ...rect(it, positions.get(it.id)) }));
  const covers = (a: { x: number; y: number; w: number; h: number }, b: { x: number; y: number; w: number; h: number }): boolean =>
    a.x < b.x + b.w + PINNED_GAP && b.x < a.x + a.w + PINNED_GAP && a.y < b.y + b.h + PINNED_GAP && b.y < a.y + a.h + PINNED_GAP;
  if (!auto.some((a) => fixed.some((f) => covers(a, f)))) return;
  const dy = Math.max(...fixed.map((f) => f.y + f.h)) + PINNED_GAP - Math.min(...auto.map((a) => a.y));
  for (const a of auto) positions.set(a.id, { x: a.x, y: a.y + dy });
}
