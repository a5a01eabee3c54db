// The editor's shell: the example list, the canvas of the opened document,
// the inspector, the source view and the problems panel, all reading one
// document store.
import wasmUri from 'wasmoon/dist/glue.wasm?url';
import { Canvas } from './components/Canvas/Canvas';
import { ErrorBoundary } from './components/ErrorBoundary/ErrorBoundary';
import { ExampleList } from './components/ExampleList/ExampleList';
import { Inspector } from './components/Inspector/Inspector';
import { ProblemsPanel } from './components/ProblemsPanel/ProblemsPanel';
import { SourceView } from './components/SourceView/SourceView';
import { useDocument } from './hooks/useDocument';
import { useHashLocation } from './hooks/useHashLocation';
import { createDocumentStore } from './store/documentStore';
import { httpFetchText } from './store/readFetched';

const store = createDocumentStore({
  fetchText: httpFetchText(`${import.meta.env.BASE_URL}examples/`),
  catalogPath: 'catalog.json',
  wasmUri,
});

const STATUS_TEXT = { empty: 'no system opened', loading: 'reading…', ready: 'composed', failed: 'failed' } as const;

export function App() {
  const doc = useDocument(store);
  const openFile = useHashLocation(store);
  return (
    <div className="app">
      <header>
        <span>usc editor</span>
        <span className="doc-title" data-testid="status" data-status={doc.status}>
          {doc.root ?? ''} <em>{STATUS_TEXT[doc.status]}</em>
          {doc.flat && ` · ${doc.flat.blocks.length} blocks, ${doc.flat.connections.length} connections`}
        </span>
      </header>
      <aside className="sidebar">
        <ExampleList opened={doc.roots} onOpen={openFile} />
      </aside>
      <main>
        <div className="canvas">
          <ErrorBoundary resetKey={doc.root ?? ''}>
            <Canvas doc={doc} store={store} />
          </ErrorBoundary>
          {doc.status === 'failed' && (
            <div className="canvas-message" data-testid="canvas-failed">
              {doc.root} could not be opened: see the problems below.
            </div>
          )}
        </div>
        {doc.source && (
          <ErrorBoundary resetKey={doc.root ?? ''}>
            <SourceView at={doc.source} text={doc.texts[doc.source.file] ?? ''} onClose={() => store.showSource(undefined)} />
          </ErrorBoundary>
        )}
        <ProblemsPanel problems={doc.problems} onShow={store.showSource} />
      </main>
      <aside className="side-panel">
        <ErrorBoundary resetKey={doc.root ?? ''}>
          <Inspector doc={doc} onShow={store.showSource} />
        </ErrorBoundary>
      </aside>
    </div>
  );
}
