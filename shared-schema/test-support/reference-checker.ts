// A reference checker for flat models, written straight from
// docs/composition-rules.md and sharing no code with compose(): it walks the
// systems as read (usc-reader's ModelFiles: data, no flattening) and states
// the properties that are easy to say on their own. The differential tests
// run it over every flat model they make, so a bug that compose() and the
// Lua flattener share (the vectors' expected files were once the Lua
// flattener's output) is still caught when it breaks one of these:
//   - imports are the sorted union of every collected system's (section 6);
//   - the live blocks are the declared ones less the removed ones (4.3, 4.4);
//   - per block and key the value closest to the root wins (4.5, 4.7);
//   - a removed block leaves no reference: no connection, chain entry,
//     `#ref` or configuration names it (4.4);
//   - every connection end names a live block (4.8).
import type { JsonValue } from '../src/canonical.js';
import type { FlatModel } from '../src/flat.js';
import type { System } from '../src/system.js';
import type { ModelFiles } from '../src/usc-reader.js';

/** One system as collected: where it is mounted (P) and the file it was declared in (for its `load` paths). */
interface Placed {
  system: System;
  path: string;
  file: string;
}

/** A configuration key as some system declares it. */
interface KeyDecl {
  block: string;
  key: string;
  path: string;
  value: JsonValue;
}

/** What the walk over the declared systems finds. */
interface Declared {
  imports: Set<string>;
  /** fqn -> type and from, the first declaration at that fqn (the weak merge's winner). */
  blocks: Map<string, { type: string; from: string }>;
  keys: KeyDecl[];
  removedBlocks: { block: string; path: string }[];
  removedKeys: { block: string; path: string; keys: string[] | undefined }[];
  /** Schedules: a computed value of the trig's chain keys, declared at the schedule's path. */
  schedules: { trig: string; path: string }[];
}

const join = (p: string, n: string): string => (p === '' ? n : `${p}/${n}`);
const depth = (p: string): number => (p === '' ? 0 : p.split('/').length);
const atOrBelow = (q: string, p: string): boolean => p === '' || q === p || q.startsWith(`${p}/`);
const byteOrder = (a: string, b: string): number => Buffer.compare(Buffer.from(a, 'utf8'), Buffer.from(b, 'utf8'));
const blockOf = (end: string): string => (end.includes('.') ? end.slice(0, end.indexOf('.')) : end);

/** V with every `#R` string rewritten to `#` + join(P, R) (rule book 3). */
function rewrite(v: JsonValue, p: string): JsonValue {
  if (typeof v === 'string') return v.startsWith('#') ? `#${join(p, v.slice(1))}` : v;
  if (Array.isArray(v)) return v.map((x) => rewrite(x, p));
  if (v !== null && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, rewrite(x, p)]));
  return v;
}

/** V as JSON with object keys sorted, so that key order does not matter. */
function canonical(v: JsonValue): string {
  if (Array.isArray(v)) return `[${v.map(canonical).join(',')}]`;
  if (v !== null && typeof v === 'object') {
    return `{${Object.keys(v)
      .sort(byteOrder)
      .map((k) => `${JSON.stringify(k)}:${canonical(v[k] as JsonValue)}`)
      .join(',')}}`;
  }
  return JSON.stringify(v);
}

/** V without the list elements that are tables whose `b` is `#X` for a removed X (chain entries, 4.4). */
function withoutEntries(v: JsonValue, removed: ReadonlySet<string>): JsonValue {
  const names = (x: JsonValue): boolean =>
    x !== null && typeof x === 'object' && !Array.isArray(x) && typeof x['b'] === 'string' && x['b'].startsWith('#') && removed.has(x['b'].slice(1));
  if (Array.isArray(v)) return v.filter((x) => !names(x)).map((x) => withoutEntries(x, removed));
  if (v !== null && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, withoutEntries(x, removed)]));
  return v;
}

/** Every string anywhere inside V. */
function strings(v: unknown, out: string[] = []): string[] {
  if (typeof v === 'string') out.push(v);
  else if (Array.isArray(v)) for (const x of v) strings(x, out);
  else if (v !== null && typeof v === 'object') for (const x of Object.values(v)) strings(x, out);
  return out;
}

/** A mount's system and file: a `load` resolved through the declaring file's loads, or an inline system (same file). */
function mounted(m: { load?: string; system?: System }, file: string, files: ModelFiles): { system: System; file: string } | undefined {
  if (m.load === undefined) return m.system === undefined ? undefined : { system: m.system, file };
  const to = files[file]?.loads[m.load];
  const f = to === undefined ? undefined : files[to];
  return f === undefined ? undefined : { system: f.system, file: f.path };
}

/** A system's mounts: [name or undefined (unnamed), mount] in declared order. */
function mountsOf(s: System): [string | undefined, { load?: string; system?: System }][] {
  const subs = s.subsystems;
  if (subs === undefined) return [];
  if (Array.isArray(subs)) return subs.map((m) => [m.name, 'load' in m ? { load: m.load } : { system: m.system }]);
  return Object.entries(subs).map(([n, m]) => [n, 'load' in m && typeof m.load === 'string' ? { load: m.load } : { system: m as System }]);
}

/**
 * The systems merged at one path, strongest first: a system, then its
 * unnamed mounts in order, each followed by its own (4.1: the parent beats
 * its unnamed mounts, an earlier one beats a later one).
 */
function group(s: System, file: string, path: string, files: ModelFiles): Placed[] {
  const out: Placed[] = [{ system: s, path, file }];
  for (const [name, m] of mountsOf(s)) {
    if (name !== undefined) continue;
    const sub = mounted(m, file, files);
    if (sub !== undefined) out.push(...group(sub.system, sub.file, path, files));
  }
  return out;
}

function collect(members: Placed[], files: ModelFiles, d: Declared): void {
  const path = (members[0] as Placed).path;
  const named = new Map<string, { system: System; file: string }>();
  for (const { system: s, file } of members) {
    for (const i of s.imports ?? []) d.imports.add(i);
    for (const b of s.blocks ?? []) {
      const fqn = join(path, b.name);
      if (!d.blocks.has(fqn)) d.blocks.set(fqn, { type: b.type, from: path });
    }
    for (const c of s.configurations ?? []) {
      for (const [key, value] of Object.entries(c.config)) d.keys.push({ block: join(path, c.name), key, path, value: rewrite(value, path) });
    }
    for (const r of s.remove?.blocks ?? []) d.removedBlocks.push({ block: join(path, r), path });
    for (const r of s.remove?.configurations ?? []) d.removedKeys.push({ block: join(path, r.name), path, keys: r.keys });
    for (const sc of s.schedules ?? []) d.schedules.push({ trig: join(path, sc.trig), path });
    // named mounts: by name, the strongest declaration wins whole (4.1)
    for (const [name, m] of mountsOf(s)) {
      if (name === undefined || named.has(name)) continue;
      const sub = mounted(m, file, files);
      if (sub !== undefined) named.set(name, sub);
    }
  }
  for (const name of [...named.keys()].sort(byteOrder)) {
    const sub = named.get(name) as { system: System; file: string };
    collect(group(sub.system, sub.file, join(path, name), files), files, d);
  }
}

/** Whether a remove.configurations entry takes key K of block B declared at Q. */
function keyRemoved(d: Declared, decl: KeyDecl): boolean {
  return d.removedKeys.some((r) => r.block === decl.block && atOrBelow(decl.path, r.path) && (r.keys === undefined || r.keys.includes(decl.key)));
}

/**
 * The problems of `flat` as the flat model of `roots` (later files win,
 * 4.2), read into `files`; empty when it has every property above.
 * `fileKeys`: config keys whose values name input files (4.9 rewrites
 * them), whose values are not compared.
 */
export function referenceProblems(roots: readonly string[], files: ModelFiles, flat: FlatModel, fileKeys: ReadonlySet<string> = new Set()): string[] {
  const d: Declared = { imports: new Set(), blocks: new Map(), keys: [], removedBlocks: [], removedKeys: [], schedules: [] };
  const members = [...roots].reverse().flatMap((r) => {
    const f = files[r];
    return f === undefined ? [] : group(f.system, f.path, '', files);
  });
  if (members.length > 0) collect(members, files, d);
  const problems: string[] = [];

  // imports: unique, byte order, from every collected system (6)
  const imports = [...d.imports].sort(byteOrder);
  if (JSON.stringify(flat.imports) !== JSON.stringify(imports))
    problems.push(`imports ${JSON.stringify(flat.imports)}, expected the sorted union ${JSON.stringify(imports)}`);

  // blocks: the declared ones less the removed ones, each with its declaration's type and from
  const removed = new Set(d.removedBlocks.map((r) => r.block));
  const live = new Map(flat.blocks.map((b) => [b.name, b]));
  for (const [fqn, b] of d.blocks) {
    const got = live.get(fqn);
    if (removed.has(fqn)) {
      if (got !== undefined) problems.push(`block '${fqn}' is removed but in the flat model`);
    } else if (got === undefined) problems.push(`block '${fqn}' is declared and not removed but missing`);
    else if (got.type !== b.type || got.from !== b.from) problems.push(`block '${fqn}' is ${got.type} from '${got.from}', declared ${b.type} from '${b.from}'`);
  }
  for (const b of flat.blocks) if (!d.blocks.has(b.name)) problems.push(`block '${b.name}' is declared nowhere`);

  // closest to the root wins, per block and key (4.5; a computed schedule is a value at its schedule's path, 4.7)
  const surviving = d.keys.filter((k) => live.has(k.block) && !keyRemoved(d, k));
  const flatConfig = new Map(flat.configurations.map((c) => [c.name, c]));
  for (const c of flat.configurations) {
    if (!live.has(c.name)) problems.push(`configuration of '${c.name}', which is no live block`);
    for (const [key, value] of Object.entries(c.config)) {
      const from = c.from[key];
      const decls = surviving.filter((k) => k.block === c.name && k.key === key);
      const computed = /^chain[0-9]+$/.test(key) && d.schedules.some((s) => s.trig === c.name && s.path === from);
      if (from === undefined) {
        problems.push(`'${c.name}' key '${key}' has no from`);
        continue;
      }
      const there = decls.filter((k) => k.path === from);
      if (there.length === 0 && !computed) problems.push(`'${c.name}' key '${key}' is from '${from}', where no surviving entry sets it`);
      const closer = decls.find((k) => depth(k.path) < depth(from));
      if (closer !== undefined) problems.push(`'${c.name}' key '${key}' is from '${from}' but '${closer.path}' (closer to the root) sets it`);
      // At one path the strongest entry wins: the first collected (a later command-line file, a parent
      // before its unnamed mounts, the first of one list: 4.1, 4.2, 4.5).
      const winner = there[0];
      // (its chain entries naming a removed block gone: 4.4)
      const expected = winner === undefined ? undefined : canonical(withoutEntries(winner.value, removed));
      if (!fileKeys.has(key) && expected !== undefined && !computed && expected !== canonical(value)) {
        problems.push(`'${c.name}' key '${key}' is ${canonical(value)}, but the strongest entry at '${from}' sets ${expected}`);
      }
    }
  }
  for (const k of surviving) {
    if (flatConfig.get(k.block)?.config[k.key] === undefined) problems.push(`'${k.block}' key '${k.key}' is set at '${k.path}' and not removed, but missing`);
  }

  // a removed block leaves no reference (4.4)
  const refs = [
    ...flat.configurations.map((c) => ({ where: `configuration of '${c.name}'`, v: c.config })),
    ...Object.entries(flat.node_configurations).map(([n, c]) => ({ where: `node configuration '${n}'`, v: c.config })),
    ...flat.connections.map((c) => ({ where: `connection '${c.src}' -> '${c.tgt}'`, v: c.config })),
  ];
  for (const x of removed) {
    if (flatConfig.has(x)) problems.push(`removed block '${x}' still has a configuration`);
    for (const c of flat.connections) {
      if ((c.src !== null && blockOf(c.src) === x) || (c.tgt !== null && blockOf(c.tgt) === x))
        problems.push(`removed block '${x}' is still connected: '${c.src}' -> '${c.tgt}'`);
    }
    for (const r of refs) if (strings(r.v).includes(`#${x}`)) problems.push(`removed block '${x}' is still referenced in the ${r.where}`);
  }

  // every connection end names a live block (4.8)
  for (const c of flat.connections) {
    for (const end of [c.src, c.tgt]) if (end !== null && !live.has(blockOf(end))) problems.push(`connection end '${end}' names no live block`);
  }
  return problems;
}
