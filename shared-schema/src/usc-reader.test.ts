import { describe, expect, it } from 'vitest';
import { formatDiagnostic } from './diagnostics.js';
import { memoryFiles } from './paths.js';
import { readModel } from './usc-reader.js';

const read = (files: Record<string, string>, roots = ['system.usc'], options = {}) => readModel(roots, memoryFiles(files), options);
const firstError = async (files: Record<string, string>, options = {}): Promise<string> => {
  const r = await read(files, ['system.usc'], options);
  expect(r.diagnostics.length).toBeGreaterThan(0);
  return formatDiagnostic(r.diagnostics[0]!);
};

describe('usc reader', () => {
  it('reads a system and the files it loads', async () => {
    const r = await read({
      'system.usc': `local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes" },
  subsystems = { sub = bd.load("lib/sub.usc"), bd.load("lib/common.json") },
  blocks = { { name = "a", type = "ubx/random" } },
  configurations = { { name = "a", config = { min_max_config = { min = 1, max = 0.5 }, list = { 1, 2 }, e = {} } } },
}`,
      'lib/sub.usc': `return bd.system { blocks = { { name = "b", type = "ubx/trig" } } }`,
      'lib/common.json': `{ "blocks": [ { "name": "c", "type": "ubx/trig" } ] }`,
    });
    expect(r.diagnostics).toEqual([]);
    expect(r.roots).toEqual(['system.usc']);
    expect(Object.keys(r.files).sort()).toEqual(['lib/common.json', 'lib/sub.usc', 'system.usc']);
    const sys = r.files['system.usc']!;
    expect(sys.system.subsystems).toEqual([{ load: 'lib/common.json' }, { name: 'sub', load: 'lib/sub.usc' }]);
    expect(sys.loads).toEqual({ 'lib/sub.usc': 'lib/sub.usc', 'lib/common.json': 'lib/common.json' });
    expect(sys.system.configurations?.[0]?.config).toEqual({ min_max_config: { min: 1, max: 0.5 }, list: [1, 2], e: {} });
    expect(r.files['lib/sub.usc']!.system.blocks).toEqual([{ name: 'b', type: 'ubx/trig' }]);
  });

  it('reports validation errors at the element line with the Lua path', async () => {
    expect(
      await firstError({
        'system.usc': `return bd.system {\n  blocks = {\n    { name = "a", type = "t" },\n    { name = "b", typ = "t" },\n  },\n}`,
      }),
    ).toBe("system.usc:4: blocks[2].typ: unknown key 'typ'");
  });

  it('keeps Lua syntax and runtime errors with their file and line', async () => {
    expect(await firstError({ 'system.usc': 'return bd.system {\n  blocks = { x = = 1 },\n}' })).toMatch(/^system\.usc:2: /);
    expect(await firstError({ 'system.usc': 'local x = nil\nreturn x.y' })).toMatch(/^system\.usc:2: attempt to index/);
    expect(await firstError({ 'system.usc': 'error({})' })).toBe('system.usc:1: error object is a table value');
  });

  it('raises bd.load and require errors at the calling line', async () => {
    expect(await firstError({ 'system.usc': '\nlocal s = bd.load("nope.usc")' })).toBe("system.usc:2: cannot find usc file 'nope.usc' (tried: nope.usc)");
    expect(await firstError({ 'system.usc': 'local io = require("io")' })).toBe(
      "system.usc:1: module 'io' is not available in usc files (only 'blockdiagram' and 'utils')",
    );
    expect(
      await firstError({
        'system.usc': 'return bd.system { subsystems = { a = bd.load("a.usc") } }',
        'a.usc': 'return bd.system { subsystems = { b = bd.load("system.usc") } }',
      }),
    ).toBe('a.usc:1: include cycle: system.usc -> a.usc -> system.usc');
  });

  it('raises errors of the wrapped library functions at the usc line', async () => {
    expect(await firstError({ 'system.usc': '-- 1\nlocal x = string.format("%d", "x")' })).toMatch(
      /^system\.usc:2: bad argument #2 to '\?' \(number expected, got string\)$/,
    );
    expect(await firstError({ 'system.usc': '-- 1\n\nlocal x = ("x"):find(nil)' })).toMatch(/^system\.usc:3: bad argument/);
    expect(await firstError({ 'system.usc': 'local x = table.move(nil, 1, 2, 3)' })).toMatch(/^system\.usc:1: attempt to index/);
  });

  it('refuses a file that returns no system', async () => {
    expect(await firstError({ 'system.usc': '-- none\nlocal t = bd.system {}\nreturn 1' })).toBe(
      'system.usc:2: the file does not return a system (return bd.system { ... })',
    );
  });

  it('offers no io, os, debug, load or bytecode', async () => {
    for (const name of ['io', 'os', 'debug', 'load', 'loadstring', 'dofile', 'package', 'collectgarbage']) {
      const r = await read({ 'system.usc': `assert(${name} == nil, "${name} is there")\nreturn bd.system {}` });
      expect(r.diagnostics.map((d) => formatDiagnostic(d))).toEqual([]);
    }
    expect(await firstError({ 'system.usc': 'return string.dump(print)' })).toBe("system.usc:1: attempt to call field 'dump' (a nil value)");
    // Lua 5.1's loadstring would run bytecode: the reader refuses it, in any file.
    expect(await firstError({ 'system.usc': '\nlocal s = bd.load("b.usc")', 'b.usc': '\x1bLuaQ\x00\x01\x04' })).toBe(
      'b.usc:1: attempt to load a binary chunk (usc files are text)',
    );
  });

  it('stops endless loops and runaway memory with an error', async () => {
    expect(await firstError({ 'system.usc': 'local x = 0\nwhile true do x = x + 1 end' }, { maxSteps: 100_000 })).toMatch(
      /^system\.usc:2: step limit exceeded \(100000 instructions\)$/,
    );
    expect(
      await firstError(
        { 'system.usc': 'local t = {}\nfor i = 1, 1e9 do t[i] = string.rep("x", 1000) .. i end' },
        {
          maxMemory: 8 * 1024 * 1024,
          // The memory limit is what this checks: on a loaded machine (or
          // under a mutation run's instrumentation) 10 s may come first.
          maxTime: 120_000,
        },
      ),
    ).toMatch(/^system\.usc:1: memory limit exceeded/);
  }, 150_000);

  it('gives utils.deepcopy and keeps copied systems systems', async () => {
    const r = await read({
      'system.usc': `local utils = require("utils")
local base = bd.system { blocks = { { name = "a", type = "t" } } }
local copy = utils.deepcopy(base)
copy.blocks[1].name = "b"
return bd.system { subsystems = { x = base, y = copy } }`,
    });
    expect(r.diagnostics).toEqual([]);
    expect(r.files['system.usc']!.system.subsystems).toEqual({
      x: { blocks: [{ name: 'a', type: 't' }] },
      y: { blocks: [{ name: 'b', type: 't' }] },
    });
  });

  it('reads .json roots and their usc mounts', async () => {
    const r = await read(
      {
        'm.json': '{ "subsystems": [ { "name": "s", "load": "s.usc" } ] }',
        's.usc': 'return bd.system { blocks = { { name = "a", type = "t" } } }',
      },
      ['./m.json'],
    );
    expect(r.diagnostics).toEqual([]);
    expect(r.roots).toEqual(['m.json']);
    expect(r.files['s.usc']!.system.blocks).toEqual([{ name: 'a', type: 't' }]);
  });

  it('reports JSON errors by JSON path', async () => {
    const r = await read({ 'm.json': '{ "blocks": [ { "name": "a", "type": null } ] }' }, ['m.json']);
    expect(formatDiagnostic(r.diagnostics[0]!)).toBe('m.json: $.blocks[0].type: expected a string, got null');
  });
});

describe('usc reader compatibility helpers', () => {
  it("names a bad argument to a utils helper at the usc file's line", async () => {
    const r = await read({
      'system.usc': `local utils = require("utils")
local parts = utils.split(5, ",")
return bd.system {}`,
    });
    expect(r.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["system.usc:2: bad argument #1 to 'utils.split' (string expected, got number)"]);
  });

  it('writes numbers with tostring as Lua 5.1 does and offers the runtime utils', async () => {
    const r = await read({
      'system.usc': `local utils = require("utils")
local names = utils.map(function(v) return "b" .. tostring(v / 2) end, { 2, 4 })
local parts = utils.split("a,,b", ",")
assert(#parts == 3 and parts[2] == "", "split keeps empty pieces")
assert(utils.foldr(function(acc, v) return acc .. v end, "", { "x", "y" }) == "xy")
assert(utils.exec == nil and utils.file_exists == nil, "no I/O helpers in the editor")
assert(utils.strip("  s ") == "s")
assert(utils.tab2str({ b = 1, a = "x" }) == '{a="x",b=1}')
assert(utils.sorted_keys({ b = 1, a = 2 })[1] == "a")
assert(utils.table_merge({ a = 1 }, { b = 2 }).b == 2)
return bd.system { blocks = { { name = names[1], type = "t" }, { name = names[2], type = "t" } } }`,
    });
    expect(r.diagnostics).toEqual([]);
    expect(r.files['system.usc']!.system.blocks?.map((b) => b.name)).toEqual(['b1', 'b2']);
  });
});

describe('JSON syntax errors', () => {
  it('name the line and column', async () => {
    const r = await read({ 'm.json': '{\n  "blocks": [ }' }, ['m.json']);
    expect(formatDiagnostic(r.diagnostics[0]!)).toBe('m.json: invalid JSON: line 2 column 15: unexpected character');
  });
});

describe('sandbox limits cannot be caught away', () => {
  it('stops a loop that catches the step limit with pcall', async () => {
    expect(await firstError({ 'system.usc': 'while true do pcall(function() while true do end end) end' }, { maxSteps: 50_000 })).toMatch(
      /^system\.usc:1: step limit exceeded/,
    );
  });

  it('stops a file when the memory limit hits while a host function hands text over', async () => {
    const fill = 'local t = {}\nfor i = 1, 5 * 1024 do t[i] = string.rep("y", 1000) .. i end\n';
    const files = {
      'system.usc': `${fill}local ok = pcall(bd.load, "big.usc")\nreturn bd.system {}`,
      'big.usc': `return bd.system {}\n--${'x'.repeat(4_000_000)}`,
    };
    expect(await firstError(files, { maxMemory: 8 * 1024 * 1024 })).toBe('system.usc:1: memory limit exceeded (8388608 bytes)');
  });

  it('applies tiny limits to the file, not to the sandbox itself', async () => {
    const loop = 'local x = 0\nfor i = 1, 5000 do x = x + i end\nreturn bd.system {}';
    expect(await firstError({ 'system.usc': loop }, { maxSteps: 1 })).toBe('system.usc:2: step limit exceeded (1 instructions)');
    expect(await firstError({ 'system.usc': 'return bd.system {}' }, { maxMemory: 1 })).toBe('system.usc:1: memory limit exceeded (1 bytes)');
  });

  it('names the usc line when the step limit hits in utils', async () => {
    const big = `local utils = require("utils")\nlocal t = { ${'{}, '.repeat(50_000)} }\nlocal c = utils.deepcopy(t)\nreturn bd.system {}`;
    expect(await firstError({ 'system.usc': big }, { maxSteps: 500_000 })).toBe('system.usc:3: step limit exceeded (500000 instructions)');
  });

  it('stops a loop that catches the limits with xpcall', async () => {
    const handler = 'function(e) return e end';
    expect(await firstError({ 'system.usc': `while true do xpcall(function() while true do end end, ${handler}) end` }, { maxSteps: 50_000 })).toMatch(
      /^system\.usc:1: step limit exceeded/,
    );
    expect(
      await firstError(
        { 'system.usc': `local t = {}\nwhile true do xpcall(function() for i = 1, 1e9 do t[#t + 1] = string.rep("x", 1000) .. i end end, ${handler}) end` },
        { maxMemory: 8 * 1024 * 1024 },
      ),
    ).toMatch(/^system\.usc:1: memory limit exceeded/);
  });

  it('refuses pattern matching that would run in C for too long', async () => {
    expect(await firstError({ 'system.usc': 'local s = string.rep("a", 1000)\nlocal r = s:find(".-.-.-.-.-b")' })).toMatch(
      /^system\.usc:2: string\.find: pattern too costly/,
    );
    // After a tail call no frame of the file is left: the file, line 1.
    expect(await firstError({ 'system.usc': 'return string.rep("a", 1000):match(".-.-.-b")' })).toMatch(/^system\.usc:1: string\.match: /);
    const ok = await read({ 'system.usc': 'assert(("a.b"):find(".", 1, true) == 2)\nassert(("sub/x"):match("^(.-)/") == "sub")\nreturn bd.system {}' });
    expect(ok.diagnostics).toEqual([]);
  });
});

describe('JSON models in the runtime order', () => {
  it('load each mount as it comes, before the rest of the system is checked', async () => {
    const r = await read(
      {
        'm.json': '{ "blocks": [ { "name": "a" } ], "subsystems": { "s": { "load": "s.usc" } } }',
        's.usc': 'return bd.system { blokcs = {} }',
      },
      ['m.json'],
    );
    expect(formatDiagnostic(r.diagnostics[0]!)).toBe("s.usc:1: blokcs: unknown key 'blokcs'");
  });

  it('find include cycles through .json and .usc files', async () => {
    const r = await read(
      {
        'system.usc': 'return bd.system { subsystems = { m = bd.load("m.json") } }',
        'm.json': '{ "subsystems": [ { "name": "x", "load": "system.usc" } ] }',
      },
      ['system.usc'],
    );
    expect(formatDiagnostic(r.diagnostics[0]!)).toBe('m.json: $.subsystems[0].load: include cycle: system.usc -> m.json -> system.usc');
  });

  it('read .usc mounts of .json mounts of .usc files', async () => {
    const r = await read(
      {
        'system.usc': 'return bd.system { subsystems = { m = bd.load("lib/m.json") } }',
        'lib/m.json': '{ "subsystems": { "leaf": { "load": "leaf.usc" } } }',
        'lib/leaf.usc': 'return bd.system { blocks = { { name = "b", type = "ubx/trig" } } }',
      },
      ['system.usc'],
    );
    expect(r.diagnostics).toEqual([]);
    expect(Object.keys(r.files).sort()).toEqual(['lib/leaf.usc', 'lib/m.json', 'system.usc']);
    expect(r.files['lib/m.json']!.loads).toEqual({ 'leaf.usc': 'lib/leaf.usc' });
  });
});

describe('deep nesting', () => {
  it('is an error, not an exception', async () => {
    const deepJson = `{ "configurations": [ { "name": "a", "config": { "x": ${'['.repeat(200000)}${']'.repeat(200000)} } } ] }`;
    const r = await read({ 'm.json': deepJson }, ['m.json']);
    expect(r.diagnostics.length).toBe(1);
    const deepLua = `return bd.system { configurations = { { name = "a", config = { x = ${'{'.repeat(300)}${'}'.repeat(300)} } } } }`;
    const l = await read({ 'system.usc': deepLua });
    expect(l.diagnostics.length).toBe(1);
  });
});

describe('bd.load in a tail call', () => {
  it('still names the file', async () => {
    expect(await firstError({ 'system.usc': '-- x\nreturn bd.load("nope.usc")' })).toBe("system.usc:1: cannot find usc file 'nope.usc' (tried: nope.usc)");
  });
});
