// The binding form's fields, typed per the catalog (no React): one field
// per config of the active trigger type (a struct config is one input per
// struct field, a string config with a declared one_of, such as
// sched_policy, a choice of its values), the text of a value for a field,
// and the value of the typed text or why it is none. The values are then
// checked by the deploy commands (catalog types, bounds, declared
// constraints).
import { parseValueInput, type Catalog, type CatalogBlock, type ConfigMap, type JsonValue } from '@usc/shared-schema';

export interface BindingField {
  key: string;
  /** The catalog type (`long`, `char`, `struct ptrig_period`) and, for a list, `[]`. */
  type: string;
  doc: string | undefined;
  /** How it is typed: a number, a list of numbers, text, one of `choices`, or one input per struct field. */
  input: 'number' | 'numbers' | 'text' | 'choice' | 'struct';
  choices?: readonly string[] | undefined;
  /** The struct's fields (input `struct`). */
  fields?: string[] | undefined;
}

/** The configs a binding sets: all of the type's but its chains and their count (the command writes chain0). */
export function bindingFields(proto: CatalogBlock, catalog: Catalog | undefined): BindingField[] {
  return proto.configs
    .filter((c) => c.count_config === undefined && c.name !== 'num_chains' && c.type_config === undefined)
    .map((c) => {
      const type = c.type ?? '';
      const base = { key: c.name, type: (c.max ?? 0) === 1 || type === 'char' ? type : `${type}[]`, doc: c.doc };
      const oneOf = c.checks?.find((k) => k.kind === 'one_of' && k.field === undefined && k.when === undefined);
      if (type === 'char' && oneOf?.values !== undefined) return { ...base, input: 'choice', choices: oneOf.values };
      const struct = catalog?.types.find((t) => t.name === type && t.kind === 'struct');
      if (struct !== undefined) return { ...base, input: 'struct', fields: (struct.fields ?? []).map((f) => f.name) };
      if (type === 'char') return { ...base, input: 'text' };
      return { ...base, input: (c.max ?? 0) === 1 ? 'number' : 'numbers' };
    });
}

/** What the user typed: one text per field, a struct's as `key.field`. */
export type FieldTexts = Readonly<Record<string, string>>;

const valueText = (v: JsonValue | undefined): string =>
  v === undefined ? '' : typeof v === 'string' ? v : Array.isArray(v) ? v.map(valueText).join(', ') : JSON.stringify(v);

/** The texts that show a binding's values. */
export function fieldTexts(fields: readonly BindingField[], config: ConfigMap): Record<string, string> {
  const out: Record<string, string> = {};
  for (const f of fields) {
    const v = config[f.key];
    if (f.input === 'struct') {
      const obj = typeof v === 'object' && v !== null && !Array.isArray(v) ? v : {};
      for (const name of f.fields ?? []) out[`${f.key}.${name}`] = valueText(obj[name]);
    } else out[f.key] = valueText(v);
  }
  return out;
}

/** A number as typed (`10`, `-1`, `0.5`, `1e3`), or undefined. */
function numberOf(text: string): number | undefined {
  const t = text.trim();
  return /^-?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(t) ? Number(t) : undefined;
}

/** The config map of the texts (empty fields are not set), or the problem of each field that holds no value. */
export function fieldValues(
  fields: readonly BindingField[],
  texts: FieldTexts,
): { ok: true; config: ConfigMap } | { ok: false; problems: Record<string, string> } {
  const config: ConfigMap = {};
  const problems: Record<string, string> = {};
  for (const f of fields) {
    if (f.input === 'struct') {
      const obj: Record<string, JsonValue> = {};
      for (const name of f.fields ?? []) {
        const t = (texts[`${f.key}.${name}`] ?? '').trim();
        if (t === '') continue;
        const n = numberOf(t);
        if (n === undefined) problems[f.key] = `${f.key}.${name}: '${t}' is not a number`;
        else obj[name] = n;
      }
      if (Object.keys(obj).length > 0) config[f.key] = obj;
      continue;
    }
    const t = texts[f.key] ?? '';
    if (t.trim() === '') continue;
    if (f.input === 'text' || f.input === 'choice') {
      config[f.key] = t;
    } else if (f.input === 'number') {
      const n = numberOf(t);
      if (n === undefined) problems[f.key] = `'${t.trim()}' is not a number (${f.type})`;
      else config[f.key] = n;
    } else {
      // A list: `0, 1`, or a Lua table / JSON array.
      const parsed = /^\s*[[{]/.test(t)
        ? parseValueInput(t)
        : {
            ok: true as const,
            value: t
              .split(/[\s,]+/)
              .filter((x) => x !== '')
              .map((x) => numberOf(x) ?? x),
          };
      if (!parsed.ok) problems[f.key] = parsed.reason;
      else if (Array.isArray(parsed.value) && parsed.value.some((x) => typeof x !== 'number'))
        problems[f.key] = `'${t.trim()}' is not a list of numbers (${f.type})`;
      else config[f.key] = parsed.value;
    }
  }
  return Object.keys(problems).length > 0 ? { ok: false, problems } : { ok: true, config };
}

/** The config key a refusal's JSON path names (`$.configurations[0].config.sched_priority` -> `sched_priority`), if any. */
export function refusedKey(path: string): string | undefined {
  return /\.config\.([A-Za-z_][A-Za-z0-9_]*)/.exec(path)?.[1];
}
