// A FileProvider over the local file system, for Node (the CLI, tests):
// paths are resolved against `base` (the directory the tool runs in).
// Only regular files up to MAX_FILE_BYTES are read: a FIFO would block,
// /dev/zero would never end (the runtime's bd.load refuses them the same way).
import { accessSync, constants, readFileSync, statSync } from 'node:fs';
import { isAbsolute, join } from 'node:path';
import { MAX_FILE_BYTES, NOT_REGULAR, TOO_LARGE } from '../limits.js';
import type { FileProvider } from '../paths.js';

export function nodeFiles(base: string = process.cwd()): FileProvider {
  return {
    read(path: string): string | undefined {
      const full = isAbsolute(path) ? path : join(base, path);
      let stat;
      try {
        stat = statSync(full);
      } catch {
        return undefined;
      }
      // A directory is no candidate (bd.load looks on); other kinds are refused.
      if (stat.isDirectory()) return undefined;
      if (!stat.isFile()) throw new Error(NOT_REGULAR);
      if (stat.size > MAX_FILE_BYTES) throw new Error(TOO_LARGE);
      try {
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
