// The selection in the store: Ctrl+click-like changes add and take out,
// the single-selection fields follow (set only for exactly one), select
// all and clear, a deleted selection is one batch (one undo step) and a
// refused one deletes nothing; moves of several nodes are one step.
import { promises as fs } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { createDocumentStore } from './documentStore';
import { allOf, mountPaths, selectionDeleteCommands, withChanges } from './selection';
import { NO_SELECTION } from './state';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const fetchText = async (p: string): Promise<string | undefined> => fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined);
const names = (s: ReturnType<typeof createDocumentStore>) => s.getState().flat?.blocks.map((b) => b.name);

describe('the selection', () => {
  it('adds and takes out elements; the single fields are set only while one element is selected', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    s.select('rnd1');
    expect(s.getState().selected).toBe('rnd1');
    s.changeSelection([
      { element: { kind: 'block', name: 'rnd2' }, selected: true },
      { element: { kind: 'block', name: 'nope' }, selected: true },
    ]);
    expect(s.getState().selection.blocks).toEqual(['rnd1', 'rnd2']);
    expect(s.getState().selected).toBeUndefined();
    s.changeSelection([{ element: { kind: 'block', name: 'rnd1' }, selected: false }]);
    expect(s.getState().selected).toBe('rnd2');
    const [c] = s.getState().flat?.connections ?? [];
    if (c === undefined) throw new Error('the example has connections');
    s.changeSelection([{ element: { kind: 'connection', src: c.src, tgt: c.tgt }, selected: true }]);
    expect(s.getState().selectedConnection).toBeUndefined();
    s.selectConnection(c);
    expect(s.getState().selection).toEqual({ blocks: [], groups: [], connections: [{ src: c.src, tgt: c.tgt }] });
    expect(s.getState().selectedConnection).toEqual({ src: c.src, tgt: c.tgt });
    s.selectAll();
    expect(s.getState().selection.blocks).toEqual(names(s));
    expect(s.getState().selection.connections.length).toBe(s.getState().flat?.connections.length);
    s.select(undefined);
    expect(s.getState().selection).toEqual(NO_SELECTION);
  });

  it('deletes a selection as one batch: one undo step brings all back; a refused one deletes nothing', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    s.select('rnd1');
    s.changeSelection([{ element: { kind: 'block', name: 'rnd2' }, selected: true }]);
    expect(s.deleteSelection()).toBeUndefined();
    expect(names(s)).toEqual(['rnd3', 'trig']);
    expect(s.getState().selection).toEqual(NO_SELECTION);
    s.undo();
    expect(names(s)).toEqual(['rnd1', 'rnd2', 'rnd3', 'trig']);
    expect(s.getState().canUndo).toBe(false);
  });

  it('a selection with an element that cannot go is refused whole', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('composition/deep_composition.usc');
    s.select('rnd');
    // A subsystem mounted by a subsystem is not the root's to unmount.
    s.changeSelection([{ element: { kind: 'group', path: 'left/a' }, selected: true }]);
    const before = s.getState().document;
    expect(s.deleteSelection()?.reason).toBe("'left/a' is not a subsystem mounted by this system");
    expect(s.getState().refusal?.command).toBe('batch');
    expect(s.getState().document).toBe(before);
    expect(names(s)).toContain('rnd');
    expect(s.getState().canUndo).toBe(false);
  });

  it('moves several nodes as one undo step', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    s.moveNodes({ 'block:rnd1': { x: 1, y: 2 }, 'block:rnd2': { x: 3, y: 4 } });
    expect(s.getState().layout).toEqual({ 'block:rnd1': { x: 1, y: 2 }, 'block:rnd2': { x: 3, y: 4 } });
    // The same drop reported again is no second step.
    s.moveNodes({ 'block:rnd1': { x: 1, y: 2 } });
    s.undo();
    expect(s.getState().layout).toEqual({});
    expect(s.getState().canUndo).toBe(false);
  });
});

describe('selection helpers', () => {
  it('lists every mount path once, parents first and sorted, whatever order the blocks come in', () => {
    const block = (name: string) => ({ name, type: 't', from: '' });
    const flat = {
      version: 1 as const,
      imports: [],
      blocks: [block('z/b'), block('top'), block('m/n/x'), block('m/y'), block('a/c')],
      connections: [],
      configurations: [],
      node_configurations: {},
    };
    expect(mountPaths(flat)).toEqual(['a', 'm', 'm/n', 'z']);
  });

  it('selects all that the canvas draws: no block of a collapsed subsystem, every subsystem and connection', () => {
    const block = (name: string) => ({ name, type: 't', from: '' });
    const flat = {
      version: 1 as const,
      blocks: [block('a'), block('m/x'), block('m/n/y'), block('mm')],
      connections: [{ src: 'a.o', tgt: 'm/x.i', config: {}, from: '' }],
      configurations: [],
      imports: [],
      node_configurations: {},
    };
    expect(allOf(flat)).toEqual({ blocks: ['a', 'm/x', 'm/n/y', 'mm'], groups: ['m', 'm/n'], connections: [{ src: 'a.o', tgt: 'm/x.i' }] });
    // collapsing m hides its blocks, not mm (a name that only starts like it)
    expect(allOf(flat, ['m'])).toEqual({ blocks: ['a', 'mm'], groups: ['m', 'm/n'], connections: [{ src: 'a.o', tgt: 'm/x.i' }] });
  });

  it('leaves a selection as it is when nothing changes, and deletes a subsystem without its own blocks and connections', () => {
    const one = withChanges(NO_SELECTION, [{ element: { kind: 'block', name: 'a' }, selected: true }]);
    expect(withChanges(one, [{ element: { kind: 'block', name: 'a' }, selected: true }])).toBe(one);
    const flat = {
      version: 1 as const,
      blocks: [
        { name: 'a', type: 't', from: '' },
        { name: 'm/x', type: 't', from: 'm' },
        { name: 'm/y', type: 't', from: 'm' },
        { name: 'b', type: 't', from: '' },
      ],
      connections: [
        { src: 'm/x.o', tgt: 'm/y.i' },
        { src: 'a.o', tgt: 'b.i' },
        { src: 'b.o', tgt: 'm/x.i' },
      ],
    } as unknown as Parameters<typeof selectionDeleteCommands>[1];
    const sel = {
      blocks: ['m/x', 'a'],
      groups: ['m'],
      connections: [
        { src: 'm/x.o', tgt: 'm/y.i' },
        { src: 'a.o', tgt: 'b.i' },
        { src: 'b.o', tgt: 'm/x.i' },
      ],
    };
    expect(selectionDeleteCommands(sel, flat)).toEqual([
      { kind: 'unmount', name: 'm' },
      { kind: 'deleteBlock', name: 'a' },
    ]);
  });
});
