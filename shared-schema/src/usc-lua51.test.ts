// The sandbox runs usc files with the runtime's Lua semantics (Lua 5.1, as
// LuaJIT has them): the cases that differed while it ran Lua 5.4 (`..` of
// 10/2, 2^3, %d of floats, integer-looking floats as keys and in names),
// read by compose() with the values they must give, and flattened by the
// runtime too (build/bin/ubx-launch, else luajit runtime/lua/usc-flatten.lua)
// with the same bytes; and about 90 expressions printed by the sandbox and
// by luajit alike.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { unavailable } from '../test-support/unavailable.js';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson, type FlatModel } from './flat.js';
import { flattenFiles } from './flatten.js';
import { memoryFiles } from './paths.js';
import { readModel } from './usc-reader.js';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(repo, 'examples/catalog.json'), 'utf8')));

/** Blocks named by numbers, and a char node configuration of number texts. */
const NUMBERS = String.raw`local bd = require("blockdiagram")
local blocks, configs = {}, {}
local function block(name)
  blocks[#blocks + 1] = { name = name, type = "ubx/cconst" }
  configs[#configs + 1] = { name = name, config = { type_name = "double", data_len = 1, value = 10 / 2 } }
end
block("b" .. 10 / 2)
block("p" .. 2 ^ 3)
block("f" .. string.format("%d", 3.0))
block("g" .. string.format("%d", 3.5))
for i = 2, 6, 2 do block("c" .. i / 2) end
local keyed = {}
keyed[4 / 2], keyed[2 ^ 0] = "two", "one"
for i, v in ipairs(keyed) do block(v .. i) end
for k in pairs({ [6 / 3] = true }) do block("k" .. k) end
block("t" .. tostring(1.5e3))
return bd.system {
  imports = { "stdtypes", "cconst" },
  blocks = blocks,
  configurations = configs,
  node_configurations = {
    texts = { type = "char", config = {
      "" .. 10 / 2, 2 ^ 53 .. "", tostring(1e15), tostring(2 ^ 63), 1 / 3 .. "", tostring(-7 % 3), tostring(0.1 + 0.2),
      tostring(1 / 0), tostring(-1 / 0), tostring(2 ^ -1074), tostring(123456789012), tostring(math.floor(7.5)),
    } },
  },
}
`;

/** string.format's integer specs with numbers beyond 32 bits, %q and %s of any value, as LuaJIT writes them. */
const FORMATS = String.raw`local f = string.format
return bd.system {
  imports = { "stdtypes" },
  node_configurations = {
    formats = { type = "char", config = {
      f("%d", 2 ^ 31), f("%d", 2 ^ 40), f("%x", 2 ^ 32 + 255), f("%d", -2 ^ 31 - 1), f("%X", -1), f("%x", -255),
      f("%o", 2 ^ 33), f("%u", -1), f("%+d", 2 ^ 40), f("% d", 2 ^ 40), f("%20d|", 2 ^ 40), f("%-20d|", -2 ^ 40),
      f("%020d", -2 ^ 40), f("%.15d", 2 ^ 40), f("%#x", 2 ^ 40), f("%#X", 2 ^ 40), f("%#o", 2 ^ 40),
      f("%d", 2 ^ 31 + 0.7), f("%d", -2 ^ 31 - 1.7), f("a%%b %d %s %5.2f %x", 2 ^ 35, "s", 1 / 3, 10),
      f("%d", "3000000000"), f("%i", 2 ^ 62), f("%x", 2 ^ 53 + 2), f("%d %d", 1, 2), f("%5d", 3), f("%u", 2 ^ 32),
      f("%q", "a\0b\r\t\1272\"\\"), f("%s %s|%5s", true, nil, false),
    } },
  },
}
`;

/** The libraries a usc file sees, as LuaJIT 2.1 has them (string.dump is the sandbox's one omission). */
const LIBRARIES = String.raw`local function keys(t)
  local out = {}
  for k in pairs(t) do if k ~= "dump" then out[#out + 1] = k end end
  table.sort(out)
  return table.concat(out, " ")
end
local moved = table.move({ 1, 2, 3 }, 1, 3, 2)
local ok, sum = xpcall(function(a, b) return a + b end, function(e) return e end, 1, 2)
return bd.system {
  imports = { "stdtypes" },
  node_configurations = {
    libs = { type = "char", config = {
      keys(string), keys(table), keys(math), table.concat(moved, ","), ("ab"):rep(3, "-"), tostring(ok) .. " " .. sum,
      tostring(math.type), tostring(table.unpack), tostring(string.gfind), type(unpack),
    } },
  },
}
`;

/** LuaJIT's string escapes (\x, \u{}, \z), in strings only: comments and long strings keep them. */
const ESCAPES = String.raw`-- a comment with "\x41" and '\z
local long = [==[\x41 "\u{e9}" ]] \z]==]
return bd.system {
  imports = { "stdtypes" },
  node_configurations = {
    escapes = { type = "char", config = {
      "\x41\x62", '\u{e9}\u{20AC}\u{1F600}', "a\z     b", 'it\'s' .. "\\x41", "q\"\x41", long, "\65\x4A\
x",
    } },
  },
}
`;

const CASES: Record<string, string> = { numbers: NUMBERS, formats: FORMATS, libraries: LIBRARIES, escapes: ESCAPES };

async function compose(text: string): Promise<{ flat?: FlatModel; error?: string }> {
  const r = await flattenFiles(['system.usc'], memoryFiles({ 'system.usc': text }), { catalog });
  const first = r.diagnostics.find((d) => d.severity === 'error');
  if (first !== undefined) return { error: formatDiagnostic(first) };
  return r.flat === undefined ? {} : { flat: r.flat };
}

const nodeConfig = (flat: FlatModel | undefined, name: string): unknown => flat?.node_configurations[name]?.config;

describe('the sandbox has the runtime Lua number semantics', () => {
  it('builds names and texts from numbers as LuaJIT does', async () => {
    const { flat, error } = await compose(NUMBERS);
    expect(error).toBeUndefined();
    expect(flat?.blocks.map((b) => b.name).sort()).toEqual(['b5', 'c1', 'c2', 'c3', 'f3', 'g3', 'k2', 'one1', 'p8', 't1500', 'two2']);
    expect(flat?.configurations.find((c) => c.name === 'b5')?.config).toEqual({ type_name: 'double', data_len: 1, value: 5 });
    expect(nodeConfig(flat, 'texts')).toEqual([
      '5',
      '9.007199254741e+15',
      '1e+15',
      '9.2233720368548e+18',
      '0.33333333333333',
      '2',
      '0.3',
      'inf',
      '-inf',
      '4.9406564584125e-324',
      '123456789012',
      '7',
    ]);
  });

  it('formats with string.format as LuaJIT does', async () => {
    const { flat, error } = await compose(FORMATS);
    expect(error).toBeUndefined();
    expect(nodeConfig(flat, 'formats')).toEqual([
      '2147483648',
      '1099511627776',
      '1000000ff',
      '-2147483649',
      'FFFFFFFFFFFFFFFF',
      'ffffffffffffff01',
      '100000000000',
      '18446744073709551615',
      '+1099511627776',
      ' 1099511627776',
      '       1099511627776|',
      '-1099511627776      |',
      '-0000001099511627776',
      '001099511627776',
      '0x10000000000',
      '0X10000000000',
      '020000000000000',
      '2147483648',
      '-2147483649',
      'a%b 34359738368 s  0.33 a',
      '3000000000',
      '4611686018427387904',
      '20000000000002',
      '1 2',
      '    3',
      '4294967296',
      '"a\\0b\\13\\9\\1272\\"\\\\"',
      'true nil|false',
    ]);
  });

  it('offers the libraries as LuaJIT 2.1 has them', async () => {
    const { flat, error } = await compose(LIBRARIES);
    expect(error).toBeUndefined();
    expect(nodeConfig(flat, 'libs')).toEqual([
      'byte char find format gmatch gsub len lower match rep reverse sub upper',
      'concat foreach foreachi getn insert maxn move new remove sort',
      'abs acos asin atan atan2 ceil cos cosh deg exp floor fmod frexp huge ldexp log log10 max min modf pi pow rad random randomseed sin sinh sqrt tan tanh',
      '1,1,2,3',
      'ab-ab-ab',
      'true 3',
      'nil',
      'nil',
      'nil',
      'function',
    ]);
  });

  it('reads LuaJIT string escapes as LuaJIT does', async () => {
    const { flat, error } = await compose(ESCAPES);
    expect(error).toBeUndefined();
    expect(nodeConfig(flat, 'escapes')).toEqual(['Ab', 'é€😀', 'ab', "it's\\x41", 'q"A', '\\x41 "\\u{e9}" ]] \\z', 'AJ\nx']);
    expect((await compose('local s = "a\\z\n  b"\nreturn bd.system {}')).error).toBe('system.usc:1: \\z across lines (LuaJIT) is not supported in usc files');
  });

  it('refuses bytecode and Lua 5.4 syntax', async () => {
    expect((await compose('\x1bLua\x51\x00 whatever')).error).toBe('system.usc:1: attempt to load a binary chunk (usc files are text)');
    expect((await compose('local x = 7 // 2\nreturn bd.system {}')).error).toMatch(/^system\.usc:1: unexpected symbol near '\/'$/);
  });
});

const launcher = process.env['UBX_LAUNCH'] ?? join(repo, 'build/bin/ubx-launch');
const flattenLua = join(repo, 'runtime/lua/usc-flatten.lua');
const hasLuajit = spawnSync('luajit', ['-v']).status === 0;
/** The runtime's `-flatten` of DIR/system.usc: stdout, or the first line of stderr. */
const runtimeFlatten: ((dir: string) => string) | undefined = existsSync(launcher)
  ? (dir) => firstLine(spawnSync(launcher, ['-c', 'system.usc', '-flatten'], { cwd: dir, encoding: 'utf8', env: { ...process.env, UBX_USC_PATH: '' } }))
  : hasLuajit && existsSync(flattenLua)
    ? (dir) => firstLine(spawnSync('luajit', [flattenLua, '--catalog', join(repo, 'examples/catalog.json'), 'system.usc'], { cwd: dir, encoding: 'utf8' }))
    : undefined;

function firstLine(r: { status: number | null; stdout: string; stderr: string }): string {
  return r.status === 0 ? r.stdout : (r.stderr.split('\n')[0] ?? '');
}

describe('the same cases flattened by the runtime', () => {
  if (runtimeFlatten === undefined) {
    unavailable('needs build/bin/ubx-launch (or luajit): not found, comparison skipped');
    return;
  }
  for (const [name, text] of Object.entries(CASES)) {
    it(`give compose()'s bytes: ${name}`, async () => {
      const dir = mkdtempSync(join(tmpdir(), 'usc-lua51-'));
      try {
        writeFileSync(join(dir, 'system.usc'), text);
        const { flat, error } = await compose(text);
        expect(error).toBeUndefined();
        expect(runtimeFlatten(dir)).toBe(flatToJson(flat as FlatModel));
      } finally {
        rmSync(dir, { recursive: true, force: true });
      }
    });
  }
});

/** Expressions whose values the sandbox and LuaJIT must print alike (shared-schema/README.md lists what differs). */
const EXPRESSIONS = [
  '"b" .. 10 / 2',
  '2 ^ 3 .. ""',
  '10 / 4',
  '7 % 3',
  '-7 % 3',
  '7 % -3',
  '(-7) % 3.5',
  'math.floor(-2.5)',
  'math.ceil(2.1)',
  'math.fmod(-7, 3)',
  'math.modf(-3.7)',
  'math.huge',
  '-math.huge',
  '1e300 * 1e300',
  'tostring(2 ^ 31)',
  'tostring(-2 ^ 31)',
  'tostring(2 ^ 53)',
  'tostring(2 ^ 63)',
  'tostring(1e14)',
  'tostring(1e15)',
  'tostring(123456789012345678)',
  'tostring(0.1 + 0.7)',
  'tostring(1 / 3)',
  'tostring(-0.0)',
  'tostring(2 ^ -1074)',
  'tostring(math.pi)',
  '2 ^ 0.5',
  'tonumber("0x10")',
  'tonumber("  0x10  ")',
  'tonumber("1e2")',
  'tonumber("1e")',
  'tonumber("10", 36)',
  'tonumber("zz", 36)',
  'tonumber("8", 8)',
  'tonumber("-0")',
  'tonumber(" 5 ")',
  'string.format("%d", 3.0)',
  'string.format("%d", 3.5)',
  'string.format("%d", -3.7)',
  'string.format("%5.1f|%g|%i", 1 / 3, 1e20, 7.9)',
  'string.format("%.20g", 0.1)',
  'string.format("%e", 12345.678)',
  'string.format("%x", 255.9)',
  'string.format("%o", 8)',
  'string.format("%c%c", 72, 105)',
  'string.format("%5.2s|", "abc")',
  'string.format("%q", 1 / 3)',
  'string.format("%q", "a\\0b\\n\\r\\t\\"")',
  'string.format("%s %s", true, nil)',
  'string.format("%d", 2 ^ 31)',
  'string.format("%x", -1)',
  'string.format("%.3f", 2 ^ 60)',
  'string.format("%5.1f", -0.05)',
  'string.rep("ab", 3, "-")',
  'string.rep("ab", 0)',
  'string.rep("x", 2.7)',
  '("abc"):sub(-2)',
  '("abc"):sub(2.0, 4.0)',
  '("abc"):byte(1, -1)',
  '("a,b"):find(",", 1, true)',
  '("hello world"):gsub("o", "0")',
  '("sub/x"):match("^(.-)/")',
  '("x"):len()',
  '("AbC"):lower() .. ("AbC"):upper()',
  '("abc"):reverse()',
  'table.concat({ 1, 2.5, "x" }, "-")',
  'table.concat(table.move({ 1, 2, 3 }, 1, 3, 2), ",")',
  'select("#", 1, nil, nil)',
  'select(2, "a", "b", "c")',
  'unpack({ 1, 2, 3 })',
  'math.max(3, 7.5, -1)',
  'math.min(3, 7.5, -1)',
  'next({})',
  'type(next)',
  'type(unpack)',
  'tostring(math.type)',
  'tostring(table.unpack)',
  'tostring(string.gfind)',
  'tostring(math.mod)',
  'tostring(table.setn)',
  'xpcall(function(a, b) return a + b end, function(e) return e end, 1, 2)',
  '#"\\x41\\u{e9}"',
  '"\\x41\\z   B"',
  '1 == 1.0',
  '"10" + 5',
  '"3" * "4"',
  '10 == "10"',
  'math.floor(2 ^ 40 + 0.5)',
  'math.abs(-2 ^ 40)',
  'string.format("%s", 2 ^ 63)',
  'string.format("%g", 2 ^ 63)',
  '#{ 1, 2, 3, nil }',
];

describe('the sandbox against LuaJIT itself', () => {
  if (!hasLuajit) {
    unavailable('needs luajit: not found, comparison skipped');
    return;
  }
  it('prints every expression as LuaJIT does', async () => {
    const cases = EXPRESSIONS.map((e) => `  { ${JSON.stringify(e)}, function() return ${e} end },`).join('\n');
    const program = `local cases = {\n${cases}\n}
for _, c in ipairs(cases) do
  local r = { pcall(c[2]) }
  local parts = {}
  for i = 2, #r do parts[#parts + 1] = tostring(r[i]) end
  print((string.gsub(c[1] .. " => " .. (r[1] and table.concat(parts, " ") or "error"), "\\n", "<NL>")))
end
`;
    const theirs = spawnSync('luajit', ['-'], { input: program, encoding: 'utf8' });
    expect(theirs.stderr).toBe('');
    const mine: string[] = [];
    const read = await readModel(['system.usc'], memoryFiles({ 'system.usc': `${program}return bd.system {}` }), { print: (l) => mine.push(l) });
    expect(read.diagnostics.map((d) => formatDiagnostic(d))).toEqual([]);
    expect(mine).toEqual(theirs.stdout.trimEnd().split('\n'));
  });
});
