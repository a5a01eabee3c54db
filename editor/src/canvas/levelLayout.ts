// The layout of one level of the canvas (the root, or the inside of one
// subsystem) by ELK's layered algorithm: its items (blocks, iblock ends,
// child subsystems as boxes of the size their own level gave them) with
// their ports at the handles' places, the connections between them routed
// orthogonally around the boxes, long chains wrapped so that a level fills a
// screen-shaped area. A level is keyed by what it holds, named relative to
// itself (sizes, ports, connections, its children's keys), so the same
// file mounted many times is laid out once, and an edit that changes no
// structure (a value, an override) lays out nothing. No DOM, no React: the
// layout worker (layoutWorker.ts) runs placeLevels() off the page's thread.

/** A port of an item: a block's handle at its row (`y` from the top), or a point on a subsystem's border ELK places. */
export interface LevelPort {
  id: string;
  side: 'WEST' | 'EAST';
  y?: number | undefined;
}

export interface LevelItem {
  /** The canvas node id relative to the level (`block:r0`, `group:c1`, `end:4`). */
  id: string;
  width: number;
  height: number;
  ports: LevelPort[];
  /** An expanded subsystem: the key of its level, whose placement gives its size. */
  child?: string | undefined;
}

export interface LevelEdge {
  id: string;
  source: string;
  sourcePort: string;
  target: string;
  targetPort: string;
}

/** One level as ELK lays it out; `key` names it (equal keys: equal layouts). */
export interface LevelGraph {
  key: string;
  items: LevelItem[];
  edges: LevelEdge[];
}

export interface Point {
  x: number;
  y: number;
}

/** Where ELK put a level's items (their top-left corners) and how it routed its edges (start, bends, end), relative to the level. */
export interface LevelPlacement {
  width: number;
  height: number;
  positions: Readonly<Record<string, Point>>;
  routes: Readonly<Record<string, readonly Point[]>>;
}

/** A subsystem's frame around its level: the padding and the header its label needs. */
export const GROUP_PAD = 14;
export const GROUP_HEADER = 30;

/** cyrb53, a fast 53-bit string hash: a level key of any size in 14 characters. */
function hash(text: string): string {
  let h1 = 0xdeadbeef;
  let h2 = 0x41c6ce57;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    h1 = Math.imul(h1 ^ c, 2654435761);
    h2 = Math.imul(h2 ^ c, 1597334677);
  }
  h1 = Math.imul(h1 ^ (h1 >>> 16), 2246822507) ^ Math.imul(h2 ^ (h2 >>> 13), 3266489909);
  h2 = Math.imul(h2 ^ (h2 >>> 16), 2246822507) ^ Math.imul(h1 ^ (h1 >>> 13), 3266489909);
  return (4294967296 * (2097151 & h2) + (h1 >>> 0)).toString(36);
}

/** The key of a level: its items and edges in a canonical order (children by their keys), hashed. */
export function levelKey(items: readonly LevelItem[], edges: readonly LevelEdge[]): string {
  const byId = (a: { id: string }, b: { id: string }): number => (a.id < b.id ? -1 : a.id > b.id ? 1 : 0);
  const parts = [...items].sort(byId).map((i) => [i.id, i.child ?? [i.width, i.height], i.ports.map((p) => [p.id, p.side, p.y ?? null])]);
  const text = JSON.stringify([parts, [...edges].sort(byId).map((e) => [e.id, e.source, e.sourcePort, e.target, e.targetPort])]);
  return `${hash(text)}.${text.length.toString(36)}`;
}

/** Placements by level key: a memo of ELK's results, shared by the canvas and the store's drop placement. */
const placements = new Map<string, LevelPlacement>();
const MAX_PLACEMENTS = 4000;

export function cachedPlacement(key: string): LevelPlacement | undefined {
  return placements.get(key);
}

export function keepPlacements(found: Iterable<readonly [string, LevelPlacement]>): void {
  for (const [key, p] of found) {
    if (placements.size >= MAX_PLACEMENTS) placements.delete(placements.keys().next().value as string);
    placements.set(key, p);
  }
}

/** ELK's layout() as elkjs gives it (elk.bundled.js, or its worker). */
export interface ElkLike {
  layout(graph: ElkGraph): Promise<ElkGraph>;
}

interface ElkPort {
  id: string;
  x?: number;
  y?: number;
  width?: number;
  height?: number;
  layoutOptions?: Record<string, string>;
}
interface ElkSection {
  startPoint: Point;
  endPoint: Point;
  bendPoints?: Point[];
}
export interface ElkGraph {
  id: string;
  x?: number;
  y?: number;
  width?: number;
  height?: number;
  layoutOptions?: Record<string, string>;
  children?: ElkGraph[];
  ports?: ElkPort[];
  edges?: { id: string; sources: string[]; targets: string[]; sections?: ElkSection[] }[];
}

/** How a level is laid out: left to right, orthogonal edges, chains wrapped to a screen's shape, unconnected parts packed. */
const LEVEL_OPTIONS: Record<string, string> = {
  'elk.algorithm': 'layered',
  'elk.direction': 'RIGHT',
  'elk.edgeRouting': 'ORTHOGONAL',
  'elk.spacing.nodeNode': '26',
  'elk.layered.spacing.nodeNodeBetweenLayers': '48',
  'elk.spacing.edgeNode': '14',
  'elk.layered.spacing.edgeNodeBetweenLayers': '14',
  'elk.spacing.edgeEdge': '8',
  'elk.layered.wrapping.strategy': 'MULTI_EDGE',
  'elk.aspectRatio': '1.6',
  'elk.separateConnectedComponents': 'true',
  'elk.spacing.componentComponent': '36',
  'elk.layered.considerModelOrder.strategy': 'NODES_AND_EDGES',
  'elk.layered.crossingMinimization.forceNodeModelOrder': 'false',
  'elk.randomSeed': '1',
  'elk.padding': '[top=0,left=0,bottom=0,right=0]',
};

const portId = (item: string, port: string): string => `${item}\u0000${port}`;

function elkGraphOf(level: LevelGraph, size: (item: LevelItem) => { width: number; height: number }): ElkGraph {
  return {
    id: 'level',
    layoutOptions: LEVEL_OPTIONS,
    children: level.items.map((item) => {
      const { width, height } = size(item);
      const fixed = item.ports.every((p) => p.y !== undefined);
      return {
        id: item.id,
        width,
        height,
        layoutOptions: { 'elk.portConstraints': fixed ? 'FIXED_POS' : 'FIXED_SIDE' },
        ports: item.ports.map((p) => ({
          id: portId(item.id, p.id),
          width: 0,
          height: 0,
          ...(p.y === undefined ? {} : { x: p.side === 'WEST' ? 0 : width, y: p.y }),
          layoutOptions: { 'elk.port.side': p.side },
        })),
      };
    }),
    edges: level.edges.map((e) => ({ id: e.id, sources: [portId(e.source, e.sourcePort)], targets: [portId(e.target, e.targetPort)] })),
  };
}

/**
 * Lays out `levels` (children before the levels holding them; a child
 * already placed may be in `known` instead), each by ELK; answers the
 * placement of each. Items are sorted by id first, so the result does not
 * depend on the order they came in.
 */
export async function placeLevels(
  elk: ElkLike,
  levels: readonly LevelGraph[],
  known: (key: string) => LevelPlacement | undefined = () => undefined,
): Promise<[string, LevelPlacement][]> {
  const done = new Map<string, LevelPlacement>();
  const sizeOf = (item: LevelItem): { width: number; height: number } => {
    if (item.child === undefined) return { width: item.width, height: item.height };
    const inner = done.get(item.child) ?? known(item.child);
    if (inner === undefined) throw new Error(`layout: level ${item.child} is not laid out before the level holding it`);
    return { width: inner.width + 2 * GROUP_PAD, height: inner.height + GROUP_HEADER + GROUP_PAD };
  };
  for (const level of levels) {
    if (done.has(level.key)) continue;
    const sorted = { ...level, items: [...level.items].sort((a, b) => (a.id < b.id ? -1 : a.id > b.id ? 1 : 0)) };
    const out = await elk.layout(elkGraphOf(sorted, sizeOf));
    const positions: Record<string, Point> = {};
    for (const c of out.children ?? []) positions[c.id] = { x: c.x ?? 0, y: c.y ?? 0 };
    const routes: Record<string, Point[]> = {};
    for (const e of out.edges ?? []) {
      const s = e.sections?.[0];
      if (s !== undefined) routes[e.id] = [s.startPoint, ...(s.bendPoints ?? []), s.endPoint];
    }
    done.set(level.key, { width: out.width ?? 0, height: out.height ?? 0, positions, routes });
  }
  return [...done];
}
