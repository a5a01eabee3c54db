// Runs ELK on the levels the canvas has not laid out yet, one request at a
// time, and keeps what it answers in the placements memo (levelLayout.ts);
// listeners hear when placements arrived. No React: the canvas subscribes
// (useLevelLayout), Node tests give it ELK itself instead of the worker.
import { cachedPlacement, keepPlacements, type LevelGraph, type LevelPlacement } from './levelLayout';

/** Lays out `levels` (children first) given the placements of children laid out before. */
export type PlaceLevels = (levels: LevelGraph[], known: [string, LevelPlacement][]) => Promise<[string, LevelPlacement][]>;

export interface LayoutRunner {
  /** Asks for the levels not laid out yet (nothing for those laid out, asked for already, or that failed). */
  run(levels: readonly LevelGraph[]): void;
  /** Whether every level of `levels` is laid out or failed (a failed level stays in columns). */
  settled(levels: readonly LevelGraph[]): boolean;
  subscribe(listener: () => void): () => void;
}

export function createLayoutRunner(place: PlaceLevels, warn: (message: string) => void = console.warn): LayoutRunner {
  const listeners = new Set<() => void>();
  const asked = new Set<string>();
  const failed = new Set<string>();
  let queue: LevelGraph[] = [];
  let busy = false;
  const notify = (): void => {
    for (const l of listeners) l();
  };
  const next = (): void => {
    if (busy || queue.length === 0) return;
    const levels = queue;
    queue = [];
    busy = true;
    const keys = new Set(levels.map((l) => l.key));
    const known: [string, LevelPlacement][] = [];
    for (const l of levels) {
      for (const it of l.items) {
        const p = it.child !== undefined && !keys.has(it.child) ? cachedPlacement(it.child) : undefined;
        if (p !== undefined && it.child !== undefined) known.push([it.child, p]);
      }
    }
    place(levels, known)
      .then(
        (placements) => keepPlacements(placements),
        (err: unknown) => {
          for (const k of keys) failed.add(k);
          warn(`canvas: layout failed, the nodes stay in columns: ${err instanceof Error ? err.message : String(err)}`);
        },
      )
      .finally(() => {
        for (const k of keys) asked.delete(k);
        busy = false;
        notify();
        next();
      });
  };
  return {
    run(levels) {
      const fresh = levels.filter((l) => !asked.has(l.key) && !failed.has(l.key) && cachedPlacement(l.key) === undefined);
      if (fresh.length === 0) return;
      for (const l of fresh) asked.add(l.key);
      queue.push(...fresh);
      next();
    },
    settled: (levels) => levels.every((l) => failed.has(l.key) || cachedPlacement(l.key) !== undefined),
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
  };
}
