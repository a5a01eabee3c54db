// Validation of one system (rule book section 2): the shape, names and
// references of what a .usc or .json file declares, reported as data with
// the exact messages the runtime's bd.system raises. Also the catalog
// checks that one system allows on its own (validate()).
import { MAX_NESTING } from './limits.js';
import { compareBytes, type JsonValue } from './canonical.js';
import { findBlockType, type Catalog, configNames } from './catalog.js';
import { diagnostic, jsonPathString, pathString, uscLine, type Diagnostic, type DiagnosticCode } from './diagnostics.js';
import { isBlockRef, isValidName, parsePortRef } from './names.js';
import {
  SYSTEM_KEYS,
  type ArrayMount,
  type Block,
  type ConfigMap,
  type Configuration,
  type Connection,
  type Mount,
  type NodeConfiguration,
  type Remove,
  type Schedule,
  type System,
} from './system.js';

/**
 * Where the value being validated comes from. In `lua` mode values may carry
 * the reader's tags for what JSON cannot hold ($mixed tables, $number NaN or
 * infinities, $type for functions and the like, $load for bd.load results).
 */
export interface SourceContext {
  mode: 'lua' | 'json';
  file?: string | undefined;
  text?: string | undefined;
  /** JSON path of the validated value inside its file (an inline subsystem). */
  jsonPrefix?: readonly (string | number)[] | undefined;
  /**
   * JSON models as the runtime reads them: each system's mounts first, in
   * order, every `load` handed to onLoad as it comes (the reader loads the
   * file there; a diagnostic it returns stops validation), then the other
   * keys, then the mount names' grammar.
   */
  onLoad?: ((load: string, jsonPath: string) => Diagnostic | undefined) | undefined;
}

type Parts = (string | number)[];
type Raw = unknown;

interface Walk {
  ctx: SourceContext;
  diags: Diagnostic[];
  /** While an element of a system's imports, blocks, configurations or schedules is validated: that key and how many before it share its anchor (the line rule). */
  section?: string | undefined;
  nth?: number | undefined;
}

const NAME_HINT = '(expected [A-Za-z_][A-Za-z0-9_-]*)';
/** An element without a string anchor: its items fall back to the bd.system line, not to their own text. */
const NO_ANCHOR = '\u0000';

function isObj(v: Raw): v is Record<string, Raw> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function tag(w: Walk, v: Raw): string | undefined {
  if (w.ctx.mode !== 'lua' || !isObj(v)) return undefined;
  for (const t of ['$mixed', '$number', '$type', '$load']) if (t in v) return t;
  return undefined;
}

/** The Lua type name of a value (JSON null is `null`). */
function luaType(w: Walk, v: Raw): string {
  if (v === null || v === undefined) return v === null ? 'null' : 'nil';
  if (typeof v === 'string' || typeof v === 'number' || typeof v === 'boolean') return typeof v;
  const t = tag(w, v);
  if (t === '$number') return 'number';
  if (t === '$type') return String((v as Record<string, Raw>)['$type']);
  return 'table';
}

function report(w: Walk, code: DiagnosticCode, parts: Parts, anchor: string | undefined, message: string): void {
  const { ctx } = w;
  const where =
    ctx.mode === 'json'
      ? { file: ctx.file, jsonPath: jsonPathString([...(ctx.jsonPrefix ?? []), ...parts]) }
      : {
          file: ctx.file,
          line: ctx.text === undefined ? undefined : uscLine(ctx.text, { anchor, section: w.section, nth: w.nth }),
          luaPath: pathString(parts, 1),
        };
  w.diags.push(diagnostic(code, pathString(parts), message, where));
}

function isList(w: Walk, v: Raw): v is Raw[] | Record<string, never> {
  return Array.isArray(v) || (isObj(v) && tag(w, v) === undefined && Object.keys(v).length === 0);
}

function asList(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): Raw[] | undefined {
  if (isList(w, v)) return Array.isArray(v) ? v : [];
  report(w, 'bad-type', parts, anchor, `expected a list, got ${luaType(w, v)}`);
  return undefined;
}

/**
 * A table where an element or a system belongs; an empty list is an empty
 * table. A list or a mixed Lua table is taken with its keys as Lua writes
 * them ("1"), so that they are reported as unknown keys, as the runtime does.
 */
function asTable(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): Record<string, Raw> | undefined {
  if (Array.isArray(v)) return Object.fromEntries(v.map((x, i) => [String(i + 1), x]));
  if (isObj(v) && tag(w, v) === undefined) return v;
  if (tag(w, v) === '$mixed') {
    return Object.fromEntries((v as { $mixed: [Raw, Raw][] }).$mixed.map(([k, x]) => [typeof k === 'string' ? k : String(k), x]));
  }
  if (tag(w, v) === '$mixed' || Array.isArray(v)) {
    report(w, 'bad-table', parts, anchor, 'invalid value: a table must be a list (keys 1..n) or have only string keys');
    return undefined;
  }
  report(w, 'bad-type', parts, anchor, `expected a table, got ${luaType(w, v)}`);
  return undefined;
}

function asString(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): string | undefined {
  if (typeof v === 'string') return v;
  report(w, 'bad-type', parts, anchor, `expected a string, got ${luaType(w, v)}`);
  return undefined;
}

function unknownKeys(w: Walk, t: Record<string, Raw>, allowed: readonly string[], parts: Parts, anchor: string | undefined): void {
  for (const k of Object.keys(t).sort()) {
    if (!allowed.includes(k)) report(w, 'unknown-key', [...parts, k], anchor, `unknown key '${k}'`);
  }
}

function required(w: Walk, t: Record<string, Raw>, keys: readonly string[], parts: Parts, anchor: string | undefined): boolean {
  let ok = true;
  for (const k of keys) {
    if (t[k] === undefined) {
      report(w, 'missing-key', parts, anchor, `missing key '${k}'`);
      ok = false;
    }
  }
  return ok;
}

function blockRef(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): string | undefined {
  const s = asString(w, v, parts, anchor);
  if (s === undefined) return undefined;
  if (!isBlockRef(s)) {
    report(w, 'bad-block-ref', parts, anchor, `invalid block reference '${s}'`);
    return undefined;
  }
  return s;
}

function portRef(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): string | undefined {
  const s = asString(w, v, parts, anchor);
  if (s === undefined) return undefined;
  if (parsePortRef(s) === undefined) {
    report(w, 'bad-port-ref', parts, anchor, `invalid port reference '${s}' (expected BLOCK.PORT or BLOCK)`);
    return undefined;
  }
  return s;
}

/**
 * A config value (section 2): strings, booleans, finite numbers, lists and
 * string-keyed tables, nested at most MAX_NESTING tables deep, `depth`
 * being that of v (a config table is 1, as the runtime counts).
 */
function value(w: Walk, v: Raw, parts: Parts, anchor: string | undefined, depth = 1): JsonValue | undefined {
  if (typeof v === 'string') {
    if (v.startsWith('#') && !isBlockRef(v.slice(1))) {
      report(w, 'bad-block-ref', parts, v, `invalid block reference '${v}'`);
      return undefined;
    }
    return v;
  }
  if (typeof v === 'boolean') return v;
  if (typeof v === 'number') {
    if (Number.isFinite(v)) return v;
    report(w, 'bad-number', parts, anchor, 'invalid number (NaN or infinity)');
    return undefined;
  }
  const t = tag(w, v);
  if (t === '$number') {
    report(w, 'bad-number', parts, anchor, 'invalid number (NaN or infinity)');
    return undefined;
  }
  if (t === '$mixed' || t === '$load') {
    report(w, 'bad-table', parts, anchor, 'invalid value: a table must be a list (keys 1..n) or have only string keys');
    return undefined;
  }
  // The reader's serializer tags a table that contains itself.
  if (t === '$type' && luaType(w, v) === 'cycle') {
    report(w, 'bad-value', parts, anchor, 'invalid value: a table that contains itself');
    return undefined;
  }
  if ((Array.isArray(v) || (isObj(v) && t === undefined) || luaType(w, v) === 'deep') && depth > MAX_NESTING) {
    report(w, 'bad-value', parts, anchor, `nested deeper than ${MAX_NESTING} levels`);
    return undefined;
  }
  if (Array.isArray(v)) {
    const out: JsonValue[] = [];
    let ok = true;
    v.forEach((x, i) => {
      const r = value(w, x, [...parts, i], anchor, depth + 1);
      if (r === undefined) ok = false;
      else out.push(r);
    });
    return ok ? out : undefined;
  }
  if (isObj(v) && t === undefined) return configMap(w, v, parts, anchor, depth);
  report(w, 'bad-value', parts, anchor, `invalid value of type ${luaType(w, v)}`);
  return undefined;
}

/** A string-keyed table of values at `depth` (see value). */
function configMap(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined, depth = 1): ConfigMap | undefined {
  const out: ConfigMap = {};
  let ok = true;
  for (const k of Object.keys(t)) {
    const r = value(w, t[k], [...parts, k], anchor, depth + 1);
    if (r === undefined) ok = false;
    else out[k] = r;
  }
  return ok ? out : undefined;
}

function configTable(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): ConfigMap | undefined {
  if (Array.isArray(v) && v.length > 0) {
    report(w, 'bad-type', parts, anchor, 'expected a table with string keys, got a list');
    return undefined;
  }
  if (tag(w, v) === '$mixed') {
    report(w, 'bad-table', parts, anchor, 'invalid value: a table must be a list (keys 1..n) or have only string keys');
    return undefined;
  }
  const t = asTable(w, v, parts, anchor);
  return t === undefined ? undefined : configMap(w, t, parts, anchor);
}

/** A list of strings; `anchor` undefined: each string is its own anchor (imports, remove.blocks). */
function strings(w: Walk, v: Raw, parts: Parts, check: typeof blockRef | typeof asString, elementAnchor?: string): string[] | undefined {
  const list = asList(w, v, parts, elementAnchor);
  if (list === undefined) return undefined;
  const out: string[] = [];
  let ok = true;
  list.forEach((x, i) => {
    const anchor = elementAnchor ?? (typeof x === 'string' ? x : undefined);
    const s = check(w, x, [...parts, i], anchor);
    if (s === undefined) ok = false;
    else out.push(s);
  });
  return ok ? out : undefined;
}

/** Runs `f` with w.section and w.nth set for element `anchor` of list `section` (seen: the anchors before it). */
function inSection<T>(w: Walk, section: string | undefined, seen: Map<string, number>, anchor: string | undefined, f: () => T): T {
  if (section === undefined) return f();
  const nth = anchor === undefined ? undefined : (seen.get(anchor) ?? 0);
  if (anchor !== undefined) seen.set(anchor, (nth ?? 0) + 1);
  w.section = section;
  w.nth = nth === 0 ? undefined : nth;
  try {
    return f();
  } finally {
    w.section = undefined;
    w.nth = undefined;
  }
}

function elements<T>(
  w: Walk,
  v: Raw,
  parts: Parts,
  anchorKey: (t: Record<string, Raw>) => Raw,
  one: (t: Record<string, Raw>, parts: Parts, anchor: string | undefined) => T | undefined,
  section?: string,
): T[] | undefined {
  const list = asList(w, v, parts, undefined);
  if (list === undefined) return undefined;
  const out: T[] = [];
  let ok = true;
  const seen = new Map<string, number>();
  list.forEach((x, i) => {
    const p = [...parts, i];
    const a = isObj(x) ? anchorKey(x) : undefined;
    const anchor = typeof a === 'string' ? a : undefined;
    const r = inSection(w, section, seen, anchor, () => {
      const t = asTable(w, x, p, anchor);
      return t === undefined ? undefined : one(t, p, anchor);
    });
    if (r === undefined) ok = false;
    else out.push(r);
  });
  return ok ? out : undefined;
}

const srcOrTgt = (t: Record<string, Raw>): Raw => (typeof t['src'] === 'string' ? t['src'] : t['tgt']);

function block(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined): Block | undefined {
  unknownKeys(w, t, ['name', 'type'], parts, anchor);
  if (!required(w, t, ['name', 'type'], parts, anchor)) return undefined;
  const n = asString(w, t['name'], [...parts, 'name'], anchor);
  const ty = asString(w, t['type'], [...parts, 'type'], anchor);
  if (n === undefined || ty === undefined) return undefined;
  if (!isValidName(n)) {
    report(w, 'bad-name', [...parts, 'name'], anchor, `invalid name '${n}' ${NAME_HINT}`);
    return undefined;
  }
  return { name: n, type: ty };
}

function configuration(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined): Configuration | undefined {
  unknownKeys(w, t, ['name', 'config'], parts, anchor);
  if (!required(w, t, ['name', 'config'], parts, anchor)) return undefined;
  const n = blockRef(w, t['name'], [...parts, 'name'], anchor);
  const c = configTable(w, t['config'], [...parts, 'config'], anchor);
  return n === undefined || c === undefined ? undefined : { name: n, config: c };
}

/** The ends of a connection (declared or to remove), checked in the runtime's order. */
function ends(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined): { src?: string; tgt?: string } | undefined {
  if (t['src'] === undefined && t['tgt'] === undefined) {
    report(w, 'connection-ends', parts, anchor, "a connection needs 'src' or 'tgt'");
    return undefined;
  }
  const out: { src?: string; tgt?: string } = {};
  for (const k of ['src', 'tgt'] as const) {
    if (t[k] === undefined) continue;
    const r = portRef(w, t[k], [...parts, k], anchor);
    if (r === undefined) return undefined;
    out[k] = r;
  }
  return out;
}

function connection(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined): Connection | undefined {
  unknownKeys(w, t, ['src', 'tgt', 'type', 'config'], parts, anchor);
  const out: Connection | undefined = ends(w, t, parts, anchor);
  if (out === undefined) return undefined;
  if (t['type'] !== undefined) {
    const r = asString(w, t['type'], [...parts, 'type'], anchor);
    if (r === undefined) return undefined;
    out.type = r;
  }
  if ((t['src'] === undefined || t['tgt'] === undefined) && t['type'] === undefined) {
    report(w, 'connection-type', parts, anchor, "a connection with one end needs a 'type'");
    return undefined;
  }
  if (t['config'] !== undefined) {
    const r = configTable(w, t['config'], [...parts, 'config'], anchor);
    if (r === undefined) return undefined;
    out.config = r;
  }
  return out;
}

function nodeConfigurations(w: Walk, v: Raw, parts: Parts): Record<string, NodeConfiguration> | undefined {
  if (Array.isArray(v) && v.length > 0) {
    report(w, 'bad-type', parts, undefined, 'expected a table with string keys, got a list');
    return undefined;
  }
  const t = asTable(w, v, parts, undefined);
  if (t === undefined) return undefined;
  const out: Record<string, NodeConfiguration> = {};
  let ok = true;
  for (const k of Object.keys(t).sort(compareBytes)) {
    const p = [...parts, k];
    if (!isValidName(k)) {
      report(w, 'bad-name', p, k, `invalid name '${k}' ${NAME_HINT}`);
      ok = false;
      continue;
    }
    const e = asTable(w, t[k], p, k);
    if (e === undefined) {
      ok = false;
      continue;
    }
    unknownKeys(w, e, ['type', 'config'], p, k);
    if (!required(w, e, ['type', 'config'], p, k)) {
      ok = false;
      continue;
    }
    const ty = asString(w, e['type'], [...p, 'type'], k);
    const c = value(w, e['config'], [...p, 'config'], k);
    if (ty === undefined || c === undefined) ok = false;
    else out[k] = { type: ty, config: c };
  }
  return ok ? out : undefined;
}

function remove(w: Walk, v: Raw, parts: Parts): Remove | undefined {
  const t = asTable(w, v, parts, undefined);
  if (t === undefined) return undefined;
  unknownKeys(w, t, ['blocks', 'connections', 'configurations'], parts, undefined);
  const out: Remove = {};
  let ok = true;
  if (t['blocks'] !== undefined) {
    const r = strings(w, t['blocks'], [...parts, 'blocks'], blockRef);
    if (r === undefined) ok = false;
    else out.blocks = r;
  }
  if (t['connections'] !== undefined) {
    const r = elements(
      w,
      t['connections'],
      [...parts, 'connections'],
      srcOrTgt,
      (e, p, anchor) => {
        unknownKeys(w, e, ['src', 'tgt'], p, anchor);
        return ends(w, e, p, anchor);
      },
      'remove',
    );
    if (r === undefined) ok = false;
    else out.connections = r;
  }
  if (t['configurations'] !== undefined) {
    const r = elements(
      w,
      t['configurations'],
      [...parts, 'configurations'],
      (e) => e['name'],
      (e, p, anchor) => {
        unknownKeys(w, e, ['name', 'keys'], p, anchor);
        if (!required(w, e, ['name'], p, anchor)) return undefined;
        const n = blockRef(w, e['name'], [...p, 'name'], anchor);
        if (n === undefined) return undefined;
        if (e['keys'] === undefined) return { name: n };
        const keys = strings(w, e['keys'], [...p, 'keys'], asString, anchor ?? NO_ANCHOR);
        return keys === undefined ? undefined : { name: n, keys };
      },
      'remove',
    );
    if (r === undefined) ok = false;
    else out.configurations = r;
  }
  return ok ? out : undefined;
}

function schedule(w: Walk, t: Record<string, Raw>, parts: Parts, anchor: string | undefined): Schedule | undefined {
  unknownKeys(w, t, ['trig', 'plugin', 'blocks', 'options'], parts, anchor);
  if (!required(w, t, ['trig', 'plugin'], parts, anchor)) return undefined;
  const trig = blockRef(w, t['trig'], [...parts, 'trig'], anchor);
  const plugin = asString(w, t['plugin'], [...parts, 'plugin'], anchor);
  if (trig === undefined || plugin === undefined) return undefined;
  const out: Schedule = { trig, plugin };
  if (t['blocks'] !== undefined) {
    const r = strings(w, t['blocks'], [...parts, 'blocks'], blockRef, anchor ?? NO_ANCHOR);
    if (r === undefined) return undefined;
    out.blocks = r;
  }
  if (t['options'] !== undefined) {
    const r = configTable(w, t['options'], [...parts, 'options'], anchor);
    if (r === undefined) return undefined;
    out.options = r;
  }
  return out;
}

/** A mount value: a bd.load result ({ load }), or a system validated on the spot. */
function mount(w: Walk, v: Raw, parts: Parts, anchor: string | undefined): Mount | undefined {
  if (tag(w, v) === '$load') return { load: String((v as Record<string, Raw>)['$load']) };
  if (w.ctx.mode === 'json' && isObj(v) && 'load' in v) {
    unknownKeys(w, v, ['load'], parts, anchor);
    if (w.diags.length > 0) return undefined;
    const s = asString(w, v['load'], [...parts, 'load'], anchor);
    return s === undefined || !loaded(w, s, [...parts, 'load']) ? undefined : { load: s };
  }
  if (!isObj(v) && !Array.isArray(v)) {
    report(w, 'bad-type', parts, anchor, `expected a system, got ${luaType(w, v)}`);
    return undefined;
  }
  return systemAt(w, v, parts);
}

/** Hands a JSON `load` to ctx.onLoad; false (with its diagnostic reported) when loading failed. */
function loaded(w: Walk, load: string, parts: Parts): boolean {
  const d = w.ctx.onLoad?.(load, jsonPathString([...(w.ctx.jsonPrefix ?? []), ...parts]));
  if (d === undefined) return true;
  w.diags.push(d);
  return false;
}

type NameCheck = [name: string, parts: Parts, anchor: string | undefined];

/** Reports the first mount name (in byte order) that breaks the name grammar. */
function checkNames(w: Walk, names: NameCheck[]): boolean {
  for (const [n, p, anchor] of names.sort((a, b) => compareBytes(a[0], b[0]))) {
    if (!isValidName(n)) {
      report(w, 'bad-name', p, anchor, `invalid name '${n}' ${NAME_HINT}`);
      return false;
    }
  }
  return true;
}

/**
 * Mounts of a system. With `deferred`, the names' grammar is left to the
 * caller (collected there); else it is checked here.
 */
function subsystems(w: Walk, v: Raw, parts: Parts, deferred?: NameCheck[]): System['subsystems'] | undefined {
  if (w.ctx.mode === 'json' && Array.isArray(v)) {
    // The runtime's order: per mount its name (a string, not a duplicate),
    // then its keys and body; the name grammar after all mounts.
    const out: ArrayMount[] = [];
    const seen = new Set<string>();
    const names: NameCheck[] = deferred ?? [];
    for (const [i, x] of v.entries()) {
      const p = [...parts, i];
      const anchor = isObj(x) && typeof x['name'] === 'string' ? x['name'] : undefined;
      if (isObj(x) && x['name'] !== undefined) {
        const n = asString(w, x['name'], [...p, 'name'], anchor);
        if (n === undefined) return undefined;
        if (seen.has(n)) {
          report(w, 'duplicate-mount', [...p, 'name'], anchor, `duplicate mount '${n}'`);
          return undefined;
        }
        seen.add(n);
        names.push([n, p, n]);
      }
      if (!isObj(x)) {
        report(w, 'bad-type', p, anchor, `expected a system, got ${luaType(w, x)}`);
        return undefined;
      }
      unknownKeys(w, x, ['name', 'load', 'system'], p, anchor);
      if (w.diags.length > 0) return undefined;
      if ((x['load'] === undefined) === (x['system'] === undefined)) {
        report(w, 'missing-key', p, anchor, "a mount needs exactly one of 'load' or 'system'");
        return undefined;
      }
      const n = typeof x['name'] === 'string' ? x['name'] : undefined;
      if (x['load'] !== undefined) {
        const s = asString(w, x['load'], [...p, 'load'], anchor);
        if (s === undefined || !loaded(w, s, [...p, 'load'])) return undefined;
        out.push(n === undefined ? { load: s } : { name: n, load: s });
      } else {
        const s = mount(w, x['system'], [...p, 'system'], anchor);
        if (s === undefined || 'load' in s) return undefined;
        out.push(n === undefined ? { system: s as System } : { name: n, system: s as System });
      }
    }
    if (deferred === undefined && !checkNames(w, names)) return undefined;
    return out;
  }
  // Lua tables: string keys are named mounts, integer keys unnamed ones.
  let named: [string, Raw][] = [];
  let unnamed: [number, Raw][] = [];
  if (Array.isArray(v)) unnamed = v.map((x, i) => [i + 1, x]);
  else if (tag(w, v) === '$mixed') {
    for (const [k, x] of (v as { $mixed: [Raw, Raw][] }).$mixed) {
      if (typeof k === 'string') named.push([k, x]);
      else if (typeof k === 'number' && Number.isInteger(k)) unnamed.push([k, x]);
      else {
        report(w, 'bad-table', parts, undefined, 'invalid value: a table must be a list (keys 1..n) or have only string keys');
        return undefined;
      }
    }
    unnamed.sort((a, b) => a[0] - b[0]);
  } else if (isObj(v) && tag(w, v) === undefined) named = Object.entries(v);
  else {
    report(w, 'bad-type', parts, undefined, `expected a table, got ${luaType(w, v)}`);
    return undefined;
  }
  named.sort((a, b) => compareBytes(a[0], b[0]));
  let ok = true;
  const out: ArrayMount[] = [];
  const obj: Record<string, Mount> = {};
  for (const [k, x] of named) {
    const p = [...parts, k];
    if (deferred !== undefined) deferred.push([k, p, k]);
    else if (!isValidName(k)) {
      report(w, 'bad-name', p, k, `invalid name '${k}' ${NAME_HINT}`);
      ok = false;
      continue;
    }
    const m = mount(w, x, p, k);
    if (w.ctx.onLoad !== undefined && m === undefined) return undefined;
    if (m === undefined) ok = false;
    else {
      obj[k] = m;
      out.push('load' in m && typeof m.load === 'string' ? { name: k, load: m.load } : { name: k, system: m as System });
    }
  }
  const unnamedOut: ArrayMount[] = [];
  for (const [k, x] of unnamed) {
    const m = mount(w, x, [...parts, k - 1], undefined);
    if (m === undefined) ok = false;
    else unnamedOut.push('load' in m && typeof m.load === 'string' ? { load: m.load } : { system: m as System });
  }
  if (!ok) return undefined;
  return unnamed.length === 0 ? obj : [...unnamedOut, ...out];
}

function systemAt(w: Walk, v: Raw, parts: Parts): System | undefined {
  const t = asTable(w, v, parts, undefined);
  if (t === undefined) return undefined;
  const out: System = {};
  let ok = true;
  const at = (k: string): Parts => [...parts, k];
  const set = <K extends keyof System>(k: K, r: System[K] | undefined): void => {
    if (r === undefined) ok = false;
    else out[k] = r;
  };
  const mountsFirst = w.ctx.mode === 'json' && w.ctx.onLoad !== undefined;
  const names: NameCheck[] = [];
  const subs = t['subsystems'];
  const mountsNow = mountsFirst && typeof subs === 'object' && subs !== null;
  if (mountsNow) {
    set('subsystems', subsystems(w, t['subsystems'], at('subsystems'), names));
    if (!ok) return undefined;
  }
  unknownKeys(w, t, SYSTEM_KEYS, parts, undefined);
  if (t['imports'] !== undefined) set('imports', strings(w, t['imports'], at('imports'), asString));
  if (t['blocks'] !== undefined) {
    const blocks = elements(
      w,
      t['blocks'],
      at('blocks'),
      (e) => e['name'],
      (e, p, a) => block(w, e, p, a),
      'blocks',
    );
    if (blocks !== undefined) {
      const seen = new Set<string>();
      const before = new Map<string, number>();
      blocks.forEach((b, i) => {
        inSection(w, 'blocks', before, b.name, () => {
          if (seen.has(b.name)) {
            report(w, 'duplicate-block', [...at('blocks'), i], b.name, `duplicate block '${b.name}'`);
            ok = false;
          }
        });
        seen.add(b.name);
      });
    }
    set('blocks', blocks);
  }
  if (t['node_configurations'] !== undefined) set('node_configurations', nodeConfigurations(w, t['node_configurations'], at('node_configurations')));
  if (t['configurations'] !== undefined) {
    set(
      'configurations',
      elements(
        w,
        t['configurations'],
        at('configurations'),
        (e) => e['name'],
        (e, p, a) => configuration(w, e, p, a),
        'configurations',
      ),
    );
  }
  if (t['connections'] !== undefined)
    set(
      'connections',
      elements(w, t['connections'], at('connections'), srcOrTgt, (e, p, a) => connection(w, e, p, a)),
    );
  if (t['remove'] !== undefined) set('remove', remove(w, t['remove'], at('remove')));
  if (t['schedules'] !== undefined)
    set(
      'schedules',
      elements(
        w,
        t['schedules'],
        at('schedules'),
        (e) => e['trig'],
        (e, p, a) => schedule(w, e, p, a),
        'schedules',
      ),
    );
  if (!mountsNow && subs !== undefined) set('subsystems', subsystems(w, subs, at('subsystems')));
  if (ok && !checkNames(w, names)) ok = false;
  return ok ? out : undefined;
}

export interface ShapeResult {
  /** The system, normalized (empty tables as empty lists where lists belong); undefined on error. */
  system: System | undefined;
  diagnostics: Diagnostic[];
}

/**
 * Checks a raw value (JSON.parse output, or the usc reader's tagged Lua
 * value) against rule book section 2 and returns the typed system. Never
 * throws; every problem is a diagnostic with the runtime's message.
 */
export function validateShape(raw: unknown, ctx: SourceContext = { mode: 'json' }): ShapeResult {
  const w: Walk = { ctx, diags: [] };
  const system = systemAt(w, raw, []);
  return { system: w.diags.length === 0 ? system : undefined, diagnostics: w.diags };
}

/**
 * validate(system, catalog?): the checks one system allows on its own.
 * The shape (section 2) always; with a catalog also the catalog checks of
 * section 9 that need no other file: block types, config names of this
 * system's own blocks. References into subsystems are compose()'s job.
 */
export function validate(system: unknown, catalog?: Catalog, ctx: SourceContext = { mode: 'json' }): Diagnostic[] {
  const shape = validateShape(system, ctx);
  if (shape.system === undefined || catalog === undefined) return shape.diagnostics;
  const w: Walk = { ctx, diags: [] };
  const sys = shape.system;
  const types = new Map<string, string>();
  (sys.blocks ?? []).forEach((b, i) => {
    types.set(b.name, b.type);
    if (findBlockType(catalog, b.type) === undefined) {
      report(w, 'unknown-block-type', ['blocks', i, 'type'], b.name, `block '${b.name}': unknown block type '${b.type}'`);
    }
  });
  const merged = new Map<string, ConfigMap>();
  for (const c of sys.configurations ?? []) merged.set(c.name, { ...c.config, ...(merged.get(c.name) ?? {}) });
  (sys.configurations ?? []).forEach((c, i) => {
    const ty = types.get(c.name);
    const proto = ty === undefined ? undefined : findBlockType(catalog, ty);
    if (proto === undefined) return;
    const known = configNames(proto, merged.get(c.name));
    for (const k of Object.keys(c.config).sort()) {
      if (!known.has(k)) report(w, 'unknown-config', ['configurations', i, 'config', k], c.name, `block '${c.name}' (${ty}): unknown config '${k}'`);
    }
  });
  return w.diags;
}
