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

/** A subsystem whose trig steps its one block. */
const LEAF: System = {
  imports: ['stdtypes', 'random', 'trig'],
  blocks: [
    { name: 'rnd', type: 'ubx/random' },
    { name: 'trig', type: 'ubx/trig' },
  ],
  configurations: [{ name: 'trig', config: { chain0: [{ b: '#rnd', num_steps: 1 }] } }],
};
const leaf = modelFilesFrom({ 'leaf.usc': { system: LEAF } });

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
    expect(dataflowChain(doc, catalog, 'trig')).toEqual({
      ok: true,
      items: [
        { block: 'b', num_steps: 1 },
        { block: 'a', num_steps: 1 },
      ],
    });
    expect(doc.root.schedules).toBeUndefined();
  });
  it('writes the blocks to schedule and the plugin options, and orders only the listed blocks', () => {
    const r = apply(ROOT, { kind: 'setSchedule', trig: 'trig', blocks: ['a', 'b'], options: { note: 'x' } });
    expect(r.ok && r.root.schedules).toEqual([{ trig: 'trig', plugin: 'dataflow', blocks: ['a', 'b'], options: { note: 'x' } }]);
    expect(r.ok && r.next.composed.schedules[0]?.chains['chain0']).toEqual([
      { b: '#b', num_steps: 1 },
      { b: '#a', num_steps: 1 },
    ]);
    // Replaced whole: the next setSchedule says what the entry is (empty options are not written).
    const again = r.ok ? apply(r.root, { kind: 'setSchedule', trig: 'trig', blocks: ['a'], options: {} }) : r;
    expect(again.ok && again.root.schedules).toEqual([{ trig: 'trig', plugin: 'dataflow', blocks: ['a'] }]);
    const { doc } = start(ROOT);
    expect(dataflowChain(doc, catalog, 'trig', ['a'])).toEqual({ ok: true, items: [{ block: 'a', num_steps: 1 }] });
  });
  it('refuses what no schedule can hold, at the JSON path of the entry', () => {
    const scheduled: System = { ...ROOT, schedules: [{ trig: 'trig', plugin: 'dataflow' }] };
    expect(apply(ROOT, { kind: 'setSchedule', trig: 'trig', blocks: ['a', 'nope'] })).toEqual({
      ok: false,
      refusal: { reason: "schedule of 'trig': no block 'nope'", path: '$.schedules[0].blocks[1]' },
    });
    expect(apply(ROOT, { kind: 'setSchedule', trig: 'trig', blocks: ['a', 'b', 'a'] })).toEqual({
      ok: false,
      refusal: { reason: "schedule of 'trig': 'a' is listed twice", path: '$.schedules[0].blocks[2]' },
    });
    expect(apply(scheduled, { kind: 'setSchedule', trig: 'trig', options: [1] as never })).toMatchObject({
      ok: false,
      refusal: { path: '$.schedules[0].options' },
    });
    expect(apply(ROOT, { kind: 'setSchedule', trig: 'trig', plugin: ' ' })).toMatchObject({ ok: false, refusal: { path: '$.schedules[0].plugin' } });
    expect(apply(ROOT, { kind: 'setSchedule', trig: 'a' })).toMatchObject({ ok: false, refusal: { reason: "'a' is not a trigger block" } });
    // A plugin the editor does not have is compose()'s refusal.
    expect(apply(ROOT, { kind: 'setSchedule', trig: 'trig', plugin: 'mine' })).toMatchObject({
      ok: false,
      refusal: { reason: "schedule plugin 'mine' not found (plugin path: )" },
    });
  });
});

describe('a schedule over a subsystem whose trig is removed', () => {
  const root: System = {
    subsystems: { l: { load: 'leaf.usc' } },
    blocks: [
      { name: 'a', type: 'ubx/random' },
      { name: 't', type: 'ubx/trig' },
    ],
    connections: [{ src: 'a.rnd', tgt: 'l/rnd.seed' }],
    remove: { blocks: ['l/trig'] },
  };
  const opened = () => openDocument({ path: 'top.usc', root, files: leaf }, catalog);
  const reason = "schedule of 't': subsystem 'l' has no ubx/trig at its top level; list the blocks to schedule in 'blocks'";
  it('computes nothing over the level, with the reason that says to list the blocks', () => {
    const { doc, current } = opened();
    expect(applyCommand(doc, current, { kind: 'setSchedule', trig: 't' }, catalog)).toMatchObject({ ok: false, refusal: { reason } });
    expect(dataflowChain(doc, catalog, 't')).toMatchObject({ ok: false, refusal: { reason } });
  });
  it("schedules the listed blocks, the subsystem's among them, in dataflow order", () => {
    const { doc, current } = opened();
    const r = applyCommand(doc, current, { kind: 'setSchedule', trig: 't', blocks: ['l/rnd', 'a'] }, catalog);
    expect(r.ok && r.next.composed.schedules[0]?.chains['chain0']).toEqual([
      { b: '#a', num_steps: 1 },
      { b: '#l/rnd', num_steps: 1 },
    ]);
    expect(dataflowChain(doc, catalog, 't', ['l/rnd', 'a'])).toEqual({
      ok: true,
      items: [
        { block: 'a', num_steps: 1 },
        { block: 'l/rnd', num_steps: 1 },
      ],
    });
  });
});

describe('a trigger stepping itself (the runtime refuses to start it)', () => {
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
