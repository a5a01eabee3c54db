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
  const ready = new MinHeap(order.filter((n) => pending.get(n) === 0));
  const take = (n: string): void => {
    taken.add(n);
    chain0.push({ b: `#${n}`, num_steps: 1 });
    for (const s of succs.get(n)!) {
      if (taken.has(s)) continue;
      const left = pending.get(s)! - 1;
      pending.set(s, left);
      if (left === 0) ready.push(s);
    }
  };
  let smallest = 0; // every node before it in `order` is taken
  while (taken.size < order.length) {
    const r = ready.pop();
    if (r !== undefined) {
      if (!taken.has(r)) take(r);
      continue;
    }
    while (taken.has(order[smallest] as string)) smallest++;
    const n = order[smallest] as string;
    for (const m of [...preds.get(n)!].sort(compareBytes)) if (!taken.has(m)) ignored.push([m, n]);
    take(n);
  }
  return { chain0, ignored };
}

/** A binary min-heap of names in byte order: the ready set of dataflow(). */
class MinHeap {
  private readonly a: string[] = [];
  constructor(items: readonly string[]) {
    for (const x of items) this.push(x);
  }

  push(x: string): void {
    const a = this.a;
    a.push(x);
    for (let i = a.length - 1; i > 0;) {
      const p = (i - 1) >> 1;
      if (compareBytes(a[p] as string, a[i] as string) <= 0) break;
      [a[p], a[i]] = [a[i] as string, a[p] as string];
      i = p;
    }
  }

  pop(): string | undefined {
    const a = this.a;
    const top = a[0];
    const last = a.pop();
    if (a.length > 0 && last !== undefined) {
      a[0] = last;
      for (let i = 0; ;) {
        const l = 2 * i + 1;
        const r = l + 1;
        let m = i;
        if (l < a.length && compareBytes(a[l] as string, a[m] as string) < 0) m = l;
        if (r < a.length && compareBytes(a[r] as string, a[m] as string) < 0) m = r;
        if (m === i) break;
        [a[m], a[i]] = [a[i] as string, a[m] as string];
        i = m;
      }
    }
    return top;
  }
}
