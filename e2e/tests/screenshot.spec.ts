// docs/editor.png: the editor with a composition example opened and a block
// selected. Runs only when asked (EDITOR_SCREENSHOT=1 npm test -w @usc/e2e
// -- screenshot), so the normal run does not rewrite the documentation.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

const docs = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../docs');

test('screenshot of a composition example for docs/editor.png', async ({ page }) => {
  test.skip(process.env.EDITOR_SCREENSHOT !== '1', 'set EDITOR_SCREENSHOT=1 to rewrite docs/editor.png');
  await page.setViewportSize({ width: 1400, height: 850 });
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.groups).toHaveCount(6);
  await editor.block('left/b/rnd').click();
  await expect(editor.configRow('min_max_config')).toBeVisible();
  await page.mouse.move(0, 0);
  await page.screenshot({ path: path.join(docs, 'editor.png') });
});
