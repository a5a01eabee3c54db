import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

test('the built editor opens in Chromium with its title and canvas', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await expect(page).toHaveTitle('usc editor');
  await expect(page.locator('.react-flow')).toBeVisible();
});
