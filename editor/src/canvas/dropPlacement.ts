// Where a node dropped from the palette goes: the free spot nearest to the
// drop point, clear of every root-level node by a gap. Plain boxes in, a
// point out (no React Flow types): the canvas hands its nodes over as boxes
// (gestures.rootBoxes), and the store asks once the command has composed.

/** A node's rectangle in canvas coordinates (its top-left corner and size). */
export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** A root-level node of the canvas as a rectangle, by its node id. */
export interface Box extends Rect {
  id: string;
}

/** The gap kept between a dropped node and the ones it would cover. */
const DROP_GAP = 16;
/** Rounding slack: a spot computed flush with a node's gap is free. */
const EPS = 1e-6;

/**
 * Where a node of `size` dropped at `at` (its top-left corner) goes so that
 * it covers no root-level node (nor comes within DROP_GAP of one): `at` when
 * it is free, else the free spot nearest to it. The nearest free spot lies
 * on the edge of a node's rectangle grown by the gap, so it is found among
 * the spots whose x is `at.x` or flush left or right of a node and whose y
 * is `at.y` or flush above or below one; of those free, the nearest (ties:
 * the upper, then the left one). Deterministic, pure.
 */
export function clearSpot(at: { x: number; y: number }, size: { width: number; height: number }, rects: readonly Rect[]): { x: number; y: number } {
  const covers = (x: number, y: number): boolean =>
    rects.some(
      (r) =>
        x < r.x + r.width + DROP_GAP - EPS &&
        r.x < x + size.width + DROP_GAP - EPS &&
        y < r.y + r.height + DROP_GAP - EPS &&
        r.y < y + size.height + DROP_GAP - EPS,
    );
  if (!covers(at.x, at.y)) return { ...at };
  const xs = [at.x, ...rects.flatMap((r) => [r.x - DROP_GAP - size.width, r.x + r.width + DROP_GAP])];
  const ys = [at.y, ...rects.flatMap((r) => [r.y - DROP_GAP - size.height, r.y + r.height + DROP_GAP])];
  let best: { x: number; y: number; d: number } | undefined;
  for (const y of ys) {
    for (const x of xs) {
      const d = (x - at.x) ** 2 + (y - at.y) ** 2;
      if (best !== undefined && (d > best.d || (d === best.d && (y > best.y || (y === best.y && x >= best.x))))) continue;
      if (!covers(x, y)) best = { x, y, d };
    }
  }
  // Right of the rightmost node is always free, so there is a best.
  return best === undefined ? { ...at } : { x: best.x, y: best.y };
}

/**
 * Where the node `id` just added (a block, or a subsystem whose size the
 * layout gave it once its file was composed) goes when dropped at `at`:
 * the free spot nearest to `at` among the other root-level nodes (`boxes`:
 * where the canvas draws them, the added one among them). `at` when the
 * boxes do not hold the node.
 */
export function dropSpot(boxes: readonly Box[], id: string, at: { x: number; y: number }): { x: number; y: number } {
  const node = boxes.find((b) => b.id === id);
  if (node === undefined) return { ...at };
  return clearSpot(
    at,
    { width: node.width, height: node.height },
    boxes.filter((b) => b.id !== id),
  );
}
