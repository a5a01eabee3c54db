// The system model (composition.md section 1): what one .usc or .json file
// returns, as a strict Zod schema. Unknown keys are refused everywhere.
import { z } from 'zod';
import { NAME_PATTERN } from './names.js';
import { compareBytes, type JsonValue } from './canonical.js';

/** A config value: what a Lua table or JSON value can hold (no null). */
export const ConfigValueSchema: z.ZodType<JsonValue> = z.lazy(() =>
  z.union([z.string(), z.number(), z.boolean(), z.array(ConfigValueSchema), z.record(z.string(), ConfigValueSchema)]),
);
export type ConfigValue = JsonValue;

/** A block or subsystem name (no path). */
export const NameSchema = z.string().regex(NAME_PATTERN, 'expected a name matching [A-Za-z_][A-Za-z0-9_-]*');

const NAME_SRC = NAME_PATTERN.source.slice(1, -1);
/** A block reference: names joined by `/`. */
export const BlockRefSchema = z.string().regex(new RegExp(`^${NAME_SRC}(/${NAME_SRC})*$`), 'expected a block reference (names joined by /)');
/** A connection end: `BLOCKREF.PORT` or a bare `BLOCKREF` (an iblock). */
export const PortRefSchema = z.string().regex(new RegExp(`^${NAME_SRC}(/${NAME_SRC})*(\\.${NAME_SRC})?$`), 'expected BLOCK.PORT or BLOCK');

export const BlockSchema = z.strictObject({
  name: NameSchema,
  type: z.string(),
});
export type Block = z.infer<typeof BlockSchema>;

/** Config values of one block, by config name. */
export const ConfigMapSchema = z.record(z.string(), ConfigValueSchema);
export type ConfigMap = z.infer<typeof ConfigMapSchema>;

export const ConfigurationSchema = z.strictObject({
  name: BlockRefSchema,
  config: ConfigMapSchema,
});
export type Configuration = z.infer<typeof ConfigurationSchema>;

export const NodeConfigurationSchema = z.strictObject({
  type: z.string(),
  config: ConfigValueSchema,
});
export type NodeConfiguration = z.infer<typeof NodeConfigurationSchema>;

export const ConnectionSchema = z.strictObject({
  src: PortRefSchema.optional(),
  tgt: PortRefSchema.optional(),
  type: z.string().optional(),
  config: ConfigMapSchema.optional(),
});
export type Connection = z.infer<typeof ConnectionSchema>;

export const RemoveSchema = z.strictObject({
  blocks: z.array(BlockRefSchema).optional(),
  connections: z.array(z.strictObject({ src: PortRefSchema.optional(), tgt: PortRefSchema.optional() })).optional(),
  configurations: z.array(z.strictObject({ name: BlockRefSchema, keys: z.array(z.string()).optional() })).optional(),
});
export type Remove = z.infer<typeof RemoveSchema>;

export const ScheduleSchema = z.strictObject({
  trig: BlockRefSchema,
  plugin: z.string(),
  blocks: z.array(BlockRefSchema).optional(),
  options: z.record(z.string(), ConfigValueSchema).optional(),
});
export type Schedule = z.infer<typeof ScheduleSchema>;

/** A subsystem by file: resolved like bd.load (relative to the declaring file, then UBX_USC_PATH). */
export const LoadMountSchema = z.strictObject({ load: z.string() });

export interface System {
  imports?: string[] | undefined;
  subsystems?: Record<string, Mount> | ArrayMount[] | undefined;
  blocks?: Block[] | undefined;
  node_configurations?: Record<string, NodeConfiguration> | undefined;
  configurations?: Configuration[] | undefined;
  connections?: Connection[] | undefined;
  remove?: Remove | undefined;
  schedules?: Schedule[] | undefined;
}
/** A named mount in the object form: a file to load or an inline system. */
export type Mount = { load: string } | System;
/** A mount in the array form; without `name` it is unnamed (merged into the parent). */
export type ArrayMount = { name?: string | undefined; load: string } | { name?: string | undefined; system: System };

export const SystemSchema: z.ZodType<System> = z.lazy(() =>
  z.strictObject({
    imports: z.array(z.string()).optional(),
    subsystems: z.union([z.record(NameSchema, MountSchema), z.array(ArrayMountSchema)]).optional(),
    blocks: z.array(BlockSchema).optional(),
    node_configurations: z.record(NameSchema, NodeConfigurationSchema).optional(),
    configurations: z.array(ConfigurationSchema).optional(),
    connections: z.array(ConnectionSchema).optional(),
    remove: RemoveSchema.optional(),
    schedules: z.array(ScheduleSchema).optional(),
  }),
);

const MountSchema: z.ZodType<Mount> = z.lazy(() => z.union([LoadMountSchema, SystemSchema]));

const ArrayMountSchema: z.ZodType<ArrayMount> = z.lazy(() =>
  z.union([z.strictObject({ name: NameSchema.optional(), load: z.string() }), z.strictObject({ name: NameSchema.optional(), system: SystemSchema })]),
);

/** The keys a system may have, in the order the writer emits them. */
export const SYSTEM_KEYS = ['imports', 'subsystems', 'blocks', 'node_configurations', 'configurations', 'connections', 'remove', 'schedules'] as const;

/** One mount of a system, in declaration order (array form first order; object form sorted by name). */
export interface MountEntry {
  name: string | undefined;
  load?: string;
  system?: System;
}

/** The mounts of a system as one list, whatever form they were written in. */
export function systemMounts(system: System): MountEntry[] {
  const subs = system.subsystems;
  if (subs === undefined) return [];
  if (Array.isArray(subs)) {
    return subs.map((m) => ('load' in m ? { name: m.name, load: m.load } : { name: m.name, system: m.system }));
  }
  return Object.keys(subs)
    .sort(compareBytes)
    .map((name) => {
      const m = subs[name] as Mount;
      return 'load' in m && typeof m.load === 'string' ? { name, load: m.load } : { name, system: m as System };
    });
}

/**
 * A system with its mounts in one canonical form (the array form: unnamed
 * mounts in order, then named ones in byte order, inline systems likewise),
 * so that the same system written in either form compares equal.
 */
export function normalizeSystem(system: System): System {
  if (system.subsystems === undefined) return system;
  const mounts = systemMounts(system);
  const norm = (m: MountEntry): ArrayMount => {
    const base = m.name === undefined ? {} : { name: m.name };
    return m.load !== undefined ? { ...base, load: m.load } : { ...base, system: normalizeSystem(m.system as System) };
  };
  return {
    ...system,
    subsystems: [
      ...mounts.filter((m) => m.name === undefined),
      ...mounts.filter((m) => m.name !== undefined).sort((a, b) => compareBytes(a.name as string, b.name as string)),
    ].map(norm),
  };
}
