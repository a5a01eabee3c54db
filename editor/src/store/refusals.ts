// One way for the store's editing halves (documentEditing.ts,
// deployEditing.ts) to refuse: the refusal recorded in the state with the
// command it refused (the toast shows it; the document stays as it was),
// and the document commands apply to, or why there is none.
import type { ComposedDocument, EditDocument, Refusal } from '@usc/shared-schema';
import type { DocumentState } from './state';

/** The state as an editing half reads and changes it. */
export interface StateAccess {
  get(): DocumentState;
  set(next: Partial<DocumentState>): void;
}

/** What commands are applied to. */
export interface EditTarget {
  doc: EditDocument;
  composed: ComposedDocument;
}

/** The editable document of `s`, or why there is none (a `-c` merge is read-only; nothing may be open). Records nothing. */
export function editTarget(s: DocumentState): EditTarget | Refusal {
  if (s.document === undefined || s.composed === undefined) return { reason: s.readOnly ?? 'no system is open: open one or start a new system', path: '$' };
  return { doc: s.document, composed: s.composed };
}

/** Records `refusal` of `command` in the state (shown until the next command) and returns it. */
export function refuse(ctx: StateAccess, refusal: Refusal, command: string): Refusal {
  ctx.set({ refusal: { ...refusal, command } });
  return refusal;
}

/** The editable document, or the refusal of `command` (recorded) when there is none. */
export function editable(ctx: StateAccess, command: string): EditTarget | Refusal {
  const target = editTarget(ctx.get());
  return 'reason' in target ? refuse(ctx, target, command) : target;
}
