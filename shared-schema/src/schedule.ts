// Computed schedules (composition.md section 5, rule book 4.7): the
// built-in `dataflow` plugin, and the nodes and edges a schedules entry
// hands to any plugin.
import { compareBytes } from './canonical.js';
import type { ChainEntry } from './plugin.js';

export interface DataflowResult {
  chain0: ChainEntry[];
  /** Edges ignored to break cycles, in the order they were ignored: [from, to]. */
  ignored: [string, string][];
}

/**
 * Orders `nodes` so that each runs after the nodes that feed it: Kahn's
 * algorithm taking the ready node whose name sorts first (byte order); when
 * none is ready (a cycle), the remaining node that sorts first is taken and
 * its edges from the other remaining nodes are ignored (and returned, in
 * byte order of their source). Edges to or from unknown nodes are ignored.
 * Never fails.
 */
export function dataflow(nodes: readonly string[], edges: readonly (readonly [string, string])[]): DataflowResult {
  const order = [...new Set(nodes)].sort(compareBytes);
  const preds = new Map<string, Set<string>>(order.map((n) => [n, new Set()]));
  const succs = new Map<string, Set<string>>(order.map((n) => [n, new Set()]));
  for (const [a, b] of edges) {
    if (a === b || !preds.has(a) || !preds.has(b)) continue;
    preds.get(b)!.add(a);
    succs.get(a)!.add(b);
  }
  const pending = new Map<string, number>(order.map((n) => [n, preds.get(n)!.size]));
  const taken = new Set<string>();
  const chain0: ChainEntry[] = [];
  const ignored: [string, string][] = [];
  const take = (n: string): void => {
    taken.add(n);
    chain0.push({ b: `#${n}`, num_steps: 1 });
    for (const s of succs.get(n)!) if (!taken.has(s)) pending.set(s, pending.get(s)! - 1);
  };
  while (taken.size < order.length) {
    // The order is small (one level's blocks): a scan per step keeps the
    // tie break obvious.
    const ready = order.find((n) => !taken.has(n) && pending.get(n) === 0);
    if (ready !== undefined) {
      take(ready);
      continue;
    }
    const n = order.find((x) => !taken.has(x)) as string;
    for (const m of [...preds.get(n)!].sort(compareBytes)) if (!taken.has(m)) ignored.push([m, n]);
    take(n);
  }
  return { chain0, ignored };
}
