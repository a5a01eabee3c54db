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
 * `TEXT<tab>SUBJECT` for each diagnostic a vector compares (every error in
 * the order found, then the warnings sorted by text), as the Lua harness writes
 * expected-subjects.txt; undefined when none of them names a subject.
 */
function subjectLines(shown: Diagnostic[]): string | undefined {
  const lines = shown.map((d) => ({ text: formatDiagnostic(d), subject: canonicalJson(d.subject ?? {}) }));
  if (lines.every((l) => l.subject === '{}')) return undefined;
  return lines.map((l) => `${l.text}\t${l.subject}\n`).join('');
}

/** What a harness computes for one vector: the flat bytes or every error line, the warnings and the subjects of both. */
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
  const errors = r.diagnostics.filter((d) => d.severity === 'error');
  const subjects = subjectLines([...errors, ...warnings.map((w) => byText.get(w) as Diagnostic)]);
  if (errors.length > 0 || r.flat === undefined) {
    return { output: errors.length === 0 ? '(no flat model)\n' : errors.map((e) => `${formatDiagnostic(e)}\n`).join(''), error: true, warnings, subjects };
  }
  return { output: flatToJson(r.flat), error: false, warnings, subjects };
}

/** The section numbers of the rule book (`## 4. Flattening` is 4, `### 4.5 Configurations` is 4.5, `### 2b. JSON models` is 2b). */
const ruleSections = new Set(
  [...readFileSync(join(repo, 'docs/composition-rules.md'), 'utf8').matchAll(/^#{2,3} ([0-9]+[a-z]?(?:\.[0-9]+)?)\.? /gm)].map((m) => m[1] as string),
);

const vectors = existsSync(vectorsDir)
  ? readdirSync(vectorsDir)
      .filter((n) => statSync(join(vectorsDir, n)).isDirectory())
      .sort()
  : [];

describe('conformance vectors', () => {
  it('finds the vectors', () => {
    expect(vectors.length).toBeGreaterThan(0);
  });

  it('each says what it checks and why, citing the rule book', () => {
    const problems: string[] = [];
    for (const name of vectors) {
      const about = join(vectorsDir, name, 'about.md');
      if (!existsSync(about)) {
        problems.push(`${name}: no about.md`);
        continue;
      }
      const cited = [...readFileSync(about, 'utf8').matchAll(/§([0-9]+[a-z]?(?:\.[0-9]+)?)/g)].map((m) => m[1] as string);
      if (cited.length === 0) problems.push(`${name}: about.md cites no section (§N)`);
      for (const c of cited) if (!ruleSections.has(c)) problems.push(`${name}: about.md cites §${c}, which docs/composition-rules.md does not have`);
    }
    expect(problems).toEqual([]);
  });

  for (const name of vectors) {
    it(name, async () => {
      const dir = join(vectorsDir, name);
      const r = await runVector(dir);
      const expectedJson = join(dir, 'expected.json');
      const expectedError = join(dir, 'expected-error.txt');
      // exactly one of the two: a vector with neither (or both) fails, never passes on nothing
      expect([existsSync(expectedJson), existsSync(expectedError)].filter(Boolean), `${name}: expected.json or expected-error.txt`).toHaveLength(1);
      expect(r.error, r.output).toBe(existsSync(expectedError));
      expect(r.output).toBe(readFileSync(r.error ? expectedError : expectedJson, 'utf8'));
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
