// Page object for the editor's shell: what the tests look at and click.
import type { Locator, Page } from '@playwright/test';

export class EditorPage {
  readonly exampleList: Locator;

  constructor(readonly page: Page) {
    this.exampleList = page.getByTestId('example-list');
  }

  async open(): Promise<void> {
    await this.page.goto('/');
  }
}
