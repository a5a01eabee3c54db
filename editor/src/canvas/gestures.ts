// Canvas gestures as document commands (no React): a drag from handle to
// handle is a `connect`, a deleted selection is `deleteBlock` / `unmount`
// / `deleteConnection`, and the layout sidecar places the nodes the user
// moved. The commands decide own versus inherited, not the canvas.
import type { Catalog, Command, FlatModel, RemovedView, SingleCommand } from '@usc/shared-schema';
import type { Layout } from '../store/layoutSidecar';
import { BLOCK_IN, BLOCK_OUT, blockNodeId, connectionLabel, layoutFlat, type CanvasEdge, type CanvasGraph, type CanvasNode } from './layout';

/** A React Flow connection: the nodes and handles a drag joined. */
export interface HandlePair {
  source: string | null;
  sourceHandle?: string | null | undefined;
  target: string | null;
  targetHandle?: string | null | undefined;
}

const BLOCK_PREFIX = 'block:';
const GROUP_PREFIX = 'group:';

/** A handle as a connection end: `BLOCK.PORT`, or `BLOCK` for the block's own handle (an iblock); undefined for any other node. */
function endOf(node: string | null, handle: string | null | undefined, own: string, prefix: 'in:' | 'out:'): string | undefined {
  if (node === null || !node.startsWith(BLOCK_PREFIX)) return undefined;
  const block = node.slice(BLOCK_PREFIX.length);
  if (handle === own || handle === null || handle === undefined) return block;
  return handle.startsWith(prefix) ? `${block}.${handle.slice(prefix.length)}` : undefined;
}

/** A handle as React Flow reports it at the end of a drag. */
export interface DraggedHandle {
  nodeId: string;
  id?: string | null | undefined;
  type: 'source' | 'target';
}

/** The pair of a drag from `from` to `to`, source first whichever way it was drawn. */
export function handlePair(from: DraggedHandle, to: DraggedHandle): HandlePair {
  const [s, t] = from.type === 'source' ? [from, to] : [to, from];
  return { source: s.nodeId, sourceHandle: s.id, target: t.nodeId, targetHandle: t.id };
}

/** The `connect` command of a drag from an output handle to an input handle; undefined when an end is no block's. */
export function connectCommand(c: HandlePair): Command | undefined {
  const src = endOf(c.source, c.sourceHandle, BLOCK_OUT, 'out:');
  const tgt = endOf(c.target, c.targetHandle, BLOCK_IN, 'in:');
  return src === undefined || tgt === undefined ? undefined : { kind: 'connect', src, tgt };
}

/**
 * The commands that delete a selection: a block, a subsystem (a mount of
 * the root is unmounted; a deeper one is refused by deleting it as a
 * block, which names it), and the connections not already going with a
 * deleted node.
 */
export function deleteCommands(nodes: readonly Pick<CanvasNode, 'id'>[], edges: readonly Pick<CanvasEdge, 'source' | 'target' | 'data'>[]): SingleCommand[] {
  const out: SingleCommand[] = [];
  const gone = new Set(nodes.map((n) => n.id));
  const groups = nodes.filter((n) => n.id.startsWith(GROUP_PREFIX)).map((n) => n.id.slice(GROUP_PREFIX.length));
  // A deleted subsystem's own nodes go with it (React Flow hands them over too).
  const inGroup = (id: string): boolean => groups.some((g) => id.slice(id.indexOf(':') + 1).startsWith(`${g}/`));
  for (const n of nodes) {
    if (inGroup(n.id)) continue;
    if (n.id.startsWith(BLOCK_PREFIX)) out.push({ kind: 'deleteBlock', name: n.id.slice(BLOCK_PREFIX.length) });
    else if (n.id.startsWith(GROUP_PREFIX)) out.push({ kind: 'unmount', name: n.id.slice(GROUP_PREFIX.length) });
  }
  for (const e of edges) {
    if (gone.has(e.source) || gone.has(e.target) || inGroup(e.source) || inGroup(e.target) || e.data === undefined) continue;
    out.push({ kind: 'deleteConnection', src: e.data.src, tgt: e.data.tgt });
  }
  return out;
}

/**
 * The nodes with the user's positions: a root-level block or subsystem the
 * user moved or dropped goes there, and only those can be dragged.
 * Subsystems come first (in their order, so a parent stays before its
 * children): drawn first, a block the user put over one stays visible.
 */
export function placeNodes(nodes: readonly CanvasNode[], layout: Layout): CanvasNode[] {
  const groupsFirst = [...nodes.filter((n) => n.type === 'subsystem'), ...nodes.filter((n) => n.type !== 'subsystem')];
  return groupsFirst.map((n) => {
    const movable = n.parentId === undefined && n.type !== 'end';
    const at = layout[n.id];
    return { ...n, draggable: movable, ...(movable && at !== undefined ? { position: at } : {}) } as CanvasNode;
  });
}

/**
 * The graph of the flat model without the root's removes, with what they
 * take away marked: removed blocks become `removed` nodes (drawn faded,
 * with a restore button; not selectable), removed connections `removed`
 * edges (their accessible name says so).
 */
export function markRemoved(graph: CanvasGraph, removed: RemovedView): CanvasGraph {
  const blocks = new Set(removed.blocks.map(blockNodeId));
  const connections = new Set(removed.connections.map((c) => connectionLabel(c.src, c.tgt)));
  return {
    nodes: graph.nodes.map((n) => (n.type === 'block' && blocks.has(n.id) ? { ...n, data: { ...n.data, removed: true }, selectable: false } : n)),
    edges: graph.edges.map((e) =>
      e.ariaLabel !== undefined && connections.has(e.ariaLabel)
        ? { ...e, className: 'removed', ariaLabel: `removed ${e.ariaLabel}`, selectable: false, deletable: false }
        : e,
    ),
  };
}

/** Blocks some of whose configuration is set above their own system (an override), marked so the canvas can show it. */
export function markOverridden(graph: CanvasGraph, flat: FlatModel): CanvasGraph {
  const from = new Map(flat.blocks.map((b) => [b.name, b.from]));
  const overridden = new Set(flat.configurations.filter((c) => Object.values(c.from).some((f) => f !== from.get(c.name))).map((c) => blockNodeId(c.name)));
  if (overridden.size === 0) return graph;
  return { ...graph, nodes: graph.nodes.map((n) => (n.type === 'block' && overridden.has(n.id) ? { ...n, data: { ...n.data, overridden: true } } : n)) };
}

/**
 * The graph the canvas draws of a composed document (the canvas and the
 * store's drop placement use the same): with removes, the model without
 * them is laid out (a removed element keeps its place) and what they take
 * away is marked; blocks with overrides are marked.
 */
export function canvasGraph(
  flat: FlatModel | undefined,
  removed: RemovedView | undefined,
  catalog: Catalog | undefined,
  collapsed: readonly string[] | undefined,
): CanvasGraph {
  if (flat === undefined) return { nodes: [], edges: [] };
  if (removed === undefined) return markOverridden(layoutFlat(flat, catalog, { collapsed }), flat);
  return markOverridden(markRemoved(layoutFlat(removed.flat, catalog, { collapsed }), removed), flat);
}

interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** The gap kept between a dropped node and the ones it would cover. */
const DROP_GAP = 16;
/** Rounding slack: a spot computed flush with a node's gap is free. */
const EPS = 1e-6;

/**
 * Where a node of `size` dropped at `at` (its top-left corner) goes so that
 * it covers no root-level node (nor comes within DROP_GAP of one): `at` when
 * it is free, else the free spot nearest to it. The nearest free spot lies
 * on the edge of a node's rectangle grown by the gap, so it is found among
 * the spots whose x is `at.x` or flush left or right of a node and whose y
 * is `at.y` or flush above or below one; of those free, the nearest (ties:
 * the upper, then the left one). Deterministic, pure; nested nodes are
 * inside their root-level group, which counts whole.
 */
export function clearSpot(at: { x: number; y: number }, size: { width: number; height: number }, nodes: readonly CanvasNode[]): { x: number; y: number } {
  const rects: Rect[] = nodes
    .filter((n) => n.parentId === undefined)
    .map((n) => ({ x: n.position.x, y: n.position.y, width: n.width ?? 0, height: n.height ?? 0 }));
  const covers = (x: number, y: number): boolean =>
    rects.some(
      (r) =>
        x < r.x + r.width + DROP_GAP - EPS &&
        r.x < x + size.width + DROP_GAP - EPS &&
        y < r.y + r.height + DROP_GAP - EPS &&
        r.y < y + size.height + DROP_GAP - EPS,
    );
  if (!covers(at.x, at.y)) return { ...at };
  const xs = [at.x, ...rects.flatMap((r) => [r.x - DROP_GAP - size.width, r.x + r.width + DROP_GAP])];
  const ys = [at.y, ...rects.flatMap((r) => [r.y - DROP_GAP - size.height, r.y + r.height + DROP_GAP])];
  let best: { x: number; y: number; d: number } | undefined;
  for (const y of ys) {
    for (const x of xs) {
      const d = (x - at.x) ** 2 + (y - at.y) ** 2;
      if (best !== undefined && (d > best.d || (d === best.d && (y > best.y || (y === best.y && x >= best.x))))) continue;
      if (!covers(x, y)) best = { x, y, d };
    }
  }
  // Right of the rightmost node is always free, so there is a best.
  return best === undefined ? { ...at } : { x: best.x, y: best.y };
}

/**
 * Where the node `id` just added (a block, or a subsystem whose size the
 * layout gave it once its file was composed) goes when dropped at `at`:
 * the free spot nearest to `at` among the other root-level nodes where the
 * canvas draws them (`nodes`: the graph with the node in it, `layout` the
 * user's positions). `at` when the graph does not hold the node.
 */
export function dropSpot(nodes: readonly CanvasNode[], layout: Layout, id: string, at: { x: number; y: number }): { x: number; y: number } {
  const placed = placeNodes(nodes, layout);
  const node = placed.find((n) => n.id === id);
  if (node === undefined) return { ...at };
  return clearSpot(
    at,
    { width: node.width ?? 0, height: node.height ?? 0 },
    placed.filter((n) => n.id !== id),
  );
}
