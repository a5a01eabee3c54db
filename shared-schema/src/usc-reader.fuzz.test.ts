// A fast-check property run over the usc reader (fuzz/README.md): files
// made from the seeds by random edits never make readModel throw, answer
// within a bound on time, and every diagnostic has a place and no raw
// control byte. USC_FUZZ_SECONDS sets how long (default 30, make test);
// `make fuzz` runs it longer. Inputs found failing are kept in
// fuzz/regressions/ and read first, every run.
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { formatDiagnostic } from './diagnostics.js';
import { memoryFiles } from './paths.js';
import { readModel, type ReadOptions } from './usc-reader.js';

const here = dirname(fileURLToPath(import.meta.url));
const fuzzDir = join(here, '../fuzz');
const SECONDS = Number(process.env['USC_FUZZ_SECONDS'] ?? 30);
// Small limits keep each case short; the bound is theirs plus the VM's start on a loaded machine.
const OPTIONS: ReadOptions = { maxSteps: 2_000_000, maxMemory: 16 * 1024 * 1024, maxTime: 1000 };
const BOUND_MS = 8000;

/** Every .usc and .json file under DIR (one level of folders), by name. */
function filesUnder(dir: string): Record<string, string> {
  const out: Record<string, string> = {};
  for (const entry of readdirSync(dir, { withFileTypes: true })) {
    if (entry.isDirectory()) Object.assign(out, filesUnder(join(dir, entry.name)));
    else if (/\.(usc|json)$/.test(entry.name) && entry.name !== 'catalog.json') out[join(dir, entry.name)] = readFileSync(join(dir, entry.name), 'utf8');
  }
  return out;
}

const seeds = Object.entries({ ...filesUnder(join(here, '../vectors')), ...filesUnder(join(fuzzDir, 'corpus')) }).map(([path, text]) => ({
  name: path.endsWith('.json') ? 'fuzz.json' : 'fuzz.usc',
  text,
}));
const regressions = Object.entries(filesUnder(join(fuzzDir, 'regressions')));
// Files a mutant may load: bd.load("sub.usc"), bd.load("sub.json").
const neighbours = { 'sub.usc': readFileSync(join(fuzzDir, 'corpus/sub.usc'), 'utf8'), 'sub.json': readFileSync(join(fuzzDir, 'corpus/sub.json'), 'utf8') };

const SNIPPETS = [
  'while true do end',
  'error({})',
  'error(nil, 2)',
  'error("\\27[2J\\0")',
  'local s = string.rep("x", 1e9)',
  "local r = string.find(string.rep('a', 3e4), string.rep('a-', 6) .. 'b')",
  "local r = string.rep('x', 3e5):find('%bxy')",
  'local s = string.rep("x", 1e6) for i = 1, 1e9 do local u = s:upper() end',
  'local t = {} t[1] = t',
  'local t = {} for i = 1, 1e5 do t = { t } end',
  'getmetatable("").__index = nil',
  'local m = getmetatable("") m.__index = function() error("x") end',
  'return bd.load("sub.usc")',
  'bd.load("sub.json")',
  'bd.load(1)',
  'bd.load("nope.usc")',
  'require("io")',
  'return 1',
  'return setmetatable({}, { __index = function() error("x") end })',
  'local function f() return f() + 1 end f()',
  'pcall(function() while true do end end)',
  'string.format("%99999999d", 1)',
  '("x"):rep(2^31 - 1, "y")',
  'table.concat({}, "", 1, 1e9)',
  'unpack({}, 1, 1e8)',
  'local t = setmetatable({}, { __gc = true })',
  'coroutine = nil',
  '\x1bLua',
  '\\z\n',
  '"\\xff\\u{7FFFFFFF}"',
  '{ name = "\\27]0;title\\7", type = "t" }',
  '[[',
  ']]',
  '--[==[',
  '{',
  '}',
  ',',
  '= nil',
  '1e400',
  '0/0',
];

/**
 * One edit of a text: a snippet run first (a statement before the seed's
 * own), as a line of its own or anywhere, random text inserted, a slice cut
 * or repeated. Most edits anywhere make a syntax error: the statements
 * first make most mutants run.
 */
const edit = fc.oneof(
  { weight: 4, arbitrary: fc.record({ kind: fc.constant('line' as const), at: fc.constant(0), text: fc.constantFrom(...SNIPPETS) }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('line' as const), at: fc.nat(), text: fc.constantFrom(...SNIPPETS) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('insert' as const), at: fc.nat(), text: fc.constantFrom(...SNIPPETS) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('insert' as const), at: fc.nat(), text: fc.string({ unit: 'binary', maxLength: 8 }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('cut' as const), at: fc.nat(), length: fc.nat({ max: 40 }) }) },
  {
    weight: 1,
    arbitrary: fc.record({ kind: fc.constant('repeat' as const), at: fc.nat(), length: fc.nat({ max: 40 }), times: fc.integer({ min: 2, max: 50 }) }),
  },
);
type Edit = typeof edit extends fc.Arbitrary<infer E> ? E : never;

function apply(text: string, e: Edit): string {
  const at = e.at % (text.length + 1);
  if (e.kind === 'line') {
    const start = text.lastIndexOf('\n', at - 1) + 1;
    return `${text.slice(0, start)}${e.text}\n${text.slice(start)}`;
  }
  if (e.kind === 'insert') return `${text.slice(0, at)}${e.text}${text.slice(at)}`;
  if (e.kind === 'cut') return text.slice(0, at) + text.slice(at + e.length);
  return text.slice(0, at) + text.slice(at, at + e.length).repeat(e.times) + text.slice(at);
}

const mutant = fc
  .record({ seed: fc.constantFrom(...seeds), edits: fc.array(edit, { minLength: 1, maxLength: 4 }) })
  .map(({ seed, edits }) => ({ name: seed.name, text: edits.reduce(apply, seed.text) }));

// Raw controls, DEL and C1 controls: what a terminal could act on.
const CONTROL = /[\u0000-\u001f\u007f-\u009f]/;
/** A diagnostic's place: FILE:LINE:, FILE: JPATH: or FILE: in front of the message. */
const PLACED = /^(fuzz\.usc|fuzz\.json|sub\.usc|sub\.json|nope\.usc|missing\.usc)(:\d+: |: \$[^:]*: |: )/;

/** Reads one file as the root; fails the property when the reader breaks its contract. */
async function readsCleanly(name: string, text: string): Promise<void> {
  const started = performance.now();
  const r = await readModel([name], memoryFiles({ ...neighbours, [name]: text }), OPTIONS);
  const elapsed = performance.now() - started;
  expect(elapsed).toBeLessThan(BOUND_MS);
  expect(r.diagnostics.length).toBeLessThanOrEqual(1);
  for (const d of r.diagnostics) {
    const line = formatDiagnostic(d);
    expect(line).toMatch(PLACED);
    expect(line).not.toMatch(CONTROL);
  }
}

describe('the usc reader under random edits of its seeds', () => {
  it('reads every kept regression input cleanly', async () => {
    for (const [path, text] of regressions) await readsCleanly(path.endsWith('.json') ? 'fuzz.json' : 'fuzz.usc', text);
    expect(seeds.length).toBeGreaterThan(100);
  });

  it(
    `never throws, answers in time and places every diagnostic (${SECONDS} s)`,
    async () => {
      let read = 0;
      await fc.assert(
        fc.asyncProperty(mutant, async ({ name, text }) => {
          await readsCleanly(name, text);
          read++;
        }),
        { numRuns: Number.MAX_SAFE_INTEGER, interruptAfterTimeLimit: SECONDS * 1000 },
      );
      console.log(`usc reader fuzz: ${read} inputs from ${seeds.length} seeds in ${SECONDS} s`);
      expect(read).toBeGreaterThan(0);
    },
    (SECONDS + 60) * 1000,
  );
});
