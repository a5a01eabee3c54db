// Reads a usc model whose files live behind an asynchronous fetch (the
// browser), with shared-schema's reader, whose file provider is synchronous
// by design: each pass reads with the files fetched so far and notes the
// paths the reader asked for but did not have; those are fetched and the read
// runs again, until a pass asks for nothing new. A bd.load computed at run
// time is found the same way as a literal one. In the browser each pass
// runs in the page's reader worker (isolatedRead.ts), given the texts
// fetched so far.
import { normalizePath, readModel, type ReadOptions, type ReadResult, type WorkerReadOptions } from '@usc/shared-schema';
import { pageReader } from './isolatedRead';

/** A file's text by its path under the served root; undefined when it does not exist. */
export type FetchText = (path: string) => Promise<string | undefined>;

/** The files a model is read from: fetched once each, kept for later reads. */
export class FetchedFiles {
  private readonly cache = new Map<string, string | undefined>();

  constructor(private readonly fetchText: FetchText) {}

  /** The text of every fetched file that exists, by normalized path. */
  texts(): Record<string, string> {
    const out: Record<string, string> = {};
    for (const [path, text] of this.cache) if (text !== undefined) out[path] = text;
    return out;
  }

  /**
   * Reads the model rooted at `roots`, fetching what it loads. Fails only
   * when fetchText rejects (a network error); a missing file is the reader's
   * `file-not-found` diagnostic.
   */
  async read(roots: readonly string[], options: WorkerReadOptions = {}): Promise<ReadResult> {
    await this.fetchAll(roots.map(normalizePath));
    const isolated = pageReader();
    for (;;) {
      if (isolated !== undefined) {
        const texts: Record<string, string | null> = {};
        for (const [path, text] of this.cache) texts[path] = text ?? null;
        const { result, asked } = await isolated.read(roots, texts, options);
        if (asked.length === 0) return result;
        await this.fetchAll(asked);
        continue;
      }
      const asked = new Set<string>();
      const provider = {
        read: (path: string): string | undefined => {
          const p = normalizePath(path);
          if (!this.cache.has(p)) asked.add(p);
          return this.cache.get(p);
        },
      };
      const result = await readModel(roots, provider, options satisfies ReadOptions);
      if (asked.size === 0) return result;
      await this.fetchAll([...asked]);
    }
  }

  private async fetchAll(paths: readonly string[]): Promise<void> {
    const fresh = paths.filter((p) => !this.cache.has(p));
    const texts = await Promise.all(fresh.map((p) => this.fetchText(p)));
    fresh.forEach((p, i) => this.cache.set(p, texts[i]));
  }
}

/** fetchText over HTTP below `base` (e.g. `/examples/`): 404 is "does not exist", other failures reject. */
export function httpFetchText(base: string, fetchImpl: typeof fetch = fetch): FetchText {
  return async (path) => {
    if (path.startsWith('/') || path.split('/').includes('..')) return undefined;
    const res = await fetchImpl(`${base}${path.split('/').map(encodeURIComponent).join('/')}`);
    if (res.status === 404) return undefined;
    if (!res.ok) throw new Error(`GET ${base}${path}: HTTP ${res.status}`);
    return res.text();
  };
}
