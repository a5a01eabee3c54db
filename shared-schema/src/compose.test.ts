import { describe, expect, it } from 'vitest';
import { compose } from './compose.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { modelFilesFrom, type ModelFiles } from './usc-reader.js';
import type { System } from './system.js';

/** Model files made directly from systems, as the editor's document holds them. */
function files(systems: Record<string, System>): ModelFiles {
  return modelFilesFrom(Object.fromEntries(Object.entries(systems).map(([p, system]) => [p, { system }])));
}

const stage: System = {
  blocks: [
    { name: 'f', type: 'ubx/math_double' },
    { name: 'g', type: 'ubx/math_double' },
    { name: 'trig', type: 'ubx/trig' },
  ],
  connections: [{ src: 'g.y', tgt: 'f.x' }],
  schedules: [{ trig: 'trig', plugin: 'mine', options: { who: '#f' } }],
};

describe('compose', () => {
  it('flattens systems held in memory (no files read)', () => {
    const r = compose('root.json', files({ 'root.json': { subsystems: { s: { load: 'stage.json' } } }, 'stage.json': { ...stage, schedules: [] } }));
    expect(r.diagnostics).toEqual([]);
    expect(r.flat?.blocks.map((b) => `${b.name}@${b.from}`)).toEqual(['s/f@s', 's/g@s', 's/trig@s']);
    expect(r.flat?.connections[0]).toEqual({ src: 's/g.y', tgt: 's/f.x', type: 'ubx/lfds_cyclic', config: {}, from: 's' });
    expect(flatToJson(r.flat!)).toMatch(/\n$/);
    expect(r.positions.block('s/f')).toEqual({ file: 'stage.json', jsonPath: '$.blocks[0].name' });
    expect(r.positions.connection('s/g.y', 's/f.x')).toEqual({ file: 'stage.json', jsonPath: '$.connections[0].src' });
    expect(r.positions.block('nope')).toBeUndefined();
  });

  it('runs an injected schedule plugin with the request and the flat model', () => {
    const seen: unknown[] = [];
    const r = compose('stage.json', files({ 'stage.json': stage }), {
      plugins: {
        mine: (input) => {
          seen.push(input.request);
          expect(input.system.blocks).toHaveLength(3);
          return { chain0: [{ b: '#f', num_steps: 2 }], chain1: [] };
        },
      },
    });
    expect(r.diagnostics).toEqual([]);
    expect(seen).toEqual([{ trig: 'trig', plugin: 'mine', from: '', options: { who: '#f' } }]);
    expect(r.flat?.configurations.find((c) => c.name === 'trig')?.config).toEqual({ chain0: [{ b: '#f', num_steps: 2 }], chain1: [] });
    expect(r.schedules).toEqual([{ trig: 'trig', from: '', plugin: 'mine', chains: { chain0: [{ b: '#f', num_steps: 2 }], chain1: [] } }]);
  });

  it('reports a plugin answer that is not a schedule, naming the plugin', () => {
    const texts = (answer: unknown): string[] =>
      compose('stage.json', files({ 'stage.json': stage }), { plugins: { mine: () => answer } }).diagnostics.map((d) => formatDiagnostic(d));
    expect(texts({ chain0: [{ b: '#nope' }] })).toEqual([
      "stage.json: $.schedules[0].trig: schedule plugin 'mine' answered an invalid schedule: chain0[0].b: unknown block 'nope'",
    ]);
    expect(texts([])[0]).toMatch(/expected an object of chains$/);
    expect(texts({ order: [] })[0]).toMatch(/unexpected key 'order'$/);
    // Every other way an answer is not a schedule, each named with where it is.
    const why = (answer: unknown): string | undefined => texts(answer)[0]?.replace(/^.*answered an invalid schedule: /, '');
    expect(why({ chain0: 'x' })).toBe('chain0: expected a list');
    expect(why({ chain0: {} })).toBeUndefined(); // an empty table is an empty list
    expect(why({ chain0: [3] })).toBe('chain0[0]: expected an object');
    expect(why({ chain0: [{ b: '#f', steps: 1 }] })).toBe("chain0[0]: unexpected key 'steps'");
    expect(why({ chain0: [{ b: '#f' }, { num_steps: 1 }] })).toBe("chain0[1]: missing key 'b'");
    expect(why({ chain0: [{ b: 'f' }] })).toBe('chain0[0].b: expected "#block"');
    expect(why({ chain0: [{ b: 7 }] })).toBe('chain0[0].b: expected "#block"');
    expect(why({ chain0: [{ b: '#f', num_steps: '2' }] })).toBe('chain0[0].num_steps: expected a number');
    expect(why({ chain0: [{ b: '#f', every: true }] })).toBe('chain0[0].every: expected a number');
    expect(why({ chain0: [{ b: '#f', num_steps: 2, every: 3 }], chain1: [] })).toBeUndefined();
    expect(
      compose('stage.json', files({ 'stage.json': stage }), {
        plugins: {
          mine: () => {
            throw new Error('boom');
          },
        },
      }).diagnostics.map((d) => d.message),
    ).toEqual(["schedule plugin 'mine' failed: boom"]);
  });

  it('turns warnings into errors with werror', () => {
    const sys: System = {
      blocks: [{ name: 'f', type: 'ubx/math_double' }],
      configurations: [
        { name: 'f', config: { func: 'sin' } },
        { name: 'f', config: { func: 'cos' } },
      ],
    };
    const plain = compose('a.json', files({ 'a.json': sys }));
    expect(plain.flat).toBeDefined();
    expect(plain.diagnostics.map((d) => d.severity)).toEqual(['warning']);
    const strict = compose('a.json', files({ 'a.json': sys }), { werror: true });
    expect(strict.flat).toBeUndefined();
    expect(formatDiagnostic(strict.diagnostics[0]!, true)).toBe(
      "a.json: $.configurations[1].name: configuration key 'func' of block 'f' is set twice in one system; the first wins",
    );
  });

  it('resolves loads of in-memory files relative to the loading file', () => {
    const f = modelFilesFrom({ 'top/root.json': { system: { subsystems: { s: { load: '../lib/s.json' } } } }, 'lib/s.json': { system: stage } });
    expect(f['top/root.json']!.loads).toEqual({ '../lib/s.json': 'lib/s.json' });
  });

  it('merges command-line files strongly, later files winning', () => {
    const a: System = { blocks: [{ name: 'p', type: 'ubx/trig' }], configurations: [{ name: 'p', config: { x: 1, y: 1 } }] };
    const b: System = { blocks: [{ name: 'p', type: 'ubx/ptrig' }], configurations: [{ name: 'p', config: { x: 2 } }] };
    const r = compose(
      ['a.json', 'b.json'],
      files({ 'a.json': { ...a, imports: ['trig'], node_configurations: { n: { type: 'int', config: 1 } } }, 'b.json': b }),
    );
    expect(r.flat?.blocks).toEqual([{ name: 'p', type: 'ubx/ptrig', from: '' }]);
    expect(r.positions.import('trig')).toEqual({ file: 'a.json', jsonPath: '$.imports[0]' });
    expect(r.positions.nodeConfiguration('n')).toEqual({ file: 'a.json', jsonPath: '$.node_configurations.n' });
    expect(r.positions.configuration('p', 'y')).toEqual({ file: 'a.json', jsonPath: '$.configurations[0].name' });
    expect(r.flat?.configurations[0]?.config).toEqual({ x: 2, y: 1 });
  });
});

describe('positions of elements named like an imported module', () => {
  it("a block 'trig' is declared at its line in blocks and its values at their keys, not at the imports line", async () => {
    const { readModel } = await import('./usc-reader.js');
    const { memoryFiles } = await import('./paths.js');
    const text = [
      'return bd.system {',
      '  imports = { "stdtypes", "trig", "cart_trajgen" },',
      '  blocks = {',
      '    { name = "trig", type = "ubx/trig" },',
      '    { name = "cart_trajgen", type = "ubx/cart_trajgen" },',
      '  },',
      '  configurations = {',
      '    { name = "trig", config = {',
      '        loglevel = 3 } },',
      '  },',
      '}',
    ].join('\n');
    const read = await readModel(['s.usc'], memoryFiles({ 's.usc': text }));
    const r = compose(['s.usc'], read.files);
    expect(r.positions.block('trig')).toEqual({ file: 's.usc', line: 4 });
    expect(r.positions.block('cart_trajgen')).toEqual({ file: 's.usc', line: 5 });
    expect(r.positions.configuration('trig', 'loglevel')).toEqual({ file: 's.usc', line: 9 });
    expect(r.positions.import('trig')).toEqual({ file: 's.usc', line: 2 });
  });
});
