// The reader in a worker thread, stopped from outside: what the VM's own
// limits cannot see (a JSON model's parse, C work) ends at the time limit
// with the file named, a worker past its heap limit is reported, and the
// reader goes on with a fresh worker.
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { formatDiagnostic } from '../diagnostics.js';
import { nodeReader } from './isolated.js';

let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'usc-isolated-'));
  writeFileSync(join(dir, 'ok.usc'), 'local bd = require("blockdiagram")\nprint("read", 1)\nreturn bd.system { subsystems = { m = bd.load("big.json") } }\n');
  // about 8 MB of blocks: parsing and validating it takes far longer than 50 ms, and none of it runs in the Lua VM
  const blocks = Array.from({ length: 200_000 }, (_, i) => `{ "name": "b${i}", "type": "ubx/trig" }`);
  writeFileSync(join(dir, 'big.json'), `{ "blocks": [ ${blocks.join(', ')} ] }`);
  writeFileSync(join(dir, 'small.json'), '{ "blocks": [ { "name": "a", "type": "ubx/trig" } ] }');
});
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('the reader in a worker thread', () => {
  it('reads, prints and names the files it reads', async () => {
    const reader = nodeReader({ cwd: dir });
    const printed: string[] = [];
    const seen: string[] = [];
    try {
      // Time enough for 8 MB on a loaded machine: this case is about what the worker forwards.
      const options = { maxTime: 120_000, print: (l: string) => printed.push(l), onFile: (f: string) => seen.push(f) };
      const { result } = await reader.read(['ok.usc'], undefined, options);
      expect(result.diagnostics).toEqual([]);
      expect(result.files['big.json']?.system.blocks?.length).toBe(200_000);
      expect(printed).toEqual(['read\t1']);
      expect(seen).toEqual(['ok.usc', 'big.json', 'ok.usc']);
    } finally {
      reader.close();
    }
  }, 180_000);

  it('ends a read past its time limit at the file being read, and reads on with a new worker', async () => {
    const reader = nodeReader({ cwd: dir, graceMs: 0 });
    try {
      const slow = await reader.read(['big.json'], undefined, { maxTime: 50 });
      expect(slow.result.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["big.json: took longer than 0.05 s (the usc reader's time limit)"]);
      expect(slow.result.diagnostics[0]?.code).toBe('lua-limit');
      const next = await reader.read(['small.json'], undefined);
      expect(next.result.diagnostics).toEqual([]);
      expect(next.result.files['small.json']?.system.blocks).toEqual([{ name: 'a', type: 'ubx/trig' }]);
    } finally {
      reader.close();
    }
  });

  it('reports a worker that runs out of its heap as the memory limit, at the file', async () => {
    const reader = nodeReader({ cwd: dir, memoryMb: 16 });
    try {
      const { result } = await reader.read(['big.json'], undefined);
      expect(result.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["big.json: needed more than 16 MB (the usc reader's memory limit)"]);
      const next = await reader.read(['small.json'], undefined);
      expect(next.result.diagnostics).toEqual([]);
    } finally {
      reader.close();
    }
  });
});
