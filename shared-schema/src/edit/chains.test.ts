import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { openDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
import { chainAdd, chainMove, chainRemove, chainUpdate } from './chains.js';
import { dataflowChain } from './commands.js';

const files = modelFilesFrom({});
const ROOT: System = {
  imports: ['stdtypes', 'random', 'trig', 'lfds_cyclic'],
  blocks: [
    { name: 'b', type: 'ubx/random' },
    { name: 'a', type: 'ubx/random' },
    { name: 'trig', type: 'ubx/trig' },
  ],
  connections: [{ src: 'b.rnd', tgt: 'a.seed' }],
};
const start = (root: System) => openDocument({ path: 'top.usc', root, files }, catalog);
const apply = (root: System, c: Command) => {
  const { doc, current } = start(root);
  return applyCommand(doc, current, c, catalog);
};

describe('chain list helpers', () => {
  const items = [
    { block: 'a', num_steps: 1 },
    { block: 'b', num_steps: 1 },
    { block: 'c', num_steps: 1 },
  ];
  it('add, move, remove and update entries', () => {
    expect(chainAdd(items, 'd', 1).map((i) => i.block)).toEqual(['a', 'd', 'b', 'c']);
    expect(chainMove(items, 2, 0).map((i) => i.block)).toEqual(['c', 'a', 'b']);
    expect(chainMove(items, 0, 9).map((i) => i.block)).toEqual(['b', 'c', 'a']);
    expect(chainRemove(items, 1).map((i) => i.block)).toEqual(['a', 'c']);
    expect(chainUpdate(items, 0, { num_steps: 2, every: 3 })[0]).toEqual({ block: 'a', num_steps: 2, every: 3 });
  });
});

describe('setChain', () => {
  it('writes the chain as the trig configuration', () => {
    const r = apply(ROOT, {
      kind: 'setChain',
      trig: 'trig',
      items: [
        { block: 'a', num_steps: 1 },
        { block: 'b', num_steps: 2, every: 4 },
      ],
    });
    expect(r.ok && r.root.configurations).toEqual([
      {
        name: 'trig',
        config: {
          chain0: [
            { b: '#a', num_steps: 1 },
            { b: '#b', num_steps: 2, every: 4 },
          ],
        },
      },
    ]);
  });
  it('refuses a chain the catalog refuses (num_steps not an integer)', () => {
    expect(apply(ROOT, { kind: 'setChain', trig: 'trig', items: [{ block: 'a', num_steps: 1.5 }] })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'trig' (ubx/trig): config 'chain0': at [1].num_steps: integer expected, got 1.5", path: '\$.configurations[0].config.chain0' },
    });
  });

  it('refuses a block that is no trigger, an unknown entry and a trig computed by a schedule', () => {
    expect(apply(ROOT, { kind: 'setChain', trig: 'a', items: [] })).toMatchObject({ ok: false, refusal: { reason: "'a' is not a trigger block" } });
    expect(apply(ROOT, { kind: 'setChain', trig: 'trig', items: [{ block: 'x', num_steps: 1 }] })).toMatchObject({
      ok: false,
      refusal: { reason: "chain entry 1: no block 'x'" },
    });
    const scheduled = { ...ROOT, schedules: [{ trig: 'trig', plugin: 'dataflow' }] };
    expect(apply(scheduled, { kind: 'setChain', trig: 'trig', items: [] })).toMatchObject({ ok: false, refusal: { path: '$.schedules[0]' } });
  });
});

describe('schedules', () => {
  it('sets a dataflow schedule (replacing a hand-written chain0) and shows the computed order', () => {
    const withChain = { ...ROOT, configurations: [{ name: 'trig', config: { chain0: [{ b: '#a', num_steps: 1 }], tstats_mode: 1 } }] };
    const r = apply(withChain, { kind: 'setSchedule', trig: 'trig' });
    expect(r.ok && r.root.schedules).toEqual([{ trig: 'trig', plugin: 'dataflow' }]);
    expect(r.ok && r.root.configurations).toEqual([{ name: 'trig', config: { tstats_mode: 1 } }]);
    expect(r.ok && r.next.composed.schedules[0]?.chains['chain0']).toEqual([
      { b: '#b', num_steps: 1 },
      { b: '#a', num_steps: 1 },
    ]);
    const cleared = r.ok ? apply(r.root, { kind: 'clearSchedule', trig: 'trig' }) : r;
    expect(cleared.ok && cleared.root.schedules).toBeUndefined();
  });
  it('computes the dataflow order without changing the document', () => {
    const { doc } = start(ROOT);
    expect(dataflowChain(doc, catalog, 'trig')).toEqual([
      { block: 'b', num_steps: 1 },
      { block: 'a', num_steps: 1 },
    ]);
    expect(doc.root.schedules).toBeUndefined();
  });
});

describe('a trigger stepping itself (the runtime refuses to start it)', () => {
  const LEAF: System = {
    imports: ['stdtypes', 'random', 'trig'],
    blocks: [
      { name: 'rnd', type: 'ubx/random' },
      { name: 'trig', type: 'ubx/trig' },
    ],
    configurations: [{ name: 'trig', config: { chain0: [{ b: '#rnd', num_steps: 1 }] } }],
  };
  const leaf = modelFilesFrom({ 'leaf.usc': { system: LEAF } });
  const on = (root: System, c: Command) => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files: leaf }, catalog);
    return applyCommand(doc, current, c, catalog);
  };
  const root: System = {
    subsystems: { l: { load: 'leaf.usc' } },
    blocks: [
      { name: 'a', type: 'ubx/random' },
      { name: 't', type: 'ubx/trig' },
    ],
  };
  it('refuses a chain with the trig in it', () => {
    expect(
      on(root, {
        kind: 'setChain',
        trig: 't',
        items: [
          { block: 'a', num_steps: 1 },
          { block: 't', num_steps: 1 },
        ],
      }),
    ).toEqual({
      ok: false,
      refusal: { reason: "chain0 of 't' would step 't' itself: a trigger cannot step itself", path: '$' },
    });
  });
  it('refuses a schedule of an inherited trig written in the root: the level it schedules counts that trig as its subsystem node', () => {
    expect(on(root, { kind: 'setSchedule', trig: 'l/trig' })).toEqual({
      ok: false,
      refusal: { reason: "chain0 of 'l/trig' would step 'l/trig' itself: a trigger cannot step itself", path: '$' },
    });
    expect(on(root, { kind: 'setSchedule', trig: 't' }).ok).toBe(true);
  });
});

describe('clearing a computed chain', () => {
  const STAGE: System = {
    imports: ['stdtypes', 'random', 'trig'],
    blocks: [
      { name: 'rnd', type: 'ubx/random' },
      { name: 'trig', type: 'ubx/trig' },
    ],
    schedules: [{ trig: 'trig', plugin: 'dataflow' }],
  };
  const stage = modelFilesFrom({ 'stage.usc': { system: STAGE } });
  const on = (root: System, c: Command) => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files: stage }, catalog);
    return applyCommand(doc, current, c, catalog);
  };
  it('is refused with what computes it (a remove entry cannot take a computed value: compose() said only "has no configuration key")', () => {
    expect(on({ subsystems: { s: { load: 'stage.usc' } } }, { kind: 'clearConfig', block: 's/trig', key: 'chain0' })).toEqual({
      ok: false,
      refusal: { reason: "chain0 of 's/trig' is computed by the schedule of subsystem 's'; a value set here overrides it", path: '$' },
    });
    expect(on(ROOT, { kind: 'setSchedule', trig: 'trig' }).ok).toBe(true);
    const scheduled: System = { ...ROOT, schedules: [{ trig: 'trig', plugin: 'dataflow' }] };
    expect(on(scheduled, { kind: 'clearConfig', block: 'trig', key: 'chain0' })).toMatchObject({
      ok: false,
      refusal: { reason: "chain0 of 'trig' is computed by this system's schedule (dataflow); clear the schedule to write it by hand" },
    });
    expect(on({ subsystems: { s: { load: 'stage.usc' } } }, { kind: 'setChain', trig: 's/trig', items: [{ block: 's/rnd', num_steps: 2 }] }).ok).toBe(true);
  });
});
