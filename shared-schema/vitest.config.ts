import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    // This folder, also when Vitest is started from elsewhere (Stryker runs
    // from the repository root: mutation/stryker/).
    root: fileURLToPath(new URL('.', import.meta.url)),
    include: ['src/**/*.test.ts', 'test-support/**/*.test.ts'],
    // The reader starts a WebAssembly Lua VM per read and the differential
    // tests run the runtime's flattener: generous on a loaded 2-core machine.
    testTimeout: 30_000,
    // The Node reader's worker thread runs the built dist/.
    globalSetup: ['test-support/build-dist.ts'],
  },
});
