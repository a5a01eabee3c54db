// The editor's document: the user's own root system (the only part edits
// change) plus the files it loads, read-only. compose() of it is what the
// canvas draws, and what every command is checked against.
import { check } from '../check.js';
import type { Catalog } from '../catalog.js';
import { compose, type ComposeResult } from '../compose.js';
import { diagnostic, hasErrors, type Diagnostic } from '../diagnostics.js';
import type { FlatModel } from '../flat.js';
import type { System } from '../system.js';
import { modelFilesFrom, type ModelFiles } from '../usc-reader.js';
import { writeJsonModel, writeUsc } from '../usc-writer.js';
import type { ComposeCache } from './composeCache.js';

export interface EditDocument {
  /** The root file's path (its `load` paths are relative to it). */
  path: string;
  root: System;
  /** The files the root loads, as read (an entry for `path` counts only while `root` is its system). */
  files: ModelFiles;
  /** UBX_USC_PATH entries. */
  searchPath?: readonly string[] | undefined;
}

/** The text the root is saved and exported as: usc, or the JSON model for a `.json` path. */
export function documentText(path: string, root: System): string {
  return path.endsWith('.json') ? writeJsonModel(root) : writeUsc(root);
}

/**
 * The document as ModelFiles: the loaded files as read; the root as read
 * while it is the system read from `path`, else written out (so positions
 * name lines of what an export writes).
 */
export function documentFiles(doc: EditDocument, rootText?: string): ModelFiles {
  const entries: Record<string, { system: System; text: string; kind: 'usc' | 'json' }> = {};
  for (const f of Object.values(doc.files)) entries[f.path] = { system: f.system, text: f.text, kind: f.kind };
  if (!isAsRead(doc)) {
    entries[doc.path] = { system: doc.root, text: rootText ?? documentText(doc.path, doc.root), kind: doc.path.endsWith('.json') ? 'json' : 'usc' };
  }
  return modelFilesFrom(entries, doc.searchPath ?? []);
}

export interface ComposedDocument {
  files: ModelFiles;
  composed: ComposeResult;
  /** The catalog checks of the flat model (empty without a catalog or a flat model); made when first read. */
  readonly checked: Diagnostic[];
  /** The connection checks alone (check()'s `connectionsOnly`; what a value change can break); made when first read. */
  readonly connectionChecks: Diagnostic[];
}

/**
 * A composed document whose catalog checks are made when first asked for
 * (then kept): an edit needs only the connection checks, and the editor
 * shows the others a frame later. `composable`: checked as `-check composable`.
 */
export function composedDocument(files: ModelFiles, composed: ComposeResult, catalog: Catalog | undefined, composable: boolean): ComposedDocument {
  const flat = composed.flat;
  const run = (connectionsOnly: boolean): Diagnostic[] =>
    flat !== undefined && catalog !== undefined ? check(flat, catalog, { positions: composed.positions, composable, connectionsOnly }) : [];
  let checked: Diagnostic[] | undefined;
  let connectionChecks: Diagnostic[] | undefined;
  return {
    files,
    composed,
    get checked() {
      return (checked ??= run(false));
    },
    get connectionChecks() {
      return (connectionChecks ??= run(true));
    },
  };
}

/**
 * The first chain of loads from `root` back to a file on it (`a.usc -> b.usc
 * -> a.usc`), or undefined. The reader refuses such files; a document can
 * make one by mounting a file that loads the root, and compose() would not
 * end.
 */
export function loadCycle(files: ModelFiles, root: string): string[] | undefined {
  const walk = (path: string, chain: string[]): string[] | undefined => {
    if (chain.includes(path)) return [...chain.slice(chain.indexOf(path)), path];
    const f = files[path];
    if (f === undefined) return undefined;
    for (const to of Object.values(f.loads)) {
      const found = walk(to, [...chain, path]);
      if (found !== undefined) return found;
    }
    return undefined;
  };
  return walk(root, []);
}

const NO_POSITIONS = {
  block: () => undefined,
  configuration: () => undefined,
  connection: () => undefined,
  import: () => undefined,
  nodeConfiguration: () => undefined,
};

/** Whether the root is the system read from its file (its positions are the file's lines), not an edited one. */
function isAsRead(doc: EditDocument): boolean {
  return doc.files[doc.path]?.system === doc.root;
}

/**
 * compose() and, with a catalog, check() of the document as composable (the
 * checks made when first read); a load cycle is the reader's include-cycle
 * error. With a cache, a document composed before is not composed again.
 * Never throws.
 */
export function composeDocument(doc: EditDocument, catalog: Catalog | undefined, cache?: ComposeCache<ComposedDocument>): ComposedDocument {
  if (cache === undefined) return composeFiles(doc, documentFiles(doc), catalog);
  const text = isAsRead(doc) ? undefined : documentText(doc.path, doc.root);
  const key = `${doc.path}\u0000${(doc.searchPath ?? []).join('\u0000')}\u0001${text === undefined ? 'as read' : `written\u0001${text}`}`;
  return cache.get(doc.files, catalog, key, () => composeFiles(doc, documentFiles(doc, text), catalog));
}

function composeFiles(doc: EditDocument, files: ModelFiles, catalog: Catalog | undefined): ComposedDocument {
  const cycle = loadCycle(files, doc.path);
  if (cycle !== undefined) {
    const d = diagnostic('include-cycle', '', `include cycle: ${cycle.join(' -> ')}`, { file: doc.path });
    return composedDocument(files, { flat: undefined, diagnostics: [d], positions: NO_POSITIONS, schedules: [] }, catalog, true);
  }
  // The document is a composition: threads are bound in its deploy document (-check composable).
  return composedDocument(files, compose(doc.path, files, { catalog }), catalog, true);
}

/** A document and its composition, from the root system and the files it loads. */
export function openDocument(doc: EditDocument, catalog: Catalog | undefined): { doc: EditDocument; current: ComposedDocument } {
  return { doc, current: composeDocument(doc, catalog) };
}

/** What the root's `remove` entries take away, so that it can be drawn as removed. */
export interface RemovedView {
  /** The flat model as it would be without the root's remove entries. */
  flat: FlatModel;
  blocks: string[];
  connections: { src: string | null; tgt: string | null }[];
}

/**
 * The flat model without the root's `remove` entries and what they take
 * away from `flat` (blocks, and connections: those removed by name and
 * those of removed blocks). Undefined when the root removes nothing or the
 * model does not compose without its removes.
 */
export function removedView(doc: EditDocument, flat: FlatModel, catalog: Catalog | undefined, cache?: ComposeCache<ComposedDocument>): RemovedView | undefined {
  if (doc.root.remove === undefined) return undefined;
  const root: System = { ...doc.root };
  delete root.remove;
  const whole = composeDocument({ ...doc, root }, catalog, cache).composed;
  if (whole.flat === undefined || hasErrors(whole.diagnostics)) return undefined;
  const kept = new Set(flat.blocks.map((b) => b.name));
  const keptConnection = new Set(flat.connections.map((c) => `${c.src ?? ''}->${c.tgt ?? ''}`));
  return {
    flat: whole.flat,
    blocks: whole.flat.blocks.filter((b) => !kept.has(b.name)).map((b) => b.name),
    connections: whole.flat.connections.filter((c) => !keptConnection.has(`${c.src ?? ''}->${c.tgt ?? ''}`)).map((c) => ({ src: c.src, tgt: c.tgt })),
  };
}
