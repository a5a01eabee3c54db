// The canvas's nodes as boxes in canvas coordinates, for the overview a
// large system is drawn as when zoomed out (components/Canvas/Overview.tsx):
// where each box is, what it shows (selected, overridden, inherited), where
// its edges attach, and which box a click at a point hits. No React.
import { portRowY, type BlockNodeData, type CanvasNode } from './layout';

export interface Box {
  id: string;
  kind: 'block' | 'subsystem' | 'end';
  x: number;
  y: number;
  width: number;
  height: number;
  selected: boolean;
  overridden: boolean;
  inherited: boolean;
  /** Where its edges attach, relative to the box: by handle id. */
  handles: Map<string, number>;
}

/** The nodes' boxes on the canvas (children are placed relative to their parent), parents first. */
export function boxesOf(nodes: readonly CanvasNode[]): Box[] {
  const at = new Map<string, { x: number; y: number }>();
  const out: Box[] = [];
  for (const n of nodes) {
    const p = n.parentId === undefined ? undefined : at.get(n.parentId);
    const x = (p?.x ?? 0) + n.position.x;
    const y = (p?.y ?? 0) + n.position.y;
    at.set(n.id, { x, y });
    const handles = new Map<string, number>();
    if (n.type === 'block') {
      const d = n.data as BlockNodeData;
      d.inputs.forEach((port, i) => handles.set(`in:${port.name}`, portRowY(i)));
      d.outputs.forEach((port, i) => handles.set(`out:${port.name}`, portRowY(i)));
    }
    out.push({
      id: n.id,
      kind: n.type ?? 'block',
      x,
      y,
      width: n.width ?? 0,
      height: n.height ?? 0,
      selected: n.selected === true,
      overridden: n.type === 'block' && (n.data as BlockNodeData).overridden === true,
      inherited: n.type === 'block' && (n.data as BlockNodeData).from !== '',
      handles,
    });
  }
  return out;
}

/** The box at canvas point (x, y): the innermost (a block before the subsystem around it). */
export function hitTest(boxes: readonly Box[], x: number, y: number): Box | undefined {
  for (let i = boxes.length - 1; i >= 0; i--) {
    const b = boxes[i] as Box;
    if (x >= b.x && x <= b.x + b.width && y >= b.y && y <= b.y + b.height) return b;
  }
  return undefined;
}
