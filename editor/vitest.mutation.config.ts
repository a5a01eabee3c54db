// Vitest as Stryker runs it (mutation/stryker/editor-store.config.mjs): the
// editor's own config without the component tests (*.test.tsx: a DOM in
// worker threads, which do not start in Stryker's sandbox; the store's
// mutants are the store tests' to kill). MUTATION_TESTS (comma-separated
// globs) narrows the tests further: make test's sample runs the tests
// beside the sampled files (mutation/sample.sh).
import type { ViteUserConfig } from 'vitest/config';
import base from './vite.config';

const only = process.env['MUTATION_TESTS'];

const config: ViteUserConfig = { ...base, test: { ...base.test, include: only ? only.split(',') : ['src/**/*.test.ts', '*.test.ts'] } };
export default config;
