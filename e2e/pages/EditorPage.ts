// Page object for the editor: what the tests look at and click.
import { expect, type Locator, type Page } from '@playwright/test';

export class EditorPage {
  readonly exampleList: Locator;
  readonly status: Locator;
  readonly problems: Locator;
  readonly inspector: Locator;
  readonly blocks: Locator;
  readonly edges: Locator;
  readonly groups: Locator;
  readonly ends: Locator;
  readonly source: Locator;

  constructor(readonly page: Page) {
    this.exampleList = page.getByTestId('example-list');
    this.status = page.getByTestId('status');
    this.problems = page.getByTestId('problems');
    this.inspector = page.getByTestId('inspector');
    this.blocks = page.getByTestId('block-node');
    this.edges = page.locator('.react-flow__edge');
    this.groups = page.getByTestId('subsystem-node');
    this.ends = page.getByTestId('end-node');
    this.source = page.getByTestId('source-view');
  }

  /** Loads the editor and waits for the example list. */
  async open(): Promise<void> {
    await this.page.goto('/');
    await expect(this.exampleList.getByTestId('example-item').first()).toBeVisible();
  }

  /** Clicks an example in the sidebar and waits until it is read (composed or failed). */
  async openExample(name: string): Promise<void> {
    await this.exampleList.locator(`[data-name="${name}"]`).click();
    await expect(this.status).toHaveAttribute('data-status', /^(ready|failed)$/);
    await expect(this.status).toContainText(name);
  }

  /** Sets whether the folder's systems open with its deploy.usc merged over them. */
  async mergeDeploy(folder: string, on: boolean): Promise<void> {
    await this.exampleList.locator(`[data-testid="merge-deploy"][data-folder="${folder}"]`).setChecked(on);
  }

  block(name: string): Locator {
    return this.page.locator(`[data-testid="block-node"][data-name="${name}"]`);
  }

  /** A block a remove entry of the root takes away, drawn as removed. */
  removedBlock(name: string): Locator {
    return this.page.locator(`[data-testid="removed-node"][data-name="${name}"]`);
  }

  /** The edge of a connection, by its ends (null: an iblock end declared by type, e.g. an mqueue). */
  connection(src: string | null, tgt: string | null): Locator {
    return this.page.locator(`.react-flow__edge[aria-label="connection ${src ?? '-'} -> ${tgt ?? '-'}"]`);
  }

  /**
   * Clicks a connection where its own line is the topmost thing under the pointer (its middle may lie under another
   * edge or node): a point along its path found in the page, then a real click there.
   */
  async clickConnection(src: string | null, tgt: string | null, modifiers: ('Control' | 'Meta' | 'Shift')[] = []): Promise<void> {
    const point = await this.connection(src, tgt).evaluate((edge) => {
      const path = edge.querySelector('path.react-flow__edge-path');
      if (!(path instanceof SVGPathElement)) return undefined;
      const length = path.getTotalLength();
      const m = path.getScreenCTM();
      if (m === null) return undefined;
      // From the middle outwards, 5 % steps.
      for (const f of [0.5, 0.45, 0.55, 0.4, 0.6, 0.35, 0.65, 0.3, 0.7, 0.25, 0.75, 0.2, 0.8, 0.15, 0.85, 0.1, 0.9, 0.05, 0.95]) {
        const p = path.getPointAtLength(length * f);
        const x = m.a * p.x + m.c * p.y + m.e;
        const y = m.b * p.x + m.d * p.y + m.f;
        if (document.elementFromPoint(x, y)?.closest('.react-flow__edge') === edge) return { x, y };
      }
      return undefined;
    });
    if (point === undefined) throw new Error(`no point of connection ${src ?? '-'} -> ${tgt ?? '-'} is clear to click`);
    for (const k of modifiers) await this.page.keyboard.down(k);
    await this.page.mouse.click(point.x, point.y);
    for (const k of modifiers) await this.page.keyboard.up(k);
  }

  /** Clicks a subsystem's label (its middle, clear of its collapse toggle and its unmount button). */
  async clickGroup(path: string, modifiers: ('Control' | 'Meta' | 'Shift')[] = []): Promise<void> {
    const label = this.group(path).locator('.group-label').first();
    const box = await label.boundingBox();
    if (box === null) throw new Error(`no label of ${path}`);
    await label.click({ modifiers, position: { x: box.width / 2, y: box.height / 2 } });
  }

  group(path: string): Locator {
    return this.page.locator(`[data-testid="subsystem-node"][data-path="${path}"]`);
  }

  /** Collapses or expands the subsystem at `path`. */
  async toggle(path: string): Promise<void> {
    await this.group(path).getByTestId('subsystem-toggle').first().click();
  }

  configRow(key: string): Locator {
    return this.inspector.locator(`[data-testid="config-row"][data-key="${key}"]`);
  }

  /** Drags a block type from the palette onto the canvas at (x, y) of the canvas. */
  async dropBlock(type: string, x: number, y: number): Promise<void> {
    await this.page.locator(`[data-testid="palette-block"][data-type="${type}"]`).dragTo(this.page.getByTestId('canvas'), { targetPosition: { x, y } });
  }

  /** Drags an example system from the palette onto the canvas: mounted as a subsystem. */
  async dropSystem(file: string, x: number, y: number): Promise<void> {
    await this.page.locator(`[data-testid="palette-system"][data-file="${file}"]`).dragTo(this.page.getByTestId('canvas'), { targetPosition: { x, y } });
  }

  /** The canvas's "fit view" control: everything in sight. */
  async fitView(): Promise<void> {
    await this.page.locator('.react-flow__controls-fitview').click();
  }

  /** A port's handle on the canvas (`in:NAME` / `out:NAME`). */
  handle(block: string, handle: string): Locator {
    return this.block(block).locator(`[data-handle="${handle}"]`);
  }

  /** Drags from an output handle to an input handle, as a user connects two ports; `over` runs while the pointer is over the target. */
  async connect(src: [string, string], tgt: [string, string], over?: () => Promise<void>): Promise<void> {
    const from = await this.handle(src[0], `out:${src[1]}`).boundingBox();
    const to = await this.handle(tgt[0], `in:${tgt[1]}`).boundingBox();
    if (from === null || to === null) throw new Error(`no handle for ${src.join('.')} or ${tgt.join('.')}`);
    await this.page.mouse.move(from.x + from.width / 2, from.y + from.height / 2);
    await this.page.mouse.down();
    await this.page.mouse.move(to.x + to.width / 2, to.y + to.height / 2, { steps: 8 });
    if (over !== undefined) await over();
    await this.page.mouse.up();
  }

  /** Waits until the canvas's view stops moving (the framing of a document just opened is animated), so boxes read are where the nodes stay. */
  async steadyView(): Promise<void> {
    const viewport = this.page.locator('.react-flow__viewport');
    let last = '';
    await expect
      .poll(
        async () => {
          const now = (await viewport.getAttribute('style')) ?? '';
          const same = now === last;
          last = now;
          return same;
        },
        { intervals: [100] },
      )
      .toBe(true);
  }

  /** Pans the canvas by (dx, dy) screen pixels, dragging the empty pane from near its top-left corner (which must be empty). */
  async pan(dx: number, dy: number): Promise<void> {
    const at = await this.emptyPanePoint();
    await this.page.mouse.move(at.x, at.y);
    await this.page.mouse.down();
    await this.page.mouse.move(at.x + dx, at.y + dy, { steps: 8 });
    await this.page.mouse.up();
    await this.steadyView();
  }

  /** A point of the canvas near its top-left corner with nothing drawn under it (a drag there pans, it moves no node). */
  async emptyPanePoint(): Promise<{ x: number; y: number }> {
    return this.page.evaluate(() => {
      const pane = document.querySelector('.react-flow__pane');
      if (pane === null) throw new Error('no canvas pane');
      const r = pane.getBoundingClientRect();
      for (let y = r.top + 30; y < r.bottom - 30; y += 10) {
        for (let x = r.left + 30; x < r.left + r.width / 2; x += 10) if (document.elementFromPoint(x, y) === pane) return { x, y };
      }
      throw new Error('no empty point on the canvas');
    });
  }

  /** Shift+drags a selection box on the canvas around `names` (their bounding boxes, with a margin: `margin` px, and more, `after`, where the drag ends, since React Flow selects only what the box holds whole). */
  async boxSelect(names: readonly string[], margin = 6, after = 24): Promise<void> {
    await this.steadyView();
    const boxes = await Promise.all(names.map((n) => this.block(n).boundingBox()));
    if (boxes.some((b) => b === null)) throw new Error(`no block among ${names.join(', ')}`);
    const all = boxes as { x: number; y: number; width: number; height: number }[];
    const left = Math.min(...all.map((b) => b.x)) - margin;
    const top = Math.min(...all.map((b) => b.y)) - margin;
    const right = Math.max(...all.map((b) => b.x + b.width)) + after;
    const bottom = Math.max(...all.map((b) => b.y + b.height)) + after;
    await this.page.keyboard.down('Shift');
    await this.page.mouse.move(left, top);
    await this.page.mouse.down();
    await this.page.mouse.move(right, bottom, { steps: 10 });
    await this.page.mouse.up();
    await this.page.keyboard.up('Shift');
  }

  /** Ctrl+clicks a block: adds it to the selection or takes it out. */
  async ctrlClick(name: string): Promise<void> {
    await this.block(name).click({ modifiers: ['Control'] });
  }

  /** Drags a block by its header by (dx, dy) screen pixels (a selected block takes the rest of the selection along). */
  async dragBlock(name: string, dx: number, dy: number): Promise<void> {
    await this.steadyView();
    const box = await this.block(name).boundingBox();
    if (box === null) throw new Error(`no block ${name}`);
    const x = box.x + box.width / 2;
    const y = box.y + Math.min(12, box.height / 2);
    await this.page.mouse.move(x, y);
    await this.page.mouse.down();
    await this.page.mouse.move(x + dx, y + dy, { steps: 10 });
    await this.page.mouse.up();
  }

  /** Types a configuration value of the selected block into its inspector field and presses Enter. */
  async setConfig(key: string, value: string): Promise<void> {
    const input = this.configRow(key).getByTestId('config-input');
    await input.fill(value);
    await input.press('Enter');
  }

  /** Clicks an export button and saves the download to `file`. */
  async exportTo(button: 'export-usc' | 'export-flat', file: string): Promise<void> {
    const [download] = await Promise.all([this.page.waitForEvent('download'), this.page.getByTestId(button).click()]);
    await download.saveAs(file);
  }

  /**
   * The boxes (screen pixels) of the root-level nodes as React Flow draws them, by node id: the root's blocks, its
   * subsystems (the whole group) and the iblock end nodes (in the systems tested, all at the root).
   */
  async rootNodeBoxes(): Promise<{ id: string; x: number; y: number; width: number; height: number }[]> {
    await this.steadyView();
    const nodes = this.page.locator('.react-flow__node');
    const out: { id: string; x: number; y: number; width: number; height: number }[] = [];
    for (const node of await nodes.all()) {
      const id = (await node.getAttribute('data-id')) ?? '';
      const root = id.startsWith('end:') || ((id.startsWith('block:') || id.startsWith('group:')) && !id.includes('/'));
      const box = root ? await node.boundingBox() : null;
      if (box !== null) out.push({ id, ...box });
    }
    return out;
  }
}
