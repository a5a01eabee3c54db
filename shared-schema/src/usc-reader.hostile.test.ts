// The usc reader under hostile and unlucky input (issue 12): every case
// ends with one diagnostic, its place and message as written here, no
// exception, no control byte, and within a bound on time: the limit that
// stops it, not the work it asked for. The limits: docs/shared-schema.md.
import { describe, expect, it } from 'vitest';
import { formatDiagnostic } from './diagnostics.js';
import { MAX_FILE_BYTES } from './limits.js';
import { memoryFiles } from './paths.js';
import { readModel, type ReadOptions } from './usc-reader.js';

interface HostileCase {
  files: Record<string, string>;
  roots?: string[];
  options?: ReadOptions;
  /** The first diagnostic as the CLI prints it (a RegExp where the text is long). */
  expected: string | RegExp;
}

const BD = 'local bd = require("blockdiagram")\n';
const usc = (text: string): Record<string, string> => ({ 's.usc': BD + text });
const withConfig = (value: string): string =>
  `return bd.system { blocks = { { name = "a", type = "t" } }, configurations = { { name = "a", config = { v = ${value} } } } }`;
const jsonConfig = (value: string): Record<string, string> => ({
  'm.json': `{ "blocks": [ { "name": "a", "type": "t" } ], "configurations": [ { "name": "a", "config": { "v": ${value} } } ] }`,
});
const STEP = (line: number): string => `s.usc:${line}: step limit exceeded (20000000 instructions)`;
// Levels: a config table is 1 (v 2, v[1] 3, ...); in a JSON file the root object is 1 (configurations 2, [0] 3, config 4, v 5).
const deepPath = (base: string, step: string, count: number): string => `${base}${step.repeat(count)}`;

const cases: Record<string, HostileCase> = {
  // C work the count hook cannot see (both call forms are guarded)
  'string.find as a library function': {
    files: usc("local s = string.find(string.rep('a', 3e4), string.rep('a-', 6) .. 'b')"),
    expected: "s.usc:2: string.find: pattern too costly for the usc sandbox (30000 bytes, pattern 'a-a-a-a-a-a-b')",
  },
  's:find as a method': {
    files: usc("local s = string.rep('a', 3e4):find(string.rep('a-', 6) .. 'b')"),
    expected: "s.usc:2: string.find: pattern too costly for the usc sandbox (30000 bytes, pattern 'a-a-a-a-a-a-b')",
  },
  'a %b pattern with no closing character': {
    files: usc("local s = string.rep('x', 3e5):find('%bxy')"),
    expected: "s.usc:2: string.find: pattern too costly for the usc sandbox (300000 bytes, pattern '%bxy')",
  },
  'string.match and gmatch as library functions': {
    files: usc("local s = string.rep('a', 3e4)\nfor w in string.gmatch(s, '(a-)a-a-b') do end"),
    expected: "s.usc:3: string.gmatch: pattern too costly for the usc sandbox (30000 bytes, pattern '(a-)a-a-b')",
  },
  'a plain find of a long needle in a long subject': {
    files: usc("local s = string.rep('a', 1e6)\nlocal r = string.find(s, string.rep('a', 1e4) .. 'b', 1, true)"),
    expected: "s.usc:3: string.find: pattern too costly for the usc sandbox (1000000 bytes, pattern '" + 'a'.repeat(10_000) + "b')",
  },
  's:upper() of 8 MB in a loop': {
    files: usc("local s = string.rep('x', 8e6)\nfor i = 1, 1e6 do local u = s:upper() end"),
    expected: STEP(3),
  },
  'string.lower in a loop': {
    files: usc("local s = string.rep('X', 1e6)\nfor i = 1, 1e6 do local u = string.lower(s) end"),
    expected: STEP(3),
  },
  'table.concat in a loop': {
    files: usc("local t = {}\nfor i = 1, 1e5 do t[i] = 'abcdefgh' end\nfor i = 1, 1e6 do local u = table.concat(t) end"),
    expected: STEP(4),
  },
  'string.rep of a gigabyte': {
    files: usc("local s = string.rep('x', 1e9)"),
    expected: STEP(2),
  },
  'string.rep of an empty string 2^31 times': {
    files: usc("local s = string.rep('', 2^31 - 1)"),
    expected: STEP(2),
  },
  'gsub with a big result in a loop': {
    files: usc("local s = string.rep('ab', 1e5)\nfor i = 1, 1e6 do local r = s:gsub('a', 'xxxxxxxx') end"),
    expected: STEP(3),
  },
  'table.insert at the front in a loop': {
    files: usc('local t = {}\nfor i = 1, 1e6 do table.insert(t, 1, i) end'),
    expected: STEP(3),
  },
  // Lua work between instructions that only the clock sees
  'concatenation of a megabyte in a loop': {
    files: usc("local s = ('x'):rep(1e6)\nfor i = 1, 1e7 do local t = s .. i end"),
    options: { maxTime: 1000 },
    expected: "s.usc:3: took longer than 1 s (the usc reader's time limit)",
  },
  'the time limit caught by pcall in a loop': {
    files: usc("local s = ('x'):rep(1e6)\nwhile true do pcall(function() for i = 1, 1e7 do local t = s .. i end end) end"),
    options: { maxTime: 1000 },
    expected: "s.usc:3: took longer than 1 s (the usc reader's time limit)",
  },
  // messages with a place and no raw bytes
  'error({})': { files: usc('error({})'), expected: 's.usc:2: error object is a table value' },
  'error(nil)': { files: usc('error()'), expected: 's.usc:2: error object is a nil value' },
  'an error message with terminal escapes': {
    files: usc('error("\\27[31mred\\7\\nline two")'),
    expected: 's.usc:2: \\027[31mred\\007\\010line two',
  },
  'a binary file': {
    files: { 's.usc': '\x01\x02\x1b[31mred\x07\n garbage \xff\xfe' },
    expected: "s.usc:1: unexpected symbol near 'char(1)'",
  },
  'a binary file quoted by the lexer': {
    files: { 's.usc': 'x = "abc\x1b[31m\u009b2J\n' },
    expected: "s.usc:1: unfinished string near '\"abc\\027[31m\\194\\1552J'",
  },
  'a config value that contains itself': {
    files: usc(`local t = {}\nt.self = t\n${withConfig('t')}`),
    expected: 's.usc:4: configurations[1].config.v.self: invalid value: a table that contains itself',
  },
  'a config value nested 100,000 tables deep': {
    files: usc(`local t = {}\nfor i = 1, 100000 do t = { t } end\n${withConfig('t')}`),
    expected: `s.usc:4: ${deepPath('configurations[1].config.v', '[1]', 199)}: nested deeper than 200 levels`,
  },
  'a config value nested 200 levels is fine': {
    files: usc(`local t = {}\nfor i = 1, 198 do t = { t } end\n${withConfig('t')}`),
    expected: '',
  },
  'both call forms are the one guarded function': {
    files: usc(
      'for _, f in ipairs({ "find", "match", "gmatch", "gsub", "upper", "lower", "reverse", "sub", "format", "rep" }) do\n' +
        '  assert(string[f] == ("")[f], f)\nend\nreturn bd.system {}',
    ),
    expected: '',
  },
  'a tampered string metatable is the file own': {
    files: {
      's.usc': `${BD}assert(getmetatable("") == nil)\nreturn bd.system { subsystems = { b = bd.load("b.usc") } }`,
      'b.usc': 'return bd.system { blocks = { { name = ("a"):upper(), type = "t" } } }',
    },
    expected: '',
  },
  'deep recursion': { files: usc('local function f() return 1 + f() end\nf()'), expected: 's.usc:2: stack overflow' },
  // JSON models
  'JSON nested 100,000 levels': {
    files: jsonConfig(`${'['.repeat(100_000)}${']'.repeat(100_000)}`),
    roots: ['m.json'],
    expected: `m.json: ${deepPath('$.configurations[0].config.v', '[0]', 196)}: nested deeper than 200 levels`,
  },
  'JSON nested 100,000 levels and broken after': {
    files: { 'm.json': `{ "x": ${'['.repeat(100_000)}` },
    roots: ['m.json'],
    expected: `m.json: ${deepPath('$.x', '[0]', 199)}: nested deeper than 200 levels`,
  },
  'JSON nested 200 levels is read': {
    files: jsonConfig(`${'['.repeat(196)}1${']'.repeat(196)}`),
    roots: ['m.json'],
    expected: '',
  },
  'a JSON number of 40,000 digits': {
    files: jsonConfig(`1${'0'.repeat(40_000)}`),
    roots: ['m.json'],
    expected: 'm.json: invalid JSON: line 1 column 99: number out of range',
  },
  'a JSON number beyond a double': {
    files: { 'm.json': '{\n  "blocks": [],\n  "x": [ 1, -1e400 ]\n}' },
    roots: ['m.json'],
    expected: 'm.json: invalid JSON: line 3 column 13: number out of range',
  },
  'a JSON number that underflows is zero': {
    files: jsonConfig('1e-400'),
    roots: ['m.json'],
    expected: '',
  },
  // file sizes
  'a root file past the size limit': {
    files: { 'b.json': ' '.repeat(MAX_FILE_BYTES + 1) },
    roots: ['b.json'],
    expected: 'b.json: larger than 16777216 bytes (the limit for usc and JSON files)',
  },
  'a bd.load of a file past the size limit': {
    files: { 's.usc': `${BD}return bd.system { subsystems = { b = bd.load("lib/b.usc") } }`, 'lib/b.usc': `--${'é'.repeat(MAX_FILE_BYTES / 2)}` },
    expected: 's.usc:2: lib/b.usc: larger than 16777216 bytes (the limit for usc and JSON files)',
  },
  'a JSON load of a file past the size limit': {
    files: { 'm.json': '{ "subsystems": [ { "name": "b", "load": "b.json" } ] }', 'b.json': ' '.repeat(MAX_FILE_BYTES + 1) },
    roots: ['m.json'],
    expected: 'm.json: $.subsystems[0].load: b.json: larger than 16777216 bytes (the limit for usc and JSON files)',
  },
  'a file at the size limit is read': {
    files: { 'm.json': `{}${' '.repeat(MAX_FILE_BYTES - 2)}` },
    roots: ['m.json'],
    expected: '',
  },
};

const CONTROL = /[\u0000-\u001f\u007f-\u009f]/;
/** What the slowest case may take: the limit that stops it and the VM's start, on a loaded machine. */
const BOUND_MS = 15_000;

describe('hostile input to the usc reader', () => {
  for (const [name, c] of Object.entries(cases)) {
    it(
      name,
      async () => {
        const started = performance.now();
        const r = await readModel(c.roots ?? ['s.usc'], memoryFiles(c.files), c.options);
        const elapsed = performance.now() - started;
        const lines = r.diagnostics.map((d) => formatDiagnostic(d));
        if (c.expected === '') expect(lines).toEqual([]);
        else {
          expect(lines.length).toBe(1);
          if (typeof c.expected === 'string') expect(lines[0]).toBe(c.expected);
          else expect(lines[0]).toMatch(c.expected);
          expect(lines[0]).not.toMatch(CONTROL);
        }
        expect(elapsed).toBeLessThan(BOUND_MS);
      },
      60_000,
    );
  }
});

describe('print in a usc file', () => {
  it('writes each argument printable, separated by tabs', async () => {
    const printed: string[] = [];
    const r = await readModel(['s.usc'], memoryFiles(usc('print("a\\27[2J", 1, nil)\nprint()\nreturn bd.system {}')), {
      print: (l) => printed.push(l),
    });
    expect(r.diagnostics).toEqual([]);
    expect(printed).toEqual(['a\\027[2J\t1\tnil', '']);
  });
});
