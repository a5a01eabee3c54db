// The layout as a reader sees it, by real gestures: on the robot example no
// port label runs into the one beside it, "· overridden" stays on its line
// above the first port row, and no connection crosses a block's header; a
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

  // "· overridden" on one line with where the block comes from, above the first port row.
  const mark = editor.block('basic/kin').getByTestId('overridden');
  await expect(mark).toBeVisible();
  const from = await editor.block('basic/kin').locator('.block-from').boundingBox();
  const firstPort = await editor.block('basic/kin').getByTestId('port').first().boundingBox();
  const markBox = await mark.boundingBox();
  if (from === null || firstPort === null || markBox === null) throw new Error('not drawn');
  expect(from.height).toBeLessThan(20);
  expect(markBox.y + markBox.height).toBeLessThanOrEqual(firstPort.y + 1);
  expect(overlaps(markBox, firstPort)).toBe(false);

  expect(await edgesOverHeaders(page)).toEqual([]);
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
