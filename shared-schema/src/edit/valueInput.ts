// What the user types as a configuration value: JSON, or a Lua table
// constructor as usc files write it (`{ min = 1, max = 9 }`, `{ 1, 2 }`,
// `"text"`, `0.5`, `true`); for a char (string) config, bare text is the
// string itself; a bare `&node_config` or `#block` is that string. Gives
// the value or why the text is none, never throws.
import type { JsonValue } from '../canonical.js';

export type ParsedValue = { ok: true; value: JsonValue } | { ok: false; reason: string };

const ESCAPES: Record<string, string> = { n: '\n', t: '\t', r: '\r', a: '\x07', b: '\b', f: '\f', v: '\v' };

class LuaValueParser {
  private i = 0;
  constructor(private readonly s: string) {}

  parse(): JsonValue {
    const v = this.value();
    this.space();
    if (this.i < this.s.length) throw new Error(`unexpected '${this.s[this.i] ?? ''}' at ${this.i + 1}`);
    return v;
  }

  private space(): void {
    while (this.i < this.s.length && /\s/.test(this.s[this.i] as string)) this.i++;
  }

  private value(): JsonValue {
    this.space();
    const c = this.s[this.i];
    if (c === '{') return this.table();
    if (c === '"' || c === "'") return this.string(c);
    const word = /^(true|false|-?(?:0x[0-9a-fA-F]+|(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?))/.exec(this.s.slice(this.i));
    if (word === null) throw new Error(c === undefined ? 'a value is missing' : `unexpected '${c}' at ${this.i + 1}`);
    this.i += word[0].length;
    if (word[0] === 'true') return true;
    if (word[0] === 'false') return false;
    // Number() reads `0x10` but not `-0x10`: the sign is taken off first.
    const n = word[0].startsWith('-') ? -Number(word[0].slice(1)) : Number(word[0]);
    if (!Number.isFinite(n)) throw new Error(`'${word[0]}' is no finite number`);
    return n;
  }

  private string(quote: string): string {
    let out = '';
    for (this.i++; this.i < this.s.length; this.i++) {
      const c = this.s[this.i] as string;
      if (c === quote) {
        this.i++;
        return out;
      }
      if (c === '\\') {
        const n = this.s[++this.i] ?? '';
        const digits = /^[0-9]{1,3}/.exec(this.s.slice(this.i));
        if (digits !== null) {
          // `\ddd`: a byte by its decimal code, as the usc writer writes control characters.
          out += String.fromCharCode(Number(digits[0]));
          this.i += digits[0].length - 1;
        } else out += ESCAPES[n] ?? n;
      } else out += c;
    }
    throw new Error('unfinished string');
  }

  private table(): JsonValue {
    this.i++;
    const list: JsonValue[] = [];
    const obj: Record<string, JsonValue> = {};
    for (;;) {
      this.space();
      if (this.s[this.i] === '}') {
        this.i++;
        break;
      }
      const key = /^([A-Za-z_][A-Za-z0-9_]*)\s*=(?!=)/.exec(this.s.slice(this.i));
      if (key !== null) {
        this.i += key[0].length;
        obj[key[1] as string] = this.value();
      } else if (this.s[this.i] === '[') {
        // `["a-b"] = v`: a key that is no Lua name (the usc writer writes such keys so).
        this.i++;
        this.space();
        const q = this.s[this.i];
        if (q !== '"' && q !== "'") throw new Error(`expected a string key at ${this.i + 1}`);
        const k = this.string(q);
        this.space();
        if (this.s[this.i] !== ']') throw new Error(`expected ']' at ${this.i + 1}`);
        this.i++;
        this.space();
        if (this.s[this.i] !== '=') throw new Error(`expected '=' at ${this.i + 1}`);
        this.i++;
        obj[k] = this.value();
      } else list.push(this.value());
      this.space();
      const sep = this.s[this.i];
      if (sep === ',' || sep === ';') this.i++;
      else if (sep !== '}') throw new Error(sep === undefined ? "a '}' is missing" : `expected ',' or '}' at ${this.i + 1}`);
    }
    const keys = Object.keys(obj).length;
    if (keys > 0 && list.length > 0) throw new Error('a table must be a list or have only named keys');
    return keys > 0 ? obj : list;
  }
}

/** Why a JSON value holds no usc value (`null` anywhere: a Lua table cannot hold nil), or undefined. */
function nullIn(v: unknown): string | undefined {
  if (v === null) return 'null is no value in a usc file (the × button clears a value)';
  if (typeof v !== 'object') return undefined;
  for (const x of Object.values(v as object)) {
    const bad = nullIn(x);
    if (bad !== undefined) return bad;
  }
  return undefined;
}

/** The value of `text`; `isString`: the config is a char (string) config, so text that is no literal is the string. */
export function parseValueInput(text: string, isString = false): ParsedValue {
  const t = text.trim();
  if (isString && !/^["'{]/.test(t)) return { ok: true, value: text };
  // A node configuration `&name` or a block `#path` typed bare is that string (as the inspector shows them quoted).
  if (/^[&#][A-Za-z_][A-Za-z0-9_-]*(\/[A-Za-z_][A-Za-z0-9_-]*)*$/.test(t)) return { ok: true, value: t };
  let json: unknown;
  try {
    json = JSON.parse(t);
  } catch {
    // Not JSON: read it as a Lua value below.
  }
  if (json !== undefined) {
    const bad = nullIn(json);
    return bad === undefined ? { ok: true, value: json as JsonValue } : { ok: false, reason: `not a value: ${bad}` };
  }
  try {
    return { ok: true, value: new LuaValueParser(t).parse() };
  } catch (e) {
    return { ok: false, reason: `not a value: ${e instanceof Error ? e.message : String(e)}` };
  }
}
