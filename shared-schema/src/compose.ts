// compose(): flattening a tree of systems into the flat model, step by step
// as docs/composition-rules.md section 4 says (the same steps, errors and
// warnings as the runtime's `ubx-launch -flatten`).
import { canonicalJson, compareBytes, type JsonValue } from './canonical.js';
import type { Catalog } from './catalog.js';
import {
  connectionSubject,
  diagnostic,
  formatPosition,
  jsonPathString,
  uscLine,
  type Diagnostic,
  type DiagnosticCode,
  type Subject,
  type Where,
} from './diagnostics.js';
import type { FlatConnection, FlatModel } from './flat.js';
import { isAtOrBelow, joinFqn, parsePortRef, pathDepth } from './names.js';
import { SchedulePluginError, type SchedulePlugin, type ScheduleRequest } from './plugin.js';
import { dataflow } from './schedule.js';
import { resolveFileConfigs } from './fileConfigs.js';
import type { ModelFile, ModelFiles } from './usc-reader.js';
import type { Block, ConfigMap, Connection, Schedule, System } from './system.js';

/** Where an element was declared: its file, JSON path and line anchor (with the list that declares it and how many before it there share the anchor). */
export interface Origin {
  file: ModelFile;
  jsonPath: string;
  anchor: string | undefined;
  section?: string | undefined;
  nth?: number | undefined;
}

/**
 * The position of an element in the runtime's form (rule book section 0,
 * the line rule): of the element itself, of the value of config `key` of a
 * configuration entry, or of another string written in it (`anchor`: a
 * `#ref` or `&name`, searched in the whole file).
 */
export function originWhere(o: Origin, anchor?: string, key?: string): Where {
  if (o.file.kind === 'json') return { file: o.file.path, jsonPath: o.jsonPath };
  const at = anchor !== undefined ? anchor : { anchor: o.anchor, section: o.section, nth: o.nth, key };
  return { file: o.file.path, line: uscLine(o.file.text, at) };
}

/** The system keys whose elements' anchors the line rule searches from the key on. */
type Section = 'imports' | 'blocks' | 'configurations' | 'schedules' | 'remove';

/** For each element of a list, how many before it have the same anchor (the line rule's nth). */
function nths(anchors: readonly unknown[]): number[] {
  const seen = new Map<unknown, number>();
  return anchors.map((a) => {
    const n = seen.get(a) ?? 0;
    seen.set(a, n + 1);
    return n;
  });
}

export interface ComposeOptions {
  /** Block kinds and attributes for schedules (else the built-in table). */
  catalog?: Catalog | undefined;
  /** Schedule plugins other than the built-in `dataflow`, by name (the runtime finds them on its plugin path). */
  plugins?: Readonly<Record<string, SchedulePlugin>> | undefined;
  /** Every warning becomes an error. */
  werror?: boolean | undefined;
  /** The plugin path, only for the message of a plugin that is not found (`D1:D2`). */
  pluginPath?: readonly string[] | undefined;
}

/** Positions of the flat model's elements, for messages about them (the catalog checks). */
export interface FlatPositions {
  block(name: string): Where | undefined;
  /** The entry whose value of `key` won. */
  configuration(name: string, key: string): Where | undefined;
  connection(src: string | null, tgt: string | null): Where | undefined;
  /** The first system (in collection order) that imports it. */
  import(name: string): Where | undefined;
  /** The node configuration that won. */
  nodeConfiguration(name: string): Where | undefined;
}

export interface ComposeResult {
  /** Undefined when there is an error. */
  flat: FlatModel | undefined;
  /** The first error (last), after the warnings found before it; or all warnings. */
  diagnostics: Diagnostic[];
  positions: FlatPositions;
  /** The computed schedules, in the order they ran: the trig, its level, and the answer. */
  schedules: ComputedSchedule[];
}

export interface ComputedSchedule {
  trig: string;
  from: string;
  plugin: string;
  chains: Record<string, JsonValue>;
}

/* ---- the tree, reduced (4.1) -------------------------------------------- */

interface Decl {
  file: ModelFile;
  prefix: (string | number)[];
  system: System;
}

interface Item<T> {
  v: T;
  o: Origin;
}

interface Pending {
  key: string;
  ref: string;
  o: Origin;
}

interface Reduced {
  imports: Item<string>[];
  blocks: Item<Block>[];
  nodeConfs: Item<{ name: string; type: string; config: JsonValue }>[];
  configurations: Item<{ name: string; config: ConfigMap }>[];
  connections: Item<Connection>[];
  removeBlocks: Item<string>[];
  removeConns: Item<{ src?: string | undefined; tgt?: string | undefined }>[];
  removeConfs: Item<{ name: string; keys?: string[] | undefined }>[];
  schedules: Item<Schedule>[];
  mounts: Item<{ name: string; decl: Decl }>[];
  pending: Pending[];
}

class Stop extends Error {
  constructor(readonly diag: Diagnostic) {
    super(diag.message);
  }
}

function fail(code: DiagnosticCode, where: Where, message: string, subject?: Subject): never {
  throw new Stop(diagnostic(code, '', message, where, subject));
}

function connAnchor(c: { src?: string | undefined; tgt?: string | undefined }, prefix: (string | number)[], i: number, list: string) {
  return {
    anchor: c.src ?? c.tgt,
    jsonPath: jsonPathString([...prefix, ...list.split('.'), i, c.src !== undefined ? 'src' : 'tgt']),
  };
}

function declOf(files: ModelFiles, from: ModelFile, load: string, where: Where): Decl {
  const resolved = from.loads[load];
  const file = resolved === undefined ? undefined : files[resolved];
  if (file === undefined) fail('file-not-found', where, `cannot find usc file '${load}' (not read)`);
  return { file, prefix: [], system: file.system };
}

/** The elements one declared system holds, with origins; set-twice keys dropped (4.5). */
function own(d: Decl, files: ModelFiles): { r: Reduced; unnamed: Decl[] } {
  const s = d.system;
  const o = (anchor: string | undefined, parts: (string | number)[], section?: Section, nth = 0): Origin => ({
    file: d.file,
    anchor,
    jsonPath: jsonPathString([...d.prefix, ...parts]),
    ...(section === undefined ? {} : { section, ...(nth === 0 ? {} : { nth }) }),
  });
  const importN = nths(s.imports ?? []);
  const blockN = nths((s.blocks ?? []).map((b) => b.name));
  const scheduleN = nths((s.schedules ?? []).map((x) => x.trig));
  const removeBlockN = nths(s.remove?.blocks ?? []);
  const removeConnN = nths((s.remove?.connections ?? []).map((x) => x.src ?? x.tgt));
  const removeConfN = nths((s.remove?.configurations ?? []).map((x) => x.name));
  const r: Reduced = {
    imports: (s.imports ?? []).map((v, i) => ({ v, o: o(v, ['imports', i], 'imports', importN[i]) })),
    blocks: (s.blocks ?? []).map((v, i) => ({ v, o: o(v.name, ['blocks', i, 'name'], 'blocks', blockN[i]) })),
    nodeConfs: Object.keys(s.node_configurations ?? {}).map((name) => {
      const n = (s.node_configurations ?? {})[name]!;
      return { v: { name, type: n.type, config: n.config }, o: o(name, ['node_configurations', name]) };
    }),
    configurations: [],
    connections: (s.connections ?? []).map((v, i) => {
      const a = connAnchor(v, d.prefix, i, 'connections');
      return { v, o: { file: d.file, ...a } };
    }),
    removeBlocks: (s.remove?.blocks ?? []).map((v, i) => ({ v, o: o(v, ['remove', 'blocks', i], 'remove', removeBlockN[i]) })),
    removeConns: (s.remove?.connections ?? []).map((v, i) => {
      const a = connAnchor(v, d.prefix, i, 'remove.connections');
      const nth = removeConnN[i] ?? 0;
      return { v, o: { file: d.file, ...a, section: 'remove', ...(nth === 0 ? {} : { nth }) } };
    }),
    removeConfs: (s.remove?.configurations ?? []).map((v, i) => ({ v, o: o(v.name, ['remove', 'configurations', i, 'name'], 'remove', removeConfN[i]) })),
    schedules: (s.schedules ?? []).map((v, i) => ({ v, o: o(v.trig, ['schedules', i, 'trig'], 'schedules', scheduleN[i]) })),
    mounts: [],
    pending: [],
  };
  const seen = new Map<string, Set<string>>();
  const configN = nths((s.configurations ?? []).map((c) => c.name));
  (s.configurations ?? []).forEach((c, i) => {
    const origin = o(c.name, ['configurations', i, 'name'], 'configurations', configN[i]);
    const keys = seen.get(c.name) ?? new Set<string>();
    seen.set(c.name, keys);
    const config: ConfigMap = {};
    for (const k of Object.keys(c.config).sort(compareBytes)) {
      if (keys.has(k)) r.pending.push({ key: k, ref: c.name, o: origin });
      else {
        keys.add(k);
        config[k] = c.config[k] as JsonValue;
      }
    }
    r.configurations.push({ v: { name: c.name, config }, o: origin });
  });
  const unnamed: Decl[] = [];
  const subs = s.subsystems;
  if (Array.isArray(subs)) {
    subs.forEach((m, i) => {
      const at = [...d.prefix, 'subsystems', i];
      const where = m.name === undefined ? o(undefined, ['subsystems', i]) : o(m.name, ['subsystems', i]);
      const decl = 'load' in m ? declOf(files, d.file, m.load, originWhere(where)) : { file: d.file, prefix: [...at, 'system'], system: m.system };
      if (m.name === undefined) unnamed.push(decl);
      else r.mounts.push({ v: { name: m.name, decl }, o: where });
    });
  } else if (subs !== undefined) {
    for (const name of Object.keys(subs).sort(compareBytes)) {
      const m = subs[name]!;
      const where = o(name, ['subsystems', name]);
      const decl =
        'load' in m && typeof m.load === 'string'
          ? declOf(files, d.file, m.load, originWhere(where))
          : { file: d.file, prefix: [...d.prefix, 'subsystems', name], system: m as System };
      r.mounts.push({ v: { name, decl }, o: where });
    }
  }
  return { r, unnamed };
}

const connKey = (c: { src?: string | undefined; tgt?: string | undefined }): string => `${c.src ?? '\u0000'}\u0001${c.tgt ?? '\u0000'}`;

function byKey<T>(w: Item<T>[], l: Item<T>[], key: (v: T) => string): Item<T>[] {
  const have = new Set(w.map((x) => key(x.v)));
  return [...w, ...l.filter((x) => !have.has(key(x.v)))];
}

function unique<T>(items: Item<T>[], key: (v: T) => string): Item<T>[] {
  const seen = new Set<string>();
  return items.filter((x) => {
    const k = key(x.v);
    if (seen.has(k)) return false;
    seen.add(k);
    return true;
  });
}

/** merge(W, L) of rule book 4.1: W's elements win; L's survivors follow in L's order. */
function merge(w: Reduced, l: Reduced): Reduced {
  const setBy = new Map<string, Set<string>>();
  for (const c of w.configurations) {
    const s = setBy.get(c.v.name) ?? new Set<string>();
    for (const k of Object.keys(c.v.config)) s.add(k);
    setBy.set(c.v.name, s);
  }
  const survivors: Reduced['configurations'] = [];
  for (const c of l.configurations) {
    const taken = setBy.get(c.v.name);
    if (taken === undefined) {
      survivors.push(c);
      continue;
    }
    const config: ConfigMap = {};
    for (const k of Object.keys(c.v.config)) if (!taken.has(k)) config[k] = c.v.config[k] as JsonValue;
    if (Object.keys(config).length > 0) survivors.push({ v: { name: c.v.name, config }, o: c.o });
  }
  const keysOf = (v: { name: string; keys?: string[] | undefined }): string =>
    v.keys === undefined ? `${v.name}\u0000` : `${v.name}\u0001${[...new Set(v.keys)].sort().join('\u0001')}`;
  return {
    imports: [...w.imports, ...l.imports],
    blocks: byKey(w.blocks, l.blocks, (b) => b.name),
    nodeConfs: byKey(w.nodeConfs, l.nodeConfs, (n) => n.name),
    configurations: [...w.configurations, ...survivors],
    connections: byKey(w.connections, l.connections, connKey),
    removeBlocks: unique([...w.removeBlocks, ...l.removeBlocks], (s) => s),
    removeConns: unique([...w.removeConns, ...l.removeConns], connKey),
    removeConfs: unique([...w.removeConfs, ...l.removeConfs], keysOf),
    schedules: byKey(w.schedules, l.schedules, (s) => s.trig),
    mounts: byKey(w.mounts, l.mounts, (m) => m.name),
    pending: [...w.pending, ...l.pending],
  };
}

function reduce(d: Decl, files: ModelFiles): Reduced {
  const { r, unnamed } = own(d, files);
  return unnamed.reduce((acc, u) => merge(acc, reduce(u, files)), r);
}

/* ---- collecting (4.3) ----------------------------------------------------- */

interface Live {
  seq: number;
  from: string;
  o: Origin;
  live: boolean;
}

interface CBlock extends Live {
  fqn: string;
  type: string;
}
interface CConf extends Live {
  block: string;
  config: ConfigMap;
}
interface CConn extends Live {
  src: string | null;
  tgt: string | null;
  /** The blocks of the ends (the part before the port). */
  srcBlock: string | null;
  tgtBlock: string | null;
  type: string | undefined;
  config: ConfigMap;
  bothPorts: boolean;
}
interface CNode extends Live {
  name: string;
  type: string;
  config: JsonValue;
}
interface CRemove extends Live {
  kind: 'blocks' | 'connections' | 'configurations';
  block?: string;
  src?: string | null;
  tgt?: string | null;
  keys?: string[] | undefined;
}
interface CSched extends Live {
  trig: string;
  plugin: string;
  blocks: string[] | undefined;
  options: ConfigMap | undefined;
}

interface Collected {
  /** Each import with the first place that names it. */
  imports: Map<string, Origin>;
  blocks: CBlock[];
  confs: CConf[];
  conns: CConn[];
  nodes: CNode[];
  removes: CRemove[];
  scheds: CSched[];
  warnings: Diagnostic[];
  seq: number;
  /** Every element with a config value, in collection order. */
  valued: (CConf | CConn | CNode | CSched)[];
}

/**
 * `#R` strings anywhere in a value, rewritten to `#join(P, R)`. Parts
 * without such strings are returned as they are (shared with the file's
 * system: callers copy before they change a value).
 */
function rewriteRefs<T extends JsonValue>(v: T, p: string): T {
  if (p === '') return v;
  if (typeof v === 'string') return (v.startsWith('#') ? `#${joinFqn(p, v.slice(1))}` : v) as T;
  if (Array.isArray(v)) {
    let out: JsonValue[] | undefined;
    for (let i = 0; i < v.length; i++) {
      const x = v[i] as JsonValue;
      const y = rewriteRefs(x, p);
      if (y !== x && out === undefined) out = v.slice(0, i);
      if (out !== undefined) out.push(y);
    }
    return (out ?? v) as T;
  }
  if (typeof v === 'object' && v !== null) {
    let out: Record<string, JsonValue> | undefined;
    for (const k in v) {
      const x = (v as Record<string, JsonValue>)[k] as JsonValue;
      const y = rewriteRefs(x, p);
      if (y !== x) {
        out ??= { ...(v as Record<string, JsonValue>) };
        out[k] = y;
      }
    }
    return (out ?? v) as T;
  }
  return v;
}

function rewriteEnd(end: string | undefined, p: string): string | null {
  if (end === undefined) return null;
  const r = parsePortRef(end);
  if (r === undefined) return joinFqn(p, end);
  return r.port === undefined ? joinFqn(p, r.block) : `${joinFqn(p, r.block)}.${r.port}`;
}

function collect(r: Reduced, p: string, files: ModelFiles, c: Collected): void {
  for (const w of r.pending) {
    c.warnings.push(
      diagnostic(
        'duplicate-config-key',
        '',
        `configuration key '${w.key}' of block '${joinFqn(p, w.ref)}' is set twice in one system; the first wins`,
        originWhere(w.o),
        { block: joinFqn(p, w.ref), key: w.key },
      ),
    );
  }
  for (const i of r.imports) if (!c.imports.has(i.v)) c.imports.set(i.v, i.o);
  for (const b of r.blocks) c.blocks.push({ seq: c.seq++, from: p, o: b.o, live: true, fqn: joinFqn(p, b.v.name), type: b.v.type });
  const nodes = r.nodeConfs.length > 1 ? [...r.nodeConfs].sort((a, b) => compareBytes(a.v.name, b.v.name)) : r.nodeConfs;
  for (const n of nodes) {
    const node: CNode = { seq: c.seq++, from: p, o: n.o, live: true, name: n.v.name, type: n.v.type, config: rewriteRefs(n.v.config, p) };
    c.nodes.push(node);
    c.valued.push(node);
  }
  for (const x of r.configurations) {
    const conf: CConf = { seq: c.seq++, from: p, o: x.o, live: true, block: joinFqn(p, x.v.name), config: rewriteRefs(x.v.config, p) };
    c.confs.push(conf);
    c.valued.push(conf);
  }
  for (const x of r.connections) {
    const src = rewriteEnd(x.v.src, p);
    const tgt = rewriteEnd(x.v.tgt, p);
    const conn: CConn = {
      seq: c.seq++,
      from: p,
      o: x.o,
      live: true,
      src,
      tgt,
      srcBlock: blockOfEnd(src),
      tgtBlock: blockOfEnd(tgt),
      type: x.v.type,
      config: rewriteRefs(x.v.config ?? {}, p),
      bothPorts: x.v.src?.includes('.') === true && x.v.tgt?.includes('.') === true,
    };
    c.conns.push(conn);
    c.valued.push(conn);
  }
  const removal = (o: Origin): Live => ({ seq: c.seq++, from: p, o, live: true });
  for (const x of r.removeBlocks) c.removes.push({ ...removal(x.o), kind: 'blocks', block: joinFqn(p, x.v) });
  for (const x of r.removeConns) c.removes.push({ ...removal(x.o), kind: 'connections', src: rewriteEnd(x.v.src, p), tgt: rewriteEnd(x.v.tgt, p) });
  for (const x of r.removeConfs) c.removes.push({ ...removal(x.o), kind: 'configurations', block: joinFqn(p, x.v.name), keys: x.v.keys });
  for (const x of r.schedules) {
    const sched: CSched = {
      seq: c.seq++,
      from: p,
      o: x.o,
      live: true,
      trig: joinFqn(p, x.v.trig),
      plugin: x.v.plugin,
      blocks: x.v.blocks?.map((b) => joinFqn(p, b)),
      options: x.v.options === undefined ? undefined : rewriteRefs(x.v.options, p),
    };
    c.scheds.push(sched);
    c.valued.push(sched);
  }
  const mounts = r.mounts.length > 1 ? [...r.mounts].sort((a, b) => compareBytes(a.v.name, b.v.name)) : r.mounts;
  for (const m of mounts) collect(reduce(m.v.decl, files), joinFqn(p, m.v.name), files, c);
}

/* ---- references inside values ---------------------------------------------- */

/** The block of a rewritten connection end: the part before the first `.`. */
function blockOfEnd(end: string | null): string | null {
  if (end === null) return null;
  const dot = end.indexOf('.');
  return dot === -1 ? end : end.slice(0, dot);
}

/** Visits every `#X` string of a value: `inChain` when it is the `b` of a table that is a list element. */
function hashRefs(v: JsonValue, visit: (ref: string, inChain: boolean) => void, chainB = false): void {
  if (typeof v === 'string') {
    if (v.startsWith('#')) visit(v.slice(1), chainB);
  } else if (Array.isArray(v)) {
    for (const x of v) {
      if (typeof x === 'object' && x !== null && !Array.isArray(x)) {
        for (const [k, y] of Object.entries(x)) hashRefs(y, visit, k === 'b');
      } else hashRefs(x, visit);
    }
  } else if (typeof v === 'object' && v !== null) {
    for (const k of Object.keys(v).sort(compareBytes)) hashRefs(v[k] as JsonValue, visit);
  }
}

/** Removes chain entries `{ b = "#X", ... }` from every list inside a value. */
function dropChainEntries(v: JsonValue, x: string): JsonValue {
  if (Array.isArray(v)) {
    return v.filter((e) => !(typeof e === 'object' && e !== null && !Array.isArray(e) && e['b'] === `#${x}`)).map((e) => dropChainEntries(e, x));
  }
  if (typeof v === 'object' && v !== null) {
    const out: Record<string, JsonValue> = {};
    for (const k of Object.keys(v)) out[k] = dropChainEntries(v[k] as JsonValue, x);
    return out;
  }
  return v;
}

/** A `#X` string as its file wrote it (the anchor of a reference), from its fqn and the declaring path. */
function writtenRef(fqn: string, from: string): string {
  return `#${from === '' ? fqn : fqn.startsWith(`${from}/`) ? fqn.slice(from.length + 1) : fqn}`;
}

/* ---- block kinds (4.7) ---------------------------------------------------- */

const BUILTIN_KINDS: Record<string, { iblock: boolean; attrs: string[] }> = {
  'ubx/trig': { iblock: false, attrs: ['trigger'] },
  'ubx/ptrig': { iblock: false, attrs: ['trigger', 'active'] },
  'ubx/lfds_cyclic': { iblock: true, attrs: [] },
  'ubx/mqueue': { iblock: true, attrs: [] },
  'ubx/iconst': { iblock: true, attrs: [] },
  'ubx/hexdump': { iblock: true, attrs: [] },
};

function kindOf(type: string, catalog: Catalog | undefined): { iblock: boolean; attrs: string[] } {
  const b = catalog?.blocks.find((x) => x.type === type);
  if (b !== undefined) return { iblock: b.kind === 'iblock', attrs: b.attrs.map((a) => a.toLowerCase()) };
  return BUILTIN_KINDS[type] ?? { iblock: false, attrs: [] };
}

/* ---- compose ----------------------------------------------------------------- */

function byDepthThenPath(a: { from: string; seq: number }, b: { from: string; seq: number }): number {
  return pathDepth(b.from) - pathDepth(a.from) || compareBytes(a.from, b.from) || a.seq - b.seq;
}

const endText = (e: string | null): string => (e === null ? 'nil' : e);

/**
 * Flattens the model rooted at `roots` (the `-c a.usc,b.usc` list; later
 * files win) whose files are `files` (readModel() gives both). Returns the
 * flat model, or the first error after the warnings found before it (the
 * runtime stops at the first error, too). Pure and synchronous; never
 * throws for bad input. Schedule plugins other than `dataflow` must be
 * injected through options.plugins.
 */
export function compose(roots: string | readonly string[], files: ModelFiles, options: ComposeOptions = {}): ComposeResult {
  const list = typeof roots === 'string' ? [roots] : roots;
  const c: Collected = { imports: new Map(), blocks: [], confs: [], conns: [], nodes: [], removes: [], scheds: [], warnings: [], seq: 0, valued: [] };
  const resolved = new Map<string, Map<string, { value: JsonValue; from: string; o: Origin }>>();
  let winners = new Map<string, CNode>();
  // The live blocks and connections by name, made at the first question (after the removals: liveness is final then);
  // check() asks for every element of a large model.
  let liveBlocks: Map<string, CBlock> | undefined;
  let liveConns: Map<string, CConn> | undefined;
  const positions: FlatPositions = {
    block: (name) => {
      if (liveBlocks === undefined) {
        liveBlocks = new Map();
        for (const x of c.blocks) if (x.live && !liveBlocks.has(x.fqn)) liveBlocks.set(x.fqn, x);
      }
      const b = liveBlocks.get(name);
      return b === undefined ? undefined : originWhere(b.o);
    },
    configuration: (name, key) => {
      const r = resolved.get(name)?.get(key);
      // a configuration's value at its key's line; a schedule's at the schedule
      return r === undefined ? undefined : originWhere(r.o, undefined, r.o.section === 'configurations' ? key : undefined);
    },
    connection: (src, tgt) => {
      if (liveConns === undefined) {
        liveConns = new Map();
        for (const k of c.conns) {
          const key = connKey({ src: k.src ?? undefined, tgt: k.tgt ?? undefined });
          if (k.live && !liveConns.has(key)) liveConns.set(key, k);
        }
      }
      const x = liveConns.get(connKey({ src: src ?? undefined, tgt: tgt ?? undefined }));
      return x === undefined ? undefined : originWhere(x.o);
    },
    import: (name) => {
      const o = c.imports.get(name);
      return o === undefined ? undefined : originWhere(o);
    },
    nodeConfiguration: (name) => {
      const n = winners.get(name);
      return n === undefined ? undefined : originWhere(n.o);
    },
  };
  const schedules: ComputedSchedule[] = [];
  const finish = (error: Diagnostic | undefined, flat?: FlatModel): ComposeResult => {
    let warnings = c.warnings;
    if (options.werror === true) warnings = warnings.map((w) => ({ ...w, severity: 'error' }));
    if (error !== undefined) return { flat: undefined, diagnostics: [...warnings, error], positions, schedules };
    return { flat: options.werror === true && warnings.length > 0 ? undefined : flat, diagnostics: warnings, positions, schedules };
  };
  try {
    let root: Reduced | undefined;
    for (const path of list) {
      const file = files[path];
      if (file === undefined) fail('file-not-found', {}, `cannot find usc file '${path}'`);
      const r = reduce({ file, prefix: [], system: file.system }, files);
      root = root === undefined ? r : merge(r, root);
    }
    if (root !== undefined) collect(root, '', files, c);
    applyRemovals(c);
    checkConfigTargets(c);
    resolveConfigs(c, resolved);
    const nodeWinners = resolveNodes(c);
    winners = nodeWinners;
    checkCatalogFree(c, nodeWinners);
    const flat = (): FlatModel => buildFlat(c, resolved, nodeWinners);
    runSchedules(c, resolved, flat(), options, schedules);
    const f = flat();
    // input files named by configs: relative to the file that set them (4.9)
    const fileOf = (w: Where | undefined): string | undefined => w?.file;
    return finish(
      undefined,
      options.catalog === undefined
        ? f
        : resolveFileConfigs(f, options.catalog, {
            configuration: (name, key) => fileOf(positions.configuration(name, key)),
            connection: (src, tgt) => fileOf(positions.connection(src, tgt)),
          }),
    );
  } catch (e) {
    if (e instanceof Stop) return finish(e.diag);
    throw e;
  }
}

/** 4.4: remove entries, deeper systems first. */
function applyRemovals(c: Collected): void {
  const kindRank = { blocks: 0, connections: 1, configurations: 2 };
  const order = [...c.removes].sort((a, b) => byDepthThenPath(a, b) || kindRank[a.kind] - kindRank[b.kind] || a.seq - b.seq);
  for (const r of order) {
    const p = r.from;
    const at = originWhere(r.o);
    if (r.kind === 'blocks') removeBlock(c, r.block as string, p, at);
    else if (r.kind === 'connections') {
      const x = c.conns.find((k) => k.live && k.src === r.src && k.tgt === r.tgt && isAtOrBelow(k.from, p));
      if (x === undefined) {
        fail(
          'remove-missing',
          at,
          `remove: no connection '${endText(r.src ?? null)}' -> '${endText(r.tgt ?? null)}' at or below this system`,
          connectionSubject(r.src ?? null, r.tgt ?? null),
        );
      }
      x.live = false;
    } else {
      const x = r.block as string;
      const entries = c.confs.filter((k) => k.live && k.block === x && isAtOrBelow(k.from, p));
      if (r.keys === undefined) {
        if (!entries.some((k) => Object.keys(k.config).length > 0)) {
          fail('remove-missing', at, `remove: block '${x}' has no configuration at or below this system`, { block: x });
        }
        for (const k of entries) k.live = false;
      } else {
        for (const key of r.keys) {
          let had = false;
          for (const k of entries) {
            if (key in k.config) {
              had = true;
              k.config = { ...k.config };
              delete k.config[key];
            }
          }
          if (!had) fail('remove-missing', at, `remove: block '${x}' has no configuration key '${key}' at or below this system`, { block: x, key });
        }
      }
    }
  }
}

function removeBlock(c: Collected, x: string, p: string, at: Where): void {
  const b = c.blocks.find((k) => k.live && k.fqn === x && isAtOrBelow(k.from, p));
  if (b === undefined) fail('remove-missing', at, `remove: no block '${x}' at or below this system`, { block: x });
  b.live = false;
  const stillHere = `block '${x}' was removed at ${formatPosition(at)} but is still referenced here`;
  type Ref = { seq: number; act: () => void };
  const refs: Ref[] = [];
  const below = (l: Live): boolean => isAtOrBelow(l.from, p);
  const valueRefs = (owner: Live, get: () => JsonValue, set: (v: JsonValue) => void): void => {
    let chainEntry = false;
    let other = false;
    hashRefs(get(), (ref, inChain) => {
      if (ref !== x) return;
      if (inChain && below(owner)) chainEntry = true;
      else other = true;
    });
    if (!chainEntry && !other) return;
    refs.push({
      seq: owner.seq,
      act: () => {
        if (other) fail('removed-ref', originWhere(owner.o, writtenRef(x, owner.from)), stillHere, { block: x });
        set(dropChainEntries(get(), x));
      },
    });
  };
  for (const k of c.confs) {
    if (!k.live) continue;
    if (k.block === x) refs.push({ seq: k.seq, act: () => (below(k) ? (k.live = false) : fail('removed-ref', originWhere(k.o), stillHere, { block: x })) });
    else
      valueRefs(
        k,
        () => k.config,
        (v) => (k.config = v as ConfigMap),
      );
  }
  for (const k of c.conns) {
    if (!k.live) continue;
    if (k.srcBlock === x || k.tgtBlock === x) {
      refs.push({ seq: k.seq, act: () => (below(k) ? (k.live = false) : fail('removed-ref', originWhere(k.o), stillHere, { block: x })) });
    } else
      valueRefs(
        k,
        () => k.config,
        (v) => (k.config = v as ConfigMap),
      );
  }
  for (const k of c.nodes)
    valueRefs(
      k,
      () => k.config,
      (v) => (k.config = v),
    );
  for (const s of c.scheds) {
    if (!s.live) continue;
    if (s.trig === x || s.blocks?.includes(x) === true) {
      refs.push({
        seq: s.seq,
        act: () => {
          if (!below(s)) fail('removed-ref', originWhere(s.o), stillHere, { block: x });
          if (s.trig === x) s.live = false;
          else s.blocks = s.blocks?.filter((n) => n !== x);
        },
      });
    } else if (s.options !== undefined)
      valueRefs(
        s,
        () => s.options as ConfigMap,
        (v) => (s.options = v as ConfigMap),
      );
  }
  refs.sort((a, b) => a.seq - b.seq);
  for (const r of refs) r.act();
}

/** 4.5: every live configuration entry names a live block. */
function checkConfigTargets(c: Collected): void {
  const blocks = new Set(c.blocks.filter((b) => b.live).map((b) => b.fqn));
  for (const k of c.confs) {
    if (k.live && !blocks.has(k.block)) fail('unknown-config-block', originWhere(k.o), `configuration of unknown block '${k.block}'`, { block: k.block });
  }
}

/** 4.5: per block and key, the value declared closest to the root. */
function resolveConfigs(c: Collected, resolved: Map<string, Map<string, { value: JsonValue; from: string; o: Origin }>>): void {
  for (const k of c.confs) {
    if (!k.live) continue;
    let m = resolved.get(k.block);
    if (m === undefined) resolved.set(k.block, (m = new Map()));
    for (const key of Object.keys(k.config)) {
      const cur = m.get(key);
      if (cur === undefined || pathDepth(k.from) < pathDepth(cur.from)) m.set(key, { value: k.config[key] as JsonValue, from: k.from, o: k.o });
    }
  }
}

/** 4.6: node configurations, the one closest to the root (then first path in byte order). */
function resolveNodes(c: Collected): Map<string, CNode> {
  const win = new Map<string, CNode>();
  for (const n of c.nodes) {
    const cur = win.get(n.name);
    if (cur === undefined) {
      win.set(n.name, n);
      continue;
    }
    const dn = pathDepth(n.from);
    const dc = pathDepth(cur.from);
    const later = dn < dc || (dn === dc && compareBytes(n.from, cur.from) < 0);
    const [winner, loser] = later ? [n, cur] : [cur, n];
    if (dn === dc && n.from !== cur.from && canonicalJson([loser.type, loser.config]) !== canonicalJson([winner.type, winner.config])) {
      c.warnings.push(
        diagnostic(
          'node-config-clash',
          '',
          `node configuration '${n.name}' is also declared in '${loser.from}'; the one from '${winner.from}' wins`,
          originWhere(loser.o),
          { node_config: n.name },
        ),
      );
    }
    win.set(n.name, winner);
  }
  return win;
}

/** 4.8, in its order. */
function checkCatalogFree(c: Collected, nodes: Map<string, CNode>): void {
  const blocks = new Set(c.blocks.filter((b) => b.live).map((b) => b.fqn));
  const conns = c.conns.filter((k) => k.live);
  for (const k of conns) {
    for (const [end, b] of [
      [k.src, k.srcBlock],
      [k.tgt, k.tgtBlock],
    ] as const) {
      if (b !== null && !blocks.has(b))
        fail('unknown-block', originWhere(k.o), `connection end '${end}': unknown block '${b}'`, connectionSubject(k.src, k.tgt, { block: b }));
    }
  }
  for (const owner of c.valued) {
    if (!owner.live) continue;
    const v = 'config' in owner ? owner.config : (owner.options ?? {});
    hashRefs(v as JsonValue, (ref) => {
      if (!blocks.has(ref)) {
        fail('unknown-block', originWhere(owner.o, writtenRef(ref, owner.from)), `reference '#${ref}': unknown block '${ref}'`, { block: ref });
      }
    });
  }
  const seen = new Map<string, CConn>();
  for (const k of conns) {
    const key = `${k.src ?? '\u0000'}\u0001${k.tgt ?? '\u0000'}`;
    const first = seen.get(key);
    if (first !== undefined) {
      fail(
        'duplicate-connection',
        originWhere(k.o),
        `duplicate connection '${endText(k.src)}' -> '${endText(k.tgt)}' (also declared at ${formatPosition(originWhere(first.o))})`,
        connectionSubject(k.src, k.tgt),
      );
    }
    seen.set(key, k);
  }
  const amp = (owner: Live, config: ConfigMap): void => {
    for (const key of Object.keys(config).sort(compareBytes)) {
      const v = config[key];
      if (typeof v === 'string' && v.startsWith('&') && !nodes.has(v.slice(1))) {
        fail('unknown-node-config', originWhere(owner.o, v), `unknown node configuration '${v}'`, { node_config: v.slice(1) });
      }
    }
  };
  for (const k of c.confs) if (k.live) amp(k, k.config);
  for (const k of conns) amp(k, k.config);
}

function buildFlat(c: Collected, resolved: Map<string, Map<string, { value: JsonValue; from: string }>>, nodes: Map<string, CNode>): FlatModel {
  const blocks = c.blocks.filter((b) => b.live).sort((a, b) => compareBytes(a.fqn, b.fqn));
  const configurations: FlatModel['configurations'] = [];
  for (const b of blocks) {
    const m = resolved.get(b.fqn);
    if (m === undefined || m.size === 0) continue;
    const config: ConfigMap = {};
    const from: Record<string, string> = {};
    for (const [k, r] of m) {
      config[k] = r.value;
      from[k] = r.from;
    }
    configurations.push({ name: b.fqn, config, from });
  }
  const cmpEnd = (a: string | null, b: string | null): number => (a === b ? 0 : a === null ? -1 : b === null ? 1 : compareBytes(a, b));
  const connections: FlatConnection[] = c.conns
    .filter((k) => k.live)
    .map((k) => {
      const type = k.type ?? (k.bothPorts ? 'ubx/lfds_cyclic' : undefined);
      const out: FlatConnection = { src: k.src, tgt: k.tgt, config: k.config, from: k.from };
      if (type !== undefined) out.type = type;
      return out;
    })
    .sort((a, b) => cmpEnd(a.src, b.src) || cmpEnd(a.tgt, b.tgt));
  const node_configurations: FlatModel['node_configurations'] = {};
  for (const name of [...nodes.keys()].sort(compareBytes)) {
    const n = nodes.get(name) as CNode;
    node_configurations[name] = { type: n.type, config: n.config, from: n.from };
  }
  return {
    version: 1,
    imports: [...c.imports.keys()].sort(compareBytes),
    blocks: blocks.map((b) => ({ name: b.fqn, type: b.type, from: b.from })),
    node_configurations,
    configurations,
    connections,
  };
}

/** 4.7: computed schedules become configurations of their trig at the declaring level. */
function runSchedules(
  c: Collected,
  resolved: Map<string, Map<string, { value: JsonValue; from: string; o: Origin }>>,
  flat: FlatModel,
  options: ComposeOptions,
  computed: ComputedSchedule[],
): void {
  const liveBlocks = c.blocks.filter((b) => b.live);
  const byName = new Map(liveBlocks.map((b) => [b.fqn, b]));
  const parentOf = (a: string): string => (a.includes('/') ? a.slice(0, a.lastIndexOf('/')) : '');
  // Indexes built once: blocks by declaring path, the child mounts of each
  // path, and for each path the connections whose two ends are both at or
  // below it (filed under the common ancestor of the ends and its ancestors).
  const byFrom = new Map<string, CBlock[]>();
  const children = new Map<string, Set<string>>();
  for (const b of liveBlocks) {
    const here = byFrom.get(b.from);
    if (here === undefined) byFrom.set(b.from, [b]);
    else here.push(b);
  }
  for (const f of byFrom.keys()) {
    for (let child = f; child !== ''; child = parentOf(child)) {
      const parent = parentOf(child);
      let set = children.get(parent);
      if (set === undefined) children.set(parent, (set = new Set()));
      if (set.has(child)) break;
      set.add(child);
    }
  }
  const common = (a: string, b: string): string => {
    while (!isAtOrBelow(b, a)) a = parentOf(a);
    return a;
  };
  const connsAt = new Map<string, CConn[]>();
  for (const k of c.conns) {
    if (!k.live || k.srcBlock === null || k.tgtBlock === null) continue;
    const a = byName.get(k.srcBlock);
    const b = byName.get(k.tgtBlock);
    if (a === undefined || b === undefined) continue;
    for (let p = common(a.from, b.from); ; p = parentOf(p)) {
      const list = connsAt.get(p);
      if (list === undefined) connsAt.set(p, [k]);
      else list.push(k);
      if (p === '') break;
    }
  }
  const confsOf = new Map<string, CConf[]>();
  for (const k of c.confs) {
    if (!k.live) continue;
    const list = confsOf.get(k.block);
    if (list === undefined) confsOf.set(k.block, [k]);
    else list.push(k);
  }
  for (const s of [...c.scheds].filter((x) => x.live).sort(byDepthThenPath)) {
    const at = originWhere(s.o);
    const p = s.from;
    if (!byName.has(s.trig)) fail('schedule-trig', at, `schedule: unknown trig block '${s.trig}'`, { block: s.trig });
    const prefix = `schedule of '${s.trig}': `;
    if (s.plugin !== 'dataflow' && options.plugins?.[s.plugin] === undefined) {
      fail('schedule-plugin', at, `schedule plugin '${s.plugin}' not found (plugin path: ${(options.pluginPath ?? []).join(':')})`, { block: s.trig });
    }
    let nodes: string[];
    if (s.blocks !== undefined) {
      nodes = [...new Set(s.blocks)];
      for (const n of nodes) if (!byName.has(n)) fail('schedule-block', at, `${prefix}unknown block '${n}'`, { block: s.trig });
    } else {
      nodes = (byFrom.get(p) ?? [])
        .filter((b) => {
          const k = kindOf(b.type, options.catalog);
          return !k.iblock && !k.attrs.includes('trigger') && !k.attrs.includes('active');
        })
        .map((b) => b.fqn);
      for (const m of [...(children.get(p) ?? [])].sort(compareBytes)) {
        const trigs = (byFrom.get(m) ?? []).filter((b) => b.type === 'ubx/trig');
        if (trigs.length !== 1) {
          const how = trigs.length === 0 ? 'no' : 'several';
          fail('schedule-subsystem', at, `${prefix}subsystem '${m}' has ${how} ubx/trig at its top level; list the blocks to schedule in 'blocks'`, {
            block: s.trig,
          });
        }
        nodes.push((trigs[0] as CBlock).fqn);
      }
    }
    const nodeSet = new Set(nodes);
    const nodeFroms = new Map<string, string[]>();
    for (const n of nodes) {
      const f = (byName.get(n) as CBlock).from;
      nodeFroms.set(f, [...(nodeFroms.get(f) ?? []), n]);
    }
    const owner = (x: string): string | undefined => {
      if (nodeSet.has(x)) return x;
      const b = byName.get(x);
      if (b === undefined || b.from === p || !isAtOrBelow(b.from, p)) return undefined;
      for (let a = b.from; a !== p && a !== ''; a = parentOf(a)) {
        const here = nodeFroms.get(a);
        if (here !== undefined) return here.length === 1 ? here[0] : undefined;
      }
      return undefined;
    };
    const edges: [string, string][] = [];
    for (const k of connsAt.get(p) ?? []) {
      const a = owner(k.srcBlock as string);
      const b = owner(k.tgtBlock as string);
      if (a !== undefined && b !== undefined && a !== b) edges.push([a, b]);
    }
    let answer: Record<string, JsonValue>;
    if (s.plugin === 'dataflow') {
      const r = dataflow(nodes, edges);
      for (const [m, n] of r.ignored) {
        c.warnings.push(diagnostic('schedule-cycle', '', `${prefix}cycle: ignoring edge '${m}' -> '${n}'`, at, { block: s.trig }));
      }
      answer = { chain0: r.chain0 };
    } else {
      answer = callPlugin(s, flat, options, at, byName);
    }
    computed.push({ trig: s.trig, from: p, plugin: s.plugin, chains: answer });
    let m = resolved.get(s.trig);
    if (m === undefined) resolved.set(s.trig, (m = new Map()));
    for (const key of Object.keys(answer).sort(compareBytes)) {
      const explicit = (confsOf.get(s.trig) ?? []).some((k) => k.from === p && key in k.config);
      if (explicit) {
        c.warnings.push(
          diagnostic('duplicate-config-key', '', `configuration key '${key}' of block '${s.trig}' is set twice in one system; the first wins`, at, {
            block: s.trig,
            key,
          }),
        );
        continue;
      }
      const cur = m.get(key);
      if (cur === undefined || pathDepth(cur.from) > pathDepth(p)) m.set(key, { value: answer[key] as JsonValue, from: p, o: s.o });
    }
  }
}

function callPlugin(s: CSched, flat: FlatModel, options: ComposeOptions, at: Where, blocks: Map<string, CBlock>): Record<string, JsonValue> {
  const plugin = options.plugins?.[s.plugin] as SchedulePlugin;
  const request: ScheduleRequest = { trig: s.trig, plugin: s.plugin, from: s.from };
  if (s.blocks !== undefined) request.blocks = s.blocks;
  if (s.options !== undefined) request.options = s.options;
  let answer: unknown;
  try {
    answer = plugin({ system: flat, request });
  } catch (e) {
    if (e instanceof SchedulePluginError) fail('schedule-plugin', at, `schedule plugin '${s.plugin}' ${e.message}`, { block: s.trig });
    fail('schedule-plugin', at, `schedule plugin '${s.plugin}' failed: ${e instanceof Error ? e.message : String(e)}`, { block: s.trig });
  }
  const problem = scheduleProblem(answer, blocks);
  if (problem !== undefined) fail('schedule-plugin', at, `schedule plugin '${s.plugin}' answered an invalid schedule: ${problem}`, { block: s.trig });
  return answer as Record<string, JsonValue>;
}

/** What is wrong with a plugin's answer (rule book section 5), or undefined. */
function scheduleProblem(answer: unknown, blocks: Map<string, CBlock>): string | undefined {
  const isObj = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);
  if (!isObj(answer)) return 'expected an object of chains';
  for (const key of Object.keys(answer).sort(compareBytes)) {
    if (!/^chain[0-9]+$/.test(key)) return `unexpected key '${key}'`;
    const list = answer[key];
    const entries = Array.isArray(list) ? list : isObj(list) && Object.keys(list).length === 0 ? [] : undefined;
    if (entries === undefined) return `${key}: expected a list`;
    for (const [i, e] of entries.entries()) {
      const at = `${key}[${i}]`;
      if (!isObj(e)) return `${at}: expected an object`;
      for (const k of Object.keys(e).sort(compareBytes)) if (!['b', 'num_steps', 'every'].includes(k)) return `${at}: unexpected key '${k}'`;
      if (e['b'] === undefined) return `${at}: missing key 'b'`;
      const b = e['b'];
      if (typeof b !== 'string' || !b.startsWith('#')) return `${at}.b: expected "#block"`;
      if (!blocks.has(b.slice(1))) return `${at}.b: unknown block '${b.slice(1)}'`;
      for (const k of ['num_steps', 'every']) if (e[k] !== undefined && typeof e[k] !== 'number') return `${at}.${k}: expected a number`;
    }
  }
  return undefined;
}
