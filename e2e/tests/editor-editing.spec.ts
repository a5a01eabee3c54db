// The editor as an editor: a system built by real gestures (palette drops,
// a mounted subsystem, handle-to-handle connections, config values typed
// in the inspector, an inherited block deleted), exported, and run by the
// built runtime unchanged; an example opened, edited, exported and run
// with its deploy file; undo/redo, autosave and discard.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';
import { examplesDir, expectRunsAsComposed, launch, requireRuntime } from '../pages/runtime';

const scratch = (): string => mkdtempSync(path.join(tmpdir(), 'usc-editor-'));

test('a system built by gestures exports a .usc that ubx-launch validates and flattens as compose() does', async ({ page }) => {
  requireRuntime();
  const editor = new EditorPage(page);
  await editor.open();
  await page.getByTestId('new-system').click();
  await expect(editor.status).toContainText('untitled.usc');

  await page.getByTestId('palette-search').fill('ramp_double');
  await expect(page.getByTestId('palette-block')).toHaveCount(1);
  await editor.dropBlock('ubx/ramp_double', 30, 30);
  await page.getByTestId('palette-search').fill('');
  await expect(editor.block('ramp_double')).toBeVisible();
  await editor.block('ramp_double').click();
  await editor.setConfig('slope', '0.5');
  await expect(editor.configRow('slope').getByTestId('config-from')).toHaveText('set in root');

  await editor.dropBlock('ubx/trig', 30, 250);
  await editor.dropSystem('composition/pipeline.usc', 300, 30);
  await expect(editor.group('pipeline')).toBeVisible();
  await editor.fitView();
  await expect(editor.block('pipeline/sine')).toHaveAttribute('data-from', 'pipeline');

  // An inherited block deleted: a remove entry, shown in "Removed here"; its connection and chain entry go along.
  await editor.block('pipeline/ramp').click();
  await page.keyboard.press('Delete');
  await expect(editor.block('pipeline/ramp')).toHaveCount(0);
  await expect(editor.removedBlock('pipeline/ramp')).toBeVisible();
  await expect(page.locator('[data-testid="removed-item"][data-label="block pipeline/ramp"]')).toBeVisible();

  // A mismatched connection is refused with the reason; a fitting one is drawn.
  await editor.connect(['ramp_double', 'out'], ['pipeline/trig', 'active_chain'], async () => {
    await expect(page.locator('.react-flow__connection.invalid')).toBeVisible();
  });
  await expect(page.getByTestId('refusal-reason')).toHaveText("'ramp_double.out' is double[1] but 'pipeline/trig.active_chain' is int[1]");
  await editor.connect(['ramp_double', 'out'], ['pipeline/sine', 'x'], async () => {
    await expect(page.locator('.react-flow__connection.valid')).toBeVisible();
  });
  await expect(editor.connection('ramp_double.out', 'pipeline/sine.x')).toBeVisible();
  await expect(page.getByTestId('refusal')).toHaveCount(0);

  // An override of an inherited value; input that is no value keeps what was typed.
  await editor.block('pipeline/sat').click();
  await editor.setConfig('upper_limits', '{ 0.25');
  await expect(editor.configRow('upper_limits').getByTestId('config-problem')).toContainText("a '}' is missing");
  await expect(editor.configRow('upper_limits').getByTestId('config-input')).toHaveValue('{ 0.25');
  await editor.setConfig('upper_limits', '0.25');
  await expect(editor.configRow('upper_limits').getByTestId('config-from')).toHaveText('set in root (override)');
  await expect(editor.block('pipeline/sat').getByTestId('overridden')).toBeVisible();

  // The trig dropped earlier, scheduled by the dataflow plugin: its computed order is shown.
  await editor.block('trig').click();
  await page.getByTestId('schedule-dataflow').check();
  await expect(page.getByTestId('chain-entry')).toHaveText([/ramp_double/, /pipeline\/trig/]);

  const dir = scratch();
  const file = path.join(dir, 'untitled.usc');
  await editor.exportTo('export-usc', file);
  await editor.exportTo('export-flat', path.join(dir, 'flat.json'));
  const text = readFileSync(file, 'utf8');
  expect(text).toContain('pipeline = bd.load("composition/pipeline.usc")');
  expect(text).toContain('{ name = "pipeline/sat", config = { upper_limits = 0.25 } }');
  expect(text).toContain('blocks = { "pipeline/ramp" }');

  await expectRunsAsComposed(file, path.join(dir, 'flat.json'));
});

test('an example opened, edited and exported runs with its deploy file', async ({ page }) => {
  requireRuntime();
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('flat/pid/system.usc');
  await editor.block('controller').click();
  await editor.setConfig('Kp', '2');
  await expect(editor.configRow('Kp').getByTestId('config-input')).toHaveValue('2');
  // The feedback seed deleted: an own block, its two connections go along.
  await editor.block('y0').click();
  await page.keyboard.press('Backspace');
  await expect(editor.block('y0')).toHaveCount(0);
  await expect(editor.connection('y0', 'plant.msr')).toHaveCount(0);
  // A selected connection deleted by the key: the setpoint's mqueue export goes.
  await editor.connection('setpoint.out', null).click();
  await expect(editor.inspector).toHaveAttribute('data-connection', 'setpoint.out->');
  await page.keyboard.press('Delete');
  await expect(editor.connection('setpoint.out', null)).toHaveCount(0);
  // The controller's output exported to an mqueue; a connection's buffer length set (a bad value first).
  await editor.block('controller').click();
  await editor.inspector.locator('[data-testid="port-row"][data-port="out:out"]').getByTestId('export-port').click();
  await expect(editor.connection('controller.out', null)).toBeVisible();
  await editor.connection('setpoint.out', 'controller.des').click();
  const config = editor.inspector.getByTestId('connection-config');
  await config.fill('{ buffer_len = "four" }');
  await config.press('Enter');
  await expect(editor.inspector.getByTestId('connection-problem')).toHaveText("config 'buffer_len': expected a number (long), got string");
  await config.fill('{ buffer_len = 4 }');
  await config.press('Enter');
  await expect(editor.inspector.getByTestId('connection-problem')).toHaveCount(0);
  await expect(editor.inspector.getByTestId('inspector-config')).toHaveText('{"buffer_len":4}');
  const file = path.join(scratch(), 'system.usc');
  await editor.exportTo('export-usc', file);
  const text = readFileSync(file, 'utf8');
  expect(text).toContain('Kp = 2');
  expect(text).toContain('{ src = "controller.out", type = "ubx/mqueue" }');
  expect(text).toContain('{ src = "setpoint.out", tgt = "controller.des", config = { buffer_len = 4 } }');
  expect(text).toContain('{ src = "actuator.out", type = "ubx/mqueue" }');
  expect(text).not.toContain('{ src = "setpoint.out", type = "ubx/mqueue" }');
  const run = await launch(['-t', '1', '-c', `${file},${path.join(examplesDir, 'flat/pid/deploy.usc')}`]);
  expect(run.stderr).not.toMatch(/error/i);
  expect(run.status).toBe(0);
});

test('undo and redo by keys and buttons; the document survives a reload until discarded', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/removal.usc');
  await expect(page.getByTestId('dirty')).toHaveCount(0);
  // The file's own remove entries are listed; restoring one brings the inherited block back.
  await expect(page.getByTestId('removed-item')).toHaveCount(3);
  await page.locator('[data-testid="removed-item"][data-label="block pipe/dump"]').getByRole('button', { name: 'restore' }).click();
  await expect(editor.block('pipe/dump')).toBeVisible();
  await page.getByTestId('undo').click();
  await expect(editor.block('pipe/dump')).toHaveCount(0);
  // The removed block is drawn where it was, as removed; its own restore button brings it back too.
  await expect(editor.removedBlock('pipe/dump')).toBeVisible();
  await page.getByRole('button', { name: 'restore pipe/dump' }).click();
  await expect(editor.block('pipe/dump')).toBeVisible();
  await page.keyboard.press('Control+z');
  await expect(editor.removedBlock('pipe/dump')).toBeVisible();
  await editor.block('pipe/sat').click();
  await page.getByTestId('delete-block').click();
  await expect(editor.block('pipe/sat')).toHaveCount(0);
  await expect(page.getByTestId('dirty')).toBeVisible();
  await page.locator('.react-flow__pane').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Control+z');
  await expect(editor.block('pipe/sat')).toBeVisible();
  await page.keyboard.press('Control+Shift+z');
  await expect(editor.block('pipe/sat')).toHaveCount(0);
  await page.getByTestId('undo').click();
  await expect(editor.block('pipe/sat')).toBeVisible();
  await page.getByTestId('redo').click();
  await expect(editor.block('pipe/sat')).toHaveCount(0);
  // A removed config key shows as removed here, with restore.
  await editor.block('pipe/sine').click();
  await expect(editor.configRow('mul').getByTestId('config-from')).toContainText('removed here');
  await editor.configRow('mul').getByRole('button', { name: 'restore' }).click();
  await expect(editor.configRow('mul').getByTestId('config-input')).toHaveValue('2');
  await page.keyboard.press('Control+z');
  await expect(editor.configRow('mul').getByTestId('config-from')).toContainText('removed here');
  // Opening another file asks first while there are local changes; declined, nothing changes.
  page.once('dialog', (d) => void d.dismiss());
  await editor.exampleList.locator('[data-name="flat/pid/system.usc"]').click();
  await expect(editor.status).toContainText('composition/removal.usc');

  await page.reload();
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.block('pipe/sine')).toBeVisible();
  await expect(editor.block('pipe/sat')).toHaveCount(0);
  await expect(page.getByTestId('dirty')).toBeVisible();
  await page.getByTestId('discard').click();
  await expect(editor.block('pipe/sat')).toBeVisible();
  await expect(page.getByTestId('dirty')).toHaveCount(0);
  await page.reload();
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.block('pipe/sat')).toBeVisible();
});

test("the user's own .usc and catalog open from disk; a trig's chain is filled from the dataflow and edited", async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  const mine = [
    'local bd = require("blockdiagram")',
    'return bd.system {',
    '  imports = { "stdtypes", "trig" },',
    '  subsystems = { pipe = bd.load("composition/pipeline.usc") },',
    '  blocks = { { name = "gain", type = "my/gain" }, { name = "t", type = "ubx/trig" } },',
    '  connections = { { src = "pipe/sat.out", tgt = "gain.in" } },',
    '}',
    '',
  ].join('\n');
  await page.getByTestId('open-file-input').setInputFiles({ name: 'mine.usc', mimeType: 'text/plain', buffer: Buffer.from(mine) });
  await expect(editor.status).toContainText('mine.usc');
  await expect(editor.problems).toContainText("unknown block type 'my/gain'");
  const catalog = { version: 1, blocks: [{ type: 'my/gain', module: 'trig', kind: 'cblock', ports: [{ name: 'in', in: { type: 'double', len: 1 } }] }] };
  await page.getByTestId('open-catalog-input').setInputFiles({ name: 'mine.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(catalog)) });
  await expect(page.locator('[data-testid="palette-block"][data-type="my/gain"]')).toBeVisible();
  // t's chain is empty: nothing steps the blocks (a warning each, at the block's line)
  const unstepped = (name: string, type: string): string =>
    `warning: block '${name}' (${type}) is stepped by no trigger: no chain reached from a top-level trigger steps it`;
  await expect(editor.problems.getByTestId('problem').filter({ hasText: unstepped('gain', 'my/gain') })).toContainText('mine.usc:5:');
  await expect(editor.problems).toContainText(unstepped('pipe/trig', 'ubx/trig'));
  await expect(editor.handle('gain', 'in:in')).toHaveAttribute('title', 'in: double');
  // A double click in the palette adds a block without a drop; it is selected.
  await page.locator('[data-testid="palette-block"][data-type="my/gain"]').dblclick();
  await expect(editor.block('gain_2')).toBeVisible();
  await expect(editor.inspector).toHaveAttribute('data-block', 'gain_2');
  await page.keyboard.press('Control+z');
  await expect(editor.block('gain_2')).toHaveCount(0);

  await editor.block('t').click();
  await page.getByTestId('chain-compute').click();
  await expect(page.getByTestId('chain-entry')).toHaveText([/pipe\/trig/, /gain/]);
  await expect(editor.problems).toHaveCount(0);
  await page.getByRole('button', { name: 'move gain up' }).click();
  await expect(page.getByTestId('chain-entry')).toHaveText([/gain/, /pipe\/trig/]);
  await page.getByRole('button', { name: 'remove gain from the chain' }).click();
  await expect(page.getByTestId('chain-entry')).toHaveText([/pipe\/trig/]);
  // the file as written now: gain's line moved
  await expect(editor.problems.getByTestId('problem')).toHaveText([/^warning mine\.usc:\d+: warning: block 'gain' \(my\/gain\) is stepped by no trigger/]);
  await expect(editor.configRow('chain0').getByTestId('config-input')).toHaveValue('[{"b":"#pipe/trig","num_steps":1}]');

  // A subsystem selected and deleted by the key is unmounted, with the root's references into it (the connection, the chain entry).
  await editor.group('pipe').locator('.group-label').click();
  await expect(editor.inspector).toHaveAttribute('data-group', 'pipe');
  await expect(editor.inspector.getByTestId('inspector-from')).toHaveText('mounted here from composition/pipeline.usc');
  // Renamed, the root's references follow (the connection into it); renamed back.
  await editor.inspector.getByTestId('rename-mount').fill('p2');
  await editor.inspector.getByTestId('rename-mount').press('Enter');
  await expect(editor.connection('p2/sat.out', 'gain.in')).toBeVisible();
  await editor.inspector.getByTestId('rename-mount').fill('pipe');
  await editor.inspector.getByTestId('rename-mount').press('Enter');
  await expect(editor.connection('pipe/sat.out', 'gain.in')).toBeVisible();
  await editor.group('pipe').locator('.group-label').click();
  await page.keyboard.press('Delete');
  await expect(editor.group('pipe')).toHaveCount(0);
  await expect(editor.connection('pipe/sat.out', 'gain.in')).toHaveCount(0);
  await page.keyboard.press('Control+z');
  await expect(editor.connection('pipe/sat.out', 'gain.in')).toBeVisible();
});
