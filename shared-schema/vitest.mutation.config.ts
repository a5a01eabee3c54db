// Vitest as Stryker runs it (mutation/stryker/shared-schema.config.mjs):
// the package's own config without the tests that cannot judge a mutant of
// src/ or cannot do it in reasonable time:
// - the fuzz run: random inputs for a fixed time (neither repeatable nor quick);
// - the CLI and the Node reader's worker: they run the built dist/, which
//   a mutant of src/ does not change;
// - mutants.test.ts: the differential run over generated models (minutes
//   per run; the vectors and runtime.test.ts compare with the runtime too).
// MUTATION_TESTS (comma-separated globs) narrows the tests further: make
// test's sample runs the tests beside the sampled files (mutation/sample.sh).
import { configDefaults, defineConfig, mergeConfig } from 'vitest/config';
import base from './vitest.config';

const config = mergeConfig(
  base,
  defineConfig({
    test: {
      exclude: [...configDefaults.exclude, 'src/**/*.fuzz.test.ts', 'src/cli.test.ts', 'src/node/**/*.test.ts', 'src/mutants.test.ts'],
    },
  }),
);
// Set, not merged: mergeConfig would add the globs to the package's own.
const only = process.env['MUTATION_TESTS'];
if (only) config.test = { ...config.test, include: only.split(',') };

export default config;
