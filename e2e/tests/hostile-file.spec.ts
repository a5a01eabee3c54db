// Hostile files opened in the built editor (issue 12): the usc reader runs
// in a Web Worker, so a file that runs to the time limit leaves the page
// responsive while it runs and is then reported at its line; the document
// being edited keeps its changes; a file refused by the step limit or with
// terminal escapes in its message is shown without the raw bytes, and the
// editor opens the next file as usual.
import { expect, test, type Page } from '@playwright/test';
import { DeployPage } from '../pages/DeployPage';
import { EditorPage } from '../pages/EditorPage';

// About 2 ms of C work (copying a megabyte) for each 4 counted instructions:
// only the clock stops it, at the reader's 10 s.
const SLOW = 'local s = ("x"):rep(1e6)\nfor i = 1, 1e7 do local t = s .. i end\n';

/** Milliseconds the page's thread takes to answer (a page blocked by the VM would take seconds). */
async function answerTime(page: Page): Promise<number> {
  const started = Date.now();
  await page.evaluate(() => document.title);
  return Date.now() - started;
}

test('a deploy file that runs to the time limit: the page answers meanwhile, the edited document keeps its changes', async ({ page }) => {
  test.setTimeout(60_000);
  const editor = new EditorPage(page);
  const deploy = new DeployPage(page);
  await editor.open();
  await editor.openExample('flat/pid/system.usc');
  await editor.block('y0').click();
  await page.keyboard.press('Delete');
  await expect(editor.block('y0')).toHaveCount(0);
  await expect(page.getByTestId('dirty')).toBeVisible();

  await deploy.show();
  await deploy.view.getByTestId('deploy-open-file-input').setInputFiles({ name: 'slow.usc', mimeType: 'text/plain', buffer: Buffer.from(SLOW) });
  // While the worker reads: the page answers, and its controls work.
  for (let i = 0; i < 3; i++) {
    expect(await answerTime(page)).toBeLessThan(2000);
    await page.getByTestId('tab-deploy').click();
  }
  await expect(deploy.view.getByTestId('deploy-open-problem')).toContainText("slow.usc:2: took longer than 10 s (the usc reader's time limit)", {
    timeout: 30_000,
  });
  // Nothing of the document was lost: the deletion is still there and undoes.
  await expect(page.getByTestId('dirty')).toBeVisible();
  await expect(editor.block('y0')).toHaveCount(0);
  await page.getByTestId('undo').click();
  await expect(editor.block('y0')).toBeVisible();
});

test('a file refused by the sandbox is reported without raw bytes; the next file opens as usual', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  const open = (name: string, text: string): Promise<void> =>
    page.getByTestId('open-file-input').setInputFiles({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });

  await open('loop.usc', 'local x = 0\nwhile true do x = x + 1 end\n');
  await expect(editor.status).toHaveAttribute('data-status', 'failed');
  await expect(editor.problems).toContainText('loop.usc:2: step limit exceeded (20000000 instructions)');

  await open('escapes.usc', 'error("\\27[31mred\\7")\n');
  await expect(editor.problems).toContainText('escapes.usc:1: \\027[31mred\\007');

  await open('find.usc', "local s = string.find(string.rep('a', 3e4), string.rep('a-', 6) .. 'b')\n");
  await expect(editor.problems).toContainText('find.usc:1: string.find: pattern too costly for the usc sandbox');

  await editor.openExample('flat/pid/system.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.block('y0')).toBeVisible();
});
