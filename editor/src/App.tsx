// The editor's shell: the toolbar, the palette and the example list, the
// canvas of the document, the inspector, the source view and the problems
// panel, all reading one document store. A document autosaved in this
// browser is restored on load (ahead of the file the address names).
import wasmUri from 'wasmoon-lua5.1/dist/liblua5.1.wasm?url';
import { Canvas } from './components/Canvas/Canvas';
import { DeployMarks } from './components/DeployView/DeployMarks';
import { DeployView } from './components/DeployView/DeployView';
import { SidePanelTabs } from './components/DeployView/SidePanelTabs';
import { ErrorBoundary } from './components/ErrorBoundary/ErrorBoundary';
import { ExampleList } from './components/ExampleList/ExampleList';
import { Inspector } from './components/Inspector/Inspector';
import { Palette } from './components/Palette/Palette';
import { ProblemsPanel } from './components/ProblemsPanel/ProblemsPanel';
import { RefusalToast } from './components/RefusalToast/RefusalToast';
import { RemovedList } from './components/RemovedList/RemovedList';
import { SourceView } from './components/SourceView/SourceView';
import { Toolbar } from './components/Toolbar/Toolbar';
import { useDocument } from './hooks/useDocument';
import { useHashLocation } from './hooks/useHashLocation';
import { useUndoKeys } from './hooks/useUndoKeys';
import { useSelectionKeys } from './hooks/useSelectionKeys';
import { deployedCanvas } from './store/deployEditing';
import { createDocumentStore } from './store/documentStore';
import { httpFetchText } from './store/readFetched';

/** `work` after the next paint (a task queued from the frame's callback), or within 250 ms when no frame comes (a hidden tab). */
function afterPaint(work: () => void): void {
  let done = false;
  const once = (): void => {
    if (!done) {
      done = true;
      work();
    }
  };
  requestAnimationFrame(() => setTimeout(once, 0));
  setTimeout(once, 250);
}

const store = createDocumentStore({
  fetchText: httpFetchText(`${import.meta.env.BASE_URL}examples/`),
  catalogPath: 'catalog.json',
  wasmUri,
  storage: window.localStorage,
  // An edit is drawn first; the catalog checks (the problems panel, the inspector's flags) follow a frame later.
  defer: afterPaint,
});
// Before the first render, so the address does not open its file over the restored document.
const restoring = store.restoreSaved();

const STATUS_TEXT = { empty: 'no system opened', loading: 'reading…', ready: 'composed', failed: 'failed' } as const;

/** Where the document came from, when it is not a served file: a file from disk or a new system. */
function originText(origin: string): string {
  if (origin === '') return '(new) ';
  return origin.startsWith('local:') ? '(from disk) ' : '';
}

/** A document not from the served files has no address: the address is emptied so a reload does not open another file over it. */
function leaveAddress(): void {
  if (window.location.hash !== '') window.history.pushState(null, '', window.location.pathname + window.location.search);
}

/** Whether the document may be replaced: asks first while it has local changes (they would be lost with the autosave). */
function mayReplace(): boolean {
  const s = store.getState();
  return !s.dirty || window.confirm(`${s.root ?? 'The document'} has local changes; replace it and lose them?`);
}

/** A palette item added without a drop (placed by the layout); with nothing open, it starts a new system, as a drop does. */
function addFromPalette(item: { type: string } | { file: string }): void {
  const s = store.getState();
  if (s.document === undefined && s.status === 'empty') store.newSystem();
  if ('type' in item) store.apply({ kind: 'addBlock', type: item.type });
  else void store.mount(item.file);
}

export function App() {
  const doc = useDocument(store);
  const follow = useHashLocation(store, restoring);
  const openFile = (roots: readonly string[]): void => {
    if (mayReplace()) follow(roots);
  };
  useUndoKeys(store);
  useSelectionKeys(store);
  return (
    <div className="app">
      <header>
        <span>usc editor</span>
        <span className="doc-title" data-testid="status" data-status={doc.status}>
          {doc.root ?? ''} {doc.origin !== undefined && originText(doc.origin)}
          <em>{STATUS_TEXT[doc.status]}</em>
          {doc.flat && ` · ${doc.flat.blocks.length} blocks, ${doc.flat.connections.length} connections`}
          {doc.readOnly !== undefined && doc.status === 'ready' && (
            <em className="read-only" title={doc.readOnly}>
              {' '}
              · read-only
            </em>
          )}
        </span>
        <Toolbar doc={doc} store={store} leaveAddress={leaveAddress} mayReplace={mayReplace} />
      </header>
      <aside className="sidebar">
        <div className="sidebar-part">
          <Palette catalog={doc.catalog} onAdd={addFromPalette} />
        </div>
        <RemovedList root={doc.document?.root} onApply={(c) => store.apply(c)} />
        <div className="sidebar-part">
          <ExampleList opened={doc.roots} onOpen={openFile} />
        </div>
      </aside>
      <main>
        <div className="canvas">
          <ErrorBoundary resetKey={`${doc.opened}`}>
            <Canvas doc={deployedCanvas(doc)} store={store} />
            <DeployMarks doc={doc} />
          </ErrorBoundary>
          {doc.status === 'failed' && (
            <div className="canvas-message" data-testid="canvas-failed">
              {doc.root} could not be opened: see the problems below.
            </div>
          )}
          {doc.status === 'empty' && <div className="canvas-message hint">Open an example, or start a new system and drag blocks here from the palette.</div>}
          <RefusalToast refusal={doc.refusal} onClose={store.dismissRefusal} />
        </div>
        {doc.source && (
          <ErrorBoundary resetKey={`${doc.opened}`}>
            <SourceView at={doc.source} text={doc.texts[doc.source.file] ?? ''} onClose={() => store.showSource(undefined)} />
          </ErrorBoundary>
        )}
        <ProblemsPanel problems={doc.problems} onShow={store.showSource} />
      </main>
      <aside className="side-panel">
        <SidePanelTabs
          inspector={
            <ErrorBoundary resetKey={`${doc.opened}`}>
              <Inspector doc={doc} store={store} onShow={store.showSource} />
            </ErrorBoundary>
          }
          deploy={
            <ErrorBoundary resetKey={`${doc.opened}`}>
              <DeployView key={doc.opened} doc={doc} store={store} />
            </ErrorBoundary>
          }
        />
      </aside>
    </div>
  );
}
