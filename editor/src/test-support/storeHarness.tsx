// Component tests' store: a real document store over the example files on
// disk (no browser, no server), and a component rendered with the store's
// state as the app renders it (re-rendered on every change), so a test acts
// on the component and asserts what the store then holds.
import { promises as fs } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { render, type RenderResult } from '@testing-library/react';
import type { ReactNode } from 'react';
import { useDocument } from '../hooks/useDocument';
import { createDocumentStore } from '../store/documentStore';
import type { DocumentState } from '../store/state';

const here = path.dirname(fileURLToPath(import.meta.url));
const examples = path.resolve(here, '../../../examples');
// Under jsdom the Lua VM's glue, seeing a `document`, takes the page's base address for its own file (to
// load Node's modules from and find its wasm): a base in its own folder, as if the page were served from there.
const wasmoon = path.resolve(here, '../../../node_modules/wasmoon-lua5.1/dist');
const wasmUri = path.join(wasmoon, 'liblua5.1.wasm');
function baseAtTheVm(): void {
  if (typeof document === 'undefined' || document.querySelector('base') !== null) return;
  const base = document.createElement('base');
  base.href = pathToFileURL(`${wasmoon}/index.js`).href;
  document.head.append(base);
}

export type TestStore = ReturnType<typeof createDocumentStore>;

/** A store reading the served tree from examples/ (with the catalog, loaded), with `open` already done when given. */
export async function exampleStore(open?: string): Promise<TestStore> {
  baseAtTheVm();
  const store = createDocumentStore({
    fetchText: (p) => fs.readFile(path.join(examples, p), 'utf8').catch(() => undefined),
    catalogPath: 'catalog.json',
    wasmUri,
  });
  if (open !== undefined) await store.open(open);
  else await caught(store, (s) => s.catalog !== undefined); // the store loads it for the palette at once
  return store;
}

/** Resolves once the store's state satisfies `ready` (an event the store sends, not a time). */
export function caught(store: TestStore, ready: (s: DocumentState) => boolean): Promise<void> {
  return new Promise((resolve) => {
    if (ready(store.getState())) return resolve();
    const stop = store.subscribe(() => {
      if (ready(store.getState())) {
        stop();
        resolve();
      }
    });
  });
}

function Subscribed({ store, view }: { store: TestStore; view: (doc: DocumentState) => ReactNode }) {
  return <>{view(useDocument(store))}</>;
}

/** Renders `view` of the store's state, re-rendered on each change of it. */
export function renderWithStore(store: TestStore, view: (doc: DocumentState) => ReactNode): RenderResult {
  return render(<Subscribed store={store} view={view} />);
}
