// The block catalog: the runtime's (examples/catalog.json) and, opened by
// the user, a catalog of their own blocks merged over it.
import { CatalogSchema, type Catalog } from '@usc/shared-schema';

/** A catalog from JSON text, or the reason it is none. */
export function parseCatalog(text: string): { catalog: Catalog } | { problem: string } {
  try {
    const parsed = CatalogSchema.safeParse(JSON.parse(text));
    return parsed.success ? { catalog: parsed.data } : { problem: `not a block catalog: ${parsed.error.issues[0]?.message ?? ''}` };
  } catch (e) {
    return { problem: e instanceof Error ? e.message : String(e) };
  }
}

/** `own` over `base`: its block types and types replace those of the same name, the rest are added. */
export function mergeCatalogs(base: Catalog | undefined, own: Catalog): Catalog {
  if (base === undefined) return own;
  const ownBlocks = new Set(own.blocks.map((b) => b.type));
  const ownTypes = new Set(own.types.map((t) => t.name));
  return {
    ...base,
    blocks: [...base.blocks.filter((b) => !ownBlocks.has(b.type)), ...own.blocks],
    types: [...base.types.filter((t) => !ownTypes.has(t.name)), ...own.types],
  };
}
