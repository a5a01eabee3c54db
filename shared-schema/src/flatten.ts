// The whole pipeline of `ubx-launch -c FILES -flatten` in one call: read
// the files, compose, and with a catalog the catalog checks.
import type { Catalog } from './catalog.js';
import { check } from './check.js';
import { compose, type ComposeOptions } from './compose.js';
import { formatDiagnostic, hasErrors, type Diagnostic } from './diagnostics.js';
import type { FlatModel } from './flat.js';
import type { FileProvider } from './paths.js';
import { readModel, type ModelFiles, type ReadOptions, type ReadResult } from './usc-reader.js';

export interface FlattenOptions extends ReadOptions, ComposeOptions {
  catalog?: Catalog | undefined;
  /** Whether an input file a file config names can be read (check's `readable`; the CLI reads the disk). */
  readable?: ((path: string) => boolean) | undefined;
  /** Check the model as a subsystem-to-be (`-check composable`). */
  composable?: boolean | undefined;
}

export interface FlattenResult {
  /** Undefined when any error was found. */
  flat: FlatModel | undefined;
  /** Errors first, then warnings, each in the order found (as the runtime prints them). */
  diagnostics: Diagnostic[];
  files: ModelFiles;
}

/**
 * Reads `roots` (later files win, as `-c a.usc,b.usc`), flattens them and,
 * with options.catalog, runs the catalog checks. Never throws for bad input.
 */
export async function flattenFiles(roots: readonly string[], provider: FileProvider, options: FlattenOptions = {}): Promise<FlattenResult> {
  return flattenRead(await readModel(roots, provider, options), options);
}

/** flattenFiles after the read: composes what `read` gave (or passes its error on) and checks it. */
export function flattenRead(read: ReadResult, options: FlattenOptions = {}): FlattenResult {
  const ordered = (ds: Diagnostic[]): Diagnostic[] => [...ds.filter((d) => d.severity === 'error'), ...ds.filter((d) => d.severity !== 'error')];
  if (read.diagnostics.length > 0) return { flat: undefined, diagnostics: read.diagnostics, files: read.files };
  const composed = compose(read.roots, read.files, options);
  let diagnostics = composed.diagnostics;
  if (composed.flat !== undefined && options.catalog !== undefined) {
    diagnostics = [
      ...diagnostics,
      ...check(composed.flat, options.catalog, {
        werror: options.werror,
        composable: options.composable,
        positions: composed.positions,
        readable: options.readable,
      }),
    ];
  }
  const flat = hasErrors(diagnostics) ? undefined : composed.flat;
  return { flat, diagnostics: ordered(diagnostics), files: read.files };
}

/** The lines the runtime prints for diagnostics. */
export function diagnosticLines(ds: readonly Diagnostic[], werror = false): string[] {
  return ds.map((d) => formatDiagnostic(d, werror));
}
