import { promises as fs, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { compose, flatToJson, readModel } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { canvasGraph, placeNodes } from '../canvas/gestures';
import { AUTOSAVE_KEY, type SaveStorage } from './autosave';
import { createDocumentStore } from './documentStore';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const fetchText = async (p: string): Promise<string | undefined> => fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined);

function memoryStorage(): SaveStorage & { map: Map<string, string> } {
  const map = new Map<string, string>();
  return { map, getItem: (k) => map.get(k) ?? null, setItem: (k, v) => void map.set(k, v), removeItem: (k) => void map.delete(k) };
}

/** An example's text, synchronously (the reader's file provider). */
function exampleText(p: string): string | undefined {
  try {
    return readFileSync(path.join(examples, p), 'utf8');
  } catch {
    return undefined;
  }
}

const store = (storage?: SaveStorage) => createDocumentStore({ fetchText, catalogPath: 'catalog.json', storage });

describe('editing the document', () => {
  it('overrides an inherited value, undoes and redoes it, marking the document dirty', async () => {
    const s = store();
    await s.open('composition/deep_composition.usc');
    expect([s.getState().dirty, s.getState().canUndo]).toEqual([false, false]);
    expect(s.apply({ kind: 'setConfig', block: 'left/a/rnd', key: 'loglevel', value: 4 })).toBeUndefined();
    const st = s.getState();
    expect(st.flat?.configurations.find((c) => c.name === 'left/a/rnd')?.from['loglevel']).toBe('');
    expect(st.document?.root.configurations?.at(-1)).toEqual({ name: 'left/a/rnd', config: { loglevel: 4 } });
    expect(st.texts['composition/deep_composition.usc']).toContain('name = "left/a/rnd", config = { loglevel = 4 }');
    expect([st.dirty, st.canUndo, st.canRedo]).toEqual([true, true, false]);
    s.undo();
    expect(s.getState().flat?.configurations.find((c) => c.name === 'left/a/rnd')?.config['loglevel']).toBeUndefined();
    expect([s.getState().dirty, s.getState().canRedo]).toEqual([false, true]);
    s.redo();
    expect(s.getState().flat?.configurations.find((c) => c.name === 'left/a/rnd')?.config['loglevel']).toBe(4);
  });

  it('counts every document it shows (opened, new, discarded), so what components hold for one is keyed apart from the next', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    const first = s.getState().opened;
    await s.open('flat/pid/system.usc');
    expect(s.getState().opened).toBe(first + 1);
    expect(s.apply({ kind: 'setConfig', block: 'plant', key: 'Ki', value: 0.3 })).toBeUndefined();
    expect(s.getState().opened).toBe(first + 1);
    s.discardLocal();
    expect(s.getState().opened).toBe(first + 2);
    s.newSystem();
    expect(s.getState().opened).toBe(first + 3);
    // The trigger relations setting is the user's, kept from one document to the next.
    s.setShowTriggers(true);
    await s.open('robot/robot_cart.usc');
    expect(s.getState().showTriggers).toBe(true);
  });

  it('keeps the document when a command is refused, and says why', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    const before = s.getState().document;
    const r = s.apply({ kind: 'connect', src: 'setpoint.out', tgt: 'trig.active_chain' });
    expect(r?.reason).toBe("'setpoint.out' is double[1] but 'trig.active_chain' is int[1]");
    expect(s.getState().refusal).toMatchObject({ command: 'connect', reason: r?.reason });
    expect(s.getState().document).toBe(before);
    expect(s.getState().canUndo).toBe(false);
    s.dismissRefusal();
    expect(s.preview({ kind: 'connect', src: 'setpoint.out', tgt: 'trig.active_chain' })?.reason).toBe(r?.reason);
    expect(s.preview({ kind: 'deleteBlock', name: 'y0' })).toBeUndefined();
    expect([s.getState().document, s.getState().refusal]).toEqual([before, undefined]);
  });

  it('puts a dropped block and a dropped subsystem at the nearest free spot, by the size the composed layout gives them', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    const drawn = () => {
      const st = s.getState();
      return placeNodes(canvasGraph(st.flat, st.removed, st.catalog, st.collapsed, st.layout).nodes, st.layout).filter((n) => n.parentId === undefined);
    };
    const boxOf = (id: string) => {
      const n = drawn().find((m) => m.id === id);
      return { ...(n?.position ?? { x: NaN, y: NaN }), width: n?.width ?? 0, height: n?.height ?? 0 };
    };
    const overlapping = (): string[][] => {
      const ns = drawn();
      return ns.flatMap((a, i) =>
        ns
          .slice(i + 1)
          .filter(
            (b) =>
              a.position.x < b.position.x + (b.width ?? 0) &&
              b.position.x < a.position.x + (a.width ?? 0) &&
              a.position.y < b.position.y + (b.height ?? 0) &&
              b.position.y < a.position.y + (a.height ?? 0),
          )
          .map((b) => [a.id, b.id]),
      );
    };
    const controller = boxOf('block:controller');
    expect(s.apply({ kind: 'addBlock', type: 'ubx/ramp_double' }, { x: controller.x + 5, y: controller.y + 5 })).toBeUndefined();
    expect(overlapping()).toEqual([]);
    expect(s.getState().layout['block:ramp_double']).not.toEqual({ x: controller.x + 5, y: controller.y + 5 });
    expect(await s.mount('composition/pipeline.usc', { x: controller.x, y: controller.y })).toBeUndefined();
    expect(boxOf('group:pipeline').width).toBeGreaterThan(300);
    expect(overlapping()).toEqual([]);
    // Undone, the drop goes with its place; a drag still puts a node exactly where it is dropped, over another or not.
    s.undo();
    expect(s.getState().layout['group:pipeline']).toBeUndefined();
    s.moveNode('block:ramp_double', { x: controller.x, y: controller.y });
    expect(s.getState().layout['block:ramp_double']).toEqual({ x: controller.x, y: controller.y });
  });

  it('builds a new system: a block dropped at a place, a mounted example, a connection; exported, it composes the same', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    s.newSystem();
    expect(s.getState().status).toBe('ready');
    expect(s.apply({ kind: 'addBlock', type: 'ubx/ramp_double' }, { x: 10, y: 20 })).toBeUndefined();
    expect(s.getState().selected).toBe('ramp_double');
    expect(await s.mount('composition/pipeline.usc', { x: 300, y: 0 })).toBeUndefined();
    expect(s.apply({ kind: 'connect', src: 'ramp_double.out', tgt: 'pipeline/sat.in' })).toMatchObject({ reason: expect.stringContaining('already driven') });
    expect(s.apply({ kind: 'deleteConnection', src: 'pipeline/sine.y', tgt: 'pipeline/sat.in' })).toBeUndefined();
    expect(s.apply({ kind: 'connect', src: 'ramp_double.out', tgt: 'pipeline/sat.in' })).toBeUndefined();
    expect(s.apply({ kind: 'deleteBlock', name: 'pipeline/debug' })).toBeUndefined();
    const st = s.getState();
    expect(st.layout).toEqual({ 'block:ramp_double': { x: 10, y: 20 }, 'group:pipeline': { x: 300, y: 0 } });
    const out = s.exportUsc();
    expect(out?.name).toBe('untitled.usc');
    expect(out?.text).toContain('pipeline = bd.load("composition/pipeline.usc")');
    expect(out?.text).toContain('blocks = { "pipeline/debug" }');
    const read = await readModel(['untitled.usc'], { read: (p) => (p === 'untitled.usc' ? out?.text : exampleText(p)) });
    expect(read.diagnostics).toEqual([]);
    const again = compose(read.roots, read.files);
    expect(again.flat && flatToJson(again.flat)).toBe(s.exportFlat()?.text);
  });

  it('autosaves the document and restores it on reload; discard goes back to the file it came from', async () => {
    const storage = memoryStorage();
    const s = store(storage);
    await s.open('flat/pid/system.usc');
    expect(storage.map.has(AUTOSAVE_KEY)).toBe(false);
    s.apply({ kind: 'deleteBlock', name: 'y0' });
    expect(JSON.parse(storage.map.get(AUTOSAVE_KEY) ?? '{}')).toMatchObject({ path: 'flat/pid/system.usc', origin: 'flat/pid/system.usc' });
    const reloaded = store(storage);
    expect(await reloaded.restoreSaved()).toBe(true);
    const st = reloaded.getState();
    expect([st.status, st.root, st.dirty]).toEqual(['ready', 'flat/pid/system.usc', true]);
    expect(st.flat?.blocks.map((b) => b.name)).not.toContain('y0');
    reloaded.discardLocal();
    expect(reloaded.getState().flat?.blocks.map((b) => b.name)).toContain('y0');
    expect(reloaded.getState().dirty).toBe(false);
    expect(storage.map.has(AUTOSAVE_KEY)).toBe(false);
    expect(await store(storage).restoreSaved()).toBe(false);
  });

  it('drops the autosave of an edited document when another file is opened', async () => {
    const storage = memoryStorage();
    const s = store(storage);
    await s.open('flat/pid/system.usc');
    s.apply({ kind: 'deleteBlock', name: 'y0' });
    expect(storage.map.has(AUTOSAVE_KEY)).toBe(true);
    await s.open('flat/random/system.usc');
    expect(storage.map.has(AUTOSAVE_KEY)).toBe(false);
  });

  it('refuses to mount a file that does not read, or cannot be fetched', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    expect((await s.mount('composition/nowhere.usc'))?.reason).toContain("cannot find usc file 'composition/nowhere.usc'");
    const failing = createDocumentStore({ fetchText: async (p) => (p.startsWith('flat/') ? fetchText(p) : Promise.reject(new Error('offline'))) });
    await failing.open('flat/pid/system.usc');
    expect((await failing.mount('composition/pipeline.usc'))?.reason).toBe('composition/pipeline.usc: cannot fetch: offline');
    expect(failing.getState().refusal?.command).toBe('mount');
  });

  it('refuses an edit while no system is open, saying so, and records the refusal', () => {
    const s = store();
    expect(s.apply({ kind: 'deleteBlock', name: 'x' })).toEqual({ reason: 'no system is open: open one or start a new system', path: '$' });
    expect(s.getState().refusal).toEqual({ reason: 'no system is open: open one or start a new system', path: '$', command: 'deleteBlock' });
  });

  it('records a move as an undo step only when a place changes', async () => {
    const s = store();
    await s.open('composition/removal.usc');
    expect(s.getState().canUndo).toBe(false);
    // a node with no place yet (the layout computes it) gets one: a move
    s.moveNode('block:trig', { x: 1, y: 2 });
    expect([s.getState().canUndo, s.getState().layout['block:trig']]).toEqual([true, { x: 1, y: 2 }]);
    s.undo();
    expect([s.getState().canUndo, s.getState().layout['block:trig']]).toEqual([false, undefined]);
    s.moveNodes({ 'block:trig': { x: 1, y: 2 }, 'group:pipe': { x: 3, y: 4 } });
    expect(s.getState().canUndo).toBe(true);
    s.undo();
    s.moveNodes({ 'block:trig': { x: 1, y: 2 }, 'group:pipe': { x: 3, y: 4 } });
    // put back where they are: no step; one of them moved (only y): a step
    s.moveNodes({ 'block:trig': { x: 1, y: 2 }, 'group:pipe': { x: 3, y: 4 } });
    s.undo();
    expect(s.getState().canUndo).toBe(false);
    s.moveNodes({ 'block:trig': { x: 1, y: 2 }, 'group:pipe': { x: 3, y: 4 } });
    s.moveNodes({ 'block:trig': { x: 1, y: 2 }, 'group:pipe': { x: 3, y: 5 } });
    expect(s.getState().layout['group:pipe']).toEqual({ x: 3, y: 5 });
    s.undo();
    expect([s.getState().canUndo, s.getState().layout['group:pipe']]).toEqual([true, { x: 3, y: 4 }]);
    // only x: a step as well
    s.moveNodes({ 'block:trig': { x: 9, y: 2 } });
    s.undo();
    expect(s.getState().layout['block:trig']).toEqual({ x: 1, y: 2 });
    expect(s.getState().canUndo).toBe(true);
  });

  it('keeps a renamed block or subsystem selected, and its place', async () => {
    const s = store();
    await s.open('composition/removal.usc');
    s.moveNode('group:pipe', { x: 5, y: 6 });
    s.selectGroup('pipe');
    expect(s.apply({ kind: 'renameMount', name: 'pipe', to: 'p' })).toBeUndefined();
    expect([s.getState().selectedGroup, s.getState().layout]).toEqual(['p', { 'group:p': { x: 5, y: 6 } }]);
    s.select('trig');
    s.moveNode('block:trig', { x: 7, y: 8 });
    expect(s.apply({ kind: 'renameBlock', name: 'trig', to: 'top' })).toBeUndefined();
    expect(s.getState().selected).toBe('top');
    // the block keeps its place under its new name; the subsystem keeps its own
    expect(s.getState().layout).toEqual({ 'group:p': { x: 5, y: 6 }, 'block:top': { x: 7, y: 8 } });
    expect(s.getState().document?.root.configurations?.find((c) => c.name === 'top')?.config['chain0']).toEqual([{ b: '#p/trig', num_steps: 1 }]);
  });

  it('shows a -c merge read-only', async () => {
    const s = store();
    await s.open(['flat/pid/system.usc', 'flat/pid/deploy.usc']);
    expect(s.apply({ kind: 'deleteBlock', name: 'y0' })?.reason).toContain('read-only');
  });

  it('opens a file from disk and a catalog of ones own blocks', async () => {
    const s = store();
    await s.openLocal(
      'mine.usc',
      'local bd = require("blockdiagram")\nreturn bd.system { subsystems = { p = bd.load("flat/pid/system.usc") }, blocks = { { name = "x", type = "my/block" } } }\n',
    );
    expect(s.getState().origin).toBe('local:mine.usc');
    expect(s.getState().problems.map((p) => p.text)).toContainEqual(expect.stringContaining("unknown block type 'my/block'"));
    expect(
      s.openCatalog('{"version":1,"blocks":[{"type":"my/block","kind":"cblock","ports":[{"name":"in","in":{"type":"double","len":1}}]}]}'),
    ).toBeUndefined();
    expect(s.getState().problems.map((p) => p.text)).not.toContainEqual(expect.stringContaining("unknown block type 'my/block'"));
    expect(s.apply({ kind: 'connect', src: 'p/setpoint.out', tgt: 'x.in' })).toBeUndefined();
    expect(s.openCatalog('[]')).toContain('not a block catalog');
  });

  it('fills a trig chain from the dataflow order', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    const chain = s.dataflowChain('trig');
    // A feedback loop (plant -> controller -> actuator -> plant): Kahn's order breaks it at the first name in byte order.
    expect(chain.ok && chain.items.map((c) => c.block)).toEqual(['setpoint', 'actuator', 'plant', 'controller']);
    expect(s.dataflowChain('plant')).toMatchObject({ ok: false, refusal: { reason: "'plant' is not a trigger block" } });
    expect(s.getState().document?.root.schedules).toBeUndefined();
  });
});
