// Errors and warnings as data (never thrown): a stable code, the path of the
// element in the model, the message, and where it was declared, formatted
// as the runtime prints them (composition pins point 2).

/**
 * Every code, with its severity. Codes are stable: the editor and tests key
 * on them; messages may improve. docs/shared-schema.md lists them.
 */
export const DIAGNOSTIC_CODES = {
  // reading files (rule book sections 1, 2b)
  'file-not-found': 'error',
  'include-cycle': 'error',
  'unknown-module': 'error',
  'lua-error': 'error',
  'lua-limit': 'error',
  'json-syntax': 'error',
  'not-a-system': 'error',
  // shape of one system (section 2)
  'unknown-key': 'error',
  'missing-key': 'error',
  'bad-type': 'error',
  'bad-name': 'error',
  'bad-block-ref': 'error',
  'bad-port-ref': 'error',
  'duplicate-block': 'error',
  'duplicate-mount': 'error',
  'connection-ends': 'error',
  'connection-type': 'error',
  'bad-value': 'error',
  'bad-table': 'error',
  'bad-number': 'error',
  // flattening (section 4)
  'remove-missing': 'error',
  'removed-ref': 'error',
  'duplicate-config-key': 'warning',
  'unknown-config-block': 'error',
  'node-config-clash': 'warning',
  'unknown-node-config': 'error',
  'unknown-block': 'error',
  'duplicate-connection': 'error',
  'schedule-trig': 'error',
  'schedule-block': 'error',
  'schedule-subsystem': 'error',
  'schedule-cycle': 'warning',
  'schedule-plugin': 'error',
  // catalog checks (section 9)
  'unknown-block-type': 'error',
  'module-not-imported': 'error',
  'unknown-config': 'error',
  'required-config': 'error',
  'config-value': 'error',
  'config-file': 'error',
  'unknown-port': 'error',
  'port-direction': 'error',
  'port-mismatch': 'error',
  'not-an-iblock': 'error',
  'unknown-iblock-type': 'error',
  'active-in-subsystem': 'warning',
  'active-in-composable': 'warning',
  'trigger-cycle': 'error',
  'chain-steps-twice': 'warning',
  'chain-num-steps-zero': 'warning',
  'unstepped-block': 'warning',
} as const;

export type DiagnosticCode = keyof typeof DIAGNOSTIC_CODES;
export type Severity = 'error' | 'warning';

/**
 * What a diagnostic is about, as data (rule book section 0): the editor's
 * commands and the tests decide on these fields, never on the message
 * text. The runtime's diagnostics carry the same subject (blockdiagram.diag).
 */
export interface Subject {
  /** A block, by its fully qualified name: the one declared, configured or named. */
  block?: string | undefined;
  /** A config key of that block, or of the connection's iblock. */
  key?: string | undefined;
  /** A connection, by its ends in the flat model (null: an absent end). */
  connection?: { src: string | null; tgt: string | null } | undefined;
  /** A node configuration, by its name (without `&`). */
  node_config?: string | undefined;
}

export interface Diagnostic {
  code: DiagnosticCode;
  severity: Severity;
  /** Path of the offending item in its system, 0-based: `configurations[2].config.min_max_config`. */
  path: string;
  /** The rule book's message, without location. */
  message: string;
  /** The declaring file, as given or as bd.load resolved it. */
  file?: string | undefined;
  /** Line in a .usc file (pins point 2). */
  line?: number | undefined;
  /** JSON path in a .json file: `$.blocks[2].type`. */
  jsonPath?: string | undefined;
  /** Validation errors in a .usc file name the item by its 1-based Lua path: `blocks[2].typ`. */
  luaPath?: string | undefined;
  /** What it is about (absent: the file or system as a whole). */
  subject?: Subject | undefined;
}

export interface Where {
  file?: string | undefined;
  line?: number | undefined;
  jsonPath?: string | undefined;
  luaPath?: string | undefined;
}

export function diagnostic(code: DiagnosticCode, path: string, message: string, where: Where = {}, subject?: Subject): Diagnostic {
  const d: Diagnostic = { code, severity: DIAGNOSTIC_CODES[code], path, message };
  if (subject !== undefined) d.subject = subject;
  if (where.file !== undefined) d.file = where.file;
  if (where.line !== undefined) d.line = where.line;
  if (where.jsonPath !== undefined) d.jsonPath = where.jsonPath;
  if (where.luaPath !== undefined) d.luaPath = where.luaPath;
  return d;
}

/** `FILE:LINE` or `FILE: JPATH` of a diagnostic (a position other messages cite). */
export function formatPosition(w: Where): string {
  if (w.jsonPath !== undefined) return `${w.file ?? ''}: ${w.jsonPath}`;
  return `${w.file ?? ''}:${w.line ?? 1}`;
}

/**
 * One line as the runtime prints it (rule book section 0):
 * `FILE:LINE: [warning: ][P: ]message` for a .usc file,
 * `FILE: JPATH: [warning: ]message` for a .json file, the message alone
 * without a file. `werror` prints warnings as errors.
 */
export function formatDiagnostic(d: Diagnostic, werror = false): string {
  const level = d.severity === 'warning' && !werror ? 'warning: ' : '';
  const msg = `${level}${d.luaPath !== undefined && d.jsonPath === undefined ? `${d.luaPath}: ` : ''}${d.message}`;
  if (d.file === undefined) return msg;
  if (d.line === undefined && d.jsonPath === undefined) return `${d.file}: ${msg}`;
  return `${formatPosition(d)}: ${msg}`;
}

/** The subject of a diagnostic about the connection `src -> tgt`. */
export function connectionSubject(src: string | null, tgt: string | null, more: Omit<Subject, 'connection'> = {}): Subject {
  return { ...more, connection: { src, tgt } };
}

/** Whether diagnostic `d` is about the connection `src -> tgt`. */
export function isAboutConnection(d: Diagnostic, src: string | null, tgt: string | null): boolean {
  const c = d.subject?.connection;
  return c !== undefined && c.src === src && c.tgt === tgt;
}

/** Whether diagnostic `d` is about config `key` of block `block`. */
export function isAboutConfig(d: Diagnostic, block: string, key: string): boolean {
  return d.subject?.block === block && d.subject.key === key && d.subject.connection === undefined;
}

export function hasErrors(ds: readonly Diagnostic[]): boolean {
  return ds.some((d) => d.severity === 'error');
}

/** `a.b[2].c` from a path of keys and 0-based indices; `base` 1 writes Lua indices. */
export function pathString(parts: readonly (string | number)[], base = 0): string {
  let s = '';
  for (const p of parts) {
    if (typeof p === 'number') s += `[${p + base}]`;
    else s += s === '' ? p : `.${p}`;
  }
  return s;
}

/** `$.a.b[2]` for a .json file: `.key` for every object member, whatever characters the key has. */
export function jsonPathString(parts: readonly (string | number)[]): string {
  let s = '$';
  for (const p of parts) s += typeof p === 'number' ? `[${p}]` : `.${p}`;
  return s;
}

function lineAt(text: string, index: number): number {
  let line = 1;
  for (let i = text.indexOf('\n'); i !== -1 && i < index; i = text.indexOf('\n', i + 1)) line++;
  return line;
}

/** Where an element sits for the line rule: its anchor, the system key whose list declares it and how many before it there have the same anchor; a config key for a configuration's value. */
export interface LineAnchor {
  anchor: string | undefined;
  section?: string | undefined;
  nth?: number | undefined;
  key?: string | undefined;
}

/** The index of the first `word` written as a table key in text from `from` on (not after a letter, digit or _, then spaces and one `=`), or -1; `stop`: -1 unless before it. */
function findTableKey(text: string, word: string, from: number, stop = -1): number {
  const escaped = word.replace(/[.*+?^${}()|[\]\\/-]/g, '\\$&');
  const re = new RegExp(`(?<![A-Za-z0-9_])${escaped}[ \\t\\n\\v\\f\\r]*=`, 'g');
  re.lastIndex = from;
  for (let m = re.exec(text); m !== null; m = re.exec(text)) {
    const end = m.index + m[0].length;
    if (text[end] === '=') {
      re.lastIndex = end + 1;
      continue;
    }
    return stop !== -1 && m.index >= stop ? -1 : m.index;
  }
  return -1;
}

/** The index of the first `"anchor"` from `from` on, else of the first `'anchor'`, or -1. */
function findAnchorFrom(text: string, anchor: string, from: number): number {
  const at = text.indexOf(`"${anchor}"`, from);
  return at !== -1 ? at : text.indexOf(`'${anchor}'`, from);
}

/**
 * The line of an element in a .usc file (rule book section 0, the line
 * rule): the first line containing `"anchor"`, else `'anchor'`, searched
 * from the first `section =` table key on when there is a section,
 * skipping `nth` there, else (no section, or not found after it) in the
 * whole file; else the first line containing `bd.system`, else 1. With a
 * config key: the first line from the anchor on, before the next `name =`,
 * that writes `key =`, else the anchor's line.
 */
export function uscLine(text: string, at: string | undefined | LineAnchor): number {
  const { anchor, section, nth, key } = typeof at === 'object' ? at : { anchor: at, section: undefined, nth: undefined, key: undefined };
  if (anchor !== undefined) {
    let i = -1;
    const from = section === undefined ? -1 : findTableKey(text, section, 0);
    if (from !== -1) {
      i = findAnchorFrom(text, anchor, from);
      for (let n = 0; n < (nth ?? 0) && i !== -1; n++) i = findAnchorFrom(text, anchor, i + 1);
    }
    if (i === -1) {
      i = text.indexOf(`"${anchor}"`);
      if (i === -1) i = text.indexOf(`'${anchor}'`);
    }
    if (i !== -1 && key !== undefined) {
      const k = findTableKey(text, key, i + 1, findTableKey(text, 'name', i + 1));
      if (k !== -1) i = k;
    }
    if (i !== -1) return lineAt(text, i);
  }
  const sys = text.indexOf('bd.system');
  return sys === -1 ? 1 : lineAt(text, sys);
}
