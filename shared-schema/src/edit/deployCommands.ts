// The deploy view's commands as data, and applyDeployCommand(): the edit
// on the deploy document, then compose() of [system, deploy] (the `-c`
// merge); a result that does not compose or a value the catalog refuses
// (its types, lengths and declared constraints: ptrig's policy, priority
// per policy, period, stack size, ...) is a refusal and the deploy
// document stays as it was.
import type { Catalog } from '../catalog.js';
import { hasErrors } from '../diagnostics.js';
import type { FlatModel } from '../flat.js';
import type { ConfigMap, Configuration, System } from '../system.js';
import { defaultBlockName, modulesOf, uniqueName } from './blocks.js';
import { blockValueProblem } from './configs.js';
import { connectionProblem, deleteConnection, exportPort } from './connections.js';
import { checkNewName, withImports, type EditContext } from './context.js';
import { composeDeploy, deployBindings, triggerCandidates, triggerKind, type DeployFile } from './deployDocument.js';
import { composeDocument, type ComposedDocument, type EditDocument } from './document.js';
import { dropRefsTo } from './references.js';
import { accept, refuse, type EditResult, type Refusal } from './result.js';

/** The active trigger type bound when none is named. */
export const DEFAULT_ACTIVE_TRIGGER = 'ubx/ptrig';

export type DeployCommand =
  /** Binds a new active trigger block (default ubx/ptrig, named from its type) stepping the candidate `trig`, with `config` (chains are written by the command). */
  | { kind: 'bind'; trig: string; type?: string | undefined; name?: string | undefined; config: ConfigMap }
  /** Replaces the values of a binding of the deploy document (its chains kept, or chain0 pointed at `trig`). */
  | { kind: 'rebind'; block: string; trig?: string | undefined; config: ConfigMap }
  | { kind: 'unbind'; block: string }
  /** Exports an output port to an iblock of its own (default ubx/mqueue) at deploy time. */
  | { kind: 'exportPort'; src: string; type?: string | undefined }
  /** Drops a connection the deploy document declares. */
  | { kind: 'deleteConnection'; src: string | null; tgt: string | null };

const isChainKey = (k: string): boolean => /^chain[0-9]+$/.test(k);

/** What a deploy edit looks at: the deploy document, the system's flat model, the merged one and the catalog. */
interface DeployContext {
  deploy: System;
  system: FlatModel;
  merged: FlatModel;
  catalog: Catalog | undefined;
}

const asEdit = (ctx: DeployContext): EditContext => ({ root: ctx.deploy, flat: ctx.merged, catalog: ctx.catalog });

/** Where the deploy document configures `block` (its first entry), -1 when nowhere. */
const configIndex = (deploy: System, block: string): number => (deploy.configurations ?? []).findIndex((c) => c.name === block);

/** Refused when `trig` is no candidate, or is bound already by another block than `except`. */
function checkTrig(ctx: DeployContext, trig: string, path: string, except?: string): EditResult | undefined {
  const candidate = triggerCandidates(ctx.system, ctx.catalog, ctx.deploy).find((c) => c.name === trig);
  if (candidate === undefined) {
    const known = ctx.system.blocks.some((b) => b.name === trig);
    return refuse(known ? `'${trig}' is not a trigger candidate (a passive trigger that no other trigger steps)` : `unknown trig '${trig}'`, path);
  }
  const other = candidate.boundBy.find((b) => b !== except);
  if (other !== undefined) return refuse(`'${trig}' is already bound to '${other}'`, path);
  return undefined;
}

/** The binding's configuration entry: `config` without chains, plus chain0 stepping `trig`. */
const bindingConfig = (config: ConfigMap, trig: string): ConfigMap => ({
  ...Object.fromEntries(Object.entries(config).filter(([k]) => !isChainKey(k))),
  chain0: [{ b: `#${trig}`, num_steps: 1 }],
});

function bind(ctx: DeployContext, c: Extract<DeployCommand, { kind: 'bind' }>): EditResult {
  const blocks = ctx.deploy.blocks ?? [];
  const path = `$.blocks[${blocks.length}]`;
  const type = c.type ?? DEFAULT_ACTIVE_TRIGGER;
  const kind = triggerKind(ctx.catalog, type);
  if (ctx.catalog !== undefined && ctx.catalog.blocks.every((b) => b.type !== type)) return refuse(`unknown block type '${type}'`, `${path}.type`);
  if (!kind.trigger || !kind.active) return refuse(`'${type}' is not an active trigger (TRIGGER and ACTIVE attributes)`, `${path}.type`);
  const configurations = ctx.deploy.configurations ?? [];
  const bad = checkTrig(ctx, c.trig, `$.configurations[${configurations.length}].config.chain0`);
  if (bad !== undefined) return bad;
  const name = c.name ?? uniqueName(asEdit(ctx), defaultBlockName(type));
  const taken = checkNewName(asEdit(ctx), name, `${path}.name`);
  if (taken !== undefined) return taken;
  const modules = modulesOf(ctx.catalog, type);
  const deploy = withImports(ctx.deploy, modules.length > 0 ? modules : [defaultBlockName(type)]);
  return accept({ ...deploy, blocks: [...blocks, { name, type }], configurations: [...configurations, { name, config: bindingConfig(c.config, c.trig) }] });
}

/** The deploy document's own active trigger `block`, or the refusal. */
function ownBinding(ctx: DeployContext, block: string): EditResult | undefined {
  if (deployBindings(ctx.deploy, ctx.catalog).some((b) => b.block === block)) return undefined;
  const inSystem = ctx.system.blocks.some((b) => b.name === block);
  return refuse(inSystem ? `'${block}' is declared in the system, not in the deploy document` : `no binding '${block}' in the deploy document`);
}

function rebind(ctx: DeployContext, c: Extract<DeployCommand, { kind: 'rebind' }>): EditResult {
  const notOwn = ownBinding(ctx, c.block);
  if (notOwn !== undefined) return notOwn;
  const list = ctx.deploy.configurations ?? [];
  const at = configIndex(ctx.deploy, c.block);
  const current = deployBindings(ctx.deploy, ctx.catalog).find((b) => b.block === c.block);
  const trig = c.trig ?? current?.trigs[0];
  const path = `$.configurations[${at === -1 ? list.length : at}].config.chain0`;
  if (trig === undefined) return refuse(`'${c.block}' steps no trigger; name the trig to bind it to`, path);
  if (trig !== current?.trigs[0]) {
    const bad = checkTrig(ctx, trig, path, c.block);
    if (bad !== undefined) return bad;
  }
  // The chains written already (num_steps, further chains of a hand-written file) stay while the trig does.
  const chains = Object.fromEntries(Object.entries(list[at]?.config ?? {}).filter(([k]) => isChainKey(k)));
  const config = trig === current?.trigs[0] ? { ...bindingConfig(c.config, trig), ...chains } : bindingConfig(c.config, trig);
  const entry: Configuration = { name: c.block, config };
  // One entry for the block: the first is replaced, later ones (a hand-written file may have them) go.
  const configurations = at === -1 ? [...list, entry] : list.flatMap((x, i) => (i === at ? [entry] : x.name === c.block ? [] : [x]));
  return accept({ ...ctx.deploy, configurations });
}

function unbind(ctx: DeployContext, c: Extract<DeployCommand, { kind: 'unbind' }>): EditResult {
  const notOwn = ownBinding(ctx, c.block);
  if (notOwn !== undefined) return notOwn;
  const type = (ctx.deploy.blocks ?? []).find((b) => b.name === c.block)?.type ?? '';
  const blocks = (ctx.deploy.blocks ?? []).filter((b) => b.name !== c.block);
  const cleaned: System = { ...dropRefsTo(ctx.deploy, c.block), blocks };
  // The block's own module goes with the last block of it (other imports may serve connections).
  const module = ctx.catalog?.blocks.find((b) => b.type === type)?.module ?? defaultBlockName(type);
  const stillUsed = blocks.some((b) => (ctx.catalog?.blocks.find((x) => x.type === b.type)?.module ?? defaultBlockName(b.type)) === module);
  if (!stillUsed && cleaned.imports !== undefined) cleaned.imports = cleaned.imports.filter((m) => m !== module);
  return accept(cleaned);
}

function deleteOwnConnection(ctx: DeployContext, c: Extract<DeployCommand, { kind: 'deleteConnection' }>): EditResult {
  const own = (ctx.deploy.connections ?? []).some((k) => (k.src ?? null) === c.src && (k.tgt ?? null) === c.tgt);
  if (!own) return refuse(`no connection '${c.src ?? '-'}' -> '${c.tgt ?? '-'}' in the deploy document`);
  return deleteConnection(asEdit(ctx), c);
}

function edit(ctx: DeployContext, c: DeployCommand): EditResult {
  switch (c.kind) {
    case 'bind':
      return bind(ctx, c);
    case 'rebind':
      return rebind(ctx, c);
    case 'unbind':
      return unbind(ctx, c);
    case 'exportPort':
      return exportPort(asEdit(ctx), c);
    case 'deleteConnection':
      return deleteOwnConnection(ctx, c);
  }
}

/** The block a bind or rebind command configures, in the edited deploy document. */
function boundBlock(before: System, after: System, c: DeployCommand): string | undefined {
  if (c.kind === 'rebind') return c.block;
  if (c.kind !== 'bind') return undefined;
  const had = new Set((before.blocks ?? []).map((b) => b.name));
  return (after.blocks ?? []).find((b) => !had.has(b.name))?.name;
}

/** The catalog's objection to what the command wrote, judged on the merged result. */
function verify(c: DeployCommand, before: System, after: System, merged: FlatModel, catalog: Catalog | undefined): Refusal | undefined {
  if (c.kind === 'exportPort') {
    const i = (after.connections ?? []).length - 1;
    return catalog === undefined ? undefined : connectionProblem(merged, catalog, c.src, null, `$.connections[${i}]`);
  }
  const block = boundBlock(before, after, c);
  if (block === undefined) return undefined;
  const at = configIndex(after, block);
  const keyPath = (key: string): string => `$.configurations[${at}].config.${key}`;
  const problem = catalog === undefined ? undefined : blockValueProblem(merged, catalog, block);
  return problem === undefined ? undefined : { reason: problem.reason, path: keyPath(problem.key) };
}

/** compose()'s first error as a refusal (its JSON path, else `$`). */
function composeRefusal(c: ComposedDocument['composed']): Refusal {
  const error = c.diagnostics.find((d) => d.severity === 'error');
  return { reason: error?.message ?? 'the result does not compose', path: error?.jsonPath ?? (error?.path ? `$.${error.path}` : '$') };
}

export type DeployApplyResult = { ok: true; deploy: System; next: ComposedDocument } | { ok: false; refusal: Refusal };

/**
 * Applies `command` to the deploy document `deploy` of the document `doc`
 * (which need not compose with the system now: a binding whose trig the
 * system lost can still be unbound): refused when the system does not
 * compose, when the edit refuses (an
 * unknown or already bound trig, a type that is no active trigger, a name
 * taken, ...), when [system, deploy] does not compose then (compose()'s
 * first error), or when the catalog or the design's rules refuse a value
 * written. Never throws.
 */
export function applyDeployCommand(doc: EditDocument, deploy: DeployFile, command: DeployCommand, catalog: Catalog | undefined): DeployApplyResult {
  const system = composeDocument(doc, catalog).composed;
  if (system.flat === undefined || hasErrors(system.diagnostics))
    return { ok: false, refusal: { reason: 'the system does not compose; fix or undo what is wrong first', path: '$' } };
  // A deploy document the system no longer composes with (its trig deleted) can still be changed: the result decides.
  const merged = composeDeploy(doc, deploy, catalog).composed;
  const now = merged.flat !== undefined && !hasErrors(merged.diagnostics) ? merged.flat : system.flat;
  const edited = edit({ deploy: deploy.system, system: system.flat, merged: now, catalog }, command);
  if (!edited.ok) return edited;
  const next = composeDeploy(doc, { ...deploy, system: edited.root }, catalog);
  if (next.composed.flat === undefined || hasErrors(next.composed.diagnostics)) return { ok: false, refusal: composeRefusal(next.composed) };
  const objection = verify(command, deploy.system, edited.root, next.composed.flat, catalog);
  if (objection !== undefined) return { ok: false, refusal: objection };
  return { ok: true, deploy: edited.root, next };
}
