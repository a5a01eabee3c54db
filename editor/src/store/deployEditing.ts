// The deploy half of the document store: the deploy document (a usc system
// merged after the root, as `ubx-launch -c system.usc,deploy.usc` does)
// kept beside the root, changed only by shared-schema's deploy commands,
// each one an undoable step of the store's history (commitDeploy), so
// undo/redo, autosave and export see it as they see the root. The root's
// file has no deploy document: one beside it is a local change (dirty,
// autosaved, gone with "Discard local changes"). What the deploy view
// shows (candidates, bindings, the merged model) is derived.
import {
  applyDeployCommand,
  composableWarnings,
  composeDeploy,
  deployBindings,
  deployPathFor,
  formatDiagnostic,
  hasErrors,
  triggerCandidates,
  writeUsc,
  type Catalog,
  type ComposableWarning,
  type Connection,
  type DeployBinding,
  type DeployCommand,
  type EditDocument,
  type FlatModel,
  type Refusal,
  type TriggerCandidate,
} from '@usc/shared-schema';
import { byErrorsFirst, problemOf } from './composedView';
import { FetchedFiles, type FetchText } from './readFetched';
import { editable as editableTarget, refuse as recordRefusal, type StateAccess } from './refusals';
import type { DeployDocument, DocumentState, Download, Problem } from './state';

/** What the deploy view shows of the document and its deploy document. */
export interface DeployView {
  /** The path the deploy document has, or would have when started. */
  path: string;
  candidates: TriggerCandidate[];
  bindings: DeployBinding[];
  /** The deploy document's own connections (ports exported at deploy time). */
  exports: Connection[];
  /** Active blocks in the composition itself (`-check composable`). */
  warnings: ComposableWarning[];
  /** compose() of [system, deploy] when there is a deploy document and it composes. */
  merged: FlatModel | undefined;
  /** Its diagnostics (catalog checks included), errors first. */
  problems: Problem[];
}

let cache: { doc: EditDocument; deploy: DeployDocument | undefined; catalog: Catalog | undefined; flat: FlatModel; view: DeployView } | undefined;

/** The deploy view of the state; undefined while no system composes. Memoized on the document, deploy document and catalog. */
export function deployViewOf(s: DocumentState): DeployView | undefined {
  const doc = s.document;
  const flat = s.flat;
  if (doc === undefined || flat === undefined) return undefined;
  if (cache !== undefined && cache.doc === doc && cache.deploy === s.deploy && cache.catalog === s.catalog && cache.flat === flat) return cache.view;
  const deploy = s.deploy;
  const merged = deploy === undefined ? undefined : composeDeploy(doc, deploy, s.catalog);
  const ok = merged !== undefined && merged.composed.flat !== undefined && !hasErrors(merged.composed.diagnostics);
  const view: DeployView = {
    path: deploy?.path ?? deployPathFor(doc.path),
    candidates: triggerCandidates(flat, s.catalog, deploy?.system),
    bindings: deployBindings(deploy?.system ?? {}, s.catalog),
    exports: deploy?.system.connections ?? [],
    warnings: composableWarnings(flat, s.catalog),
    merged: ok ? merged.composed.flat : undefined,
    problems: merged === undefined ? [] : byErrorsFirst([...merged.composed.diagnostics, ...merged.checked].map(problemOf)),
  };
  cache = { doc, deploy, catalog: s.catalog, flat, view };
  return view;
}

let shown: { s: DocumentState; merged: FlatModel; out: DocumentState } | undefined;

/** The state the canvas draws: with "show deployed" on, the flat model of [system, deploy], read-only (no document to edit, no removed view). */
export function deployedCanvas(s: DocumentState): DocumentState {
  const merged = s.showDeployed ? deployViewOf(s)?.merged : undefined;
  if (merged === undefined) return s;
  if (shown?.s !== s || shown.merged !== merged) shown = { s, merged, out: { ...s, flat: merged, removed: undefined, document: undefined } };
  return shown.out;
}

export interface DeployEditing {
  /** Applies a deploy command (starting a deploy document beside the root when there is none); the refusal, if refused (also in `refusal`). */
  applyDeploy(command: DeployCommand): Refusal | undefined;
  /** Opens the served deploy file `path` into the deploy view (undoable); the refusal when it cannot be read or does not compose with the system. */
  openDeploy(path: string): Promise<Refusal | undefined>;
  /** Opens a deploy file from the user's disk, merged from beside the root. */
  openLocalDeploy(name: string, text: string): Promise<Refusal | undefined>;
  /** Drops the deploy document (undoable). */
  closeDeploy(): void;
  /** The deploy document as the usc writer writes it. */
  exportDeploy(): Download | undefined;
  /** Whether the canvas draws the system with the deploy document merged. */
  setShowDeployed(on: boolean): void;
}

export interface DeployContext extends StateAccess {
  /** Replaces the deploy document as one step of the history (documentEditing.ts). */
  commitDeploy(deploy: DeployDocument | undefined): void;
  fetchText: FetchText;
  wasmUri: string | undefined;
}

const dirOf = (path: string): string => path.slice(0, path.lastIndexOf('/') + 1);
const baseName = (path: string): string => path.slice(path.lastIndexOf('/') + 1);

export function deployEditing(ctx: DeployContext): DeployEditing {
  const refuse = (refusal: Refusal, command: string): Refusal => recordRefusal(ctx, refusal, command);
  /** The root document deploy commands are checked against, or the refusal (recorded). */
  const editable = (command: string): EditDocument | Refusal => {
    const target = editableTarget(ctx, command);
    return 'reason' in target ? target : target.doc;
  };

  /** Reads a deploy file (through `fetch`), checks that it composes with the system and commits it. */
  const load = async (path: string, mergedAs: string, from: string, fetch: FetchText): Promise<Refusal | undefined> => {
    const command = 'openDeploy';
    const before = editable(command);
    if ('reason' in before) return before;
    let read;
    try {
      read = await new FetchedFiles(fetch).read([path], { wasmUri: ctx.wasmUri });
    } catch (e) {
      return refuse({ reason: `${path}: cannot fetch: ${e instanceof Error ? e.message : String(e)}`, path: '$' }, command);
    }
    const first = read.diagnostics[0];
    if (first !== undefined) return refuse({ reason: formatDiagnostic(first), path: '$' }, command);
    const system = read.files[path]?.system ?? {};
    const doc = editable(command);
    if ('reason' in doc) return doc;
    const deploy: DeployDocument = { path: mergedAs, system, files: read.files, from };
    const merged = composeDeploy(doc, deploy, ctx.get().catalog).composed;
    const error = merged.diagnostics.find((d) => d.severity === 'error');
    if (error !== undefined || merged.flat === undefined)
      return refuse({ reason: `${path} does not compose with ${doc.path}: ${error?.message ?? 'unknown error'}`, path: '$' }, command);
    ctx.commitDeploy(deploy);
    return undefined;
  };

  return {
    applyDeploy(command) {
      const doc = editable(`deploy ${command.kind}`);
      if ('reason' in doc) return doc;
      const s = ctx.get();
      const deploy = s.deploy ?? { path: deployPathFor(doc.path), system: {}, from: '' };
      const r = applyDeployCommand(doc, deploy, command, s.catalog);
      if (!r.ok) return refuse(r.refusal, `deploy ${command.kind}`);
      ctx.commitDeploy({ ...deploy, system: r.deploy });
      return undefined;
    },
    openDeploy: (path) => load(path, path, path, ctx.fetchText),
    openLocalDeploy(name, text) {
      const root = ctx.get().document?.path ?? '';
      const at = `${dirOf(root)}${baseName(name)}`;
      // The file's own loads are fetched from the served files, relative to where it is merged from.
      return load(at, at, `local:${name}`, async (p) => (p === at ? text : ctx.fetchText(p)));
    },
    closeDeploy() {
      if (ctx.get().deploy !== undefined) ctx.commitDeploy(undefined);
    },
    exportDeploy() {
      const s = ctx.get();
      const path = s.deploy?.path ?? (s.document === undefined ? undefined : deployPathFor(s.document.path));
      return path === undefined ? undefined : { name: baseName(path), text: writeUsc(s.deploy?.system ?? {}) };
    },
    setShowDeployed: (on) => ctx.set({ showDeployed: on }),
  };
}
