// The schedule plugin protocol (composition.md section 5): what a
// third-party plugin receives on stdin and must answer on stdout.
import { z } from 'zod';
import { FlatModelSchema } from './flat.js';
import { ScheduleSchema } from './system.js';

/** One trigger chain entry: `{ b = "#name", num_steps = 1 }`. */
export const ChainEntrySchema = z.strictObject({
  b: z.string().regex(/^#.+/, 'expected "#" and a block name'),
  num_steps: z.number().int(),
  every: z.number().int().optional(),
});
export type ChainEntry = z.infer<typeof ChainEntrySchema>;

export const PluginRequestSchema = z.strictObject({
  system: FlatModelSchema,
  request: ScheduleSchema,
});
export type PluginRequest = z.infer<typeof PluginRequestSchema>;

export const PluginResponseSchema = z.strictObject({
  chain0: z.array(ChainEntrySchema),
});
export type PluginResponse = z.infer<typeof PluginResponseSchema>;

/**
 * A schedule plugin as compose() accepts it (the runtime runs third-party
 * plugins itself; the editor injects a function instead). It returns the
 * response object, or throws; compose() checks the answer with
 * PluginResponseSchema and reports anything else as an error naming it.
 */
export type SchedulePlugin = (input: PluginRequest) => unknown;
