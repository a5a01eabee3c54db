// Node configurations by UI gestures: one added in the inspector's list,
// a value set to it by "use node configuration", an existing one changed
// (a value its type refuses first), exported and run by the built runtime:
// `ubx-launch -validate` takes it and `-flatten` prints what compose() and
// "Export flat" give.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';
import { expectRunsAsComposed, requireRuntime } from '../pages/runtime';

test('a node configuration added and used in the inspector exports a .usc that ubx-launch validates and flattens as compose() does', async ({ page }) => {
  requireRuntime();
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('flat/random/system.usc');
  await editor.block('rnd1').click();
  const list = editor.inspector.getByTestId('node-configs');
  const row = (name: string) => list.locator(`[data-testid="node-config-row"][data-name="${name}"]`);
  await expect(row('range').getByTestId('node-config-from')).toContainText('struct random_config, declared in root');

  // A new node configuration of the root.
  await list.getByTestId('node-config-new-name').fill('narrow');
  await list.getByTestId('node-config-new-type').selectOption('struct random_config');
  await list.getByTestId('node-config-new-value').fill('{ min = 10, max = 20 }');
  await list.getByTestId('node-config-add').click();
  await expect(row('narrow').getByTestId('node-config-value')).toHaveValue('{"max":20,"min":10}');

  // rnd1's range uses it: only node configurations of the value's type are offered.
  const use = editor.configRow('min_max_config').getByTestId('use-node-config');
  await expect(use.locator('option')).toHaveText(['&…', '&narrow', '&range']);
  await use.selectOption('narrow');
  await expect(editor.configRow('min_max_config').getByTestId('config-input')).toHaveValue('"&narrow"');

  // The existing one changed: a value its type refuses where it is used first (refused, with the reason), then one that fits.
  const range = row('range').getByTestId('node-config-value');
  await range.fill('{ min = "low", max = 150 }');
  await range.press('Enter');
  await expect(row('range').getByTestId('node-config-problem')).toContainText("block 'rnd3' (ubx/random): config 'min_max_config': at min:");
  await range.fill('{ min = 100, max = 150 }');
  await range.press('Enter');
  await expect(row('range').getByTestId('node-config-problem')).toHaveCount(0);
  await expect(range).toHaveValue('{"max":150,"min":100}');

  const dir = mkdtempSync(path.join(tmpdir(), 'usc-nodeconfig-'));
  const file = path.join(dir, 'system.usc');
  await editor.exportTo('export-usc', file);
  await editor.exportTo('export-flat', path.join(dir, 'flat.json'));
  const text = readFileSync(file, 'utf8');
  expect(text).toContain('narrow = { type = "struct random_config", config = { max = 20, min = 10 } }');
  expect(text).toContain('range = { type = "struct random_config", config = { max = 150, min = 100 } }');
  expect(text).toContain('{ name = "rnd1", config = { min_max_config = "&narrow" } }');

  const flattened = await expectRunsAsComposed(file, path.join(dir, 'flat.json'));
  expect(JSON.parse(flattened).node_configurations.narrow).toEqual({ type: 'struct random_config', config: { max: 20, min: 10 }, from: '' });
});
