// Commands on mounts: a subsystem file mounted under a name (its elements
// then appear as NAME/...), renamed (the root's references into it follow),
// and unmounted again with every reference the root makes into it.
import { dirName, normalizePath } from '../paths.js';
import type { System } from '../system.js';
import { checkNewName, mountNames, type EditContext } from './context.js';
import { dropRefsTo, keptRefTo, mapBlockRefs, renamedMount } from './references.js';
import { accept, refuse, type EditResult } from './result.js';

/** The `load` path that names file `to` from file `from` (both under one root): relative to from's directory. */
export function relativeLoad(from: string, to: string): string {
  const fromDir = dirName(normalizePath(from))
    .split('/')
    .filter((s) => s !== '');
  const target = normalizePath(to).split('/');
  let common = 0;
  while (common < fromDir.length && common < target.length - 1 && fromDir[common] === target[common]) common++;
  return [...fromDir.slice(common).map(() => '..'), ...target.slice(common)].join('/');
}

/** Mounts the file at `load` (relative to the root file) under `name`. */
export function mountSubsystem(ctx: EditContext, args: { name: string; load: string }): EditResult {
  const subs = ctx.root.subsystems;
  const path = `$.subsystems.${args.name}`;
  const bad = checkNewName(ctx, args.name, path);
  if (bad !== undefined) return bad;
  if (Array.isArray(subs)) return accept({ ...ctx.root, subsystems: [...subs, { name: args.name, load: args.load }] });
  return accept({ ...ctx.root, subsystems: { ...subs, [args.name]: { load: args.load } } });
}

/** Unmounts a named mount of the root; the root's configurations, connections, chain entries and removes into it go too. */
export function unmountSubsystem(ctx: EditContext, args: { name: string }): EditResult {
  if (!mountNames(ctx.root).includes(args.name)) return refuse(`'${args.name}' is not a subsystem mounted by this system`);
  const kept = keptRefTo(ctx.root, args.name);
  if (kept !== undefined)
    return refuse(`'${kept.ref.slice(1)}' of subsystem '${args.name}' is still referenced by ${kept.owner}; change that value first`, kept.path);
  const cleaned: System = dropRefsTo(ctx.root, args.name);
  const subs = ctx.root.subsystems;
  let rest: System['subsystems'];
  if (Array.isArray(subs)) rest = subs.filter((m) => m.name !== args.name);
  else rest = Object.fromEntries(Object.entries(subs ?? {}).filter(([k]) => k !== args.name));
  const out: System = { ...cleaned, subsystems: rest };
  if ((Array.isArray(rest) ? rest.length : Object.keys(rest ?? {}).length) === 0) delete out.subsystems;
  return accept(out);
}

/** Renames a named mount of the root; every reference the root makes into it (`OLD/...`) follows. */
export function renameMount(ctx: EditContext, args: { name: string; to: string }): EditResult {
  if (!mountNames(ctx.root).includes(args.name)) return refuse(`'${args.name}' is not a subsystem mounted by this system`);
  if (args.to === args.name) return accept(ctx.root);
  const path = `$.subsystems.${args.name}`;
  const bad = checkNewName(ctx, args.to, path);
  if (bad !== undefined) return bad;
  const moved: System = mapBlockRefs(ctx.root, renamedMount(args.name, args.to));
  const subs = ctx.root.subsystems;
  const renamed: System['subsystems'] = Array.isArray(subs)
    ? subs.map((m) => (m.name === args.name ? { ...m, name: args.to } : m))
    : Object.fromEntries(Object.entries(subs ?? {}).map(([k, v]) => [k === args.name ? args.to : k, v]));
  return accept({ ...moved, subsystems: renamed });
}
