import { promises as fs } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { compose, flatToJson, memoryFiles, readModel } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { AUTOSAVE_KEY, type SaveStorage } from './autosave';
import { deployedCanvas, deployViewOf } from './deployEditing';
import { createDocumentStore } from './documentStore';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const fetchText = async (p: string): Promise<string | undefined> => fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined);

function memoryStorage(): SaveStorage & { map: Map<string, string> } {
  const map = new Map<string, string>();
  return { map, getItem: (k) => map.get(k) ?? null, setItem: (k, v) => void map.set(k, v), removeItem: (k) => void map.delete(k) };
}

const store = (storage?: SaveStorage) => createDocumentStore({ fetchText, catalogPath: 'catalog.json', storage });
const FIFO = { period: { sec: 0, usec: 1000 }, sched_policy: 'SCHED_FIFO', sched_priority: 10, autostop_steps: 200 };

describe('the deploy document in the store', () => {
  it('binds a ptrig beside the root: candidates, bindings and the merged model follow; undo and redo cover it', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    expect(deployViewOf(s.getState())?.candidates.map((c) => [c.name, c.boundBy])).toEqual([['trig', []]]);
    expect(s.applyDeploy({ kind: 'bind', trig: 'trig', config: FIFO })).toBeUndefined();
    const st = s.getState();
    expect(st.deploy?.path).toBe('flat/pid/deploy.usc');
    expect([st.dirty, st.canUndo]).toEqual([true, true]);
    const view = deployViewOf(st);
    expect(view?.candidates.map((c) => [c.name, c.boundBy])).toEqual([['trig', ['ptrig']]]);
    expect(view?.bindings.map((b) => b.block)).toEqual(['ptrig']);
    expect(view?.merged?.blocks.some((b) => b.name === 'ptrig')).toBe(true);
    expect(view?.problems.filter((p) => p.severity === 'error')).toEqual([]);
    // The canvas draws the root alone until "show deployed" is on.
    expect(deployedCanvas(st).flat?.blocks.some((b) => b.name === 'ptrig')).toBe(false);
    s.setShowDeployed(true);
    expect(deployedCanvas(s.getState()).flat?.blocks.some((b) => b.name === 'ptrig')).toBe(true);
    s.undo();
    expect([s.getState().deploy?.system.blocks, s.getState().dirty]).toEqual([undefined, false]);
    s.redo();
    expect(s.getState().deploy?.system.blocks).toEqual([{ name: 'ptrig', type: 'ubx/ptrig' }]);
  });

  it('a refused binding keeps the deploy document and says why', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    const refused = s.applyDeploy({ kind: 'bind', trig: 'trig', config: { ...FIFO, sched_priority: 200 } });
    expect(refused).toEqual({
      reason: `block 'ptrig' (ubx/ptrig): config 'sched_priority': 200, expected 1..99 (when sched_policy is "SCHED_FIFO")`,
      path: '$.configurations[0].config.sched_priority',
    });
    expect(s.getState().refusal?.reason).toBe(refused?.reason);
    expect([s.getState().deploy, s.getState().canUndo]).toEqual([undefined, false]);
  });

  it('a root edit and a deploy edit undo in the order they were made', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    s.applyDeploy({ kind: 'bind', trig: 'trig', config: FIFO });
    s.apply({ kind: 'setConfig', block: 'plant', key: 'Ki', value: 0.3 });
    s.undo();
    expect(s.getState().deploy?.system.blocks?.length).toBe(1);
    expect(s.getState().flat?.configurations.find((c) => c.name === 'plant')?.config['Ki']).toBe(0.2);
    s.undo();
    expect(s.getState().deploy?.system.blocks).toBeUndefined();
  });

  it('exports what the runtime merges: [system, deploy.usc] read back composes to the view merged', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    s.applyDeploy({ kind: 'bind', trig: 'trig', config: FIFO });
    s.applyDeploy({ kind: 'exportPort', src: 'controller.out' });
    const exported = s.exportDeploy();
    expect(exported?.name).toBe('deploy.usc');
    const system = s.exportUsc();
    const read = await readModel(['a/system.usc', 'a/deploy.usc'], memoryFiles({ 'a/system.usc': system!.text, 'a/deploy.usc': exported!.text }));
    const flat = compose(read.roots, read.files, { catalog: s.getState().catalog }).flat;
    expect(flatToJson(flat!)).toBe(flatToJson(deployViewOf(s.getState())!.merged!));
  });

  it('opens the example deploy.usc into the deploy view, and refuses one that does not compose with the system', async () => {
    const s = store();
    await s.open('flat/pid/system.usc');
    expect(await s.openDeploy('flat/pid/deploy.usc')).toBeUndefined();
    expect(deployViewOf(s.getState())?.bindings.map((b) => [b.block, b.config['sched_priority']])).toEqual([['ptrig', 50]]);
    // The root's file has no deploy document: one beside it is a local change.
    expect(s.getState().dirty).toBe(true);
    expect(
      await s.openLocalDeploy(
        'other.usc',
        'return bd.system { blocks = { { name = "p", type = "ubx/ptrig" } }, configurations = { { name = "p", config = { chain0 = { { b = "#nosuch" } } } } } }',
      ),
    ).toMatchObject({
      reason: expect.stringContaining('does not compose with flat/pid/system.usc'),
    });
    expect(s.getState().deploy?.from).toBe('flat/pid/deploy.usc');
    s.closeDeploy();
    expect(s.getState().deploy).toBeUndefined();
  });

  it('warns of an active block in the composition itself', async () => {
    const s = store();
    s.newSystem();
    s.apply({ kind: 'addBlock', type: 'ubx/ptrig' });
    expect(deployViewOf(s.getState())?.warnings.map((w) => w.block)).toEqual(['ptrig']);
  });

  it('is autosaved with the document and restored with it', async () => {
    const storage = memoryStorage();
    const s = store(storage);
    await s.open('flat/pid/system.usc');
    s.applyDeploy({ kind: 'bind', trig: 'trig', config: FIFO });
    expect(JSON.parse(storage.map.get(AUTOSAVE_KEY) ?? '{}').deploy?.system?.blocks).toEqual([{ name: 'ptrig', type: 'ubx/ptrig' }]);
    const again = store(storage);
    expect(await again.restoreSaved()).toBe(true);
    expect(deployViewOf(again.getState())?.bindings.map((b) => b.block)).toEqual(['ptrig']);
    again.discardLocal();
    expect(again.getState().deploy).toBeUndefined();
    expect(storage.map.has(AUTOSAVE_KEY)).toBe(false);
  });
});
