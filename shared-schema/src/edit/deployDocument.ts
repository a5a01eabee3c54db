// The deploy document: a usc system of its own (what a deploy.usc holds),
// merged after the composed system as `ubx-launch -c system.usc,deploy.usc`
// merges it (composition.md 4.2: the later file wins). It binds active
// triggers (a ubx/ptrig: a thread with a period and a priority) to the top
// of each schedule and may export ports to mqueues, so that the
// composition itself holds no thread and stays reusable.
import { activeBlockWarning } from '../check.js';
import { findBlockType, hasAttr, type Catalog } from '../catalog.js';
import { compose } from '../compose.js';
import type { JsonValue } from '../canonical.js';
import type { FlatModel } from '../flat.js';
import type { ConfigMap, System } from '../system.js';
import { modelFilesFrom, type ModelFiles } from '../usc-reader.js';
import { writeUsc } from '../usc-writer.js';
import { composedDocument, documentFiles, type ComposedDocument, type EditDocument } from './document.js';

/** The deploy-time file: its path (beside the system, by default) and its system. */
export interface DeployFile {
  path: string;
  system: System;
  /** What the deploy file loads itself, as read (rare: a deploy file is flat as a rule). */
  files?: ModelFiles | undefined;
}

/** The deploy file's default path: `deploy.usc` beside the system file. */
export function deployPathFor(systemPath: string): string {
  const slash = systemPath.lastIndexOf('/');
  return `${slash === -1 ? '' : systemPath.slice(0, slash + 1)}deploy.usc`;
}

/** compose() of `[system, deploy]` (the `-c` merge) and, with a catalog, check() of it. Never throws. */
export function composeDeploy(doc: EditDocument, deploy: DeployFile, catalog: Catalog | undefined): ComposedDocument {
  const own = modelFilesFrom({ [deploy.path]: { system: deploy.system, text: writeUsc(deploy.system), kind: 'usc' } }, doc.searchPath ?? []);
  const files: ModelFiles = { ...deploy.files, ...documentFiles(doc), ...own };
  return composedDocument(files, compose([doc.path, deploy.path], files, { catalog }), catalog, false);
}

/** What kind of trigger a block type is: the catalog's TRIGGER and ACTIVE attributes, else the standard trig types. */
export function triggerKind(catalog: Catalog | undefined, type: string): { trigger: boolean; active: boolean } {
  const proto = catalog === undefined ? undefined : findBlockType(catalog, type);
  if (proto !== undefined) return { trigger: hasAttr(proto, 'trigger'), active: hasAttr(proto, 'active') };
  return { trigger: type === 'ubx/trig' || type === 'ubx/ptrig', active: type === 'ubx/ptrig' };
}

/** The blocks a config map's chains (`chain0`, `chain1`, ...) step, by full name as written (`#name` without `#`). */
export function chainTargets(config: ConfigMap | undefined): string[] {
  const out: string[] = [];
  for (const [key, value] of Object.entries(config ?? {})) {
    if (!/^chain[0-9]+$/.test(key) || !Array.isArray(value)) continue;
    for (const e of value as JsonValue[]) {
      const b = typeof e === 'object' && e !== null && !Array.isArray(e) ? e['b'] : undefined;
      if (typeof b === 'string' && b.startsWith('#')) out.push(b.slice(1));
    }
  }
  return out;
}

/** A passive trigger at the top of a schedule, to be stepped by a thread bound at deploy time. */
export interface TriggerCandidate {
  name: string;
  type: string;
  /** Mount path of the system that declares it ("" is the root). */
  from: string;
  /** The active blocks of the deploy document that step it (bind it). */
  boundBy: string[];
}

/**
 * The trigger candidates of the composed system `flat`: its passive
 * trigger blocks (TRIGGER, not ACTIVE) that no other trigger's chain
 * steps, i.e. the top of each schedule, in the flat model's order, each
 * with the active blocks of `deploy` whose chains step it.
 */
export function triggerCandidates(flat: FlatModel, catalog: Catalog | undefined, deploy?: System | undefined): TriggerCandidate[] {
  const stepped = new Set<string>();
  for (const c of flat.configurations) {
    const b = flat.blocks.find((x) => x.name === c.name);
    if (b !== undefined && triggerKind(catalog, b.type).trigger) for (const t of chainTargets(c.config)) if (t !== c.name) stepped.add(t);
  }
  const bindings = deployBindings(deploy ?? {}, catalog);
  return flat.blocks
    .filter((b) => {
      const k = triggerKind(catalog, b.type);
      return k.trigger && !k.active && !stepped.has(b.name);
    })
    .map((b) => ({ name: b.name, type: b.type, from: b.from, boundBy: bindings.filter((x) => x.trigs.includes(b.name)).map((x) => x.block) }));
}

/** An active trigger the deploy document declares, and what it is set to there. */
export interface DeployBinding {
  block: string;
  type: string;
  /** The blocks its chains step (the trigger candidates it binds, as a rule one). */
  trigs: string[];
  /** Its values in the deploy document, chains left out (they follow `trigs`). */
  config: ConfigMap;
}

/** The active trigger blocks declared by the deploy document, in its order. */
export function deployBindings(deploy: System, catalog: Catalog | undefined): DeployBinding[] {
  return (deploy.blocks ?? [])
    .filter((b) => {
      const k = triggerKind(catalog, b.type);
      return k.trigger && k.active;
    })
    .map((b) => {
      const config: ConfigMap = {};
      const trigs: string[] = [];
      for (const c of deploy.configurations ?? []) {
        if (c.name !== b.name) continue;
        trigs.push(...chainTargets(c.config));
        for (const [k, v] of Object.entries(c.config)) if (!/^chain[0-9]+$/.test(k) && !(k in config)) config[k] = v;
      }
      return { block: b.name, type: b.type, trigs: [...new Set(trigs)], config };
    });
}

/** An active block inside the composition itself: `-check composable` warns of it; it belongs to the deploy document. */
export interface ComposableWarning {
  block: string;
  type: string;
  message: string;
}

/** The active blocks of the composed system `flat` (before any deploy file), each with check()'s warning of it as composable (the deploy view shows them). */
export function composableWarnings(flat: FlatModel, catalog: Catalog | undefined): ComposableWarning[] {
  return flat.blocks
    .filter((b) => triggerKind(catalog, b.type).active)
    .map((b) => ({
      block: b.name,
      type: b.type,
      message: activeBlockWarning(b).message,
    }));
}
