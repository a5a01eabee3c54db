// Commands on blocks: add one of a catalog type under a unique name,
// rename and delete the root's own blocks (their configurations,
// connections and chain entries go along); deleting an inherited block
// writes a `remove` entry instead, never touching the subsystem's file.
import { findBlockType, type Catalog } from '../catalog.js';
import { isValidName } from '../names.js';
import type { System } from '../system.js';
import { checkNewName, isOwnBlock, withImports, type EditContext } from './context.js';
import { dropRefsTo, keptRefTo, mapBlockRefs, renamedBlock, tidyRemove } from './references.js';
import { accept, refuse, type EditResult } from './result.js';

/** The modules a block type needs: its own and those of its ports' types (stdtypes, mostly). */
export function modulesOf(catalog: Catalog | undefined, type: string): string[] {
  const proto = catalog === undefined ? undefined : findBlockType(catalog, type);
  if (catalog === undefined || proto === undefined) return [];
  const typeModule = (name: string | null | undefined): string[] => {
    const t = catalog.types.find((x) => x.name === name);
    const m = t?.['module'];
    return typeof m === 'string' ? [m] : [];
  };
  const ports = proto.ports.flatMap((p) => [...typeModule(p.in?.type), ...typeModule(p.out?.type)]);
  return [...(proto.module === undefined ? [] : [proto.module]), ...ports];
}

/** `base`, else `base_2`, `base_3`, ...: the first root-level name not taken. */
export function uniqueName(ctx: EditContext, base: string): string {
  const stem = isValidName(base) ? base : 'block';
  const free = (n: string): boolean => checkNewName(ctx, n, '$') === undefined;
  if (free(stem)) return stem;
  for (let i = 2; ; i++) if (free(`${stem}_${i}`)) return `${stem}_${i}`;
}

/** The name a new block of `type` gets by default: the type's last segment (`ubx/random` -> `random`). */
export function defaultBlockName(type: string): string {
  return (type.split('/').pop() ?? '').replace(/[^A-Za-z0-9_-]/g, '_').replace(/^(?=[0-9-])/, '_');
}

/** Adds a block of a catalog type (its module imported); without a name, a unique one from the type. */
export function addBlock(ctx: EditContext, args: { type: string; name?: string | undefined }): EditResult {
  const blocks = ctx.root.blocks ?? [];
  const path = `$.blocks[${blocks.length}]`;
  if (ctx.catalog !== undefined && findBlockType(ctx.catalog, args.type) === undefined) return refuse(`unknown block type '${args.type}'`, `${path}.type`);
  const name = args.name ?? uniqueName(ctx, defaultBlockName(args.type));
  const bad = checkNewName(ctx, name, `${path}.name`);
  if (bad !== undefined) return bad;
  return accept(withImports({ ...ctx.root, blocks: [...blocks, { name, type: args.type }] }, modulesOf(ctx.catalog, args.type)));
}

/** Renames one of the root's own blocks and every reference the root makes to it. */
export function renameBlock(ctx: EditContext, args: { name: string; to: string }): EditResult {
  const blocks = ctx.root.blocks ?? [];
  const i = blocks.findIndex((b) => b.name === args.name);
  if (i === -1) return refuse(`'${args.name}' is not a block of this system (an inherited block keeps its subsystem's name)`);
  if (args.to === args.name) return accept(ctx.root);
  const bad = checkNewName(ctx, args.to, `$.blocks[${i}].name`);
  if (bad !== undefined) return bad;
  const renamed = mapBlockRefs(ctx.root, renamedBlock(args.name, args.to));
  return accept({ ...renamed, blocks: blocks.map((b, j) => (j === i ? { ...b, name: args.to } : b)) });
}

/** Deletes a block: the root's own one with what refers to it; an inherited one by a `remove` entry. */
export function deleteBlock(ctx: EditContext, args: { name: string }): EditResult {
  if (!ctx.flat.blocks.some((b) => b.name === args.name)) return refuse(`no block '${args.name}'`);
  const kept = keptRefTo(ctx.root, args.name);
  if (kept !== undefined) return refuse(`'${args.name}' is still referenced by ${kept.owner} ('${kept.ref}'); change that value first`, kept.path);
  const cleaned: System = dropRefsTo(ctx.root, args.name);
  if (isOwnBlock(ctx.root, args.name)) return accept({ ...cleaned, blocks: (ctx.root.blocks ?? []).filter((b) => b.name !== args.name) });
  const remove = tidyRemove({ ...cleaned.remove, blocks: [...(cleaned.remove?.blocks ?? []), args.name] });
  return accept({ ...cleaned, remove });
}
