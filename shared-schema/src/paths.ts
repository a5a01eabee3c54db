// File paths as bd.load resolves them (composition.md section 3), without
// node:path so that the same code runs in the browser.

/**
 * Reads a file the model names; undefined when it does not exist.
 * Synchronous by design. It may throw an Error whose message says why an
 * existing file cannot be read (`not a regular file`, too large): the
 * reader reports it at the file.
 */
export interface FileProvider {
  read(path: string): string | undefined;
}

/** Collapses `.` and `x/..` segments and repeated slashes; keeps leading `..` of relative paths (rule book section 1; `./` is ``). */
export function normalizePath(path: string): string {
  const abs = path.startsWith('/');
  const out: string[] = [];
  for (const seg of path.split('/')) {
    if (seg === '' || seg === '.') continue;
    if (seg === '..' && out.length > 0 && out[out.length - 1] !== '..') out.pop();
    else if (seg === '..' && abs) continue;
    else out.push(seg);
  }
  const s = out.join('/');
  return abs ? `/${s}` : s;
}

/** The directory of a file path ("" for a file in the current directory). */
export function dirName(path: string): string {
  const i = path.lastIndexOf('/');
  return i === -1 ? '' : i === 0 ? '/' : path.slice(0, i);
}

export function joinPath(dir: string, path: string): string {
  if (path.startsWith('/') || dir === '') return normalizePath(path);
  return normalizePath(`${dir}/${path}`);
}

/** The paths `bd.load(path)` in `fromFile` tries, in order: relative to the directory of `fromFile`, then along `searchPath` (UBX_USC_PATH entries). */
export function loadCandidates(path: string, fromFile: string, searchPath: readonly string[] = []): string[] {
  const candidates = [joinPath(dirName(fromFile), path)];
  if (!path.startsWith('/')) for (const dir of searchPath) if (dir !== '') candidates.push(joinPath(dir, path));
  return candidates;
}

/**
 * Where `bd.load(path)` in `fromFile` finds its file: the first of
 * loadCandidates that exists. Returns the resolved path and text, or
 * undefined when none exists.
 */
export function resolveLoad(
  path: string,
  fromFile: string,
  provider: FileProvider,
  searchPath: readonly string[] = [],
): { path: string; text: string } | undefined {
  for (const c of loadCandidates(path, fromFile, searchPath)) {
    const text = provider.read(c);
    if (text !== undefined) return { path: c, text };
  }
  return undefined;
}

/** A FileProvider over an in-memory map of path to text (the editor's document, tests). */
export function memoryFiles(files: Readonly<Record<string, string>>): FileProvider {
  return { read: (p) => files[normalizePath(p)] };
}
