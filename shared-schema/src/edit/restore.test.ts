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
  blocks: [
    { name: 'rnd', type: 'ubx/random' },
    { name: 'r2', type: 'ubx/random' },
  ],
  configurations: [{ name: 'rnd', config: { loglevel: 1, min_max_config: { min: 0, max: 1 } } }],
  connections: [{ src: 'rnd.rnd', tgt: 'r2.seed' }],
};
const files = modelFilesFrom({ 'leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};
const ROOT: System = {
  subsystems: { l: { load: 'leaf.usc' } },
  remove: { blocks: ['l/r2'], configurations: [{ name: 'l/rnd', keys: ['loglevel', 'min_max_config'] }] },
};

describe('restore', () => {
  it('drops a remove entry: the inherited element shows again', () => {
    const r = apply(ROOT, { kind: 'restore', what: { kind: 'block', name: 'l/r2' } });
    expect(r.ok && r.root.remove).toEqual({ configurations: [{ name: 'l/rnd', keys: ['loglevel', 'min_max_config'] }] });
    expect(r.ok && r.next.composed.flat?.blocks.map((b) => b.name)).toEqual(['l/r2', 'l/rnd']);
    const key = apply(ROOT, { kind: 'restore', what: { kind: 'configuration', name: 'l/rnd', key: 'loglevel' } });
    expect(key.ok && key.root.remove?.configurations).toEqual([{ name: 'l/rnd', keys: ['min_max_config'] }]);
  });
  it('removes the whole remove section when its last entry goes', () => {
    const one: System = { subsystems: { l: { load: 'leaf.usc' } }, remove: { connections: [{ src: 'l/rnd.rnd', tgt: 'l/r2.seed' }] } };
    const r = apply(one, { kind: 'restore', what: { kind: 'connection', src: 'l/rnd.rnd', tgt: 'l/r2.seed' } });
    expect(r.ok && r.root).toEqual({ subsystems: { l: { load: 'leaf.usc' } } });
    expect(apply(one, { kind: 'restore', what: { kind: 'block', name: 'l/rnd' } })).toMatchObject({ ok: false, refusal: { path: '$.remove.blocks' } });
  });
});

describe('restore into an input connected anew', () => {
  it('is refused when the restored connection would drive an input a second time', () => {
    const root: System = { subsystems: { l: { load: 'leaf.usc' } }, blocks: [{ name: 'a', type: 'ubx/random' }], remove: { blocks: ['l/rnd'] } };
    const connected = apply(root, { kind: 'connect', src: 'a.rnd', tgt: 'l/r2.seed' });
    expect(connected.ok).toBe(true);
    const r = connected.ok ? apply(connected.root, { kind: 'restore', what: { kind: 'block', name: 'l/rnd' } }) : connected;
    expect(r).toEqual({
      ok: false,
      refusal: { reason: "input 'l/r2.seed' would be driven by both 'a.rnd' and 'l/rnd.rnd'; delete one of these connections first", path: '$' },
    });
  });
});

describe('restoring one key of a removal of all of a block configuration', () => {
  it('restores that key only: the entry goes on removing the others (it restored them all before)', () => {
    const all: System = { subsystems: { l: { load: 'leaf.usc' } }, remove: { configurations: [{ name: 'l/rnd' }] } };
    const r = apply(all, { kind: 'restore', what: { kind: 'configuration', name: 'l/rnd', key: 'loglevel' } });
    expect(r.ok && r.root.remove).toEqual({ configurations: [{ name: 'l/rnd', keys: ['min_max_config'] }] });
    expect(r.ok && r.next.composed.flat?.configurations.find((c) => c.name === 'l/rnd')?.config).toEqual({ loglevel: 1 });
    const whole = apply(all, { kind: 'restore', what: { kind: 'configuration', name: 'l/rnd' } });
    expect(whole.ok && whole.root.remove).toBeUndefined();
  });
});
