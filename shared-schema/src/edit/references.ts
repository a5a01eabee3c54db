// Every block reference a root system makes (configuration names,
// connection ends, `#block` values in configurations, connection configs,
// node configurations and schedule options, chain entries, schedules, remove
// entries), mapped in one walk: renaming a block rewrites them, deleting a
// block or a mount drops them, as the `remove` rule of composition.md 4.4
// takes a removed block's configurations, connections and chain entries along.
import type { JsonValue } from '../canonical.js';
import { parsePortRef } from '../names.js';
import type { ConfigMap, Connection, Remove, System } from '../system.js';

/** The new reference, or null to drop what makes it. */
export type RefMap = (block: string) => string | null;

function mapEnd(end: string | undefined, f: RefMap): string | undefined | null {
  if (end === undefined) return undefined;
  const ref = parsePortRef(end);
  if (ref === undefined) return end;
  const to = f(ref.block);
  if (to === null) return null;
  return ref.port === undefined ? to : `${to}.${ref.port}`;
}

function isDroppedEntry(v: JsonValue, f: RefMap): boolean {
  if (typeof v !== 'object' || Array.isArray(v)) return false;
  const b = v['b'];
  return typeof b === 'string' && b.startsWith('#') && f(b.slice(1)) === null;
}

/** `#block` strings renamed; list elements that are chain entries `{ b = "#dropped" }` left out. */
function mapValue(v: JsonValue, f: RefMap): JsonValue {
  if (typeof v === 'string') {
    if (!v.startsWith('#')) return v;
    const to = f(v.slice(1));
    return to === null ? v : `#${to}`;
  }
  if (Array.isArray(v)) return v.filter((x) => !isDroppedEntry(x, f)).map((x) => mapValue(x, f));
  if (typeof v === 'object') return mapConfig(v, f);
  return v;
}

function mapConfig(c: ConfigMap, f: RefMap): ConfigMap {
  const out: ConfigMap = {};
  for (const [k, v] of Object.entries(c)) out[k] = mapValue(v, f);
  return out;
}

function mapConnection(c: Connection, f: RefMap): Connection | null {
  const src = mapEnd(c.src, f);
  const tgt = mapEnd(c.tgt, f);
  if (src === null || tgt === null) return null;
  const out: Connection = { ...c };
  if (src !== undefined) out.src = src;
  if (tgt !== undefined) out.tgt = tgt;
  if (c.config !== undefined) out.config = mapConfig(c.config, f);
  return out;
}

/** A connection's ends without its type and config, no key for an absent end. */
export function connectionEnds(c: { src?: string | undefined; tgt?: string | undefined }): { src?: string; tgt?: string } {
  return { ...(c.src !== undefined ? { src: c.src } : {}), ...(c.tgt !== undefined ? { tgt: c.tgt } : {}) };
}

/** A remove section without empty lists; undefined when nothing is left (a file stays as small as the user wrote it). */
export function tidyRemove(r: Remove): Remove | undefined {
  const out: Remove = {};
  if (r.blocks !== undefined && r.blocks.length > 0) out.blocks = r.blocks;
  if (r.connections !== undefined && r.connections.length > 0) out.connections = r.connections;
  if (r.configurations !== undefined && r.configurations.length > 0) out.configurations = r.configurations;
  return Object.keys(out).length === 0 ? undefined : out;
}

const present = <T>(x: T | null): x is T => x !== null;

/** The root system with every block reference mapped by `f` (the system's own blocks and mounts are not touched). */
export function mapBlockRefs(system: System, f: RefMap): System {
  const out: System = { ...system };
  if (system.configurations !== undefined) {
    out.configurations = system.configurations.flatMap((c) => {
      const name = f(c.name);
      return name === null ? [] : [{ name, config: mapConfig(c.config, f) }];
    });
  }
  if (system.connections !== undefined) out.connections = system.connections.map((c) => mapConnection(c, f)).filter(present);
  if (system.schedules !== undefined) {
    out.schedules = system.schedules.flatMap((s) => {
      const trig = f(s.trig);
      if (trig === null) return [];
      const next = { ...s, trig };
      if (s.blocks !== undefined) next.blocks = s.blocks.map(f).filter(present);
      if (s.options !== undefined) next.options = mapConfig(s.options, f);
      return [next];
    });
  }
  // `#block` values inside node configurations are references of this system too (rule book section 3).
  if (system.node_configurations !== undefined) {
    out.node_configurations = Object.fromEntries(Object.entries(system.node_configurations).map(([k, n]) => [k, { ...n, config: mapValue(n.config, f) }]));
  }
  if (system.remove !== undefined) {
    const r = system.remove;
    const remove = { ...r };
    if (r.blocks !== undefined) remove.blocks = r.blocks.map(f).filter(present);
    if (r.configurations !== undefined) {
      remove.configurations = r.configurations.flatMap((c) => {
        const name = f(c.name);
        return name === null ? [] : [{ ...c, name }];
      });
    }
    if (r.connections !== undefined) {
      remove.connections = r.connections
        .map((c) => mapConnection(c, f))
        .filter(present)
        .map(connectionEnds);
    }
    out.remove = tidyRemove(remove);
    if (out.remove === undefined) delete out.remove;
  }
  return out;
}

/** The map of a block renamed from `name` to `to`. */
export const renamedBlock =
  (name: string, to: string): RefMap =>
  (b) =>
    b === name ? to : b;

/** The map of a mount renamed from `name` to `to`: every block below it moves along. */
export const renamedMount =
  (name: string, to: string): RefMap =>
  (b) =>
    b.startsWith(`${name}/`) ? `${to}/${b.slice(name.length + 1)}` : b;

const under =
  (block: string): RefMap =>
  (b) =>
    b === block || b.startsWith(`${block}/`) ? null : b;

/** Drops every reference to `block` or to a block below it (a mount path). */
export function dropRefsTo(system: System, block: string): System {
  return mapBlockRefs(system, under(block));
}

/** The first `#` value referring to `block` or below it that dropRefsTo cannot take away (keptRef). */
export function keptRefTo(system: System, block: string): KeptRef | undefined {
  return keptRef(system, under(block));
}

/** A `#block` string still in a root after `f` dropped what it could: where it is, for a refusal. */
export interface KeptRef {
  ref: string;
  /** JSON path of the string in the root: `$.configurations[1].config.target`. */
  path: string;
  /** What holds it: `config 'target' of 't'`. */
  owner: string;
}

function keptIn(v: JsonValue, f: RefMap, path: string): { ref: string; path: string } | undefined {
  if (typeof v === 'string') return v.startsWith('#') && f(v.slice(1)) === null ? { ref: v, path } : undefined;
  if (typeof v !== 'object') return undefined;
  // A chain entry `{ b = "#dropped" }` goes with its list element (mapValue): not a kept reference.
  const entries: [string, JsonValue][] = Array.isArray(v)
    ? v.flatMap((x, i): [string, JsonValue][] => (isDroppedEntry(x, f) ? [] : [[`[${i}]`, x]]))
    : Object.entries(v).map(([k, x]) => [`.${k}`, x]);
  for (const [step, x] of entries) {
    const found = keptIn(x, f, `${path}${step}`);
    if (found !== undefined) return found;
  }
  return undefined;
}

/**
 * The first `#block` string of `system` that `f` drops but mapBlockRefs
 * cannot take away (no chain entry: a value of its own), or undefined. Such
 * a value would make compose() refuse; a command says which one it is.
 */
export function keptRef(system: System, f: RefMap): KeptRef | undefined {
  const places: [JsonValue, string, string][] = [
    ...(system.configurations ?? []).flatMap((c, i) =>
      Object.entries(c.config).map(([k, v]): [JsonValue, string, string] => [v, `$.configurations[${i}].config.${k}`, `config '${k}' of '${c.name}'`]),
    ),
    ...(system.connections ?? []).map((c, i): [JsonValue, string, string] => [
      c.config ?? {},
      `$.connections[${i}].config`,
      `the config of connection '${c.src ?? 'nil'}' -> '${c.tgt ?? 'nil'}'`,
    ]),
    ...Object.entries(system.node_configurations ?? {}).map(([n, c]): [JsonValue, string, string] => [
      c.config,
      `$.node_configurations.${n}.config`,
      `node configuration '${n}'`,
    ]),
    ...(system.schedules ?? []).map((sc, i): [JsonValue, string, string] => [
      sc.options ?? {},
      `$.schedules[${i}].options`,
      `the options of the schedule of '${sc.trig}'`,
    ]),
  ];
  for (const [v, path, owner] of places) {
    const found = keptIn(v, f, path);
    if (found !== undefined) return { ...found, owner };
  }
  return undefined;
}
