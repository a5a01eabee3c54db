// The step order drawn on the canvas, on examples/robot/robot_cart.usc: a
// number on each block a trigger steps (its place in one cycle of the top
// trig), following a chain edited in the schedule panel; a toggle draws the
// trigger relations (trig -> what its chain0 steps) as dotted edges, to a
// collapsed subsystem when it hides an end.
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

const relation = (page: import('@playwright/test').Page, label: string) => page.locator(`.react-flow__edge.trigger-relation[aria-label="${label}"]`);

test('each stepped block shows its place in the cycle; the numbers follow the chain; dotted trigger relations on request', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await expect(editor.block('basic/kin')).toBeVisible();
  const step = (name: string) => editor.block(name).getByTestId('step-order');
  await expect(step('cart_tj')).toHaveText('1');
  await expect(step('basic/trig')).toHaveText('2');
  await expect(step('basic/robot_drv')).toHaveText('3');
  await expect(step('basic/kin')).toHaveText('4');
  await expect(step('trig')).toHaveCount(0);
  await expect(step('basic/kin')).toHaveAttribute('title', 'step 4 of a cycle of trig');

  // The chain reordered in the schedule panel: the numbers follow; Undo puts them back.
  await editor.block('trig').click();
  await editor.inspector.getByLabel('move cart_tj down').click();
  await expect(step('basic/trig')).toHaveText('1');
  await expect(step('basic/robot_drv')).toHaveText('2');
  await expect(step('cart_tj')).toHaveText('4');
  await page.getByTestId('undo').click();
  await expect(step('cart_tj')).toHaveText('1');

  // No trigger relations until asked for; then one dotted edge per chain entry.
  await expect(page.locator('.react-flow__edge.trigger-relation')).toHaveCount(0);
  await page.getByTestId('show-triggers').check();
  await expect(page.locator('.react-flow__edge.trigger-relation')).toHaveCount(4);
  for (const label of [
    'trigger trig steps cart_tj',
    'trigger trig steps basic/trig',
    'trigger basic/trig steps basic/robot_drv',
    'trigger basic/trig steps basic/kin',
  ]) {
    await expect(relation(page, label)).toBeVisible();
  }
  await expect(relation(page, 'trigger trig steps cart_tj').locator('path.react-flow__edge-path')).toHaveCSS('stroke-dasharray', /4/);

  // Collapsed, the subsystem stands for its trig: the relation goes to it, the ones inside it go.
  await editor.toggle('basic');
  await expect(editor.group('basic')).toHaveAttribute('data-collapsed', 'true');
  await expect(page.locator('.react-flow__edge.trigger-relation')).toHaveCount(2);
  await expect(relation(page, 'trigger trig steps basic/trig')).toBeVisible();
  await editor.toggle('basic');

  // The setting stays for the next document; off, no relation is drawn.
  await editor.openExample('flat/pid/system.usc');
  await expect(page.getByTestId('show-triggers')).toBeChecked();
  await expect(page.locator('.react-flow__edge.trigger-relation').first()).toBeVisible();
  await page.getByTestId('show-triggers').uncheck();
  await expect(page.locator('.react-flow__edge.trigger-relation')).toHaveCount(0);
});
