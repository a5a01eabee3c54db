// Every diagnostic code, triggered by a small model; and the text forms.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { DIAGNOSTIC_CODES, diagnostic, formatDiagnostic, uscLine, type DiagnosticCode } from './diagnostics.js';
import { flattenFiles, type FlattenOptions } from './flatten.js';
import { memoryFiles } from './paths.js';

const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../examples/catalog.json'), 'utf8')));

const sys = (body: string): string => `return bd.system {\n${body}\n}`;
const MD = `imports = { "stdtypes", "math_double", "trig", "random", "lfds_cyclic", "ptrig" },`;

interface Case {
  files: Record<string, string>;
  roots?: string[];
  options?: FlattenOptions;
}

const cases: Record<DiagnosticCode, Case> = {
  'file-not-found': { files: {}, roots: ['nope.usc'] },
  'include-cycle': { files: { 'system.usc': sys('subsystems = { a = bd.load("a.usc") }'), 'a.usc': sys('subsystems = { s = bd.load("system.usc") }') } },
  'unknown-module': { files: { 'system.usc': 'require("os")' } },
  'lua-error': { files: { 'system.usc': 'return bd.system {' } },
  'lua-limit': { files: { 'system.usc': 'while true do end' }, options: { maxSteps: 10_000 } },
  'json-syntax': { files: { 'm.json': '{ "blocks": [ }' }, roots: ['m.json'] },
  'not-a-system': { files: { 'system.usc': 'return { blocks = {} }' } },
  'unknown-key': { files: { 'system.usc': sys('blokcs = {}') } },
  'missing-key': { files: { 'system.usc': sys('blocks = { { name = "a" } }') } },
  'bad-type': { files: { 'system.usc': sys('imports = "trig"') } },
  'bad-name': { files: { 'system.usc': sys('blocks = { { name = "1a", type = "ubx/trig" } }') } },
  'bad-block-ref': { files: { 'system.usc': sys('configurations = { { name = "a//b", config = {} } }') } },
  'bad-port-ref': { files: { 'system.usc': sys('connections = { { src = "a.b.c", tgt = "d.e" } }') } },
  'duplicate-block': { files: { 'system.usc': sys('blocks = { { name = "a", type = "t" }, { name = "a", type = "t" } }') } },
  'duplicate-mount': {
    files: { 'm.json': '{ "subsystems": [ { "name": "a", "system": {} }, { "name": "a", "system": {} } ] }' },
    roots: ['m.json'],
  },
  'connection-ends': { files: { 'system.usc': sys('connections = { { type = "ubx/mqueue" } }') } },
  'connection-type': { files: { 'system.usc': sys('connections = { { src = "a.y" } }') } },
  'bad-value': { files: { 'system.usc': sys('configurations = { { name = "a", config = { f = print } } }') } },
  'bad-table': { files: { 'system.usc': sys('configurations = { { name = "a", config = { f = { 1, x = 2 } } } }') } },
  'bad-number': { files: { 'system.usc': sys('configurations = { { name = "a", config = { f = 0/0 } } }') } },
  'remove-missing': { files: { 'system.usc': sys('remove = { blocks = { "nope" } }') } },
  'removed-ref': {
    files: {
      'system.usc': sys('subsystems = { s = bd.load("s.usc") },\nconnections = { { src = "s/f.y", tgt = "s/g.x" } },'),
      's.usc': sys(`${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" } },\nremove = { blocks = { "f" } },`),
    },
  },
  'duplicate-config-key': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" } },\nconfigurations = { { name = "f", config = { func = "sin" } }, { name = "f", config = { func = "cos" } } },`,
      ),
    },
  },
  'unknown-config-block': { files: { 'system.usc': sys('configurations = { { name = "ghost", config = { x = 1 } } }') } },
  'node-config-clash': {
    files: {
      'system.usc': sys('subsystems = { a = bd.load("n1.usc"), b = bd.load("n2.usc") }'),
      'n1.usc': sys('node_configurations = { n = { type = "int", config = 1 } }'),
      'n2.usc': sys('node_configurations = { n = { type = "int", config = 2 } }'),
    },
  },
  'unknown-node-config': {
    files: {
      'system.usc': sys(`${MD}\nblocks = { { name = "f", type = "ubx/math_double" } },\nconfigurations = { { name = "f", config = { func = "&nope" } } },`),
    },
  },
  'unknown-block': { files: { 'system.usc': sys('connections = { { src = "ghost.y", type = "ubx/mqueue" } }') } },
  'duplicate-connection': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" } },\nconnections = { { src = "f.y", tgt = "g.x" }, { src = "f.y", tgt = "g.x", type = "ubx/lfds_cyclic" } },`,
      ),
    },
  },
  'schedule-trig': { files: { 'system.usc': sys('schedules = { { trig = "nope", plugin = "dataflow" } }') } },
  'schedule-block': {
    files: {
      'system.usc': sys(`${MD}\nblocks = { { name = "t", type = "ubx/trig" } },\nschedules = { { trig = "t", plugin = "dataflow", blocks = { "ghost" } } },`),
    },
  },
  'schedule-subsystem': {
    files: {
      'system.usc': sys(
        `${MD}\nsubsystems = { s = bd.load("s.usc") },\nblocks = { { name = "t", type = "ubx/trig" } },\nschedules = { { trig = "t", plugin = "dataflow" } },`,
      ),
      's.usc': sys(`${MD}\nblocks = { { name = "f", type = "ubx/math_double" } },`),
    },
  },
  'schedule-cycle': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" }, { name = "t", type = "ubx/trig" } },\nconnections = { { src = "f.y", tgt = "g.x" }, { src = "g.y", tgt = "f.x" } },\nschedules = { { trig = "t", plugin = "dataflow" } },`,
      ),
    },
  },
  'schedule-plugin': {
    files: { 'system.usc': sys(`${MD}\nblocks = { { name = "t", type = "ubx/trig" } },\nschedules = { { trig = "t", plugin = "mine" } },`) },
  },
  'unknown-block-type': { files: { 'system.usc': sys('blocks = { { name = "k", type = "ubx/nope" } }') }, options: { catalog } },
  'module-not-imported': { files: { 'system.usc': sys('blocks = { { name = "t", type = "ubx/trig" } }') }, options: { catalog } },
  'unknown-config': {
    files: { 'system.usc': sys(`${MD}\nblocks = { { name = "t", type = "ubx/trig" } },\nconfigurations = { { name = "t", config = { nope = 1 } } },`) },
    options: { catalog },
  },
  'required-config': { files: { 'system.usc': sys(`${MD}\nblocks = { { name = "r", type = "ubx/random" } },`) }, options: { catalog } },
  'config-value': {
    files: { 'system.usc': sys(`${MD}\nblocks = { { name = "t", type = "ubx/trig" } },\nconfigurations = { { name = "t", config = { num_chains = 0.5 } } },`) },
    options: { catalog },
  },
  'config-file': {
    files: {
      'system.usc': sys(
        `imports = { "stdtypes", "kinematics" },\nblocks = { { name = "k", type = "ubx/kinematics" } },\nconfigurations = { { name = "k", config = { num_joints = 3, model = "nope.urdf" } } },`,
      ),
    },
    options: { catalog, readable: () => false },
  },
  'unknown-port': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" } },\nconnections = { { src = "f.nope", tgt = "g.x" } },`,
      ),
    },
    options: { catalog },
  },
  'port-direction': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" } },\nconnections = { { src = "f.x", tgt = "g.x" } },`,
      ),
    },
    options: { catalog },
  },
  'port-mismatch': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "r", type = "ubx/random" }, { name = "g", type = "ubx/math_double" } },\nconfigurations = { { name = "r", config = { min_max_config = { min = 0, max = 1 } } } },\nconnections = { { src = "r.rnd", tgt = "g.x" } },`,
      ),
    },
    options: { catalog },
  },
  'not-an-iblock': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" } },\nconnections = { { src = "f.y", tgt = "g" } },`,
      ),
    },
    options: { catalog },
  },
  'unknown-iblock-type': {
    files: { 'system.usc': sys(`${MD}\nblocks = { { name = "f", type = "ubx/math_double" } },\nconnections = { { src = "f.y", type = "ubx/nope" } },`) },
    options: { catalog },
  },
  'active-in-subsystem': {
    files: {
      'system.usc': sys('subsystems = { s = bd.load("s.usc") }'),
      's.usc': sys(
        `${MD}\nblocks = { { name = "p", type = "ubx/ptrig" } },\nconfigurations = { { name = "p", config = { period = { sec = 1, usec = 0 } } } },`,
      ),
    },
    options: { catalog },
  },
  'active-in-composable': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "p", type = "ubx/ptrig" } },\nconfigurations = { { name = "p", config = { period = { sec = 1, usec = 0 } } } },`,
      ),
    },
    options: { catalog, composable: true },
  },
  'trigger-cycle': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "t", type = "ubx/trig" }, { name = "u", type = "ubx/trig" } },\nconfigurations = { { name = "t", config = { chain0 = { { b = "#u" } } } }, { name = "u", config = { chain0 = { { b = "#t" } } } } },`,
      ),
    },
    options: { catalog },
  },
  'chain-steps-twice': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "t", type = "ubx/trig" }, { name = "f", type = "ubx/math_double" } },\nconfigurations = { { name = "f", config = { func = "sin" } }, { name = "t", config = { chain0 = { { b = "#f" }, { b = "#f" } } } } },`,
      ),
    },
    options: { catalog },
  },
  'chain-num-steps-zero': {
    files: {
      'system.usc': sys(
        `${MD}\nblocks = { { name = "t", type = "ubx/trig" }, { name = "f", type = "ubx/math_double" } },\nconfigurations = { { name = "f", config = { func = "sin" } }, { name = "t", config = { chain0 = { { b = "#f", num_steps = 0 } } } } },`,
      ),
    },
    options: { catalog },
  },
  'unstepped-block': {
    files: {
      'system.usc': sys(`${MD}\nblocks = { { name = "f", type = "ubx/math_double" } },\nconfigurations = { { name = "f", config = { func = "sin" } } },`),
    },
    options: { catalog },
  },
};

describe('diagnostic codes', () => {
  it('has a case for every code', () => {
    expect(Object.keys(cases).sort()).toEqual(Object.keys(DIAGNOSTIC_CODES).sort());
  });

  for (const [code, c] of Object.entries(cases) as [DiagnosticCode, Case][]) {
    it(`${code} is reported`, async () => {
      const r = await flattenFiles(c.roots ?? [Object.keys(c.files)[0] ?? 'system.usc'], memoryFiles(c.files), c.options);
      const codes = r.diagnostics.map((d) => d.code);
      expect(codes, r.diagnostics.map((d) => formatDiagnostic(d)).join('\n')).toContain(code);
      const d = r.diagnostics.find((x) => x.code === code)!;
      expect(d.severity).toBe(DIAGNOSTIC_CODES[code]);
      expect(formatDiagnostic(d)).not.toBe('');
    });
  }
});

describe('formatting', () => {
  it('writes usc, json and position-less forms', () => {
    expect(formatDiagnostic(diagnostic('unknown-key', 'blokcs', "unknown key 'blokcs'", { file: 'a.usc', line: 2, luaPath: 'blokcs' }))).toBe(
      "a.usc:2: blokcs: unknown key 'blokcs'",
    );
    expect(formatDiagnostic(diagnostic('unknown-key', 'x', "unknown key 'x'", { file: 'm.json', jsonPath: '$.x', luaPath: 'x' }))).toBe(
      "m.json: $.x: unknown key 'x'",
    );
    const w = diagnostic('schedule-cycle', '', 'cycle', { file: 'a.usc', line: 3 });
    expect(formatDiagnostic(w)).toBe('a.usc:3: warning: cycle');
    expect(formatDiagnostic(w, true)).toBe('a.usc:3: cycle');
    expect(formatDiagnostic(diagnostic('file-not-found', '', "cannot find usc file 'x'"))).toBe("cannot find usc file 'x'");
  });

  it('finds lines by the line rule', () => {
    const text = `-- 'a'\nlocal bd = 1\nreturn bd.system {\n  { name = "a" },\n}`;
    expect(uscLine(text, 'a')).toBe(4);
    expect(uscLine(text, 'zzz')).toBe(3);
    expect(uscLine('x', 'zzz')).toBe(1);
    expect(uscLine(`'b'\n"c"`, 'b')).toBe(1);
  });
});

describe('the code table in docs/shared-schema.md', () => {
  it('lists every code', () => {
    const doc = readFileSync(join(dirname(fileURLToPath(import.meta.url)), '../../docs/shared-schema.md'), 'utf8');
    for (const [code, severity] of Object.entries(DIAGNOSTIC_CODES)) expect(doc).toContain(`| \`${code}\` | ${severity} |`);
  });
});
