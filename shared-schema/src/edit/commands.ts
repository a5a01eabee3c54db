// The editor's commands as data (so a store can record, replay and undo
// them) and applyCommand(): the edit on the root system, then compose() of
// the new document; a result that does not compose, or a connection or a
// value the catalog refuses (also a value that changes a connected port's
// length or type), is a refusal and the document stays as it was.
import type { JsonValue } from '../canonical.js';
import type { Catalog } from '../catalog.js';
import { formatPosition, hasErrors } from '../diagnostics.js';
import type { ConfigMap, System } from '../system.js';
import { validateShape } from '../validate.js';
import { addBlock, deleteBlock, renameBlock } from './blocks.js';
import { chainOf, clearSchedule, setChain, setSchedule, type ChainItem } from './chains.js';
import { clearConfigValue, configPath, configValueProblem, setConfigValue } from './configs.js';
import { connect, connectionProblem, deleteConnection, exportPort, setConnection } from './connections.js';
import type { EditContext } from './context.js';
import type { ComposeCache } from './composeCache.js';
import { composeDocument, type ComposedDocument, type EditDocument } from './document.js';
import { mountSubsystem, renameMount, unmountSubsystem } from './mounts.js';
import { addNodeConfig, nodeConfigUseProblem, removeNodeConfig, setNodeConfig, useNodeConfig } from './nodeConfigs.js';
import { tidyRemove } from './references.js';
import { restoreRemoved, type RemovedElement } from './restore.js';
import { brokenConnection, drivenTwice, stepsItself } from './resultChecks.js';
import type { EditResult, Refusal } from './result.js';

/** One edit. */
export type SingleCommand =
  | { kind: 'addBlock'; type: string; name?: string | undefined }
  | { kind: 'renameBlock'; name: string; to: string }
  | { kind: 'deleteBlock'; name: string }
  | { kind: 'mount'; name: string; load: string }
  | { kind: 'unmount'; name: string }
  | { kind: 'renameMount'; name: string; to: string }
  | { kind: 'setConfig'; block: string; key: string; value: JsonValue }
  | { kind: 'clearConfig'; block: string; key: string }
  | { kind: 'connect'; src: string; tgt: string }
  | { kind: 'deleteConnection'; src: string | null; tgt: string | null }
  | { kind: 'exportPort'; src: string; type?: string | undefined }
  | { kind: 'setConnection'; src: string | null; tgt: string | null; type?: string | undefined; config?: ConfigMap | undefined }
  | { kind: 'restore'; what: RemovedElement }
  | { kind: 'setChain'; trig: string; chain?: string | undefined; items: ChainItem[] }
  | { kind: 'setSchedule'; trig: string; plugin?: string | undefined; blocks?: string[] | undefined; options?: ConfigMap | undefined }
  | { kind: 'clearSchedule'; trig: string }
  | { kind: 'addNodeConfig'; name: string; type: string; config: JsonValue }
  | { kind: 'setNodeConfig'; name: string; type?: string | undefined; config?: JsonValue | undefined }
  | { kind: 'removeNodeConfig'; name: string }
  | { kind: 'useNodeConfig'; block: string; key: string; name: string };

/** An edit, or several taken together (a multiple selection deleted): all of them or none, one undo step. */
export type Command = SingleCommand | { kind: 'batch'; commands: SingleCommand[] };

/** The edit of each command kind. */
const EDITS: { [K in SingleCommand['kind']]: (ctx: EditContext, c: Extract<SingleCommand, { kind: K }>) => EditResult } = {
  addBlock,
  renameBlock,
  deleteBlock,
  mount: mountSubsystem,
  unmount: unmountSubsystem,
  renameMount,
  setConfig: setConfigValue,
  clearConfig: clearConfigValue,
  connect,
  deleteConnection,
  exportPort,
  setConnection,
  restore: (ctx, c) => restoreRemoved(ctx, c.what),
  setChain,
  setSchedule,
  clearSchedule,
  addNodeConfig,
  setNodeConfig,
  removeNodeConfig,
  useNodeConfig,
};

function edit(ctx: EditContext, c: SingleCommand): EditResult {
  return (EDITS[c.kind] as (ctx: EditContext, c: SingleCommand) => EditResult)(ctx, c);
}

/** The catalog's objection to what the command wrote, judged on the composed result. */
function verify(c: SingleCommand, root: System, current: ComposedDocument, next: ComposedDocument, catalog: Catalog | undefined): Refusal | undefined {
  const flat = next.composed.flat;
  if (catalog === undefined || flat === undefined) return undefined;
  if (c.kind === 'useNodeConfig') {
    // A length config (`data_len`) set to `&name` sizes its ports by that node configuration's value: it must fit the connections there.
    const path = configPath(root, c.block, c.key);
    return configValueProblem(flat, catalog, c.block, c.key, path) ?? brokenConnection(current, next, path);
  }
  if (c.kind === 'addNodeConfig' || c.kind === 'setNodeConfig' || c.kind === 'removeNodeConfig') {
    // Where it is used, the (new, or now winning) node configuration must fit the config's type.
    return nodeConfigUseProblem(flat, catalog, c.name, `$.node_configurations.${c.name}`);
  }
  if (c.kind === 'setConfig' || c.kind === 'clearConfig' || c.kind === 'restore') {
    const path = c.kind === 'setConfig' ? configPath(root, c.block, c.key) : '$';
    const value = c.kind === 'setConfig' ? configValueProblem(flat, catalog, c.block, c.key, path) : undefined;
    return value ?? brokenConnection(current, next, path);
  }
  const last = `$.connections[${(root.connections ?? []).length - 1}]`;
  if (c.kind === 'connect') return connectionProblem(flat, catalog, c.src, c.tgt, last);
  if (c.kind === 'exportPort') return connectionProblem(flat, catalog, c.src, null, last);
  if (c.kind === 'setConnection') {
    const i = (root.connections ?? []).findIndex((k) => (k.src ?? null) === c.src && (k.tgt ?? null) === c.tgt);
    return connectionProblem(flat, catalog, c.src, c.tgt, `$.connections[${i}]`);
  }
  if (c.kind === 'setChain') return configValueProblem(flat, catalog, c.trig, c.chain ?? 'chain0', configPath(root, c.trig, c.chain ?? 'chain0'));
  return undefined;
}

export type ApplyResult = { ok: true; root: System; next: ComposedDocument } | { ok: false; refusal: Refusal };

/**
 * Applies `command` to the document whose composition is `current`:
 * refused when the document does not compose now, when the edit refuses,
 * when the root holds a value no usc file can (null, NaN), when the result
 * does not compose (compose()'s first error, with FILE:LINE when it is in
 * a loaded file), when a trigger would step itself, when a restore drives
 * an input twice, or when the catalog refuses a connection or a value
 * (also a connection a value change breaks). Never throws.
 */
export function applyCommand(
  doc: EditDocument,
  current: ComposedDocument,
  command: Command,
  catalog: Catalog | undefined,
  cache?: ComposeCache<ComposedDocument>,
): ApplyResult {
  if (command.kind === 'batch') return applyBatch(doc, current, command.commands, catalog, cache);
  const flat = current.composed.flat;
  if (flat === undefined) return { ok: false, refusal: { reason: 'the document does not compose; fix or undo what is wrong first', path: '$' } };
  const edited = edit(
    { root: doc.root, flat, catalog, schedules: current.composed.schedules, lowerKeys: (block) => lowerKeys(doc, catalog, block, cache) },
    command,
  );
  if (!edited.ok) return edited;
  // A value no usc file can hold (null, NaN, infinity) would not even write out: refused with the validator's reason.
  const shape = validateShape(edited.root).diagnostics.find((d) => d.severity === 'error');
  if (shape !== undefined) return { ok: false, refusal: { reason: shape.message, path: shape.jsonPath ?? '$' } };
  const next = composeDocument({ ...doc, root: edited.root }, catalog, cache);
  const error = next.composed.diagnostics.find((d) => d.severity === 'error');
  if (next.composed.flat === undefined || hasErrors(next.composed.diagnostics)) {
    // An error in a loaded file (a subsystem's own reference to what the edit removes) says where it is.
    const elsewhere = error?.file !== undefined && error.file !== doc.path;
    const reason = `${elsewhere ? `${formatPosition(error)}: ` : ''}${error?.message ?? 'the result does not compose'}`;
    const path = elsewhere ? '$' : (error?.jsonPath ?? (error?.path ? `$.${error.path}` : '$'));
    return { ok: false, refusal: { reason, path } };
  }
  const itself = stepsItself(current, next, catalog);
  if (itself !== undefined) return { ok: false, refusal: itself };
  const twice = command.kind === 'restore' && current.composed.flat !== undefined ? drivenTwice(current.composed.flat, next.composed.flat) : undefined;
  if (twice !== undefined) return { ok: false, refusal: twice };
  const objection = verify(command, edited.root, current, next, catalog);
  if (objection !== undefined) return { ok: false, refusal: objection };
  return { ok: true, root: edited.root, next };
}

/** The configuration keys of `block` set below the root, composed without the root's remove.configurations entries of it. */
function lowerKeys(doc: EditDocument, catalog: Catalog | undefined, block: string, cache: ComposeCache<ComposedDocument> | undefined): string[] {
  const removes = doc.root.remove?.configurations?.filter((r) => r.name !== block);
  const root: System = { ...doc.root, remove: tidyRemove({ ...doc.root.remove, configurations: removes }) };
  if (root.remove === undefined) delete root.remove;
  const c = composeDocument({ ...doc, root }, catalog, cache).composed.flat?.configurations.find((x) => x.name === block);
  return c === undefined ? [] : Object.keys(c.config).filter((k) => c.from[k] !== '');
}

/** Each command on the result of the one before; the first refusal refuses them all (the document stays as it was). */
function applyBatch(
  doc: EditDocument,
  current: ComposedDocument,
  commands: readonly SingleCommand[],
  catalog: Catalog | undefined,
  cache: ComposeCache<ComposedDocument> | undefined,
): ApplyResult {
  let root = doc.root;
  let next = current;
  for (const c of commands) {
    const r = applyCommand({ ...doc, root }, next, c, catalog, cache);
    if (!r.ok) return r;
    root = r.root;
    next = r.next;
  }
  return { ok: true, root, next };
}

/** The chain a plugin computes, or why it cannot be computed (compose()'s reason, at the JSON path of the entry). */
export type ComputedChain = { ok: true; items: ChainItem[] } | { ok: false; refusal: Refusal };

/**
 * The chain0 the dataflow plugin computes for `trig` (what "compute from
 * dataflow" fills the chain with), over `blocks` when given, else over
 * every block of the trig's level; the document does not change. Refused,
 * with the reason, as setSchedule would be (a subsystem with no trig at its
 * top level: list the blocks; a block that is none; a cycle is no refusal).
 */
export function dataflowChain(
  doc: EditDocument,
  catalog: Catalog | undefined,
  trig: string,
  blocks?: readonly string[],
  cache?: ComposeCache<ComposedDocument>,
): ComputedChain {
  const current = composeDocument(doc, catalog, cache);
  const r = applyCommand(doc, current, { kind: 'setSchedule', trig, ...(blocks !== undefined ? { blocks: [...blocks] } : {}) }, catalog, cache);
  if (!r.ok) return r;
  const flat = r.next.composed.flat;
  return flat === undefined ? { ok: false, refusal: { reason: 'the result does not compose', path: '$' } } : { ok: true, items: chainOf(flat, trig) };
}
