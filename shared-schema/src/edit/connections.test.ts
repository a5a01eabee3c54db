import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { openDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
const LEAF: System = {
  imports: ['stdtypes', 'random', 'ramp_double', 'lfds_cyclic'],
  blocks: [
    { name: 'rnd', type: 'ubx/random' },
    { name: 'r2', type: 'ubx/random' },
    { name: 'ramp', type: 'ubx/ramp_double' },
  ],
  connections: [{ src: 'rnd.rnd', tgt: 'r2.seed' }],
};
const files = modelFilesFrom({ 'lib/leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};
const ROOT: System = {
  imports: ['stdtypes', 'random'],
  subsystems: { leaf: { load: 'lib/leaf.usc' } },
  blocks: [
    { name: 'a', type: 'ubx/random' },
    { name: 'b', type: 'ubx/random' },
  ],
};

describe('connect', () => {
  it('connects two ports of the same type and length, importing the default iblock module', () => {
    const r = apply(ROOT, { kind: 'connect', src: 'a.rnd', tgt: 'leaf/rnd.seed' });
    expect(r.ok && r.root.connections).toEqual([{ src: 'a.rnd', tgt: 'leaf/rnd.seed' }]);
    expect(r.ok && r.root.imports).toEqual(['stdtypes', 'random', 'lfds_cyclic']);
    expect(r.ok && r.next.composed.flat?.connections.find((c) => c.src === 'a.rnd')?.type).toBe('ubx/lfds_cyclic');
  });
  it('refuses a type or length mismatch, a missing port and a wrong direction, with the reason', () => {
    expect(apply(ROOT, { kind: 'connect', src: 'leaf/ramp.out', tgt: 'a.seed' })).toEqual({
      ok: false,
      refusal: { reason: "'leaf/ramp.out' is double[1] but 'a.seed' is unsigned int[1]", path: '$.connections[0]' },
    });
    expect(apply(ROOT, { kind: 'connect', src: 'a.nope', tgt: 'b.seed' })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'a' (ubx/random) has no port 'nope'" },
    });
    expect(apply(ROOT, { kind: 'connect', src: 'a.seed', tgt: 'b.seed' })).toMatchObject({ ok: false, refusal: { reason: "port 'a.seed' is not an output" } });
    expect(apply(ROOT, { kind: 'connect', src: 'x.rnd', tgt: 'b.seed' })).toEqual({
      ok: false,
      refusal: { reason: "unknown block 'x'", path: '$.connections[0].src' },
    });
  });
  it('refuses a target input that is already driven', () => {
    expect(apply(ROOT, { kind: 'connect', src: 'a.rnd', tgt: 'leaf/r2.seed' })).toEqual({
      ok: false,
      refusal: { reason: "input 'leaf/r2.seed' is already driven by 'leaf/rnd.rnd'", path: '$.connections[0].tgt' },
    });
  });
});

describe('connect to an iblock', () => {
  it('lets several ports write into one iblock, but not the same one twice', () => {
    const root: System = {
      ...ROOT,
      imports: ['stdtypes', 'random', 'hexdump'],
      blocks: [...(ROOT.blocks ?? []), { name: 'dump', type: 'ubx/hexdump' }],
      connections: [{ src: 'a.rnd', tgt: 'dump' }],
    };
    const r = apply(root, { kind: 'connect', src: 'b.rnd', tgt: 'dump' });
    expect(r.ok && r.root.connections).toEqual([
      { src: 'a.rnd', tgt: 'dump' },
      { src: 'b.rnd', tgt: 'dump' },
    ]);
    expect(r.ok && r.root.imports).not.toContain('lfds_cyclic');
    expect(apply(root, { kind: 'connect', src: 'a.rnd', tgt: 'dump' })).toMatchObject({
      ok: false,
      refusal: { reason: "'a.rnd' is already connected to 'dump'" },
    });
  });
});

describe('deleteConnection', () => {
  it('drops an own connection', () => {
    const r = apply({ ...ROOT, connections: [{ src: 'a.rnd', tgt: 'b.seed' }] }, { kind: 'deleteConnection', src: 'a.rnd', tgt: 'b.seed' });
    expect(r.ok && r.root.connections).toEqual([]);
  });
  it('deletes an inherited connection by a remove entry', () => {
    const r = apply(ROOT, { kind: 'deleteConnection', src: 'leaf/rnd.rnd', tgt: 'leaf/r2.seed' });
    expect(r.ok && r.root.remove).toEqual({ connections: [{ src: 'leaf/rnd.rnd', tgt: 'leaf/r2.seed' }] });
    expect(r.ok && r.next.composed.flat?.connections).toEqual([]);
    expect(apply(ROOT, { kind: 'deleteConnection', src: 'a.rnd', tgt: null })).toMatchObject({ ok: false });
  });
});

describe('exportPort and setConnection', () => {
  it('exports an output port to an mqueue, importing its module, once', () => {
    const r = apply(ROOT, { kind: 'exportPort', src: 'a.rnd' });
    expect(r.ok && r.root.connections).toEqual([{ src: 'a.rnd', type: 'ubx/mqueue' }]);
    expect(r.ok && r.root.imports).toContain('mqueue');
    expect(r.ok && r.next.composed.flat?.connections.find((c) => c.src === 'a.rnd')).toEqual({
      src: 'a.rnd',
      tgt: null,
      type: 'ubx/mqueue',
      config: {},
      from: '',
    });
    const again = r.ok ? apply(r.root, { kind: 'exportPort', src: 'a.rnd' }) : r;
    expect(again).toMatchObject({ ok: false, refusal: { reason: "'a.rnd' is already exported to a ubx/mqueue" } });
    expect(apply(ROOT, { kind: 'exportPort', src: 'a.rnd', type: 'ubx/random' })).toMatchObject({
      ok: false,
      refusal: { reason: "unknown iblock type 'ubx/random'", path: '\$.connections[0].type' },
    });
  });
  it("sets an own connection's iblock type and config, checked by the catalog", () => {
    const root: System = { ...ROOT, imports: ['stdtypes', 'random', 'lfds_cyclic'], connections: [{ src: 'a.rnd', tgt: 'b.seed' }] };
    const r = apply(root, { kind: 'setConnection', src: 'a.rnd', tgt: 'b.seed', type: 'ubx/lfds_cyclic', config: { buffer_len: 4 } });
    expect(r.ok && r.root.connections).toEqual([{ src: 'a.rnd', tgt: 'b.seed', type: 'ubx/lfds_cyclic', config: { buffer_len: 4 } }]);
    expect(apply(root, { kind: 'setConnection', src: 'a.rnd', tgt: 'b.seed', config: { buffer_len: 'x' } })).toMatchObject({
      ok: false,
      refusal: { reason: "config 'buffer_len': expected a number (long), got string", path: '\$.connections[0]' },
    });
    expect(apply(root, { kind: 'setConnection', src: 'a.rnd', tgt: 'b.seed', config: { nope: 1 } })).toMatchObject({
      ok: false,
      refusal: { reason: "iblock type 'ubx/lfds_cyclic': unknown config 'nope'" },
    });
  });
  it('refuses to change an inherited connection, without the advice to remove it and connect anew (that restores the inherited one)', () => {
    expect(apply(ROOT, { kind: 'setConnection', src: 'leaf/rnd.rnd', tgt: 'leaf/r2.seed', config: { buffer_len: 2 } })).toMatchObject({
      ok: false,
      refusal: { reason: "an inherited connection's type and config belong to the file that declares it (subsystem 'leaf'); this system can only remove it" },
    });
  });
});

describe('connecting what the root removes', () => {
  const L2: System = {
    imports: ['stdtypes', 'random'],
    blocks: [
      { name: 'rnd', type: 'ubx/random' },
      { name: 'r2', type: 'ubx/random' },
    ],
    connections: [
      { src: 'rnd.rnd', tgt: 'r2.seed', type: 'ubx/mqueue' },
      { src: 'r2.rnd', type: 'ubx/mqueue' },
    ],
  };
  const f2 = modelFilesFrom({ 'l2.usc': { system: L2 } });
  const on = (root: System, c: Command) => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files: f2 }, catalog);
    return applyCommand(doc, current, c, catalog);
  };
  const root: System = { subsystems: { l: { load: 'l2.usc' } }, remove: { connections: [{ src: 'l/rnd.rnd', tgt: 'l/r2.seed' }, { src: 'l/r2.rnd' }] } };
  it('restores the inherited connection instead of writing one the remove entry would delete again', () => {
    const r = on(root, { kind: 'connect', src: 'l/rnd.rnd', tgt: 'l/r2.seed' });
    expect(r.ok && r.root).toEqual({ subsystems: { l: { load: 'l2.usc' } }, remove: { connections: [{ src: 'l/r2.rnd' }] } });
    expect(r.ok && r.next.composed.flat?.connections.filter((c) => c.tgt !== null)).toEqual([
      { src: 'l/rnd.rnd', tgt: 'l/r2.seed', type: 'ubx/mqueue', config: {}, from: 'l' },
    ]);
  });
  it('refuses to export a port whose export the root removes, saying where', () => {
    expect(on(root, { kind: 'exportPort', src: 'l/r2.rnd' })).toEqual({
      ok: false,
      refusal: {
        reason: "this system removes the connection 'l/r2.rnd' -> nil; restore it instead (an export written here would be removed too)",
        path: '$.remove.connections[1]',
      },
    });
  });
});
