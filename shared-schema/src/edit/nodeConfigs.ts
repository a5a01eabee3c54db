// Node configurations (composition.md 4.6): named values of a type,
// global, the one declared closest to the root wins; a config value
// `"&name"` (the whole value of a key) uses one. Commands add, change and
// remove the root's own ones (changing an inherited one writes an override
// of the same name in the root) and set a block's value to `&name`; the
// catalog checks the type where a node configuration is used.
import { check, configFor, shapingConfig } from '../check.js';
import { findBlockType, type Catalog } from '../catalog.js';
import { isAboutConfig } from '../diagnostics.js';
import type { JsonValue } from '../canonical.js';
import type { FlatModel } from '../flat.js';
import { isValidName } from '../names.js';
import type { NodeConfiguration, System } from '../system.js';
import { setConfigValue } from './configs.js';
import type { EditContext } from './context.js';
import { accept, refuse, type EditResult, type Refusal } from './result.js';

const pathOf = (name: string): string => `$.node_configurations.${name}`;

function withNodeConfig(root: System, name: string, n: NodeConfiguration): System {
  return { ...root, node_configurations: { ...root.node_configurations, [name]: n } };
}

/** Why `type` cannot be a node configuration's type (a catalog that does not list it), or undefined. */
function typeProblem(catalog: Catalog | undefined, type: string, path: string): EditResult | undefined {
  if (type === '') return refuse('a node configuration needs a type', path);
  if (catalog !== undefined && !catalog.types.some((t) => t.name === type)) return refuse(`unknown type '${type}'`, path);
  return undefined;
}

/** Adds a node configuration to the root (one of a subsystem with the same name is then overridden: the root's wins). */
export function addNodeConfig(ctx: EditContext, args: { name: string; type: string; config: JsonValue }): EditResult {
  const path = pathOf(args.name);
  if (!isValidName(args.name)) return refuse(`invalid name '${args.name}' (expected [A-Za-z_][A-Za-z0-9_-]*)`, path);
  if (ctx.root.node_configurations?.[args.name] !== undefined) return refuse(`this system has a node configuration '${args.name}' already`, path);
  const bad = typeProblem(ctx.catalog, args.type, `${path}.type`);
  if (bad !== undefined) return bad;
  return accept(withNodeConfig(ctx.root, args.name, { type: args.type, config: args.config }));
}

/** Changes the type and/or value of a node configuration: the root's own one, or an inherited one by an override in the root. */
export function setNodeConfig(ctx: EditContext, args: { name: string; type?: string | undefined; config?: JsonValue | undefined }): EditResult {
  const now = ctx.root.node_configurations?.[args.name] ?? ctx.flat.node_configurations[args.name];
  if (now === undefined) return refuse(`no node configuration '${args.name}'`, pathOf(args.name));
  const type = args.type ?? now.type;
  const bad = typeProblem(ctx.catalog, type, `${pathOf(args.name)}.type`);
  if (bad !== undefined) return bad;
  return accept(withNodeConfig(ctx.root, args.name, { type, config: args.config ?? now.config }));
}

/** Removes one of the root's own node configurations (one of a subsystem with the same name, if any, holds then). */
export function removeNodeConfig(ctx: EditContext, args: { name: string }): EditResult {
  const own = ctx.root.node_configurations ?? {};
  if (own[args.name] === undefined) {
    const from = ctx.flat.node_configurations[args.name]?.from;
    return refuse(
      from === undefined
        ? `no node configuration '${args.name}'`
        : `node configuration '${args.name}' is declared in subsystem '${from}': it is changed by overriding it here`,
      pathOf(args.name),
    );
  }
  const rest = Object.fromEntries(Object.entries(own).filter(([k]) => k !== args.name));
  const out: System = { ...ctx.root, node_configurations: rest };
  if (Object.keys(rest).length === 0) delete out.node_configurations;
  return accept(out);
}

/** Sets `key` of `block` to `"&name"`: the node configuration must exist (its type is checked by the catalog, as any value). */
export function useNodeConfig(ctx: EditContext, args: { block: string; key: string; name: string }): EditResult {
  if (ctx.flat.node_configurations[args.name] === undefined) return refuse(`no node configuration '${args.name}'`, pathOf(args.name));
  return setConfigValue(ctx, { block: args.block, key: args.key, value: `&${args.name}` });
}

/** The type a value of `key` of `block` has by the catalog (its `type_config` value, else the declared type), or undefined. */
export function configType(flat: FlatModel, catalog: Catalog | undefined, block: string, key: string): string | undefined {
  const b = flat.blocks.find((x) => x.name === block);
  const proto = catalog === undefined || b === undefined ? undefined : findBlockType(catalog, b.type);
  if (proto === undefined) return undefined;
  // as the shapes read it: a type_config (or count_config) set to `&name` counts by its value
  const config = shapingConfig(flat, proto, flat.configurations.find((c) => c.name === block)?.config ?? {}).config;
  const c = configFor(proto, key, config);
  if (c === undefined) return undefined;
  const named = c.type_config === undefined ? undefined : config[c.type_config];
  return typeof named === 'string' && named !== '' ? named : (c.type ?? undefined);
}

/** The node configurations `key` of `block` can use: those of its type (every one when the type is not known), by name. */
export function nodeConfigChoices(flat: FlatModel, catalog: Catalog | undefined, block: string, key: string): string[] {
  const type = configType(flat, catalog, block, key);
  return Object.keys(flat.node_configurations)
    .filter((n) => type === undefined || flat.node_configurations[n]?.type === type)
    .sort();
}

/**
 * The catalog's objection to a use of node configuration `name` in `flat`
 * (a block value `"&name"` whose type differs, or whose value the type
 * refuses; or, where it is a length or type config, a connection whose
 * other end then has another shape), said as the reason, or undefined.
 */
export function nodeConfigUseProblem(flat: FlatModel, catalog: Catalog, name: string, path: string): Refusal | undefined {
  const users = flat.configurations.filter((c) => Object.values(c.config).includes(`&${name}`));
  if (users.length === 0) return undefined;
  const names = new Set(users.map((c) => c.name));
  const one: FlatModel = { ...flat, blocks: flat.blocks.filter((b) => names.has(b.name)), configurations: users, connections: [] };
  const found = check(one, catalog).find(
    (d) => d.code === 'config-value' && users.some((c) => Object.entries(c.config).some(([k, v]) => v === `&${name}` && isAboutConfig(d, c.name, k))),
  );
  if (found !== undefined) return { reason: found.message, path };
  return shapedConnectionProblem(flat, catalog, name, users, path);
}

/** A connection at a port shaped by node configuration `name` (its users' length or type config) whose ends then disagree, as the reason, or undefined. */
function shapedConnectionProblem(flat: FlatModel, catalog: Catalog, name: string, users: FlatModel['configurations'], path: string): Refusal | undefined {
  const ports = new Set<string>();
  for (const u of users) {
    const b = flat.blocks.find((x) => x.name === u.name);
    const proto = b === undefined ? undefined : findBlockType(catalog, b.type);
    const keys = new Set(Object.keys(u.config).filter((k) => u.config[k] === `&${name}`));
    for (const p of proto?.ports ?? []) {
      if ((p.len_config !== undefined && keys.has(p.len_config)) || (p.type_config !== undefined && keys.has(p.type_config))) ports.add(`${u.name}.${p.name}`);
    }
  }
  const shaped = flat.connections.filter((k) => (k.src !== null && ports.has(k.src)) || (k.tgt !== null && ports.has(k.tgt)));
  if (shaped.length === 0) return undefined;
  const found = check({ ...flat, connections: shaped }, catalog).find((d) => d.code === 'port-mismatch');
  return found === undefined
    ? undefined
    : { reason: `the change would break a connection: ${found.message} (to change both ends, delete the connection, change them, connect again)`, path };
}
