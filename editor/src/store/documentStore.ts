// The document store: the opened model (its root file and every file it
// loads), its flattening by shared-schema's compose(), the catalog checks
// and the selection, held outside React. Components subscribe to it
// (useSyncExternalStore); later, edits become commands on it.
import {
  CatalogSchema,
  check,
  compose,
  formatDiagnostic,
  hasErrors,
  type Catalog,
  type Diagnostic,
  type FlatModel,
  type FlatPositions,
  type ModelFiles,
} from '@usc/shared-schema';
import { FetchedFiles, type FetchText } from './readFetched';

/** One line of the problems panel: the runtime's `FILE:LINE: message` form. */
export interface Problem {
  severity: 'error' | 'warning';
  text: string;
  /** The file and line it names, when it names a line of a file. */
  file?: string | undefined;
  line?: number | undefined;
}

/** A line of an opened file to show (a problem's, a declaration's). */
export interface SourceLine {
  file: string;
  line: number;
}

/** A connection of the flat model by its ends (a flat model has no two with the same ends). */
export interface ConnectionKey {
  src: string | null;
  tgt: string | null;
}

export interface DocumentState {
  /** empty: nothing opened; loading: reading; ready: `flat` is set; failed: read or compose failed. */
  status: 'empty' | 'loading' | 'ready' | 'failed';
  /** The opened root files (paths under the served root), later ones merged over earlier ones as `ubx-launch -c a.usc,b.usc` does. */
  roots: readonly string[];
  /** The roots as the runtime's `-c` list names them: `a.usc,b.usc`. */
  root: string | undefined;
  /** Every file of the opened model as read (the root and what it loads). */
  files: ModelFiles;
  /** The text of every file fetched for it, read or not (a file that failed to read is here, not in `files`). */
  texts: Readonly<Record<string, string>>;
  /** The line the source view shows, if any. */
  source: SourceLine | undefined;
  flat: FlatModel | undefined;
  /** Where each flat element was declared (file and line). */
  positions: FlatPositions | undefined;
  /** Read, compose and catalog-check diagnostics, errors first. */
  problems: Problem[];
  catalog: Catalog | undefined;
  /** Full name of the selected block. */
  selected: string | undefined;
  /** The selected connection (its ends as in the flat model); set only when no block is. */
  selectedConnection: ConnectionKey | undefined;
  /** Mount paths of the subsystems drawn collapsed, sorted (a view setting of this document). */
  collapsed: readonly string[];
}

export interface DocumentStoreOptions {
  fetchText: FetchText;
  /** The catalog file's path under the served root; omitted: no catalog. */
  catalogPath?: string | undefined;
  /** wasmoon's glue.wasm URL (the bundler gives it); Node needs none. */
  wasmUri?: string | undefined;
}

export interface DocumentStore {
  getState(): DocumentState;
  subscribe(listener: () => void): () => void;
  /** Reads and composes `roots` (one file, or a `-c` list); resolves when the state is ready or failed. Never rejects. */
  open(roots: string | readonly string[]): Promise<void>;
  /** Selects a block of the flat model by full name (undefined: none); an unknown name selects none. */
  select(name: string | undefined): void;
  /** Selects a connection of the flat model by its ends; an unknown one selects nothing. */
  selectConnection(key: ConnectionKey): void;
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
  problems: [],
  catalog: undefined,
  selected: undefined,
  selectedConnection: undefined,
  collapsed: [],
};

function problemOf(d: Diagnostic): Problem {
  return { severity: d.severity, text: formatDiagnostic(d), file: d.file, line: d.line };
}

function byErrorsFirst(ps: Problem[]): Problem[] {
  return [...ps.filter((p) => p.severity === 'error'), ...ps.filter((p) => p.severity !== 'error')];
}

export function createDocumentStore(options: DocumentStoreOptions): DocumentStore {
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
      const parsed = CatalogSchema.safeParse(JSON.parse(text));
      return parsed.success ? { catalog: parsed.data, problems: [] } : warn(`not a block catalog: ${parsed.error.issues[0]?.message ?? ''}`);
    } catch (e) {
      return warn(String(e instanceof Error ? e.message : e));
    }
  };

  const open = async (opened: string | readonly string[]): Promise<void> => {
    const roots = typeof opened === 'string' ? [opened] : [...opened];
    const root = roots.join(',');
    const mine = ++opening;
    set({ ...EMPTY, status: 'loading', roots, root, catalog: state.catalog });
    catalog ??= loadCatalog();
    const cat = await catalog;
    const done = (next: Partial<DocumentState>): void => {
      if (mine === opening) set({ catalog: cat.catalog, ...next });
    };
    let read;
    const fetched = new FetchedFiles(options.fetchText);
    try {
      read = await fetched.read(roots, { wasmUri: options.wasmUri });
    } catch (e) {
      done({ status: 'failed', problems: [{ severity: 'error', text: `${root}: cannot fetch: ${e instanceof Error ? e.message : String(e)}` }] });
      return;
    }
    if (read.diagnostics.length > 0) {
      done({ status: 'failed', files: read.files, texts: fetched.texts(), problems: [...read.diagnostics.map(problemOf), ...cat.problems] });
      return;
    }
    const composed = compose(read.roots, read.files, { catalog: cat.catalog });
    const checked = composed.flat !== undefined && cat.catalog !== undefined ? check(composed.flat, cat.catalog, { positions: composed.positions }) : [];
    const problems = byErrorsFirst([...[...composed.diagnostics, ...checked].map(problemOf), ...cat.problems]);
    done({
      status: composed.flat === undefined || hasErrors(composed.diagnostics) ? 'failed' : 'ready',
      files: read.files,
      texts: fetched.texts(),
      flat: composed.flat,
      positions: composed.positions,
      problems,
    });
  };

  return {
    getState: () => state,
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
    open,
    toggleCollapsed(path) {
      const isMount = path !== '' && state.flat?.blocks.some((b) => b.name.startsWith(`${path}/`)) === true;
      if (!isMount) return;
      const collapsed = state.collapsed.includes(path) ? state.collapsed.filter((p) => p !== path) : [...state.collapsed, path].sort();
      const selected = state.selected !== undefined && collapsed.some((p) => state.selected?.startsWith(`${p}/`)) ? undefined : state.selected;
      set({ collapsed, selected });
    },
    showSource(at) {
      set({ source: at !== undefined && at.file in state.texts ? { file: at.file, line: at.line } : undefined });
    },
    select(name) {
      const known = name !== undefined && state.flat?.blocks.some((b) => b.name === name) === true;
      if ((known ? name : undefined) !== state.selected || state.selectedConnection !== undefined) set({ selected: known ? name : undefined, selectedConnection: undefined });
    },
    selectConnection(key) {
      const found = state.flat?.connections.find((c) => c.src === key.src && c.tgt === key.tgt);
      set({ selected: undefined, selectedConnection: found === undefined ? undefined : { src: found.src, tgt: found.tgt } });
    },
  };
}
