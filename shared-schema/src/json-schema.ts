// JSON Schema of the model, exported from the Zod schemas (one file per
// schema in shared-schema/schema/, written by scripts/write-json-schema.mjs).
import { z } from 'zod';
import { CatalogSchema } from './catalog.js';
import { FlatModelSchema } from './flat.js';
import { PluginRequestSchema, PluginResponseSchema } from './plugin.js';
import { SystemSchema } from './system.js';

const SCHEMAS = {
  'system.schema.json': { schema: SystemSchema, title: 'usc system (composition.md section 1)', io: 'input' },
  'flat.schema.json': { schema: FlatModelSchema, title: 'usc flat model (composition.md section 6)', io: 'output' },
  'catalog.schema.json': { schema: CatalogSchema, title: 'block catalog (docs/catalog.md)', io: 'input' },
  'plugin-request.schema.json': { schema: PluginRequestSchema, title: 'schedule plugin request (stdin)', io: 'input' },
  'plugin-response.schema.json': { schema: PluginResponseSchema, title: 'schedule plugin answer (stdout)', io: 'input' },
} as const;

/** Every exported JSON Schema by file name, as the text written to disk (2-space JSON, final newline). */
export function jsonSchema(): Record<string, string> {
  const out: Record<string, string> = {};
  for (const [file, { schema, title, io }] of Object.entries(SCHEMAS)) {
    const json = z.toJSONSchema(schema, { target: 'draft-2020-12', io, unrepresentable: 'any' });
    out[file] = `${JSON.stringify({ title, ...json }, null, 2)}\n`;
  }
  return out;
}
