// The canvas's layout worker: one per page, started with the page (so its
// ELK is read before the first system is), answering the levels the canvas
// asks for; the hook re-renders the canvas when placements arrive.
import { useSyncExternalStore } from 'react';
import type { LevelGraph, LevelPlacement } from '../../canvas/levelLayout';
import { createLayoutRunner } from '../../canvas/layoutRunner';
import type { LayoutAnswer, LayoutRequest } from '../../canvas/layoutWorker';

const waiting = new Map<number, { resolve: (p: [string, LevelPlacement][]) => void; reject: (e: Error) => void }>();
let requests = 0;
const worker = new Worker(new URL('../../canvas/layoutWorker.ts', import.meta.url), { type: 'module' });
worker.onmessage = (e: MessageEvent<LayoutAnswer>) => {
  const w = waiting.get(e.data.id);
  waiting.delete(e.data.id);
  if (w === undefined) return;
  if ('error' in e.data) w.reject(new Error(e.data.error));
  else w.resolve(e.data.placements);
};
worker.onerror = (e) => {
  for (const w of waiting.values()) w.reject(new Error(e.message || 'the layout worker failed'));
  waiting.clear();
};

// A first small layout while nothing is open warms ELK's code up (the first layout of a session is several times slower).
worker.postMessage({
  id: 0,
  levels: [
    {
      key: 'warm-up',
      items: [
        { id: 'a', width: 170, height: 80, ports: [{ id: 'o', side: 'EAST', y: 60 }] },
        { id: 'b', width: 170, height: 80, ports: [{ id: 'i', side: 'WEST', y: 60 }] },
      ],
      edges: [{ id: 'e', source: 'a', sourcePort: 'o', target: 'b', targetPort: 'i' }],
    },
  ],
  known: [],
} satisfies LayoutRequest);

export const layoutRunner = createLayoutRunner(
  (levels: LevelGraph[], known: [string, LevelPlacement][]) =>
    new Promise((resolve, reject) => {
      const id = ++requests;
      waiting.set(id, { resolve, reject });
      worker.postMessage({ id, levels, known } satisfies LayoutRequest);
    }),
);

let version = 0;
const subscribe = (listener: () => void): (() => void) =>
  layoutRunner.subscribe(() => {
    version++;
    listener();
  });

/** A number that changes whenever ELK answered (placements to draw with). */
export function useLayoutVersion(): number {
  return useSyncExternalStore(subscribe, () => version);
}
