// The layout as a reader sees it, by real gestures: on the robot example no
// port label runs into the one beside it or out of its block, "· overridden"
// stays on its line above the first port row, no connection crosses a
// block's header, no two connections run along each other (each one takes
// a click), and no connection covers a block: a block under a connection's
// line, with the block at its other end selected, takes the click; a
// generated 4,000-block system (bench/gen-editor-system.mjs, opened with
// "Open file") shows a spinner while ELK lays it out, and "fit view" then
// shows every one of its nodes.
import { expect, test, type Page } from '@playwright/test';
// @ts-expect-error: a plain JavaScript module of the benchmark, without types
import { generate } from '../../bench/gen-editor-system.mjs';
import { EditorPage } from '../pages/EditorPage';

type Rect = { x: number; y: number; width: number; height: number };
const overlaps = (a: Rect, b: Rect): boolean => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

/** Every pair of port labels of one block that overlap on screen, as `block: a / b`. */
async function overlappingLabels(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const out: string[] = [];
    for (const block of Array.from(document.querySelectorAll('[data-testid="block-node"]'))) {
      const labels = Array.from(block.querySelectorAll('[data-testid="port"]')).map((l) => ({
        name: l.getAttribute('data-port') ?? '',
        r: l.getBoundingClientRect(),
      }));
      const box = block.getBoundingClientRect();
      for (const l of labels)
        if (l.r.left < box.left || l.r.right > box.right || l.r.top < box.top || l.r.bottom > box.bottom)
          out.push(`${block.getAttribute('data-name')}: ${l.name} out of the block`);
      labels.forEach((a, i) =>
        labels.slice(i + 1).forEach((b) => {
          if (a.r.left < b.r.right && b.r.left < a.r.right && a.r.top < b.r.bottom && b.r.top < a.r.bottom)
            out.push(`${block.getAttribute('data-name')}: ${a.name} / ${b.name}`);
        }),
      );
    }
    return out;
  });
}

/** Every connection that passes through the header (name, type, origin) of a block, as `connection ... over BLOCK`. */
async function edgesOverHeaders(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const headers = Array.from(document.querySelectorAll('[data-testid="block-node"]')).map((b) => {
      const r = b.getBoundingClientRect();
      const from = b.querySelector('.block-from') ?? b.querySelector('.block-type') ?? b;
      return { name: b.getAttribute('data-name') ?? '', left: r.left, right: r.right, top: r.top, bottom: from.getBoundingClientRect().bottom };
    });
    const out = new Set<string>();
    for (const edge of Array.from(document.querySelectorAll('.react-flow__edge'))) {
      const path = edge.querySelector('path.react-flow__edge-path') as SVGPathElement | null;
      const ctm = path?.getScreenCTM();
      if (path === null || ctm == null) continue;
      const length = path.getTotalLength();
      for (let d = 0; d <= length; d += 3) {
        const p = new DOMPoint(path.getPointAtLength(d).x, path.getPointAtLength(d).y).matrixTransform(ctm);
        for (const h of headers)
          if (p.x > h.left + 1 && p.x < h.right - 1 && p.y > h.top + 1 && p.y < h.bottom - 1) out.add(`${edge.getAttribute('aria-label')} over ${h.name}`);
      }
    }
    return [...out];
  });
}

/**
 * Every pair of connections whose lines run along each other (within 4 px) for more than 20 px, as `a / b` (their
 * ends, where lines of one port meet, left out): a click there reaches only the one drawn last.
 */
async function edgesAlongEachOther(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const lines = Array.from(document.querySelectorAll('.react-flow__edge'))
      .filter((e) => (e.getAttribute('aria-label') ?? '').startsWith('connection '))
      .map((edge) => {
        const path = edge.querySelector('path.react-flow__edge-path') as SVGPathElement;
        const ctm = path.getScreenCTM() as DOMMatrix;
        const length = path.getTotalLength();
        const points: DOMPoint[] = [];
        for (let d = 12; d <= length - 12; d += 2) points.push(new DOMPoint(path.getPointAtLength(d).x, path.getPointAtLength(d).y).matrixTransform(ctm));
        return { name: edge.getAttribute('aria-label') ?? '', points };
      });
    const out: string[] = [];
    lines.forEach((a, i) =>
      lines.slice(i + 1).forEach((b) => {
        let run = 0;
        let longest = 0;
        for (const p of a.points) {
          run = b.points.some((q) => Math.hypot(p.x - q.x, p.y - q.y) < 4) ? run + 2 : 0;
          longest = Math.max(longest, run);
        }
        if (longest > 20) out.push(`${a.name} / ${b.name} (${longest} px)`);
      }),
    );
    return out;
  });
}

/** Every block some point of which (on a 4 px grid) is covered by a connection's line or its hit area, as `block by EDGE`. */
async function coveredBlocks(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const out: string[] = [];
    for (const b of Array.from(document.querySelectorAll('[data-testid="block-node"]'))) {
      const r = b.getBoundingClientRect();
      search: for (let y = r.top + 2; y < r.bottom - 2; y += 4)
        for (let x = r.left + 2; x < r.right - 2; x += 4) {
          const edge = document.elementFromPoint(x, y)?.closest('.react-flow__edge');
          if (edge === null || edge === undefined) continue;
          out.push(`${b.getAttribute('data-name')} by ${edge.getAttribute('aria-label')}`);
          break search;
        }
    }
    return out;
  });
}

test('on the robot example no label runs into another, "overridden" stays on its line, no connection crosses a header', async ({ page }) => {
  await page.setViewportSize({ width: 1400, height: 850 });
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await expect(page.getByTestId('layout-running')).toHaveCount(0);
  await expect(editor.block('basic/kin')).toBeVisible();
  await editor.steadyView();
  // kin has inputs and outputs on the same rows (msr_jntpos beside msr_ee_pose).
  await expect(editor.block('basic/kin').locator('[data-port="in:msr_jntpos"]')).toBeVisible();
  await expect(editor.block('basic/kin').locator('[data-port="out:msr_ee_pose"]')).toBeVisible();
  expect(await overlappingLabels(page)).toEqual([]);

  // "· overridden" on one line with where the block comes from, above the first port row, on every block that has it.
  for (const name of ['basic/kin', 'basic/robot_drv']) {
    const mark = editor.block(name).getByTestId('overridden');
    await expect(mark).toBeVisible();
    const from = await editor.block(name).locator('.block-from').boundingBox();
    const firstPort = await editor.block(name).getByTestId('port').first().boundingBox();
    const markBox = await mark.boundingBox();
    if (from === null || firstPort === null || markBox === null) throw new Error(`${name} not drawn`);
    expect(from.height).toBeLessThan(20);
    expect(markBox.y + markBox.height).toBeLessThanOrEqual(firstPort.y + 1);
    expect(overlaps(markBox, firstPort)).toBe(false);
  }

  expect(await edgesOverHeaders(page)).toEqual([]);
  // The two loops back (kin to robot_drv inside basic, cart_tj to kin across it) run apart: each takes its own click.
  expect(await edgesAlongEachOther(page)).toEqual([]);
  for (const [src, tgt] of [
    ['basic/kin.cmd_jntvel', 'basic/robot_drv.cmd_jntvel'],
    ['cart_tj.cmd_vel', 'basic/kin.cmd_ee_twist'],
    ['basic/kin.msr_ee_pose', 'cart_tj.msr_pos'],
  ] as const) {
    await editor.clickConnection(src, tgt);
    await expect(editor.inspector).toHaveAttribute('data-connection', `${src}->${tgt}`);
  }
});

test('no connection covers a block: one moved under a connection takes the click, also with the other end selected', async ({ page }) => {
  await page.setViewportSize({ width: 1400, height: 850 });
  const editor = new EditorPage(page);
  await editor.open();
  await editor.openExample('robot/robot_cart.usc');
  await expect(page.getByTestId('layout-running')).toHaveCount(0);
  await editor.steadyView();
  // The root's trig dragged (by its header) so that its middle lies on the middle of the connection from basic/kin,
  // which is nested in a subsystem, to cart_tj.
  const edge = editor.connection('basic/kin.msr_ee_pose', 'cart_tj.msr_pos');
  const middleOf = (): Promise<{ x: number; y: number }> =>
    edge.evaluate((e) => {
      const path = e.querySelector('path.react-flow__edge-path') as SVGPathElement;
      const p = path.getPointAtLength(path.getTotalLength() / 2);
      const q = new DOMPoint(p.x, p.y).matrixTransform(path.getScreenCTM() as DOMMatrix);
      return { x: q.x, y: q.y };
    });
  const before = await middleOf();
  const trig = await editor.block('trig').boundingBox();
  if (trig === null) throw new Error('trig not drawn');
  await editor.dragBlock('trig', before.x - (trig.x + trig.width / 2), before.y - (trig.y + trig.height / 2));
  await editor.steadyView();
  // Where the line is now (the other nodes may have moved a little): inside trig's box, away from its border.
  let middle = before;
  await expect
    .poll(async () => {
      middle = await middleOf();
      const b = await editor.block('trig').boundingBox();
      return b !== null && middle.x > b.x + 20 && middle.x < b.x + b.width - 20 && middle.y > b.y + 20 && middle.y < b.y + b.height - 20;
    })
    .toBe(true);
  await editor.block('basic/kin').click();
  await expect(editor.inspector).toHaveAttribute('data-block', 'basic/kin');
  expect(await coveredBlocks(page)).toEqual([]);
  await page.mouse.click(middle.x, middle.y);
  await expect(editor.inspector).toHaveAttribute('data-block', 'trig');
  expect(await coveredBlocks(page)).toEqual([]);
});

test('a 4,000-block system is laid out in the background behind a spinner; fit view shows every node', async ({ page }) => {
  test.setTimeout(120_000);
  await page.setViewportSize({ width: 1400, height: 850 });
  const g = generate(32, 'scale_fit') as { files: Record<string, string>; blocks: number };
  await page.route('**/examples/scale_fit/**', (route) => {
    const file = decodeURIComponent(new URL(route.request().url()).pathname).replace(/^.*\/examples\//, '');
    const text = g.files[file];
    return text === undefined ? route.fulfill({ status: 404, body: 'not found' }) : route.fulfill({ status: 200, contentType: 'text/plain', body: text });
  });
  const editor = new EditorPage(page);
  await editor.open();
  await page
    .getByTestId('open-file-input')
    .setInputFiles({ name: 'scale_fit.usc', mimeType: 'text/plain', buffer: Buffer.from(g.files['scale_fit.usc'] as string) });
  await expect(page.getByTestId('layout-running')).toBeVisible({ timeout: 60_000 });
  await expect(page.getByTestId('layout-running')).toHaveCount(0, { timeout: 60_000 });
  await expect(editor.status).toContainText(`${g.blocks} blocks`);
  // Every block and the 155 subsystem groups.
  const nodes = g.blocks + 155;
  const overview = page.getByTestId('canvas-overview');
  await expect(overview).toHaveAttribute('data-nodes', String(nodes));
  // Panned away, then framed again by the control.
  await editor.pan(400, 300);
  await expect(overview).not.toHaveAttribute('data-drawn', String(nodes));
  await page.getByRole('button', { name: 'Fit View' }).click();
  await expect(overview).toHaveAttribute('data-drawn', String(nodes));
});
