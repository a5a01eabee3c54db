import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { flatToJson, parseFlatJson } from './flat.js';

const vectors = join(dirname(fileURLToPath(import.meta.url)), '../vectors');

describe('flat model', () => {
  it('reads every expected.json of the vectors and writes the same bytes', () => {
    let n = 0;
    for (const name of readdirSync(vectors)) {
      const file = join(vectors, name, 'expected.json');
      if (!existsSync(file)) continue;
      const text = readFileSync(file, 'utf8');
      const r = parseFlatJson(text);
      expect(r.success, `${name}: ${r.error?.message}`).toBe(true);
      expect(flatToJson(r.data!)).toBe(text);
      n++;
    }
    expect(n).toBeGreaterThan(10);
  });

  it('refuses what is not a flat model', () => {
    expect(parseFlatJson('{').success).toBe(false);
    expect(parseFlatJson('{"version":2}').success).toBe(false);
  });
});
