// Canvas gestures as document commands (no React): a drag from handle to
// handle is a `connect`, a deleted selection is `deleteBlock` / `unmount`
// / `deleteConnection`, and the layout sidecar places the nodes the user
// moved (drop placement itself is dropPlacement.ts, on plain boxes). The
// commands decide own versus inherited, not the canvas.
import type { Catalog, Command, FlatModel, RemovedView, SingleCommand } from '@usc/shared-schema';
import type { Box } from './dropPlacement';
import type { Layout } from './layoutSidecar';
import { BLOCK_IN, BLOCK_OUT, blockNodeId, connectionLabel, layoutFlat, type CanvasEdge, type CanvasGraph, type CanvasNode, type LaidOutGraph } from './layout';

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
 * away is marked; blocks with overrides are marked. The nodes the user
 * placed (`layout`) are left out of the layout; `pending` lists the levels
 * ELK has yet to lay out (levelLayout.ts).
 */
export function canvasGraph(
  flat: FlatModel | undefined,
  removed: RemovedView | undefined,
  catalog: Catalog | undefined,
  collapsed: readonly string[] | undefined,
  layout: Layout = {},
): LaidOutGraph {
  if (flat === undefined) return { nodes: [], edges: [], pending: [] };
  const laid = layoutFlat(removed?.flat ?? flat, catalog, { collapsed, pinned: layout });
  return { ...markOverridden(removed === undefined ? laid : markRemoved(laid, removed), flat), pending: laid.pending };
}

/**
 * The root-level nodes (blocks, subsystem groups, iblock ends) as plain
 * boxes where the canvas draws them (`layout`: the user's positions over
 * the laid-out ones), for drop placement; nested nodes are inside their
 * root-level group, which counts whole.
 */
export function rootBoxes(nodes: readonly CanvasNode[], layout: Layout): Box[] {
  return placeNodes(nodes, layout)
    .filter((n) => n.parentId === undefined)
    .map((n) => ({ id: n.id, x: n.position.x, y: n.position.y, width: n.width ?? 0, height: n.height ?? 0 }));
}
