// Schedules a user can finish, by real gestures: a new system with a
// mounted robot_basic whose trig is removed cannot be scheduled over its
// level; the reason shows where the user acts (under "Compute from
// dataflow", then at the blocks to list), the blocks are listed in the
// schedule panel, the plugin's options typed there, and each refusal shows
// at its field.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

const NO_TRIG = "schedule of 'trig': subsystem 'robot_basic' has no ubx/trig at its top level; list the blocks to schedule in 'blocks'";

test('a schedule over a subsystem without its trig: the reason at the button, the blocks listed in the panel, options and plugin refused at their fields', async ({
  page,
}) => {
  const editor = new EditorPage(page);
  await editor.open();
  await page.getByTestId('new-system').click();
  await editor.dropSystem('robot/robot_basic.usc', 360, 40);
  await expect(editor.group('robot_basic')).toBeVisible();
  await editor.block('robot_basic/trig').click();
  await page.keyboard.press('Delete');
  await expect(editor.removedBlock('robot_basic/trig')).toBeVisible();
  await editor.dropBlock('ubx/trig', 40, 40);
  await expect(editor.inspector).toHaveAttribute('data-block', 'trig');
  const panel = editor.inspector.getByTestId('schedule');
  await expect(panel).toHaveAttribute('data-mode', 'hand');

  // By hand: the dataflow order over the level cannot be computed; the reason is under the button, with the way on.
  await panel.getByTestId('chain-compute').click();
  await expect(panel.locator('[data-testid="schedule-problem"][data-at="compute"]')).toContainText(NO_TRIG);
  await expect(panel.getByTestId('chain-entry')).toHaveCount(0);
  await panel.getByTestId('schedule-list-blocks').click();
  await expect(panel).toHaveAttribute('data-mode', 'computed');
  await expect(panel.getByTestId('schedule-blocks-default')).toHaveText('none listed yet');
  await expect(panel.locator('[data-testid="schedule-problem"][data-at="blocks"]')).toContainText(NO_TRIG);

  // The blocks listed one by one: the first one written makes the schedules entry.
  await panel.getByTestId('chain-add-block').selectOption('robot_basic/robot_drv');
  await panel.getByTestId('chain-add').click();
  await expect(panel.getByTestId('schedule-block')).toHaveText([/robot_basic\/robot_drv/]);
  await expect(panel.getByTestId('schedule-problem')).toHaveCount(0);
  await panel.getByTestId('chain-add-block').selectOption('robot_basic/kin');
  await panel.getByTestId('chain-add').click();
  await expect(panel.getByTestId('schedule-block')).toHaveText([/robot_basic\/robot_drv/, /robot_basic\/kin/]);
  // The feedback loop drv -> kin -> drv is broken at the first name in byte order, with compose()'s warning in the panel.
  await expect(panel.getByTestId('chain-entry')).toHaveText([/robot_basic\/kin/, /robot_basic\/robot_drv/]);
  await expect(panel.getByTestId('schedule-warning')).toContainText("schedule of 'trig': cycle: ignoring edge 'robot_basic/robot_drv' -> 'robot_basic/kin'");

  // Options: a list is no table of named values, refused at the field, which keeps the text; a table is written.
  const options = panel.getByTestId('schedule-options');
  await options.fill('{ 1, 2 }');
  await options.press('Enter');
  await expect(panel.locator('[data-testid="schedule-problem"][data-at="options"]')).toHaveText('expected a table of named values, e.g. { chain = 0 }');
  await expect(options).toHaveValue('{ 1, 2 }');
  await options.fill('{ note = "arm" }');
  await options.press('Enter');
  await expect(panel.getByTestId('schedule-problem')).toHaveCount(0);
  await expect(options).toHaveValue('{"note":"arm"}');
  // A plugin the editor cannot run: compose()'s refusal at the plugin field.
  const plugin = panel.getByTestId('schedule-plugin');
  await plugin.fill('mine');
  await plugin.press('Enter');
  await expect(panel.locator('[data-testid="schedule-problem"][data-at="plugin"]')).toContainText("schedule plugin 'mine' not found");
  await plugin.fill('dataflow');
  await plugin.press('Enter');
  await expect(panel.getByTestId('schedule-problem')).toHaveCount(0);

  const dir = mkdtempSync(path.join(tmpdir(), 'usc-schedule-'));
  const file = path.join(dir, 'untitled.usc');
  await editor.exportTo('export-usc', file);
  expect(readFileSync(file, 'utf8')).toContain(
    '{ trig = "trig", plugin = "dataflow", blocks = { "robot_basic/robot_drv", "robot_basic/kin" }, options = { note = "arm" } }',
  );

  // A block taken off the list, undone; back to a chain written here (the entry goes), undone.
  await panel.getByLabel('do not schedule robot_basic/robot_drv').click();
  await expect(panel.getByTestId('schedule-block')).toHaveText([/robot_basic\/kin/]);
  await page.getByTestId('undo').click();
  await expect(panel.getByTestId('schedule-block')).toHaveText([/robot_basic\/robot_drv/, /robot_basic\/kin/]);
  await panel.getByTestId('schedule-hand').check();
  await expect(panel).toHaveAttribute('data-mode', 'hand');
  await expect(panel.getByTestId('chain-entry')).toHaveCount(0);
  await page.getByTestId('undo').click();
  await expect(panel).toHaveAttribute('data-mode', 'computed');
  await expect(panel.getByTestId('chain-entry')).toHaveText([/robot_basic\/kin/, /robot_basic\/robot_drv/]);
});

test('a schedule refused when picked shows its reason in the panel and changes nothing', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await editor.block('basic/trig').click();
  const panel = editor.inspector.getByTestId('schedule');
  await expect(panel.getByTestId('chain-entry')).toHaveText([/basic\/robot_drv/, /basic\/kin/]);
  // Written in the root, a schedule of basic/trig counts basic/trig as the node of its subsystem: it would step itself.
  await panel.getByTestId('schedule-dataflow').check();
  await expect(panel.locator('[data-testid="schedule-problem"][data-at="blocks"]')).toHaveText(
    "chain0 of 'basic/trig' would step 'basic/trig' itself: a trigger cannot step itself",
  );
  await expect(page.getByTestId('undo')).toBeDisabled();
  // Listing its own blocks is a schedule it can have.
  await panel.getByTestId('chain-add-block').selectOption('basic/robot_drv');
  await panel.getByTestId('chain-add').click();
  await expect(panel.getByTestId('schedule-problem')).toHaveCount(0);
  await expect(panel.getByTestId('chain-entry')).toHaveText([/basic\/robot_drv/]);
});
