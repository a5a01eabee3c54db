// A FileProvider over the local file system, for Node (the CLI, tests):
// paths are resolved against `base` (the directory the tool runs in).
import { readFileSync, statSync } from 'node:fs';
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
