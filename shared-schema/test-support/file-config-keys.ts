// The config keys a catalog marks `"file": true` (their values are input
// files, rewritten relative to the declaring file: rule book 4.9).
import { existsSync, readFileSync } from 'node:fs';

export function fileConfigKeys(catalogPath: string): Set<string> {
  if (!existsSync(catalogPath)) return new Set();
  const catalog = JSON.parse(readFileSync(catalogPath, 'utf8')) as { blocks?: { configs?: { name: string; file?: boolean }[] }[] };
  return new Set((catalog.blocks ?? []).flatMap((b) => (b.configs ?? []).filter((c) => c.file === true).map((c) => c.name)));
}
