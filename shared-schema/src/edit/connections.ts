// Commands on connections: connect an output port to an input port
// (refused when an end does not exist, when the target is already driven,
// or, after composing, when the catalog says the ports do not fit), export
// an output port to an iblock of its own (an mqueue), change the iblock
// type and config of one of the root's connections, and delete a
// connection: the root's own one is dropped, an inherited one gets a
// `remove` entry.
import { check } from '../check.js';
import { isAboutConnection } from '../diagnostics.js';
import type { ConfigMap, Connection } from '../system.js';
import { findBlockType, type Catalog } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import { parsePortRef } from '../names.js';
import { withImports, type EditContext } from './context.js';
import { connectionEnds, tidyRemove } from './references.js';
import { restoreRemoved } from './restore.js';
import { accept, refuse, type EditResult, type Refusal } from './result.js';

/** The iblock type a connection between two ports gets when it names none (composition.md section 6). */
export const DEFAULT_CONNECTION_TYPE = 'ubx/lfds_cyclic';

/** The index of the root's remove.connections entry with exactly these ends, or -1. */
function removedAt(ctx: EditContext, src: string | null, tgt: string | null): number {
  return (ctx.root.remove?.connections ?? []).findIndex((c) => (c.src ?? null) === src && (c.tgt ?? null) === tgt);
}

/** Connects `src` (`BLOCK.PORT` or an iblock `BLOCK`) to `tgt`, in the root; a connection the root removes is restored instead. */
export function connect(ctx: EditContext, args: { src: string; tgt: string }): EditResult {
  const connections = ctx.root.connections ?? [];
  const path = `$.connections[${connections.length}]`;
  for (const [end, key] of [
    [args.src, 'src'],
    [args.tgt, 'tgt'],
  ] as const) {
    const ref = parsePortRef(end);
    if (ref === undefined) return refuse(`invalid port reference '${end}' (expected BLOCK.PORT or BLOCK)`, `${path}.${key}`);
    if (!ctx.flat.blocks.some((b) => b.name === ref.block)) return refuse(`unknown block '${ref.block}'`, `${path}.${key}`);
  }
  if (args.src === args.tgt) return refuse(`a port cannot be connected to itself`, `${path}.tgt`);
  // An input port takes one writer; an iblock target (a bare BLOCK, a buffer or a sink) may take several.
  const toPort = parsePortRef(args.tgt)?.port !== undefined;
  const driver = toPort ? ctx.flat.connections.find((c) => c.tgt === args.tgt) : ctx.flat.connections.find((c) => c.src === args.src && c.tgt === args.tgt);
  if (driver !== undefined) {
    return refuse(
      driver.src === args.src
        ? `'${args.src}' is already connected to '${args.tgt}'`
        : `input '${args.tgt}' is already driven by '${driver.src ?? driver.type ?? '?'}'`,
      `${path}.tgt`,
    );
  }
  // The root's remove entry would delete an own connection with these ends (the first in collection
  // order is the root's own, rule book 4.4) and leave the inherited one: drawing it again restores it.
  const removed = removedAt(ctx, args.src, args.tgt);
  if (removed !== -1) return restoreRemoved(ctx, { kind: 'connection', src: args.src, tgt: args.tgt });
  const both = parsePortRef(args.src)?.port !== undefined && parsePortRef(args.tgt)?.port !== undefined;
  const iblock = ctx.catalog === undefined || !both ? undefined : findBlockType(ctx.catalog, DEFAULT_CONNECTION_TYPE);
  const root = iblock?.module === undefined ? ctx.root : withImports(ctx.root, [iblock.module]);
  return accept({ ...root, connections: [...connections, { src: args.src, tgt: args.tgt }] });
}

/**
 * What the catalog says against the connection `src -> tgt` of `flat`
 * (no such port, a port of the wrong direction, types or lengths that
 * differ, a block end that is no iblock), or undefined.
 */
export function connectionProblem(flat: FlatModel, catalog: Catalog, src: string | null, tgt: string | null, path: string): Refusal | undefined {
  const k = flat.connections.find((c) => c.src === src && c.tgt === tgt);
  if (k === undefined) return undefined;
  const found = check({ ...flat, connections: [k] }, catalog).find((d) => isAboutConnection(d, src, tgt));
  if (found === undefined) return undefined;
  // the reason is the message without the connection it names (the refusal is about that connection)
  const head = `connection '${src ?? 'nil'}' -> '${tgt ?? 'nil'}': `;
  return { reason: found.message.startsWith(head) ? found.message.slice(head.length) : found.message, path };
}

/** Deletes a connection by its ends: the root's own one, or an inherited one by a `remove` entry. */
export function deleteConnection(ctx: EditContext, args: { src: string | null; tgt: string | null }): EditResult {
  const same = (c: { src?: string | null | undefined; tgt?: string | null | undefined }): boolean =>
    (c.src ?? null) === args.src && (c.tgt ?? null) === args.tgt;
  const own = ctx.root.connections ?? [];
  if (own.some(same)) return accept({ ...ctx.root, connections: own.filter((c) => !same(c)) });
  const flat = ctx.flat.connections.find(same);
  if (flat === undefined) return refuse(`no connection '${args.src ?? '-'}' -> '${args.tgt ?? '-'}'`);
  const entry = connectionEnds({ src: flat.src ?? undefined, tgt: flat.tgt ?? undefined });
  return accept({ ...ctx.root, remove: tidyRemove({ ...ctx.root.remove, connections: [...(ctx.root.remove?.connections ?? []), entry] }) });
}

/** The iblock type an exported port gets by default: a POSIX message queue, readable from outside the process. */
export const DEFAULT_EXPORT_TYPE = 'ubx/mqueue';

/** Exports the output port `src` to an iblock of type `type` (default an mqueue) that has no other end, importing its module. */
export function exportPort(ctx: EditContext, args: { src: string; type?: string | undefined }): EditResult {
  const connections = ctx.root.connections ?? [];
  const path = `$.connections[${connections.length}]`;
  const ref = parsePortRef(args.src);
  if (ref === undefined || ref.port === undefined) return refuse(`invalid port reference '${args.src}' (expected BLOCK.PORT)`, `${path}.src`);
  if (!ctx.flat.blocks.some((b) => b.name === ref.block)) return refuse(`unknown block '${ref.block}'`, `${path}.src`);
  const type = args.type ?? DEFAULT_EXPORT_TYPE;
  const removed = removedAt(ctx, args.src, null);
  if (removed !== -1)
    return refuse(
      `this system removes the connection '${args.src}' -> nil; restore it instead (an export written here would be removed too)`,
      `$.remove.connections[${removed}]`,
    );
  if (ctx.flat.connections.some((c) => c.src === args.src && c.tgt === null && c.type === type))
    return refuse(`'${args.src}' is already exported to a ${type}`, `${path}.src`);
  const proto = ctx.catalog === undefined ? undefined : findBlockType(ctx.catalog, type);
  if (ctx.catalog !== undefined && proto?.kind !== 'iblock') return refuse(`unknown iblock type '${type}'`, `${path}.type`);
  const root = proto?.module === undefined ? ctx.root : withImports(ctx.root, [proto.module]);
  return accept({ ...root, connections: [...connections, { src: args.src, type }] });
}

/** Sets the iblock type (undefined: the default) and config (undefined or empty: none) of one of the root's own connections. */
export function setConnection(
  ctx: EditContext,
  args: { src: string | null; tgt: string | null; type?: string | undefined; config?: ConfigMap | undefined },
): EditResult {
  const own = ctx.root.connections ?? [];
  const i = own.findIndex((c) => (c.src ?? null) === args.src && (c.tgt ?? null) === args.tgt);
  if (i === -1) {
    // Removed and drawn again it is the inherited one again (connect restores it): a remove entry takes the
    // first connection with those ends, which is the root's own (rule book 4.4), so it cannot be replaced here.
    const inherited = ctx.flat.connections.find((c) => c.src === args.src && c.tgt === args.tgt);
    return refuse(
      inherited !== undefined
        ? `an inherited connection's type and config belong to the file that declares it (subsystem '${inherited.from}'); this system can only remove it`
        : `no connection '${args.src ?? '-'}' -> '${args.tgt ?? '-'}'`,
    );
  }
  const c = own[i] as Connection;
  const next: Connection = { ...(c.src !== undefined ? { src: c.src } : {}), ...(c.tgt !== undefined ? { tgt: c.tgt } : {}) };
  if (args.type !== undefined && args.type !== '') next.type = args.type;
  if (args.config !== undefined && Object.keys(args.config).length > 0) next.config = args.config;
  const proto = ctx.catalog === undefined || next.type === undefined ? undefined : findBlockType(ctx.catalog, next.type);
  const root = proto?.module === undefined ? ctx.root : withImports(ctx.root, [proto.module]);
  return accept({ ...root, connections: own.map((x, j) => (j === i ? next : x)) });
}
