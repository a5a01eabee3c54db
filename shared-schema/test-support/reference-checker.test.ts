// The reference checker: it accepts the vectors' hand-checked flat models
// and finds each kind of breakage it is there for.
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseFlatJson, type FlatModel } from '../src/flat.js';
import { nodeFiles } from '../src/node/files.js';
import { normalizePath } from '../src/paths.js';
import { readModel, type ModelFiles } from '../src/usc-reader.js';
import { fileConfigKeys } from './file-config-keys.js';
import { referenceProblems } from './reference-checker.js';

const here = dirname(fileURLToPath(import.meta.url));
const vectors = resolve(here, '../vectors');
const fileKeys = fileConfigKeys(resolve(here, '../../examples/catalog.json'));

async function readVector(name: string): Promise<{ roots: string[]; files: ModelFiles }> {
  const dir = join(vectors, name);
  const args = existsSync(join(dir, 'args')) ? readFileSync(join(dir, 'args'), 'utf8').trim().split(',') : ['system.usc'];
  const read = await readModel(args, nodeFiles(dir));
  expect(read.diagnostics).toEqual([]);
  return { roots: args.map(normalizePath), files: read.files };
}

function expectedFlat(name: string): FlatModel {
  const parsed = parseFlatJson(readFileSync(join(vectors, name, 'expected.json'), 'utf8'));
  if (!parsed.success) throw new Error(`${name}: expected.json is no flat model`);
  return parsed.data;
}

describe('reference checker', () => {
  const ok = readdirSync(vectors)
    .filter((n) => statSync(join(vectors, n)).isDirectory() && existsSync(join(vectors, n, 'expected.json')))
    .sort();

  it('accepts the flat model of every vector that has one', async () => {
    expect(ok.length).toBeGreaterThan(40);
    const problems: string[] = [];
    for (const name of ok) {
      const { roots, files } = await readVector(name);
      for (const p of referenceProblems(roots, files, expectedFlat(name), fileKeys)) problems.push(`${name}: ${p}`);
    }
    expect(problems).toEqual([]);
  }, 120_000); // a bound for a loaded machine (about 60 reads through the Lua VM), not a speed check

  /** The problems of the vector's flat model after `edit`. */
  async function broken(name: string, edit: (f: FlatModel) => void): Promise<string[]> {
    const { roots, files } = await readVector(name);
    const flat = expectedFlat(name);
    edit(flat);
    return referenceProblems(roots, files, flat, fileKeys);
  }

  it('finds a value that is not the one closest to the root', async () => {
    // config-closest-to-root: func is set at "", "mid" and "mid/leaf"; say mid's won
    const p = await broken('config-closest-to-root', (f) => {
      const c = f.configurations[0] as FlatModel['configurations'][number];
      c.config['func'] = 'cos';
      c.from['func'] = 'mid';
    });
    expect(p).toEqual(["'mid/leaf/f' key 'func' is from 'mid' but '' (closer to the root) sets it"]);
  });

  it('finds a winning key attributed to a level that sets another value', async () => {
    const p = await broken('config-closest-to-root', (f) => {
      (f.configurations[0] as FlatModel['configurations'][number]).config['mul'] = 1;
    });
    expect(p).toEqual(["'mid/leaf/f' key 'mul' is 1, but the strongest entry at 'mid' sets 2"]);
  });

  it('finds a key that was set and is missing', async () => {
    const p = await broken('config-closest-to-root', (f) => {
      const c = f.configurations[0] as FlatModel['configurations'][number];
      delete c.config['add'];
      delete c.from['add'];
    });
    expect(p).toEqual(["'mid/leaf/f' key 'add' is set at 'mid/leaf' and not removed, but missing"]);
  });

  it('finds a key that a remove entry took and the model still has', async () => {
    // remove-configuration-keys: the root removes robot/f's mul
    const p = await broken('remove-configuration-keys', (f) => {
      const c = f.configurations.find((x) => x.name === 'robot/f') as FlatModel['configurations'][number];
      c.config['mul'] = 2;
      c.from['mul'] = 'robot';
    });
    expect(p).toEqual(["'robot/f' key 'mul' is from 'robot', where no surviving entry sets it"]);
  });

  it('finds every reference a removed block leaves', async () => {
    // remove-block: robot/logger is removed; put back a chain entry, a connection and its configuration
    const p = await broken('remove-block', (f) => {
      const trig = f.configurations.find((x) => x.name === 'robot/trig') as FlatModel['configurations'][number];
      (trig.config['chain0'] as unknown[]).push({ b: '#robot/logger', num_steps: 1 });
      f.connections.push({ src: 'robot/f.y', tgt: 'robot/logger.x', type: 'ubx/lfds_cyclic', config: {}, from: 'robot' });
      f.configurations.push({ name: 'robot/logger', config: { func: 'exp' }, from: { func: 'robot' } });
    });
    expect(p).toContain("removed block 'robot/logger' still has a configuration");
    expect(p).toContain("removed block 'robot/logger' is still connected: 'robot/f.y' -> 'robot/logger.x'");
    expect(p).toContain("removed block 'robot/logger' is still referenced in the configuration of 'robot/trig'");
    expect(p).toContain("connection end 'robot/logger.x' names no live block");
  });

  it('finds a removed block still in the model and a live one missing', async () => {
    const p = await broken('remove-block', (f) => {
      f.blocks = f.blocks.filter((b) => b.name !== 'robot/gen');
      f.blocks.push({ name: 'robot/logger', type: 'ubx/math_double', from: 'robot' });
    });
    expect(p).toContain("block 'robot/logger' is removed but in the flat model");
    expect(p).toContain("block 'robot/gen' is declared and not removed but missing");
  });

  it('finds imports that are not the sorted union', async () => {
    const unsorted = await broken('named-mount', (f) => f.imports.reverse());
    expect(unsorted).toHaveLength(1);
    expect(unsorted[0]).toMatch(/^imports /);
    // a subsystem's import lost
    const lost = await broken('named-mount', (f) => (f.imports = f.imports.filter((i) => i !== 'random')));
    expect(lost).toHaveLength(1);
  });

  it('finds a connection end that names no block', async () => {
    const p = await broken('basic-flat', (f) => f.connections.push({ src: 'ghost.y', tgt: null, type: 'ubx/mqueue', config: {}, from: '' }));
    expect(p).toEqual(["connection end 'ghost.y' names no live block"]);
  });

  it('takes the later command-line file and an unnamed mount as the weak merge does', async () => {
    // cmdline-merge-strong (deploy.usc wins rnd's min_max_config), unnamed-merge-weak (the parent wins)
    expect(await broken('cmdline-merge-strong', () => {})).toEqual([]);
    const weak = await broken('unnamed-merge-weak', (f) => {
      const rnd = f.configurations.find((x) => x.name === 'rnd') as FlatModel['configurations'][number];
      rnd.config['min_max_config'] = { min: 7, max: 8 };
    });
    // common.usc (the unnamed mount, also at "") sets {7, 8}: the parent's {1, 1000} is the winner
    expect(weak).toEqual([`'rnd' key 'min_max_config' is {"max":8,"min":7}, but the strongest entry at '' sets {"max":1000,"min":1}`]);
    const strong = await broken('cmdline-merge-strong', (f) => {
      const rnd = f.configurations.find((x) => x.name === 'rnd') as FlatModel['configurations'][number];
      rnd.config['min_max_config'] = { min: 1, max: 2 };
    });
    expect(strong).toEqual([`'rnd' key 'min_max_config' is {"max":2,"min":1}, but the strongest entry at '' sets {"max":20,"min":10}`]);
  });
});
