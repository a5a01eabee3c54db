// Multi-selection by real gestures on examples/flat/pid: a Shift+drag box
// around trig and y0 (one column on the left) selects both, Delete deletes
// both as one command and one Undo brings both back; Ctrl+click adds a
// block and takes it out again; Escape and Ctrl+A; the inspector's "N
// selected" and its Delete; a refused selection deletes nothing; a drag of
// a multi-selection moves every node of it, as one undo step.
import { expect, test, type Locator } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

const PID = 'flat/pid/system.usc';

async function openPid(editor: EditorPage): Promise<void> {
  await editor.open();
  await editor.openExample(PID);
  await expect(editor.block('trig')).toBeVisible();
  // trig and y0 are near the left edge, where a selection box would pan the view (React Flow's autopan).
  await editor.pan(150, 0);
}

async function topLeft(l: Locator): Promise<{ x: number; y: number }> {
  const b = await l.boundingBox();
  if (b === null) throw new Error('not drawn');
  return { x: Math.round(b.x), y: Math.round(b.y) };
}

test('a Shift+drag box selects two blocks; Delete deletes both as one step; one Undo brings both back', async ({ page }) => {
  const editor = new EditorPage(page);
  await openPid(editor);
  await editor.boxSelect(['trig', 'y0']);
  await expect(editor.block('trig')).toHaveClass(/\bselected\b/);
  await expect(editor.block('y0')).toHaveClass(/\bselected\b/);
  await expect(editor.block('plant')).not.toHaveClass(/\bselected\b/);
  // The box holds the two blocks; React Flow takes their connections along.
  await expect(page.getByTestId('inspector-selection')).toContainText('selected');
  await expect(page.getByTestId('inspector-selection-parts')).toContainText('2 blocks');

  await page.keyboard.press('Delete');
  await expect(editor.block('trig')).toHaveCount(0);
  await expect(editor.block('y0')).toHaveCount(0);
  await expect(editor.block('plant')).toBeVisible();
  await expect(page.getByTestId('refusal')).toHaveCount(0);

  await page.getByTestId('undo').click();
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.block('y0')).toBeVisible();
  await expect(page.getByTestId('undo')).toBeDisabled();
});

test('Ctrl+click adds a block and takes it out; the inspector shows "N selected" and deletes them; Escape and Ctrl+A', async ({ page }) => {
  const editor = new EditorPage(page);
  await openPid(editor);
  await editor.block('plant').click();
  await expect(editor.inspector).toHaveAttribute('data-block', 'plant');
  await editor.ctrlClick('actuator');
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await expect(editor.block('plant')).toHaveClass(/\bselected\b/);
  await expect(editor.block('actuator')).toHaveClass(/\bselected\b/);
  await editor.ctrlClick('setpoint');
  await expect(page.getByTestId('inspector-selection')).toHaveText('3 selected');
  await editor.ctrlClick('setpoint');
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await expect(editor.block('setpoint')).not.toHaveClass(/\bselected\b/);

  await page.keyboard.press('Escape');
  await expect(page.getByTestId('inspector-selection')).toHaveCount(0);
  await expect(page.locator('.block-node.selected')).toHaveCount(0);

  await page.keyboard.press('Control+a');
  await expect(page.locator('.block-node.selected')).toHaveCount(await editor.blocks.count());
  await page.keyboard.press('Escape');

  // The single-element inspector again, with one selected; the summary's Delete deletes all of a selection.
  await editor.block('plant').click();
  await expect(editor.inspector).toHaveAttribute('data-block', 'plant');
  await editor.ctrlClick('actuator');
  await page.getByTestId('delete-selection').click();
  await expect(editor.block('plant')).toHaveCount(0);
  await expect(editor.block('actuator')).toHaveCount(0);
  await expect(editor.block('controller')).toBeVisible();
});

test('a selection with an element that cannot be deleted is refused whole: the refusal shows, nothing goes', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.group('left/a')).toBeVisible();
  await editor.block('rnd').click();
  // A subsystem mounted by a subsystem is not the root's to unmount.
  const label = editor.group('left/a').locator('.group-label').first();
  const box = await label.boundingBox();
  if (box === null) throw new Error('no label of left/a');
  await label.click({ modifiers: ['Control'], position: { x: box.width - 6, y: box.height / 2 } });
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await page.keyboard.press('Delete');
  await expect(page.getByTestId('refusal-reason')).toHaveText("'left/a' is not a subsystem mounted by this system");
  await expect(editor.block('rnd')).toBeVisible();
  await expect(editor.group('left/a')).toBeVisible();
  await expect(page.getByTestId('undo')).toBeDisabled();
});

test('dragging a multi-selection moves its nodes together, as one undo step', async ({ page }) => {
  const editor = new EditorPage(page);
  await openPid(editor);
  const trig0 = await topLeft(editor.block('trig'));
  const y00 = await topLeft(editor.block('y0'));
  const plant0 = await topLeft(editor.block('plant'));
  await editor.block('trig').click();
  await editor.ctrlClick('y0');
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await editor.dragBlock('trig', 120, 60);
  const trig1 = await topLeft(editor.block('trig'));
  const y01 = await topLeft(editor.block('y0'));
  expect(trig1.x - trig0.x).toBeGreaterThan(60);
  expect(trig1.y - trig0.y).toBeGreaterThan(30);
  // Moved by the same amount (React Flow moves a selection as one).
  expect(y01.x - y00.x).toBe(trig1.x - trig0.x);
  expect(y01.y - y00.y).toBe(trig1.y - trig0.y);
  expect(await topLeft(editor.block('plant'))).toEqual(plant0);
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');

  await page.getByTestId('undo').click();
  await expect.poll(() => topLeft(editor.block('trig'))).toEqual(trig0);
  expect(await topLeft(editor.block('y0'))).toEqual(y00);
  await expect(page.getByTestId('undo')).toBeDisabled();

  // The box React Flow draws around a selection made by a box drags it too.
  await editor.boxSelect(['trig', 'y0']);
  const rect = page.locator('.react-flow__nodesselection-rect');
  await expect(rect).toBeVisible();
  const r = await rect.boundingBox();
  if (r === null) throw new Error('no selection box');
  await page.mouse.move(r.x + r.width / 2, r.y + r.height / 2);
  await page.mouse.down();
  await page.mouse.move(r.x + r.width / 2 + 100, r.y + r.height / 2 + 40, { steps: 10 });
  await page.mouse.up();
  const trig2 = await topLeft(editor.block('trig'));
  expect(trig2.x - trig0.x).toBeGreaterThan(50);
  expect(await topLeft(editor.block('y0'))).toEqual({ x: y00.x + trig2.x - trig0.x, y: y00.y + trig2.y - trig0.y });
  await page.getByTestId('undo').click();
  await expect.poll(() => topLeft(editor.block('trig'))).toEqual(trig0);
  await expect(page.getByTestId('undo')).toBeDisabled();
});
