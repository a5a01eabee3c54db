// Configs that name an input file (catalog `file: true`, the kinematics'
// model): a relative value is resolved against the folder of the file that
// set the winning value, as the loader reached that file, so a subsystem
// carries its models with it (rule book section 4.9). The flat model holds
// the resolved path; the runtime's blockdiagram.file_configs does the same.
import { findBlockType, type Catalog } from './catalog.js';
import type { FlatModel } from './flat.js';
import { normalizePath } from './paths.js';
import type { ConfigMap, System } from './system.js';

/** Whether `v` is a path to resolve: a non-empty string, not absolute, not a node configuration `&name` (taken as written). */
function isRelative(v: unknown): v is string {
  return typeof v === 'string' && v !== '' && !v.startsWith('/') && !v.startsWith('&');
}

/** Value `v` as written in `file`: the file's folder as the loader reached it (a relative path stays relative) joined with `v`, normalized. */
export function joinFileValue(file: string, v: string): string {
  return normalizePath(file.slice(0, file.lastIndexOf('/') + 1) + v);
}

/** The names of the file configs of block type `type` (empty: none). */
export function fileConfigNames(catalog: Catalog, type: string | undefined): string[] {
  const proto = type === undefined ? undefined : findBlockType(catalog, type);
  return (proto?.configs ?? []).filter((c) => c.file === true && c.count_config === undefined).map((c) => c.name);
}

function resolveConfig(config: ConfigMap, keys: readonly string[], fileOf: (key: string) => string | undefined): ConfigMap {
  let out: Record<string, ConfigMap[string]> | undefined;
  for (const k of keys) {
    const v = config[k];
    const file = isRelative(v) ? fileOf(k) : undefined;
    if (file === undefined || !isRelative(v)) continue;
    out ??= { ...config };
    out[k] = joinFileValue(file, v);
  }
  return out ?? config;
}

/** An input file a root names relatively: its value (relative to the root's folder wherever the root is put) and where the served tree holds it. */
export interface RootInputFile {
  path: string;
  served: string;
}

/**
 * The input files the root system itself names by a relative path (its own
 * configurations' values of file configs): what must lie beside an
 * exported copy of the root, at `path` from its folder, for it to run there
 * (the subsystems' own files are found beside them). `rootPath`: the root's
 * path in the served tree. Sorted by path, each once.
 */
export function rootInputFiles(root: System, rootPath: string, flat: FlatModel, catalog: Catalog): RootInputFile[] {
  const types = new Map(flat.blocks.map((b) => [b.name, b.type]));
  const out = new Map<string, RootInputFile>();
  for (const c of root.configurations ?? []) {
    for (const k of fileConfigNames(catalog, types.get(c.name))) {
      const v = c.config[k];
      if (isRelative(v)) out.set(normalizePath(v), { path: normalizePath(v), served: joinFileValue(rootPath, v) });
    }
  }
  return [...out.values()].sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : 0));
}

/** Where values were written: the file of the entry whose value of `key` won, of a connection's declaration. */
export interface ValueFiles {
  configuration(block: string, key: string): string | undefined;
  connection(src: string | null, tgt: string | null): string | undefined;
}

/** `flat` with every file config's relative value resolved against the file that set it. */
export function resolveFileConfigs(flat: FlatModel, catalog: Catalog, files: ValueFiles): FlatModel {
  const types = new Map(flat.blocks.map((b) => [b.name, b.type]));
  const configurations = flat.configurations.map((c) => {
    const keys = fileConfigNames(catalog, types.get(c.name));
    if (keys.length === 0) return c;
    const config = resolveConfig(c.config, keys, (k) => files.configuration(c.name, k));
    return config === c.config ? c : { ...c, config };
  });
  const connections = flat.connections.map((k) => {
    const keys = fileConfigNames(catalog, k.type);
    if (keys.length === 0) return k;
    const config = resolveConfig(k.config, keys, () => files.connection(k.src, k.tgt));
    return config === k.config ? k : { ...k, config };
  });
  return { ...flat, configurations, connections };
}
