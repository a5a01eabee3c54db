// compose() against the runtime's own flattener on every vector and every
// example: `build/bin/ubx-launch -c FILES -flatten` when it is built, else
// the same Lua code through `luajit runtime/lua/usc-flatten.lua` (what
// ubx-launch runs), else skipped with a message saying so.
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from './catalog.js';
import { formatDiagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenFiles } from './flatten.js';
import { nodeFiles } from './node/files.js';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const launcher = process.env['UBX_LAUNCH'] ?? join(repo, 'build/bin/ubx-launch');
const flattenLua = join(repo, 'runtime/lua/usc-flatten.lua');
const catalogPath = join(repo, 'examples/catalog.json');
const hasLuajit = spawnSync('luajit', ['-v']).status === 0;

type Runner = { name: string; run: (cwd: string, files: string[]) => { ok: boolean; out: string } };

function runner(): Runner | undefined {
  if (existsSync(launcher)) {
    return {
      name: launcher,
      run: (cwd, files) => {
        const r = spawnSync(launcher, ['-c', files.join(','), '-flatten'], { cwd, encoding: 'utf8', env: { ...process.env, UBX_USC_PATH: '' } });
        return { ok: r.status === 0, out: r.status === 0 ? r.stdout : (r.stderr.split('\n')[0] ?? '') };
      },
    };
  }
  if (hasLuajit && existsSync(flattenLua) && existsSync(catalogPath)) {
    return {
      name: 'luajit runtime/lua/usc-flatten.lua',
      run: (cwd, files) => {
        const r = spawnSync('luajit', [flattenLua, '--catalog', catalogPath, files.join(',')], { cwd, encoding: 'utf8' });
        return { ok: r.status === 0, out: r.status === 0 ? r.stdout : (r.stderr.split('\n')[0] ?? '') };
      },
    };
  }
  return undefined;
}

const rt = runner();
const catalog = existsSync(catalogPath) ? CatalogSchema.parse(JSON.parse(readFileSync(catalogPath, 'utf8'))) : undefined;

async function ours(cwd: string, files: string[]): Promise<{ ok: boolean; out: string }> {
  const r = await flattenFiles(files, nodeFiles(cwd), { catalog });
  const first = r.diagnostics.find((d) => d.severity === 'error');
  if (first !== undefined || r.flat === undefined) return { ok: false, out: first === undefined ? '' : formatDiagnostic(first) };
  return { ok: true, out: flatToJson(r.flat) };
}

/** Every case: the vectors (their args) and the usc files under examples/ (alone, and systems with their deploy.usc). */
function cases(): { name: string; cwd: string; files: string[] }[] {
  const out: { name: string; cwd: string; files: string[] }[] = [];
  const vdir = join(repo, 'shared-schema/vectors');
  if (existsSync(vdir)) {
    for (const n of readdirSync(vdir).sort()) {
      const dir = join(vdir, n);
      if (!statSync(dir).isDirectory()) continue;
      const args = existsSync(join(dir, 'args')) ? readFileSync(join(dir, 'args'), 'utf8').trim() : 'system.usc';
      out.push({ name: `vector ${n}`, cwd: dir, files: args.split(',') });
    }
  }
  const walk = (d: string): string[] =>
    readdirSync(d)
      .sort()
      .flatMap((n) => (statSync(join(d, n)).isDirectory() ? walk(join(d, n)) : n.endsWith('.usc') || n.endsWith('.json') ? [join(d, n)] : []));
  const ex = join(repo, 'examples');
  if (existsSync(ex)) {
    for (const f of walk(ex)) {
      if (f === catalogPath) continue;
      const rel = relative(repo, f);
      out.push({ name: `example ${rel}`, cwd: repo, files: [rel] });
      const deploy = join(dirname(f), 'deploy.usc');
      if (!f.endsWith('deploy.usc') && existsSync(deploy)) {
        out.push({ name: `example ${rel} + deploy.usc`, cwd: repo, files: [rel, relative(repo, deploy)] });
      }
    }
  }
  return out;
}

describe('compose() against the runtime flattener', () => {
  if (rt === undefined) {
    it.skip('needs build/bin/ubx-launch (or luajit and runtime/lua/usc-flatten.lua): not found, comparison skipped', () => {});
    return;
  }
  console.log(`comparing compose() with ${rt.name}`);
  for (const c of cases()) {
    it(c.name, async () => {
      const theirs = rt.run(c.cwd, c.files);
      const mine = await ours(c.cwd, c.files);
      expect(mine).toEqual(theirs);
    });
  }
});
