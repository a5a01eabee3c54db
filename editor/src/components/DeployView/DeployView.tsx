// The deployment view: the trigger candidates of the composed system (the
// top of each schedule) and the active triggers the deploy document binds
// to them, with a form to bind, change and unbind one, the ports exported
// at deploy time, the deploy document's own problems, opening a deploy
// file, exporting deploy.usc and drawing the merge on the canvas. Every
// change is a deploy command of the store (undoable, autosaved).
import { findBlockType, hasAttr, luaValue, portShape, type Catalog, type ConfigMap, type FlatModel } from '@usc/shared-schema';
import { useRef, useState, type ChangeEvent } from 'react';
import { downloadText } from '../../download';
import { deployViewOf, type DeployEditing } from '../../store/deployEditing';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState } from '../../store/state';
import { BindingForm } from './BindingForm';
import { ProblemNote } from './ProblemNote';
import './deployView.css';

/** The output ports of a flat model's blocks (`block.port`), as the catalog has them. */
function outputPorts(flat: FlatModel, catalog: Catalog | undefined): string[] {
  if (catalog === undefined) return [];
  return flat.blocks.flatMap((b) => {
    const proto = findBlockType(catalog, b.type);
    const config = flat.configurations.find((c) => c.name === b.name)?.config;
    return (proto?.ports ?? []).filter((p) => portShape(p, 'out', config) !== undefined).map((p) => `${b.name}.${p.name}`);
  });
}

const valueSummary = (config: ConfigMap): string =>
  Object.entries(config)
    .map(([k, v]) => `${k} = ${typeof v === 'string' ? v : luaValue(v)}`)
    .join(', ');

type Editing = { trig: string } | { block: string } | undefined;

export function DeployView({ doc, store }: { doc: DocumentState; store: DocumentStore & DeployEditing }) {
  const [editing, setEditing] = useState<Editing>(undefined);
  const [exportSrc, setExportSrc] = useState('');
  const [openProblem, setOpenProblem] = useState<string | undefined>(undefined);
  const file = useRef<HTMLInputElement>(null);
  const view = deployViewOf(doc);
  if (doc.document === undefined || view === undefined) {
    return (
      <div className="deploy-view" data-testid="deploy-view">
        <h2>Deployment</h2>
        <p className="hint">{doc.readOnly ?? 'Open a system (or start one) to bind its triggers to threads at deploy time.'}</p>
      </div>
    );
  }
  const activeTypes = (doc.catalog?.blocks ?? []).filter((b) => hasAttr(b, 'trigger') && hasAttr(b, 'active'));
  const ports = doc.flat === undefined ? [] : outputPorts(view.merged ?? doc.flat, doc.catalog).filter((p) => !view.exports.some((e) => e.src === p));
  // What the merge adds to the system's own problems (those are in the problems panel already).
  const problems = view.problems.filter((p) => !doc.problems.some((q) => q.text === p.text));
  const opened = async (p: Promise<unknown>): Promise<void> => {
    const r = (await p) as { reason: string } | undefined;
    setOpenProblem(r?.reason);
  };
  const readChosen = (e: ChangeEvent<HTMLInputElement>): void => {
    const f = e.target.files?.[0];
    e.target.value = '';
    if (f !== undefined) void f.text().then((text) => opened(store.openLocalDeploy(f.name, text)));
  };

  return (
    <div className="deploy-view" data-testid="deploy-view">
      <h2>Deployment</h2>
      <p className="hint">
        Threads and priorities are bound here, in <code>{view.path}</code>, merged after the system (
        <code>
          ubx-launch -c {doc.document.path.slice(doc.document.path.lastIndexOf('/') + 1)},{view.path.slice(view.path.lastIndexOf('/') + 1)}
        </code>
        ): the composition stays reusable.
      </p>
      <div className="deploy-actions">
        <button
          type="button"
          data-testid="deploy-open-beside"
          onClick={() => void opened(store.openDeploy(view.path))}
          title={`open ${view.path} (the served file) into the deploy view`}
        >
          Open {view.path.slice(view.path.lastIndexOf('/') + 1)}
        </button>
        <button type="button" data-testid="deploy-open-file" onClick={() => file.current?.click()}>
          Open deploy file
        </button>
        <input ref={file} type="file" accept=".usc" hidden data-testid="deploy-open-file-input" onChange={readChosen} />
        <button
          type="button"
          data-testid="deploy-export"
          onClick={() => {
            const d = store.exportDeploy();
            if (d !== undefined) downloadText(d);
          }}
        >
          Export {view.path.slice(view.path.lastIndexOf('/') + 1)}
        </button>
        {doc.deploy !== undefined && (
          <button type="button" data-testid="deploy-close" onClick={store.closeDeploy} title="drop the deploy document (undoable)">
            Close
          </button>
        )}
      </div>
      <ProblemNote text={openProblem} testId="deploy-open-problem" />
      <label className="deploy-show">
        <input
          type="checkbox"
          data-testid="deploy-show-merged"
          checked={doc.showDeployed}
          disabled={view.merged === undefined}
          onChange={(e) => store.setShowDeployed(e.target.checked)}
        />{' '}
        canvas shows the system with the deploy document merged (read-only)
      </label>

      {view.warnings.length > 0 && (
        <ul className="deploy-warnings" data-testid="deploy-composable-warnings">
          {view.warnings.map((w) => (
            <li key={w.block} className="warning" data-testid="deploy-composable-warning" data-block={w.block}>
              ⚠ {w.message}
            </li>
          ))}
        </ul>
      )}

      <h4>Trigger candidates</h4>
      {view.candidates.length === 0 && <p className="hint">no passive trigger at the top of a schedule</p>}
      <ul className="deploy-list">
        {view.candidates.map((c) => (
          <li key={c.name} data-testid="trigger-candidate" data-name={c.name} data-bound={c.boundBy.length > 0}>
            <code>{c.name}</code> <span className="type">{c.type}</span>
            {c.from !== '' && <span className="where"> from {c.from}</span>}{' '}
            {c.boundBy.length > 0 ? (
              <span className="bound">bound to {c.boundBy.join(', ')}</span>
            ) : (
              <button type="button" className="link" data-testid="bind-trigger" onClick={() => setEditing({ trig: c.name })}>
                Bind…
              </button>
            )}
            {editing !== undefined && 'trig' in editing && editing.trig === c.name && (
              <BindingForm
                trig={c.name}
                types={activeTypes}
                catalog={doc.catalog}
                onCancel={() => setEditing(undefined)}
                onSubmit={(b) => {
                  const refused = store.applyDeploy({ kind: 'bind', trig: c.name, type: b.type, name: b.name, config: b.config });
                  if (refused === undefined) setEditing(undefined);
                  return refused;
                }}
              />
            )}
          </li>
        ))}
      </ul>

      <h4>Bindings</h4>
      {view.bindings.length === 0 && <p className="hint">none yet: bind a candidate above</p>}
      <ul className="deploy-list">
        {view.bindings.map((b) => (
          <li key={b.block} data-testid="deploy-binding" data-block={b.block}>
            <code>{b.block}</code> <span className="type">{b.type}</span> → <code>{b.trigs.join(', ') || '(nothing)'}</code>
            <div className="summary" data-testid="deploy-binding-values">
              {valueSummary(b.config) || 'defaults'}
            </div>
            <button type="button" className="link" data-testid="binding-edit" onClick={() => setEditing({ block: b.block })}>
              Edit
            </button>{' '}
            <button type="button" className="link" data-testid="binding-unbind" onClick={() => store.applyDeploy({ kind: 'unbind', block: b.block })}>
              Unbind
            </button>
            {editing !== undefined && 'block' in editing && editing.block === b.block && (
              <BindingForm
                trig={b.trigs[0] ?? ''}
                types={activeTypes}
                catalog={doc.catalog}
                binding={{ block: b.block, type: b.type, config: b.config }}
                onCancel={() => setEditing(undefined)}
                onSubmit={(x) => {
                  const refused = store.applyDeploy({ kind: 'rebind', block: b.block, config: x.config });
                  if (refused === undefined) setEditing(undefined);
                  return refused;
                }}
              />
            )}
          </li>
        ))}
      </ul>

      <h4>Ports exported at deploy time</h4>
      <ul className="deploy-list">
        {view.exports.map((e) => (
          <li key={`${e.src ?? ''}->${e.tgt ?? ''}`} data-testid="deploy-export-port" data-src={e.src}>
            <code>{e.src ?? e.tgt}</code> → {e.type ?? 'connection'}{' '}
            <button type="button" className="link" onClick={() => store.applyDeploy({ kind: 'deleteConnection', src: e.src ?? null, tgt: e.tgt ?? null })}>
              ×
            </button>
          </li>
        ))}
      </ul>
      <div className="binding-row">
        <select data-testid="deploy-export-src" value={exportSrc} onChange={(e) => setExportSrc(e.target.value)}>
          <option value="">output port…</option>
          {ports.map((p) => (
            <option key={p} value={p}>
              {p}
            </option>
          ))}
        </select>
        <button
          type="button"
          data-testid="deploy-export-add"
          disabled={exportSrc === ''}
          onClick={() => store.applyDeploy({ kind: 'exportPort', src: exportSrc }) === undefined && setExportSrc('')}
        >
          → mqueue
        </button>
      </div>

      {problems.length > 0 && (
        <>
          <h4>Problems of the merge</h4>
          <ul className="deploy-warnings" data-testid="deploy-problems">
            {problems.map((p, i) => (
              <li key={i} className={p.severity}>
                {p.text}
              </li>
            ))}
          </ul>
        </>
      )}
    </div>
  );
}
