// Declared config constraints at the inspector's field, before anything is
// exported: a value that breaks its own constraint is refused with the
// reason init would give (the field keeps the text, the document does not
// change), and a value another edit made wrong is flagged at its own field.
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

test('robot_basic: init_jntpos of two values on three joints refused, an upper limit below it flags init_jntpos', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_basic.usc');
  await expect(editor.block('robot_drv')).toBeVisible();
  await editor.steadyView();
  await editor.block('robot_drv').click();

  await editor.setConfig('init_jntpos', '{ 1, 2 }');
  await expect(editor.configRow('init_jntpos').getByTestId('config-problem')).toHaveText(
    "block 'robot_drv' (ubx/robot_sim): config 'init_jntpos': 2 values, expected 1 or num_joints (3)",
  );
  await expect(editor.configRow('init_jntpos').getByTestId('config-input')).toHaveValue('{ 1, 2 }');
  await page.keyboard.press('Escape');
  await expect(editor.configRow('init_jntpos').getByTestId('config-problem')).toHaveCount(0);

  // The declared default shows where nothing is set.
  await expect(editor.configRow('dt').getByTestId('config-input')).toHaveAttribute('placeholder', 'default 0.001');

  await editor.setConfig('pos_limits_upper', '0.5');
  await expect(editor.configRow('pos_limits_upper').getByTestId('config-problem')).toHaveCount(0);
  await expect(editor.configRow('init_jntpos').getByTestId('config-flag')).toContainText(
    "config 'init_jntpos': at [2]: 0.6, expected <= pos_limits_upper (0.5)",
  );
  await expect(editor.configRow('init_jntpos').getByTestId('config-input')).toHaveAttribute('aria-invalid', 'true');
});
