import { describe, expect, it } from 'vitest';
import { clearSpot, dropSpot, type Box } from './dropPlacement';

describe('a drop clear of other nodes', () => {
  const box = (id: string, x: number, y: number, width = 100, height = 50): Box => ({ id, x, y, width, height });
  const size = { width: 100, height: 50 };
  /** Whether two nodes' rectangles share any area. */
  const overlap = (a: { x: number; y: number; width: number; height: number }, b: { x: number; y: number; width: number; height: number }): boolean =>
    a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
  const clearOfAll = (spot: { x: number; y: number }, boxes: Box[]): boolean => boxes.every((b) => !overlap({ ...spot, ...size }, b));

  it('keeps a free spot', () => {
    expect(clearSpot({ x: 300, y: 0 }, size, [box('block:a', 0, 0)])).toEqual({ x: 300, y: 0 });
    expect(clearSpot({ x: 10, y: 10 }, size, [])).toEqual({ x: 10, y: 10 });
  });
  it('a drop onto a node goes to the nearest side clear of it (with the gap)', () => {
    // Dropped a little right of and below a's corner: right of a is 106 away, below 56 away.
    expect(clearSpot({ x: 10, y: 10 }, size, [box('block:a', 0, 0)])).toEqual({ x: 10, y: 66 });
    // Dropped near a's right edge: right of it is nearest.
    expect(clearSpot({ x: 90, y: 20 }, size, [box('block:a', 0, 0)])).toEqual({ x: 116, y: 20 });
  });
  it('a drop onto a subsystem group goes clear of the whole group', () => {
    const nodes = [box('group:m', 0, 0, 400, 300)];
    const spot = clearSpot({ x: 350, y: 100 }, size, nodes);
    expect(spot).toEqual({ x: 416, y: 100 });
    expect(clearOfAll(spot, nodes)).toBe(true);
  });
  it('near several nodes, the nearest free spot is chosen, whichever side', () => {
    const nodes = [box('block:a', 0, 0), box('block:b', 0, 66), box('block:c', 116, 0)];
    // Above a is 76 away; right of a is c; below b is 122 away; left of a is 126 away.
    const spot = clearSpot({ x: 10, y: 10 }, size, nodes);
    expect(spot).toEqual({ x: 10, y: -66 });
    expect(clearOfAll(spot, nodes)).toBe(true);
    // Walled in on three sides: the spot found fits the gap between nodes when it is nearest.
    const walls = [box('block:l', 0, 0, 100, 300), box('block:r', 232, 0, 100, 300), box('block:t', 0, -200, 332, 100)];
    expect(clearSpot({ x: 100, y: 50 }, size, walls)).toEqual({ x: 116, y: 50 });
  });
  it('no spot it gives overlaps, and the same drop gives the same spot', () => {
    const nodes = [box('block:a', 0, 0), box('group:g', 130, -20, 300, 200), box('block:b', 0, 80, 170, 94), box('end:0', 60, 200, 130, 44)];
    for (let x = -50; x <= 450; x += 37) {
      for (let y = -60; y <= 260; y += 29) {
        const spot = clearSpot({ x, y }, size, nodes);
        expect(clearOfAll(spot, nodes)).toBe(true);
        expect(clearSpot({ x, y }, size, [...nodes].reverse())).toEqual(spot);
      }
    }
  });
  it('a node just added is placed by its own box (a group by the size the layout gave it) among the others', () => {
    // The group dropped at (20, 20) goes below a (its 400 x 300 size from the layout); a elsewhere leaves the drop point free.
    expect(dropSpot([box('block:a', 0, 0), box('group:p', 0, 0, 400, 300)], 'group:p', { x: 20, y: 20 })).toEqual({ x: 20, y: 66 });
    expect(dropSpot([box('block:a', 500, 500), box('group:p', 0, 0, 400, 300)], 'group:p', { x: 20, y: 20 })).toEqual({ x: 20, y: 20 });
    expect(dropSpot([box('block:a', 0, 0)], 'block:none', { x: 5, y: 5 })).toEqual({ x: 5, y: 5 });
  });
});
