// An exported system runs where it is put (rule book 4.9): "Export .usc" of
// robot/robot_cart.usc writes its subsystem's load as a path in the served
// tree (found through UBX_USC_PATH) and says which input files the root
// names relatively (its override of the arm's model) to lay beside it. In a
// fresh folder outside examples/, without them -validate names the missing
// model at the line that set it; laid out as the export says, the system
// validates and runs from that folder.
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';
import { examplesDir, launch, requireRuntime } from '../pages/runtime';

test('the export of robot_cart.usc runs from the folder it was exported to, its model laid out as the export says', async ({ page }) => {
  requireRuntime();
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');

  const dir = mkdtempSync(path.join(tmpdir(), 'usc-export-'));
  expect(path.relative(examplesDir, dir).startsWith('..')).toBe(true);
  await editor.exportTo('export-usc', path.join(dir, 'robot_cart.usc'));
  expect(readFileSync(path.join(dir, 'robot_cart.usc'), 'utf8')).toContain('basic = bd.load("robot/robot_basic.usc")');

  const files = page.getByTestId('export-layout-file');
  await expect(files).toHaveCount(1);
  await expect(files.first()).toHaveAttribute('data-path', 'models/arm6.urdf');
  await expect(files.first()).toHaveAttribute('data-served', 'robot/models/arm6.urdf');

  // Not laid out yet: the model is looked for beside the export, and -validate says where it was set.
  const missing = await launch(['-c', 'robot_cart.usc', '-validate'], dir);
  expect(missing.status).toBe(1);
  expect(missing.stderr.split('\n')[0]).toMatch(
    /^robot_cart\.usc:\d+: block 'basic\/kin' \(ubx\/kinematics\): config 'model': cannot read file 'models\/arm6\.urdf'$/,
  );

  // Laid out as the export says.
  for (const f of await files.all()) {
    const at = path.join(dir, (await f.getAttribute('data-path')) ?? '');
    mkdirSync(path.dirname(at), { recursive: true });
    copyFileSync(path.join(examplesDir, (await f.getAttribute('data-served')) ?? ''), at);
  }
  const validated = await launch(['-c', 'robot_cart.usc', '-validate'], dir);
  expect(validated.stderr).toBe('');
  expect(validated.status).toBe(0);
  const run = await launch(['-c', 'robot_cart.usc', '-t', '1', '-a', 'name=p1,type=ubx/ptrig,tgt=trig,config={period={sec=0,usec=1000}}'], dir);
  expect(run.stderr).not.toContain('cannot open');
  expect(run.status).toBe(0);
});
