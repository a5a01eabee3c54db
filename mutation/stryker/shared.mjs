// Stryker options common to both TypeScript areas. mutation/run.sh runs
// Stryker from the repository's root, so that its sandbox (a copy of the
// tree) keeps the packages' relative paths (tsconfig.base.json, the
// runtime's Lua code the differential tests run, examples/).
// Static mutants (module-level code) are ignored: each would re-run every
// test, and a module's top level is what its first import checks.
export function strykerConfig(area, { vitestConfig, mutate }) {
  // make test's sample writes elsewhere and starts afresh (sample.sh).
  const out = `${process.env.MUTATION_STRYKER_OUT ?? 'build-mut/stryker'}/${area}`;
  return {
    testRunner: 'vitest',
    plugins: ['@stryker-mutator/vitest-runner'],
    vitest: { configFile: vitestConfig, related: true },
    // Not copied into the sandbox: build folders and what no unit test
    // reads (of the runtime, the tests run only its Lua code).
    ignorePatterns: [
      '/build',
      '/build-*',
      '/e2e',
      '/bench',
      '/coverage',
      '/mutation',
      '/runtime/*',
      '!/runtime/lua',
      '!/runtime/lua/**',
      '!/runtime/CMakeLists.txt',
      '**/dist',
      '**/.stryker-tmp',
    ],
    coverageAnalysis: 'perTest',
    mutate,
    ignoreStatic: true,
    // The machine has 2 cores shared by several engineers.
    concurrency: Number(process.env.MUTATION_CONCURRENCY ?? 1),
    timeoutMS: 30000,
    timeoutFactor: 2.5,
    // The first run of every test, with per-test coverage, on a loaded machine.
    dryRunTimeoutMinutes: 40,
    // Results are kept between runs: a run in slices (--mutate) or after a
    // change tests only the mutants whose code or tests changed.
    incremental: process.env.MUTATION_INCREMENTAL !== '0',
    incrementalFile: `${out}.incremental.json`,
    tempDirName: `${out}.tmp`,
    cleanTempDir: 'always',
    reporters: ['json', 'html', 'progress'],
    jsonReporter: { fileName: `${out}.json` },
    htmlReporter: { fileName: `${out}.html` },
    thresholds: { high: 90, low: 85, break: null },
  };
}
