// Placing dropped nodes clear of others, by real drops on examples/flat/pid:
// a block dropped onto an existing block and a subsystem (pipeline, whose
// size is known only once its file is read) dropped onto the blocks both go
// to a free spot near the drop, so no two root-level nodes overlap; a node
// dragged onto another stays exactly where it is put.
import { expect, test, type Locator } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

type Box = { id: string; x: number; y: number; width: number; height: number };

const overlaps = (a: Omit<Box, 'id'>, b: Omit<Box, 'id'>): boolean =>
  a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

/** The pairs of root-level nodes whose boxes overlap (none, when every drop was placed clear). */
function overlapping(boxes: readonly Box[]): string[] {
  return boxes.flatMap((a, i) =>
    boxes
      .slice(i + 1)
      .filter((b) => overlaps(a, b))
      .map((b) => `${a.id} over ${b.id}`),
  );
}

/** Where a node is drawn, relative to the canvas (the drop helpers' coordinates). */
async function onCanvas(editor: EditorPage, node: Locator): Promise<{ x: number; y: number; width: number; height: number }> {
  const canvas = await editor.page.getByTestId('canvas').boundingBox();
  const box = await node.boundingBox();
  if (canvas === null || box === null) throw new Error('not drawn');
  return { x: box.x - canvas.x, y: box.y - canvas.y, width: box.width, height: box.height };
}

test('a block dropped onto a block and a subsystem dropped onto the blocks are placed clear of every root-level node', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('flat/pid/system.usc');
  await expect(editor.block('controller')).toBeVisible();
  await editor.steadyView();
  expect(overlapping(await editor.rootNodeBoxes())).toEqual([]);

  // A block dropped onto the controller.
  const controller = await onCanvas(editor, editor.block('controller'));
  await page.getByTestId('palette-search').fill('ramp');
  await editor.dropBlock('ubx/ramp_double', controller.x + 10, controller.y + 10);
  await page.getByTestId('palette-search').fill('');
  await expect(editor.block('ramp_double')).toBeVisible();
  const boxes = await editor.rootNodeBoxes();
  expect(boxes.map((b) => b.id)).toContain('block:ramp_double');
  expect(overlapping(boxes)).toEqual([]);

  // A subsystem dropped onto the blocks (between the controller and the actuator): its group goes clear of them all.
  // Measured again, framed: the new block's problems (a required config, a block no trigger steps) opened the
  // problems panel, which took the bottom of the canvas, where the controller was.
  await editor.fitView();
  await editor.steadyView();
  const [ctl, actuator] = [await onCanvas(editor, editor.block('controller')), await onCanvas(editor, editor.block('actuator'))];
  await editor.dropSystem('composition/pipeline.usc', (ctl.x + actuator.x) / 2, (ctl.y + actuator.y) / 2 + 10);
  await expect(editor.group('pipeline')).toBeVisible();
  await expect(editor.block('pipeline/sine')).toBeVisible();
  await editor.fitView();
  const all = await editor.rootNodeBoxes();
  expect(all.map((b) => b.id)).toEqual(expect.arrayContaining(['group:pipeline', 'block:ramp_double', 'block:controller', 'block:actuator', 'block:plant']));
  expect(overlapping(all)).toEqual([]);

  // A drag is not a drop from the palette: the block goes exactly where it is put, over the plant. (React Flow starts a
  // drag once the pointer has moved past its threshold, from there: a first small move starts it.) Framed, the nodes lie
  // at the canvas's edges, where a drag pans the view: one step zoomed out, they do not.
  await page.getByRole('button', { name: 'Zoom Out' }).click();
  await editor.steadyView();
  const ramp = await editor.block('ramp_double').boundingBox();
  const plant = await editor.block('plant').boundingBox();
  if (ramp === null || plant === null) throw new Error('not drawn');
  const from = { x: ramp.x + ramp.width / 2, y: ramp.y + 6 };
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 3, from.y);
  await page.mouse.move(from.x + 3 + plant.x - ramp.x, from.y + plant.y - ramp.y, { steps: 10 });
  await page.mouse.up();
  await editor.steadyView();
  // Read again: a drag near the edge pans the view (both move with it).
  const moved = await editor.block('ramp_double').boundingBox();
  const under = await editor.block('plant').boundingBox();
  if (moved === null || under === null) throw new Error('not drawn');
  expect(Math.abs(moved.x - under.x)).toBeLessThan(3);
  expect(Math.abs(moved.y - under.y)).toBeLessThan(3);
  expect(overlaps(moved, under)).toBe(true);
});
