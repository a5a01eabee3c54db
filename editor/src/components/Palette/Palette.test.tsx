// @vitest-environment jsdom
// The palette over a real store, wired as the app wires it (an item added
// without a drop): the search narrows the block types and systems shown, a
// double click or Enter on a type adds a block of it (its module imported)
// to the document, one on a system mounts that file.
import { cleanup, fireEvent, screen, waitFor } from '@testing-library/react';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { exampleStore, renderWithStore, type TestStore } from '../../test-support/storeHarness';
import { Palette } from './Palette';

const served = ['catalog.json', 'flat/random/system.usc', 'flat/random/deploy.usc', 'flat/pid/system.usc'];

beforeEach(() => {
  vi.stubGlobal('fetch', async (url: string) =>
    url === '/examples/index.json' ? new Response(JSON.stringify(served)) : new Response('not found', { status: 404 }),
  );
});

/** How long a wait for the store may take (it ends at the event; this bounds it). */
const WAIT = { timeout: 30_000 };

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

/** The palette of a new system, its `onAdd` as App's: a block type is added, a file mounted. */
async function palette(): Promise<TestStore> {
  const store = await exampleStore();
  store.newSystem();
  await waitFor(() => expect(store.getState().document).toBeDefined(), WAIT);
  renderWithStore(store, (doc) => (
    <Palette catalog={doc.catalog} onAdd={(item) => ('type' in item ? store.apply({ kind: 'addBlock', type: item.type }) : void store.mount(item.file))} />
  ));
  return store;
}

const shownTypes = (): (string | null)[] => screen.queryAllByTestId('palette-block').map((e) => e.getAttribute('data-type'));

// Generous bounds: each test reads documents with the Lua VM, on a loaded machine.
describe('Palette', { timeout: 60_000 }, () => {
  it('lists the catalog types and the mountable systems, and the search narrows both', async () => {
    const store = await palette();
    const all = store.getState().catalog?.blocks.map((b) => b.type) ?? [];
    expect(new Set(shownTypes())).toEqual(new Set(all));
    await waitFor(
      () => expect(screen.getAllByTestId('palette-system').map((e) => e.getAttribute('data-file'))).toEqual(['flat/random/system.usc', 'flat/pid/system.usc']),
      WAIT,
    );
    fireEvent.change(screen.getByTestId('palette-search'), { target: { value: 'ubx/pid' } });
    expect(shownTypes()).toEqual(['ubx/pid']);
    expect(screen.queryAllByTestId('palette-system')).toEqual([]);
    fireEvent.change(screen.getByTestId('palette-search'), { target: { value: 'random/sys' } });
    expect(screen.getAllByTestId('palette-system').map((e) => e.getAttribute('data-file'))).toEqual(['flat/random/system.usc']);
  });

  it('adds a block of a type on a double click and on Enter, each with its module imported', async () => {
    const store = await palette();
    fireEvent.change(screen.getByTestId('palette-search'), { target: { value: 'ubx/pid' } });
    fireEvent.doubleClick(screen.getByTestId('palette-block'));
    fireEvent.keyDown(screen.getByTestId('palette-block'), { key: 'Enter' });
    const root = store.getState().document?.root;
    expect(root?.blocks?.map((b) => b.type)).toEqual(['ubx/pid', 'ubx/pid']);
    expect(new Set(root?.blocks?.map((b) => b.name)).size).toBe(2);
    expect(root?.imports).toContain('pid');
    expect(store.getState().flat?.blocks.map((b) => b.type)).toEqual(['ubx/pid', 'ubx/pid']);
  });

  it('mounts a system on a double click', async () => {
    const store = await palette();
    const item = await screen.findByText('flat/random/system.usc', {}, WAIT);
    fireEvent.doubleClick(item);
    await waitFor(() => expect(store.getState().flat?.blocks.map((b) => b.name)).toContain('system/rnd1'), WAIT);
    const mounts = store.getState().document?.root.subsystems;
    expect(mounts).toEqual({ system: { load: 'flat/random/system.usc' } });
  });
});
