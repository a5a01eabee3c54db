// The flat model (composition.md section 6): one system with every mount
// resolved, as `ubx-launch -flatten` prints it and compose() returns it.
import { z } from 'zod';
import { canonicalJson } from './canonical.js';
import { ConfigMapSchema, ConfigValueSchema } from './system.js';

/** The mount path of the declaring system ("" is the root). */
export const FromSchema = z.string();

export const FlatBlockSchema = z.strictObject({
  name: z.string().min(1),
  type: z.string().min(1),
  from: FromSchema,
});
export type FlatBlock = z.infer<typeof FlatBlockSchema>;

export const FlatNodeConfigurationSchema = z.strictObject({
  type: z.string().min(1),
  config: ConfigValueSchema,
  from: FromSchema,
});
export type FlatNodeConfiguration = z.infer<typeof FlatNodeConfigurationSchema>;

export const FlatConfigurationSchema = z.strictObject({
  name: z.string().min(1),
  config: ConfigMapSchema,
  /** Per config key: the mount path of the system whose value won. */
  from: z.record(z.string(), FromSchema),
});
export type FlatConfiguration = z.infer<typeof FlatConfigurationSchema>;

export const FlatConnectionSchema = z.strictObject({
  src: z.string().min(1).nullable(),
  tgt: z.string().min(1).nullable(),
  /** Absent only on a connection with an iblock end that declared none. */
  type: z.string().min(1).optional(),
  config: ConfigMapSchema,
  from: FromSchema,
});
export type FlatConnection = z.infer<typeof FlatConnectionSchema>;

export const FlatModelSchema = z.strictObject({
  version: z.literal(1),
  imports: z.array(z.string()),
  blocks: z.array(FlatBlockSchema),
  node_configurations: z.record(z.string(), FlatNodeConfigurationSchema),
  configurations: z.array(FlatConfigurationSchema),
  connections: z.array(FlatConnectionSchema),
});
export type FlatModel = z.infer<typeof FlatModelSchema>;

/** The canonical bytes of a flat model (section 6), with the final newline. */
export function flatToJson(flat: FlatModel): string {
  return `${canonicalJson(flat)}\n`;
}

/**
 * A flat model read back from canonical JSON. The canonical form writes an
 * empty array as `{}`, so empty lists come back as `{}` and are mapped to
 * `[]` here. Returns the Zod result (never throws on bad input).
 */
export function parseFlatJson(text: string): z.ZodSafeParseResult<FlatModel> {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (e) {
    return FlatModelSchema.safeParse(Symbol(String(e)));
  }
  if (raw !== null && typeof raw === 'object' && !Array.isArray(raw)) {
    const o = raw as Record<string, unknown>;
    for (const k of ['imports', 'blocks', 'configurations', 'connections']) {
      const v = o[k];
      if (v !== null && typeof v === 'object' && !Array.isArray(v) && Object.keys(v).length === 0) o[k] = [];
    }
  }
  return FlatModelSchema.safeParse(raw);
}
