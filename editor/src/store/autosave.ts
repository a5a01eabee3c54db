// Autosave of the document in the browser's localStorage: the root system,
// the file it came from and the layout, written after every change and
// read back on reload. The files it loads are not saved: they are fetched
// again (they are the examples' own files, which no edit changes).
import type { System } from '@usc/shared-schema';
import type { DeployDocument, Layout } from './state';

/** The part of the Web Storage API the autosave uses (localStorage; a Map in tests). */
export interface SaveStorage {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export interface SavedDocument {
  version: 1;
  /** The root file's path (its load paths are relative to it). */
  path: string;
  /** Where it came from: a served file's path, `local:NAME` for a file opened from disk, `` for a new system. */
  origin: string;
  root: System;
  /** The root as it came from its origin (dirty is measured against it; "discard local changes" goes back to it). */
  originRoot: System;
  layout: Layout;
  /** The deploy document beside the root, if any. */
  deploy?: DeployDocument | undefined;
}

/** A deploy document as autosaved, or undefined when `v` is none (an older save, a hand edit). */
export function savedDeploy(v: unknown): DeployDocument | undefined {
  if (typeof v !== 'object' || v === null) return undefined;
  const d = v as Partial<DeployDocument>;
  if (typeof d.path !== 'string' || typeof d.system !== 'object' || d.system === null) return undefined;
  return { path: d.path, system: d.system, from: typeof d.from === 'string' ? d.from : '' };
}

export const AUTOSAVE_KEY = 'usc-editor:document';

export function saveDocument(storage: SaveStorage, doc: SavedDocument): void {
  try {
    storage.setItem(AUTOSAVE_KEY, JSON.stringify(doc));
  } catch {
    // A full or disabled storage: the document stays in memory, only a reload would lose it.
  }
}

/** The saved document, or undefined when there is none or it is not one (an older format, a hand edit). */
export function loadDocument(storage: SaveStorage): SavedDocument | undefined {
  try {
    const raw = storage.getItem(AUTOSAVE_KEY);
    if (raw === null) return undefined;
    const v = JSON.parse(raw) as Partial<SavedDocument>;
    if (v.version !== 1 || typeof v.path !== 'string' || typeof v.origin !== 'string' || typeof v.root !== 'object' || v.root === null) return undefined;
    const originRoot = typeof v.originRoot === 'object' && v.originRoot !== null ? v.originRoot : {};
    return {
      version: 1,
      path: v.path,
      origin: v.origin,
      root: v.root,
      originRoot,
      layout: typeof v.layout === 'object' && v.layout !== null ? v.layout : {},
      deploy: savedDeploy(v.deploy),
    };
  } catch {
    return undefined;
  }
}

export function clearSaved(storage: SaveStorage): void {
  try {
    storage.removeItem(AUTOSAVE_KEY);
  } catch {
    // Nothing to clear in a storage that cannot be used.
  }
}
