// The store's layers, checked on its sources: state.ts at the bottom
// imports no other store file, no store file imports the store in a cycle
// (type-only imports count too, unlike ESLint's import-x/no-cycle), and
// the canvas code below the store imports nothing of it.
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const here = path.dirname(fileURLToPath(import.meta.url));
const sources = (dir: string): string[] => readdirSync(dir).filter((f) => /\.tsx?$/.test(f) && !/\.test\.tsx?$/.test(f));

/** The relative imports of a file (value and type imports, re-exports too), as file names of `dir`'s folder or paths. */
function importsOf(dir: string, file: string): string[] {
  const text = readFileSync(path.join(dir, file), 'utf8');
  return [...text.matchAll(/^(?:import|export)\s[^;]*?from\s+'(\.[^']+)'/gms)].map((m) => m[1] as string);
}

/** The import graph of the store: file to the store files it imports. */
function storeGraph(): Map<string, string[]> {
  const files = sources(here);
  return new Map(
    files.map((f) => [
      f,
      importsOf(here, f)
        .filter((p) => p.startsWith('./'))
        .map((p) => `${p.slice(2)}.ts`),
    ]),
  );
}

/** A cycle of the graph as a path `a -> b -> a`, or undefined. */
function findCycle(graph: Map<string, string[]>): string[] | undefined {
  const state = new Map<string, 'open' | 'done'>();
  const visit = (f: string, trail: string[]): string[] | undefined => {
    if (state.get(f) === 'done') return undefined;
    if (state.get(f) === 'open') return [...trail.slice(trail.indexOf(f)), f];
    state.set(f, 'open');
    for (const g of graph.get(f) ?? []) {
      const c = visit(g, [...trail, f]);
      if (c !== undefined) return c;
    }
    state.set(f, 'done');
    return undefined;
  };
  for (const f of [...graph.keys()].sort()) {
    const c = visit(f, []);
    if (c !== undefined) return c;
  }
  return undefined;
}

describe('the store layers', () => {
  it('every import names a store file that exists', () => {
    const graph = storeGraph();
    for (const [f, deps] of graph) for (const d of deps) expect(graph.has(d), `${f} imports ./${d}`).toBe(true);
  });
  it('state.ts is at the bottom: it imports no other store file', () => {
    expect(storeGraph().get('state.ts')).toEqual([]);
  });
  it('has no import cycle, type imports included', () => {
    expect(findCycle(storeGraph())).toBeUndefined();
  });
  it('finds a cycle when there is one', () => {
    expect(
      findCycle(
        new Map([
          ['a.ts', ['b.ts']],
          ['b.ts', ['c.ts']],
          ['c.ts', ['a.ts']],
        ]),
      ),
    ).toEqual(['a.ts', 'b.ts', 'c.ts', 'a.ts']);
    expect(
      findCycle(
        new Map([
          ['a.ts', ['b.ts']],
          ['b.ts', []],
        ]),
      ),
    ).toBeUndefined();
  });
  it('the canvas code below the store imports nothing of it', () => {
    const canvas = path.join(here, '../canvas');
    for (const f of sources(canvas))
      expect(
        importsOf(canvas, f).filter((p) => p.includes('store')),
        f,
      ).toEqual([]);
  });
});
