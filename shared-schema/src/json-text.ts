// JSON text of a model file, read without throwing: JSON.parse for the
// value, and where it fails or nests too deeply, a scan that says where
// (JSON.parse does not say where in every engine). The scan keeps its own
// stack, so any depth of nesting is an answer, never a RangeError.
import { jsonPathString } from './diagnostics.js';
import { MAX_NESTING } from './limits.js';

/** The first problem of a JSON text: a syntax error (or a number out of range) at an offset, or the container that nests too deeply. */
type JsonProblem = { at: number; reason: string } | { path: (string | number)[] };

const WHITESPACE = new Set([0x20, 0x09, 0x0a, 0x0d]);
const NUMBER = /-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?/y;

/** Scans TEXT as RFC 8259 JSON; undefined when it is valid and nests at most MAX_NESTING levels. */
function jsonProblem(text: string): JsonProblem | undefined {
  let i = 0;
  // the open containers: their kind and the key or index of the member being read
  const stack: { close: '}' | ']'; key: string | number }[] = [];
  const ws = (): void => {
    while (i < text.length && WHITESPACE.has(text.charCodeAt(i))) i++;
  };
  const fail = (reason: string): JsonProblem => ({ at: i, reason });
  /** Skips a string at i; returns its text, or a problem. */
  const str = (): string | JsonProblem => {
    const start = i++;
    while (i < text.length && text[i] !== '"') {
      if (text.charCodeAt(i) < 0x20) return fail('control character in string');
      i += text[i] === '\\' ? 2 : 1;
    }
    if (i >= text.length) return fail('unterminated string');
    i++;
    try {
      return JSON.parse(text.slice(start, i)) as string;
    } catch {
      return text.slice(start + 1, i - 1);
    }
  };
  /** A member's key and ':' of the object on top; a problem or undefined. */
  const key = (): JsonProblem | undefined => {
    ws();
    if (text[i] !== '"') return fail('expected a string key');
    const k = str();
    if (typeof k !== 'string') return k;
    (stack[stack.length - 1] as { key: string | number }).key = k;
    ws();
    if (text[i] !== ':') return fail("expected ':'");
    i++;
    return undefined;
  };
  for (;;) {
    // a value
    ws();
    const c = text[i];
    if (c === '{' || c === '[') {
      if (stack.length >= MAX_NESTING) return { path: stack.map((f) => f.key) };
      i++;
      stack.push({ close: c === '{' ? '}' : ']', key: 0 });
      ws();
      if (text[i] === (c === '{' ? '}' : ']')) {
        i++;
        stack.pop();
      } else {
        if (c === '{') {
          const p = key();
          if (p !== undefined) return p;
        }
        continue;
      }
    } else if (c === '"') {
      const s = str();
      if (typeof s !== 'string') return s;
    } else if (c === 't' || c === 'f' || c === 'n') {
      const word = c === 't' ? 'true' : c === 'f' ? 'false' : 'null';
      if (!text.startsWith(word, i)) return fail('unexpected character');
      i += word.length;
    } else {
      NUMBER.lastIndex = i;
      const m = NUMBER.exec(text);
      if (m === null || m[0] === '') return fail(i >= text.length ? 'unexpected end of input' : 'unexpected character');
      // JSON.parse makes Infinity of it; the runtime's reader refuses it where it starts
      if (!Number.isFinite(Number(m[0]))) return fail('number out of range');
      i += m[0].length;
    }
    // after a value: the next member or element, or the containers it closes
    for (;;) {
      const top = stack[stack.length - 1];
      ws();
      if (top === undefined) return i < text.length ? fail('unexpected text after the value') : undefined;
      if (text[i] === ',') {
        i++;
        if (top.close === ']') top.key = (top.key as number) + 1;
        else {
          const p = key();
          if (p !== undefined) return p;
        }
        break;
      }
      if (text[i] !== top.close) return fail(`expected ',' or '${top.close}'`);
      i++;
      stack.pop();
    }
  }
}

/** Digits that may make a number beyond a double (309 in a row, or a three-digit exponent): the scan then checks. */
const MAYBE_HUGE = /[0-9]{309}|[eE][+-]?[0-9]{3}/;

/** Whether brackets outside strings nest deeper than MAX_NESTING (a quick pass over valid JSON). */
function nestsTooDeeply(text: string): boolean {
  let depth = 0;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c === 0x22) {
      for (i++; i < text.length && text.charCodeAt(i) !== 0x22; i++) if (text.charCodeAt(i) === 0x5c) i++;
    } else if (c === 0x7b || c === 0x5b) {
      if (++depth > MAX_NESTING) return true;
    } else if (c === 0x7d || c === 0x5d) depth--;
  }
  return false;
}

function messageOf(text: string, problem: JsonProblem): { message: string; jsonPath?: string } {
  if ('path' in problem) return { message: `nested deeper than ${MAX_NESTING} levels`, jsonPath: jsonPathString(problem.path) };
  const before = text.slice(0, problem.at);
  const line = before.split('\n').length;
  const column = problem.at - before.lastIndexOf('\n');
  return { message: `invalid JSON: line ${line} column ${column}: ${problem.reason}` };
}

/** `invalid JSON: line L column C: REASON` (rule book 2b), L and C 1-based, or the nesting message. */
export function jsonSyntaxMessage(text: string): string {
  return messageOf(text, jsonProblem(text) ?? { at: text.length, reason: 'invalid JSON' }).message;
}

/**
 * The value of a JSON text, or why there is none: a syntax error or a
 * number beyond a double (its line and column), or nesting deeper than
 * MAX_NESTING (the JSON path of the array or object that opens the level
 * past it). Never throws.
 */
export function parseJsonText(text: string): { value: unknown } | { message: string; jsonPath?: string } {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch {
    return messageOf(text, jsonProblem(text) ?? { at: text.length, reason: 'invalid JSON' });
  }
  if (nestsTooDeeply(text) || MAYBE_HUGE.test(text)) {
    const problem = jsonProblem(text);
    if (problem !== undefined) return messageOf(text, problem);
  }
  return { value };
}
