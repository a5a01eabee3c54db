// The composition cache stays correct: over random edit sequences of every
// command kind (with undo and redo, which go back to roots composed before,
// and commands applied twice), a document composed through the cache equals
// the same document composed afresh: flat model, diagnostics, positions,
// schedules, catalog checks, and the answer of every command.
import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import { flatToJson } from '../flat.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command, type SingleCommand } from './commands.js';
import { ComposeCache } from './composeCache.js';
import { composeDocument, removedView, type ComposedDocument, type EditDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));

const LEAF = `local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "random", "trig", "lfds_cyclic" },
  blocks = { { name = "r0", type = "ubx/random" }, { name = "r1", type = "ubx/random" }, { name = "trig", type = "ubx/trig" } },
  node_configurations = { range = { type = "struct random_config", config = { min = 1, max = 5 } } },
  configurations = {
    { name = "r0", config = { min_max_config = { min = 0, max = 10 } } },
    { name = "trig", config = { chain0 = { { b = "#r0" }, { b = "#r1" } } } },
  },
  connections = { { src = "r0.rnd", tgt = "r1.seed" } },
}
`;
/** The leaf's system as the reader gives it for LEAF (written here as data: the reader runs Lua, these tests need none). */
const LEAF_SYSTEM: System = {
  imports: ['stdtypes', 'random', 'trig', 'lfds_cyclic'],
  blocks: [
    { name: 'r0', type: 'ubx/random' },
    { name: 'r1', type: 'ubx/random' },
    { name: 'trig', type: 'ubx/trig' },
  ],
  node_configurations: { range: { type: 'struct random_config', config: { min: 1, max: 5 } } },
  configurations: [
    { name: 'r0', config: { min_max_config: { min: 0, max: 10 } } },
    { name: 'trig', config: { chain0: [{ b: '#r0' }, { b: '#r1' }] } },
  ],
  connections: [{ src: 'r0.rnd', tgt: 'r1.seed' }],
};
const files = modelFilesFrom({
  'leaf.usc': { system: LEAF_SYSTEM, text: LEAF, kind: 'usc' },
  'other.usc': { system: { imports: ['stdtypes', 'random'], blocks: [{ name: 'x', type: 'ubx/random' }] } },
});
const ROOT: System = {
  imports: ['stdtypes', 'random', 'trig', 'lfds_cyclic'],
  subsystems: { l: { load: 'leaf.usc' }, m: { load: 'leaf.usc' } },
  blocks: [
    { name: 'a', type: 'ubx/random' },
    { name: 't', type: 'ubx/trig' },
  ],
  connections: [{ src: 'l/r1.rnd', tgt: 'a.seed' }],
};

/** Everything a composition answers, as plain data. */
function seen(c: ComposedDocument): unknown {
  const flat = c.composed.flat;
  const where = (w: unknown) => JSON.stringify(w ?? null);
  return {
    flat: flat === undefined ? null : flatToJson(flat),
    diagnostics: c.composed.diagnostics.map((d) => JSON.stringify(d)),
    schedules: JSON.stringify(c.composed.schedules),
    checked: c.checked.map((d) => JSON.stringify(d)),
    connectionChecks: c.connectionChecks.map((d) => JSON.stringify(d)),
    positions:
      flat === undefined
        ? []
        : [
            ...flat.blocks.map((b) => where(c.composed.positions.block(b.name))),
            ...flat.configurations.flatMap((k) => Object.keys(k.config).map((key) => where(c.composed.positions.configuration(k.name, key)))),
            ...flat.connections.map((k) => where(c.composed.positions.connection(k.src, k.tgt))),
          ],
  };
}

const pick = <T>(list: readonly T[], n: number): T | undefined => (list.length === 0 ? undefined : list[n % list.length]);

/** A command of kind `kind` on the document composed as `current`, its arguments picked by `n` among what exists. */
function commandOf(kind: SingleCommand['kind'], current: ComposedDocument, root: System, n: number): SingleCommand {
  const flat = current.composed.flat;
  const blocks = flat?.blocks.map((b) => b.name) ?? [];
  const randoms = flat?.blocks.filter((b) => b.type === 'ubx/random').map((b) => b.name) ?? [];
  const trigs = flat?.blocks.filter((b) => b.type === 'ubx/trig').map((b) => b.name) ?? [];
  const own = (root.blocks ?? []).map((b) => b.name);
  const mounts = Object.keys(root.subsystems ?? {});
  const conns = flat?.connections ?? [];
  const block = pick(blocks, n) ?? 'a';
  const random = pick(randoms, n) ?? 'a';
  const trig = pick(trigs, n) ?? 't';
  const conn = pick(conns, n);
  switch (kind) {
    case 'addBlock':
      return { kind, type: pick(['ubx/random', 'ubx/trig'], n) ?? 'ubx/random', ...(n % 3 === 0 ? { name: `b${n % 4}` } : {}) };
    case 'renameBlock':
      return { kind, name: pick(own, n) ?? 'a', to: `n${n % 5}` };
    case 'deleteBlock':
      return { kind, name: block };
    case 'mount':
      return { kind, name: `s${n % 3}`, load: pick(['leaf.usc', 'other.usc'], n) ?? 'leaf.usc' };
    case 'unmount':
      return { kind, name: pick(mounts, n) ?? 'l' };
    case 'renameMount':
      return { kind, name: pick(mounts, n) ?? 'l', to: `k${n % 3}` };
    case 'setConfig':
      return { kind, block: random, key: 'min_max_config', value: { min: n % 7, max: 10 + (n % 5) } };
    case 'clearConfig':
      return { kind, block: random, key: 'min_max_config' };
    case 'connect':
      return { kind, src: `${pick(randoms, n) ?? 'a'}.rnd`, tgt: `${pick(randoms, n + 1) ?? 'a'}.seed` };
    case 'deleteConnection':
      return { kind, src: conn?.src ?? null, tgt: conn?.tgt ?? null };
    case 'exportPort':
      return { kind, src: `${random}.rnd` };
    case 'setConnection':
      return { kind, src: conn?.src ?? null, tgt: conn?.tgt ?? null, type: 'ubx/lfds_cyclic', config: { buffer_len: 1 + (n % 4) } };
    case 'restore': {
      const removed = [
        ...(root.remove?.blocks ?? []).map((name) => ({ kind: 'block' as const, name })),
        ...(root.remove?.connections ?? []).map((c) => ({ kind: 'connection' as const, src: c.src ?? null, tgt: c.tgt ?? null })),
        ...(root.remove?.configurations ?? []).map((c) => ({ kind: 'configuration' as const, name: c.name, key: c.keys?.[0] })),
      ];
      return { kind, what: pick(removed, n) ?? { kind: 'block', name: block } };
    }
    case 'setChain':
      return { kind, trig, items: randoms.slice(0, 1 + (n % 3)).map((b) => ({ block: b, num_steps: 1 })) };
    case 'setSchedule':
      return { kind, trig, ...(n % 2 === 0 ? { blocks: randoms.slice(0, 2) } : {}) };
    case 'clearSchedule':
      return {
        kind,
        trig:
          pick(
            (root.schedules ?? []).map((x) => x.trig),
            n,
          ) ?? trig,
      };
    case 'addNodeConfig':
      return { kind, name: `nc${n % 3}`, type: 'struct random_config', config: { min: n % 4, max: 9 } };
    case 'setNodeConfig':
      return { kind, name: pick(['range', 'nc0', 'nc1'], n) ?? 'range', config: { min: 2, max: 3 + (n % 4) } };
    case 'removeNodeConfig':
      return { kind, name: pick(Object.keys(root.node_configurations ?? {}), n) ?? 'range' };
    case 'useNodeConfig':
      return { kind, block: random, key: 'min_max_config', name: pick(['range', 'nc0'], n) ?? 'range' };
  }
}

const KINDS: SingleCommand['kind'][] = [
  'addBlock',
  'renameBlock',
  'deleteBlock',
  'mount',
  'unmount',
  'renameMount',
  'setConfig',
  'clearConfig',
  'connect',
  'deleteConnection',
  'exportPort',
  'setConnection',
  'restore',
  'setChain',
  'setSchedule',
  'clearSchedule',
  'addNodeConfig',
  'setNodeConfig',
  'removeNodeConfig',
  'useNodeConfig',
];

/** One step of a sequence: a command (twice when `again`), a batch of two, an undo or a redo. */
type Kind = (typeof KINDS)[number];
type Step = { act: 'command'; kind: Kind; n: number; again: boolean } | { act: 'batch'; kinds: [Kind, Kind]; n: number } | { act: 'undo' } | { act: 'redo' };
const stepArb: fc.Arbitrary<Step> = fc.oneof(
  fc.record({ act: fc.constant('command' as const), kind: fc.constantFrom(...KINDS), n: fc.nat(50), again: fc.boolean() }),
  fc.record({ act: fc.constant('batch' as const), kinds: fc.tuple(fc.constantFrom(...KINDS), fc.constantFrom(...KINDS)), n: fc.nat(50) }),
  fc.record({ act: fc.constantFrom('undo' as const, 'redo' as const) }),
);

describe('ComposeCache', () => {
  it('a document composed through the cache equals it composed afresh, over random edits of every kind with undo and redo', () => {
    const applied = new Set<string>();
    const sequence = (steps: Step[]): void => {
      const cache = new ComposeCache<ComposedDocument>(4);
      let doc: EditDocument = { path: 'top.usc', root: ROOT, files };
      let current = composeDocument(doc, catalog, cache);
      expect(seen(current)).toEqual(seen(composeDocument(doc, catalog)));
      const past: System[] = [];
      const future: System[] = [];
      /** Shows `root` as the store does: composed through the cache, with what its removes take away; the same afresh. */
      const show = (root: System): void => {
        doc = { ...doc, root };
        current = composeDocument(doc, catalog, cache);
        const fresh = composeDocument(doc, catalog);
        expect(seen(current)).toEqual(seen(fresh));
        const flat = current.composed.flat;
        if (flat !== undefined) expect(removedView(doc, flat, catalog, cache)).toEqual(removedView(doc, flat, catalog));
      };
      const run = (command: Command): void => {
        const cached = applyCommand(doc, current, command, catalog, cache);
        const fresh = applyCommand(doc, composeDocument(doc, catalog), command, catalog);
        expect(cached.ok).toBe(fresh.ok);
        if (!cached.ok || !fresh.ok) {
          expect(cached).toEqual(fresh);
          return;
        }
        expect(cached.root).toEqual(fresh.root);
        expect(seen(cached.next)).toEqual(seen(fresh.next));
        applied.add(command.kind);
        past.push(doc.root);
        future.length = 0;
        show(cached.root);
      };
      for (const s of steps) {
        if (s.act === 'undo' || s.act === 'redo') {
          const from = s.act === 'undo' ? past : future;
          const to = s.act === 'undo' ? future : past;
          const root = from.pop();
          if (root === undefined) continue;
          to.push(doc.root);
          show(root);
        } else if (s.act === 'batch') {
          const [k1, k2] = s.kinds;
          const first = commandOf(k1, current, doc.root, s.n);
          run({ kind: 'batch', commands: [first, commandOf(k2, current, doc.root, s.n + 1)] });
        } else {
          run(commandOf(s.kind, current, doc.root, s.n));
          if (s.again) run(commandOf(s.kind, current, doc.root, s.n));
        }
      }
    };
    // Each kind once after the others (so that each has something to act on), then random sequences.
    sequence(KINDS.map((kind, n) => ({ act: 'command', kind, n, again: false })));
    fc.assert(fc.property(fc.array(stepArb, { minLength: 1, maxLength: 12 }), sequence), { numRuns: 150, seed: 9 });
    // Every kind was applied (not only refused) in some sequence.
    expect([...KINDS, 'batch'].filter((k) => !applied.has(k))).toEqual([]);
  }, 300_000);

  it('keeps the last `size` documents, by the root written, the files and the catalog', () => {
    const cache = new ComposeCache<ComposedDocument>(2);
    const doc: EditDocument = { path: 'top.usc', root: ROOT, files };
    const first = composeDocument(doc, catalog, cache);
    // The same content in another object is the same document; another catalog or another file set is not.
    expect(composeDocument({ ...doc, root: structuredClone(ROOT) }, catalog, cache)).toBe(first);
    expect(composeDocument(doc, undefined, cache)).not.toBe(first);
    expect(composeDocument({ ...doc, files: { ...files } }, catalog, cache)).not.toBe(first);
    // Two other documents since: the first is made again.
    expect(composeDocument(doc, catalog, cache)).not.toBe(first);
  });

  it('tells a root as read (the lines of its file) from the same system written out', () => {
    const read = modelFilesFrom({ 'top.usc': { system: ROOT, text: `-- a comment first\n\n${'\n'.repeat(5)}return 1`, kind: 'usc' }, ...files });
    const cache = new ComposeCache<ComposedDocument>();
    const asRead = composeDocument({ path: 'top.usc', root: read['top.usc']!.system, files: read }, catalog, cache);
    const written = composeDocument({ path: 'top.usc', root: structuredClone(ROOT), files: read }, catalog, cache);
    expect(written).not.toBe(asRead);
    expect(seen(written)).toEqual(seen(composeDocument({ path: 'top.usc', root: structuredClone(ROOT), files: read }, catalog)));
  });
});
