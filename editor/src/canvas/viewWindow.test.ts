import { describe, expect, it } from 'vitest';
import type { CanvasNode } from './layout';
import { boxesOf } from './overviewBoxes';
import { outsideHidden, viewWindow } from './viewWindow';

const block = (id: string, x: number, y: number, parentId?: string): CanvasNode =>
  ({
    id,
    type: 'block',
    position: { x, y },
    width: 100,
    height: 50,
    ...(parentId === undefined ? {} : { parentId }),
    data: { inputs: [], outputs: [], from: '' },
  }) as unknown as CanvasNode;

describe('viewWindow and outsideHidden', () => {
  it('is the view in canvas coordinates with a view of room on each side', () => {
    // Zoom 2, the canvas point (100, 50) at the pane's top left, a 400 x 200 pane: the view is 200 x 100 canvas units.
    expect(viewWindow({ x: -200, y: -100, zoom: 2 }, { width: 400, height: 200 })).toEqual({ x: -100, y: -50, width: 600, height: 300 });
    expect(viewWindow({ x: -10, y: -20, zoom: 1 }, { width: 400, height: 200 }, 0)).toEqual({ x: 10, y: 20, width: 400, height: 200 });
  });
  it('hides the nodes outside the window, by their place on the canvas (a child relative to its parent), and keeps the others as they are', () => {
    const group = { ...block('group:g', 1000, 0), type: 'subsystem', width: 400, height: 400 } as CanvasNode;
    const nodes = [
      block('block:a', 0, 0),
      block('block:far', 5000, 5000),
      group,
      block('block:g/in', 10, 10, 'group:g'),
      block('block:g/out', 300, 300, 'group:g'),
    ];
    const boxes = new Map(boxesOf(nodes).map((b) => [b.id, b]));
    const shown = outsideHidden(nodes, boxes, { x: 0, y: 0, width: 1100, height: 200 });
    expect(shown.filter((n) => n.hidden !== true).map((n) => n.id)).toEqual(['block:a', 'group:g', 'block:g/in']);
    expect(shown[0]).toBe(nodes[0]);
    expect(shown.find((n) => n.id === 'block:g/out')?.hidden).toBe(true);
  });
});
