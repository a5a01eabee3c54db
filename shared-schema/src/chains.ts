// Trigger chains of a flat model (rule book section 9, "Trigger chains"),
// as the runtime's blockdiagram/chains.lua checks them: trigger cycles (an
// error: the runtime would recurse for ever), chains that step a block
// twice in one cycle, entries with num_steps = 0, and cblocks that no chain
// reached from the system's roots steps (warnings).
import { compareBytes, type JsonValue } from './canonical.js';
import { findBlockType, hasAttr, type Catalog, type CatalogBlock, type CatalogConfig } from './catalog.js';
import type { DiagnosticCode, Subject, Where } from './diagnostics.js';
import type { FlatModel, FlatNodeConfiguration } from './flat.js';
import type { ConfigMap } from './system.js';

const TRIGGEE = 'struct ubx_triggee';

/** What the chain checks need of check(): how to report, where elements are, how keys map to configs. */
export interface ChainCheckContext {
  flat: FlatModel;
  catalog: Catalog;
  /** Each block's configuration, and as its shapes read it. */
  configs: ReadonlyMap<string, ConfigMap>;
  shaping(block: string): ConfigMap | undefined;
  configFor(proto: CatalogBlock, key: string, config: ConfigMap): CatalogConfig | undefined;
  block(name: string): Where | undefined;
  configuration(name: string, key: string): Where | undefined;
  add(code: DiagnosticCode, where: Where | undefined, message: string, subject: Subject): void;
}

interface Entry {
  block: string;
  numSteps: number | undefined;
  /** 1-based, in the chain's list. */
  index: number;
}

interface Chain {
  key: string;
  entries: Entry[];
}

/** The list a chain value holds (`"&N"`: node configuration N's config when of the entry type): a list, one entry without its list, or none. */
function chainList(flat: FlatModel, value: JsonValue | undefined): JsonValue[] {
  let v = value;
  if (typeof v === 'string' && v.startsWith('&')) {
    const n = flat.node_configurations[v.slice(1)] as FlatNodeConfiguration | undefined;
    if (n?.type !== TRIGGEE) return [];
    v = n.config;
  }
  if (Array.isArray(v)) return v;
  if (typeof v === 'object' && v !== null && Object.keys(v).length > 0) return [v];
  return [];
}

const enabled = (e: Entry): boolean => e.numSteps !== -1;

/** The chain checks of rule book section 9, reported through `cx.add` in the runtime's order. */
export function checkChains(cx: ChainCheckContext): void {
  const blocks = new Map(cx.flat.blocks.map((b) => [b.name, b]));
  const protos = new Map<string, CatalogBlock | undefined>();
  const protoOf = (name: string): CatalogBlock | undefined => {
    const b = blocks.get(name);
    if (b === undefined) return undefined;
    if (!protos.has(b.type)) protos.set(b.type, findBlockType(cx.catalog, b.type));
    return protos.get(b.type);
  };
  /** Stepping it runs its chains: a trigger without ACTIVE (an active trigger's thread runs them). */
  const passive = (name: string): boolean => {
    const p = protoOf(name);
    return p !== undefined && hasAttr(p, 'trigger') && !hasAttr(p, 'active');
  };
  const head = (name: string): string => `block '${name}' (${blocks.get(name)?.type ?? ''}): `;
  const keyWhere = (name: string, key: string): Where | undefined => cx.configuration(name, key) ?? cx.block(name);

  const chains = new Map<string, Chain[]>();
  for (const b of cx.flat.blocks) {
    const proto = protoOf(b.name);
    if (proto === undefined || !hasAttr(proto, 'trigger')) continue;
    const config = cx.configs.get(b.name);
    const list: Chain[] = [];
    if (config !== undefined) {
      const shaping = cx.shaping(b.name) ?? config;
      for (const key of Object.keys(config).sort(compareBytes)) {
        if (cx.configFor(proto, key, shaping)?.type !== TRIGGEE) continue;
        const entries: Entry[] = [];
        for (const [i, e] of chainList(cx.flat, config[key]).entries()) {
          if (typeof e !== 'object' || e === null || Array.isArray(e)) continue;
          const ref = e.b;
          if (typeof ref !== 'string' || !ref.startsWith('#') || !blocks.has(ref.slice(1))) continue;
          entries.push({ block: ref.slice(1), numSteps: typeof e.num_steps === 'number' ? e.num_steps : undefined, index: i + 1 });
        }
        list.push({ key, entries });
      }
    }
    chains.set(b.name, list);
  }

  walk(cx, chains, passive, head, keyWhere);
  checkEntries(cx, chains, passive, head, keyWhere);
  checkReached(cx, chains, passive);
}

/** `A -> B -> ... -> A` for the triggers `stack[from..]`, back to the first: more than 6 show the first 3 and last 2 (bounded text and time). */
function cycleText(stack: readonly { name: string }[], from: number): string {
  const n = stack.length - from;
  const names =
    n <= 6
      ? stack.slice(from).map((f) => f.name)
      : [...stack.slice(from, from + 3).map((f) => f.name), `(${n - 5} more)`, ...stack.slice(-2).map((f) => f.name)];
  return [...names, stack[from]!.name].join(' -> ');
}

/**
 * Depth-first over the passive triggers (flat order, edges in chain and
 * entry order, an explicit stack: nestings of any depth): every edge back
 * to a trigger still being walked closes a trigger cycle, reported at the
 * chain holding it.
 */
function walk(
  cx: ChainCheckContext,
  chains: ReadonlyMap<string, Chain[]>,
  passive: (name: string) => boolean,
  head: (name: string) => string,
  keyWhere: (name: string, key: string) => Where | undefined,
): void {
  const depth = new Map<string, number>(); // on the path: its index in stack; done: -1
  for (const b of cx.flat.blocks) {
    if (depth.has(b.name) || !passive(b.name)) continue;
    const stack = [{ name: b.name, c: 0, e: -1 }];
    depth.set(b.name, 0);
    while (stack.length > 0) {
      const top = stack[stack.length - 1]!;
      const list = chains.get(top.name) ?? [];
      let next: string | undefined;
      let key = '';
      while (next === undefined && top.c < list.length) {
        const chain = list[top.c]!;
        top.e++;
        const e = chain.entries[top.e];
        if (e === undefined) {
          top.c++;
          top.e = -1;
        } else if (enabled(e) && passive(e.block)) {
          next = e.block;
          key = chain.key;
        }
      }
      const at = next === undefined ? undefined : depth.get(next);
      if (next === undefined) {
        depth.set(top.name, -1);
        stack.pop();
      } else if (at !== undefined && at >= 0) {
        cx.add('trigger-cycle', keyWhere(top.name, key), `${head(top.name)}${key} steps '${next}': trigger cycle ${cycleText(stack, at)}`, {
          block: top.name,
          key,
        });
      } else if (at === undefined) {
        depth.set(next, stack.length);
        stack.push({ name: next, c: 0, e: -1 });
      }
    }
  }
}

/** Entries with num_steps = 0, and a block two entries of one chain step in one cycle: an entry steps its block and, for a passive trigger, the blocks of its chain0's enabled entries (one level: a nested trig's own chain is checked there). */
function checkEntries(
  cx: ChainCheckContext,
  chains: ReadonlyMap<string, Chain[]>,
  passive: (name: string) => boolean,
  head: (name: string) => string,
  keyWhere: (name: string, key: string) => Where | undefined,
): void {
  const entrySteps = (y: string): string[] => {
    if (!passive(y)) return [y];
    const chain0 = (chains.get(y) ?? []).filter((ch) => ch.key === 'chain0');
    return [y, ...chain0.flatMap((ch) => ch.entries.filter(enabled).map((e) => e.block))];
  };
  for (const b of cx.flat.blocks) {
    for (const { key, entries } of chains.get(b.name) ?? []) {
      for (const e of entries) {
        if (e.numSteps === 0) {
          cx.add(
            'chain-num-steps-zero',
            keyWhere(b.name, key),
            `${head(b.name)}${key}[${e.index}]: num_steps = 0 steps once, as 1 does; write 1, or -1 to disable the entry`,
            {
              block: b.name,
              key,
            },
          );
        }
      }
      const first = new Map<string, { index: number; via: string | undefined }>();
      const reported = new Set<string>();
      const at = (index: number, via: string | undefined): string => `${key}[${index}]${via === undefined ? '' : ` (through '${via}')`}`;
      for (const e of entries) {
        if (!enabled(e)) continue;
        const mine = new Set<string>();
        entrySteps(e.block).forEach((y, i) => {
          if (mine.has(y)) return;
          mine.add(y);
          const via = i > 0 ? e.block : undefined;
          const f = first.get(y);
          if (f === undefined) {
            first.set(y, { index: e.index, via });
          } else if (!reported.has(y)) {
            reported.add(y);
            cx.add(
              'chain-steps-twice',
              keyWhere(b.name, key),
              `${head(b.name)}${key} steps '${y}' twice in a cycle: ${at(f.index, f.via)} and ${at(e.index, via)}`,
              {
                block: b.name,
                key,
              },
            );
          }
        });
      }
    }
  }
}

/**
 * Every cblock that no chain reached from the roots steps: the active
 * blocks when there are any (a deployable system), else the triggers at
 * the top level (a composable one). A reached passive trigger's chains are
 * all followed (any may be switched to).
 */
function checkReached(cx: ChainCheckContext, chains: ReadonlyMap<string, Chain[]>, passive: (name: string) => boolean): void {
  const kinds = cx.flat.blocks.map((b) => findBlockType(cx.catalog, b.type));
  const active = cx.flat.blocks.filter((_, i) => kinds[i] !== undefined && hasAttr(kinds[i]!, 'active'));
  const deployable = active.length > 0;
  const roots = deployable ? active : cx.flat.blocks.filter((b, i) => kinds[i] !== undefined && hasAttr(kinds[i]!, 'trigger') && b.from === '');
  const reached = new Set(roots.map((b) => b.name));
  const queue = roots.map((b) => b.name);
  for (let i = 0; i < queue.length; i++) {
    for (const ch of chains.get(queue[i]!) ?? []) {
      for (const e of ch.entries) {
        if (!enabled(e) || reached.has(e.block)) continue;
        reached.add(e.block);
        if (passive(e.block)) queue.push(e.block);
      }
    }
  }
  const from = deployable ? 'an active block' : 'a top-level trigger';
  cx.flat.blocks.forEach((b, i) => {
    if (kinds[i]?.kind === 'cblock' && !reached.has(b.name)) {
      cx.add('unstepped-block', cx.block(b.name), `block '${b.name}' (${b.type}) is stepped by no trigger: no chain reached from ${from} steps it`, {
        block: b.name,
      });
    }
  });
}
