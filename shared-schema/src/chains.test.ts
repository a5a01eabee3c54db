// The trigger chain checks (chains.ts) beyond the vectors: places, the
// composable option, and models far deeper than any recursion would take.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { check } from './check.js';
import type { FlatModel } from './flat.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

const flat = (over: Partial<FlatModel>): FlatModel => ({
  version: 1,
  imports: ['stdtypes', 'trig', 'ptrig', 'pid'],
  blocks: [],
  node_configurations: {},
  configurations: [],
  connections: [],
  ...over,
});

const trig = (name: string, from = ''): FlatModel['blocks'][number] => ({ name, type: 'ubx/trig', from });
const pid = (name: string, from = ''): FlatModel['blocks'][number] => ({ name, type: 'ubx/pid', from });
const steps = (name: string, ...blocks: string[]): FlatModel['configurations'][number] => ({
  name,
  config: { chain0: blocks.map((b) => ({ b: `#${b}` })) },
  from: {},
});

describe('trigger chains', () => {
  it('places chain problems at the chain key and unstepped blocks at the block', () => {
    const m = flat({ blocks: [trig('t'), trig('u'), pid('x')], configurations: [steps('t', 'u'), steps('u', 't')] });
    const ds = check(m, catalog, {
      positions: {
        block: (name) => ({ file: 'b.usc', line: name.length }),
        configuration: (name, key) => ({ file: 'c.usc', line: key === 'chain0' && name === 'u' ? 7 : 9 }),
        connection: () => undefined,
      },
    });
    expect(ds.map((d) => [d.code, d.severity, d.file, d.line, d.message])).toEqual([
      ['trigger-cycle', 'error', 'c.usc', 7, "block 'u' (ubx/trig): chain0 steps 't': trigger cycle t -> u -> t"],
      ['unstepped-block', 'warning', 'b.usc', 1, "block 'x' (ubx/pid) is stepped by no trigger: no chain reached from a top-level trigger steps it"],
    ]);
  });

  it('follows an active block but not the chains of an active block it steps', () => {
    const m = flat({
      blocks: [{ name: 'p', type: 'ubx/ptrig', from: '' }, { name: 'q', type: 'ubx/ptrig', from: '' }, trig('t'), pid('x'), pid('y')],
      configurations: [
        { name: 'p', config: { period: { sec: 1, usec: 0 }, chain0: [{ b: '#t' }, { b: '#q' }] }, from: {} },
        { name: 'q', config: { period: { sec: 1, usec: 0 }, chain0: [{ b: '#y' }] }, from: {} },
        steps('t', 'x'),
      ],
    });
    // q is a root of its own (active): y is stepped by its thread
    expect(check(m, catalog)).toEqual([]);
    // checked as composable, each active block is reported; werror makes it an error
    const ds = check(m, catalog, { composable: true, werror: true });
    expect(ds.map((d) => [d.code, d.severity])).toEqual([
      ['active-in-composable', 'error'],
      ['active-in-composable', 'error'],
    ]);
  });

  it('walks nestings and cycles far deeper than a recursion could', () => {
    const n = 20_000;
    const names = Array.from({ length: n }, (_, i) => `t${i}`);
    const blocks = [...names.map((t) => trig(t)), pid('x')];
    const configurations = names.map((t, i) => steps(t, i + 1 < n ? `t${i + 1}` : 'x'));
    expect(check(flat({ blocks, configurations }), catalog)).toEqual([]);
    configurations[n - 1] = steps(`t${n - 1}`, 't0', 'x');
    const ds = check(flat({ blocks, configurations }), catalog);
    expect(ds.map((d) => d.code)).toEqual(['trigger-cycle']);
    // the text of a long cycle stays short
    expect(ds[0]?.message).toBe("block 't19999' (ubx/trig): chain0 steps 't0': trigger cycle t0 -> t1 -> t2 -> (19995 more) -> t19998 -> t19999 -> t0");
  });
});
