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
}
