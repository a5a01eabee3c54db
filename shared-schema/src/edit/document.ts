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
export function documentFiles(doc: EditDocument): ModelFiles {
  const entries: Record<string, { system: System; text: string; kind: 'usc' | 'json' }> = {};
  for (const f of Object.values(doc.files)) entries[f.path] = { system: f.system, text: f.text, kind: f.kind };
  const read = doc.files[doc.path];
  if (read === undefined || read.system !== doc.root) {
    entries[doc.path] = { system: doc.root, text: documentText(doc.path, doc.root), kind: doc.path.endsWith('.json') ? 'json' : 'usc' };
  }
  return modelFilesFrom(entries, doc.searchPath ?? []);
}

export interface ComposedDocument {
  files: ModelFiles;
  composed: ComposeResult;
  /** The catalog checks of the flat model (empty without a catalog or a flat model). */
  checked: Diagnostic[];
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

/** compose() and, with a catalog, check() of the document as composable; a load cycle is the reader's include-cycle error. Never throws. */
export function composeDocument(doc: EditDocument, catalog: Catalog | undefined): ComposedDocument {
  const files = documentFiles(doc);
  const cycle = loadCycle(files, doc.path);
  if (cycle !== undefined) {
    const d = diagnostic('include-cycle', '', `include cycle: ${cycle.join(' -> ')}`, { file: doc.path });
    return { files, composed: { flat: undefined, diagnostics: [d], positions: NO_POSITIONS, schedules: [] }, checked: [] };
  }
  const composed = compose(doc.path, files, { catalog });
  // The document is a composition: threads are bound in its deploy document (-check composable).
  const checked =
    composed.flat !== undefined && catalog !== undefined ? check(composed.flat, catalog, { positions: composed.positions, composable: true }) : [];
  return { files, composed, checked };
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
export function removedView(doc: EditDocument, flat: FlatModel, catalog: Catalog | undefined): RemovedView | undefined {
  if (doc.root.remove === undefined) return undefined;
  const root: System = { ...doc.root };
  delete root.remove;
  const whole = composeDocument({ ...doc, root }, catalog).composed;
  if (whole.flat === undefined || hasErrors(whole.diagnostics)) return undefined;
  const kept = new Set(flat.blocks.map((b) => b.name));
  const keptConnection = new Set(flat.connections.map((c) => `${c.src ?? ''}->${c.tgt ?? ''}`));
  return {
    flat: whole.flat,
    blocks: whole.flat.blocks.filter((b) => !kept.has(b.name)).map((b) => b.name),
    connections: whole.flat.connections.filter((c) => !keptConnection.has(`${c.src ?? ''}->${c.tgt ?? ''}`)).map((c) => ({ src: c.src, tgt: c.tgt })),
  };
}
