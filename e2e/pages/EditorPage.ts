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
}
