// Commands on configuration values of any block at any depth: a value is
// written in the root's `configurations` (for an inherited block that is
// an override, `{ name = "mount/blk", config = {...} }`); clearing the
// root's own value drops it, clearing an inherited one writes a `remove`
// entry. Values are checked against the catalog's config type and lengths.
import type { JsonValue } from '../canonical.js';
import { check } from '../check.js';
import { isAboutConfig } from '../diagnostics.js';
import type { Catalog } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import type { Configuration, System } from '../system.js';
import type { EditContext } from './context.js';
import { tidyRemove } from './references.js';
import { accept, refuse, type EditResult, type Refusal } from './result.js';

/** Sets `key` of `block` in the root: in the entry that sets it already, else the block's first entry, else a new one. */
export function setConfigValue(ctx: EditContext, args: { block: string; key: string; value: JsonValue }): EditResult {
  if (!ctx.flat.blocks.some((b) => b.name === args.block)) return refuse(`no block '${args.block}'`);
  // The root's remove entries act on its own configurations too (rule book 4.4, "including P itself"):
  // a key it removes would take the new value away again, so that key's removal goes.
  const removes = ctx.root.remove?.configurations ?? [];
  const all = removes.findIndex((r) => r.name === args.block && r.keys === undefined);
  if (all !== -1) {
    return refuse(
      `this system removes all configuration of '${args.block}' (so a value set here would be removed too); restore it first`,
      `$.remove.configurations[${all}]`,
    );
  }
  const list = ctx.root.configurations ?? [];
  let at = list.findIndex((c) => c.name === args.block && args.key in c.config);
  if (at === -1) at = list.findIndex((c) => c.name === args.block);
  const next: Configuration[] =
    at === -1
      ? [...list, { name: args.block, config: { [args.key]: args.value } }]
      : list.map((c, i) => (i === at ? { name: c.name, config: { ...c.config, [args.key]: args.value } } : c));
  const out: System = { ...ctx.root, configurations: next };
  if (removes.some((r) => r.name === args.block && r.keys?.includes(args.key) === true)) {
    const kept = removes.flatMap((r) => {
      if (r.name !== args.block || r.keys === undefined) return [r];
      const keys = r.keys.filter((k) => k !== args.key);
      return keys.length === 0 ? [] : [{ ...r, keys }];
    });
    out.remove = tidyRemove({ ...ctx.root.remove, configurations: kept });
    if (out.remove === undefined) delete out.remove;
  }
  return accept(out);
}

/** Clears `key` of `block`: the root's own value is dropped (an inherited one shows again); an inherited value gets a remove entry. */
export function clearConfigValue(ctx: EditContext, args: { block: string; key: string }): EditResult {
  const list = ctx.root.configurations ?? [];
  if (list.some((c) => c.name === args.block && args.key in c.config)) {
    const next = list
      .map((c) =>
        c.name === args.block && args.key in c.config
          ? { name: c.name, config: Object.fromEntries(Object.entries(c.config).filter(([k]) => k !== args.key)) }
          : c,
      )
      .filter((c) => c.name !== args.block || Object.keys(c.config).length > 0);
    const out: System = { ...ctx.root, configurations: next };
    return accept(out);
  }
  const flat = ctx.flat.configurations.find((c) => c.name === args.block);
  if (flat === undefined || !(args.key in flat.config)) return refuse(`config '${args.key}' of '${args.block}' is not set`);
  // A computed value is written by no configuration: a remove entry cannot take it (removal comes before schedules, rule book 4.4, 4.7).
  const from = flat.from[args.key];
  const computed = (ctx.schedules ?? []).find((s) => s.trig === args.block && s.from === from && args.key in s.chains);
  if (computed !== undefined) {
    return refuse(
      computed.from === ''
        ? `${args.key} of '${args.block}' is computed by this system's schedule (${computed.plugin}); clear the schedule to write it by hand`
        : `${args.key} of '${args.block}' is computed by the schedule of subsystem '${computed.from}'; a value set here overrides it`,
    );
  }
  const removes = ctx.root.remove?.configurations ?? [];
  const j = removes.findIndex((r) => r.name === args.block && r.keys !== undefined);
  const configurations =
    j === -1 ? [...removes, { name: args.block, keys: [args.key] }] : removes.map((r, i) => (i === j ? { ...r, keys: [...(r.keys ?? []), args.key] } : r));
  return accept({ ...ctx.root, remove: tidyRemove({ ...ctx.root.remove, configurations }) });
}

/**
 * The catalog's objection to the value of `key` of `block` in `flat`
 * (type, lengths, min/max, unknown key), or undefined. Only that value is
 * looked at: a block's other problems (a required config not set yet) are
 * not a reason to refuse this one.
 */
export function configValueProblem(flat: FlatModel, catalog: Catalog, block: string, key: string, path: string): Refusal | undefined {
  const b = flat.blocks.find((x) => x.name === block);
  const conf = flat.configurations.find((c) => c.name === block);
  if (b === undefined || conf === undefined || !(key in conf.config)) return undefined;
  const one: FlatModel = { ...flat, blocks: [b], configurations: [conf], connections: [] };
  const found = check(one, catalog).find((d) => (d.code === 'config-value' || d.code === 'unknown-config') && isAboutConfig(d, block, key));
  return found === undefined ? undefined : { reason: found.message, path };
}

/**
 * The catalog's first objection to any config value of `block` in `flat`
 * (type, lengths, declared constraints; an unset config's default is held
 * to its constraints too), with the key it is about; undefined when none.
 * Required configs not yet set are not an objection.
 */
export function blockValueProblem(flat: FlatModel, catalog: Catalog, block: string): { reason: string; key: string } | undefined {
  const b = flat.blocks.find((x) => x.name === block);
  if (b === undefined) return undefined;
  const conf = flat.configurations.find((c) => c.name === block);
  const one: FlatModel = { ...flat, blocks: [b], configurations: conf === undefined ? [] : [conf], connections: [] };
  for (const d of check(one, catalog)) {
    const key = d.subject?.key;
    if ((d.code === 'config-value' || d.code === 'unknown-config') && d.subject?.block === block && key !== undefined) return { reason: d.message, key };
  }
  return undefined;
}

/** The JSON path of `key` of `block` in the root's configurations (where the value was written). */
export function configPath(root: System, block: string, key: string): string {
  const i = (root.configurations ?? []).findIndex((c) => c.name === block && key in c.config);
  return i === -1 ? '$.configurations' : `$.configurations[${i}].config.${key}`;
}
