// Writes shared-schema/schema/*.json from the built package (npm run schema).
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { jsonSchema } from '../dist/json-schema.js';

const dir = join(dirname(fileURLToPath(import.meta.url)), '..', 'schema');
mkdirSync(dir, { recursive: true });
for (const [file, text] of Object.entries(jsonSchema())) writeFileSync(join(dir, file), text);
