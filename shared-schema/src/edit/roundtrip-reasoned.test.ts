// Random commands on the examples, each checked against a flat model
// computed without the code under test: the flat model before the edit,
// changed as the rule book says the edit changes it (per command kind:
// setConfig X on block B changes only B's key X, from the root; a deleted
// block takes its configuration, its connections and its chain entries
// with it; a rename renames every reference; ...). What is compared is
// compose(read(write(apply(command)))): the export read back, so the
// writer, the reader and compose() all have to agree with the reasoning.
// A refused command must leave the document exactly as it was.
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { canonicalJson, type JsonValue } from '../canonical.js';
import { CatalogSchema, type Catalog } from '../catalog.js';
import { compose } from '../compose.js';
import type { FlatConnection, FlatModel } from '../flat.js';
import { nodeFiles } from '../node/files.js';
import type { System } from '../system.js';
import { readModel, type ModelFiles } from '../usc-reader.js';
import { fileConfigKeys } from '../../test-support/file-config-keys.js';
import { referenceProblems } from '../../test-support/reference-checker.js';
import { applyCommand, type SingleCommand } from './commands.js';
import { documentText, openDocument } from './document.js';

const examples = resolve(dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog: Catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(examples, 'catalog.json'), 'utf8')));
const fileKeys = fileConfigKeys(join(examples, 'catalog.json'));
const systems = ['composition', 'flat/pid', 'flat/random'].flatMap((d) =>
  readdirSync(join(examples, d))
    .filter((f) => f.endsWith('.usc') && f !== 'deploy.usc')
    .map((f) => `${d}/${f}`),
);

/* The reasoning: each function maps the flat model before a command to the one the rule book says follows. */

const byName = <T extends { name: string }>(xs: T[]): T[] => [...xs].sort((a, b) => (a.name < b.name ? -1 : a.name > b.name ? 1 : 0));
const endKey = (e: string | null): string => (e === null ? '' : `\u0001${e}`);
const byEnds = (cs: FlatConnection[]): FlatConnection[] =>
  [...cs].sort((a, b) => {
    const x = `${endKey(a.src)}\u0000${endKey(a.tgt)}`;
    const y = `${endKey(b.src)}\u0000${endKey(b.tgt)}`;
    return x < y ? -1 : x > y ? 1 : 0;
  });
const blockOf = (end: string | null): string | null => (end === null ? null : end.includes('.') ? end.slice(0, end.indexOf('.')) : end);
const clone = (f: FlatModel): FlatModel => JSON.parse(JSON.stringify(f)) as FlatModel;

/** Every string of V mapped by `f` (a `#ref` rename), lists of chain entries naming a dropped block filtered. */
function mapRefs(v: JsonValue, rename: (block: string) => string | undefined): JsonValue {
  if (typeof v === 'string') {
    if (!v.startsWith('#')) return v;
    const to = rename(v.slice(1));
    return to === undefined ? v : `#${to}`;
  }
  if (Array.isArray(v)) {
    return v
      .filter(
        (x) =>
          !(x !== null && typeof x === 'object' && !Array.isArray(x) && typeof x['b'] === 'string' && x['b'].startsWith('#') && rename(x['b'].slice(1)) === ''),
      )
      .map((x) => mapRefs(x, rename));
  }
  if (v !== null && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, mapRefs(x, rename)]));
  return v;
}

/** The flat model with every block name (and reference) mapped by `rename` ('' = the block is gone). */
function renamed(before: FlatModel, rename: (block: string) => string | undefined, from: (path: string) => string = (p) => p): FlatModel {
  const to = (n: string): string => rename(n) ?? n;
  const end = (e: string | null): string | null => {
    if (e === null) return null;
    const b = blockOf(e) as string;
    return `${to(b)}${e.slice(b.length)}`;
  };
  const gone = (n: string | null): boolean => n !== null && rename(n) === '';
  return {
    ...before,
    blocks: byName(before.blocks.filter((b) => !gone(b.name)).map((b) => ({ ...b, name: to(b.name), from: from(b.from) }))),
    configurations: byName(
      before.configurations
        .filter((c) => !gone(c.name))
        .map((c) => ({
          name: to(c.name),
          config: mapRefs(c.config, rename) as Record<string, JsonValue>,
          from: Object.fromEntries(Object.entries(c.from).map(([k, p]) => [k, from(p)])),
        })),
    ),
    connections: byEnds(
      before.connections
        .filter((c) => !gone(blockOf(c.src)) && !gone(blockOf(c.tgt)))
        .map((c) => ({ ...c, src: end(c.src), tgt: end(c.tgt), config: mapRefs(c.config, rename) as Record<string, JsonValue>, from: from(c.from) })),
    ),
    node_configurations: Object.fromEntries(
      Object.entries(before.node_configurations).map(([n, c]) => [n, { ...c, config: mapRefs(c.config, rename), from: from(c.from) }]),
    ),
  };
}

const moduleOf = (type: string): string | undefined => catalog.blocks.find((b) => b.type === type)?.module;
const withImport = (f: FlatModel, module: string | undefined): FlatModel =>
  module === undefined || f.imports.includes(module) ? f : { ...f, imports: [...f.imports, module].sort() };

/** Whether a model's files declare schedules: a computed chain follows the structure, which the reasoning below does not recompute. */
const hasSchedules = (files: ModelFiles): boolean => Object.values(files).some((f) => JSON.stringify(f.system).includes('"schedules"'));

type Expect = (before: FlatModel, c: SingleCommand) => FlatModel | undefined;

const depth = (p: string): number => (p === '' ? 0 : p.split('/').length);

/** `sub` mounted at `at` beside `before` (3, 4.3): its names, ends, `#refs` and froms prefixed; node configurations by 4.6. */
function mounted(before: FlatModel, sub: FlatModel, at: string): FlatModel {
  const join = (p: string): string => (p === '' ? at : `${at}/${p}`);
  const moved = renamed(sub, (n) => join(n), join);
  const nodes = { ...before.node_configurations };
  for (const [n, c] of Object.entries(moved.node_configurations)) {
    const had = nodes[n];
    if (had === undefined || depth(c.from) < depth(had.from) || (depth(c.from) === depth(had.from) && c.from < had.from)) nodes[n] = c;
  }
  return {
    ...before,
    imports: [...new Set([...before.imports, ...sub.imports])].sort(),
    blocks: byName([...before.blocks, ...moved.blocks]),
    configurations: byName([...before.configurations, ...moved.configurations]),
    connections: byEnds([...before.connections, ...moved.connections]),
    node_configurations: nodes,
  };
}

/** The reasoned result per command kind; undefined: this kind's result is not reasoned for this model. `pipeline`: the flat model of composition/pipeline.usc alone. */
function expectation(scheduled: boolean, pipeline?: FlatModel): Partial<Record<SingleCommand['kind'], Expect>> {
  const structural = <T extends Expect>(e: T): T | undefined => (scheduled ? undefined : e);
  return {
    // a mounted file: its own flat model, prefixed with the mount name, beside the root's (4.3)
    mount: structural((before, c) => (c.kind === 'mount' && pipeline !== undefined ? mounted(before, pipeline, c.name) : undefined)),
    // the root's own value wins (depth 0, section 4.5): only that key changes
    setConfig: (before, c) => {
      if (c.kind !== 'setConfig') return undefined;
      const f = clone(before);
      const entry = f.configurations.find((x) => x.name === c.block);
      if (entry === undefined) f.configurations = byName([...f.configurations, { name: c.block, config: { [c.key]: c.value }, from: { [c.key]: '' } }]);
      else {
        entry.config[c.key] = c.value;
        entry.from[c.key] = '';
      }
      return f;
    },
    // an inherited value cleared is removed at the root (4.4: every entry at or below): the key is gone
    clearConfig: (before, c) => {
      if (c.kind !== 'clearConfig') return undefined;
      const f = clone(before);
      const entry = f.configurations.find((x) => x.name === c.block);
      if (entry === undefined) return undefined;
      delete entry.config[c.key];
      delete entry.from[c.key];
      if (Object.keys(entry.config).length === 0) f.configurations = f.configurations.filter((x) => x !== entry);
      return f;
    },
    // a new block at the root: the block, its module imported (6), nothing else
    addBlock: structural((before, c) =>
      c.kind !== 'addBlock' || c.name === undefined
        ? undefined
        : withImport({ ...before, blocks: byName([...before.blocks, { name: c.name, type: c.type, from: '' }]) }, moduleOf(c.type)),
    ),
    // a deleted block (own, or inherited by a remove entry: 4.4) takes its configuration, its connections and chain entries with it
    deleteBlock: structural((before, c) => (c.kind === 'deleteBlock' ? renamed(before, (n) => (n === c.name ? '' : undefined)) : undefined)),
    // a renamed block: every reference follows
    renameBlock: structural((before, c) => (c.kind === 'renameBlock' ? renamed(before, (n) => (n === c.name ? c.to : undefined)) : undefined)),
    // a renamed mount: every fqn and `from` under it follows (3, 4.3)
    renameMount: structural((before, c) => {
      if (c.kind !== 'renameMount') return undefined;
      const under = (p: string): string | undefined => (p === c.name ? c.to : p.startsWith(`${c.name}/`) ? `${c.to}${p.slice(c.name.length)}` : undefined);
      return renamed(
        before,
        (n) => under(n),
        (p) => under(p) ?? p,
      );
    }),
    // an unmounted subsystem: everything from at or below it goes, and the root's references into it; its
    // imports go unless a system still collected has them (6): the reference checker, run on every result, holds that
    // (imports: undefined here)
    unmount: structural((before, c) => {
      if (c.kind !== 'unmount') return undefined;
      const below = (n: string): boolean => n === c.name || n.startsWith(`${c.name}/`);
      const f = renamed(before, (n) => (before.blocks.some((b) => b.name === n && below(b.from)) ? '' : undefined));
      return { ...f, imports: [], node_configurations: Object.fromEntries(Object.entries(f.node_configurations).filter(([, n]) => !below(n.from))) };
    }),
    // a connection between two ports: lfds_cyclic by default (6), its module imported
    connect: structural((before, c) => {
      if (c.kind !== 'connect') return undefined;
      const conn: FlatConnection = { src: c.src, tgt: c.tgt, type: 'ubx/lfds_cyclic', config: {}, from: '' };
      return withImport({ ...before, connections: byEnds([...before.connections, conn]) }, moduleOf('ubx/lfds_cyclic'));
    }),
    // an exported port: a connection with no tgt to an iblock of the type (an mqueue by default), its module imported
    exportPort: structural((before, c) => {
      if (c.kind !== 'exportPort') return undefined;
      const type = c.type ?? 'ubx/mqueue';
      return withImport({ ...before, connections: byEnds([...before.connections, { src: c.src, tgt: null, type, config: {}, from: '' }]) }, moduleOf(type));
    }),
    // a root connection's config set, its type left to the default: only that connection changes
    setConnection: (before, c) => {
      if (c.kind !== 'setConnection' || c.type !== undefined) return undefined;
      const f = clone(before);
      const conn = f.connections.find((x) => x.src === c.src && x.tgt === c.tgt && x.from === '');
      if (conn === undefined || conn.src === null || conn.tgt === null || !conn.src.includes('.') || !conn.tgt.includes('.')) return undefined;
      conn.config = c.config ?? {};
      conn.type = 'ubx/lfds_cyclic';
      return f;
    },
    // a root node configuration no other system declares: it is gone
    removeNodeConfig: (before, c) => {
      if (c.kind !== 'removeNodeConfig') return undefined;
      const rest = { ...before.node_configurations };
      delete rest[c.name];
      return { ...before, node_configurations: rest };
    },
    deleteConnection: structural((before, c) =>
      c.kind === 'deleteConnection' ? { ...before, connections: before.connections.filter((x) => !(x.src === c.src && x.tgt === c.tgt)) } : undefined,
    ),
    // an explicit chain at the root: the trig's chain value is exactly the entries given
    setChain: (before, c) => {
      if (c.kind !== 'setChain') return undefined;
      const value = c.items.map((i) => ({ b: `#${i.block}`, num_steps: i.num_steps, ...(i.every !== undefined ? { every: i.every } : {}) }));
      return expectation(scheduled).setConfig?.(before, { kind: 'setConfig', block: c.trig, key: c.chain ?? 'chain0', value });
    },
    // node configurations: the root's one wins (depth 0, 4.6)
    addNodeConfig: (before, c) =>
      c.kind === 'addNodeConfig'
        ? { ...before, node_configurations: { ...before.node_configurations, [c.name]: { type: c.type, config: c.config, from: '' } } }
        : undefined,
    setNodeConfig: (before, c) => {
      if (c.kind !== 'setNodeConfig') return undefined;
      const now = before.node_configurations[c.name];
      if (now === undefined) return undefined;
      return {
        ...before,
        node_configurations: { ...before.node_configurations, [c.name]: { type: c.type ?? now.type, config: c.config ?? now.config, from: '' } },
      };
    },
    useNodeConfig: (before, c) =>
      c.kind === 'useNodeConfig'
        ? expectation(scheduled).setConfig?.(before, { kind: 'setConfig', block: c.block, key: c.key, value: `&${c.name}` })
        : undefined,
  };
}

/* Random commands over what the flat model has (a fixed seed). */

function random(seed: number): <T>(xs: readonly T[]) => T | undefined {
  let s = seed;
  return <T>(xs: readonly T[]): T | undefined => {
    s = (s * 1103515245 + 12345) % 2 ** 31;
    return xs.length === 0 ? undefined : xs[s % xs.length];
  };
}

/** The inline systems a system mounts. */
function inlineMounts(s: System): System[] {
  const subs = s.subsystems;
  if (Array.isArray(subs)) return subs.flatMap((m) => ('system' in m ? [m.system] : []));
  return Object.values(subs ?? {}).flatMap((m) => ('load' in m ? [] : [m as System]));
}

/** Whether a system other than the root declares node configuration `name` (then that one holds when the root's goes). */
function declaredElsewhere(files: ModelFiles, name: string, rootPath: string): boolean {
  const has = (s: System): boolean => name in (s.node_configurations ?? {}) || inlineMounts(s).some(has);
  return Object.values(files).some((f) => (f.path === rootPath ? inlineMounts(f.system).some(has) : has(f.system)));
}

function candidates(flat: FlatModel, root: System, files: ModelFiles, path: string, pick: ReturnType<typeof random>, n: number): SingleCommand[] {
  const out: SingleCommand[] = [];
  const scalarKeys = (type: string): string[] =>
    (catalog.blocks.find((b) => b.type === type)?.configs ?? [])
      .filter((c) => c.max === 1 && c.file !== true && (c.type === 'double' || c.type === 'int'))
      .map((c) => c.name);
  const block = pick(flat.blocks);
  const mounts = Object.keys(Array.isArray(root.subsystems) ? {} : (root.subsystems ?? {}));
  const mount = pick(mounts);
  const conn = pick(flat.connections);
  const configured = pick(flat.configurations.filter((c) => Object.keys(c.config).length > 0));
  const trig = pick(flat.blocks.filter((b) => b.type === 'ubx/trig'));
  const cblocks = flat.blocks.filter((b) => catalog.blocks.find((p) => p.type === b.type)?.kind === 'cblock');
  const node = pick(Object.keys(flat.node_configurations));
  if (block !== undefined) {
    const key = pick(scalarKeys(block.type));
    if (key !== undefined) out.push({ kind: 'setConfig', block: block.name, key, value: [0, 1, 2, 0.5, -1][n % 5] as number });
    out.push({ kind: 'deleteBlock', name: block.name });
    if (block.from === '') out.push({ kind: 'renameBlock', name: block.name, to: `${block.name}_r${n}` });
  }
  if (configured !== undefined) {
    const key = pick(Object.keys(configured.config)) as string;
    if (configured.from[key] !== '') out.push({ kind: 'clearConfig', block: configured.name, key });
  }
  out.push({ kind: 'addBlock', type: pick(['ubx/random', 'ubx/math_double', 'ubx/trig', 'ubx/pid']) as string, name: `added${n}` });
  if (mount !== undefined) {
    out.push({ kind: 'renameMount', name: mount, to: `${mount}_m${n}` });
    out.push({ kind: 'unmount', name: mount });
  }
  if (conn !== undefined) out.push({ kind: 'deleteConnection', src: conn.src, tgt: conn.tgt });
  // an output port to an input port of the same declared type, on another block, that no connection drives
  // yet (an input takes one writer); lengths set by a config are left alone
  const ports = (dir: 'in' | 'out', any = false) =>
    flat.blocks.flatMap((x) =>
      (catalog.blocks.find((p) => p.type === x.type)?.ports ?? []).flatMap((p) => {
        const shape = p[dir];
        const sized = p.len_config !== undefined && flat.configurations.find((c) => c.name === x.name)?.config[p.len_config] !== undefined;
        if (any && shape !== undefined) return [{ block: x.name, end: `${x.name}.${p.name}`, type: '' }];
        return shape?.type === undefined || sized || p.type_config !== undefined
          ? []
          : [{ block: x.name, end: `${x.name}.${p.name}`, type: `${shape.type}[${shape.len ?? 1}]` }];
      }),
    );
  const src = pick(ports('out'));
  const tgt = pick(
    ports('in').filter((q) => src !== undefined && q.type === src.type && q.block !== src.block && !flat.connections.some((c) => c.tgt === q.end)),
  );
  if (src !== undefined && tgt !== undefined) out.push({ kind: 'connect', src: src.end, tgt: tgt.end });
  if (trig !== undefined) {
    const items = [pick(cblocks), pick(cblocks)]
      .filter((x) => x !== undefined && x.name !== trig.name)
      .map((x) => ({ block: (x as { name: string }).name, num_steps: 1 }));
    out.push({ kind: 'setChain', trig: trig.name, items });
  }
  out.push({ kind: 'addNodeConfig', name: `nc${n}`, type: 'struct random_config', config: { min: 0, max: n + 1 } });
  if (node !== undefined) {
    const now = flat.node_configurations[node];
    if (now?.type === 'struct random_config') out.push({ kind: 'setNodeConfig', name: node, config: { min: 1, max: n + 2 } });
  }
  const out0 = pick(ports('out', true));
  if (out0 !== undefined) out.push({ kind: 'exportPort', src: out0.end });
  const own = pick(flat.connections.filter((c) => c.from === '' && c.src?.includes('.') === true && c.tgt?.includes('.') === true));
  if (own !== undefined) out.push({ kind: 'setConnection', src: own.src, tgt: own.tgt, config: { buffer_len: 2 + (n % 3) } });
  const mine = pick(Object.keys(root.node_configurations ?? {}).filter((k) => !declaredElsewhere(files, k, path)));
  if (mine !== undefined) out.push({ kind: 'removeNodeConfig', name: mine });
  out.push({ kind: 'mount', name: `sub${n}`, load: path.startsWith('composition/') ? 'pipeline.usc' : '../../composition/pipeline.usc' });
  const rnd = pick(flat.blocks.filter((x) => x.type === 'ubx/random'));
  const range = pick(Object.entries(flat.node_configurations).filter(([, v]) => v.type === 'struct random_config'));
  if (rnd !== undefined && range !== undefined) out.push({ kind: 'useNodeConfig', block: rnd.name, key: 'min_max_config', name: range[0] });
  return out;
}

describe('random commands on the examples against the reasoned flat model', () => {
  it('every accepted command gives what the rule book says, every refused one changes nothing', async () => {
    const alone = await readModel(['composition/pipeline.usc'], nodeFiles(examples));
    const pipeline = compose(alone.roots, alone.files, { catalog }).flat;
    expect(pipeline).toBeDefined();
    const checked = new Map<string, number>();
    const wrong: string[] = [];
    for (const [i, path] of systems.entries()) {
      const read = await readModel([path], nodeFiles(examples));
      expect(read.diagnostics).toEqual([]);
      let { doc, current } = openDocument({ path, root: read.files[path]?.system ?? {}, files: { ...alone.files, ...read.files } }, catalog);
      const rules = expectation(hasSchedules(read.files), pipeline);
      const pick = random(20261218 + i);
      for (let step = 0; step < 40; step++) {
        const before = current.composed.flat;
        if (before === undefined) break;
        const command = pick(candidates(before, doc.root, doc.files, path, pick, step)) as SingleCommand;
        const rootBefore = canonicalJson(doc.root as JsonValue);
        const r = applyCommand(doc, current, command, catalog);
        if (!r.ok) {
          // refused, with a reason: the document is untouched (the store keeps it as it was)
          expect(r.refusal.reason).not.toBe('');
          expect(canonicalJson(doc.root as JsonValue)).toBe(rootBefore);
          checked.set('(refused)', (checked.get('(refused)') ?? 0) + 1);
          continue;
        }
        const expected = rules[command.kind]?.(before, command);
        doc = { ...doc, root: r.root };
        current = r.next;
        if (expected === undefined) continue;
        const text = documentText(path, doc.root);
        const files = nodeFiles(examples);
        const again = await readModel([path], { read: (p) => (p === path ? text : files.read(p)) });
        const got = again.diagnostics.length === 0 ? compose(again.roots, again.files, { catalog }).flat : undefined;
        if (got !== undefined)
          for (const p of referenceProblems(again.roots, again.files, got, fileKeys)) wrong.push(`${path} step ${step} ${JSON.stringify(command)}: ${p}`);
        if (command.kind === 'unmount' && got !== undefined) expected.imports = got.imports;
        if (got === undefined || canonicalJson(got) !== canonicalJson(expected)) {
          wrong.push(
            `${path} step ${step} ${JSON.stringify(command)}:\n  expected ${canonicalJson(expected)}\n  got      ${got === undefined ? '(no flat model)' : canonicalJson(got)}`,
          );
        }
        checked.set(command.kind, (checked.get(command.kind) ?? 0) + 1);
      }
    }
    console.log(`reasoned round trips: ${[...checked].map(([k, n]) => `${k} ${n}`).join(', ')}`);
    expect(wrong.slice(0, 3).join('\n')).toBe('');
    // every reasoned kind was met and checked on some example (a generator that stops producing one fails here)
    const kinds = Object.keys(expectation(false)).sort();
    expect(kinds.filter((k) => (checked.get(k) ?? 0) === 0)).toEqual([]);
  }, 300_000);
});
