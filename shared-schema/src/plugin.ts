// The schedule plugin protocol (composition.md section 5): what a
// third-party plugin receives on stdin and must answer on stdout.
import { z } from 'zod';
import { FlatModelSchema } from './flat.js';
import { ScheduleSchema } from './system.js';

/** One trigger chain entry: `{ b = "#name", num_steps = 1 }`. */
export const ChainEntrySchema = z.strictObject({
  b: z.string().regex(/^#.+/, 'expected "#" and a block name'),
  num_steps: z.number().optional(),
  every: z.number().optional(),
});
export type ChainEntry = z.infer<typeof ChainEntrySchema>;

/** The request (rule book section 5): the schedules entry with fqns, and its level. */
export const ScheduleRequestSchema = ScheduleSchema.extend({ from: z.string() });
export type ScheduleRequest = z.infer<typeof ScheduleRequestSchema>;

export const PluginRequestSchema = z.strictObject({
  system: FlatModelSchema,
  request: ScheduleRequestSchema,
});
export type PluginRequest = z.infer<typeof PluginRequestSchema>;

/** The answer: chains by name (`chain0`, `chain1`, ...). */
export const PluginResponseSchema = z.record(z.string().regex(/^chain[0-9]+$/), z.array(ChainEntrySchema));
export type PluginResponse = z.infer<typeof PluginResponseSchema>;

/**
 * A schedule plugin as compose() accepts it (the runtime runs third-party
 * plugins itself; the editor injects a function instead). It returns the
 * response object, or throws; compose() checks the answer with
 * PluginResponseSchema and reports anything else as an error naming it.
 */
export type SchedulePlugin = (input: PluginRequest) => unknown;

/**
 * Thrown by a plugin function for a failure the runtime words itself (an
 * executable's exit status, time-out, invalid JSON): compose() reports
 * `schedule plugin 'NAME' ` followed by this message, as it is.
 */
export class SchedulePluginError extends Error {
  override name = 'SchedulePluginError';
}
