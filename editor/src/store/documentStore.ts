// The document store: the opened document (the user's own root system and
// the files it loads), its composition by shared-schema, the catalog
// checks, the selection and the view settings, held outside React.
// Components subscribe to it (useSyncExternalStore). Every edit is a
// command of shared-schema's edit/ applied here (documentEditing.ts), so
// undo/redo, autosave and export see the same document.
import { check, compose, ComposeCache, hasErrors, type Catalog, type ComposedDocument, type EditDocument } from '@usc/shared-schema';
import type { SaveStorage } from './autosave';
import { byErrorsFirst, composedView, problemOf, problemsOf } from './composedView';
import { parseCatalog } from './catalogs';
import { addEditing, type DocumentEditing } from './documentEditing';
import { deployEditing, type DeployEditing } from './deployEditing';
import { FetchedFiles, type FetchText } from './readFetched';
import { allOf, existingSelection, selectionSize, selectionState, withChanges } from './selection';
import { EMPTY_STATE, NO_SELECTION, type ConnectionKey, type DocumentState, type Problem, type ReadHow, type SelectionElement, type SourceLine } from './state';

export interface DocumentStoreOptions {
  fetchText: FetchText;
  /** The catalog file's path under the served root; omitted: no catalog. */
  catalogPath?: string | undefined;
  /** The Lua VM's wasm URL (wasmoon-lua5.1's liblua5.1.wasm; the bundler gives it); Node needs none. */
  wasmUri?: string | undefined;
  /** Where the document is autosaved (localStorage); omitted: not saved. */
  storage?: SaveStorage | undefined;
  /**
   * Runs the catalog checks of a document once it is drawn (the browser: after the next paint, so an edit is shown
   * first and the problems follow a frame later); omitted: at once.
   */
  defer?: ((work: () => void) => void) | undefined;
}

/** The store as components use it: the state, opening, the selection and view settings, and editing (documentEditing.ts). */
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
  /** Whether the canvas draws the trigger relations as dotted edges. */
  setShowTriggers(on: boolean): void;
  /** Collapses an expanded subsystem, expands a collapsed one; a path that is no subsystem of the flat model changes nothing. */
  toggleCollapsed(path: string): void;
  /** Shows a line of an opened file (undefined: closes the view); a file that is not one of `texts` shows nothing. */
  showSource(at: SourceLine | undefined): void;
}

/** The reason a `-c` merge is not edited: which file would an edit go to? */
const MERGE_READ_ONLY = 'a -c merge of several files is shown read-only: open the system alone to edit it';

export function createDocumentStore(options: DocumentStoreOptions): DocumentStore & DeployEditing {
  let state: DocumentState = EMPTY_STATE;
  const listeners = new Set<() => void>();
  let opening = 0;
  let catalog: Promise<{ catalog: Catalog | undefined; problems: Problem[] }> | undefined;

  const set = (next: Partial<DocumentState>): void => {
    state = { ...state, ...next };
    for (const l of listeners) l();
  };
  // Compositions by content: an undo or redo, a preview asked again, is not composed again.
  const cache = new ComposeCache<ComposedDocument>();
  const defer = options.defer ?? ((work: () => void) => work());
  /** Sets the problems of `composed` (its catalog checks made) once it is drawn, if it is still the state's. */
  const checkLater = (composed: ComposedDocument): void =>
    defer(() => {
      if (state.composed === composed) set({ problems: problemsOf(composed, state.catalogProblems) });
    });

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
  const read = async (roots: readonly string[], how: ReadHow): Promise<void> => {
    const root = roots.join(',');
    const mine = ++opening;
    set({
      ...EMPTY_STATE,
      status: 'loading',
      roots,
      root,
      catalog: state.catalog,
      catalogProblems: state.catalogProblems,
      opened: state.opened + 1,
      showTriggers: state.showTriggers,
    });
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
      const view = composedView(doc, cataloged, fetched.texts(), cache);
      const originRoot = how.edited?.originRoot ?? readRoot;
      done({ ...view, origin: how.origin, originRoot, layout: how.edited?.layout ?? {}, deploy: how.edited?.deploy, dirty: how.edited !== undefined });
      if (mine === opening && view.composed !== undefined) checkLater(view.composed);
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
    setShowTriggers(on) {
      set({ showTriggers: on });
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
    cache,
    checkLater,
  });
  return { ...edited, ...deployEditing({ get: () => state, set, commitDeploy: edited.commitDeploy, fetchText: options.fetchText, wasmUri: options.wasmUri }) };
}
