// The read-only viewer: examples open from the sidebar, their flattened
// system is drawn, a block shows its configuration, failures are shown.
import { expect, test, type Page } from '@playwright/test';
import { EditorPage } from '../pages/EditorPage';

/** A Lua syntax error on line 3 (a missing comma), served in place of this example. */
const BROKEN = { path: 'flat/pid/system.usc', text: 'local bd = require("blockdiagram")\nreturn bd.system {\n  blocks = { { name = "a" type = "x" } },\n}\n' };

/** Opens the editor with BROKEN served by intercepting its fetch (no broken file in examples/). */
async function openBroken(page: Page): Promise<EditorPage> {
  await page.route(`**/examples/${BROKEN.path}`, (route) => route.fulfill({ status: 200, contentType: 'text/plain', body: BROKEN.text }));
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample(BROKEN.path);
  return editor;
}

test('the PID example shows its blocks and its connections', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('flat/pid/system.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.blocks).toHaveCount(6);
  for (const name of ['setpoint', 'controller', 'actuator', 'plant', 'trig', 'y0']) await expect(editor.block(name)).toBeVisible();
  await expect(editor.block('controller')).toContainText('ubx/pid');
  await expect(editor.block('controller').locator('[data-port="in:msr"]')).toBeVisible();
  await expect(editor.block('controller').locator('[data-port="out:out"]')).toBeVisible();
  await expect(editor.ends).toHaveCount(3);
  await expect(editor.edges).toHaveCount(10);
  await expect(editor.connection('plant.out', 'controller.msr')).toBeVisible();
  await expect(editor.connection('plant.out', null)).toBeVisible();
  await expect(editor.problems).toHaveCount(0);
});

test('a composition example shows its subsystems as groups and inherited blocks', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.groups).toHaveCount(6);
  await expect(editor.group('left')).toContainText('left');
  await expect(editor.group('left/a')).toBeVisible();
  const inherited = editor.block('left/a/rnd');
  await expect(inherited).toHaveAttribute('data-from', 'left/a');
  await expect(inherited).toContainText('from left/a');
  // The block is drawn inside its subsystem's group node.
  await expect(page.locator('.react-flow__node[data-id="block:left/a/rnd"]')).toBeVisible();
  const group = await page.locator('.react-flow__node[data-id="group:left/a"]').boundingBox();
  const block = await page.locator('.react-flow__node[data-id="block:left/a/rnd"]').boundingBox();
  expect(group && block && block.x >= group.x && block.y >= group.y && block.x + block.width <= group.x + group.width + 1).toBe(true);
});

test('clicking a block shows its type, configuration values and where they were set', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await editor.block('left/b/rnd').click();
  await expect(editor.inspector).toHaveAttribute('data-block', 'left/b/rnd');
  await expect(editor.inspector.getByTestId('inspector-type')).toContainText('ubx/random');
  await expect(editor.inspector.getByTestId('inspector-from')).toContainText('subsystem left/b (inherited)');
  const minMax = editor.configRow('min_max_config');
  await expect(minMax.getByTestId('config-input')).toHaveValue('{"max":199,"min":100}');
  await expect(minMax.getByTestId('config-from')).toHaveText('set in root (override)');
  await expect(editor.inspector.locator('[data-testid="port-row"][data-port="in:seed"]')).toContainText('unsigned int');

  await editor.block('left/a/rnd').click();
  await expect(editor.configRow('min_max_config').getByTestId('config-from')).toHaveText('set in left/a');
});

test('a file that fails to read shows FILE:LINE: message in the problems panel', async ({ page }) => {
  const editor = await openBroken(page);
  await expect(editor.status).toHaveAttribute('data-status', 'failed');
  await expect(editor.problems).toBeVisible();
  await expect(editor.problems.getByTestId('problem').first()).toContainText(/flat\/pid\/system\.usc:3: /);
  await expect(page.getByTestId('canvas-failed')).toBeVisible();
  await expect(editor.blocks).toHaveCount(0);
});

test('a bd.load of a missing file names the loading file and line', async ({ page }) => {
  await page.route('**/examples/composition/deep_mid.usc', (route) => route.fulfill({ status: 404, body: 'gone' }));
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'failed');
  await expect(editor.problems.getByTestId('problem').first()).toContainText(
    /^error composition\/deep_composition\.usc:\d+: cannot find usc file 'deep_mid\.usc'/,
  );
});

test('every example opens; all but the deploy-time files compose; the canvas reports nothing', async ({ page }) => {
  const complaints: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') complaints.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => complaints.push(`pageerror: ${e.message}`));
  const editor = new EditorPage(page);
  await editor.open();
  const names = await editor.exampleList.getByTestId('example-item').evaluateAll((els) => els.map((e) => e.getAttribute('data-name') ?? ''));
  expect(names).toContain('composition/rndchain.usc');
  expect(names).not.toContain('catalog.json');
  for (const name of names) {
    await editor.openExample(name);
    // deploy.usc binds an activity to a system (`-c system.usc,deploy.usc`): alone, its trig reference is unknown.
    // The out-of-tree block's system needs that block's own catalog (Open catalog), not in examples/catalog.json.
    if (name.endsWith('/deploy.usc') || name.startsWith('out-of-tree-block/')) {
      await expect(editor.problems.getByTestId('problem').first()).toContainText(`${name}:`);
    } else {
      await expect(editor.status, name).toHaveAttribute('data-status', 'ready');
      await expect(editor.blocks.first(), name).toBeVisible();
    }
  }
  expect(complaints).toEqual([]);
});

test('a subsystem collapses into one node and expands again', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.edges).toHaveCount(3);
  await editor.toggle('right');
  await expect(editor.group('right')).toHaveAttribute('data-collapsed', 'true');
  await expect(editor.group('right')).toContainText('4 blocks');
  await expect(editor.block('right/a/rnd')).toHaveCount(0);
  await expect(editor.group('right/a')).toHaveCount(0);
  // rnd -> right/rnd now ends at the collapsed group; right/rnd -> right/a/rnd is inside it.
  await expect(editor.edges).toHaveCount(2);
  await expect(editor.blocks).toHaveCount(6);
  await editor.toggle('right');
  await expect(editor.group('right')).toHaveAttribute('data-collapsed', 'false');
  await expect(editor.block('right/a/rnd')).toBeVisible();
  await expect(editor.edges).toHaveCount(3);
});

test('clicking a connection shows its ends, type and the system that declared it', async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('composition/deep_composition.usc');
  await editor.connection('left/rnd.rnd', 'left/a/rnd.seed').click();
  await expect(editor.inspector).toHaveAttribute('data-connection', 'left/rnd.rnd->left/a/rnd.seed');
  await expect(editor.inspector.getByTestId('inspector-type')).toHaveText('ubx/lfds_cyclic');
  await expect(editor.inspector.getByTestId('inspector-from')).toContainText('subsystem left (inherited)');
  await expect(editor.inspector.getByTestId('inspector-from')).toContainText('composition/deep_mid.usc:');
});

test('the address names the opened file: a link opens it, back goes to the one before', async ({ page }) => {
  const editor = new EditorPage(page);
  await page.goto('/#composition/rndchain.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.status).toContainText('composition/rndchain.usc');
  await expect(editor.block('link4/rnd')).toBeVisible();
  await editor.openExample('flat/pid/system.usc');
  await expect(page).toHaveURL(/#flat\/pid\/system\.usc$/);
  await page.goBack();
  await expect(editor.status).toContainText('composition/rndchain.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
});

test('a problem and a declaration show their line in the source view', async ({ page }) => {
  const editor = await openBroken(page);
  await editor.problems.getByTestId('problem').first().getByRole('button').click();
  await expect(editor.source).toHaveAttribute('data-file', 'flat/pid/system.usc');
  await expect(editor.source.getByTestId('source-line-current')).toHaveText('  blocks = { { name = "a" type = "x" } },');

  await page.unroute(`**/examples/${BROKEN.path}`);
  await editor.openExample('composition/deep_composition.usc');
  await expect(editor.source).toHaveCount(0);
  await editor.block('left/a/rnd').click();
  await editor.inspector.getByTestId('declared-at').click();
  await expect(editor.source).toHaveAttribute('data-file', 'composition/deep_leaf.usc');
  await expect(editor.source.getByTestId('source-line-current')).toContainText('name = "rnd"');
});

test("a folder's deploy.usc merges over its systems, as ubx-launch -c system.usc,deploy.usc", async ({ page }) => {
  const editor = new EditorPage(page);
  await editor.open();
  await editor.mergeDeploy('flat/pid', true);
  await editor.openExample('flat/pid/system.usc');
  await expect(editor.status).toHaveAttribute('data-status', 'ready');
  await expect(editor.status).toContainText('flat/pid/system.usc,flat/pid/deploy.usc');
  await expect(page).toHaveURL(/#flat\/pid\/system\.usc,flat\/pid\/deploy\.usc$/);
  await expect(editor.blocks).toHaveCount(7);
  await editor.block('ptrig').click();
  await expect(editor.configRow('sched_policy').getByTestId('config-input')).toHaveValue('SCHED_FIFO');
  await expect(editor.configRow('sched_policy').getByTestId('config-input')).toBeDisabled();
  await editor.mergeDeploy('flat/pid', false);
  await editor.openExample('flat/pid/system.usc');
  await expect(editor.blocks).toHaveCount(6);
});

test('a part that fails to draw shows the error in its place, not a blank page', async ({ page }) => {
  // Fault injection: the browser's scrollIntoView, which the source view calls, throws.
  await page.addInitScript(() => {
    Element.prototype.scrollIntoView = () => {
      throw new Error('injected scroll failure');
    };
  });
  const editor = await openBroken(page);
  await editor.problems.getByTestId('problem').first().getByRole('button').click();
  await expect(page.getByTestId('render-error')).toContainText('injected scroll failure');
  await expect(editor.status).toBeVisible();
  await expect(editor.exampleList).toBeVisible();
  await page.unroute(`**/examples/${BROKEN.path}`);
  await editor.openExample('flat/pid/system.usc');
  await expect(page.getByTestId('render-error')).toHaveCount(0);
  await expect(editor.blocks).toHaveCount(6);
});
