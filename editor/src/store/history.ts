// Undo and redo over document snapshots: every command that is applied
// pushes what was before it; a snapshot is whole (root system and layout),
// so undoing never has to invert a command.
export interface History<T> {
  past: readonly T[];
  future: readonly T[];
}

/** The most snapshots kept to undo (older ones are dropped). */
export const HISTORY_LIMIT = 200;

export function emptyHistory<T>(): History<T> {
  return { past: [], future: [] };
}

/** After a command: `before` can be undone; what was undone before cannot be redone any more. */
export function recorded<T>(h: History<T>, before: T): History<T> {
  return { past: [...h.past, before].slice(-HISTORY_LIMIT), future: [] };
}

/** Steps back from `now`: the snapshot to show and the new history, or undefined when there is nothing to undo. */
export function undone<T>(h: History<T>, now: T): { snapshot: T; history: History<T> } | undefined {
  const snapshot = h.past.at(-1);
  if (snapshot === undefined) return undefined;
  return { snapshot, history: { past: h.past.slice(0, -1), future: [now, ...h.future] } };
}

/** Steps forward again after an undo. */
export function redone<T>(h: History<T>, now: T): { snapshot: T; history: History<T> } | undefined {
  const snapshot = h.future[0];
  if (snapshot === undefined) return undefined;
  return { snapshot, history: { past: [...h.past, now], future: h.future.slice(1) } };
}
