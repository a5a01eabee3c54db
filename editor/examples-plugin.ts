// Serves the repository's examples/ folder under /examples/ (dev server and
// preview) and copies it into the bundle, so the editor can open the systems
// people start from. /examples/index.json lists every .usc and .json file.
import { promises as fs } from 'node:fs';
import path from 'node:path';
import type { Plugin } from 'vite';

const EXAMPLE_FILE = /\.(usc|json)$/;

export async function listExamples(root: string): Promise<string[]> {
  const found: string[] = [];
  async function walk(dir: string): Promise<void> {
    let entries;
    try {
      entries = await fs.readdir(dir, { withFileTypes: true });
    } catch {
      return;
    }
    for (const entry of entries) {
      const full = path.join(dir, entry.name);
      if (entry.isDirectory()) await walk(full);
      else if (EXAMPLE_FILE.test(entry.name) && entry.name !== 'index.json') {
        found.push(path.relative(root, full).split(path.sep).join('/'));
      }
    }
  }
  await walk(root);
  return found.sort();
}

export function examplesPlugin(examplesDir: string): Plugin {
  const serve = async (url: string): Promise<{ body: string; type: string } | undefined> => {
    const rel = decodeURIComponent(url.replace(/^\/examples\//, '').split('?')[0] ?? '');
    if (rel === 'index.json') {
      return { body: JSON.stringify(await listExamples(examplesDir)), type: 'application/json' };
    }
    const full = path.resolve(examplesDir, rel);
    if (!full.startsWith(path.resolve(examplesDir) + path.sep) || !EXAMPLE_FILE.test(full)) return undefined;
    try {
      const body = await fs.readFile(full, 'utf8');
      return { body, type: full.endsWith('.json') ? 'application/json' : 'text/plain' };
    } catch {
      return undefined;
    }
  };
  const middleware = (
    req: { url?: string },
    res: { setHeader(k: string, v: string): void; end(b: string): void; statusCode: number },
    next: () => void,
  ): void => {
    if (!req.url?.startsWith('/examples/')) return next();
    void serve(req.url).then((found) => {
      // A missing example is a 404, not the page's SPA fallback: the editor's
      // reader takes a 404 as "file does not exist" (bd.load's file-not-found).
      res.statusCode = found ? 200 : 404;
      res.setHeader('Content-Type', found ? found.type : 'text/plain');
      res.end(found ? found.body : `no example file ${req.url}\n`);
    });
  };
  return {
    name: 'usc-examples',
    configureServer(server) {
      server.middlewares.use(middleware);
    },
    configurePreviewServer(server) {
      server.middlewares.use(middleware);
    },
    async generateBundle() {
      const files = await listExamples(examplesDir);
      this.emitFile({ type: 'asset', fileName: 'examples/index.json', source: JSON.stringify(files) });
      for (const file of files) {
        this.emitFile({ type: 'asset', fileName: `examples/${file}`, source: await fs.readFile(path.join(examplesDir, file), 'utf8') });
      }
    },
  };
}
