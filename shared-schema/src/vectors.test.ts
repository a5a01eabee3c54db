// Every conformance vector of shared-schema/vectors (rule book section 11),
// run with the vector directory as the working directory.
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { canonicalJson } from './canonical.js';
import { CatalogSchema, type Catalog } from './catalog.js';
import { formatDiagnostic, type Diagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles, nodeReadable } from './node/files.js';

const here = dirname(fileURLToPath(import.meta.url));
const vectorsDir = resolve(here, '../vectors');
const repo = resolve(here, '../..');

const catalogs = new Map<string, Catalog>();
function catalogAt(path: string): Catalog | undefined {
  if (!existsSync(path)) return undefined;
  let c = catalogs.get(path);
  if (c === undefined) catalogs.set(path, (c = CatalogSchema.parse(JSON.parse(readFileSync(path, 'utf8')))));
  return c;
}

/**
 * `TEXT<tab>SUBJECT` for each diagnostic a vector compares (the first
 * error, then the warnings sorted by text), as the Lua harness writes
 * expected-subjects.txt; undefined when none of them names a subject.
 */
function subjectLines(shown: Diagnostic[]): string | undefined {
  const lines = shown.map((d) => ({ text: formatDiagnostic(d), subject: canonicalJson(d.subject ?? {}) }));
  if (lines.every((l) => l.subject === '{}')) return undefined;
  return lines.map((l) => `${l.text}\t${l.subject}\n`).join('');
}

/** What a harness computes for one vector: the flat bytes or the first error line, the warnings and the subjects of both. */
export async function runVector(dir: string): Promise<{ output: string; error: boolean; warnings: string[]; subjects: string | undefined }> {
  const read = (f: string): string | undefined => (existsSync(join(dir, f)) ? readFileSync(join(dir, f), 'utf8') : undefined);
  const args = (read('args') ?? 'system.usc').trim().split(',');
  const catalogFile = read('catalog')?.trim();
  const catalog =
    catalogFile !== undefined
      ? catalogAt(resolve(dir, catalogFile))
      : (catalogAt(join(repo, 'examples/catalog.json')) ?? catalogAt(join(repo, 'runtime/lua/tests/fixtures/catalog.json')));
  // flags: ubx-launch's -werror and -check composable
  const flags = (read('flags') ?? '').split('\n')[0]!.split(/\s+/);
  const composable = flags.some((f, i) => flags[i - 1] === '-check' && f.split(',').includes('composable'));
  const r = await flattenFiles(args, nodeFiles(dir), { catalog, readable: nodeReadable(dir), werror: flags.includes('-werror'), composable });
  const warned = r.diagnostics.filter((d) => d.severity === 'warning');
  const byText = new Map(warned.map((d) => [formatDiagnostic(d), d]));
  const warnings = warned.map((d) => formatDiagnostic(d)).sort();
  const firstError = r.diagnostics.find((d) => d.severity === 'error');
  const subjects = subjectLines([...(firstError === undefined ? [] : [firstError]), ...warnings.map((w) => byText.get(w) as Diagnostic)]);
  if (firstError !== undefined || r.flat === undefined) {
    return { output: firstError === undefined ? '(no flat model)' : formatDiagnostic(firstError), error: true, warnings, subjects };
  }
  return { output: flatToJson(r.flat), error: false, warnings, subjects };
}

const vectors = existsSync(vectorsDir)
  ? readdirSync(vectorsDir)
      .filter((n) => statSync(join(vectorsDir, n)).isDirectory())
      .sort()
  : [];

describe('conformance vectors', () => {
  it('finds the vectors', () => {
    expect(vectors.length).toBeGreaterThan(0);
  });

  for (const name of vectors) {
    it(name, async () => {
      const dir = join(vectorsDir, name);
      const r = await runVector(dir);
      const expectedJson = join(dir, 'expected.json');
      if (existsSync(expectedJson)) {
        expect(r.output).toBe(readFileSync(expectedJson, 'utf8'));
      } else {
        const expected = readFileSync(join(dir, 'expected-error.txt'), 'utf8').split('\n')[0];
        expect(r.output).toBe(expected);
      }
      const warningsFile = join(dir, 'expected-warnings.txt');
      const expectedWarnings = existsSync(warningsFile)
        ? readFileSync(warningsFile, 'utf8')
            .split('\n')
            .filter((l) => l !== '')
            .sort()
        : [];
      expect(r.warnings).toEqual(expectedWarnings);
      const subjectsFile = join(dir, 'expected-subjects.txt');
      expect(r.subjects).toBe(existsSync(subjectsFile) ? readFileSync(subjectsFile, 'utf8') : undefined);
    });
  }
});
