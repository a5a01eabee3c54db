// editor-page.mjs: the editor's page benchmark (bench/cases/editor-scale.sh).
//   node editor-page.mjs URL SIZE...   (SIZE: leaf blocks of a generated system, 8 -> 1,000 blocks, 32 -> 4,000)
// Headless Chromium (Debian's, software rendering) at 1400x850 on the
// built editor served at URL. In one run: the empty editor's frame rate
// while panning (the baseline), then per generated system (bench/
// gen-editor-system.mjs, chosen with "Open file", its loads served by
// routing the page's requests): the time from choosing the file until every
// node is drawn (laid out by ELK, framed, each in the overview or in the
// minimap), the frame
// rate of panning and of wheel zoom at the opening view (every node in view)
// and their ratio to the empty editor's, a click on a block until the
// inspector shows it, one override typed in the inspector until the block
// shows it overridden, and undo until it does not. Times are taken in the
// page (from the input event to the next frame after the change shows).
// Prints JSON lines {"bench","metric","value","unit"}.
import { createRequire } from 'node:module';
import { generate } from './gen-editor-system.mjs';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

const [url, ...sizeArgs] = process.argv.slice(2);
if (url === undefined || sizeArgs.length === 0) {
  console.error('usage: node editor-page.mjs URL LEAF_BLOCKS...');
  process.exit(1);
}
// A figure not measured is null.
const emit = (metric, value, unit) =>
  console.log(JSON.stringify({ bench: 'editor-page', metric, value: Number.isFinite(value) ? Number(Number(value).toPrecision(4)) : null, unit }));
const log = (...a) => console.error('editor-page:', ...a);

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});

/** Frames drawn per second while `gesture` runs (counted by requestAnimationFrame in the page). */
async function fps(page, gesture) {
  await page.evaluate(() => {
    const w = window;
    w.__frames = 0;
    w.__counting = true;
    const tick = () => {
      if (!w.__counting) return;
      w.__frames++;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    w.__fpsStart = performance.now();
  });
  await gesture();
  return page.evaluate(() => {
    const w = window;
    w.__counting = false;
    return (w.__frames * 1000) / (performance.now() - w.__fpsStart);
  });
}

/** A point of the canvas pane with no node or edge under it (a drag there pans). */
async function emptyPanePoint(page) {
  return page.evaluate(() => {
    const pane = document.querySelector('.react-flow__pane');
    const r = pane.getBoundingClientRect();
    for (let fy = 0.5; fy < 0.98; fy += 0.02) {
      for (const fx of [0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.1, 0.9]) {
        const x = r.left + r.width * fx;
        const y = r.top + r.height * fy;
        if (document.elementFromPoint(x, y) === pane) return { x, y };
      }
    }
    throw new Error('no empty point on the canvas pane');
  });
}

const DURATION = 2500;
/** Pans by dragging the pane back and forth for DURATION ms, one move per frame at most. */
async function pan(page) {
  const at = await emptyPanePoint(page);
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  const t0 = Date.now();
  for (let i = 0; Date.now() - t0 < DURATION; i++) {
    const phase = i % 80;
    const dx = phase < 40 ? phase * 6 : (80 - phase) * 6;
    await page.mouse.move(at.x + dx - 120, at.y + dx / 3);
    await page.waitForTimeout(8);
  }
  await page.mouse.up();
}

/** Zooms by the wheel over the canvas, in and out, for DURATION ms. */
async function wheelZoom(page) {
  const box = await page.locator('.react-flow__pane').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  const t0 = Date.now();
  for (let i = 0; Date.now() - t0 < DURATION; i++) {
    await page.mouse.wheel(0, i % 20 < 10 ? -60 : 60);
    await page.waitForTimeout(8);
  }
}

/** Runs `act` and answers the ms from the page's next `event` (capture) until `shown()` holds, plus the frame after it. */
async function timed(page, event, shown, arg, act) {
  await page.evaluate(
    ({ event, shown, arg }) => {
      const w = window;
      w.__took = undefined;
      const check = new Function('arg', `return (${shown})(arg);`);
      const start = () => {
        window.removeEventListener(event, start, true);
        const t0 = performance.now();
        const poll = () => {
          if (check(arg)) requestAnimationFrame(() => (w.__took = performance.now() - t0));
          else setTimeout(poll, 0);
        };
        poll();
      };
      window.addEventListener(event, start, true);
    },
    { event, shown: shown.toString(), arg },
  );
  await act();
  await page.waitForFunction(() => window.__took !== undefined, undefined, { timeout: 60_000 });
  return page.evaluate(() => window.__took);
}

async function newPage() {
  const page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
  page.on('pageerror', (e) => log('page error:', e.message));
  await page.goto(url);
  await page.getByTestId('example-list').getByTestId('example-item').first().waitFor();
  return page;
}

// The baseline: the empty editor, panned as the systems are.
const empty = await newPage();
await empty.getByRole('button', { name: 'New system' }).click();
const emptyPan = await fps(empty, () => pan(empty));
const emptyZoom = await fps(empty, () => wheelZoom(empty));
await empty.close();
emit('empty_pan_fps', emptyPan, 'fps');
emit('empty_zoom_fps', emptyZoom, 'fps');
log(`empty editor: pan ${emptyPan.toFixed(1)} fps, zoom ${emptyZoom.toFixed(1)} fps`);

for (const arg of sizeArgs) {
  const leafBlocks = Number(arg);
  const name = `scale${leafBlocks}`;
  const g = generate(leafBlocks, name);
  const randoms = g.blocks - 156;
  const label = `${randoms}`;
  const page = await newPage();
  await page.route(`**/examples/${name}/**`, (route) => {
    const file = decodeURIComponent(new URL(route.request().url()).pathname).replace(/^.*\/examples\//, '');
    const text = g.files[file];
    return text === undefined ? route.fulfill({ status: 404, body: 'not found' }) : route.fulfill({ status: 200, contentType: 'text/plain', body: text });
  });
  // Every node: blocks and the 155 subsystem groups, all in the minimap, the layout done.
  const nodes = g.blocks + 155;
  const open = await timed(
    page,
    'change',
    (n) => {
      // Zoomed out, the overview draws the nodes in view (all of them, framed); else React Flow's minimap holds them all.
      const overview = document.querySelector('[data-testid="canvas-overview"]');
      const drawn = overview === null ? document.querySelectorAll('.react-flow__minimap-node').length : Number(overview.getAttribute('data-drawn'));
      return (
        drawn === n &&
        document.querySelector('[data-testid="layout-running"]') === null &&
        document.querySelector('[data-testid="status"]')?.getAttribute('data-status') === 'ready'
      );
    },
    nodes,
    () => page.getByTestId('open-file-input').setInputFiles({ name: `${name}.usc`, mimeType: 'text/plain', buffer: Buffer.from(g.files[`${name}.usc`]) }),
  );
  emit(`open_${label}_blocks_time`, open, 'ms');
  const drawn = await page.locator('.react-flow__node').count();
  const overview = await page.getByTestId('canvas-overview').count();
  log(
    `${label} blocks (${g.blocks} with trigs, ${g.connections} connections): every node drawn after ${open.toFixed(0)} ms (${overview > 0 ? 'as the overview' : `${drawn} of ${nodes} in the DOM`})`,
  );

  const panFps = await fps(page, () => pan(page));
  emit(`pan_${label}_blocks_fps`, panFps, 'fps');
  emit(`pan_${label}_blocks_vs_empty`, panFps / emptyPan, 'ratio');
  const zoomFps = await fps(page, () => wheelZoom(page));
  emit(`zoom_${label}_blocks_fps`, zoomFps, 'fps');
  emit(`zoom_${label}_blocks_vs_empty`, zoomFps / emptyZoom, 'ratio');
  log(
    `${label} blocks: pan ${panFps.toFixed(1)} fps (${(panFps / emptyPan).toFixed(2)}x), zoom ${zoomFps.toFixed(1)} fps (${(zoomFps / emptyZoom).toFixed(2)}x)`,
  );

  // A gesture that does not finish (a block not found, a change not shown within a minute) is reported with its
  // figures as null, the reason on stderr: the other sizes and benchmarks still run.
  try {
    // Zoomed in by the wheel: at the canvas's centre until blocks are drawn as such (zoom >= 0.35), then at the block
    // nearest to the centre until its labels read (zoom >= 1); that block is clicked.
    await page.getByRole('button', { name: 'Fit View' }).click();
    const pane = await page.locator('.react-flow__pane').boundingBox();
    const centre = { x: pane.x + pane.width / 2, y: pane.y + pane.height / 2 };
    const zoomTo = async (at, least) => {
      for (let i = 0; i < 80; i++) {
        const zoom = await page.evaluate(() => new DOMMatrix(getComputedStyle(document.querySelector('.react-flow__viewport')).transform).a);
        if (zoom >= least) return;
        const p = typeof at === 'function' ? await at() : at;
        await page.mouse.move(p.x, p.y);
        await page.mouse.wheel(0, -150);
        await page.waitForTimeout(30);
      }
    };
    await zoomTo(centre, 0.35);
    await page.getByTestId('canvas-overview').waitFor({ state: 'detached', timeout: 60_000 });
    await page.locator('[data-testid="block-node"]').first().waitFor({ timeout: 60_000 });
    const target = await page.evaluate(({ x, y }) => {
      let best;
      for (const b of document.querySelectorAll('[data-testid="block-node"]')) {
        const r = b.getBoundingClientRect();
        const d = (r.x + r.width / 2 - x) ** 2 + (r.y + r.height / 2 - y) ** 2;
        if (b.getAttribute('data-name').includes('/r') && (best === undefined || d < best.d)) best = { d, name: b.getAttribute('data-name') };
      }
      return best.name;
    }, centre);
    const block = page.locator(`[data-testid="block-node"][data-name="${target}"]`);
    await zoomTo(async () => {
      const r = await block.boundingBox();
      return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
    }, 1);
    const b = await block.boundingBox();
    const click = await timed(
      page,
      'pointerdown',
      (n) => document.querySelector('[data-testid="inspector"] h3')?.textContent?.includes(n) === true,
      target,
      () => page.mouse.click(b.x + b.width / 2, b.y + 12),
    );
    emit(`click_${label}_blocks_inspector_time`, click, 'ms');

    const field = page.locator('[data-testid="inspector"] [data-testid="config-row"][data-key="min_max_config"] input');
    await field.fill('{ min = 3, max = 7 }');
    const overridden = (n) => document.querySelector(`[data-testid="block-node"][data-name="${n}"]`)?.getAttribute('data-overridden') === 'true';
    const override = await timed(page, 'keydown', overridden, target, () => field.press('Enter'));
    emit(`override_${label}_blocks_time`, override, 'ms');
    await page.locator('.react-flow__pane').click({ position: { x: 5, y: 5 } });
    const undo = await timed(
      page,
      'keydown',
      (n) => document.querySelector(`[data-testid="block-node"][data-name="${n}"]`)?.getAttribute('data-overridden') === 'false',
      target,
      () => page.keyboard.press('Control+z'),
    );
    emit(`undo_${label}_blocks_time`, undo, 'ms');
    log(`${label} blocks: click to inspector ${click.toFixed(0)} ms, override ${override.toFixed(0)} ms, undo ${undo.toFixed(0)} ms`);
  } catch (e) {
    log(`${label} blocks: click, override and undo not measured: ${e instanceof Error ? e.message.split('\n')[0] : String(e)}`);
    for (const m of ['click_%_blocks_inspector_time', 'override_%_blocks_time', 'undo_%_blocks_time']) emit(m.replace('%', label), NaN, 'ms');
  }
  await page.close();
}
await browser.close();
