import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { openDocument } from './document.js';
import { configType, nodeConfigChoices } from './nodeConfigs.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
const LEAF: System = {
  imports: ['stdtypes', 'random'],
  blocks: [{ name: 'rnd', type: 'ubx/random' }],
  node_configurations: { lim: { type: 'struct random_config', config: { min: 0, max: 3 } } },
  configurations: [{ name: 'rnd', config: { min_max_config: '&lim' } }],
};
const files = modelFilesFrom({ 'leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};
const ROOT: System = { imports: ['stdtypes', 'random'], blocks: [{ name: 'a', type: 'ubx/random' }] };
const RANGE = { type: 'struct random_config', config: { min: 5, max: 6 } };
const SHAPE_CODES = new Set(['port-mismatch', 'unknown-port', 'config-value']);

describe('node configurations', () => {
  it('adds one to the root and sets a value to &name', () => {
    const added = apply(ROOT, { kind: 'addNodeConfig', name: 'range', ...RANGE });
    expect(added.ok && added.root.node_configurations).toEqual({ range: RANGE });
    const used = added.ok ? apply(added.root, { kind: 'useNodeConfig', block: 'a', key: 'min_max_config', name: 'range' }) : added;
    expect(used.ok && used.root.configurations).toEqual([{ name: 'a', config: { min_max_config: '&range' } }]);
    expect(used.ok && used.next.composed.flat?.node_configurations).toEqual({ range: { ...RANGE, from: '' } });
    expect(used.ok && used.next.checked.filter((d) => SHAPE_CODES.has(d.code))).toEqual([]);
  });
  it('refuses a value of another type, an unknown node configuration, a bad name, a name taken and an unknown type', () => {
    const root: System = { ...ROOT, node_configurations: { steps: { type: 'struct ubx_triggee', config: {} } } };
    expect(apply(root, { kind: 'useNodeConfig', block: 'a', key: 'min_max_config', name: 'steps' })).toEqual({
      ok: false,
      refusal: {
        reason: "block 'a' (ubx/random): config 'min_max_config': node configuration '&steps' is of type 'struct ubx_triggee', expected 'struct random_config'",
        path: '$.configurations[0].config.min_max_config',
      },
    });
    expect(apply(root, { kind: 'useNodeConfig', block: 'a', key: 'min_max_config', name: 'nope' })).toEqual({
      ok: false,
      refusal: { reason: "no node configuration 'nope'", path: '$.node_configurations.nope' },
    });
    expect(apply(root, { kind: 'addNodeConfig', name: 'end-1', ...RANGE }).ok).toBe(true);
    expect(apply(root, { kind: 'addNodeConfig', name: '1x', ...RANGE })).toMatchObject({
      ok: false,
      refusal: { reason: "invalid name '1x' (expected [A-Za-z_][A-Za-z0-9_-]*)" },
    });
    expect(apply(root, { kind: 'addNodeConfig', name: 'steps', ...RANGE })).toMatchObject({
      ok: false,
      refusal: { reason: "this system has a node configuration 'steps' already" },
    });
    expect(apply(root, { kind: 'addNodeConfig', name: 'x', type: 'struct nope', config: {} })).toEqual({
      ok: false,
      refusal: { reason: "unknown type 'struct nope'", path: '$.node_configurations.x.type' },
    });
  });
  it('the one closest to the root wins: a node configuration of the root overrides a subsystem one of the same name', () => {
    const root: System = { subsystems: { l: { load: 'leaf.usc' } } };
    const over = apply(root, { kind: 'setNodeConfig', name: 'lim', config: { min: 7, max: 8 } });
    expect(over.ok && over.root.node_configurations).toEqual({ lim: { type: 'struct random_config', config: { min: 7, max: 8 } } });
    expect(over.ok && over.next.composed.flat?.node_configurations['lim']).toEqual({ type: 'struct random_config', config: { min: 7, max: 8 }, from: '' });
    // Removing the override: the subsystem's one holds again; the subsystem's own cannot be removed here.
    const back = over.ok ? apply(over.root, { kind: 'removeNodeConfig', name: 'lim' }) : over;
    expect(back.ok && back.root).toEqual(root);
    expect(back.ok && back.next.composed.flat?.node_configurations['lim']?.from).toBe('l');
    expect(apply(root, { kind: 'removeNodeConfig', name: 'lim' })).toMatchObject({
      ok: false,
      refusal: { reason: "node configuration 'lim' is declared in subsystem 'l': it is changed by overriding it here" },
    });
  });
  it('refuses a change that does not fit where it is used: another type, or a value its type refuses', () => {
    const root: System = { subsystems: { l: { load: 'leaf.usc' } } };
    expect(apply(root, { kind: 'setNodeConfig', name: 'lim', type: 'double', config: 1 })).toMatchObject({
      ok: false,
      refusal: {
        reason: "block 'l/rnd' (ubx/random): config 'min_max_config': node configuration '&lim' is of type 'double', expected 'struct random_config'",
        path: '$.node_configurations.lim',
      },
    });
    expect(apply(root, { kind: 'addNodeConfig', name: 'lim', type: 'struct random_config', config: { min: 'x' } })).toMatchObject({
      ok: false,
      refusal: { reason: expect.stringContaining("config 'min_max_config': at min:") },
    });
  });
  it('refuses removing one that a value still uses (compose() reason)', () => {
    const root: System = { ...ROOT, node_configurations: { range: RANGE }, configurations: [{ name: 'a', config: { min_max_config: '&range' } }] };
    expect(apply(root, { kind: 'removeNodeConfig', name: 'range' })).toMatchObject({ ok: false, refusal: { reason: "unknown node configuration '&range'" } });
  });
  it('lists the node configurations a value can use: those of its type', () => {
    const root: System = { ...ROOT, node_configurations: { range: RANGE, steps: { type: 'struct ubx_triggee', config: {} }, x: { type: 'int', config: 1 } } };
    const { current } = openDocument({ path: 'top.usc', root, files }, catalog);
    const flat = current.composed.flat!;
    expect(configType(flat, catalog, 'a', 'min_max_config')).toBe('struct random_config');
    expect(nodeConfigChoices(flat, catalog, 'a', 'min_max_config')).toEqual(['range']);
    expect(nodeConfigChoices(flat, catalog, 'a', 'loglevel')).toEqual(['x']);
    expect(nodeConfigChoices(flat, undefined, 'a', 'loglevel')).toEqual(['range', 'steps', 'x']);
  });
});

describe('a node configuration for a length config of a connected port', () => {
  const root: System = {
    imports: ['stdtypes', 'ramp_double', 'saturation_double', 'lfds_cyclic'],
    blocks: [
      { name: 'r', type: 'ubx/ramp_double' },
      { name: 's', type: 'ubx/saturation_double' },
    ],
    node_configurations: { len: { type: 'long', config: 2 } },
    configurations: [
      { name: 'r', config: { data_len: 2 } },
      { name: 's', config: { data_len: 2 } },
    ],
    connections: [{ src: 'r.out', tgt: 's.in' }],
  };

  it('is accepted when its value gives the length the other end has (check() and ubx-launch size the port by it)', () => {
    const used = apply(root, { kind: 'useNodeConfig', block: 'r', key: 'data_len', name: 'len' });
    expect(used.ok && used.root.configurations).toEqual([
      { name: 'r', config: { data_len: '&len' } },
      { name: 's', config: { data_len: 2 } },
    ]);
    expect(used.ok && used.next.checked.filter((d) => SHAPE_CODES.has(d.code))).toEqual([]);
  });

  it('is refused with the connection it breaks when its value gives another length', () => {
    const three: System = { ...root, node_configurations: { len: { type: 'long', config: 3 } } };
    expect(apply(three, { kind: 'useNodeConfig', block: 'r', key: 'data_len', name: 'len' })).toEqual({
      ok: false,
      refusal: {
        reason:
          "the change would break a connection: connection 'r.out' -> 's.in': 'r.out' is double[3] but 's.in' is double[2] (to change both ends, delete the connection, change them, connect again)",
        path: '$.configurations[0].config.data_len',
      },
    });
    expect(apply({ ...three, connections: [] }, { kind: 'useNodeConfig', block: 'r', key: 'data_len', name: 'len' }).ok).toBe(true);
  });

  it('cannot change to a value that breaks a connection where it is used', () => {
    const used: System = {
      ...root,
      configurations: [
        { name: 'r', config: { data_len: '&len' } },
        { name: 's', config: { data_len: 2 } },
      ],
    };
    expect(apply(used, { kind: 'setNodeConfig', name: 'len', config: 3 })).toEqual({
      ok: false,
      refusal: {
        reason:
          "the change would break a connection: connection 'r.out' -> 's.in': 'r.out' is double[3] but 's.in' is double[2] (to change both ends, delete the connection, change them, connect again)",
        path: '$.node_configurations.len',
      },
    });
    expect(apply({ ...used, connections: [] }, { kind: 'setNodeConfig', name: 'len', config: 3 }).ok).toBe(true);
  });

  it('as a type config (cconst type_name) types the value and the port by its value', () => {
    const c: System = {
      imports: ['stdtypes', 'cconst', 'math_double', 'lfds_cyclic'],
      blocks: [
        { name: 'c', type: 'ubx/cconst' },
        { name: 'f', type: 'ubx/math_double' },
      ],
      node_configurations: { elem: { type: 'char', config: 'double' }, size: { type: 'long', config: 2 } },
      configurations: [
        { name: 'c', config: { type_name: 'double', value: 1 } },
        { name: 'f', config: { func: 'sin' } },
      ],
      connections: [{ src: 'c.out', tgt: 'f.x' }],
    };
    const used = apply(c, { kind: 'useNodeConfig', block: 'c', key: 'type_name', name: 'elem' });
    expect(used.ok && used.next.checked.filter((d) => SHAPE_CODES.has(d.code))).toEqual([]);
    const flat = used.ok ? used.next.composed.flat : undefined;
    expect(flat && configType(flat, catalog, 'c', 'value')).toBe('double');
    expect(apply(c, { kind: 'useNodeConfig', block: 'c', key: 'data_len', name: 'size' }).ok).toBe(false);
  });
});
