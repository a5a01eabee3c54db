// Vitest as Stryker runs it (mutation/stryker/editor-store.config.mjs): the
// editor's own config; MUTATION_TESTS (comma-separated globs) narrows the
// tests: make test's sample runs the tests beside the sampled files
// (mutation/sample.sh).
import base from './vite.config';

const only = process.env['MUTATION_TESTS'];

export default only ? { ...base, test: { ...base.test, include: only.split(',') } } : base;
