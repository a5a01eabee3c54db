// The sandbox's `utils` is the runtime's runtime/lua/utils.lua, copied into
// usc-utils.lua.ts by scripts/gen-usc-utils.mjs: the copy must be current.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { USC_UTILS } from './usc-utils.lua.js';

const here = dirname(fileURLToPath(import.meta.url));

describe('usc-utils.lua.ts', () => {
  it('is runtime/lua/utils.lua as it is now (else: npm run gen:utils -w @usc/shared-schema)', async () => {
    const lua = readFileSync(join(here, '..', '..', 'runtime', 'lua', 'utils.lua'), 'utf8');
    expect(USC_UTILS).toBe(lua);
    // and the generator writes exactly the committed module
    const { uscUtilsModule } = await import('../scripts/gen-usc-utils.mjs');
    expect(readFileSync(join(here, 'usc-utils.lua.ts'), 'utf8')).toBe(uscUtilsModule(lua));
  });
});
