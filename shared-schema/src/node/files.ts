// A FileProvider over the local file system, for Node (the CLI, tests):
// paths are resolved against `base` (the directory the tool runs in).
import { accessSync, constants, readFileSync, statSync } from 'node:fs';
import { isAbsolute, join } from 'node:path';
import type { FileProvider } from '../paths.js';

export function nodeFiles(base: string = process.cwd()): FileProvider {
  return {
    read(path: string): string | undefined {
      const full = isAbsolute(path) ? path : join(base, path);
      try {
        if (!statSync(full).isFile()) return undefined;
        return readFileSync(full, 'utf8');
      } catch {
        return undefined;
      }
    },
  };
}

/** Whether the file at `path` (resolved against `base`) is a regular file that can be read: what the runtime's -validate asks of an input file (check's `readable`). */
export function nodeReadable(base: string = process.cwd()): (path: string) => boolean {
  return (path) => {
    const full = isAbsolute(path) ? path : join(base, path);
    try {
      if (!statSync(full).isFile()) return false;
      accessSync(full, constants.R_OK);
      return true;
    } catch {
      return false;
    }
  };
}
