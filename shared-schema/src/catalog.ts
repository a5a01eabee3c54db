// The block catalog (architecture.md, `ubx-modinfo -json`): what the editor
// and validate() know about block types without running them, with the
// declarative dynamics of ubx.h (type_config, len_config, count_config).
import { z } from 'zod';
import type { ConfigMap } from './system.js';

export const CatalogFieldSchema = z.looseObject({
  name: z.string(),
  type: z.string(),
  len: z.number().int().nonnegative().optional(),
});

export const CatalogTypeSchema = z.looseObject({
  name: z.string(),
  kind: z.string(),
  size: z.number().nonnegative().optional(),
  doc: z.string().optional(),
  fields: z.array(CatalogFieldSchema).optional(),
});
export type CatalogType = z.infer<typeof CatalogTypeSchema>;

/** One direction of a port: its (default) type and array length. */
export const PortEndSchema = z.looseObject({
  type: z.string().nullable().optional(),
  len: z.number().int().nonnegative().optional(),
});

export const CatalogPortSchema = z.looseObject({
  name: z.string(),
  doc: z.string().optional(),
  in: PortEndSchema.optional(),
  out: PortEndSchema.optional(),
  /** A char config whose value names the port's type. */
  type_config: z.string().optional(),
  /** An integer config whose value is the port's array length. */
  len_config: z.string().optional(),
  /** The port exists only once its type_config (else len_config) is set. */
  dynamic: z.boolean().optional(),
});
export type CatalogPort = z.infer<typeof CatalogPortSchema>;

/** A constraint on a config's value (docs/catalog.md, CHECK; checked by constraints.ts). */
export const CatalogCheckSchema = z.looseObject({
  kind: z.enum(['range', 'one_of', 'length', 'order', 'unique']),
  /** Applies to that field of each (struct) element. */
  field: z.string().optional(),
  /** range: bounds (inclusive unless *_open), 0 also accepted (or_zero) or refused (nonzero). */
  min: z.number().optional(),
  max: z.number().optional(),
  min_open: z.literal(true).optional(),
  max_open: z.literal(true).optional(),
  or_zero: z.literal(true).optional(),
  nonzero: z.literal(true).optional(),
  /** one_of: the allowed strings. */
  values: z.array(z.string()).optional(),
  /** length: the value of that integer config, the length of that config, a multiple; or_one: one value too. */
  of: z.string().optional(),
  like: z.string().optional(),
  multiple_of: z.number().int().positive().optional(),
  or_one: z.literal(true).optional(),
  /** order: each value <= / >= the matching one of that config (with field: that field). */
  not_above: z.string().optional(),
  not_below: z.string().optional(),
  /** Applies only while that (char) config's value or default is one of `in`. */
  when: z.object({ config: z.string(), in: z.array(z.string()) }).optional(),
});
export type CatalogCheck = z.infer<typeof CatalogCheckSchema>;

export const CatalogConfigSchema = z.looseObject({
  name: z.string(),
  type: z.string().nullable().optional(),
  doc: z.string().optional(),
  /** Array length bounds of the value: min 1 is required, max 0 unbounded. */
  min: z.number().int().nonnegative().optional(),
  max: z.number().int().nonnegative().optional(),
  /** Refused while the block is active. */
  const: z.boolean().optional(),
  /** The value names an input file: resolved against the folder of the file that set it (rule book 4.9). */
  file: z.boolean().optional(),
  /** The value's type is named by that config; exists only once it is set. */
  type_config: z.string().optional(),
  /** The value's max length is that integer config's value. */
  len_config: z.string().optional(),
  /** Repeated as NAME0..NAME(n-1), n being that config's value (default 1). */
  count_config: z.string().optional(),
  /** What init takes while unset (a number or a string); the checks hold it to them. */
  default: z.union([z.number(), z.string()]).optional(),
  /** Constraints on the value, checked by -validate, check(), the editor and the block's init alike. */
  checks: z.array(CatalogCheckSchema).optional(),
});
export type CatalogConfig = z.infer<typeof CatalogConfigSchema>;

export const CatalogBlockSchema = z.looseObject({
  type: z.string(),
  module: z.string().optional(),
  kind: z.enum(['cblock', 'iblock']),
  attrs: z.array(z.string()).default([]),
  doc: z.string().optional(),
  ports: z.array(CatalogPortSchema).default([]),
  configs: z.array(CatalogConfigSchema).default([]),
});
export type CatalogBlock = z.infer<typeof CatalogBlockSchema>;

export const CatalogSchema = z.looseObject({
  version: z.literal(1),
  types: z.array(CatalogTypeSchema).default([]),
  blocks: z.array(CatalogBlockSchema),
});
export type Catalog = z.infer<typeof CatalogSchema>;

/** Attribute names as ubx-modinfo writes them (ubx.h enum ubx_block_attr). */
export function hasAttr(block: CatalogBlock, attr: 'trigger' | 'active'): boolean {
  return block.attrs.some((a) => a.toLowerCase() === attr);
}

export function findBlockType(catalog: Catalog, type: string): CatalogBlock | undefined {
  return catalog.blocks.find((b) => b.type === type);
}

/** The effective shape of one direction of a port. */
export interface PortShape {
  type: string | null;
  len: number;
}

function configInt(config: ConfigMap | undefined, name: string | undefined): number | undefined {
  if (name === undefined || config === undefined) return undefined;
  const v = config[name];
  if (typeof v === 'number') return v;
  if (Array.isArray(v) && v.length === 1 && typeof v[0] === 'number') return v[0];
  return undefined;
}

function configString(config: ConfigMap | undefined, name: string | undefined): string | undefined {
  if (name === undefined || config === undefined) return undefined;
  const v = config[name];
  return typeof v === 'string' ? v : undefined;
}

/**
 * The port's effective type and length in a block whose flattened
 * configuration is `config` (pins point 4): the value of its type_config /
 * len_config when set, else the declared default. Undefined when the port
 * has no such direction, or is dynamic and its config is not set.
 */
export function portShape(port: CatalogPort, dir: 'in' | 'out', config: ConfigMap | undefined): PortShape | undefined {
  const decl = port[dir];
  if (decl === undefined) return undefined;
  const typeSet = configString(config, port.type_config);
  const lenSet = configInt(config, port.len_config);
  if (port.dynamic === true) {
    const gate = port.type_config !== undefined ? typeSet : lenSet;
    if (gate === undefined) return undefined;
  }
  return { type: typeSet ?? decl.type ?? null, len: lenSet ?? decl.len ?? 1 };
}

/**
 * The config names a block of this type accepts given its configuration:
 * count_config configs expand to NAME0..NAME(n-1) (n defaults to 1), and a
 * config with type_config exists only once that config is set.
 */
export function configNames(block: CatalogBlock, config: ConfigMap | undefined): Set<string> {
  const names = new Set<string>();
  for (const c of block.configs) {
    if (c.type_config !== undefined && configString(config, c.type_config) === undefined) continue;
    if (c.count_config !== undefined) {
      const n = configInt(config, c.count_config) ?? 1;
      for (let i = 0; i < n; i++) names.add(`${c.name}${i}`);
    } else {
      names.add(c.name);
    }
  }
  return names;
}
