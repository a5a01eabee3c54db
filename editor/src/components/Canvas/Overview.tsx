// The canvas zoomed out over a large system: below FAR_ZOOM no label can be
// read, and thousands of DOM nodes would be repainted on every frame of a
// pan, so the nodes and edges are drawn as boxes and lines on one <canvas>
// instead (React Flow draws none of them then), redrawn for each viewport
// (boxes of one look as one path; the minimap's boxes drawn once per graph);
// a small second canvas stands in for the minimap. A click on a box
// selects its block or subsystem (the canvas hit-tests it: overviewBoxes.ts).
import { useStore } from '@xyflow/react';
import { useEffect, useMemo, useRef } from 'react';
import type { CanvasEdge } from '../../canvas/layout';
import type { Box } from '../../canvas/overviewBoxes';

/** Below this zoom a system of more than OVERVIEW_NODES nodes is drawn as an overview. */
export const FAR_ZOOM = 0.3;
export const OVERVIEW_NODES = 300;

type View = { x: number; y: number; zoom: number; width: number; height: number };

/** A box's look: its fill, its outline, the outline's width in screen pixels. */
function styleOf(b: Box): { fill: string; stroke: string; width: number } {
  if (b.kind === 'subsystem') return { fill: 'rgba(237, 233, 254, 0.35)', stroke: b.selected ? '#2563eb' : '#7c3aed', width: b.selected ? 3 : 1.5 };
  if (b.kind === 'end') return { fill: '#fefce8', stroke: '#ca8a04', width: 1.5 };
  return { fill: b.inherited ? '#f8fafc' : '#ffffff', stroke: b.selected ? '#2563eb' : b.overridden ? '#b45309' : '#6b7280', width: b.selected ? 3 : 1.5 };
}

/**
 * Draws the boxes and edges in view; answers how many nodes it drew. Boxes of one look are one path, filled and
 * outlined once (thousands of separate fills and strokes are what made a frame slow), in the order of their first
 * box: subsystems, drawn first, stay below the blocks in them.
 */
function draw(
  ctx: CanvasRenderingContext2D,
  boxes: readonly Box[],
  lines: readonly (readonly [number, number, number, number])[],
  view: View,
  scale: number,
): number {
  ctx.setTransform(scale, 0, 0, scale, 0, 0);
  ctx.clearRect(0, 0, view.width, view.height);
  ctx.setTransform(scale * view.zoom, 0, 0, scale * view.zoom, scale * view.x, scale * view.y);
  const left = -view.x / view.zoom;
  const top = -view.y / view.zoom;
  const right = left + view.width / view.zoom;
  const bottom = top + view.height / view.zoom;
  const line = 1 / view.zoom;
  let drawn = 0;
  const groups = new Map<string, { style: { fill: string; stroke: string; width: number }; boxes: Box[] }>();
  for (const b of boxes) {
    if (b.x > right || b.y > bottom || b.x + b.width < left || b.y + b.height < top) continue;
    drawn++;
    const style = styleOf(b);
    const key = `${b.kind === 'subsystem' ? 0 : 1}|${style.fill}|${style.stroke}|${style.width}`;
    const group = groups.get(key);
    if (group === undefined) groups.set(key, { style, boxes: [b] });
    else group.boxes.push(b);
  }
  for (const { style, boxes: these } of [...groups.entries()].sort((a, b) => (a[0] < b[0] ? -1 : 1)).map(([, g]) => g)) {
    ctx.beginPath();
    for (const b of these) ctx.rect(b.x, b.y, b.width, b.height);
    ctx.fillStyle = style.fill;
    ctx.fill();
    ctx.strokeStyle = style.stroke;
    ctx.lineWidth = style.width * line;
    ctx.stroke();
  }
  ctx.strokeStyle = '#64748b';
  ctx.lineWidth = line;
  ctx.beginPath();
  for (const [x1, y1, x2, y2] of lines) {
    if (Math.max(x1, x2) < left || Math.min(x1, x2) > right || Math.max(y1, y2) < top || Math.min(y1, y2) > bottom) continue;
    ctx.moveTo(x1, y1);
    ctx.lineTo(x2, y2);
  }
  ctx.stroke();
  return drawn;
}

/** Each edge as a line from its source handle to its target handle. */
function linesOf(boxes: readonly Box[], edges: readonly CanvasEdge[]): [number, number, number, number][] {
  const byId = new Map(boxes.map((b) => [b.id, b]));
  const out: [number, number, number, number][] = [];
  for (const e of edges) {
    const s = byId.get(e.source);
    const t = byId.get(e.target);
    if (s === undefined || t === undefined) continue;
    const sy = s.handles.get(e.sourceHandle ?? '') ?? s.height / 2;
    const ty = t.handles.get(e.targetHandle ?? '') ?? t.height / 2;
    out.push([s.x + s.width, s.y + sy, t.x, t.y + ty]);
  }
  return out;
}

const MINIMAP = { width: 160, height: 100 };

export function Overview({ boxes, edges }: { boxes: readonly Box[]; edges: readonly CanvasEdge[] }) {
  const [x, y, zoom] = useStore((s) => s.transform);
  const width = useStore((s) => s.width);
  const height = useStore((s) => s.height);
  const main = useRef<HTMLCanvasElement>(null);
  const mini = useRef<HTMLCanvasElement>(null);
  const lines = useMemo(() => linesOf(boxes, edges), [boxes, edges]);
  const extent = useMemo(() => {
    const xs = boxes.flatMap((b) => [b.x, b.x + b.width]);
    const ys = boxes.flatMap((b) => [b.y, b.y + b.height]);
    return { x: Math.min(0, ...xs), y: Math.min(0, ...ys), width: Math.max(1, ...xs) - Math.min(0, ...xs), height: Math.max(1, ...ys) - Math.min(0, ...ys) };
  }, [boxes]);
  // The minimap's boxes are drawn once per graph (into a canvas of their own); a frame copies them and draws the view.
  const miniBoxes = useMemo(() => {
    const scale = window.devicePixelRatio || 1;
    const c = document.createElement('canvas');
    c.width = MINIMAP.width * scale;
    c.height = MINIMAP.height * scale;
    const z = Math.min(MINIMAP.width / extent.width, MINIMAP.height / extent.height);
    const view = { x: -extent.x * z, y: -extent.y * z, zoom: z, width: MINIMAP.width, height: MINIMAP.height };
    const ctx = c.getContext('2d');
    if (ctx !== null) draw(ctx, boxes, [], view, scale);
    return { canvas: c, view };
  }, [boxes, extent]);
  useEffect(() => {
    const scale = window.devicePixelRatio || 1;
    const c = main.current;
    const ctx = c?.getContext('2d');
    if (c !== null && ctx != null) {
      // Set only when it changes: setting a canvas's size makes its whole bitmap anew.
      if (c.width !== Math.round(width * scale)) c.width = Math.round(width * scale);
      if (c.height !== Math.round(height * scale)) c.height = Math.round(height * scale);
      const drawn = draw(ctx, boxes, lines, { x, y, zoom, width, height }, scale);
      c.dataset.drawn = String(drawn);
    }
    const m = mini.current;
    const mctx = m?.getContext('2d');
    if (m !== null && mctx != null) {
      if (m.width !== MINIMAP.width * scale) m.width = MINIMAP.width * scale;
      if (m.height !== MINIMAP.height * scale) m.height = MINIMAP.height * scale;
      const { canvas, view } = miniBoxes;
      const z = view.zoom;
      mctx.setTransform(1, 0, 0, 1, 0, 0);
      mctx.clearRect(0, 0, m.width, m.height);
      mctx.drawImage(canvas, 0, 0);
      mctx.setTransform(scale, 0, 0, scale, 0, 0);
      mctx.strokeStyle = '#2563eb';
      mctx.lineWidth = 1.5;
      mctx.strokeRect(view.x + (-x / zoom) * z, view.y + (-y / zoom) * z, (width / zoom) * z, (height / zoom) * z);
    }
  }, [boxes, lines, x, y, zoom, width, height, miniBoxes]);
  return (
    <>
      <canvas ref={main} className="canvas-overview" data-testid="canvas-overview" data-nodes={boxes.length} style={{ width, height }} />
      <canvas ref={mini} className="canvas-overview-minimap" data-testid="overview-minimap" style={MINIMAP} />
    </>
  );
}
