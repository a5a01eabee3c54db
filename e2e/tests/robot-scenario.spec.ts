// The design's scenario on the robot files, by gestures only (mouse and
// keyboard, no store calls): a new system; robot/robot_basic.usc dragged
// from the palette and mounted as `basic`; ubx/cart_trajgen (named cart_tj)
// and a trig added; basic/kin.msr_ee_pose -> cart_tj.msr_pos and
// cart_tj.cmd_vel -> basic/kin.cmd_ee_twist connected across the
// subsystem's boundary; basic/kin's model and a basic/robot_drv value
// overridden; an inherited block deleted (a remove entry), restored,
// undone, redone; the top trig's chain written in its schedule panel; a 1 kHz
// SCHED_FIFO ptrig bound in the Deploy tab with the end-effector pose
// exported to an mqueue; both files exported into a fresh folder outside
// examples/. There `ubx-launch -validate` exits 0, and a 2 s run moves the
// arm: the pose read with ubx-mq changes.
import { copyFileSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { DeployPage } from '../pages/DeployPage';
import { EditorPage } from '../pages/EditorPage';
import { examplesDir, launch, requireRuntime, runWatching } from '../pages/runtime';

// The root's override names its model relative to the root's file (an input file is read from the folder of the file
// that set it, composition-rules 4.9), and the model is laid beside the export: the folder runs wherever it is.
const MODEL = 'planar3.urdf';
// A pose of the planar arm's tool (z = 0.1, turned about z only) away from where init_jntpos puts it.
const WAYPOINT = '{ 0.6, 0.5, 0.1, 0, 0, 0.6052, 0.7961 }';

// Each phase is a step, so a run that stops names where. The limit is generous: on a loaded machine (load 20 on two
// cores) a gesture's answer takes seconds; every wait is for a state shown, a download or a process's end.
// Each phase is a step, so a run that stops names where. The limit is generous: on a loaded machine (load 20 on two
// cores) a gesture's answer takes seconds; every wait is for a state shown, a download or a process's end (the
// runtime's processes run asynchronously, with their own limits), never a fixed time.
test('the robot scenario by gestures: composed, overridden, scheduled, deployed, exported, validated and run', async ({ page }) => {
  test.setTimeout(300_000);
  requireRuntime();
  await page.setViewportSize({ width: 1400, height: 850 });
  const editor = new EditorPage(page);
  const deploy = new DeployPage(page);

  await test.step('a new system', async () => {
    await editor.open();
    await page.getByTestId('new-system').click();
    await expect(editor.status).toContainText('untitled.usc');
  });

  await test.step('robot_basic mounted from the palette, renamed basic in its inspector', async () => {
    await editor.dropSystem('robot/robot_basic.usc', 420, 40);
    await expect(editor.group('robot_basic')).toBeVisible();
    await editor.clickGroup('robot_basic');
    await expect(editor.inspector.getByTestId('rename-mount')).toHaveValue('robot_basic');
    await editor.inspector.getByTestId('rename-mount').fill('basic');
    await editor.inspector.getByTestId('rename-mount').press('Enter');
    await expect(editor.group('basic')).toBeVisible();
    await expect(editor.block('basic/kin')).toHaveAttribute('data-from', 'basic');
  });

  await test.step('the trajectory generator (selected when dropped: renamed cart_tj) and a trig', async () => {
    await editor.dropBlock('ubx/cart_trajgen', 40, 40);
    await expect(editor.inspector).toHaveAttribute('data-block', 'cart_trajgen');
    await editor.inspector.getByTestId('rename-input').fill('cart_tj');
    await editor.inspector.getByTestId('rename-input').press('Enter');
    await expect(editor.block('cart_tj')).toBeVisible();
    await editor.dropBlock('ubx/trig', 40, 330);
    await expect(editor.block('trig')).toBeVisible();
    await expect(page.getByTestId('layout-running')).toHaveCount(0);
    await editor.fitView();
    await editor.steadyView();
  });

  await test.step("across the subsystem's boundary, both ways", async () => {
    await editor.connect(['basic/kin', 'msr_ee_pose'], ['cart_tj', 'msr_pos']);
    await expect(editor.connection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos')).toBeVisible();
    await editor.connect(['cart_tj', 'cmd_vel'], ['basic/kin', 'cmd_ee_twist']);
    await expect(editor.connection('cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist')).toBeVisible();
    await expect(page.getByTestId('refusal')).toHaveCount(0);
  });

  await test.step("overrides of the subsystem's values, and the generator's waypoint", async () => {
    await editor.steadyView();
    await editor.block('basic/kin').click();
    await expect(editor.inspector).toHaveAttribute('data-block', 'basic/kin');
    await editor.setConfig('model', MODEL);
    await expect(editor.configRow('model').getByTestId('config-from')).toHaveText('set in root (override)');
    // basic/kin is selected, and the connections drawn into it cross basic/robot_drv: the block still takes the click.
    await editor.block('basic/robot_drv').click();
    await expect(editor.inspector).toHaveAttribute('data-block', 'basic/robot_drv');
    await editor.setConfig('max_jntvel', '1.2');
    await expect(editor.configRow('max_jntvel').getByTestId('config-from')).toHaveText('set in root (override)');
    await editor.block('cart_tj').click();
    await expect(editor.inspector).toHaveAttribute('data-block', 'cart_tj');
    await editor.setConfig('waypoints', WAYPOINT);
    // Set: the field shows the value as JSON.
    await expect(editor.configRow('waypoints').getByTestId('config-input')).toHaveValue('[0.6,0.5,0.1,0,0,0.6052,0.7961]');
    await expect(editor.configRow('waypoints').getByTestId('config-problem')).toHaveCount(0);
  });

  await test.step('an inherited block deleted (a remove entry), restored, undone (removed again), redone (restored again)', async () => {
    await editor.block('basic/trig').click();
    await expect(editor.inspector).toHaveAttribute('data-block', 'basic/trig');
    await page.keyboard.press('Delete');
    await expect(editor.removedBlock('basic/trig')).toBeVisible();
    const removedTrig = page.locator('[data-testid="removed-item"][data-label="block basic/trig"]');
    await removedTrig.getByRole('button', { name: 'restore' }).click();
    await expect(editor.block('basic/trig')).toBeVisible();
    await expect(removedTrig).toHaveCount(0);
    await page.keyboard.press('Control+z');
    await expect(editor.removedBlock('basic/trig')).toBeVisible();
    await page.keyboard.press('Control+Shift+z');
    await expect(editor.block('basic/trig')).toBeVisible();
    await expect(editor.removedBlock('basic/trig')).toHaveCount(0);
  });

  // By hand: the generator, then the subsystem's trig (the dataflow plugin would break the feedback loop the other way
  // round, with a warning).
  await test.step('the top trig scheduled by hand', async () => {
    await editor.block('trig').click();
    await expect(editor.inspector).toHaveAttribute('data-block', 'trig');
    const schedule = editor.inspector.getByTestId('schedule');
    await expect(schedule).toHaveAttribute('data-mode', 'hand');
    for (const [i, b] of ['cart_tj', 'basic/trig'].entries()) {
      await schedule.getByTestId('chain-add-block').selectOption(b);
      await schedule.getByTestId('chain-add').click();
      await expect(schedule.getByTestId('chain-entry')).toHaveCount(i + 1);
    }
    await expect(schedule.getByTestId('chain-entry')).toHaveText([/cart_tj/, /basic\/trig/]);
  });

  await test.step('deployment: a 1 kHz SCHED_FIFO ptrig stepping the trig, and the end-effector pose to an mqueue', async () => {
    await deploy.show();
    await deploy.startBinding('trig');
    await deploy.fill({ 'period.sec': '0', 'period.usec': '1000', sched_policy: 'SCHED_FIFO', sched_priority: '50' });
    await deploy.submit();
    await expect(deploy.binding('ptrig')).toContainText('ubx/ptrig');
    await deploy.view.getByTestId('deploy-export-src').selectOption('basic/kin.msr_ee_pose');
    await deploy.view.getByTestId('deploy-export-add').click();
    await expect(deploy.view.locator('[data-testid="deploy-export-port"][data-src="basic/kin.msr_ee_pose"]')).toBeVisible();
  });

  const dir = mkdtempSync(path.join(tmpdir(), 'usc-robot-'));
  await test.step('both files exported into a fresh folder outside examples/', async () => {
    expect(path.relative(examplesDir, dir).startsWith('..')).toBe(true);
    await editor.exportTo('export-usc', path.join(dir, 'untitled.usc'));
    await deploy.exportTo(path.join(dir, 'deploy.usc'));
    const system = readFileSync(path.join(dir, 'untitled.usc'), 'utf8');
    expect(system).toContain('basic = bd.load("robot/robot_basic.usc")');
    expect(system).toContain(`{ name = "basic/kin", config = { model = "${MODEL}" } }`);
    expect(system).toContain('{ src = "basic/kin.msr_ee_pose", tgt = "cart_tj.msr_pos" }');
    expect(system).toContain('{ src = "cart_tj.cmd_vel", tgt = "basic/kin.cmd_ee_twist" }');
    expect(system).toContain('{ name = "trig", config = { chain0 = { { b = "#cart_tj", num_steps = 1 }, { b = "#basic/trig", num_steps = 1 } } } }');
    expect(readFileSync(path.join(dir, 'deploy.usc'), 'utf8')).toContain('sched_policy = "SCHED_FIFO"');
    // The user's model, beside the file that names it.
    copyFileSync(path.join(examplesDir, 'robot/models/planar3.urdf'), path.join(dir, MODEL));
  });

  await test.step('ubx-launch -validate there exits 0', async () => {
    const validated = await launch(['-c', 'untitled.usc,deploy.usc', '-validate'], dir);
    expect(validated.stderr).toBe('');
    expect(validated.status).toBe(0);
  });

  await test.step('a 2 s run from that folder moves the arm: the end-effector pose read with ubx-mq changes', async () => {
    const run = await runWatching(dir, 'untitled.usc,deploy.usc', 2, 'basic/kin.msr_ee_pose');
    expect(run.stderr).toBe('');
    expect(run.status).toBe(0);
    const first = run.first as number[];
    const last = run.last as number[];
    expect(first).toHaveLength(7);
    expect(last).toHaveLength(7);
    // The tool moved towards the waypoint: more than 5 cm in the plane.
    expect(Math.hypot((last[0] ?? 0) - (first[0] ?? 0), (last[1] ?? 0) - (first[1] ?? 0))).toBeGreaterThan(0.05);
  });
});
