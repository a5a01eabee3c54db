// Commands through the store: node configurations added, used by a value,
// refused when the type does not fit (the document and the history stay),
// undone and redone, exported as a .usc that composes to the same flat
// model; a batch as one step or none; a mount under a name made valid.
import { promises as fs, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { compose, flatToJson, readModel } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { deployViewOf } from './deployEditing';
import { configFlag } from './composedView';
import { createDocumentStore } from './documentStore';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');
const fetchText = async (p: string): Promise<string | undefined> => fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined);

describe('node configurations in the store', () => {
  it('adds one, uses it, refuses a wrong type without a history step, undoes and redoes, and exports what it shows', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    expect(s.apply({ kind: 'addNodeConfig', name: 'wide', type: 'struct random_config', config: { min: 0, max: 9 } })).toBeUndefined();
    expect(s.apply({ kind: 'useNodeConfig', block: 'rnd1', key: 'min_max_config', name: 'wide' })).toBeUndefined();
    expect(s.getState().flat?.configurations.find((c) => c.name === 'rnd1')?.config['min_max_config']).toBe('&wide');
    const before = s.getState().document;
    const refused = s.apply({ kind: 'setNodeConfig', name: 'wide', type: 'int', config: 3 });
    expect(refused?.reason).toBe(
      "block 'rnd1' (ubx/random): config 'min_max_config': node configuration '&wide' is of type 'int', expected 'struct random_config'",
    );
    expect(s.getState().document).toBe(before);
    s.undo();
    expect(s.getState().flat?.configurations.find((c) => c.name === 'rnd1')?.config['min_max_config']).toEqual({ min: 0, max: 1000000 });
    expect(s.getState().flat?.node_configurations['wide']).toBeDefined();
    s.redo();
    expect(s.getState().canRedo).toBe(false);
    const out = s.exportUsc();
    expect(out?.text).toContain('wide = { type = "struct random_config", config = { max = 9, min = 0 } }');
    const file = 'flat/random/system.usc';
    const again = await readModel([file], { read: (p) => (p === file ? out?.text : readFileSync(path.join(examples, p), 'utf8')) });
    const composed = compose(again.roots, again.files, { catalog: s.getState().catalog });
    expect(composed.flat && flatToJson(composed.flat)).toBe(s.exportFlat()?.text);
  });
});

describe('a batch of commands in the store', () => {
  it('is one undo step, and a refused batch changes nothing (no half-deleted selection, no history step)', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    s.moveNode('block:rnd1', { x: 5, y: 5 });
    const before = s.getState().document;
    expect(
      s.apply({
        kind: 'batch',
        commands: [
          { kind: 'deleteBlock', name: 'rnd2' },
          { kind: 'deleteBlock', name: 'nope' },
        ],
      })?.reason,
    ).toBe("no block 'nope'");
    expect(s.getState().document).toBe(before);
    expect(
      s.apply({
        kind: 'batch',
        commands: [
          { kind: 'deleteBlock', name: 'rnd1' },
          { kind: 'deleteBlock', name: 'rnd2' },
        ],
      }),
    ).toBeUndefined();
    expect(s.getState().flat?.blocks.map((b) => b.name)).toEqual(['rnd3', 'trig']);
    expect(s.getState().layout).toEqual({});
    s.undo();
    expect(s.getState().flat?.blocks.map((b) => b.name)).toEqual(['rnd1', 'rnd2', 'rnd3', 'trig']);
    expect(s.getState().layout).toEqual({ 'block:rnd1': { x: 5, y: 5 } });
  });
});

describe('mounting a file whose base name is no valid name', () => {
  it('mounts it under that name made valid (a leading digit gets a _), not under the fallback "block"', async () => {
    const files: Record<string, string> = { '2-stage.usc': 'return bd.system { blocks = { { name = "t", type = "ubx/trig" } } }\n' };
    const s = createDocumentStore({ fetchText: async (p) => files[p] ?? fetchText(p), catalogPath: 'catalog.json' });
    s.newSystem();
    await new Promise((r) => setTimeout(r, 50));
    expect(await s.mount('2-stage.usc')).toBeUndefined();
    expect(Object.keys(s.getState().document?.root.subsystems ?? {})).toEqual(['_2-stage']);
  });
});

describe('root commands and the deploy document', () => {
  it('a renamed or deleted block is carried into the deploy document (its ptrig chain named the old one), undone with it', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    expect(await s.openDeploy('flat/random/deploy.usc')).toBeUndefined();
    const chain = () => s.getState().deploy?.system.configurations?.find((c) => c.name === 'ptrig')?.config['chain0'];
    expect(chain()).toEqual([{ b: '#trig', num_steps: 1 }]);
    expect(s.apply({ kind: 'renameBlock', name: 'trig', to: 'tick' })).toBeUndefined();
    expect(chain()).toEqual([{ b: '#tick', num_steps: 1 }]);
    expect(deployViewOf(s.getState())?.problems.filter((p) => p.severity === 'error')).toEqual([]);
    expect(s.apply({ kind: 'deleteBlock', name: 'tick' })).toBeUndefined();
    expect(chain()).toEqual([]);
    s.undo();
    s.undo();
    expect(chain()).toEqual([{ b: '#trig', num_steps: 1 }]);
  });
});

describe('deleting what the deploy document refers to by a value of its own', () => {
  it('is refused, naming the deploy file and the value (the merge would not compose)', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('flat/random/system.usc');
    const text =
      'return bd.system { imports = { "ptrig" }, blocks = { { name = "ptrig", type = "ubx/ptrig" } },\n  configurations = { { name = "ptrig", config = { thread_name = "#rnd3", chain0 = { { b = "#trig", num_steps = 1 } } } } } }\n';
    expect(await s.openLocalDeploy('deploy.usc', text)).toBeUndefined();
    const before = s.getState().document;
    const deploy = s.getState().deploy;
    const r = s.apply({ kind: 'deleteBlock', name: 'rnd3' });
    expect(r?.reason).toMatch(/^the deploy document .*deploy\.usc still refers to it: config 'thread_name' of 'ptrig' is '#rnd3'; change that value first$/);
    expect([s.getState().document, s.getState().deploy]).toEqual([before, deploy]);
    // The one undo step is opening the deploy file: the refused delete recorded none.
    s.undo();
    expect([s.getState().deploy, s.getState().canUndo]).toEqual([undefined, false]);
  });
});

describe('declared constraints in the store (what init would refuse, before anything is exported)', () => {
  it('refuses a value that breaks its own constraint, and flags one another value made wrong, at its field', async () => {
    const s = createDocumentStore({ fetchText, catalogPath: 'catalog.json' });
    await s.open('robot/robot_basic.usc');
    const before = s.getState().document;
    const refused = s.apply({ kind: 'setConfig', block: 'robot_drv', key: 'init_jntpos', value: [1, 2] });
    expect(refused?.reason).toBe("block 'robot_drv' (ubx/robot_sim): config 'init_jntpos': 2 values, expected 1 or num_joints (3)");
    expect(s.getState().document).toBe(before);
    expect(configFlag(s.getState().problems, 'robot_drv', 'init_jntpos')).toBeUndefined();
    // an upper limit below the start position: accepted (it is a fine value itself); init_jntpos is flagged with the reason
    expect(s.apply({ kind: 'setConfig', block: 'robot_drv', key: 'pos_limits_upper', value: 0.5 })).toBeUndefined();
    expect(configFlag(s.getState().problems, 'robot_drv', 'init_jntpos')).toMatch(
      /robot_basic\.usc:\d+: block 'robot_drv' \(ubx\/robot_sim\): config 'init_jntpos': at \[2\]: 0\.6, expected <= pos_limits_upper \(0\.5\)$/,
    );
    expect(configFlag(s.getState().problems, 'robot_drv', 'pos_limits_upper')).toBeUndefined();
    s.undo();
    expect(configFlag(s.getState().problems, 'robot_drv', 'init_jntpos')).toBeUndefined();
  });
});
