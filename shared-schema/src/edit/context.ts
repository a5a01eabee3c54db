// What an edit looks at: the root system it changes, compose() of the
// document before the edit (what exists, and where it was declared) and
// the catalog (block types, ports, config types), when there is one.
import type { Catalog } from '../catalog.js';
import type { ComputedSchedule } from '../compose.js';
import type { FlatModel } from '../flat.js';
import { isValidName } from '../names.js';
import type { System } from '../system.js';
import { refuse, type EditResult } from './result.js';

export interface EditContext {
  root: System;
  flat: FlatModel;
  catalog?: Catalog | undefined;
  /** The schedules compose() computed (their values are in `flat`, written by no configuration). */
  schedules?: readonly ComputedSchedule[] | undefined;
  /** The configuration keys of `block` declared below the root, as they would be without the root's remove entries of it. */
  lowerKeys?: ((block: string) => string[]) | undefined;
}

/** Whether `name` is a block the root declares itself (not inherited from a mount or an unnamed merge). */
export function isOwnBlock(root: System, name: string): boolean {
  return (root.blocks ?? []).some((b) => b.name === name);
}

/** Names of the root's named mounts. */
export function mountNames(root: System): string[] {
  const subs = root.subsystems;
  if (subs === undefined) return [];
  if (Array.isArray(subs)) return subs.flatMap((m) => (m.name === undefined ? [] : [m.name]));
  return Object.keys(subs);
}

/**
 * Whether a root-level name is taken: by a block of the flat model, a mount
 * of the root, or a mount that an unnamed subsystem brings (blocks below
 * `name/`: a mount of the root by that name would replace it whole, 4.1).
 */
export function isNameTaken(ctx: EditContext, name: string): boolean {
  return ctx.flat.blocks.some((b) => b.name === name || b.name.startsWith(`${name}/`)) || mountNames(ctx.root).includes(name);
}

/** Why `name` cannot be a new root-level name (block or mount), refused at `path`; undefined when it can. */
export function checkNewName(ctx: EditContext, name: string, path: string): EditResult | undefined {
  if (!isValidName(name)) return refuse(`invalid name '${name}' (expected [A-Za-z_][A-Za-z0-9_-]*)`, path);
  if (isNameTaken(ctx, name)) return refuse(`the name '${name}' is already taken`, path);
  // A root-level element the root removes keeps its name: an own one by that name would be removed too.
  const removed = (ctx.root.remove?.blocks ?? []).find((b) => b === name || b.startsWith(`${name}/`));
  if (removed !== undefined)
    return refuse(
      `the name '${name}' is taken by '${removed}', which this system removes (an element by that name would be removed too); restore it or pick another name`,
      path,
    );
  return undefined;
}

/** `imports` with `modules` added (kept in the order written, new ones appended). */
export function withImports(root: System, modules: readonly string[]): System {
  const have = root.imports ?? [];
  const fresh = modules.filter((m, i) => m !== '' && !have.includes(m) && modules.indexOf(m) === i);
  return fresh.length === 0 ? root : { ...root, imports: [...have, ...fresh] };
}
