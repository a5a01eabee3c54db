// Page object for the editor's deployment view (the side panel's Deploy tab).
import { expect, type Locator, type Page } from '@playwright/test';

export class DeployPage {
  readonly view: Locator;
  readonly form: Locator;

  constructor(readonly page: Page) {
    this.view = page.getByTestId('deploy-view');
    this.form = page.getByTestId('binding-form');
  }

  /** Shows the deploy tab of the side panel. */
  async show(): Promise<void> {
    await this.page.getByTestId('tab-deploy').click();
    await expect(this.view).toBeVisible();
  }

  candidate(trig: string): Locator {
    return this.view.locator(`[data-testid="trigger-candidate"][data-name="${trig}"]`);
  }

  binding(block: string): Locator {
    return this.view.locator(`[data-testid="deploy-binding"][data-block="${block}"]`);
  }

  /** A field of the binding form (a struct field by `field`). */
  field(key: string, field?: string): Locator {
    return this.form.locator(`[data-testid="deploy-field"][data-key="${key}"]${field === undefined ? '' : `[data-field="${field}"]`}`);
  }

  fieldProblem(key: string): Locator {
    return this.form.locator(`[data-testid="deploy-field-problem"][data-key="${key}"]`);
  }

  /** Opens the binding form of a candidate trig. */
  async startBinding(trig: string): Promise<void> {
    await this.candidate(trig).getByTestId('bind-trigger').click();
    await expect(this.form).toBeVisible();
  }

  /** Types values into the form: `period.usec`-style keys for struct fields; a select takes its option. */
  async fill(values: Readonly<Record<string, string>>): Promise<void> {
    for (const [k, v] of Object.entries(values)) {
      const [key, field] = k.split('.') as [string, string | undefined];
      const input = this.field(key, field);
      if ((await input.evaluate((e) => e.tagName)) === 'SELECT') await input.selectOption(v);
      else await input.fill(v);
    }
  }

  async submit(): Promise<void> {
    await this.form.getByTestId('binding-submit').click();
  }

  /** Clicks "Export deploy.usc" and saves the download to `file`. */
  async exportTo(file: string): Promise<void> {
    const [download] = await Promise.all([this.page.waitForEvent('download'), this.view.getByTestId('deploy-export').click()]);
    await download.saveAs(file);
  }
}
