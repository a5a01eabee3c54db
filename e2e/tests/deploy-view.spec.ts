// The deployment view: an example opened without its deploy file, a
// ubx/ptrig bound to its trig by real gestures in the Deploy tab (a
// priority out of range for SCHED_FIFO refused with the reason first),
// both files exported and run by the built runtime with -c
// system.usc,deploy.usc: the ptrig's timing statistics show it stepped
// exactly its autostop_steps cycles. Also: an example's deploy.usc opened
// and changed there, a port exported at deploy time, the warning for an
// active block in the composition, a deploy file from disk, autosave.
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { DeployPage } from '../pages/DeployPage';
import { EditorPage } from '../pages/EditorPage';
import { examplesDir, launch, requireRuntime } from '../pages/runtime';

test('a ptrig bound in the deploy view runs the exported system with its deploy.usc', async ({ page }) => {
  requireRuntime();
  const dir = mkdtempSync(path.join(tmpdir(), 'usc-deploy-'));
  const stats = path.join(dir, 'tstats');
  const { editor, deploy } = await openInDeployView(page, 'flat/pid/system.usc');
  await expect(editor.block('ptrig')).toHaveCount(0);
  await expect(deploy.candidate('trig')).toHaveAttribute('data-bound', 'false');
  await expect(deploy.view.getByTestId('deploy-composable-warning')).toHaveCount(0);

  await deploy.startBinding('trig');
  await deploy.fill({
    'period.sec': '0',
    'period.usec': '1000',
    sched_policy: 'SCHED_FIFO',
    sched_priority: '200',
    autostop_steps: '200',
    tstats_mode: '1',
    tstats_profile_path: stats,
  });
  await deploy.submit();
  await expect(deploy.fieldProblem('sched_priority')).toHaveText(
    "block 'ptrig' (ubx/ptrig): config 'sched_priority': 200, expected 1..99 (when sched_policy is \"SCHED_FIFO\")",
  );
  await expect(deploy.field('sched_priority')).toHaveValue('200');
  await expect(deploy.binding('ptrig')).toHaveCount(0);
  // Text that is no number is refused by the form itself, kept as typed.
  await deploy.fill({ autostop_steps: 'lots' });
  await deploy.submit();
  await expect(deploy.fieldProblem('autostop_steps')).toHaveText("'lots' is not a number (long)");
  await deploy.fill({ sched_priority: '10', autostop_steps: '200' });
  await deploy.submit();
  await expect(deploy.form).toHaveCount(0);
  await expect(deploy.binding('ptrig')).toContainText('ubx/ptrig');
  await expect(deploy.binding('ptrig').getByTestId('deploy-binding-values')).toContainText('sched_priority = 10');
  await expect(deploy.candidate('trig')).toHaveAttribute('data-bound', 'true');
  await expect(page.getByTestId('dirty')).toBeVisible();

  // Undo and redo cover the binding.
  await page.getByTestId('undo').click();
  await expect(deploy.binding('ptrig')).toHaveCount(0);
  await page.getByTestId('redo').click();
  await expect(deploy.binding('ptrig')).toHaveCount(1);

  // The canvas draws the merge, the bound ptrig marked.
  await deploy.view.getByTestId('deploy-show-merged').check();
  await expect(editor.block('ptrig')).toBeVisible();
  await expect(page.getByTestId('deploy-marks')).toHaveCount(1);
  await expect(editor.block('ptrig')).toHaveCSS('border-top-color', 'rgb(234, 88, 12)');
  await deploy.view.getByTestId('deploy-show-merged').uncheck();
  await expect(editor.block('ptrig')).toHaveCount(0);

  const system = path.join(dir, 'system.usc');
  const deployFile = path.join(dir, 'deploy.usc');
  await editor.exportTo('export-usc', system);
  await deploy.exportTo(deployFile);
  const text = readFileSync(deployFile, 'utf8');
  expect(text).toContain('{ name = "ptrig", type = "ubx/ptrig" }');
  expect(text).toContain('chain0 = { { b = "#trig", num_steps = 1 } }');
  const run = await launch(['-c', `${system},${deployFile}`, '-t', '2']);
  expect(run.stderr).not.toMatch(/error/i);
  expect(run.status).toBe(0);
  // The ptrig wrote its statistics on stop (microblx's format): one row, its cycles stopped at autostop_steps.
  const csv = path.join(stats, 'ptrig.tstats');
  expect(existsSync(csv)).toBe(true);
  const rows = readFileSync(csv, 'utf8').trim().split('\n');
  expect(rows[0]).toBe('block, cnt, min_us, max_us, avg_us');
  expect(rows[1]?.split(', ').slice(0, 2)).toEqual(['chain0,#total#', '200']);
});

/** The editor with `example` opened (without its deploy file) and the Deploy tab shown. */
async function openInDeployView(page: Page, example: string): Promise<{ editor: EditorPage; deploy: DeployPage }> {
  const editor = new EditorPage(page);
  const deploy = new DeployPage(page);
  await editor.open();
  await editor.openExample(example);
  await deploy.show();
  return { editor, deploy };
}

test("an example's deploy.usc opens into the deploy view and is changed there", async ({ page }) => {
  const { editor, deploy } = await openInDeployView(page, 'flat/pid/system.usc');
  await deploy.view.getByTestId('deploy-open-beside').click();
  await expect(deploy.binding('ptrig').getByTestId('deploy-binding-values')).toContainText('sched_priority = 50');
  await deploy.binding('ptrig').getByTestId('binding-edit').click();
  await expect(deploy.field('sched_priority')).toHaveValue('50');
  await deploy.fill({ sched_policy: 'SCHED_OTHER', sched_priority: '0' });
  await deploy.submit();
  await expect(deploy.binding('ptrig').getByTestId('deploy-binding-values')).toContainText('sched_policy = SCHED_OTHER');
  // A port exported to an mqueue at deploy time, drawn on the merged canvas.
  await deploy.view.getByTestId('deploy-export-src').selectOption('controller.out');
  await deploy.view.getByTestId('deploy-export-add').click();
  await expect(deploy.view.locator('[data-testid="deploy-export-port"][data-src="controller.out"]')).toBeVisible();
  await deploy.view.getByTestId('deploy-show-merged').check();
  await expect(editor.connection('controller.out', null)).toBeVisible();
  await deploy.binding('ptrig').getByTestId('binding-unbind').click();
  await expect(deploy.binding('ptrig')).toHaveCount(0);
  await expect(deploy.candidate('trig')).toHaveAttribute('data-bound', 'false');
});

test('the merged canvas draws the bound ptrig beside the trig it steps, not on it, also after the user moved the trig', async ({ page }) => {
  await page.setViewportSize({ width: 1400, height: 850 });
  const { editor, deploy } = await openInDeployView(page, 'robot/robot_cart.usc');
  await deploy.startBinding('trig');
  await deploy.fill({ 'period.sec': '0', 'period.usec': '1000', sched_policy: 'SCHED_FIFO', sched_priority: '50' });
  await deploy.submit();
  await expect(deploy.binding('ptrig')).toContainText('ubx/ptrig');
  const merged = deploy.view.getByTestId('deploy-show-merged');

  /** The boxes of the root-level nodes on the merged canvas (the ptrig among them): no two overlap. */
  const expectApart = async (): Promise<void> => {
    await merged.check();
    await expect(editor.block('ptrig')).toBeVisible();
    await expect(page.getByTestId('layout-running')).toHaveCount(0);
    const boxes = await editor.rootNodeBoxes();
    expect(boxes.map((b) => b.id)).toEqual(expect.arrayContaining(['block:ptrig', 'block:trig']));
    const overlapping = boxes.flatMap((a, i) =>
      boxes
        .slice(i + 1)
        .filter((b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height)
        .map((b) => `${a.id} / ${b.id}`),
    );
    expect(overlapping).toEqual([]);
  };
  await expectApart();

  // The trig moved by the user (by its header, on the system's own canvas), then the merge drawn again.
  await merged.uncheck();
  await expect(editor.block('ptrig')).toHaveCount(0);
  await editor.steadyView();
  const before = await editor.block('trig').boundingBox();
  await editor.dragBlock('trig', 160, 40);
  await expect.poll(async () => (await editor.block('trig').boundingBox())?.x ?? 0).toBeGreaterThan((before?.x ?? 0) + 100);
  await expectApart();
});

test('an active block in the composition itself is warned of in the deploy view', async ({ page }) => {
  const editor = new EditorPage(page);
  const deploy = new DeployPage(page);
  await editor.open();
  await page.getByTestId('new-system').click();
  await editor.dropBlock('ubx/ptrig', 40, 40);
  await expect(editor.block('ptrig')).toBeVisible();
  await deploy.show();
  await expect(deploy.view.locator('[data-testid="deploy-composable-warning"][data-block="ptrig"]')).toContainText('bind it at deploy time instead');
});

test('a deploy file from disk opens into the deploy view; the deploy document survives a reload until discarded', async ({ page }) => {
  const { editor, deploy } = await openInDeployView(page, 'composition/rndchain.usc');
  // Only the root's trig is a candidate: the links' trigs are stepped by it.
  await expect(deploy.view.getByTestId('trigger-candidate')).toHaveCount(1);
  const mine = readFileSync(path.join(examplesDir, 'composition/deploy.usc'), 'utf8').replace('usec = 100000', 'usec = 5000');
  await deploy.view.getByTestId('deploy-open-file-input').setInputFiles({ name: 'mine.usc', mimeType: 'text/plain', buffer: Buffer.from(mine) });
  await expect(deploy.binding('ptrig').getByTestId('deploy-binding-values')).toContainText('period = { sec = 0, usec = 5000 }');
  await expect(deploy.candidate('trig')).toHaveAttribute('data-bound', 'true');
  // A file that does not compose with the system is refused with the reason.
  const bad = mine.replace('#trig', '#nosuch');
  await deploy.view.getByTestId('deploy-open-file-input').setInputFiles({ name: 'bad.usc', mimeType: 'text/plain', buffer: Buffer.from(bad) });
  await expect(deploy.view.getByTestId('deploy-open-problem')).toContainText('does not compose with composition/rndchain.usc');
  await expect(deploy.view.getByTestId('deploy-open-problem')).toContainText('nosuch');

  await page.reload();
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await deploy.show();
  await expect(deploy.binding('ptrig').getByTestId('deploy-binding-values')).toContainText('usec = 5000');
  await page.getByTestId('discard').click();
  await expect(deploy.binding('ptrig')).toHaveCount(0);
  await expect(page.getByTestId('dirty')).toHaveCount(0);
});
