// The declarative constraints of the block catalog (docs/catalog.md,
// CHECK: range, one_of, length, order, unique, each optionally on a struct
// field and under a `when` condition) checked on a config value. The
// messages are the runtime core's (runtime/src/constraint.c, which init
// checks) and bd.check's (runtime/lua/blockdiagram/constraints.lua), byte
// for byte.
import type { JsonValue } from './canonical.js';
import type { CatalogCheck, CatalogConfig } from './catalog.js';
import type { ConfigMap } from './system.js';

/** A value as the checks read it; `isDefault`: the declared default of an unset value. */
interface Read {
  elems: JsonValue[];
  isDefault: boolean;
}

const isEmpty = (v: JsonValue): boolean => typeof v === 'object' && v !== null && !Array.isArray(v) && Object.keys(v).length === 0;

/** An empty table is unset (the launcher sets nothing); a string is one element. */
function read(c: CatalogConfig | undefined, v: JsonValue | undefined, type: string | null | undefined): Read | undefined {
  const value = v === undefined || isEmpty(v) || (Array.isArray(v) && v.length === 0) ? undefined : v;
  if (value === undefined) {
    if (c?.default === undefined) return undefined;
    return { elems: [c.default], isDefault: true };
  }
  if (type !== 'char' && Array.isArray(value)) return { elems: value, isDefault: false };
  return { elems: [value], isDefault: false };
}

function member(e: JsonValue | undefined, field: string | undefined): JsonValue | undefined {
  if (field === undefined) return e;
  if (typeof e !== 'object' || e === null || Array.isArray(e)) return undefined;
  return e[field];
}

function numberOf(e: JsonValue | undefined, field?: string): number | undefined {
  const x = member(e, field);
  if (typeof x === 'boolean') return x ? 1 : 0;
  return typeof x === 'number' ? x : undefined;
}

function stringOf(e: JsonValue | undefined, field?: string): string | undefined {
  const x = member(e, field);
  return typeof x === 'string' ? x : undefined;
}

/** "at [I].F: ", "at [I]: ", "at F: " or "" (indexes from 1). */
function atText(n: number, i: number, field: string | undefined): string {
  if (n > 1 && field !== undefined) return `at [${i}].${field}: `;
  if (n > 1) return `at [${i}]: `;
  if (field !== undefined) return `at ${field}: `;
  return '';
}

const valueText = (r: Read, x: number): string => `${r.isDefault ? 'default ' : ''}${String(x)}`;

function rangeOk(ck: CatalogCheck, x: number): boolean {
  if (ck.or_zero === true && x === 0) return true;
  if (ck.nonzero === true && x === 0) return false;
  if (ck.min !== undefined && (ck.min_open === true ? !(x > ck.min) : !(x >= ck.min))) return false;
  if (ck.max !== undefined && (ck.max_open === true ? !(x < ck.max) : !(x <= ck.max))) return false;
  return true;
}

/** What a range accepts: "1..99", ">= 0", "> 0 and <= 1", "0 or >= 16384". */
function rangeText(ck: CatalogCheck): string {
  let s = ck.or_zero === true ? '0 or ' : '';
  if (ck.min !== undefined && ck.max !== undefined && ck.min_open !== true && ck.max_open !== true) {
    s += `${String(ck.min)}..${String(ck.max)}`;
  } else {
    if (ck.min !== undefined) s += `${ck.min_open === true ? '> ' : '>= '}${String(ck.min)}`;
    if (ck.max !== undefined) s += `${ck.min !== undefined ? ' and ' : ''}${ck.max_open === true ? '< ' : '<= '}${String(ck.max)}`;
  }
  if (ck.nonzero === true) s += ck.min !== undefined || ck.max !== undefined ? ' and not 0' : 'a number other than 0';
  return s;
}

type Sibling = (name: string) => Read | undefined;
type Kind = (ck: CatalogCheck, r: Read, when: string, sib: Sibling, type: string | null | undefined) => string | undefined;

function range(ck: CatalogCheck, r: Read, when: string): string | undefined {
  for (const [i, e] of r.elems.entries()) {
    const x = numberOf(e, ck.field);
    if (x !== undefined && !rangeOk(ck, x)) return `${atText(r.elems.length, i + 1, ck.field)}${valueText(r, x)}, expected ${rangeText(ck)}${when}`;
  }
  return undefined;
}

function oneOf(ck: CatalogCheck, r: Read, when: string): string | undefined {
  const values = ck.values ?? [];
  for (const [i, e] of r.elems.entries()) {
    const s = stringOf(e, ck.field);
    if (s === undefined || values.includes(s)) continue;
    const list = values.map((a) => `"${a}"`).join(', ');
    return `${atText(r.elems.length, i + 1, ck.field)}${r.isDefault ? 'default ' : ''}"${s}", expected one of ${list}${when}`;
  }
  return undefined;
}

function length(ck: CatalogCheck, r: Read, when: string, sib: Sibling, type: string | null | undefined): string | undefined {
  if (r.isDefault || type === 'char') return undefined;
  const n = r.elems.length;
  const one = ck.or_one === true ? '1 or ' : '';
  const values = n === 1 ? 'value' : 'values';
  const oneOk = ck.or_one === true && n === 1;
  if (ck.multiple_of !== undefined && ck.multiple_of > 0 && n % ck.multiple_of !== 0) return `${n} ${values}, expected a multiple of ${ck.multiple_of}${when}`;
  if (ck.of !== undefined) {
    const o = sib(ck.of);
    const m = o === undefined ? undefined : numberOf(o.elems[0]);
    if (m !== undefined && n !== m && !oneOk) return `${n} ${values}, expected ${one}${ck.of} (${String(m)})${when}`;
  }
  if (ck.like !== undefined) {
    const o = sib(ck.like);
    if (o !== undefined && !o.isDefault && o.elems.length !== n && !oneOk)
      return `${n} ${values}, expected ${one}as many as ${ck.like} (${o.elems.length})${when}`;
  }
  return undefined;
}

function orderPair(ck: CatalogCheck, r: Read, i: number, x: number, y: number, label: string, when: string): string | undefined {
  const op = ck.not_above !== undefined && x > y ? '<=' : ck.not_below !== undefined && x < y ? '>=' : undefined;
  if (op === undefined) return undefined;
  return `${atText(r.elems.length, i, ck.field)}${valueText(r, x)}, expected ${op} ${label} (${String(y)})${when}`;
}

function order(ck: CatalogCheck, r: Read, when: string, sib: Sibling): string | undefined {
  const other = ck.not_above ?? ck.not_below;
  if (other === undefined) return undefined;
  if (ck.field !== undefined) {
    for (const [i, e] of r.elems.entries()) {
      const x = numberOf(e, ck.field);
      const y = numberOf(e, other);
      const p = x === undefined || y === undefined ? undefined : orderPair(ck, r, i + 1, x, y, other, when);
      if (p !== undefined) return p;
    }
    return undefined;
  }
  const o = sib(other);
  const n = r.elems.length;
  const m = o?.elems.length ?? 0;
  if (o === undefined || n === 0 || m === 0 || (n !== m && n !== 1 && m !== 1)) return undefined;
  for (let i = 1; i <= Math.max(n, m); i++) {
    const j = m === 1 ? 1 : i;
    const xi = n === 1 ? 1 : i;
    const label = m > 1 ? `${other}[${j}]` : other;
    const x = numberOf(r.elems[xi - 1]);
    const y = numberOf(o.elems[j - 1]);
    const p = x === undefined || y === undefined ? undefined : orderPair(ck, r, xi, x, y, label, when);
    if (p !== undefined) return p;
  }
  return undefined;
}

function unique(ck: CatalogCheck, r: Read, when: string): string | undefined {
  for (let i = 1; i < r.elems.length; i++) {
    const x = numberOf(r.elems[i], ck.field);
    if (x === undefined) continue;
    for (let j = 0; j < i; j++) {
      if (numberOf(r.elems[j], ck.field) === x)
        return `${atText(r.elems.length, i + 1, ck.field)}${valueText(r, x)}, expected no value twice (also at [${j + 1}])${when}`;
    }
  }
  return undefined;
}

const kinds: Record<string, Kind> = { range, one_of: oneOf, length, order, unique };

/** ` (when C is "V")` when the check applies (`''` without a condition), undefined when its condition does not hold. */
function applies(ck: CatalogCheck, sib: Sibling): string | undefined {
  const w = ck.when;
  if (w === undefined) return '';
  const o = sib(w.config);
  const s = o === undefined ? undefined : stringOf(o.elems[0]);
  if (s === undefined || !w.in.includes(s)) return undefined;
  return ` (when ${w.config} is "${s}")`;
}

/** The configs a check reads besides its own (a field's sibling is not one). */
const namesRead = (ck: CatalogCheck): (string | undefined)[] => [
  ck.of,
  ck.like,
  ck.field === undefined ? (ck.not_above ?? ck.not_below) : undefined,
  ck.when?.config,
];

/**
 * The first constraint of config `c` (its effective type `type`) that
 * value `v` breaks (undefined: unset, its default is checked), as the
 * problem after "config 'NAME': "; undefined when all hold. `configs`
 * gives the block's other configs by name, `config` is its configuration
 * as its shapes read it (`"&N"` resolved), `unresolved` its keys whose
 * `"&N"` does not resolve (a check reading one is not made: that key's
 * error is given there, rules section 9).
 */
export function constraintProblem(
  c: CatalogConfig,
  v: JsonValue | undefined,
  type: string | null | undefined,
  configs: (name: string) => CatalogConfig | undefined,
  config: ConfigMap,
  unresolved: ReadonlySet<string> = new Set(),
): string | undefined {
  const checks = c.checks ?? [];
  if (checks.length === 0) return undefined;
  const r = read(c, v, type);
  if (r === undefined) return undefined;
  const sib: Sibling = (name) => {
    const oc = configs(name);
    return read(oc, config[name], oc?.type);
  };
  for (const ck of checks) {
    const reads = namesRead(ck).some((n) => n !== undefined && unresolved.has(n));
    const when = reads ? undefined : applies(ck, sib);
    const kind = kinds[ck.kind];
    const p = when === undefined || kind === undefined ? undefined : kind(ck, r, when, sib, type);
    if (p !== undefined) return p;
  }
  return undefined;
}

/** Whether an unset value of config `c` is held to its checks (it has a default). */
export function checksDefault(c: CatalogConfig): boolean {
  return c.default !== undefined && (c.checks?.length ?? 0) > 0;
}
