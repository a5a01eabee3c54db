// A trig block's chains (`chain0` ...: the blocks it steps, in order) and
// the `schedules` entry that computes chain0 from the dataflow instead.
// The list helpers are pure; setChain writes the whole list as the trig's
// configuration value (an override for an inherited trig).
import type { JsonValue } from '../canonical.js';
import { findBlockType, hasAttr } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import type { ConfigMap, Schedule, System } from '../system.js';
import { setConfigValue } from './configs.js';
import type { EditContext } from './context.js';
import { accept, refuse, type EditResult } from './result.js';

/** One chain entry as the editor shows it: the stepped block's full name, num_steps and every. */
export interface ChainItem {
  block: string;
  num_steps: number;
  every?: number | undefined;
}

/** The chain `chain` of `trig` in the flat model (entries it cannot read are left out). */
export function chainOf(flat: FlatModel, trig: string, chain = 'chain0'): ChainItem[] {
  const v = flat.configurations.find((c) => c.name === trig)?.config[chain];
  if (!Array.isArray(v)) return [];
  return v.flatMap((e) => {
    if (typeof e !== 'object' || Array.isArray(e) || typeof e['b'] !== 'string' || !e['b'].startsWith('#')) return [];
    const steps = e['num_steps'];
    const every = e['every'];
    return [{ block: e['b'].slice(1), num_steps: typeof steps === 'number' ? steps : 1, ...(typeof every === 'number' ? { every } : {}) }];
  });
}

/** The config value of a chain: `{ b = "#blk", num_steps = N [, every = M] }` entries. */
export function chainValue(items: readonly ChainItem[]): JsonValue {
  return items.map((i) => ({ b: `#${i.block}`, num_steps: i.num_steps, ...(i.every !== undefined ? { every: i.every } : {}) }));
}

export function chainAdd(items: readonly ChainItem[], block: string, at = items.length): ChainItem[] {
  return [...items.slice(0, at), { block, num_steps: 1 }, ...items.slice(at)];
}

/** Moves the entry at `from` to index `to` (clamped to the list). */
export function chainMove(items: readonly ChainItem[], from: number, to: number): ChainItem[] {
  const item = items[from];
  if (item === undefined) return [...items];
  const rest = items.filter((_, i) => i !== from);
  const at = Math.max(0, Math.min(rest.length, to));
  return [...rest.slice(0, at), item, ...rest.slice(at)];
}

export function chainRemove(items: readonly ChainItem[], at: number): ChainItem[] {
  return items.filter((_, i) => i !== at);
}

/** The entry at `at` with num_steps / every changed (every 0 or absent: every cycle). */
export function chainUpdate(items: readonly ChainItem[], at: number, change: { num_steps?: number; every?: number | undefined }): ChainItem[] {
  return items.map((it, i) => (i === at ? { ...it, ...change } : it));
}

/** Whether `name` is a trigger block (the catalog's TRIGGER attribute, else the standard trig types). */
/** The blocks of a flat model by name, made once per model (a flat model is never changed once composed). */
const blocksByName = new WeakMap<FlatModel, Map<string, FlatModel['blocks'][number]>>();

export function isTrig(ctx: Pick<EditContext, 'flat' | 'catalog'>, name: string): boolean {
  let byName = blocksByName.get(ctx.flat);
  if (byName === undefined) blocksByName.set(ctx.flat, (byName = new Map(ctx.flat.blocks.map((x) => [x.name, x]))));
  const b = byName.get(name);
  if (b === undefined) return false;
  const proto = ctx.catalog === undefined ? undefined : findBlockType(ctx.catalog, b.type);
  return proto !== undefined ? hasAttr(proto, 'trigger') : b.type === 'ubx/trig' || b.type === 'ubx/ptrig';
}

/** Writes a trig's chain; refused for a trig whose chain0 the root computes by a schedule, or for an entry naming no block. */
export function setChain(ctx: EditContext, args: { trig: string; chain?: string | undefined; items: readonly ChainItem[] }): EditResult {
  const chain = args.chain ?? 'chain0';
  if (!isTrig(ctx, args.trig)) return refuse(`'${args.trig}' is not a trigger block`);
  const s = (ctx.root.schedules ?? []).findIndex((x) => x.trig === args.trig);
  if (s !== -1 && chain === 'chain0')
    return refuse(`chain0 of '${args.trig}' is computed by a schedule; clear the schedule to write it by hand`, `$.schedules[${s}]`);
  const missing = args.items.findIndex((i) => !ctx.flat.blocks.some((b) => b.name === i.block));
  if (missing !== -1) return refuse(`chain entry ${missing + 1}: no block '${args.items[missing]?.block ?? ''}'`);
  return setConfigValue(ctx, { block: args.trig, key: chain, value: chainValue(args.items) });
}

/** What a `schedules` entry of the root says, as a setSchedule command gives it (`blocks`, `options` absent: not written). */
export interface ScheduleArgs {
  trig: string;
  plugin?: string | undefined;
  blocks?: readonly string[] | undefined;
  options?: ConfigMap | undefined;
}

/**
 * Sets (or replaces, whole) the root's schedule of `trig`: a plugin
 * (default `dataflow`) over every block of its level, or over `blocks`, with
 * the plugin's `options`. Refused for a block that is no trigger, a plugin
 * without a name, a listed block that is none of the flat model's or is
 * listed twice, and options that are no table of named values; each at the
 * JSON path of the entry as it would be written.
 */
export function setSchedule(ctx: EditContext, args: ScheduleArgs): EditResult {
  if (!isTrig(ctx, args.trig)) return refuse(`'${args.trig}' is not a trigger block`);
  const list = ctx.root.schedules ?? [];
  const at = list.findIndex((x) => x.trig === args.trig);
  const path = `$.schedules[${at === -1 ? list.length : at}]`;
  const plugin = args.plugin ?? 'dataflow';
  if (plugin.trim() === '') return refuse('a schedule needs a plugin: its name (dataflow is built in)', `${path}.plugin`);
  const blocks = args.blocks ?? [];
  for (const [i, b] of blocks.entries()) {
    if (!ctx.flat.blocks.some((x) => x.name === b)) return refuse(`schedule of '${args.trig}': no block '${b}'`, `${path}.blocks[${i}]`);
    if (blocks.indexOf(b) !== i) return refuse(`schedule of '${args.trig}': '${b}' is listed twice`, `${path}.blocks[${i}]`);
  }
  if (args.options !== undefined && (typeof args.options !== 'object' || args.options === null || Array.isArray(args.options))) {
    return refuse('the options of a schedule are a table of named values, e.g. { chain = 0 }', `${path}.options`);
  }
  const entry: Schedule = {
    trig: args.trig,
    plugin,
    ...(args.blocks !== undefined ? { blocks: [...args.blocks] } : {}),
    ...(args.options !== undefined && Object.keys(args.options).length > 0 ? { options: args.options } : {}),
  };
  const schedules = at === -1 ? [...list, entry] : list.map((x, i) => (i === at ? entry : x));
  // A chain0 the root wrote by hand would clash with the computed one (the first wins, with a warning): it goes.
  const configurations = (ctx.root.configurations ?? [])
    .map((c) =>
      c.name === args.trig && 'chain0' in c.config ? { name: c.name, config: Object.fromEntries(Object.entries(c.config).filter(([k]) => k !== 'chain0')) } : c,
    )
    .filter((c) => Object.keys(c.config).length > 0);
  return accept({ ...ctx.root, schedules, configurations });
}

/** The root's own schedule of `trig`, if it has one. */
export function scheduleOf(root: System, trig: string): Schedule | undefined {
  return (root.schedules ?? []).find((x) => x.trig === trig);
}

export function clearSchedule(ctx: EditContext, args: { trig: string }): EditResult {
  const list = ctx.root.schedules ?? [];
  if (!list.some((x) => x.trig === args.trig)) return refuse(`no schedule of '${args.trig}' in this system`);
  const rest = list.filter((x) => x.trig !== args.trig);
  const out: System = { ...ctx.root, schedules: rest };
  if (rest.length === 0) delete out.schedules;
  return accept(out);
}
