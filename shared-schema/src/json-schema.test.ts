import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { jsonSchema } from './json-schema.js';

const dir = join(dirname(fileURLToPath(import.meta.url)), '..', 'schema');

describe('JSON Schema files', () => {
  it('are fresh (npm run schema -w @usc/shared-schema writes them)', () => {
    for (const [file, text] of Object.entries(jsonSchema())) {
      expect(readFileSync(join(dir, file), 'utf8'), file).toBe(text);
    }
  });

  it('refuse unknown keys in a system', () => {
    const system = JSON.parse(jsonSchema()['system.schema.json']!);
    expect(system.additionalProperties).toBe(false);
    expect(Object.keys(system.properties)).toContain('schedules');
  });
});
