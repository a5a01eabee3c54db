// The layout worker: ELK lays out the levels the page sends (placeLevels),
// off the page's thread, so that the page never freezes while it runs.
// Message in: { id, levels, known } (known: placements of children laid out
// before); message out: { id, placements } or { id, error }.
import ELK from 'elkjs/lib/elk.bundled.js';
import { placeLevels, type LevelGraph, type LevelPlacement } from './levelLayout';

export interface LayoutRequest {
  id: number;
  levels: LevelGraph[];
  known: [string, LevelPlacement][];
}
export type LayoutAnswer = { id: number; placements: [string, LevelPlacement][] } | { id: number; error: string };

const elk = new ELK();
const scope = self as unknown as { onmessage: ((e: MessageEvent<LayoutRequest>) => void) | null; postMessage(answer: LayoutAnswer): void };

scope.onmessage = (e) => {
  const { id, levels, known } = e.data;
  const before = new Map(known);
  placeLevels(elk, levels, (key) => before.get(key)).then(
    (placements) => scope.postMessage({ id, placements }),
    (err: unknown) => scope.postMessage({ id, error: err instanceof Error ? err.message : String(err) }),
  );
};
