// A memo of the editor's compositions (composeDocument with a cache): a
// composition depends only on the root's path, search path and content (the
// text the usc writer makes of it, or the file as read), the loaded files
// and the catalog. A document's loaded files are read once and never changed
// (a mount makes a new set), and a catalog is replaced, never changed, so
// both are keys by identity. Undo and redo go back to roots composed before,
// and a command previewed again while a connection is dragged is the same
// document: each is composed once. The last `size` documents are kept.
import type { Catalog } from '../catalog.js';
import type { ModelFiles } from '../usc-reader.js';

const NO_CATALOG = {};

export class ComposeCache<T> {
  private readonly byFiles = new WeakMap<ModelFiles, WeakMap<object, Map<string, T>>>();
  private readonly order: { files: ModelFiles; catalog: object; key: string }[] = [];

  constructor(private readonly size = 8) {}

  /** The value made for (files, catalog, key) before, else `make()`'s, kept. */
  get(files: ModelFiles, catalog: Catalog | undefined, key: string, make: () => T): T {
    const cat = catalog ?? NO_CATALOG;
    let byCatalog = this.byFiles.get(files);
    if (byCatalog === undefined) this.byFiles.set(files, (byCatalog = new WeakMap()));
    let byKey = byCatalog.get(cat);
    if (byKey === undefined) byCatalog.set(cat, (byKey = new Map()));
    const had = byKey.get(key);
    if (had !== undefined) return had;
    const made = make();
    byKey.set(key, made);
    this.order.push({ files, catalog: cat, key });
    while (this.order.length > this.size) {
      const old = this.order.shift();
      if (old !== undefined) this.byFiles.get(old.files)?.get(old.catalog)?.delete(old.key);
    }
    return made;
  }
}
