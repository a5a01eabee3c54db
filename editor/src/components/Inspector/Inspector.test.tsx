// @vitest-environment jsdom
// The inspector over a real store: typing a value sets it in the document
// (and the flat model), a value the catalog refuses shows the store's
// refusal and leaves the document as it was, input that is no value is
// refused before any command, and the clear button takes the value away.
import { cleanup, fireEvent, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { exampleStore, renderWithStore, type TestStore } from '../../test-support/storeHarness';
import { Inspector } from './Inspector';

afterEach(cleanup);

async function inspecting(block: string): Promise<TestStore> {
  const store = await exampleStore('flat/random/system.usc');
  store.select(block);
  renderWithStore(store, (doc) => <Inspector doc={doc} store={store} onShow={store.showSource} />);
  return store;
}

const flatConfig = (store: TestStore, block: string) => store.getState().flat?.configurations.find((c) => c.name === block)?.config;
const rootConfig = (store: TestStore, block: string) => store.getState().document?.root.configurations?.find((c) => c.name === block)?.config;

function type(label: string, text: string): void {
  const input = screen.getByLabelText(label);
  fireEvent.change(input, { target: { value: text } });
  fireEvent.keyDown(input, { key: 'Enter' });
}

// Generous bounds: each test reads documents with the Lua VM, on a loaded machine.
describe('Inspector', { timeout: 60_000 }, () => {
  it('shows the selected block and its values', async () => {
    await inspecting('rnd1');
    expect(screen.getByTestId('inspector-name').textContent).toBe('rnd1');
    expect((screen.getByLabelText('config min_max_config') as HTMLInputElement).value).toBe('{"max":1000000,"min":0}');
  });

  it('sets a typed value in the document, one undo step', async () => {
    const store = await inspecting('rnd1');
    type('config min_max_config', '{ min = 2, max = 7 }');
    expect(rootConfig(store, 'rnd1')).toEqual({ min_max_config: { min: 2, max: 7 } });
    expect(flatConfig(store, 'rnd1')).toEqual({ min_max_config: { min: 2, max: 7 } });
    expect(store.getState().refusal).toBeUndefined();
    expect(screen.queryByTestId('config-problem')).toBeNull();
    store.undo();
    expect(flatConfig(store, 'rnd1')).toEqual({ min_max_config: { min: 0, max: 1000000 } });
  });

  it('shows the refusal of a value the catalog refuses and keeps the document and the typed text', async () => {
    const store = await inspecting('rnd1');
    const before = store.getState().document;
    type('config min_max_config', '{ min = 2, mx = 7 }');
    const reason = "block 'rnd1' (ubx/random): config 'min_max_config': at mx: struct random_config has no field 'mx'";
    expect(store.getState().refusal?.reason).toBe(reason);
    expect(screen.getByTestId('config-problem').textContent).toBe(reason);
    expect(store.getState().document).toBe(before);
    expect((screen.getByLabelText('config min_max_config') as HTMLInputElement).value).toBe('{ min = 2, mx = 7 }');
    expect(store.getState().canUndo).toBe(false);
  });

  it('refuses text that is no value before any command reaches the store', async () => {
    const store = await inspecting('rnd1');
    const before = store.getState().document;
    type('config min_max_config', '{ min = ');
    expect(screen.getByTestId('config-problem').textContent).not.toBe('');
    expect(store.getState().document).toBe(before);
    expect(store.getState().refusal).toBeUndefined();
  });

  it('sets a config the block left at its default, and clears it again', async () => {
    const store = await inspecting('rnd1');
    type('config loglevel', '5');
    expect(rootConfig(store, 'rnd1')).toEqual({ min_max_config: { min: 0, max: 1000000 }, loglevel: 5 });
    fireEvent.click(screen.getByLabelText('clear loglevel'));
    expect(rootConfig(store, 'rnd1')).toEqual({ min_max_config: { min: 0, max: 1000000 } });
    expect(flatConfig(store, 'rnd1')?.['loglevel']).toBeUndefined();
  });
});
