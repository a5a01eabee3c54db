// The README's picture: the editor with the robot example opened and a
// block selected. Every run takes it (into test-results/, so a normal run
// does not rewrite the documentation); EDITOR_SCREENSHOT=1 npm test -w
// @usc/e2e -- screenshot writes it to docs/editor.png.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

const here = path.dirname(fileURLToPath(import.meta.url));
const target = process.env.EDITOR_SCREENSHOT === '1' ? path.resolve(here, '../../docs/editor.png') : path.resolve(here, '../test-results/editor.png');

test('screenshot of the robot example for docs/editor.png', async ({ page }) => {
  await page.setViewportSize({ width: 1400, height: 850 });
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await expect(page.getByTestId('layout-running')).toHaveCount(0);
  await editor.block('basic/kin').click();
  await expect(editor.configRow('model')).toBeVisible();
  await page.mouse.move(0, 0);
  await page.screenshot({ path: target });
});
