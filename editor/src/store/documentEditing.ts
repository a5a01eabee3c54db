// The editing half of the document store: commands (shared-schema's
// applyCommand) with undo/redo over whole snapshots, mounting a file that
// must be fetched first, the layout sidecar, autosave, a new system, the
// user's own files and catalog, and export. A refused command leaves the
// document as it was and says why in `refusal`.
import {
  applyCommand,
  canonicalJson,
  dataflowChain,
  defaultBlockName,
  documentText,
  dropRefsTo,
  exportedRoot,
  flatToJson,
  formatDiagnostic,
  keptRefTo,
  mapBlockRefs,
  relativeLoad,
  renamedBlock,
  rootInputFiles,
  renamedMount,
  uniqueName,
  type Catalog,
  type ComputedChain,
  type Command,
  type ComposeCache,
  type ComposedDocument,
  type EditDocument,
  type Refusal,
  type System,
} from '@usc/shared-schema';
import { dropSpot } from '../canvas/dropPlacement';
import { canvasGraph, rootBoxes } from '../canvas/gestures';
import { layoutWithout } from '../canvas/layoutSidecar';
import { clearSaved, loadDocument, saveDocument, type SaveStorage } from './autosave';
import { mergeCatalogs, parseCatalog } from './catalogs';
import { composedView } from './composedView';
import { emptyHistory, recorded, redone, undone, type History } from './history';
import { FetchedFiles, type FetchText } from './readFetched';
import { editable as editableTarget, editTarget, refuse as recordRefusal, type EditTarget, type StateAccess } from './refusals';
import { existingSelection, selectionDeleteCommands, selectionState } from './selection';
import { NO_SELECTION, type DeployDocument, type DocumentState, type Download, type Layout, type Position, type Problem, type ReadHow } from './state';

export interface DocumentEditing {
  /** Applies a command; `at` places the node it adds. Returns the refusal, if refused (also in `refusal`). */
  apply(command: Command, at?: Position): Refusal | undefined;
  /** What `apply` would answer, without applying anything (a connection while it is dragged). */
  preview(command: Command): Refusal | undefined;
  /** Mounts the served file `file` under `name` (default: its base name, made unique), fetching what it loads first. */
  mount(file: string, at?: Position, name?: string): Promise<Refusal | undefined>;
  undo(): void;
  redo(): void;
  /** Keeps where the user put a node (a root-level block or subsystem), undoable. */
  moveNode(id: string, to: Position): void;
  /** Keeps where the user put several nodes (node id to place; a multi-selection dragged), one undo step. */
  moveNodes(to: Readonly<Record<string, Position>>): void;
  /** Deletes the selection (selection.ts): one command, or one batch (all or none, one undo step); returns the refusal, if refused (also in `refusal`). */
  deleteSelection(): Refusal | undefined;
  /** An empty system `untitled.usc` (its loads are relative to the served root). */
  newSystem(): void;
  /** Opens a .usc or .json file from the user's disk; what it loads is fetched from the served files. */
  openLocal(name: string, text: string): Promise<void>;
  /** Merges the user's own catalog JSON (from file `name`) over the catalog; returns why it was not taken, if so (also in `refusal`). */
  openCatalog(text: string, name?: string): string | undefined;
  /** Opens the autosaved document, if there is one; resolves to whether there was. */
  restoreSaved(): Promise<boolean>;
  /** Goes back to the document as it came from its origin (the autosave is dropped). */
  discardLocal(): void;
  dismissRefusal(): void;
  /** The root system as a .usc (or .json) file: the composition with its mounts, overrides and removes. */
  exportUsc(): Download | undefined;
  /** The flat model's canonical JSON (what `ubx-launch -flatten` prints). */
  exportFlat(): Download | undefined;
  /** The chain0 the dataflow plugin would compute for `trig` (over `blocks` when given), or why it cannot; nothing changes. */
  dataflowChain(trig: string, blocks?: readonly string[]): ComputedChain;
  /** Replaces the deploy document (deployEditing.ts) as one undoable step. */
  commitDeploy(deploy: DeployDocument | undefined): void;
}

export interface EditingContext extends StateAccess {
  read(roots: readonly string[], how: ReadHow): Promise<void>;
  catalog(): Promise<{ catalog: Catalog | undefined; problems: Problem[] }>;
  fetchText: FetchText;
  wasmUri: string | undefined;
  storage: SaveStorage | undefined;
  /** The store's compositions by content (an undo, a redo, a preview asked again is not composed again). */
  cache: ComposeCache<ComposedDocument>;
  /** Sets the problems of a composed document (its catalog checks) once it is drawn. */
  checkLater(composed: ComposedDocument): void;
}

interface Snapshot {
  root: System;
  layout: Layout;
  deploy: DeployDocument | undefined;
}

const NEW_PATH = 'untitled.usc';
const baseName = (path: string): string => path.slice(path.lastIndexOf('/') + 1);
const stem = (path: string): string => baseName(path).replace(/\.[^.]*$/, '');

/** The node id a command adds, when it adds one (so a drop position can be kept for it). */
function addedNodeId(before: System, after: System): string | undefined {
  const had = new Set((before.blocks ?? []).map((b) => b.name));
  const block = (after.blocks ?? []).find((b) => !had.has(b.name));
  return block === undefined ? undefined : `block:${block.name}`;
}

/**
 * The deploy document after a command on the root: its references (the
 * bound trig in a ptrig's chain, overrides, connections) follow a renamed
 * block or mount, and go with a deleted block or an unmounted subsystem,
 * as the root's own references do; the same document when nothing changed.
 * A `#block` value of its own (no chain entry) cannot go: a refusal naming it.
 */
function carriedDeploy(deploy: DeployDocument | undefined, command: Command): { deploy: DeployDocument | undefined } | { refusal: Refusal } {
  if (deploy === undefined) return { deploy };
  let system = deploy.system;
  for (const c of command.kind === 'batch' ? command.commands : [command]) {
    if (c.kind === 'renameBlock') system = mapBlockRefs(system, renamedBlock(c.name, c.to));
    if (c.kind === 'renameMount') system = mapBlockRefs(system, renamedMount(c.name, c.to));
    if (c.kind === 'deleteBlock' || c.kind === 'unmount') {
      const kept = keptRefTo(system, c.name);
      if (kept !== undefined)
        return {
          refusal: {
            reason: `the deploy document ${deploy.path} still refers to it: ${kept.owner} is '${kept.ref}'; change that value first`,
            path: kept.path,
          },
        };
      system = dropRefsTo(system, c.name);
    }
  }
  return { deploy: canonicalJson(system) === canonicalJson(deploy.system) ? deploy : { ...deploy, system } };
}

/** What the editing half needs of the store it is added to: opening, which it follows with a fresh history. */
export interface Opening {
  open(roots: string | readonly string[]): Promise<void>;
}

/** `base` with editing added (its `open` followed by a fresh history and the autosave). */
export function addEditing<B extends Opening>(base: B, ctx: EditingContext): B & DocumentEditing {
  let history: History<Snapshot> = emptyHistory();

  const autosave = (s: DocumentState): void => {
    if (ctx.storage === undefined || s.document === undefined) return;
    if (!s.dirty) clearSaved(ctx.storage);
    else
      saveDocument(ctx.storage, {
        version: 1,
        path: s.document.path,
        origin: s.origin ?? '',
        root: s.document.root,
        originRoot: s.originRoot ?? {},
        layout: s.layout,
        deploy: s.deploy,
      });
  };

  /**
   * Shows the document `doc` with `layout` (composed already, or composed here), keeping a selection that still exists;
   * `drop`: a node just added goes to the free spot nearest to where it was dropped, among the nodes as the canvas draws
   * them (its size, a subsystem's too, is the layout's of the composed document).
   */
  const show = (doc: EditDocument, given: Layout, composed?: ComposedDocument, drop?: { id: string; at: Position }): void => {
    const s = ctx.get();
    const view = composedView(doc, s.catalog, s.texts, ctx.cache, composed);
    // The dropped node is drawn where the user puts it, so it is left out of the layout of the others (it moves none of them).
    const layout =
      drop === undefined
        ? given
        : {
            ...given,
            [drop.id]: dropSpot(
              rootBoxes(canvasGraph(view.flat, view.removed, s.catalog, s.collapsed, { ...given, [drop.id]: drop.at }).nodes, given),
              drop.id,
              drop.at,
            ),
          };
    const flat = view.flat;
    const selection = selectionState(existingSelection(s.selection, flat, s.collapsed));
    const dirty = canonicalJson(doc.root) !== canonicalJson(s.originRoot ?? {}) || Object.keys(layout).length > 0 || s.deploy !== undefined;
    ctx.set({ ...view, layout, ...selection, dirty, canUndo: history.past.length > 0, canRedo: history.future.length > 0, refusal: undefined });
    if (view.composed !== undefined && view.composed !== s.composed) ctx.checkLater(view.composed);
    autosave(ctx.get());
  };

  const refuse = (refusal: Refusal, command: string): Refusal => recordRefusal(ctx, refusal, command);
  const editable = (command: string): EditTarget | Refusal => editableTarget(ctx, command);

  /** Applies `command` to `doc` (the current document, maybe with more files loaded); records the step. */
  const run = (doc: EditDocument, composed: ComposedDocument, command: Command, at: Position | undefined, placeId?: string): Refusal | undefined => {
    const s = ctx.get();
    const r = applyCommand(doc, composed, command, s.catalog, ctx.cache);
    if (!r.ok) return refuse(r.refusal, command.kind);
    const carried = carriedDeploy(s.deploy, command);
    if ('refusal' in carried) return refuse(carried.refusal, command.kind);
    let layout = s.layout;
    for (const one of command.kind === 'batch' ? command.commands : [command]) {
      if (one.kind === 'deleteBlock' || one.kind === 'unmount') layout = layoutWithout(layout, one.name);
      if (one.kind === 'renameBlock' || one.kind === 'renameMount') {
        const prefix = one.kind === 'renameBlock' ? 'block:' : 'group:';
        const was = layout[`${prefix}${one.name}`];
        if (was !== undefined) layout = { ...layoutWithout(layout, one.name), [`${prefix}${one.to}`]: was };
      }
    }
    const id = placeId ?? addedNodeId(doc.root, r.root);
    history = recorded(history, { root: s.document?.root ?? doc.root, layout: s.layout, deploy: s.deploy });
    if (carried.deploy !== s.deploy) ctx.set({ deploy: carried.deploy });
    show({ ...doc, root: r.root }, layout, r.next, at !== undefined && id !== undefined ? { id, at } : undefined);
    // A block just added is selected: the inspector shows what it needs set; a renamed selection stays selected.
    if (command.kind === 'addBlock' && id?.startsWith('block:') === true) ctx.set(selectionState({ ...NO_SELECTION, blocks: [id.slice('block:'.length)] }));
    if (command.kind === 'renameBlock' && s.selection.blocks.includes(command.name)) {
      ctx.set(selectionState({ ...ctx.get().selection, blocks: [...ctx.get().selection.blocks, command.to] }));
    }
    if (command.kind === 'renameMount' && s.selection.groups.includes(command.name)) {
      ctx.set(selectionState({ ...ctx.get().selection, groups: [...ctx.get().selection.groups, command.to] }));
    }
    return undefined;
  };

  const moveNodes = (to: Readonly<Record<string, Position>>): void => {
    const s = ctx.get();
    // A node put back where it was is no step (React Flow may report one drop twice: a node's and the selection's).
    const moved = Object.entries(to).some(([id, at]) => s.layout[id]?.x !== at.x || s.layout[id]?.y !== at.y);
    if (s.document === undefined || !moved) return;
    history = recorded(history, { root: s.document.root, layout: s.layout, deploy: s.deploy });
    show(s.document, { ...s.layout, ...to }, s.composed);
  };

  const step = (move: typeof undone): void => {
    const s = ctx.get();
    if (s.document === undefined) return;
    const r = move(history, { root: s.document.root, layout: s.layout, deploy: s.deploy });
    if (r === undefined) return;
    history = r.history;
    ctx.set({ deploy: r.snapshot.deploy });
    show({ ...s.document, root: r.snapshot.root }, r.snapshot.layout);
  };

  /** A document read afresh: a new history, and the autosave follows it (a clean one clears what an earlier document left). */
  const fresh = async (p: Promise<void>): Promise<void> => {
    history = emptyHistory();
    await p;
    autosave(ctx.get());
  };

  return {
    ...base,
    open: (roots) => fresh(base.open(roots)),
    apply(command, at) {
      const e = editable(command.kind);
      if ('reason' in e) return e;
      return run(e.doc, e.composed, command, at);
    },
    preview(command) {
      const target = editTarget(ctx.get());
      if ('reason' in target) return target;
      const r = applyCommand(target.doc, target.composed, command, ctx.get().catalog, ctx.cache);
      return r.ok ? undefined : r.refusal;
    },
    async mount(file, at, name) {
      const e = editable('mount');
      if ('reason' in e) return e;
      const fetched = new FetchedFiles(ctx.fetchText);
      let read;
      try {
        read = await fetched.read([file], { wasmUri: ctx.wasmUri });
      } catch (err) {
        return refuse({ reason: `${file}: cannot fetch: ${err instanceof Error ? err.message : String(err)}`, path: '$.subsystems' }, 'mount');
      }
      const first = read.diagnostics[0];
      if (first !== undefined) return refuse({ reason: formatDiagnostic(first), path: '$.subsystems' }, 'mount');
      const now = editable('mount');
      if ('reason' in now) return now;
      const doc = { ...now.doc, files: { ...read.files, ...now.doc.files } };
      const flat = now.composed.composed.flat;
      // The file's base name made a valid name (`2stage.usc` is `_2stage`, not the fallback `block`).
      const base = defaultBlockName(stem(file));
      const mountName = name ?? (flat === undefined ? base : uniqueName({ root: doc.root, flat }, base));
      return run(doc, now.composed, { kind: 'mount', name: mountName, load: relativeLoad(doc.path, file) }, at, `group:${mountName}`);
    },
    undo: () => step(undone),
    redo: () => step(redone),
    moveNode: (id, to) => moveNodes({ [id]: to }),
    moveNodes,
    deleteSelection() {
      const s = ctx.get();
      if (s.flat === undefined) return undefined;
      const commands = selectionDeleteCommands(s.selection, s.flat);
      const [only] = commands;
      if (only === undefined) return undefined;
      // A selection goes whole or not at all, as one undo step.
      const e = editable(commands.length === 1 ? only.kind : 'batch');
      if ('reason' in e) return e;
      return run(e.doc, e.composed, commands.length === 1 ? only : { kind: 'batch', commands }, undefined);
    },
    newSystem() {
      history = emptyHistory();
      ctx.set({
        roots: [NEW_PATH],
        root: NEW_PATH,
        origin: '',
        originRoot: {},
        texts: {},
        ...selectionState(NO_SELECTION),
        collapsed: [],
        source: undefined,
        readOnly: undefined,
        deploy: undefined,
        showDeployed: false,
        opened: ctx.get().opened + 1,
      });
      show({ path: NEW_PATH, root: {}, files: {} }, {});
    },
    openLocal: (name, text) => fresh(ctx.read([name], { overlay: { [name]: text }, origin: `local:${name}` })),
    openCatalog(text, name = 'catalog') {
      const parsed = parseCatalog(text);
      if ('problem' in parsed) {
        refuse({ reason: `${name}: ${parsed.problem}`, path: '$' }, 'openCatalog');
        return parsed.problem;
      }
      const s = ctx.get();
      ctx.set({ catalog: mergeCatalogs(s.catalog, parsed.catalog), catalogProblems: [] });
      const doc = ctx.get().document;
      if (doc !== undefined) show(doc, ctx.get().layout);
      return undefined;
    },
    async restoreSaved() {
      const saved = ctx.storage === undefined ? undefined : loadDocument(ctx.storage);
      if (saved === undefined) return false;
      history = emptyHistory();
      await ctx.read([saved.path], { overlay: { [saved.path]: documentText(saved.path, saved.root) }, origin: saved.origin, edited: saved });
      return true;
    },
    discardLocal() {
      const s = ctx.get();
      if (s.document === undefined) return;
      history = emptyHistory();
      ctx.set({ deploy: undefined, opened: s.opened + 1 });
      show({ ...s.document, root: s.originRoot ?? {} }, {});
    },
    dismissRefusal: () => ctx.set({ refusal: undefined }),
    exportUsc() {
      const s = ctx.get();
      const doc = s.document;
      if (doc === undefined) return undefined;
      const inputFiles = s.flat !== undefined && s.catalog !== undefined ? rootInputFiles(doc.root, doc.path, s.flat, s.catalog) : [];
      // run where it is put, with the served tree on UBX_USC_PATH; its own input files laid beside it
      const text = documentText(doc.path, exportedRoot(doc.root, doc.path));
      return { name: baseName(doc.path), text, ...(inputFiles.length > 0 ? { inputFiles } : {}) };
    },
    exportFlat() {
      const s = ctx.get();
      return s.flat === undefined ? undefined : { name: `${stem(s.document?.path ?? s.root ?? 'system')}.flat.json`, text: flatToJson(s.flat) };
    },
    dataflowChain(trig, blocks) {
      const target = editTarget(ctx.get());
      return 'reason' in target ? { ok: false, refusal: target } : dataflowChain(target.doc, ctx.get().catalog, trig, blocks, ctx.cache);
    },
    commitDeploy(deploy) {
      const s = ctx.get();
      if (s.document === undefined) return;
      history = recorded(history, { root: s.document.root, layout: s.layout, deploy: s.deploy });
      ctx.set({ deploy });
      show(s.document, s.layout, s.composed);
    },
  };
}
