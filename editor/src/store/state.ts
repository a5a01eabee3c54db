// The store's state at the bottom of its layers: the types of the document
// state and its parts (selection, deploy document, problems), and the
// empty state. No logic, and no import from the rest of the store: every
// other store file imports down to this one.
import type {
  Catalog,
  ComposedDocument,
  ComputedSchedule,
  EditDocument,
  FlatModel,
  FlatPositions,
  ModelFiles,
  Refusal,
  RemovedView,
  Subject,
  System,
} from '@usc/shared-schema';
import type { Layout } from '../canvas/layoutSidecar';

export type { Layout };

/** A line of an opened file to show (a problem's, a declaration's). */
export interface SourceLine {
  file: string;
  line: number;
}

/** One line of the problems panel: the runtime's `FILE:LINE: message` form. */
export interface Problem {
  severity: 'error' | 'warning';
  text: string;
  /** The file and line it names, when it names a line of a file. */
  file?: string | undefined;
  line?: number | undefined;
  /** What it is about (the diagnostic's subject): the inspector flags a config field by it. */
  subject?: Subject | undefined;
}

/** A connection of the flat model by its ends (a flat model has no two with the same ends). */
export interface ConnectionKey {
  src: string | null;
  tgt: string | null;
}

/** One selectable element. */
export type SelectionElement =
  { kind: 'block'; name: string } | { kind: 'group'; path: string } | { kind: 'connection'; src: string | null; tgt: string | null };

/** Selected blocks (full names), subsystems (mount paths) and connections, each in the order it was selected. */
export interface Selection {
  blocks: readonly string[];
  groups: readonly string[];
  connections: readonly ConnectionKey[];
}

export const NO_SELECTION: Selection = { blocks: [], groups: [], connections: [] };

/** The single-selection fields of the state: the only element when exactly one is selected. */
export interface SingleSelection {
  selected: string | undefined;
  selectedConnection: ConnectionKey | undefined;
  selectedGroup: string | undefined;
}

/** The deploy-time file of the document. */
export interface DeployDocument {
  /** Where it is merged from: beside the root file (its base name is the export's name). */
  path: string;
  system: System;
  /** What it loads itself, as read. */
  files?: ModelFiles | undefined;
  /** Where it came from: a served file's path, `local:NAME` (from disk), `` (started here). */
  from: string;
}

/** Where a dropped node goes, in canvas coordinates. */
export interface Position {
  x: number;
  y: number;
}

/** A file to download. */
export interface Download {
  name: string;
  text: string;
  /** Input files the root names relatively (rule book 4.9): to lie at `path` beside the download, copied from `served`. */
  inputFiles?: readonly { path: string; served: string }[];
}

/** How a document is read: `overlay` texts in place of served files, where it came from, and an edited root (a restored autosave). */
export interface ReadHow {
  overlay?: Record<string, string>;
  origin: string;
  edited?: { root: System; originRoot: System; layout: Layout; deploy?: DeployDocument | undefined };
}

/** Everything the editor shows: the document, what follows from composing it, the selection and the view settings. */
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
  /** The canvas draws the trigger relations (trig -> what its chain steps) as dotted edges; kept from one document to the next. */
  showTriggers: boolean;
  /**
   * How many documents the store has shown (each file opened, new system, restore and discard counts one): what a
   * component holds for one document (a draft, a form, a reason) is keyed by it, so none of it stays for the next.
   */
  opened: number;
}

/** Nothing opened. */
export const EMPTY_STATE: DocumentState = {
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
  selection: NO_SELECTION,
  selected: undefined,
  selectedConnection: undefined,
  selectedGroup: undefined,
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
  showTriggers: false,
  opened: 0,
};
