import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import { compose } from '../compose.js';
import { flatToJson } from '../flat.js';
import { nodeFiles } from '../node/files.js';
import type { System } from '../system.js';
import { modelFilesFrom, readModel } from '../usc-reader.js';
import { composableWarnings, composeDeploy, deployBindings, deployPathFor, triggerCandidates, triggerKind } from './deployDocument.js';
import { composeDocument, type EditDocument } from './document.js';

const examples = resolve(dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(examples, 'catalog.json'), 'utf8')));

/** An example as an editor document (its root as read, its loads). */
async function exampleDoc(path: string): Promise<EditDocument> {
  const read = await readModel([path], nodeFiles(examples));
  return { path, root: read.files[path]?.system ?? {}, files: read.files };
}

describe('deployPathFor', () => {
  it('is deploy.usc beside the system', () => {
    expect(deployPathFor('flat/pid/system.usc')).toBe('flat/pid/deploy.usc');
    expect(deployPathFor('untitled.usc')).toBe('deploy.usc');
  });
});

describe('triggerKind', () => {
  it('reads the catalog attributes, else knows the standard trig types', () => {
    expect(triggerKind(catalog, 'ubx/ptrig')).toEqual({ trigger: true, active: true });
    expect(triggerKind(catalog, 'ubx/trig')).toEqual({ trigger: true, active: false });
    expect(triggerKind(catalog, 'ubx/random')).toEqual({ trigger: false, active: false });
    expect(triggerKind(undefined, 'ubx/ptrig')).toEqual({ trigger: true, active: true });
  });
});

describe('triggerCandidates', () => {
  it('is the top trig of each schedule: a nested trig stepped by its parent is none', async () => {
    const doc = await exampleDoc('composition/rndchain.usc');
    const flat = composeDocument(doc, catalog).composed.flat;
    expect(flat).toBeDefined();
    expect(triggerCandidates(flat!, catalog)).toEqual([{ name: 'trig', type: 'ubx/trig', from: '', boundBy: [] }]);
  });
  it('says which active block of the deploy document binds it', async () => {
    const doc = await exampleDoc('flat/pid/system.usc');
    const deploy = (await readModel(['flat/pid/deploy.usc'], nodeFiles(examples))).files['flat/pid/deploy.usc']!.system;
    const flat = composeDocument(doc, catalog).composed.flat!;
    expect(triggerCandidates(flat, catalog, deploy)).toEqual([{ name: 'trig', type: 'ubx/trig', from: '', boundBy: ['ptrig'] }]);
    expect(deployBindings(deploy, catalog)).toEqual([
      { block: 'ptrig', type: 'ubx/ptrig', trigs: ['trig'], config: { period: { sec: 0, usec: 10000 }, sched_policy: 'SCHED_FIFO', sched_priority: 50 } },
    ]);
  });
  it('lists every unstepped passive trig, at any depth', () => {
    const files = modelFilesFrom({
      'lib.usc': { system: { imports: ['trig'], blocks: [{ name: 't', type: 'ubx/trig' }] } },
    });
    const root: System = {
      subsystems: { a: { load: 'lib.usc' }, b: { load: 'lib.usc' } },
      blocks: [{ name: 'top', type: 'ubx/trig' }],
      configurations: [{ name: 'top', config: { chain0: [{ b: '#a/t' }] } }],
    };
    const flat = composeDocument({ path: 'root.usc', root, files }, catalog).composed.flat!;
    expect(triggerCandidates(flat, catalog).map((c) => [c.name, c.from])).toEqual([
      ['b/t', 'b'],
      ['top', ''],
    ]);
  });
});

describe('composeDeploy', () => {
  it('merges the deploy document after the system, as ubx-launch -c system.usc,deploy.usc', async () => {
    const doc = await exampleDoc('flat/pid/system.usc');
    const read = await readModel(['flat/pid/system.usc', 'flat/pid/deploy.usc'], nodeFiles(examples));
    const expected = compose(read.roots, read.files, { catalog }).flat!;
    const deploy = read.files['flat/pid/deploy.usc']!.system;
    const merged = composeDeploy(doc, { path: 'flat/pid/deploy.usc', system: deploy }, catalog);
    expect(merged.checked.filter((d) => d.severity === 'error')).toEqual([]);
    expect(flatToJson(merged.composed.flat!)).toBe(flatToJson(expected));
  });
});

describe('composableWarnings', () => {
  it('warns of an active block in the composition, at the root or in a subsystem', () => {
    const files = modelFilesFrom({ 'sub.usc': { system: { imports: ['ptrig'], blocks: [{ name: 'p', type: 'ubx/ptrig' }] } } });
    const root: System = {
      subsystems: { s: { load: 'sub.usc' } },
      blocks: [
        { name: 'q', type: 'ubx/ptrig' },
        { name: 't', type: 'ubx/trig' },
      ],
    };
    const flat = composeDocument({ path: 'root.usc', root, files }, catalog).composed.flat!;
    expect(composableWarnings(flat, catalog).map((w) => w.message)).toEqual([
      "block 'q' (ubx/ptrig) is active but declared in the composition; bind it at deploy time instead, so that the system stays composable",
      "block 's/p' (ubx/ptrig) is active but declared in subsystem 's'; active blocks belong to deploy-time files",
    ]);
  });
  it('is quiet for a composable system', async () => {
    const doc = await exampleDoc('composition/rndchain.usc');
    expect(composableWarnings(composeDocument(doc, catalog).composed.flat!, catalog)).toEqual([]);
  });
});
