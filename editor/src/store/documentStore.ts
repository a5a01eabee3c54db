// The document store: the opened document (the user's own root system and
// the files it loads), its composition by shared-schema, the catalog
// checks, the selection and the view settings, held outside React.
// Components subscribe to it (useSyncExternalStore). Every edit is a
// command of shared-schema's edit/ applied here (documentEditing.ts), so
// undo/redo, autosave and export see the same document.
import {
  check,
  compose,
  hasErrors,
  type Catalog,
  type ComposedDocument,
  type ComputedSchedule,
  type EditDocument,
  type FlatModel,
  type FlatPositions,
  type ModelFiles,
  type Refusal,
  type RemovedView,
  type System,
} from '@usc/shared-schema';
import type { SaveStorage } from './autosave';
import { byErrorsFirst, composedView, problemOf, type Problem } from './composedView';
import { parseCatalog } from './catalogs';
import { addEditing, type DocumentEditing } from './documentEditing';
import { deployEditing, type DeployDocument, type DeployEditing } from './deployEditing';
import type { Layout } from './layoutSidecar';
import { FetchedFiles, type FetchText } from './readFetched';
import {
  allOf,
  existingSelection,
  NO_SELECTION,
  selectionSize,
  selectionState,
  withChanges,
  type ConnectionKey,
  type Selection,
  type SelectionElement,
} from './selection';

/** A line of an opened file to show (a problem's, a declaration's). */
export interface SourceLine {
  file: string;
  line: number;
}

export type { Problem };
export type { ConnectionKey, Selection, SelectionElement };

export interface DocumentState {
  /** empty: nothing opened; loading: reading; ready: `flat` is set; failed: read or compose failed. */
  status: 'empty' | 'loading' | 'ready' | 'failed';
  /** The opened root files (paths under the served root), later ones merged over earlier ones as `ubx-launch -c a.usc,b.usc` does. */
  roots: readonly string[];
  /** The roots as the runtime's `-c` list names them: `a.usc,b.usc`. */
  root: string | undefined;
  /** Every file of the opened model (the root, as edited, and what it loads). */
  files: ModelFiles;
  /** The text of every fetched file, read or not (a file that failed to read is here, not in `files`); the root's is what an export writes. */
  texts: Readonly<Record<string, string>>;
  /** The line the source view shows, if any. */
  source: SourceLine | undefined;
  flat: FlatModel | undefined;
  /** Where each flat element was declared (file and line). */
  positions: FlatPositions | undefined;
  /** The schedules compose() computed (trig, level, chains). */
  schedules: readonly ComputedSchedule[];
  /** Read, compose and catalog-check diagnostics, errors first. */
  problems: Problem[];
  catalog: Catalog | undefined;
  /** Why the catalog is missing or was not taken, if so (part of `problems`). */
  catalogProblems: readonly Problem[];
  /** The selected blocks, subsystems and connections (selection.ts); the three fields below are set from it. */
  selection: Selection;
  /** Full name of the selected block, when it is all that is selected. */
  selected: string | undefined;
  /** The selected connection (its ends as in the flat model), when it is all that is selected. */
  selectedConnection: ConnectionKey | undefined;
  /** The selected subsystem (its mount path), when it is all that is selected. */
  selectedGroup: string | undefined;
  /** Mount paths of the subsystems drawn collapsed, sorted (a view setting of this document). */
  collapsed: readonly string[];
  /** The editable document; undefined when nothing is open, while reading, or for a `-c` merge. */
  document: EditDocument | undefined;
  /** compose() and check() of `document` (what commands are applied to). */
  composed: ComposedDocument | undefined;
  /** What the root's remove entries take away (drawn as removed), if it removes anything. */
  removed: RemovedView | undefined;
  /** Why the opened model cannot be edited, when it cannot. */
  readOnly: string | undefined;
  /** Where the document came from: a served file's path, `local:NAME` (opened from disk), `` (a new system). */
  origin: string | undefined;
  /** The root as it came from its origin. */
  originRoot: System | undefined;
  /** Positions the user gave nodes (beside the usc, never in it). */
  layout: Layout;
  /** The document differs from where it came from (root or layout). */
  dirty: boolean;
  canUndo: boolean;
  canRedo: boolean;
  /** The last command that was refused and why (the document stayed as it was). */
  refusal: (Refusal & { command: string }) | undefined;
  /** The deploy-time file merged after the root (`-c root.usc,deploy.usc`), if any (deployEditing.ts). */
  deploy: DeployDocument | undefined;
  /** The canvas draws the root with the deploy document merged. */
  showDeployed: boolean;
  /**
   * How many documents the store has shown (each file opened, new system, restore and discard counts one): what a
   * component holds for one document (a draft, a form, a reason) is keyed by it, so none of it stays for the next.
   */
  opened: number;
}

export interface DocumentStoreOptions {
  fetchText: FetchText;
  /** The catalog file's path under the served root; omitted: no catalog. */
  catalogPath?: string | undefined;
  /** The Lua VM's wasm URL (wasmoon-lua5.1's liblua5.1.wasm; the bundler gives it); Node needs none. */
  wasmUri?: string | undefined;
  /** Where the document is autosaved (localStorage); omitted: not saved. */
  storage?: SaveStorage | undefined;
}

export interface DocumentStore extends DocumentEditing {
  getState(): DocumentState;
  subscribe(listener: () => void): () => void;
  /** Reads and composes `roots` (one file, or a `-c` list); resolves when the state is ready or failed. Never rejects. */
  open(roots: string | readonly string[]): Promise<void>;
  /** Selects a block of the flat model by full name (undefined: none); an unknown name selects none. */
  select(name: string | undefined): void;
  /** Selects a connection of the flat model by its ends; an unknown one selects nothing. */
  selectConnection(key: ConnectionKey): void;
  /** Selects a subsystem by mount path; a path that is no subsystem of the flat model selects nothing. */
  selectGroup(path: string): void;
  /** Adds elements to the selection or takes them out (the canvas's box and Ctrl+click); elements not in the flat model are not added. */
  changeSelection(changes: readonly { element: SelectionElement; selected: boolean }[]): void;
  /** Selects every block the canvas draws, every subsystem and every connection. */
  selectAll(): void;
  /** Collapses an expanded subsystem, expands a collapsed one; a path that is no subsystem of the flat model changes nothing. */
  toggleCollapsed(path: string): void;
  /** Shows a line of an opened file (undefined: closes the view); a file that is not one of `texts` shows nothing. */
  showSource(at: SourceLine | undefined): void;
}

const EMPTY: DocumentState = {
  status: 'empty',
  roots: [],
  root: undefined,
  files: {},
  texts: {},
  source: undefined,
  flat: undefined,
  positions: undefined,
  schedules: [],
  problems: [],
  catalog: undefined,
  catalogProblems: [],
  ...selectionState(NO_SELECTION),
  collapsed: [],
  document: undefined,
  composed: undefined,
  removed: undefined,
  readOnly: undefined,
  origin: undefined,
  originRoot: undefined,
  layout: {},
  dirty: false,
  canUndo: false,
  canRedo: false,
  refusal: undefined,
  deploy: undefined,
  showDeployed: false,
  opened: 0,
};

/** The reason a `-c` merge is not edited: which file would an edit go to? */
const MERGE_READ_ONLY = 'a -c merge of several files is shown read-only: open the system alone to edit it';

export function createDocumentStore(options: DocumentStoreOptions): DocumentStore & DeployEditing {
  let state: DocumentState = EMPTY;
  const listeners = new Set<() => void>();
  let opening = 0;
  let catalog: Promise<{ catalog: Catalog | undefined; problems: Problem[] }> | undefined;

  const set = (next: Partial<DocumentState>): void => {
    state = { ...state, ...next };
    for (const l of listeners) l();
  };

  const loadCatalog = async (): Promise<{ catalog: Catalog | undefined; problems: Problem[] }> => {
    const path = options.catalogPath;
    if (path === undefined) return { catalog: undefined, problems: [] };
    const warn = (why: string) => ({ catalog: undefined, problems: [{ severity: 'warning' as const, text: `${path}: ${why}; ports are not shown` }] });
    try {
      const text = await options.fetchText(path);
      if (text === undefined) return warn('not found');
      const parsed = parseCatalog(text);
      return 'catalog' in parsed ? { catalog: parsed.catalog, problems: [] } : warn(parsed.problem);
    } catch (e) {
      return warn(String(e instanceof Error ? e.message : e));
    }
  };
  const catalogNow = (): Promise<{ catalog: Catalog | undefined; problems: Problem[] }> => (catalog ??= loadCatalog());

  /**
   * Reads `roots` (with `overlay` texts in place of served files) and shows
   * the result; with one root, it becomes the editable document. `edited`
   * replaces the root system read (a restored autosave).
   */
  const read = async (
    roots: readonly string[],
    how: {
      overlay?: Record<string, string>;
      origin: string;
      edited?: { root: System; originRoot: System; layout: Layout; deploy?: DeployDocument | undefined };
    },
  ): Promise<void> => {
    const root = roots.join(',');
    const mine = ++opening;
    set({ ...EMPTY, status: 'loading', roots, root, catalog: state.catalog, catalogProblems: state.catalogProblems, opened: state.opened + 1 });
    const cat = await catalogNow();
    const done = (next: Partial<DocumentState>): void => {
      if (mine === opening) set({ catalog: state.catalog ?? cat.catalog, catalogProblems: cat.problems, ...next });
    };
    const overlay = how.overlay ?? {};
    const fetched = new FetchedFiles(async (p) => (p in overlay ? overlay[p] : options.fetchText(p)));
    let result;
    try {
      result = await fetched.read(roots, { wasmUri: options.wasmUri });
    } catch (e) {
      done({ status: 'failed', problems: [{ severity: 'error', text: `${root}: cannot fetch: ${e instanceof Error ? e.message : String(e)}` }] });
      return;
    }
    if (result.diagnostics.length > 0) {
      done({ status: 'failed', files: result.files, texts: fetched.texts(), problems: [...result.diagnostics.map(problemOf), ...cat.problems] });
      return;
    }
    const cataloged = state.catalog ?? cat.catalog;
    const [only] = result.roots;
    if (result.roots.length === 1 && only !== undefined) {
      const readRoot = result.files[only]?.system ?? {};
      const doc: EditDocument = { path: only, root: how.edited?.root ?? readRoot, files: result.files };
      const view = composedView(doc, cataloged, cat.problems, fetched.texts());
      const originRoot = how.edited?.originRoot ?? readRoot;
      done({ ...view, origin: how.origin, originRoot, layout: how.edited?.layout ?? {}, deploy: how.edited?.deploy, dirty: how.edited !== undefined });
      return;
    }
    const composed = compose(result.roots, result.files, { catalog: cataloged });
    const checked = composed.flat !== undefined && cataloged !== undefined ? check(composed.flat, cataloged, { positions: composed.positions }) : [];
    done({
      status: composed.flat === undefined || hasErrors(composed.diagnostics) ? 'failed' : 'ready',
      files: result.files,
      texts: fetched.texts(),
      flat: composed.flat,
      positions: composed.positions,
      schedules: composed.schedules,
      problems: byErrorsFirst([...[...composed.diagnostics, ...checked].map(problemOf), ...cat.problems]),
      readOnly: MERGE_READ_ONLY,
    });
  };

  /** Selects `element` alone; one not in the flat model selects nothing. */
  const selectOnly = (element: SelectionElement): void => {
    set(selectionState(existingSelection(withChanges(NO_SELECTION, [{ element, selected: true }]), state.flat, state.collapsed)));
  };

  const store: Omit<DocumentStore, keyof DocumentEditing> = {
    getState: () => state,
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
    open: (opened) => {
      const roots = typeof opened === 'string' ? [opened] : [...opened];
      return read(roots, { origin: roots.join(',') });
    },
    toggleCollapsed(path) {
      const isMount = path !== '' && state.flat?.blocks.some((b) => b.name.startsWith(`${path}/`)) === true;
      if (!isMount) return;
      const collapsed = state.collapsed.includes(path) ? state.collapsed.filter((p) => p !== path) : [...state.collapsed, path].sort();
      set({ collapsed, ...selectionState(existingSelection(state.selection, state.flat, collapsed)) });
    },
    showSource(at) {
      set({ source: at !== undefined && at.file in state.texts ? { file: at.file, line: at.line } : undefined });
    },
    select(name) {
      const known = name !== undefined && state.flat?.blocks.some((b) => b.name === name) === true;
      if (known) selectOnly({ kind: 'block', name });
      else if (selectionSize(state.selection) > 0) set(selectionState(NO_SELECTION));
    },
    selectConnection(key) {
      selectOnly({ kind: 'connection', src: key.src, tgt: key.tgt });
    },
    selectGroup(path) {
      selectOnly({ kind: 'group', path });
    },
    changeSelection(changes) {
      const next = existingSelection(withChanges(state.selection, changes), state.flat, state.collapsed);
      if (next !== state.selection) set(selectionState(next));
    },
    selectAll() {
      if (state.flat !== undefined) set(selectionState(allOf(state.flat, state.collapsed)));
    },
  };
  // The palette needs the catalog before anything is opened (a new system).
  if (options.catalogPath !== undefined) {
    void catalogNow().then((c) => {
      if (state.catalog === undefined && c.catalog !== undefined) set({ catalog: c.catalog });
    });
  }
  const edited = addEditing(store, {
    get: () => state,
    set,
    read,
    catalog: catalogNow,
    fetchText: options.fetchText,
    wasmUri: options.wasmUri,
    storage: options.storage,
  });
  return { ...edited, ...deployEditing({ get: () => state, set, commitDeploy: edited.commitDeploy, fetchText: options.fetchText, wasmUri: options.wasmUri }) };
}
