// Keeps the objects of the nodes and edges that did not change between two
// drawings of the graph: React Flow re-renders a node or edge whose object
// is new, so an edit that changes one block (an override) re-renders that
// block, not the thousands around it.

/** `next` with each element equal to the one of the same id in `prev` replaced by that one (the same array when all are). */
export function keepUnchanged<T extends { id: string }>(prev: readonly T[], next: readonly T[]): T[] {
  if (prev.length === 0) return [...next];
  const before = new Map(prev.map((x) => [x.id, x]));
  let same = prev.length === next.length;
  const out = next.map((x, i) => {
    const was = before.get(x.id);
    const kept = was !== undefined && equal(was, x) ? was : x;
    if (kept !== prev[i]) same = false;
    return kept;
  });
  return same ? (prev as T[]) : out;
}

/** Deep equality of plain data (what nodes and edges hold: numbers, strings, booleans, arrays, objects). */
function equal(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null) return false;
  if (Array.isArray(a) !== Array.isArray(b)) return false;
  const ka = Object.keys(a);
  const kb = Object.keys(b);
  if (ka.length !== kb.length) return false;
  const ra = a as Record<string, unknown>;
  const rb = b as Record<string, unknown>;
  return ka.every((k) => k in rb && equal(ra[k], rb[k]));
}
