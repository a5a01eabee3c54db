// Undoing a `remove` entry of the root by hand: the inherited block,
// connection or configuration key shows again.
import type { EditContext } from './context.js';
import { tidyRemove } from './references.js';
import { accept, refuse, type EditResult } from './result.js';

export type RemovedElement =
  | { kind: 'block'; name: string }
  | { kind: 'connection'; src: string | null; tgt: string | null }
  | { kind: 'configuration'; name: string; key?: string | undefined };

/** Drops the remove entry of `what` (for a configuration key: that key of its entry). */
export function restoreRemoved(ctx: EditContext, what: RemovedElement): EditResult {
  const r = ctx.root.remove ?? {};
  const next = { ...r };
  if (what.kind === 'block') {
    if (!(r.blocks ?? []).includes(what.name)) return refuse(`block '${what.name}' is not removed here`, '$.remove.blocks');
    next.blocks = (r.blocks ?? []).filter((b) => b !== what.name);
  } else if (what.kind === 'connection') {
    const same = (c: { src?: string | undefined; tgt?: string | undefined }): boolean => (c.src ?? null) === what.src && (c.tgt ?? null) === what.tgt;
    if (!(r.connections ?? []).some(same)) return refuse(`connection '${what.src ?? '-'}' -> '${what.tgt ?? '-'}' is not removed here`, '$.remove.connections');
    next.connections = (r.connections ?? []).filter((c) => !same(c));
  } else {
    const list = r.configurations ?? [];
    const hit = (c: { name: string; keys?: string[] | undefined }): boolean =>
      c.name === what.name && (what.key === undefined || c.keys === undefined || c.keys.includes(what.key));
    if (!list.some(hit)) return refuse(`configuration of '${what.name}' is not removed here`, '$.remove.configurations');
    next.configurations = list.flatMap((c) => {
      if (!hit(c)) return [c];
      // One key of an entry without keys (all of the block's configuration): the entry goes on removing the other keys.
      const all = c.keys ?? (what.key === undefined ? [] : (ctx.lowerKeys?.(what.name) ?? []));
      const keys = what.key === undefined ? [] : all.filter((k) => k !== what.key);
      return keys.length === 0 ? [] : [{ ...c, keys }];
    });
  }
  const out = { ...ctx.root, remove: tidyRemove(next) };
  if (out.remove === undefined) delete out.remove;
  return accept(out);
}
