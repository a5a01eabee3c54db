import { promises as fs } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { createDocumentStore, type DocumentStore } from './documentStore';
import type { FetchText } from './readFetched';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../examples');

/** The repository's examples/ as the server gives them, plus extra files in memory. */
function files(extra: Record<string, string> = {}): FetchText & { fetched: string[] } {
  const fetched: string[] = [];
  const fetchText = async (p: string): Promise<string | undefined> => {
    fetched.push(p);
    if (p in extra) return extra[p];
    return fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined);
  };
  return Object.assign(fetchText, { fetched });
}

const store = (fetchText: FetchText, catalogPath: string | undefined = 'catalog.json'): DocumentStore => createDocumentStore({ fetchText, catalogPath });

describe('document store', () => {
  it('opens the PID example: the flat model, its files and the catalog', async () => {
    const s = store(files());
    await s.open('flat/pid/system.usc');
    const st = s.getState();
    expect(st.status).toBe('ready');
    expect(st.root).toBe('flat/pid/system.usc');
    expect(Object.keys(st.files)).toEqual(['flat/pid/system.usc']);
    expect(st.flat?.blocks.map((b) => b.name)).toEqual(['actuator', 'controller', 'plant', 'setpoint', 'trig', 'y0']);
    expect(st.flat?.connections).toHaveLength(10);
    expect(st.catalog?.blocks.some((b) => b.type === 'ubx/pid')).toBe(true);
    expect(st.problems).toEqual([]);
  });

  it('lists the trigger chain problems: blocks stepped by no trigger, cycles, active blocks in the composition', async () => {
    const unstepped = [
      'return bd.system {',
      '  imports = { "stdtypes", "trig", "ptrig", "pid" },',
      '  blocks = { { name = "p", type = "ubx/ptrig" }, { name = "t", type = "ubx/trig" }, { name = "u", type = "ubx/trig" },',
      '    { name = "x", type = "ubx/pid" } },',
      '  configurations = { { name = "p", config = { period = { sec = 1, usec = 0 }, chain0 = { { b = "#t" } } } },',
      '    { name = "t", config = { chain0 = { { b = "#u" } } } },',
      '    { name = "u", config = { chain0 = { { b = "#t" } } } } },',
      '}',
    ].join('\n');
    const s = store(files({ 'mine/cycle.usc': unstepped }));
    await s.open('mine/cycle.usc');
    expect(s.getState().problems).toEqual([
      {
        severity: 'error',
        text: "mine/cycle.usc:7: block 'u' (ubx/trig): chain0 steps 't': trigger cycle t -> u -> t",
        file: 'mine/cycle.usc',
        line: 7,
        subject: { block: 'u', key: 'chain0' },
      },
      {
        severity: 'warning',
        text: "mine/cycle.usc:3: warning: block 'p' (ubx/ptrig) is active but declared in the composition; bind it at deploy time instead, so that the system stays composable",
        file: 'mine/cycle.usc',
        line: 3,
        subject: { block: 'p' },
      },
      {
        severity: 'warning',
        text: "mine/cycle.usc:4: warning: block 'x' (ubx/pid) is stepped by no trigger: no chain reached from an active block steps it",
        file: 'mine/cycle.usc',
        line: 4,
        subject: { block: 'x' },
      },
    ]);
  });

  it('merges a deploy-time file over a system, as ubx-launch -c system.usc,deploy.usc', async () => {
    const s = store(files());
    await s.open(['flat/pid/system.usc', 'flat/pid/deploy.usc']);
    const st = s.getState();
    expect(st.status).toBe('ready');
    expect([st.root, st.roots]).toEqual(['flat/pid/system.usc,flat/pid/deploy.usc', ['flat/pid/system.usc', 'flat/pid/deploy.usc']]);
    expect(st.flat?.blocks.find((b) => b.name === 'ptrig')?.type).toBe('ubx/ptrig');
    expect(st.flat?.configurations.find((c) => c.name === 'ptrig')?.config.chain0).toEqual([{ b: '#trig', num_steps: 1 }]);
  });

  it('fetches the files a system loads, relative to the loading file, each once', async () => {
    const fetchText = files();
    const s = store(fetchText);
    await s.open('composition/deep_composition.usc');
    const st = s.getState();
    expect(st.status).toBe('ready');
    expect(Object.keys(st.files).sort()).toEqual(['composition/deep_composition.usc', 'composition/deep_leaf.usc', 'composition/deep_mid.usc']);
    expect(new Set(fetchText.fetched).size).toBe(fetchText.fetched.length);
    expect(st.flat?.blocks.find((b) => b.name === 'left/a/rnd')?.from).toBe('left/a');
    expect(st.positions?.block('left/a/rnd')?.file).toBe('composition/deep_leaf.usc');
  });

  it('shows a Lua error of the root file as FILE:LINE: message', async () => {
    const s = store(files({ 'bad/broken.usc': 'local bd = require("blockdiagram")\nreturn bd.system {\n  blocks = { { name = "a" type = "x" } },\n}\n' }));
    await s.open('bad/broken.usc');
    const st = s.getState();
    expect(st.status).toBe('failed');
    expect(st.flat).toBeUndefined();
    expect(st.problems[0]?.severity).toBe('error');
    expect(st.problems[0]?.text).toMatch(/^bad\/broken\.usc:3: /);
    expect([st.problems[0]?.file, st.problems[0]?.line]).toEqual(['bad/broken.usc', 3]);
    expect(Object.keys(st.texts)).toEqual(['bad/broken.usc']);
    s.showSource({ file: 'bad/broken.usc', line: 3 });
    expect(s.getState().source).toEqual({ file: 'bad/broken.usc', line: 3 });
    s.showSource({ file: 'elsewhere.usc', line: 1 });
    expect(s.getState().source).toBeUndefined();
  });

  it('names the file and line of a bd.load that finds no file', async () => {
    const s = store(files({ 'bad/missing.usc': 'local bd = require("blockdiagram")\n\nreturn bd.system { subsystems = { x = bd.load("nowhere.usc") } }\n' }));
    await s.open('bad/missing.usc');
    const st = s.getState();
    expect(st.status).toBe('failed');
    expect(st.problems[0]?.text).toMatch(/^bad\/missing\.usc:3: cannot find usc file 'nowhere\.usc'/);
  });

  it('shows a compose error (a connection to an unknown block) with its line', async () => {
    const text =
      'local bd = require("blockdiagram")\nreturn bd.system {\n  blocks = { { name = "r", type = "ubx/random" } },\n  connections = { { src = "r.rnd", tgt = "ghost.seed" } },\n}\n';
    const s = store(files({ 'bad/compose.usc': text }));
    await s.open('bad/compose.usc');
    const st = s.getState();
    expect(st.status).toBe('failed');
    expect(st.problems.map((p) => p.text)).toContainEqual(expect.stringMatching(/^bad\/compose\.usc:4: .*unknown block 'ghost'/));
  });

  it('keeps the canvas of a model that composes but fails a catalog check, listing the check', async () => {
    const text = 'local bd = require("blockdiagram")\nreturn bd.system {\n  imports = { "random" },\n  blocks = { { name = "r", type = "ubx/nosuch" } },\n}\n';
    const s = store(files({ 'bad/type.usc': text }));
    await s.open('bad/type.usc');
    const st = s.getState();
    expect(st.status).toBe('ready');
    expect(st.flat?.blocks).toHaveLength(1);
    expect(st.problems[0]?.text).toMatch(/unknown block type 'ubx\/nosuch'/);
  });

  it('reports a fetch that fails (not a 404) as an error of the root', async () => {
    const s = store(async (p) => {
      if (p === 'catalog.json') return undefined;
      throw new Error('connection refused');
    });
    await s.open('flat/pid/system.usc');
    const st = s.getState();
    expect(st.status).toBe('failed');
    expect(st.problems.map((p) => p.text)).toEqual(['flat/pid/system.usc: cannot fetch: connection refused']);
  });

  it('opens without a catalog, warning that ports are not shown', async () => {
    const s = store(files({ 'none.json': undefined as unknown as string }), 'none.json');
    await s.open('flat/pid/system.usc');
    const st = s.getState();
    expect(st.status).toBe('ready');
    expect(st.catalog).toBeUndefined();
    expect(st.problems).toEqual([{ severity: 'warning', text: 'none.json: not found; ports are not shown' }]);
  });

  it('notifies subscribers: loading, then ready; the last open wins', async () => {
    const s = store(files());
    const seen: string[] = [];
    const off = s.subscribe(() => seen.push(`${s.getState().status}:${s.getState().root}`));
    await Promise.all([s.open('composition/deep_composition.usc'), s.open('flat/pid/system.usc')]);
    off();
    expect(s.getState().root).toBe('flat/pid/system.usc');
    expect(s.getState().flat?.blocks.some((b) => b.name === 'plant')).toBe(true);
    expect(seen.at(-1)).toBe('ready:flat/pid/system.usc');
    expect(seen).not.toContain('ready:composition/deep_composition.usc');
  });

  it('selects known blocks only, and clears the selection on open', async () => {
    const s = store(files());
    await s.open('flat/pid/system.usc');
    s.select('plant');
    expect(s.getState().selected).toBe('plant');
    s.select('ghost');
    expect(s.getState().selected).toBeUndefined();
    s.select('plant');
    await s.open('flat/pid/system.usc');
    expect(s.getState().selected).toBeUndefined();
  });

  it('selects a connection by its ends (one end may be absent), a block or a connection at a time', async () => {
    const s = store(files());
    await s.open('flat/pid/system.usc');
    s.select('plant');
    s.selectConnection({ src: 'setpoint.out', tgt: null });
    expect([s.getState().selected, s.getState().selectedConnection]).toEqual([undefined, { src: 'setpoint.out', tgt: null }]);
    s.selectConnection({ src: 'setpoint.out', tgt: 'plant.des' });
    expect(s.getState().selectedConnection).toBeUndefined();
    s.selectConnection({ src: 'y0', tgt: 'plant.msr' });
    s.select('plant');
    expect([s.getState().selected, s.getState().selectedConnection]).toEqual(['plant', undefined]);
  });

  it('selects a subsystem by mount path, one thing at a time', async () => {
    const s = store(files());
    await s.open('composition/deep_composition.usc');
    s.selectGroup('left/a');
    expect([s.getState().selectedGroup, s.getState().selected]).toEqual(['left/a', undefined]);
    s.select('rnd');
    expect([s.getState().selectedGroup, s.getState().selected]).toEqual([undefined, 'rnd']);
    s.selectGroup('lef');
    expect([s.getState().selectedGroup, s.getState().selected]).toEqual([undefined, undefined]);
  });

  it('collapses and expands subsystems, refusing paths that are none, dropping a selection it hides', async () => {
    const s = store(files());
    await s.open('composition/deep_composition.usc');
    s.select('left/a/rnd');
    s.toggleCollapsed('right');
    s.toggleCollapsed('left/a');
    expect(s.getState().collapsed).toEqual(['left/a', 'right']);
    expect(s.getState().selected).toBeUndefined();
    s.toggleCollapsed('rnd');
    s.toggleCollapsed('');
    s.toggleCollapsed('lef');
    expect(s.getState().collapsed).toEqual(['left/a', 'right']);
    s.toggleCollapsed('right');
    expect(s.getState().collapsed).toEqual(['left/a']);
    await s.open('composition/deep_composition.usc');
    expect(s.getState().collapsed).toEqual([]);
  });
});
