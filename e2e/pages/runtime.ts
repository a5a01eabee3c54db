// The built runtime for e2e tests: ubx-launch on a file the editor
// exported (its modules from the build tree, bd.load finding the examples
// along UBX_USC_PATH), and compose() of the same file in Node to compare.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { CatalogSchema, flatToJson, flattenFiles, formatDiagnostic } from '@usc/shared-schema';
import { nodeFiles } from '@usc/shared-schema/node';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const examplesDir = path.join(repo, 'examples');
const build = process.env.UBX_BUILD ?? path.join(repo, 'build');
export const ubxLaunch = path.join(build, 'bin/ubx-launch');
export const hasRuntime = existsSync(ubxLaunch);

/** Is this a CI run (CI set, and not "false" or "0"), where a skipped test counts as a failure? */
const underCi = (): boolean => !['', 'false', '0', undefined].includes(process.env.CI);

/**
 * Called first in a test that runs the runtime: without a built ubx-launch
 * the test is skipped with the reason, and under CI it fails instead, so
 * the runtime's half of the e2e tests never vanishes silently there.
 */
export function requireRuntime(): void {
  if (hasRuntime) return;
  const reason = `needs ${ubxLaunch} (make build)`;
  if (underCi()) throw new Error(`${reason}: under CI a skipped test is a failure`);
  test.skip(true, reason);
}

export interface Run {
  status: number | null;
  stdout: string;
  stderr: string;
}

const runtimeEnv = (): NodeJS.ProcessEnv => ({ ...process.env, UBX_MODULES: path.join(build, 'lib/ubx/modules'), UBX_USC_PATH: examplesDir });

/**
 * Runs a program to its end without blocking the test's event loop (Playwright's timers and its connection to the
 * browser go on meanwhile): its output, its exit status; past `limitMs` it is killed and the run fails naming it.
 */
export function runProgram(program: string, args: readonly string[], options: { cwd?: string | undefined; limitMs: number }): Promise<Run> {
  return new Promise((resolve, reject) => {
    const child = spawn(program, args, { cwd: options.cwd, env: runtimeEnv(), stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.setEncoding('utf8').on('data', (d: string) => (stdout += d));
    child.stderr.setEncoding('utf8').on('data', (d: string) => (stderr += d));
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`${path.basename(program)} ${args.join(' ')} did not end within ${options.limitMs / 1000} s; its output so far:\n${stdout}${stderr}`));
    }, options.limitMs);
    child.on('error', (e) => {
      clearTimeout(timer);
      reject(e);
    });
    child.on('close', (status) => {
      clearTimeout(timer);
      resolve({ status, stdout, stderr });
    });
  });
}

const isolated = path.join(repo, 'runtime/tests/isolated.sh');

/**
 * Runs `ubx-launch ARGS` (at most 60 s) with the build's modules and the examples on UBX_USC_PATH, in `cwd` when given,
 * in private namespaces with a fresh /dev/shm and /dev/mqueue (runtime/tests/isolated.sh): a log ring or queue another
 * run on the machine left is not seen (nor reported on stderr), and this run leaves none.
 */
export function launch(args: readonly string[], cwd?: string): Promise<Run> {
  return runProgram('bash', [isolated, ubxLaunch, ...args], { cwd, limitMs: 60_000 });
}

/** What a run watched through a message queue gave: the first sample, one of the last, the launcher's exit status. */
export interface WatchedRun {
  first: unknown;
  last: unknown;
  status: number;
  stderr: string;
}

/**
 * Runs `ubx-launch -c FILES -t SECONDS` in `cwd` and reads the mqueue
 * `mqId` with ubx-mq meanwhile (pages/run-watching.sh), in private
 * namespaces with a fresh /dev/mqueue (runtime/tests/isolated.sh).
 */
export async function runWatching(cwd: string, files: string, seconds: number, mqId: string): Promise<WatchedRun> {
  const script = path.join(repo, 'e2e/pages/run-watching.sh');
  const r = await runProgram('bash', [isolated, 'bash', script, path.dirname(ubxLaunch), cwd, String(seconds), mqId, files], {
    limitMs: 60_000 + seconds * 1000,
  });
  const line = (key: string): string =>
    r.stdout
      .split('\n')
      .find((l) => l.startsWith(`${key} `))
      ?.slice(key.length + 1) ?? '';
  const json = (text: string): unknown => (text === '' ? undefined : JSON.parse(text));
  return { first: json(line('first')), last: json(line('last')), status: Number(line('status') || -1), stderr: r.stderr };
}

/** compose() and the catalog checks of `roots` (as ubx-launch -flatten does): the canonical bytes, or the diagnostics. */
export async function composeFiles(roots: readonly string[]): Promise<string> {
  const catalog = CatalogSchema.parse(JSON.parse(readFileSync(path.join(examplesDir, 'catalog.json'), 'utf8')));
  const r = await flattenFiles(roots, nodeFiles('/'), { catalog, searchPath: [examplesDir] });
  return r.flat !== undefined ? flatToJson(r.flat) : r.diagnostics.map((d) => formatDiagnostic(d)).join('\n');
}

/**
 * Checks an exported .usc the way a user would rely on it: `ubx-launch
 * -validate` accepts it, and `ubx-launch -flatten` gives exactly what
 * compose() gives for the same file and what the editor's "Export flat"
 * wrote (`flatFile`). Returns the flat model's text.
 */
export async function expectRunsAsComposed(file: string, flatFile: string): Promise<string> {
  const validated = await launch(['-validate', '-c', file]);
  expect(validated.stderr).toBe('');
  expect(validated.status).toBe(0);
  const flattened = await launch(['-flatten', '-c', file]);
  expect(flattened.status).toBe(0);
  expect(flattened.stdout).toBe(await composeFiles([file]));
  expect(flattened.stdout).toBe(readFileSync(flatFile, 'utf8'));
  return flattened.stdout;
}
