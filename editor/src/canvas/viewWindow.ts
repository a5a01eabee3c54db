// What React Flow is given of a large system beyond the overview: the nodes
// in and around the view. React Flow counts a node it has not measured yet
// as visible, so the first time a system of thousands of nodes is zoomed in
// past the overview it would mount and measure every one of them (minutes
// on a loaded machine). Nodes outside the window are passed hidden; the
// window follows the view at the end of each pan or zoom. No React.
import type { Box } from './overviewBoxes';
import type { CanvasNode } from './layout';

export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** The view of a pane of `size` at viewport `vp` in canvas coordinates, with `margin` views' room on each side. */
export function viewWindow(vp: { x: number; y: number; zoom: number }, size: { width: number; height: number }, margin = 1): Rect {
  const width = size.width / vp.zoom;
  const height = size.height / vp.zoom;
  return { x: -vp.x / vp.zoom - margin * width, y: -vp.y / vp.zoom - margin * height, width: width * (1 + 2 * margin), height: height * (1 + 2 * margin) };
}

/** Whether a box and a rectangle overlap (touching counts). */
function overlaps(b: Rect, r: Rect): boolean {
  return b.x <= r.x + r.width && b.x + b.width >= r.x && b.y <= r.y + r.height && b.y + b.height >= r.y;
}

/** `nodes` with every node whose box (by id, from boxesOf) lies outside `window` hidden; the nodes inside as they are. */
export function outsideHidden(nodes: readonly CanvasNode[], boxes: ReadonlyMap<string, Box>, window: Rect): CanvasNode[] {
  return nodes.map((n) => {
    const b = boxes.get(n.id);
    return b === undefined || overlaps(b, window) ? n : { ...n, hidden: true };
  });
}
