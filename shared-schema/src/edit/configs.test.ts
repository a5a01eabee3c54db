import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { openDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
const LEAF: System = {
  imports: ['stdtypes', 'random'],
  blocks: [{ name: 'rnd', type: 'ubx/random' }],
  configurations: [{ name: 'rnd', config: { min_max_config: { min: 0, max: 3 }, loglevel: 3 } }],
};
const files = modelFilesFrom({ 'lib/leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};
const ROOT: System = { imports: ['stdtypes', 'random'], subsystems: { leaf: { load: 'lib/leaf.usc' } }, blocks: [{ name: 'a', type: 'ubx/random' }] };

describe('setConfig', () => {
  it('writes an own value, then changes it in the same entry', () => {
    const r = apply(ROOT, { kind: 'setConfig', block: 'a', key: 'min_max_config', value: { min: 1, max: 2 } });
    expect(r.ok && r.root.configurations).toEqual([{ name: 'a', config: { min_max_config: { min: 1, max: 2 } } }]);
    const again = r.ok ? apply(r.root, { kind: 'setConfig', block: 'a', key: 'loglevel', value: 5 }) : r;
    expect(again.ok && again.root.configurations).toEqual([{ name: 'a', config: { min_max_config: { min: 1, max: 2 }, loglevel: 5 } }]);
  });
  it('overrides an inherited block in the root, as mount/blk', () => {
    const r = apply(ROOT, { kind: 'setConfig', block: 'leaf/rnd', key: 'min_max_config', value: { min: 5, max: 6 } });
    expect(r.ok && r.root.configurations).toEqual([{ name: 'leaf/rnd', config: { min_max_config: { min: 5, max: 6 } } }]);
    expect(r.ok && r.next.composed.flat?.configurations.find((c) => c.name === 'leaf/rnd')?.from).toEqual({ loglevel: 'leaf', min_max_config: '' });
  });
  it('refuses values the catalog type does not allow, with the path of the value', () => {
    expect(apply(ROOT, { kind: 'setConfig', block: 'a', key: 'min_max_config', value: 'x' })).toEqual({
      ok: false,
      refusal: {
        reason: "block 'a' (ubx/random): config 'min_max_config': expected a table of the fields of struct random_config, got string",
        path: '$.configurations[0].config.min_max_config',
      },
    });
    expect(apply(ROOT, { kind: 'setConfig', block: 'a', key: 'min_max_config', value: [{ min: 1 }, { min: 2 }] })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'a' (ubx/random): config 'min_max_config': at most 1 values, got 2" },
    });
    expect(apply(ROOT, { kind: 'setConfig', block: 'a', key: 'loglevel', value: 1.5 })).toMatchObject({ ok: false });
    expect(apply(ROOT, { kind: 'setConfig', block: 'a', key: 'nope', value: 1 })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'a' (ubx/random): unknown config 'nope'" },
    });
  });
});

describe('clearConfig', () => {
  it('drops an own value or an override (the inherited value shows again)', () => {
    const root: System = {
      ...ROOT,
      configurations: [
        { name: 'leaf/rnd', config: { loglevel: 7 } },
        { name: 'a', config: { loglevel: 1 } },
      ],
    };
    const r = apply(root, { kind: 'clearConfig', block: 'leaf/rnd', key: 'loglevel' });
    expect(r.ok && r.root.configurations).toEqual([{ name: 'a', config: { loglevel: 1 } }]);
    expect(r.ok && r.next.composed.flat?.configurations.find((c) => c.name === 'leaf/rnd')?.config['loglevel']).toBe(3);
  });
  it('clears an inherited value by a remove entry', () => {
    const r = apply(ROOT, { kind: 'clearConfig', block: 'leaf/rnd', key: 'loglevel' });
    expect(r.ok && r.root.remove).toEqual({ configurations: [{ name: 'leaf/rnd', keys: ['loglevel'] }] });
    const more = r.ok ? apply(r.root, { kind: 'clearConfig', block: 'leaf/rnd', key: 'min_max_config' }) : r;
    expect(more.ok && more.root.remove).toEqual({ configurations: [{ name: 'leaf/rnd', keys: ['loglevel', 'min_max_config'] }] });
  });
  it('refuses a value that is not set', () => {
    expect(apply(ROOT, { kind: 'clearConfig', block: 'a', key: 'loglevel' })).toEqual({
      ok: false,
      refusal: { reason: "config 'loglevel' of 'a' is not set", path: '$' },
    });
  });
});

describe('setConfig of a key the root removes', () => {
  it('drops the removal of that key, so the value set is the one that holds (a remove entry acts on the root own values too)', () => {
    const cleared = apply(ROOT, { kind: 'clearConfig', block: 'leaf/rnd', key: 'loglevel' });
    expect(cleared.ok && cleared.root.remove).toEqual({ configurations: [{ name: 'leaf/rnd', keys: ['loglevel'] }] });
    const set = cleared.ok ? apply(cleared.root, { kind: 'setConfig', block: 'leaf/rnd', key: 'loglevel', value: 5 }) : cleared;
    expect(set.ok && set.root.remove).toBeUndefined();
    expect(set.ok && set.next.composed.flat?.configurations.find((c) => c.name === 'leaf/rnd')).toEqual({
      name: 'leaf/rnd',
      config: { loglevel: 5, min_max_config: { min: 0, max: 3 } },
      from: { loglevel: '', min_max_config: 'leaf' },
    });
    const two: System = { ...ROOT, remove: { configurations: [{ name: 'leaf/rnd', keys: ['loglevel', 'min_max_config'] }] } };
    const one = apply(two, { kind: 'setConfig', block: 'leaf/rnd', key: 'loglevel', value: 1 });
    expect(one.ok && one.root.remove).toEqual({ configurations: [{ name: 'leaf/rnd', keys: ['min_max_config'] }] });
  });
  it('refuses while the root removes all of the block configuration, saying so', () => {
    const all: System = { ...ROOT, remove: { configurations: [{ name: 'leaf/rnd' }] } };
    expect(apply(all, { kind: 'setConfig', block: 'leaf/rnd', key: 'loglevel', value: 5 })).toEqual({
      ok: false,
      refusal: {
        reason: "this system removes all configuration of 'leaf/rnd' (so a value set here would be removed too); restore it first",
        path: '$.remove.configurations[0]',
      },
    });
  });
});

describe('a value that changes the length of a connected port', () => {
  const SAT: System = {
    imports: ['stdtypes', 'saturation_double'],
    blocks: [{ name: 'sat', type: 'ubx/saturation_double' }],
    configurations: [{ name: 'sat', config: { data_len: 2 } }],
  };
  const satFiles = modelFilesFrom({ 'sat.usc': { system: SAT } });
  const on = (root: System, c: Command) => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files: satFiles }, catalog);
    return applyCommand(doc, current, c, catalog);
  };
  const root: System = {
    imports: ['stdtypes', 'ramp_double', 'lfds_cyclic'],
    subsystems: { s: { load: 'sat.usc' } },
    blocks: [{ name: 'r', type: 'ubx/ramp_double' }],
    configurations: [{ name: 'r', config: { data_len: 2 } }],
    connections: [{ src: 'r.out', tgt: 's/sat.in' }],
  };
  it('is refused with the connection it would break, on either end, across the subsystem boundary', () => {
    expect(on(root, { kind: 'setConfig', block: 'r', key: 'data_len', value: 3 })).toMatchObject({
      ok: false,
      refusal: {
        reason:
          "the change would break a connection: connection 'r.out' -> 's/sat.in': 'r.out' is double[3] but 's/sat.in' is double[2] (to change both ends, delete the connection, change them, connect again)",
        path: '$.configurations[0].config.data_len',
      },
    });
    expect(on(root, { kind: 'setConfig', block: 's/sat', key: 'data_len', value: 3 })).toMatchObject({
      ok: false,
      refusal: { reason: expect.stringContaining("'s/sat.in' is double[3]") },
    });
    expect(on(root, { kind: 'clearConfig', block: 'r', key: 'data_len' })).toMatchObject({
      ok: false,
      refusal: { reason: expect.stringContaining("'r.out' is double[1]") },
    });
  });
  it('is taken when the length stays what the connection has, or without a connection', () => {
    expect(on(root, { kind: 'setConfig', block: 'r', key: 'data_len', value: 2 }).ok).toBe(true);
    expect(on({ ...root, connections: [] }, { kind: 'setConfig', block: 'r', key: 'data_len', value: 3 }).ok).toBe(true);
  });
});

describe('an override of a key the subsystem itself removes', () => {
  const MID: System = { subsystems: { leaf: { load: 'leaf.usc' } }, remove: { configurations: [{ name: 'leaf/rnd', keys: ['loglevel'] }] } };
  const both = modelFilesFrom({ 'lib/leaf.usc': { system: LEAF }, 'lib/mid.usc': { system: MID } });
  const on = (root: System, c: Command) => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files: both }, catalog);
    return applyCommand(doc, current, c, catalog);
  };
  const root: System = { subsystems: { m: { load: 'lib/mid.usc' } } };
  it('holds (the subsystem removes only what is declared at or below it), and clearing it shows the subsystem removal again', () => {
    expect(on(root, { kind: 'clearConfig', block: 'm/leaf/rnd', key: 'loglevel' })).toMatchObject({
      ok: false,
      refusal: { reason: "config 'loglevel' of 'm/leaf/rnd' is not set" },
    });
    const set = on(root, { kind: 'setConfig', block: 'm/leaf/rnd', key: 'loglevel', value: 5 });
    expect(set.ok && set.next.composed.flat?.configurations.find((c) => c.name === 'm/leaf/rnd')?.from).toEqual({ loglevel: '', min_max_config: 'm/leaf' });
    const cleared = set.ok ? on(set.root, { kind: 'clearConfig', block: 'm/leaf/rnd', key: 'loglevel' }) : set;
    expect(cleared.ok && cleared.root).toEqual({ ...root, configurations: [] });
    expect(cleared.ok && cleared.next.composed.flat?.configurations.find((c) => c.name === 'm/leaf/rnd')?.config).toEqual({
      min_max_config: { min: 0, max: 3 },
    });
  });
});

describe('configValueProblem decides on the diagnostic subject', () => {
  it("never takes another key's problem whose message quotes this key", async () => {
    const { configValueProblem } = await import('./configs.js');
    const flat = {
      version: 1 as const,
      imports: ['stdtypes', 'trig'],
      blocks: [{ name: 't', type: 'ubx/trig', from: '' }],
      node_configurations: {},
      // chain0's bad block reference is a string holding "config 'loglevel':"
      configurations: [{ name: 't', config: { loglevel: 3, chain0: [{ b: "config 'loglevel':" }] }, from: { loglevel: '', chain0: '' } }],
      connections: [],
    };
    expect(configValueProblem(flat, catalog, 't', 'loglevel', '$')).toBeUndefined();
    expect(configValueProblem(flat, catalog, 't', 'chain0', '$')?.reason).toBe(
      "block 't' (ubx/trig): config 'chain0': at [1].b: expected a block reference \"#name\", got 'config 'loglevel':'",
    );
  });
});
