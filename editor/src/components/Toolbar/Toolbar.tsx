// The header's commands: a new system, opening the user's own .usc or
// catalog file, undo/redo, export (the root usc, or the flat JSON), and
// going back to the file the document came from; the dirty marker.
import { useRef, useState, type ChangeEvent } from 'react';
import { downloadText } from '../../download';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState, Download } from '../../store/state';

/** Reads the chosen file's text and hands it on; the input is emptied so the same file can be chosen again. */
function readChosen(then: (name: string, text: string) => void) {
  return (e: ChangeEvent<HTMLInputElement>): void => {
    const file = e.target.files?.[0];
    e.target.value = '';
    if (file !== undefined) void file.text().then((text) => then(file.name, text));
  };
}

/**
 * `leaveAddress`: called before a document that is no served file replaces
 * the opened one (the address no longer names it); `mayReplace`: whether the
 * opened one may be replaced (asked while it has local changes).
 */
export function Toolbar({
  doc,
  store,
  leaveAddress,
  mayReplace,
}: {
  doc: DocumentState;
  store: DocumentStore;
  leaveAddress: () => void;
  mayReplace: () => boolean;
}) {
  const system = useRef<HTMLInputElement>(null);
  const catalog = useRef<HTMLInputElement>(null);
  const exported = store.exportUsc();
  // The last export's input files, said until the next export (how to lay them out beside the download).
  const [laidOut, setLaidOut] = useState<Download | undefined>(undefined);
  return (
    <nav className="toolbar" aria-label="document">
      <button
        type="button"
        onClick={() => {
          if (mayReplace()) {
            leaveAddress();
            store.newSystem();
          }
        }}
        data-testid="new-system"
      >
        New system
      </button>
      <button type="button" onClick={() => mayReplace() && system.current?.click()} data-testid="open-file">
        Open file
      </button>
      <input
        ref={system}
        type="file"
        accept=".usc,.json"
        hidden
        data-testid="open-file-input"
        onChange={readChosen((name, text) => {
          leaveAddress();
          void store.openLocal(name, text);
        })}
      />
      <button type="button" onClick={() => catalog.current?.click()} data-testid="open-catalog">
        Open catalog
      </button>
      <input
        ref={catalog}
        type="file"
        accept=".json"
        hidden
        data-testid="open-catalog-input"
        onChange={readChosen((name, text) => store.openCatalog(text, name))}
      />
      <span className="sep" />
      <button type="button" onClick={store.undo} disabled={!doc.canUndo} title="undo (Ctrl+Z)" data-testid="undo">
        Undo
      </button>
      <button type="button" onClick={store.redo} disabled={!doc.canRedo} title="redo (Ctrl+Shift+Z)" data-testid="redo">
        Redo
      </button>
      <span className="sep" />
      <button
        type="button"
        disabled={exported === undefined}
        onClick={() => {
          if (!exported) return;
          downloadText(exported);
          setLaidOut(exported.inputFiles === undefined ? undefined : exported);
        }}
        data-testid="export-usc"
        title="the root system as a .usc file, with its mounts, overrides and removes"
      >
        Export .usc
      </button>
      {laidOut?.inputFiles !== undefined && (
        <span className="export-layout" data-testid="export-layout" role="status">
          {laidOut.name} names input files relative to its folder; put beside it:{' '}
          {laidOut.inputFiles.map((f, i) => (
            <span key={f.path} data-testid="export-layout-file" data-path={f.path} data-served={f.served}>
              {i > 0 ? ', ' : ''}
              <code>{f.path}</code> (examples/{f.served})
            </span>
          ))}{' '}
          <button type="button" onClick={() => setLaidOut(undefined)} aria-label="dismiss">
            ×
          </button>
        </span>
      )}
      <button
        type="button"
        disabled={doc.flat === undefined}
        onClick={() => {
          const f = store.exportFlat();
          if (f) downloadText(f, 'application/json');
        }}
        data-testid="export-flat"
        title="the flat model (canonical JSON, as ubx-launch -flatten prints it)"
      >
        Export flat
      </button>
      {doc.dirty && (
        <>
          <span className="dirty" data-testid="dirty" title="local changes (autosaved in this browser)">
            ● modified
          </span>
          <button type="button" onClick={store.discardLocal} data-testid="discard">
            Discard local changes
          </button>
        </>
      )}
    </nav>
  );
}
