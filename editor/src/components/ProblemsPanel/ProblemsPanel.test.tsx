// @vitest-environment jsdom
// The problems panel over a real store: it lists the store's problems as
// the runtime prints them (errors as an alert, warnings as a status), a
// problem that names a line shows that line in the store's source view when
// clicked, and the panel follows the document (an edit that adds a
// problem, its undo).
import { act, cleanup, fireEvent, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { exampleStore, renderWithStore, type TestStore } from '../../test-support/storeHarness';
import { ProblemsPanel } from './ProblemsPanel';

afterEach(cleanup);

function panel(store: TestStore): void {
  renderWithStore(store, (doc) => <ProblemsPanel problems={doc.problems} onShow={store.showSource} />);
}

const shown = (): string[] => screen.queryAllByTestId('problem').map((li) => li.querySelector('code')?.textContent ?? '');

// Generous bounds: each test reads documents with the Lua VM, on a loaded machine.
describe('ProblemsPanel', { timeout: 60_000 }, () => {
  it('shows nothing for a model without problems, and the warning an edit adds, until it is undone', async () => {
    const store = await exampleStore('flat/random/system.usc');
    panel(store);
    expect(store.getState().problems).toEqual([]);
    expect(screen.queryByTestId('problems')).toBeNull();
    act(() => expect(store.apply({ kind: 'addBlock', type: 'ubx/pid', name: 'loose' })).toBeUndefined());
    const texts = store.getState().problems.map((p) => p.text);
    expect(texts).toEqual([
      expect.stringMatching(/warning: block 'loose' \(ubx\/pid\) is stepped by no trigger: no chain reached from a top-level trigger steps it$/),
    ]);
    expect(shown()).toEqual(texts);
    expect(screen.getByTestId('problems').getAttribute('role')).toBe('status');
    act(() => store.undo());
    expect(screen.queryByTestId('problems')).toBeNull();
  });

  it('shows the line a problem names when it is clicked', async () => {
    const store = await exampleStore('flat/random/system.usc');
    expect(store.apply({ kind: 'addBlock', type: 'ubx/pid', name: 'loose' })).toBeUndefined();
    panel(store);
    const [warning] = store.getState().problems;
    expect(warning?.file).toBe('flat/random/system.usc');
    expect(warning?.line).toEqual(expect.any(Number));
    fireEvent.click(screen.getByTitle('show this line'));
    expect(store.getState().source).toEqual({ file: warning?.file, line: warning?.line });
  });

  it('lists the error of a model that cannot be read, as an alert', async () => {
    const store = await exampleStore('flat/no-such-system.usc');
    panel(store);
    expect(store.getState().status).toBe('failed');
    expect(screen.getByTestId('problems').getAttribute('role')).toBe('alert');
    expect(shown()).toEqual(store.getState().problems.map((p) => p.text));
    expect(shown()[0]).toMatch(/flat\/no-such-system\.usc/);
  });
});
