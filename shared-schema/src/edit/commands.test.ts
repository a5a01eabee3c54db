import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { applyCommand } from './commands.js';
import { openDocument } from './document.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(new URL('../../../examples/catalog.json', import.meta.url), 'utf8')));
const files = modelFilesFrom({});

describe('applyCommand', () => {
  it('refuses every edit while the document does not compose', () => {
    const root: System = { blocks: [{ name: 'a', type: 'ubx/random' }], connections: [{ src: 'x.rnd', tgt: 'a.seed' }] };
    const { doc, current } = openDocument({ path: 'top.usc', root: { blocks: [{ name: 'a', type: 'ubx/random' }] }, files }, catalog);
    expect(current.composed.flat).toBeDefined();
    const r = applyCommand(doc, current, { kind: 'setConfig', block: 'a', key: 'min_max_config', value: { min: 1, max: 2 } }, catalog);
    expect(r.ok).toBe(true);
    const broken = openDocument({ path: 'top.usc', root, files }, catalog);
    expect(broken.current.composed.flat).toBeUndefined();
    expect(applyCommand(broken.doc, broken.current, { kind: 'addBlock', type: 'ubx/random' }, catalog)).toEqual({
      ok: false,
      refusal: { reason: 'the document does not compose; fix or undo what is wrong first', path: '$' },
    });
  });
  it('refuses through compose(): a schedule of a trig whose level has a subsystem without a trig', () => {
    const leaf = modelFilesFrom({ 'leaf.usc': { system: { blocks: [{ name: 'x', type: 'ubx/random' }] } } });
    const root: System = { subsystems: { l: { load: 'leaf.usc' } }, blocks: [{ name: 't', type: 'ubx/trig' }] };
    const { doc, current } = openDocument({ path: 'top.usc', root, files: leaf }, catalog);
    const r = applyCommand(doc, current, { kind: 'setSchedule', trig: 't' }, catalog);
    expect(r).toMatchObject({ ok: false, refusal: { reason: expect.stringContaining("schedule of 't': subsystem 'l' has no ubx/trig") } });
    expect(doc.root).toBe(root);
  });
  it('works without a catalog (no port or value checks)', () => {
    const { doc, current } = openDocument(
      {
        path: 'top.usc',
        root: {
          blocks: [
            { name: 'a', type: 'x' },
            { name: 'b', type: 'y' },
          ],
        },
        files,
      },
      undefined,
    );
    const r = applyCommand(doc, current, { kind: 'connect', src: 'a.o', tgt: 'b.i' }, undefined);
    expect(r.ok && r.root.connections).toEqual([{ src: 'a.o', tgt: 'b.i' }]);
  });
});

describe('applyCommand: a value no usc file can hold', () => {
  it('refuses null, NaN and infinity with the validator reason and path, never throwing', () => {
    const { doc, current } = openDocument({ path: 'top.usc', root: { blocks: [{ name: 'a', type: 'ubx/random' }] }, files }, catalog);
    const nul = applyCommand(doc, current, { kind: 'setConfig', block: 'a', key: 'loglevel', value: null as unknown as number }, catalog);
    expect(nul).toEqual({ ok: false, refusal: { reason: 'invalid value of type null', path: '$.configurations[0].config.loglevel' } });
    const nan = applyCommand(doc, current, { kind: 'setConfig', block: 'a', key: 'min_max_config', value: { min: Number.NaN, max: 1 } }, catalog);
    expect(nan).toEqual({ ok: false, refusal: { reason: 'invalid number (NaN or infinity)', path: '$.configurations[0].config.min_max_config.min' } });
    const inf = applyCommand(doc, current, { kind: 'setConnection', src: null, tgt: null, config: { x: Infinity } }, catalog);
    expect(inf.ok).toBe(false);
  });
});

describe('applyCommand: a batch', () => {
  const root: System = {
    imports: ['stdtypes', 'random'],
    blocks: [
      { name: 'a', type: 'ubx/random' },
      { name: 'b', type: 'ubx/random' },
      { name: 'c', type: 'ubx/random' },
    ],
    connections: [{ src: 'a.rnd', tgt: 'b.seed' }],
  };
  it('applies every command on the result of the one before', () => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
    const r = applyCommand(
      doc,
      current,
      {
        kind: 'batch',
        commands: [
          { kind: 'deleteBlock', name: 'a' },
          { kind: 'deleteBlock', name: 'c' },
        ],
      },
      catalog,
    );
    expect(r.ok && r.root).toEqual({ imports: ['stdtypes', 'random'], blocks: [{ name: 'b', type: 'ubx/random' }], connections: [] });
    expect(r.ok && r.next.composed.flat?.blocks.map((b) => b.name)).toEqual(['b']);
  });
  it('refuses all of it when one is refused (a multiple selection deleted is not half deleted)', () => {
    const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
    const r = applyCommand(
      doc,
      current,
      {
        kind: 'batch',
        commands: [
          { kind: 'deleteBlock', name: 'a' },
          { kind: 'deleteBlock', name: 'nope' },
        ],
      },
      catalog,
    );
    expect(r).toEqual({ ok: false, refusal: { reason: "no block 'nope'", path: '$' } });
  });
});
