// The usc writer: a system as readable Lua that the usc reader (and the
// runtime) read back as the same system. Stable key order, two-space
// indents, one element a line, bd.load for subsystems given by file.
import { compareBytes, type JsonValue } from './canonical.js';
import { systemMounts, type System } from './system.js';

const LUA_KEYWORDS = new Set('and break do else elseif end false for function goto if in local nil not or repeat return then true until while'.split(' '));

/** A Lua string literal: double quotes, control bytes as 3-digit decimal escapes. */
export function luaString(s: string): string {
  let out = '"';
  for (const ch of s) {
    const c = ch.codePointAt(0) as number;
    if (ch === '"') out += '\\"';
    else if (ch === '\\') out += '\\\\';
    else if (ch === '\n') out += '\\n';
    else if (ch === '\r') out += '\\r';
    else if (ch === '\t') out += '\\t';
    else if (c < 0x20 || c === 0x7f) out += `\\${String(c).padStart(3, '0')}`;
    else out += ch;
  }
  return `${out}"`;
}

/** A table key: a bare name when Lua allows it, else `["..."]`. */
function luaKey(k: string): string {
  return /^[A-Za-z_][A-Za-z0-9_]*$/.test(k) && !LUA_KEYWORDS.has(k) ? k : `[${luaString(k)}]`;
}

function luaNumber(n: number): string {
  // -0 written -0.0: a reader that constant-folds `-0` (or has integers) reads it as 0.
  return Object.is(n, -0) ? '-0.0' : String(n);
}

/** A value on one line: `{ min = 0, max = 1 }`, `{ 1, 2 }`, `"x"`. */
export function luaValue(v: JsonValue): string {
  if (typeof v === 'string') return luaString(v);
  if (typeof v === 'number') return luaNumber(v);
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  if (Array.isArray(v)) return v.length === 0 ? '{}' : `{ ${v.map(luaValue).join(', ')} }`;
  const keys = Object.keys(v).sort(compareBytes);
  if (keys.length === 0) return '{}';
  return `{ ${keys.map((k) => `${luaKey(k)} = ${luaValue(v[k] as JsonValue)}`).join(', ')} }`;
}

/** `{ a = 1, b = "x" }` from fields in the given order, leaving out undefined ones. */
function fields(pairs: [string, JsonValue | undefined][]): string {
  const parts = pairs.filter(([, v]) => v !== undefined).map(([k, v]) => `${luaKey(k)} = ${luaValue(v as JsonValue)}`);
  return parts.length === 0 ? '{}' : `{ ${parts.join(', ')} }`;
}

function list(pad: string, key: string, lines: string[]): string[] {
  if (lines.length === 0) return [`${pad}${key} = {},`];
  return [`${pad}${key} = {`, ...lines.map((l) => `${pad}  ${l},`), `${pad}},`];
}

function systemBody(s: System, pad: string): string[] {
  const out: string[] = [];
  if (s.imports !== undefined) out.push(`${pad}imports = ${luaValue(s.imports)},`);
  if (s.subsystems !== undefined) {
    const mounts = systemMounts(s);
    const lines: string[] = [];
    for (const m of mounts) {
      const head = m.name === undefined ? '' : `${luaKey(m.name)} = `;
      if (m.load !== undefined) lines.push(`${pad}  ${head}bd.load(${luaString(m.load)}),`);
      else {
        lines.push(`${pad}  ${head}bd.system {`, ...systemBody(m.system as System, `${pad}    `), `${pad}  },`);
      }
    }
    out.push(...(lines.length === 0 ? [`${pad}subsystems = {},`] : [`${pad}subsystems = {`, ...lines, `${pad}},`]));
  }
  if (s.blocks !== undefined)
    out.push(
      ...list(
        pad,
        'blocks',
        s.blocks.map((b) =>
          fields([
            ['name', b.name],
            ['type', b.type],
          ]),
        ),
      ),
    );
  if (s.node_configurations !== undefined) {
    const n = s.node_configurations;
    out.push(
      ...list(
        pad,
        'node_configurations',
        Object.keys(n)
          .sort(compareBytes)
          .map(
            (k) =>
              `${luaKey(k)} = ${fields([
                ['type', n[k]!.type],
                ['config', n[k]!.config],
              ])}`,
          ),
      ),
    );
  }
  if (s.configurations !== undefined) {
    out.push(
      ...list(
        pad,
        'configurations',
        s.configurations.map((c) =>
          fields([
            ['name', c.name],
            ['config', c.config],
          ]),
        ),
      ),
    );
  }
  if (s.connections !== undefined) {
    out.push(
      ...list(
        pad,
        'connections',
        s.connections.map((c) =>
          fields([
            ['src', c.src],
            ['tgt', c.tgt],
            ['type', c.type],
            ['config', c.config],
          ]),
        ),
      ),
    );
  }
  if (s.remove !== undefined) {
    const r = s.remove;
    const inner: string[] = [];
    const p2 = `${pad}  `;
    if (r.blocks !== undefined) inner.push(`${p2}blocks = ${luaValue(r.blocks)},`);
    if (r.connections !== undefined)
      inner.push(
        ...list(
          p2,
          'connections',
          r.connections.map((c) =>
            fields([
              ['src', c.src],
              ['tgt', c.tgt],
            ]),
          ),
        ),
      );
    if (r.configurations !== undefined) {
      inner.push(
        ...list(
          p2,
          'configurations',
          r.configurations.map((c) =>
            fields([
              ['name', c.name],
              ['keys', c.keys],
            ]),
          ),
        ),
      );
    }
    out.push(...(inner.length === 0 ? [`${pad}remove = {},`] : [`${pad}remove = {`, ...inner, `${pad}},`]));
  }
  if (s.schedules !== undefined) {
    out.push(
      ...list(
        pad,
        'schedules',
        s.schedules.map((x) =>
          fields([
            ['trig', x.trig],
            ['plugin', x.plugin],
            ['blocks', x.blocks],
            ['options', x.options],
          ]),
        ),
      ),
    );
  }
  return out;
}

/**
 * The usc text of a system: `local bd = require("blockdiagram")` and
 * `return bd.system { ... }`, keys in the order of composition.md section 1,
 * element fields in a fixed order, config tables with sorted keys. Named
 * subsystems come out in byte order, unnamed ones in their order; mounts
 * by file become `bd.load("...")`. Never fails on a valid system.
 */
export function writeUsc(system: System): string {
  const body = systemBody(system, '  ');
  return `local bd = require("blockdiagram")\n\nreturn bd.system {\n${body.join('\n')}${body.length > 0 ? '\n' : ''}}\n`;
}

/** The JSON model text of a system (2-space indents, final newline). */
export function writeJsonModel(system: System): string {
  return `${JSON.stringify(system, null, 2)}\n`;
}
