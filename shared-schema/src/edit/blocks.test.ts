import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { openDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
const LEAF: System = {
  imports: ['stdtypes', 'random', 'trig'],
  blocks: [
    { name: 'rnd', type: 'ubx/random' },
    { name: 'trig', type: 'ubx/trig' },
  ],
  configurations: [
    { name: 'rnd', config: { min_max_config: { min: 0, max: 3 } } },
    { name: 'trig', config: { chain0: [{ b: '#rnd', num_steps: 1 }] } },
  ],
};
const files = modelFilesFrom({ 'lib/leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};

describe('addBlock', () => {
  it('adds a block of a catalog type under a unique name, importing its modules', () => {
    const r = apply({ blocks: [{ name: 'random', type: 'ubx/random' }] }, { kind: 'addBlock', type: 'ubx/random' });
    expect(r.ok && r.root).toEqual({
      blocks: [
        { name: 'random', type: 'ubx/random' },
        { name: 'random_2', type: 'ubx/random' },
      ],
      imports: ['random', 'stdtypes'],
    });
  });
  it('refuses an unknown type, a bad name and a name taken by a mount', () => {
    expect(apply({}, { kind: 'addBlock', type: 'ubx/nope' })).toEqual({
      ok: false,
      refusal: { reason: "unknown block type 'ubx/nope'", path: '$.blocks[0].type' },
    });
    expect(apply({}, { kind: 'addBlock', type: 'ubx/random', name: '9x' })).toMatchObject({ ok: false, refusal: { path: '$.blocks[0].name' } });
    const mounted: System = { subsystems: { leaf: { load: 'lib/leaf.usc' } } };
    expect(apply(mounted, { kind: 'addBlock', type: 'ubx/random', name: 'leaf' })).toMatchObject({
      ok: false,
      refusal: { reason: "the name 'leaf' is already taken" },
    });
  });
});

describe('renameBlock', () => {
  it('renames an own block and every reference to it', () => {
    const root: System = {
      blocks: [
        { name: 'a', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
        { name: 'b', type: 'ubx/random' },
      ],
      configurations: [
        { name: 'a', config: { loglevel: 1 } },
        {
          name: 't',
          config: {
            chain0: [
              { b: '#a', num_steps: 1 },
              { b: '#b', num_steps: 1 },
            ],
          },
        },
      ],
      connections: [{ src: 'a.rnd', tgt: 'b.seed' }],
    };
    const r = apply(root, { kind: 'renameBlock', name: 'a', to: 'src' });
    expect(r.ok && r.root).toEqual({
      blocks: [
        { name: 'src', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
        { name: 'b', type: 'ubx/random' },
      ],
      configurations: [
        { name: 'src', config: { loglevel: 1 } },
        {
          name: 't',
          config: {
            chain0: [
              { b: '#src', num_steps: 1 },
              { b: '#b', num_steps: 1 },
            ],
          },
        },
      ],
      connections: [{ src: 'src.rnd', tgt: 'b.seed' }],
    });
  });
  it('refuses an inherited block and a taken name', () => {
    const root: System = { subsystems: { leaf: { load: 'lib/leaf.usc' } }, blocks: [{ name: 'a', type: 'ubx/random' }] };
    expect(apply(root, { kind: 'renameBlock', name: 'leaf/rnd', to: 'x' })).toMatchObject({ ok: false });
    expect(apply(root, { kind: 'renameBlock', name: 'a', to: 'leaf' })).toEqual({
      ok: false,
      refusal: { reason: "the name 'leaf' is already taken", path: '$.blocks[0].name' },
    });
  });
});

describe('deleteBlock', () => {
  it('deletes an own block with its configurations, connections and chain entries', () => {
    const root: System = {
      blocks: [
        { name: 'a', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
        { name: 'b', type: 'ubx/random' },
      ],
      configurations: [
        { name: 'a', config: { loglevel: 1 } },
        {
          name: 't',
          config: {
            chain0: [
              { b: '#a', num_steps: 1 },
              { b: '#b', num_steps: 1 },
            ],
          },
        },
      ],
      connections: [{ src: 'a.rnd', tgt: 'b.seed' }],
    };
    const r = apply(root, { kind: 'deleteBlock', name: 'a' });
    expect(r.ok && r.root).toEqual({
      blocks: [
        { name: 't', type: 'ubx/trig' },
        { name: 'b', type: 'ubx/random' },
      ],
      configurations: [{ name: 't', config: { chain0: [{ b: '#b', num_steps: 1 }] } }],
      connections: [],
    });
  });
  it('deletes an inherited block by a remove entry, never in the subsystem, taking the root references along', () => {
    const root: System = {
      subsystems: { leaf: { load: 'lib/leaf.usc' } },
      blocks: [{ name: 'a', type: 'ubx/random' }],
      configurations: [{ name: 'leaf/rnd', config: { loglevel: 2 } }],
      connections: [{ src: 'a.rnd', tgt: 'leaf/rnd.seed' }],
    };
    const r = apply(root, { kind: 'deleteBlock', name: 'leaf/rnd' });
    expect(r.ok && r.root).toEqual({
      subsystems: { leaf: { load: 'lib/leaf.usc' } },
      blocks: [{ name: 'a', type: 'ubx/random' }],
      configurations: [],
      connections: [],
      remove: { blocks: ['leaf/rnd'] },
    });
    expect(r.ok && r.next.composed.flat?.blocks.map((b) => b.name)).toEqual(['a', 'leaf/trig']);
    expect(files['lib/leaf.usc']?.system).toBe(LEAF);
  });
  it('refuses a block that does not exist', () => {
    expect(apply({}, { kind: 'deleteBlock', name: 'x' })).toEqual({ ok: false, refusal: { reason: "no block 'x'", path: '$' } });
  });
});

describe('references in node configurations and schedule options', () => {
  const root: System = {
    imports: ['stdtypes', 'random', 'trig'],
    blocks: [
      { name: 'a', type: 'ubx/random' },
      { name: 'b', type: 'ubx/random' },
      { name: 't', type: 'ubx/trig' },
    ],
    node_configurations: {
      steps: {
        type: 'struct ubx_triggee',
        config: [
          { b: '#a', num_steps: 1 },
          { b: '#b', num_steps: 1 },
        ],
      },
    },
    configurations: [{ name: 't', config: { chain0: '&steps' } }],
  };
  it('renaming a block renames its #references in a node configuration (compose() refused the rename before)', () => {
    const r = apply(root, { kind: 'renameBlock', name: 'a', to: 'src' });
    expect(r.ok && r.root.node_configurations).toEqual({
      steps: {
        type: 'struct ubx_triggee',
        config: [
          { b: '#src', num_steps: 1 },
          { b: '#b', num_steps: 1 },
        ],
      },
    });
    expect(r.ok && r.next.composed.flat?.node_configurations['steps']?.config).toEqual([
      { b: '#src', num_steps: 1 },
      { b: '#b', num_steps: 1 },
    ]);
  });
  it('deleting a block drops its chain entry from a node configuration', () => {
    const r = apply(root, { kind: 'deleteBlock', name: 'a' });
    expect(r.ok && r.root.node_configurations?.['steps']?.config).toEqual([{ b: '#b', num_steps: 1 }]);
  });
  it('renaming a block renames its #references in schedule options', () => {
    const scheduled: System = {
      blocks: [
        { name: 'a', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
      ],
      schedules: [{ trig: 't', plugin: 'dataflow', options: { first: '#a' } }],
    };
    const r = apply(scheduled, { kind: 'renameBlock', name: 'a', to: 'z' });
    expect(r.ok && r.root.schedules).toEqual([{ trig: 't', plugin: 'dataflow', options: { first: '#z' } }]);
  });
});

describe('deleting what a value of the root still refers to', () => {
  it('refuses, naming the value, instead of compose()s bare "unknown block"', () => {
    const own: System = {
      blocks: [
        { name: 'a', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
      ],
      configurations: [{ name: 't', config: { tstats_profile_path: '#a' } }],
    };
    expect(apply(own, { kind: 'deleteBlock', name: 'a' })).toEqual({
      ok: false,
      refusal: {
        reason: "'a' is still referenced by config 'tstats_profile_path' of 't' ('#a'); change that value first",
        path: '$.configurations[0].config.tstats_profile_path',
      },
    });
    const inherited: System = {
      subsystems: { leaf: { load: 'lib/leaf.usc' } },
      blocks: [{ name: 't', type: 'ubx/trig' }],
      connections: [],
      configurations: [{ name: 't', config: { x: { y: ['#leaf/rnd'] } } }],
    };
    expect(apply(inherited, { kind: 'deleteBlock', name: 'leaf/rnd' })).toMatchObject({ ok: false, refusal: { path: '$.configurations[0].config.x.y[0]' } });
    expect(apply(inherited, { kind: 'unmount', name: 'leaf' })).toEqual({
      ok: false,
      refusal: {
        reason: "'leaf/rnd' of subsystem 'leaf' is still referenced by config 'x' of 't'; change that value first",
        path: '$.configurations[0].config.x.y[0]',
      },
    });
  });
});

describe('deleting what a subsystem itself still refers to', () => {
  it('is refused with the position in the subsystem file (compose()s error named no place)', () => {
    const holds: System = {
      imports: ['stdtypes', 'random', 'trig'],
      blocks: [
        { name: 'rnd', type: 'ubx/random' },
        { name: 'trig', type: 'ubx/trig' },
      ],
      configurations: [{ name: 'trig', config: { tstats_profile_path: '#rnd' } }],
    };
    const text =
      'return bd.system {\n  blocks = {\n    { name = "rnd", type = "ubx/random" },\n    { name = "trig", type = "ubx/trig" },\n  },\n  configurations = { { name = "trig", config = { tstats_profile_path = "#rnd" } } },\n}\n';
    const f = modelFilesFrom({ 'holds.usc': { system: holds, text } });
    const { doc, current } = openDocument({ path: 'top.usc', root: { subsystems: { h: { load: 'holds.usc' } } }, files: f }, catalog);
    const r = applyCommand(doc, current, { kind: 'deleteBlock', name: 'h/rnd' }, catalog);
    expect(r).toMatchObject({
      ok: false,
      refusal: { reason: expect.stringMatching(/^holds\.usc:6: block 'h\/rnd' was removed at top\.usc:\d+ but is still referenced here$/), path: '$' },
    });
  });
});
