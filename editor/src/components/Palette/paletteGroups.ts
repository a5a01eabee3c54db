// The palette's block types: the catalog's, grouped by module (sorted),
// filtered by what the user searches for (in the type, module or doc).
import { compareBytes, type Catalog, type CatalogBlock } from '@usc/shared-schema';

export function paletteGroups(catalog: Catalog | undefined, query: string): [string, CatalogBlock[]][] {
  const q = query.trim().toLowerCase();
  const hit = (b: CatalogBlock): boolean => q === '' || [b.type, b.module ?? '', b.doc ?? ''].some((s) => s.toLowerCase().includes(q));
  const groups = new Map<string, CatalogBlock[]>();
  for (const b of catalog?.blocks ?? []) {
    if (!hit(b)) continue;
    const m = b.module ?? '';
    groups.set(m, [...(groups.get(m) ?? []), b]);
  }
  return [...groups.entries()].sort(([a], [b]) => compareBytes(a, b)).map(([m, bs]) => [m, [...bs].sort((x, y) => compareBytes(x.type, y.type))]);
}

/** The example files a palette offers to mount: systems, not deploy-time files (they hold active blocks) nor the catalog. */
export function mountableExamples(names: readonly string[]): string[] {
  return names.filter((n) => n.endsWith('.usc') && !n.endsWith('deploy.usc'));
}
