// The inspector and every action act on the element shown, by real clicks
// on examples/robot/robot_cart.usc: one element selected after another
// (blocks, the subsystem, connections, with a multi-selection in between),
// then acted on through the inspector; what was typed for one element or
// one document never shows for the next.
import { expect, test, type Page } from '@playwright/test';
import { DeployPage } from '../pages/DeployPage';
import { EditorPage } from '../pages/EditorPage';

const CART = 'robot/robot_cart.usc';
const PID = 'flat/pid/system.usc';

async function openCart(page: Page): Promise<EditorPage> {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample(CART);
  await expect(editor.block('basic/kin')).toBeVisible();
  await editor.steadyView();
  return editor;
}

/** The inspector shows block `name` alone: its name, one action row, acting on it. */
async function expectBlockShown(editor: EditorPage, name: string, action: 'Delete block' | 'Remove here (inherited)'): Promise<void> {
  await expect(editor.inspector).toHaveAttribute('data-block', name);
  await expect(editor.inspector.getByTestId('inspector-name')).toHaveText(name);
  await expect(editor.inspector.getByTestId('delete-block')).toHaveCount(1);
  await expect(editor.inspector.getByTestId('delete-block')).toHaveText(action);
  await expect(editor.inspector.locator('.block-actions')).toHaveCount(1);
  await expect(editor.inspector.getByTestId('rename-input')).toHaveCount(action === 'Delete block' ? 1 : 0);
}

test('blocks: trig, then basic/kin: the inspector shows basic/kin and its Remove removes basic/kin, never trig', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await expect(editor.inspector.getByTestId('rename-input')).toHaveValue('trig');
  await expect(editor.inspector.getByTestId('schedule')).toHaveAttribute('data-trig', 'trig');

  await editor.block('basic/kin').click();
  await expectBlockShown(editor, 'basic/kin', 'Remove here (inherited)');
  await expect(editor.inspector.getByTestId('schedule')).toHaveCount(0);
  await editor.inspector.getByTestId('delete-block').click();
  await expect(editor.removedBlock('basic/kin')).toBeVisible();
  await expect(page.locator('[data-testid="removed-item"][data-label="block basic/kin"]')).toBeVisible();
  await expect(editor.block('trig')).toBeVisible();
  await expect(page.getByTestId('refusal')).toHaveCount(0);
  // Nothing is selected any more: no action row of any block is left.
  await expect(editor.inspector.getByTestId('delete-block')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('rename-input')).toHaveCount(0);

  // The other way round: basic/kin (restored by Undo), then trig; Delete deletes trig.
  await page.getByTestId('undo').click();
  await expect(editor.block('basic/kin')).toBeVisible();
  await editor.block('basic/kin').click();
  await expectBlockShown(editor, 'basic/kin', 'Remove here (inherited)');
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await editor.inspector.getByTestId('delete-block').click();
  await expect(editor.block('trig')).toHaveCount(0);
  await expect(editor.block('basic/kin')).toBeVisible();
  await expect(editor.removedBlock('basic/kin')).toHaveCount(0);
});

test('blocks and two triggers: each trig shows its own schedule; a third block after them acts on itself', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  await expect(editor.inspector.getByTestId('schedule')).toHaveAttribute('data-trig', 'trig');
  await expect(editor.inspector.getByTestId('chain-entry')).toHaveText([/cart_tj/, /basic\/trig/]);
  // A value that is none, refused at its field: the draft and the reason belong to this trig's field only.
  await editor.setConfig('tstats_mode', '{ 1');
  await expect(editor.configRow('tstats_mode').getByTestId('config-problem')).toBeVisible();
  await editor.block('basic/trig').click();
  await expect(editor.configRow('tstats_mode').getByTestId('config-input')).toHaveValue('');
  await expect(editor.inspector.getByTestId('config-problem')).toHaveCount(0);
  await expectBlockShown(editor, 'basic/trig', 'Remove here (inherited)');
  await expect(editor.inspector.getByTestId('schedule')).toHaveCount(1);
  await expect(editor.inspector.getByTestId('schedule')).toHaveAttribute('data-trig', 'basic/trig');
  await expect(editor.inspector.getByTestId('chain-entry')).toHaveText([/basic\/robot_drv/, /basic\/kin/]);
  await editor.block('cart_tj').click();
  await expectBlockShown(editor, 'cart_tj', 'Delete block');
  await expect(editor.inspector.getByTestId('schedule')).toHaveCount(0);
  await editor.inspector.getByTestId('delete-block').click();
  await expect(editor.block('cart_tj')).toHaveCount(0);
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.block('basic/trig')).toBeVisible();
});

test('a multi-selection in between: the single element selected after it is the one shown and acted on', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await editor.ctrlClick('cart_tj');
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await expect(editor.inspector.getByTestId('delete-block')).toHaveCount(0);

  await editor.block('basic/robot_drv').click();
  await expect(page.getByTestId('inspector-selection')).toHaveCount(0);
  await expectBlockShown(editor, 'basic/robot_drv', 'Remove here (inherited)');
  await editor.inspector.getByTestId('delete-block').click();
  await expect(editor.removedBlock('basic/robot_drv')).toBeVisible();
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.block('cart_tj')).toBeVisible();

  // A multi-selection of a subsystem and a connection, then one block by Ctrl+click twice: that block alone.
  await editor.clickGroup('basic');
  await editor.clickConnection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist', ['Control']);
  await expect(page.getByTestId('inspector-selection-parts')).toHaveText('1 subsystem, 1 connection');
  await page.keyboard.press('Escape');
  await editor.block('cart_tj').click();
  await expectBlockShown(editor, 'cart_tj', 'Delete block');
  await expect(editor.inspector.getByTestId('rename-input')).toHaveValue('cart_tj');
  await page.keyboard.press('Delete');
  await expect(editor.block('cart_tj')).toHaveCount(0);
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.group('basic')).toBeVisible();
});

test('a multi-selection, then a connection, then the subsystem: each inspector acts on its own element alone', async ({ page }) => {
  const editor = await openCart(page);
  await page.keyboard.press('Control+a');
  await expect(page.getByTestId('inspector-selection')).toContainText('selected');
  await editor.clickConnection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  await expect(page.getByTestId('inspector-selection')).toHaveCount(0);
  await expect(editor.inspector).toHaveAttribute('data-connection', 'basic/kin.msr_ee_pose->cart_tj.msr_pos');
  await expect(editor.inspector.getByTestId('delete-connection')).toHaveCount(1);
  await editor.inspector.getByTestId('delete-connection').click();
  await expect(editor.connection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos')).toHaveCount(0);
  await expect(editor.connection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist')).toBeVisible();
  await expect(editor.block('cart_tj')).toBeVisible();

  await editor.block('trig').click();
  await editor.ctrlClick('cart_tj');
  await expect(page.getByTestId('inspector-selection')).toHaveText('2 selected');
  await editor.clickGroup('basic');
  await expect(editor.inspector).toHaveAttribute('data-group', 'basic');
  await expect(editor.inspector.getByTestId('unmount')).toHaveCount(1);
  await editor.inspector.getByTestId('unmount').click();
  await expect(editor.group('basic')).toHaveCount(0);
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.block('cart_tj')).toBeVisible();
});

test('subsystems: a block, then the subsystem, then a block again; each action acts on what is shown', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await editor.clickGroup('basic');
  await expect(editor.inspector).toHaveAttribute('data-group', 'basic');
  await expect(editor.inspector.getByTestId('inspector-name')).toHaveText('basic');
  await expect(editor.inspector.getByTestId('delete-block')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('rename-input')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('rename-mount')).toHaveValue('basic');

  // Renamed in the inspector; the selection follows; a block and the subsystem again show the new name.
  await editor.inspector.getByTestId('rename-mount').fill('arm');
  await editor.inspector.getByTestId('rename-mount').press('Enter');
  await expect(editor.group('arm')).toBeVisible();
  await expect(editor.inspector).toHaveAttribute('data-group', 'arm');
  await editor.block('arm/kin').click();
  await expectBlockShown(editor, 'arm/kin', 'Remove here (inherited)');
  await editor.clickGroup('arm');
  await expect(editor.inspector.getByTestId('rename-mount')).toHaveValue('arm');
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await editor.clickGroup('arm');
  await expect(editor.inspector.getByTestId('unmount')).toHaveCount(1);
  await editor.inspector.getByTestId('unmount').click();
  await expect(editor.group('arm')).toHaveCount(0);
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.block('cart_tj')).toBeVisible();
});

test('connections: one, then another, then a block: each inspector acts on its own element; a refused draft stays with its connection', async ({ page }) => {
  const editor = await openCart(page);
  const poseToTj = editor.connection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  const tjToKin = editor.connection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist');
  await editor.clickConnection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  await expect(editor.inspector).toHaveAttribute('data-connection', 'basic/kin.msr_ee_pose->cart_tj.msr_pos');
  // Input that is no value, refused at its field.
  await editor.inspector.getByTestId('connection-config').fill('{ buffer_len = ');
  await editor.inspector.getByTestId('connection-config').press('Enter');
  await expect(editor.inspector.getByTestId('connection-problem')).toBeVisible();

  await editor.clickConnection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist');
  await expect(editor.inspector).toHaveAttribute('data-connection', 'cart_tj.cmd_vel->basic/kin.cmd_ee_twist');
  await expect(editor.inspector.getByTestId('connection-config')).toHaveValue('');
  await expect(editor.inspector.getByTestId('connection-problem')).toHaveCount(0);
  await editor.inspector.getByTestId('connection-config').fill('{ buffer_len = 4 }');
  await editor.inspector.getByTestId('connection-config').press('Enter');
  await expect(editor.inspector.getByTestId('inspector-config')).toHaveText('{"buffer_len":4}');

  await editor.clickConnection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  await expect(editor.inspector).toHaveAttribute('data-connection', 'basic/kin.msr_ee_pose->cart_tj.msr_pos');
  await expect(editor.inspector.getByTestId('inspector-config')).toHaveText('none');
  await editor.block('basic/kin').click();
  await expectBlockShown(editor, 'basic/kin', 'Remove here (inherited)');
  await editor.clickConnection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist');
  await expect(editor.inspector.getByTestId('delete-connection')).toHaveCount(1);
  await editor.inspector.getByTestId('delete-connection').click();
  await expect(tjToKin).toHaveCount(0);
  await expect(poseToTj).toBeVisible();

  // An inherited connection, after the root's own one: "Remove here" removes that one.
  await editor.clickConnection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  await expect(editor.inspector.getByTestId('delete-connection')).toHaveText('Delete connection');
  await editor.clickConnection('basic/kin.cmd_jntvel', 'basic/robot_drv.cmd_jntvel');
  await expect(editor.inspector).toHaveAttribute('data-connection', 'basic/kin.cmd_jntvel->basic/robot_drv.cmd_jntvel');
  await expect(editor.inspector.getByTestId('connection-config')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('delete-connection')).toHaveText('Remove here (inherited)');
  await editor.inspector.getByTestId('delete-connection').click();
  await expect(page.locator('[data-testid="removed-item"][data-label="connection basic/kin.cmd_jntvel -> basic/robot_drv.cmd_jntvel"]')).toBeVisible();
  await expect(page.locator('.react-flow__edge[aria-label="removed connection basic/kin.cmd_jntvel -> basic/robot_drv.cmd_jntvel"]')).toBeVisible();
  await expect(poseToTj).toBeVisible();
});

test('a chain entry edited and undone shows the value it has again; another trig shows its own entries', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  const steps = editor.inspector.getByLabel('num_steps of cart_tj');
  await expect(steps).toHaveValue('1');
  await steps.fill('3');
  await steps.press('Tab');
  await expect(page.getByTestId('undo')).toBeEnabled();
  await expect(steps).toHaveValue('3');
  await page.getByTestId('undo').click();
  await expect(steps).toHaveValue('1');
  await page.getByTestId('redo').click();
  await expect(steps).toHaveValue('3');
  await editor.block('basic/trig').click();
  await expect(editor.inspector.getByLabel('num_steps of basic/robot_drv')).toHaveValue('1');
});

test('after opening another file nothing typed for the first one stays in the inspector', async ({ page }) => {
  const editor = await openCart(page);
  await editor.block('trig').click();
  // A refused rename keeps what was typed, with the reason, for this block only.
  await editor.inspector.getByTestId('rename-input').fill('2trig');
  await editor.inspector.getByTestId('rename-input').press('Enter');
  await expect(editor.inspector.locator('.block-actions .field-problem')).toBeVisible();
  // A node configuration half added (no type), refused at its form.
  await editor.inspector.getByTestId('node-config-new-name').fill('stale_nc');
  await editor.inspector.getByTestId('node-config-add').click();
  await expect(editor.inspector.getByTestId('node-config-problem')).toBeVisible();

  await editor.openExample(PID);
  await expect(editor.block('trig')).toBeVisible();
  await expect(editor.inspector.getByTestId('delete-block')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('node-config-new-name')).toHaveValue('');
  await expect(editor.inspector.getByTestId('node-config-problem')).toHaveCount(0);
  await editor.block('trig').click();
  await expectBlockShown(editor, 'trig', 'Delete block');
  await expect(editor.inspector.getByTestId('rename-input')).toHaveValue('trig');
  await expect(editor.inspector.locator('.field-problem')).toHaveCount(0);
});

test('after opening another file the deploy tab shows no form or message of the first one', async ({ page }) => {
  const editor = await openCart(page);
  const deploy = new DeployPage(page);
  await deploy.show();
  await deploy.startBinding('trig');
  await deploy.fill({ 'period.usec': '777' });
  await deploy.view.getByTestId('deploy-export-src').selectOption('basic/kin.msr_ee_pose');

  // The example list is beside the deploy tab: the other file opens while the tab is shown.
  await editor.openExample(PID);
  await expect(editor.block('trig')).toBeVisible();
  await expect(deploy.candidate('trig')).toBeVisible();
  await expect(deploy.form).toHaveCount(0);
  await expect(deploy.candidate('trig').getByTestId('bind-trigger')).toBeVisible();
  await expect(deploy.view.getByTestId('deploy-export-src')).toHaveValue('');
  await expect(deploy.view.getByTestId('deploy-export-add')).toBeDisabled();
});
