import path from 'node:path';
import { fileURLToPath } from 'node:url';
import react from '@vitejs/plugin-react';
import { defineConfig } from 'vitest/config';
import { examplesPlugin } from './examples-plugin.ts';

const here = path.dirname(fileURLToPath(import.meta.url));

export default defineConfig({
  plugins: [react(), examplesPlugin(path.resolve(here, '../examples'))],
  server: { port: 5173, strictPort: true, host: '127.0.0.1' },
  preview: { port: 5173, strictPort: true, host: '127.0.0.1' },
  // One bundle: React Flow, Zod and the Lua VM's glue (wasmoon-lua5.1, with lodash) are most of it (about 260 kB gzip).
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 900 },
  // root: this folder, also when Vitest is started from elsewhere (Stryker
  // runs from the repository root: mutation/stryker/).
  test: { root: here, include: ['src/**/*.test.ts', 'src/**/*.test.tsx', '*.test.ts'] },
});
