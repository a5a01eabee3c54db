import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { main } from './cli.js';

const vectors = resolve(dirname(fileURLToPath(import.meta.url)), '../vectors');

async function usc(cwd: string, ...argv: string[]): Promise<{ code: number; out: string; err: string }> {
  let out = '';
  let err = '';
  const code = await main(argv, { out: (t) => (out += t), err: (t) => (err += t), cwd, env: {} });
  return { code, out, err };
}

describe('usc CLI', () => {
  it('flattens to canonical JSON', async () => {
    const r = await usc(join(vectors, 'named-mount'), 'flatten', 'system.usc');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^\{"blocks":\[\{"from":"gen","name":"gen\/rnd"/);
    expect(r.out.endsWith('\n')).toBe(true);
  });

  it('merges files as ubx-launch -c a,b', async () => {
    const dir = join(vectors, 'cmdline-merge-strong');
    const r = await usc(dir, 'flatten', ...(await import('node:fs')).readFileSync(join(dir, 'args'), 'utf8').trim().split(','));
    expect(r.out).toBe((await import('node:fs')).readFileSync(join(dir, 'expected.json'), 'utf8'));
  });

  it('exits 1 with FILE:LINE: message on bad input', async () => {
    const r = await usc(join(vectors, 'unknown-key-block'), 'validate', 'system.usc');
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/^system\.usc:\d+: blocks\[\d\]\.\w+: unknown key/);
    const cat = await usc(join(vectors, 'catalog-required'), 'validate', '--catalog', '../../../examples/catalog.json', 'system.usc');
    expect(cat.err).toBe(
      "system.usc:4: block 'rnd' (ubx/random): required config 'min_max_config' is not set\n" +
        "system.usc:4: warning: block 'rnd' (ubx/random) is stepped by no trigger: no chain reached from a top-level trigger steps it\n",
    );
  });

  it('validates good files, converts and prints schedules', async () => {
    expect((await usc(join(vectors, 'basic-flat'), 'validate', 'system.usc')).out).toBe('system.usc: ok\n');
    const lua = await usc(join(vectors, 'json-model'), 'convert', 'system.json', '--to', 'usc');
    expect(lua.out).toMatch(/^local bd = require\("blockdiagram"\)\n\nreturn bd\.system \{\n/);
    const json = await usc(join(vectors, 'named-mount'), 'convert', 'sub.usc', '--to', 'json');
    expect(JSON.parse(json.out).blocks[0]).toEqual({ name: 'rnd', type: 'ubx/random' });
    const s = await usc(join(vectors, 'schedule-dataflow'), 'schedule', 'system.usc');
    expect(s.out).toContain("trig.chain0 (dataflow, from ''): #a/trig #b/trig #src\n");
  });

  it('refuses bad usage with status 2', async () => {
    expect((await usc(vectors, 'frobnicate', 'x')).code).toBe(2);
    expect((await usc(vectors, 'flatten')).code).toBe(2);
    expect((await usc(vectors, 'convert', 'x.usc')).code).toBe(2);
  });
});

describe('usc CLI with executable schedule plugins', () => {
  it('runs them as the runtime does and reports their failures', async () => {
    const { mkdtempSync, writeFileSync, chmodSync, rmSync } = await import('node:fs');
    const { tmpdir } = await import('node:os');
    const dir = mkdtempSync(join(tmpdir(), 'usc-plugins-'));
    try {
      const plugin = (name: string, body: string): void => {
        writeFileSync(join(dir, name), `#!/bin/sh\ncat >/dev/null\n${body}\n`);
        chmodSync(join(dir, name), 0o755);
      };
      plugin('fixed', `echo '{"chain0":[{"b":"#f","num_steps":2}]}'`);
      plugin('broken', 'exit 3');
      plugin('chatty', 'echo "not json"');
      const sys = (p: string): string =>
        `return bd.system {\n  imports = { "stdtypes", "math_double", "trig" },\n  blocks = { { name = "f", type = "ubx/math_double" }, { name = "t", type = "ubx/trig" } },\n  configurations = { { name = "f", config = { func = "sin" } } },\n  schedules = { { trig = "t", plugin = "${p}" } },\n}\n`;
      for (const p of ['fixed', 'broken', 'chatty', 'missing']) writeFileSync(join(dir, `${p}.usc`), sys(p));
      const ok = await usc(dir, 'flatten', '--plugin-path', '.', 'fixed.usc');
      expect(ok.err).toBe('');
      expect(ok.out).toContain('"config":{"chain0":[{"b":"#f","num_steps":2}]},"from":{"chain0":""},"name":"t"');
      expect((await usc(dir, 'flatten', '--plugin-path', '.', 'broken.usc')).err).toBe("broken.usc:5: schedule plugin 'broken' failed (exit status 3)\n");
      expect((await usc(dir, 'flatten', '--plugin-path', '.', 'chatty.usc')).err).toMatch(
        /^chatty\.usc:5: schedule plugin 'chatty' answered invalid JSON: line 1 column 1: /,
      );
      expect((await usc(dir, 'flatten', '--plugin-path', '.', 'missing.usc')).err).toBe(
        "missing.usc:5: schedule plugin 'missing' not found (plugin path: .)\n",
      );
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});

describe('usc CLI on hostile files', () => {
  it('prints no raw control bytes, refuses what is no regular file, exits 1', async () => {
    const { mkdtempSync, writeFileSync, rmSync } = await import('node:fs');
    const { execFileSync } = await import('node:child_process');
    const { tmpdir } = await import('node:os');
    const dir = mkdtempSync(join(tmpdir(), 'usc-hostile-'));
    try {
      writeFileSync(join(dir, 'esc.usc'), 'print("\\27[2J", 1)\nerror("\\27[31mred")\n');
      writeFileSync(
        join(dir, 'key.usc'),
        'return bd.system { blocks = { { name = "a", type = "t" } }, configurations = { { name = "a", config = { ["\\27]0;x"] = 1 } } } }\n',
      );
      writeFileSync(join(dir, 'deep.json'), `{ "blocks": ${'['.repeat(100_000)}${']'.repeat(100_000)} }`);
      execFileSync('mkfifo', [join(dir, 'fifo.usc')]);
      writeFileSync(join(dir, 'loads-fifo.usc'), '-- a FIFO would block the reader for ever\nreturn bd.system { subsystems = { f = bd.load("fifo.usc") } }\n');
      const esc = await usc(dir, 'validate', 'esc.usc');
      expect(esc).toEqual({ code: 1, out: '', err: '\\027[2J\t1\nesc.usc:2: \\027[31mred\n' });
      const key = await usc(dir, 'validate', '--catalog', join(vectors, '../../examples/catalog.json'), 'key.usc');
      expect(key.code).toBe(1);
      expect(key.err).not.toMatch(/\u001b/);
      const deep = await usc(dir, 'validate', 'deep.json');
      expect(deep.err).toBe(`deep.json: $.blocks${'[0]'.repeat(199)}: nested deeper than 200 levels\n`);
      expect(await usc(dir, 'validate', 'loads-fifo.usc')).toEqual({ code: 1, out: '', err: 'loads-fifo.usc:2: fifo.usc: not a regular file\n' });
      expect((await usc(dir, 'flatten', 'fifo.usc')).err).toBe('fifo.usc: not a regular file\n');
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});
