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
  configurations: [{ name: 'rnd', config: { min_max_config: { min: 0, max: 3 } } }],
};
const files = modelFilesFrom({ 'lib/leaf.usc': { system: LEAF } });
const apply = (root: System, c: Command) => {
  const { doc, current } = openDocument({ path: 'top.usc', root, files }, catalog);
  return applyCommand(doc, current, c, catalog);
};

describe('relativeLoad', () => {
  it('names a file from the directory of the loading file', async () => {
    const { relativeLoad } = await import('./mounts.js');
    expect(relativeLoad('top.usc', 'lib/leaf.usc')).toBe('lib/leaf.usc');
    expect(relativeLoad('lib/top.usc', 'lib/leaf.usc')).toBe('leaf.usc');
    expect(relativeLoad('flat/pid/system.usc', 'composition/pipeline.usc')).toBe('../../composition/pipeline.usc');
  });
});

describe('mount and unmount', () => {
  it('mounts a file under a name: its blocks appear below it', () => {
    const r = apply({}, { kind: 'mount', name: 'leaf', load: 'lib/leaf.usc' });
    expect(r.ok && r.root).toEqual({ subsystems: { leaf: { load: 'lib/leaf.usc' } } });
    expect(r.ok && r.next.composed.flat?.blocks).toEqual([{ name: 'leaf/rnd', type: 'ubx/random', from: 'leaf' }]);
  });
  it('keeps the array form of the subsystems when the root uses it', () => {
    const r = apply({ subsystems: [{ name: 'a', load: 'lib/leaf.usc' }] }, { kind: 'mount', name: 'b', load: 'lib/leaf.usc' });
    expect(r.ok && r.root.subsystems).toEqual([
      { name: 'a', load: 'lib/leaf.usc' },
      { name: 'b', load: 'lib/leaf.usc' },
    ]);
  });
  it('refuses a taken name, a bad name and a file that is not loaded (compose()s message)', () => {
    expect(apply({ blocks: [{ name: 'leaf', type: 'ubx/random' }] }, { kind: 'mount', name: 'leaf', load: 'lib/leaf.usc' })).toMatchObject({
      ok: false,
      refusal: { reason: "the name 'leaf' is already taken", path: '$.subsystems.leaf' },
    });
    expect(apply({}, { kind: 'mount', name: 'a b', load: 'lib/leaf.usc' })).toMatchObject({ ok: false });
    expect(apply({}, { kind: 'mount', name: 'x', load: 'lib/none.usc' })).toMatchObject({
      ok: false,
      refusal: { reason: "cannot find usc file 'lib/none.usc' (not read)" },
    });
  });
  it('refuses a mount that would load the root again (an include cycle)', () => {
    const loops = modelFilesFrom({ 'lib/back.usc': { system: { subsystems: { up: { load: '../top.usc' } } } } });
    const { doc, current } = openDocument({ path: 'top.usc', root: {}, files: loops }, catalog);
    expect(applyCommand(doc, current, { kind: 'mount', name: 'b', load: 'lib/back.usc' }, catalog)).toEqual({
      ok: false,
      refusal: { reason: 'include cycle: top.usc -> lib/back.usc -> top.usc', path: '\$' },
    });
  });

  it('renames a mount with every reference into it, and refuses a taken name', () => {
    const root: System = {
      subsystems: { leaf: { load: 'lib/leaf.usc' } },
      blocks: [
        { name: 'a', type: 'ubx/random' },
        { name: 't', type: 'ubx/trig' },
      ],
      configurations: [
        { name: 'leaf/rnd', config: { loglevel: 1 } },
        { name: 't', config: { chain0: [{ b: '#leaf/rnd', num_steps: 1 }] } },
      ],
      connections: [{ src: 'a.rnd', tgt: 'leaf/rnd.seed' }],
    };
    const r = apply(root, { kind: 'renameMount', name: 'leaf', to: 'lf' });
    expect(r.ok && r.root).toEqual({
      subsystems: { lf: { load: 'lib/leaf.usc' } },
      blocks: root.blocks,
      configurations: [
        { name: 'lf/rnd', config: { loglevel: 1 } },
        { name: 't', config: { chain0: [{ b: '#lf/rnd', num_steps: 1 }] } },
      ],
      connections: [{ src: 'a.rnd', tgt: 'lf/rnd.seed' }],
    });
    expect(r.ok && r.next.composed.flat?.blocks.map((b) => b.name)).toEqual(['a', 'lf/rnd', 't']);
    expect(apply(root, { kind: 'renameMount', name: 'leaf', to: 'a' })).toMatchObject({
      ok: false,
      refusal: { reason: "the name 'a' is already taken", path: '\$.subsystems.leaf' },
    });
    expect(apply(root, { kind: 'renameMount', name: 'nope', to: 'x' })).toMatchObject({ ok: false });
  });

  it('unmounts with every reference into the mount', () => {
    const root: System = {
      subsystems: { leaf: { load: 'lib/leaf.usc' } },
      blocks: [{ name: 'a', type: 'ubx/random' }],
      configurations: [{ name: 'leaf/rnd', config: { loglevel: 1 } }],
      connections: [{ src: 'a.rnd', tgt: 'leaf/rnd.seed' }],
    };
    const r = apply(root, { kind: 'unmount', name: 'leaf' });
    expect(r.ok && r.root).toEqual({ blocks: [{ name: 'a', type: 'ubx/random' }], configurations: [], connections: [] });
    expect(apply(root, { kind: 'unmount', name: 'a' })).toMatchObject({ ok: false });
  });
});

describe('a name taken by a mount of an unnamed subsystem', () => {
  it('is refused for a mount, a renamed mount and a block (the root mount would replace that one whole, silently)', () => {
    const WIRING: System = { subsystems: { x: { load: 'leaf.usc' } } };
    const f = modelFilesFrom({ 'lib/leaf.usc': { system: { blocks: [{ name: 'rnd', type: 'ubx/random' }] } }, 'lib/wiring.usc': { system: WIRING } });
    const on = (root: System, c: Command) => {
      const { doc, current } = openDocument({ path: 'top.usc', root, files: f }, catalog);
      return applyCommand(doc, current, c, catalog);
    };
    const root: System = { subsystems: [{ load: 'lib/wiring.usc' }, { name: 'l', load: 'lib/leaf.usc' }] };
    expect(on(root, { kind: 'renameMount', name: 'l', to: 'x' })).toMatchObject({ ok: false, refusal: { reason: "the name 'x' is already taken" } });
    expect(on(root, { kind: 'mount', name: 'x', load: 'lib/leaf.usc' })).toMatchObject({ ok: false, refusal: { reason: "the name 'x' is already taken" } });
    expect(on(root, { kind: 'addBlock', type: 'ubx/random', name: 'x' })).toMatchObject({ ok: false, refusal: { reason: "the name 'x' is already taken" } });
    expect(on(root, { kind: 'renameMount', name: 'l', to: 'y' }).ok).toBe(true);
  });
});

describe('a name the root removes', () => {
  it('is refused: the remove entry would take the new block away again', () => {
    const f = modelFilesFrom({
      'lib/merged.usc': {
        system: {
          imports: ['stdtypes', 'random'],
          blocks: [
            { name: 'x', type: 'ubx/random' },
            { name: 'y', type: 'ubx/random' },
          ],
        },
      },
    });
    const { doc, current } = openDocument(
      { path: 'top.usc', root: { subsystems: [{ load: 'lib/merged.usc' }], remove: { blocks: ['x'] } }, files: f },
      catalog,
    );
    expect(applyCommand(doc, current, { kind: 'addBlock', type: 'ubx/random', name: 'x' }, catalog)).toEqual({
      ok: false,
      refusal: {
        reason: "the name 'x' is taken by 'x', which this system removes (an element by that name would be removed too); restore it or pick another name",
        path: '$.blocks[0].name',
      },
    });
    expect(applyCommand(doc, current, { kind: 'addBlock', type: 'ubx/random', name: 'z' }, catalog).ok).toBe(true);
    const named = applyCommand(doc, current, { kind: 'addBlock', type: 'ubx/random' }, catalog);
    expect(named.ok && named.root.blocks).toEqual([{ name: 'random', type: 'ubx/random' }]);
    const f2 = modelFilesFrom({
      'lib/merged.usc': {
        system: {
          imports: ['stdtypes', 'random'],
          blocks: [
            { name: 'random', type: 'ubx/random' },
            { name: 'y', type: 'ubx/random' },
          ],
        },
      },
    });
    const again = openDocument({ path: 'top.usc', root: { subsystems: [{ load: 'lib/merged.usc' }], remove: { blocks: ['random'] } }, files: f2 }, catalog);
    const auto = applyCommand(again.doc, again.current, { kind: 'addBlock', type: 'ubx/random' }, catalog);
    expect(auto.ok && auto.root.blocks).toEqual([{ name: 'random_2', type: 'ubx/random' }]);
  });
});
