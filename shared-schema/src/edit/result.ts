// What an edit command answers: the new root system, or a refusal saying
// why and where (the JSON path of what is wrong), so the editor can show
// the reason and keep the document as it was.
import type { System } from '../system.js';

export interface Refusal {
  reason: string;
  /** JSON path in the root system of what is wrong (`$.connections[2].tgt`), `$` for the whole. */
  path: string;
}

export type EditResult = { ok: true; root: System } | { ok: false; refusal: Refusal };

export function refuse(reason: string, path = '$'): EditResult {
  return { ok: false, refusal: { reason, path } };
}

export function accept(root: System): EditResult {
  return { ok: true, root };
}
