// Canonical JSON (composition.md section 6): the one byte form of a flat
// model that the runtime and compose() must both print.

/** A JSON value as the model holds it (config values, flat model parts). */
export type JsonValue = string | number | boolean | JsonValue[] | { [key: string]: JsonValue };

/**
 * Byte-order comparison of two strings (the order of their UTF-8 bytes, which
 * is code point order). JavaScript's `<` compares UTF-16 code units, which
 * puts U+E000..U+FFFF after astral characters; the fix-up below maps code
 * units so that surrogates sort above the rest of the BMP.
 */
export function compareBytes(a: string, b: string): number {
  const n = Math.min(a.length, b.length);
  for (let i = 0; i < n; i++) {
    let x = a.charCodeAt(i);
    let y = b.charCodeAt(i);
    if (x === y) continue;
    if (x >= 0xd800) x += x >= 0xe000 ? -0x800 : 0x2000;
    if (y >= 0xd800) y += y >= 0xe000 ? -0x800 : 0x2000;
    return x - y;
  }
  return a.length - b.length;
}

/** Thrown by canonicalJson() for a value section 6 cannot write. */
export class CanonicalJsonError extends Error {
  constructor(
    readonly jsonPath: string,
    message: string,
  ) {
    super(message);
    this.name = 'CanonicalJsonError';
  }
}

/** A number as JavaScript's String(n) writes it; -0 is 0. Throws on NaN/Infinity. */
export function canonicalNumber(n: number, jsonPath = '$'): string {
  if (!Number.isFinite(n)) throw new CanonicalJsonError(jsonPath, `${jsonPath}: ${String(n)} is not a JSON number`);
  return String(n);
}

function write(value: unknown, jsonPath: string, out: string[]): void {
  switch (typeof value) {
    case 'string':
      out.push(JSON.stringify(value));
      return;
    case 'number':
      out.push(canonicalNumber(value, jsonPath));
      return;
    case 'boolean':
      out.push(value ? 'true' : 'false');
      return;
    case 'object':
      if (value === null) {
        out.push('null');
        return;
      }
      if (Array.isArray(value)) {
        if (value.length === 0) {
          out.push('{}');
          return;
        }
        out.push('[');
        value.forEach((item, i) => {
          if (i > 0) out.push(',');
          write(item, `${jsonPath}[${i}]`, out);
        });
        out.push(']');
        return;
      }
      {
        const keys = Object.keys(value).filter((k) => (value as Record<string, unknown>)[k] !== undefined);
        keys.sort(compareBytes);
        out.push('{');
        keys.forEach((k, i) => {
          if (i > 0) out.push(',');
          out.push(JSON.stringify(k), ':');
          write((value as Record<string, unknown>)[k], `${jsonPath}.${k}`, out);
        });
        out.push('}');
      }
      return;
    default:
      throw new CanonicalJsonError(jsonPath, `${jsonPath}: a ${typeof value} is not a JSON value`);
  }
}

/**
 * The canonical bytes of a value, without the final newline: object keys
 * sorted in byte order, empty arrays and objects as `{}`, numbers as
 * String(n), strings escaped as JSON.stringify does, no whitespace.
 * `null` is written as `null` (a connection's unset end). Properties whose
 * value is `undefined` are left out. Throws CanonicalJsonError on NaN,
 * infinities and non-JSON values.
 */
export function canonicalJson(value: unknown): string {
  const out: string[] = [];
  write(value, '$', out);
  return out.join('');
}
