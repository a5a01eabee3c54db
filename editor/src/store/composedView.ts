// What the state shows of a composed document: its flat model, positions,
// computed schedules and problems (read, compose and catalog-check
// diagnostics in the runtime's form, errors first), and the root's text.
import {
  composeDocument,
  formatDiagnostic,
  hasErrors,
  removedView,
  type Catalog,
  type ComposeCache,
  type ComposedDocument,
  type Diagnostic,
  type EditDocument,
} from '@usc/shared-schema';
import type { DocumentState, Problem } from './state';

export function problemOf(d: Diagnostic): Problem {
  return { severity: d.severity, text: formatDiagnostic(d), file: d.file, line: d.line, subject: d.subject };
}

/** The message of the first error about config `key` of `block` (a value the catalog or its declared constraints refuse), if any. */
export function configFlag(problems: readonly Problem[], block: string, key: string): string | undefined {
  const p = problems.find((x) => x.severity === 'error' && x.subject?.block === block && x.subject.key === key && x.subject.connection === undefined);
  return p?.text;
}

export function byErrorsFirst(ps: Problem[]): Problem[] {
  return [...ps.filter((p) => p.severity === 'error'), ...ps.filter((p) => p.severity !== 'error')];
}

/** The problems of a composed document: compose()'s diagnostics and the catalog checks (made here when not made yet), errors first, then `extra`. */
export function problemsOf(composed: ComposedDocument, extra: readonly Problem[]): Problem[] {
  return byErrorsFirst([...[...composed.composed.diagnostics, ...composed.checked].map(problemOf), ...extra]);
}

/**
 * The state parts that follow from composing a document: the flat model, positions, the root's text, what its
 * removes take away; not its problems, which need the catalog checks (problemsOf: the store sets them after the
 * document is drawn).
 */
export function composedView(
  doc: EditDocument,
  catalog: Catalog | undefined,
  texts: Readonly<Record<string, string>>,
  cache: ComposeCache<ComposedDocument> | undefined,
  composed: ComposedDocument = composeDocument(doc, catalog, cache),
): Partial<DocumentState> {
  const c = composed.composed;
  const flat = hasErrors(c.diagnostics) ? undefined : c.flat;
  return {
    status: flat === undefined ? 'failed' : 'ready',
    files: composed.files,
    texts: { ...texts, [doc.path]: composed.files[doc.path]?.text ?? '' },
    flat,
    positions: c.positions,
    schedules: c.schedules,
    document: doc,
    composed,
    removed: flat === undefined ? undefined : removedView(doc, flat, catalog, cache),
  };
}
