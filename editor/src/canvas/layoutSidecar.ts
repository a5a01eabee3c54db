// Where the user put nodes on the canvas: kept beside the document (saved
// with it, undone with it), never in the usc, which holds no positions.
// Keys are the canvas's node ids (`block:NAME`, `group:PATH`).
export type Layout = Readonly<Record<string, { x: number; y: number }>>;

/** The layout without the nodes of `name` and everything below it (a deleted block, an unmounted subsystem). */
export function layoutWithout(layout: Layout, name: string): Layout {
  const gone = (id: string): boolean => {
    const n = id.slice(id.indexOf(':') + 1);
    return n === name || n.startsWith(`${name}/`);
  };
  return Object.fromEntries(Object.entries(layout).filter(([id]) => !gone(id)));
}
