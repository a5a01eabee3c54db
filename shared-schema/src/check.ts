// Catalog checks of a flat model (rule book section 9, the runtime's
// bd.check): block types, imports, config names and values, required
// configs, port names, directions, types and lengths, iblock types and
// configs, active blocks in subsystems (and, checked as composable, at the
// top level), trigger chains (chains.ts).
import { checkChains } from './chains.js';
import { compareBytes, type JsonValue } from './canonical.js';
import { findBlockType, hasAttr, type Catalog, type CatalogBlock, type CatalogConfig, type CatalogPort, type CatalogType } from './catalog.js';
import { checksDefault, constraintProblem } from './constraints.js';
import { connectionSubject, diagnostic, type Diagnostic, type DiagnosticCode, type Subject, type Where } from './diagnostics.js';
import type { FlatModel, FlatNodeConfiguration } from './flat.js';
import type { ConfigMap } from './system.js';
import { parsePortRef } from './names.js';

export interface CheckOptions {
  werror?: boolean | undefined;
  /**
   * Whether the input file a file config names (its value as compose()
   * resolved it, rule book 4.9) can be read: the runtime's -validate opens
   * it, the editor asks the served tree. Without, such files are not checked.
   */
  readable?: ((path: string) => boolean) | undefined;
  /** The model is a subsystem-to-be (`-check composable`): its active blocks are reported. */
  composable?: boolean | undefined;
  /** Only the connection checks (what a value change can break under a connection: the editor's refusal of it). */
  connectionsOnly?: boolean | undefined;
  /** Positions of flat elements (compose() gives them); without, messages carry none. */
  positions?:
    | {
        block(name: string): Where | undefined;
        configuration(name: string, key: string): Where | undefined;
        connection(src: string | null, tgt: string | null): Where | undefined;
      }
    | undefined;
}

/** A `type_config` value counts as set only when it is a non-empty string. */
function setString(config: ConfigMap, name: string | undefined): string | undefined {
  if (name === undefined) return undefined;
  const v = config[name];
  return typeof v === 'string' && v !== '' ? v : undefined;
}

function setInt(config: ConfigMap, name: string | undefined): number | undefined {
  if (name === undefined) return undefined;
  const v = config[name];
  if (typeof v === 'number') return v;
  if (Array.isArray(v) && v.length === 1 && typeof v[0] === 'number') return v[0];
  return undefined;
}

/** The catalog config behind a config key (count_config stems expand to NAME0..NAME(n-1)). */
export function configFor(proto: CatalogBlock, key: string, config: ConfigMap): CatalogConfig | undefined {
  for (const c of proto.configs) {
    if (c.count_config === undefined) {
      if (c.name === key) return c;
      continue;
    }
    const m = key.startsWith(c.name) ? /^(0|[1-9][0-9]*)$/.exec(key.slice(c.name.length)) : null;
    if (m !== null && Number(m[1]) < (setInt(config, c.count_config) ?? 1)) return c;
  }
  return undefined;
}

/** A configuration as the shapes of its block read it (shapingConfig). */
export interface ShapingConfig {
  config: ConfigMap;
  /** The keys whose `"&N"` does not resolve: dropped from `config`; what they shape is not checked. */
  unresolved: ReadonlySet<string>;
}

const NONE: ReadonlySet<string> = new Set();

/**
 * A block's or iblock's configuration as its shapes read it: a plain
 * config's `"&N"` value replaced by node configuration N's config when N
 * exists with the config's type (what the launcher sets). A key whose
 * `"&N"` does not resolve is dropped and listed in `unresolved` (its
 * error is given at the key itself, or by compose() for an unknown N).
 * `config` itself when it holds no `"&N"` value; values are still checked
 * from the original configuration.
 */
export function shapingConfig(flat: FlatModel, proto: CatalogBlock, config: ConfigMap): ShapingConfig {
  let out: Record<string, JsonValue> | undefined;
  let unresolved: Set<string> | undefined;
  for (const [k, v] of Object.entries(config)) {
    if (typeof v !== 'string' || !v.startsWith('&')) continue;
    const c = proto.configs.find((x) => x.name === k && x.count_config === undefined);
    if (c === undefined || typeof c.type !== 'string' || c.type_config !== undefined) continue;
    out ??= { ...config };
    const n = flat.node_configurations[v.slice(1)] as FlatNodeConfiguration | undefined;
    if (n !== undefined && n.type === c.type) {
      out[k] = n.config;
    } else {
      delete out[k];
      (unresolved ??= new Set()).add(k);
    }
  }
  return { config: out ?? config, unresolved: unresolved ?? NONE };
}

/** The plain (not counted) config `name` of a block type. */
function plainConfig(proto: CatalogBlock, name: string): CatalogConfig | undefined {
  return proto.configs.find((c) => c.name === name && c.count_config === undefined);
}

interface PortShape {
  type: string | null;
  len: number;
}

/** A port's effective shape in one direction, or undefined when the port does not exist (docs/catalog.md). */
function shapeOf(port: CatalogPort, dir: 'in' | 'out', config: ConfigMap): PortShape | 'no-port' | 'wrong-direction' {
  const typeSet = setString(config, port.type_config);
  const lenSet = setInt(config, port.len_config);
  if (port.dynamic === true && (port.type_config !== undefined ? typeSet === undefined : lenSet === undefined)) return 'no-port';
  const decl = port[dir];
  const other = port[dir === 'in' ? 'out' : 'in'];
  const declType = (decl ?? other)?.type ?? null;
  if (declType === null && typeSet === undefined) return 'no-port';
  if (decl === undefined) return 'wrong-direction';
  return { type: typeSet ?? decl.type ?? null, len: lenSet ?? decl.len ?? 1 };
}

const luaType = (v: JsonValue): string => (typeof v === 'object' ? 'table' : typeof v);
const utf8Length = (s: string): number => new TextEncoder().encode(s).length;
const isList = (v: JsonValue): v is JsonValue[] => Array.isArray(v) || (typeof v === 'object' && Object.keys(v).length === 0);
const at = (path: string, problem: string): string => (path === '' ? problem : `at ${path}: ${problem}`);

class ValueChecker {
  private readonly types: Map<string, CatalogType>;
  constructor(catalog: Catalog) {
    this.types = new Map(catalog.types.map((t) => [t.name, t]));
  }

  hasType(name: string): boolean {
    return this.types.has(name);
  }

  /** The problem of `v` as a value of `type` with `max` (0 unbounded) and `min` elements, or undefined. */
  value(v: JsonValue, type: string, min: number, max: number, path: string): string | undefined {
    const t = this.types.get(type);
    if (t === undefined) return undefined;
    if (type === 'char') {
      if (typeof v !== 'string') return at(path, `expected a string, got ${luaType(v)}`);
      const n = utf8Length(v) + 1;
      if (max > 0 && n > max) return at(path, `at most ${max} values, got ${n}`);
      return undefined;
    }
    const items = isList(v) ? (Array.isArray(v) ? v : []) : [v];
    const n = items.length;
    if (max > 0 && n > max) return at(path, `at most ${max} values, got ${n}`);
    if (n > 0 && n < min) return at(path, `at least ${min} values, got ${n}`);
    for (const [i, x] of items.entries()) {
      const p = isList(v) ? `${path}[${i + 1}]` : path;
      const problem = this.element(x, t, p);
      if (problem !== undefined) return problem;
    }
    return undefined;
  }

  private element(v: JsonValue, t: CatalogType, path: string): string | undefined {
    const name = t.name;
    if (name.endsWith('*')) {
      if (typeof v === 'string' && v.startsWith('#')) return undefined;
      return at(path, `expected a block reference "#name", got ${typeof v === 'string' ? `'${v}'` : luaType(v)}`);
    }
    if (t.kind === 'struct') {
      if (typeof v !== 'object' || (Array.isArray(v) && v.length > 0)) return at(path, `expected a table of the fields of ${name}, got ${luaType(v)}`);
      const fields = t.fields ?? [];
      const hasPointer = fields.some((f) => f.type.endsWith('*'));
      const obj = Array.isArray(v) ? {} : v;
      for (const k of Object.keys(obj).sort(compareBytes)) {
        const fp = path === '' ? k : `${path}.${k}`;
        const f = fields.find((x) => x.name === k);
        if (f === undefined) {
          if (k === 'measure' && hasPointer) continue;
          return at(fp, `${name} has no field '${k}'`);
        }
        const fv = obj[k] as JsonValue;
        const len = f.len ?? 1;
        if (f.type === 'char') {
          if (typeof fv !== 'string') return at(fp, `expected a string, got ${luaType(fv)}`);
          if (utf8Length(fv) + 1 > len) return at(fp, `string longer than ${len - 1} characters`);
          continue;
        }
        const problem = this.value(fv, f.type, 0, len, fp);
        if (problem !== undefined) return problem;
      }
      return undefined;
    }
    if (name === 'bool') {
      if (typeof v === 'boolean' || v === 0 || v === 1) return undefined;
      return at(path, `expected a boolean, got ${luaType(v)}`);
    }
    if (typeof v !== 'number') return at(path, `expected a number (${name}), got ${luaType(v)}`);
    if (name === 'float' || name === 'double') return undefined;
    if (!Number.isInteger(v)) return at(path, `integer expected, got ${String(v)}`);
    const bits = 8 * (t.size ?? 8);
    const unsigned = name.startsWith('unsigned') || name.startsWith('uint') || name === 'size_t';
    const lo = unsigned ? 0 : -(2 ** (bits - 1));
    const hi = unsigned ? 2 ** bits - 1 : 2 ** (bits - 1) - 1;
    if (v < lo || v > hi) return at(path, `value ${String(v)} out of range for ${name}`);
    return undefined;
  }
}

/**
 * The warning of an active block in a composition: in a subsystem always,
 * at the top level when the model is checked as composable.
 */
export function activeBlockWarning(b: { name: string; type: string; from: string }): { code: DiagnosticCode; message: string } {
  if (b.from !== '') {
    return {
      code: 'active-in-subsystem',
      message: `block '${b.name}' (${b.type}) is active but declared in subsystem '${b.from}'; active blocks belong to deploy-time files`,
    };
  }
  return {
    code: 'active-in-composable',
    message: `block '${b.name}' (${b.type}) is active but declared in the composition; bind it at deploy time instead, so that the system stays composable`,
  };
}

/**
 * The catalog checks of rule book section 9 on a flat model, all of them,
 * in its order: blocks (type, module import, config keys, required
 * configs), then connections, then composability, then trigger chains.
 * Never throws.
 */
export function check(flat: FlatModel, catalog: Catalog, options: CheckOptions = {}): Diagnostic[] {
  const out: Diagnostic[] = [];
  const pos = options.positions;
  // Positions are looked up only for a diagnostic (a search of the file's text each): most elements have none.
  const add = (code: DiagnosticCode, where: Where | undefined | (() => Where | undefined), message: string, subject: Subject): void => {
    const d = diagnostic(code, '', message, (typeof where === 'function' ? where() : where) ?? {}, subject);
    if (options.werror === true) d.severity = 'error';
    out.push(d);
  };
  const values = new ValueChecker(catalog);
  const configs = new Map(flat.configurations.map((c) => [c.name, c.config]));
  const types = new Map(flat.blocks.map((b) => [b.name, b.type]));
  /** Each block's configuration as its shapes read it (shapingConfig). */
  const shapes = new Map<string, ShapingConfig>();
  for (const b of flat.blocks) {
    const proto = findBlockType(catalog, b.type);
    const config = configs.get(b.name);
    if (proto !== undefined && config !== undefined) shapes.set(b.name, shapingConfig(flat, proto, config));
  }
  const imports = new Set(flat.imports);

  /** The problem of one config value, `"&N"` resolved through the node configurations. */
  const configProblem = (
    proto: CatalogBlock,
    c: CatalogConfig,
    v: JsonValue,
    config: ConfigMap,
    unresolved: ReadonlySet<string> = NONE,
  ): string | undefined => {
    const named = setString(config, c.type_config);
    if (c.type_config !== undefined && named !== undefined && !values.hasType(named)) return `unknown type '${named}' (from '${c.type_config}')`;
    const type = named ?? c.type ?? undefined;
    if (type === undefined || type === null) return undefined;
    let value = v;
    if (typeof v === 'string' && v.startsWith('&')) {
      const n = flat.node_configurations[v.slice(1)] as FlatNodeConfiguration | undefined;
      if (n === undefined) return undefined;
      if (n.type !== type) return `node configuration '${v}' is of type '${n.type}', expected '${type}'`;
      value = n.config;
    }
    const max = setInt(config, c.len_config) ?? c.max ?? 0;
    return values.value(value, type, c.min ?? 0, max, '') ?? constraintProblem(c, value, type, (name) => plainConfig(proto, name), config, unresolved);
  };

  for (const b of options.connectionsOnly === true ? [] : flat.blocks) {
    const proto = findBlockType(catalog, b.type);
    const bwhere = (): Where | undefined => pos?.block(b.name);
    if (proto === undefined) {
      add('unknown-block-type', bwhere, `block '${b.name}': unknown block type '${b.type}'`, { block: b.name });
      continue;
    }
    const head = `block '${b.name}' (${b.type})`;
    if (proto.module !== undefined && proto.module !== '' && !imports.has(proto.module)) {
      add('module-not-imported', bwhere, `${head}: module '${proto.module}' is not imported`, { block: b.name });
    }
    const config = configs.get(b.name) ?? {};
    const { config: shaping, unresolved } = shapes.get(b.name) ?? { config: {}, unresolved: NONE };
    for (const key of Object.keys(config).sort(compareBytes)) {
      const cwhere = (): Where | undefined => pos?.configuration(b.name, key);
      const subject = { block: b.name, key };
      const c = configFor(proto, key, shaping);
      if (c === undefined) {
        add('unknown-config', cwhere, `${head}: unknown config '${key}'`, subject);
        continue;
      }
      // Its type is a node configuration that does not resolve, reported there.
      if (c.type_config !== undefined && unresolved.has(c.type_config)) continue;
      if (c.type_config !== undefined && setString(shaping, c.type_config) === undefined) {
        add('config-value', cwhere, `${head}: config '${key}' needs '${c.type_config}' to be set`, subject);
        continue;
      }
      const value = config[key] as JsonValue;
      const problem = configProblem(proto, c, value, shaping, unresolved);
      if (problem !== undefined) add('config-value', cwhere, `${head}: config '${key}': ${problem}`, subject);
      else if (
        c.file === true &&
        options.readable !== undefined &&
        typeof value === 'string' &&
        value !== '' &&
        !value.startsWith('&') &&
        !options.readable(value)
      ) {
        add('config-file', cwhere, `${head}: config '${key}': cannot read file '${value}'`, subject);
      }
    }
    const byName = [...proto.configs].sort((x, y) => compareBytes(x.name, y.name));
    for (const c of byName) {
      if ((c.min ?? 0) >= 1 && c.type_config === undefined && c.count_config === undefined && config[c.name] === undefined) {
        add('required-config', bwhere, `${head}: required config '${c.name}' is not set`, { block: b.name, key: c.name });
      }
    }
    // An unset config with a default is held to its checks as that default (as init holds it).
    for (const c of byName) {
      if (c.count_config !== undefined || config[c.name] !== undefined || !checksDefault(c)) continue;
      const problem = constraintProblem(c, undefined, c.type, (name) => plainConfig(proto, name), shaping, unresolved);
      if (problem !== undefined) add('config-value', bwhere, `${head}: config '${c.name}': ${problem}`, { block: b.name, key: c.name });
    }
  }

  for (const k of flat.connections) {
    const where = (): Where | undefined => pos?.connection(k.src, k.tgt);
    const head = `connection '${k.src ?? 'nil'}' -> '${k.tgt ?? 'nil'}': `;
    const problem = connectionProblem(k, flat, catalog, types, shapes, configProblem);
    if (problem !== undefined)
      add(problem.code, where, head + problem.message, connectionSubject(k.src, k.tgt, problem.key === undefined ? {} : { key: problem.key }));
  }

  if (options.connectionsOnly === true) return out;
  for (const b of flat.blocks) {
    const proto = findBlockType(catalog, b.type);
    if (proto !== undefined && hasAttr(proto, 'active') && (b.from !== '' || options.composable === true)) {
      const w = activeBlockWarning(b);
      add(w.code, pos?.block(b.name), w.message, { block: b.name });
    }
  }
  checkChains({
    flat,
    catalog,
    configs,
    shaping: (name) => shapes.get(name)?.config,
    configFor,
    block: (name) => pos?.block(name),
    configuration: (name, key) => pos?.configuration(name, key),
    add,
  });
  return out;
}

function connectionProblem(
  k: FlatModel['connections'][number],
  flat: FlatModel,
  catalog: Catalog,
  types: Map<string, string>,
  shaped: Map<string, ShapingConfig>,
  configProblem: (proto: CatalogBlock, c: CatalogConfig, v: JsonValue, config: ConfigMap) => string | undefined,
): { code: DiagnosticCode; message: string; key?: string } | undefined {
  const shapes: { end: string; shape: PortShape }[] = [];
  for (const [end, dir] of [
    [k.src, 'out'],
    [k.tgt, 'in'],
  ] as const) {
    if (end === null) continue;
    const ref = parsePortRef(end);
    if (ref === undefined) continue;
    const type = types.get(ref.block);
    const proto = type === undefined ? undefined : findBlockType(catalog, type);
    if (proto === undefined || type === undefined) continue;
    const { config, unresolved } = shaped.get(ref.block) ?? { config: {}, unresolved: NONE };
    if (ref.port === undefined) {
      if (proto.kind !== 'iblock') return { code: 'not-an-iblock', message: `block '${ref.block}' (${type}) is not an iblock` };
      continue;
    }
    const port = proto.ports.find((p) => p.name === ref.port);
    // Shaped by a node configuration that does not resolve, reported at that key.
    if (port !== undefined && [port.type_config, port.len_config].some((n) => n !== undefined && unresolved.has(n))) continue;
    const shape = port === undefined ? 'no-port' : shapeOf(port, dir, config);
    if (shape === 'no-port') return { code: 'unknown-port', message: `block '${ref.block}' (${type}) has no port '${ref.port}'` };
    if (shape === 'wrong-direction') {
      return { code: 'port-direction', message: `port '${end}' is not an ${dir === 'out' ? 'output' : 'input'}` };
    }
    shapes.push({ end, shape });
  }
  const [a, b] = shapes;
  if (a !== undefined && b !== undefined && (a.shape.type !== b.shape.type || a.shape.len !== b.shape.len)) {
    return {
      code: 'port-mismatch',
      message: `'${a.end}' is ${a.shape.type}[${a.shape.len}] but '${b.end}' is ${b.shape.type}[${b.shape.len}]`,
    };
  }
  if (k.type === undefined) return undefined;
  const iblock = findBlockType(catalog, k.type);
  if (iblock === undefined || iblock.kind !== 'iblock') return { code: 'unknown-iblock-type', message: `unknown iblock type '${k.type}'` };
  const shaping = shapingConfig(flat, iblock, k.config).config;
  for (const key of Object.keys(k.config).sort(compareBytes)) {
    const c = configFor(iblock, key, shaping);
    if (c === undefined) return { code: 'unknown-config', message: `iblock type '${k.type}': unknown config '${key}'`, key };
    const problem = configProblem(iblock, c, k.config[key] as JsonValue, shaping);
    if (problem !== undefined) return { code: 'config-value', message: `config '${key}': ${problem}`, key };
  }
  return undefined;
}
