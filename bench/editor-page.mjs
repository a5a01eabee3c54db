// editor-page.mjs: the editor's page benchmark (bench/cases/editor-page.sh).
//   node editor-page.mjs URL SIZE...   (SIZE: leaf blocks of a generated system, 8 -> 1,000 blocks, 32 -> 4,000)
// Headless Chromium (Debian's, software rendering) at 1400x850 on the
// built editor served at URL. In one run: the empty editor's frame rate
// while panning and wheel-zooming (the baseline), then per generated system
// (bench/gen-editor-system.mjs, chosen with "Open file", its loads served by
// routing the page's requests): the time from choosing the file until every
// node is drawn (laid out by ELK, framed, each in the overview or in the
// minimap), the frame rate of panning and of wheel zoom at the opening view
// (every node in view) and their ratio to the empty editor's, a click on a
// block until the inspector shows it, one override typed in the inspector
// until the block shows it overridden, and undo until it does not. Times are
// taken in the page (from the input event to the next frame after the change
// shows).
// Prints JSON lines {"bench","metric","value","unit","reference","target","met","empty_pan_fps","empty_zoom_fps","load"}:
// each figure beside its target (issue #9), the empty editor's frame rates of
// the same run and the machine's load average when the system was opened.
// Every step has a bound (STEP_BOUNDS): one that does not finish within it is
// a line `editor-page: FAILED ...` on stderr and a null figure; the other
// steps and sizes still run. EDITOR_BENCH_PROFILE=DIR writes a Chrome CPU
// profile and a timeline trace of each timed step there (open them in
// Chrome's DevTools).
import { mkdirSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { loadavg } from 'node:os';
import path from 'node:path';
import { generate } from './gen-editor-system.mjs';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

const [url, ...sizeArgs] = process.argv.slice(2);
if (url === undefined || sizeArgs.length === 0) {
  console.error('usage: node editor-page.mjs URL LEAF_BLOCKS...');
  process.exit(1);
}
const log = (...a) => console.error('editor-page:', ...a);
const profileDir = process.env.EDITOR_BENCH_PROFILE;
if (profileDir !== undefined) mkdirSync(profileDir, { recursive: true });

/** The targets of issue #9 by metric kind and system size (random blocks): [comparison, bound]. */
const TARGETS = {
  open: { 1000: ['<', 1500], 4000: ['<', 3000] },
  click: { 1000: ['<', 50], 4000: ['<', 100] },
  override: { 1000: ['<', 100], 4000: ['<', 250] },
  undo: { 1000: ['<', 100], 4000: ['<', 250] },
  pan: { 1000: ['>=', 0.8], 4000: ['>=', 0.5] },
  zoom: { 1000: ['>=', 0.8], 4000: ['>=', 0.5] },
};
/** Generous bounds per step (ms): a step past it is reported as failed, not waited for. */
const STEP_BOUNDS = { open: 180_000, gesture: 240_000, click: 30_000, override: 30_000, undo: 30_000 };

let baseline = {};
/** One row; a figure not measured is null. `kind` and `size` name its target, if it has one. */
function emit(metric, value, unit, kind, size) {
  const reference =
    unit === 'ratio'
      ? `the empty editor's ${metric.startsWith('pan') ? 'pan' : 'zoom'} fps in the same run`
      : metric.startsWith('empty')
        ? 'absolute (the baseline of the ratios)'
        : unit === 'fps'
          ? 'absolute (the empty editor beside it: empty_pan_fps, empty_zoom_fps)'
          : 'absolute (the target beside it)';
  const row = { bench: 'editor-page', metric, value: Number.isFinite(value) ? Number(Number(value).toPrecision(4)) : null, unit, reference };
  const t = kind === undefined ? undefined : TARGETS[kind]?.[size];
  if (t !== undefined) {
    row.target = `${t[0]} ${t[1]}`;
    row.met = row.value !== null && (t[0] === '<' ? row.value < t[1] : row.value >= t[1]);
  }
  Object.assign(row, baseline);
  console.log(JSON.stringify(row));
}

/** Runs `fn` within `ms`; past it, or when it throws, logs a FAILED line and answers undefined. */
async function bounded(what, ms, fn) {
  let timer;
  try {
    return await Promise.race([
      fn(),
      new Promise((_, reject) => {
        timer = setTimeout(() => reject(new Error(`not done within ${ms / 1000} s`)), ms);
      }),
    ]);
  } catch (e) {
    log(`FAILED ${what}: ${e instanceof Error ? e.message.split('\n')[0] : String(e)}`);
    return undefined;
  } finally {
    clearTimeout(timer);
  }
}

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

/**
 * Runs `act` and answers the ms from the page's next `event` (capture) until `shown()` holds, plus the frame after it
 * (checked once per frame); `name`: the CPU profile's file name under EDITOR_BENCH_PROFILE.
 */
async function timed(page, event, shown, arg, act, bound, name) {
  const cdp = profileDir === undefined ? undefined : await page.context().newCDPSession(page);
  if (cdp !== undefined) {
    await browser.startTracing(page, { path: path.join(profileDir, `${name}.trace.json`), categories: ['devtools.timeline'] });
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
    await cdp.send('Profiler.start');
  }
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
          else requestAnimationFrame(poll);
        };
        poll();
      };
      window.addEventListener(event, start, true);
    },
    { event, shown: shown.toString(), arg },
  );
  await act();
  await page.waitForFunction(() => window.__took !== undefined, undefined, { timeout: bound, polling: 100 });
  if (cdp !== undefined) {
    await browser.stopTracing();
    const { profile } = await cdp.send('Profiler.stop');
    writeFileSync(path.join(profileDir, `${name}.cpuprofile`), JSON.stringify(profile));
    await cdp.detach();
  }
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

/** The viewport's zoom. */
const zoomOf = (page) => page.evaluate(() => new DOMMatrix(getComputedStyle(document.querySelector('.react-flow__viewport')).transform).a);

for (const arg of sizeArgs) {
  const leafBlocks = Number(arg);
  const name = `scale${leafBlocks}`;
  const g = generate(leafBlocks, name);
  const randoms = g.blocks - 156;
  const label = `${randoms}`;
  const load = loadavg()[0];
  baseline = { empty_pan_fps: Number(emptyPan.toFixed(1)), empty_zoom_fps: Number(emptyZoom.toFixed(1)), load: Number(load.toFixed(1)) };
  log(`${label} blocks: load average ${load.toFixed(1)} at the start`);
  const page = await newPage();
  await page.route(`**/examples/${name}/**`, (route) => {
    const file = decodeURIComponent(new URL(route.request().url()).pathname).replace(/^.*\/examples\//, '');
    const text = g.files[file];
    return text === undefined ? route.fulfill({ status: 404, body: 'not found' }) : route.fulfill({ status: 200, contentType: 'text/plain', body: text });
  });
  // Every node: blocks and the 155 subsystem groups, all in the minimap, the layout done.
  const nodes = g.blocks + 155;
  const open = await bounded(`${label} blocks: open (every node drawn)`, STEP_BOUNDS.open, () =>
    timed(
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
      STEP_BOUNDS.open,
      `open-${label}`,
    ),
  );
  emit(`open_${label}_blocks_time`, open, 'ms', 'open', randoms);
  if (open === undefined) {
    for (const m of ['pan_%_blocks_fps', 'zoom_%_blocks_fps']) emit(m.replace('%', label), NaN, 'fps');
    for (const m of ['pan_%_blocks_vs_empty', 'zoom_%_blocks_vs_empty']) emit(m.replace('%', label), NaN, 'ratio', m.slice(0, m.indexOf('_')), randoms);
    for (const m of ['click_%_blocks_inspector_time', 'override_%_blocks_time', 'undo_%_blocks_time'])
      emit(m.replace('%', label), NaN, 'ms', m.slice(0, m.indexOf('_')), randoms);
    await page.close();
    continue;
  }
  const overviewShown = await page.getByTestId('canvas-overview').count();
  const inDom = await page.locator('.react-flow__node').count();
  log(
    `${label} blocks (${g.blocks} with trigs, ${g.connections} connections): every node drawn after ${open.toFixed(0)} ms (${overviewShown > 0 ? 'as the overview' : `${inDom} of ${nodes} in the DOM`})`,
  );

  const panFps = await bounded(`${label} blocks: panning`, STEP_BOUNDS.gesture, () => fps(page, () => pan(page)));
  emit(`pan_${label}_blocks_fps`, panFps, 'fps');
  emit(`pan_${label}_blocks_vs_empty`, panFps / emptyPan, 'ratio', 'pan', randoms);
  const zoomFps = await bounded(`${label} blocks: wheel zoom`, STEP_BOUNDS.gesture, () => fps(page, () => wheelZoom(page)));
  emit(`zoom_${label}_blocks_fps`, zoomFps, 'fps');
  emit(`zoom_${label}_blocks_vs_empty`, zoomFps / emptyZoom, 'ratio', 'zoom', randoms);
  log(
    `${label} blocks: pan ${panFps?.toFixed(1)} fps (${(panFps / emptyPan).toFixed(2)}x), zoom ${zoomFps?.toFixed(1)} fps (${(zoomFps / emptyZoom).toFixed(2)}x)`,
  );

  // Zoomed in by one wheel turn as large as it takes (React Flow zooms by 2^(-deltaY * 0.002); in steps, each would draw
  // the nodes in view at the zooms between): at the canvas's centre to 0.4, where blocks are drawn as such (the centre
  // itself may lie between them), then at the ubx/random block nearest to the centre until its labels read (zoom >= 1);
  // that block is clicked.
  const target = await bounded(`${label} blocks: zooming in to a block`, STEP_BOUNDS.gesture, async () => {
    await page.getByRole('button', { name: 'Fit View' }).click();
    const zoomStart = Date.now();
    const pane = await page.locator('.react-flow__pane').boundingBox();
    const centre = { x: pane.x + pane.width / 2, y: pane.y + pane.height / 2 };
    const wheelTo = async (at, least) => {
      await page.mouse.move(at.x, at.y);
      for (let i = 0; ; i++) {
        const zoom = await zoomOf(page);
        if (zoom >= least) return;
        if (i === 20) throw new Error(`the zoom did not reach ${least} (it is ${zoom})`);
        await page.mouse.wheel(0, -Math.log2((least * 1.1) / zoom) / 0.002);
        await page.waitForFunction((z) => new DOMMatrix(getComputedStyle(document.querySelector('.react-flow__viewport')).transform).a !== z, zoom, {
          timeout: STEP_BOUNDS.gesture,
        });
      }
    };
    await wheelTo(centre, 0.4);
    await page.getByTestId('canvas-overview').waitFor({ state: 'detached', timeout: STEP_BOUNDS.gesture });
    await page.locator('[data-testid="block-node"]').first().waitFor({ timeout: STEP_BOUNDS.gesture });
    const name = await page.evaluate(({ x, y }) => {
      let best;
      for (const b of document.querySelectorAll('[data-testid="block-node"]')) {
        const r = b.getBoundingClientRect();
        const d = (r.x + r.width / 2 - x) ** 2 + (r.y + r.height / 2 - y) ** 2;
        if (b.getAttribute('data-name').includes('/r') && (best === undefined || d < best.d)) best = { d, name: b.getAttribute('data-name') };
      }
      return best?.name;
    }, centre);
    // At 4,000 blocks the view at the centre can hold only subsystems and trigs (the overview's centre is between them).
    if (name === undefined) throw new Error('no ubx/random block drawn in the view at zoom 0.4 about the centre');
    const r = await page.locator(`[data-testid="block-node"][data-name="${name}"]`).boundingBox();
    await wheelTo({ x: r.x + r.width / 2, y: r.y + r.height / 2 }, 1);
    log(`${label} blocks: zoomed in to block level after ${((Date.now() - zoomStart) / 1000).toFixed(1)} s (not a measured figure)`);
    return name;
  });
  const block = target === undefined ? undefined : page.locator(`[data-testid="block-node"][data-name="${target}"]`);
  const click =
    block === undefined
      ? undefined
      : await bounded(`${label} blocks: click until the inspector shows ${target}`, STEP_BOUNDS.click, async () => {
          const b = await block.boundingBox();
          return timed(
            page,
            'pointerdown',
            (n) => document.querySelector('[data-testid="inspector"] h3')?.textContent?.includes(n) === true,
            target,
            () => page.mouse.click(b.x + b.width / 2, b.y + 12),
            STEP_BOUNDS.click,
            `click-${label}`,
          );
        });
  emit(`click_${label}_blocks_inspector_time`, click, 'ms', 'click', randoms);
  const overridden = (n) => document.querySelector(`[data-testid="block-node"][data-name="${n}"]`)?.getAttribute('data-overridden') === 'true';
  const override =
    click === undefined
      ? undefined
      : await bounded(`${label} blocks: override until ${target} shows it`, STEP_BOUNDS.override, async () => {
          const field = page.locator('[data-testid="inspector"] [data-testid="config-row"][data-key="min_max_config"] input');
          await field.fill('{ min = 3, max = 7 }');
          return timed(page, 'keydown', overridden, target, () => field.press('Enter'), STEP_BOUNDS.override, `override-${label}`);
        });
  emit(`override_${label}_blocks_time`, override, 'ms', 'override', randoms);
  const undo =
    override === undefined
      ? undefined
      : await bounded(`${label} blocks: undo until ${target} is no longer overridden`, STEP_BOUNDS.undo, async () => {
          await page.locator('.react-flow__pane').click({ position: { x: 5, y: 5 } });
          return timed(
            page,
            'keydown',
            (n) => document.querySelector(`[data-testid="block-node"][data-name="${n}"]`)?.getAttribute('data-overridden') === 'false',
            target,
            () => page.keyboard.press('Control+z'),
            STEP_BOUNDS.undo,
            `undo-${label}`,
          );
        });
  emit(`undo_${label}_blocks_time`, undo, 'ms', 'undo', randoms);
  log(`${label} blocks: click to inspector ${click?.toFixed(0)} ms, override ${override?.toFixed(0)} ms, undo ${undo?.toFixed(0)} ms`);
  await page.close();
}
await browser.close();
