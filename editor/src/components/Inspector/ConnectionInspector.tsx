// The inspector of a connection: its ends, its iblock type and config
// (editable for the root's own connections), and the system that declared
// it (with the file and line).
import { canonicalJson, type Command, type FlatConnection, type Refusal } from '@usc/shared-schema';
import { ConnectionFields } from './ConnectionFields';
import type { DocumentState, SourceLine } from '../../store/state';
import { DeclaredAt } from './DeclaredAt';

export function ConnectionInspector({
  doc,
  connection: c,
  onShow,
  onApply,
}: {
  doc: DocumentState;
  connection: FlatConnection;
  onShow: (at: SourceLine) => void;
  onApply: (c: Command) => Refusal | undefined;
}) {
  const declared = doc.positions?.connection(c.src, c.tgt);
  // The root's own connection (editable), as the root writes it.
  const own = doc.document?.root.connections?.find((k) => (k.src ?? null) === c.src && (k.tgt ?? null) === c.tgt);
  return (
    <>
      <h3 data-testid="inspector-name">connection</h3>
      <dl>
        <dt>from port</dt>
        <dd data-testid="inspector-src">{c.src ?? '(none)'}</dd>
        <dt>to port</dt>
        <dd data-testid="inspector-tgt">{c.tgt ?? '(none)'}</dd>
        <dt>type</dt>
        <dd data-testid="inspector-type">{c.type ?? '(the iblock end itself)'}</dd>
        <dt>declared in</dt>
        <dd data-testid="inspector-from">
          {c.from === '' ? 'root' : `subsystem ${c.from} (inherited)`}
          <DeclaredAt where={declared} onShow={onShow} />
        </dd>
        <dt>config</dt>
        <dd data-testid="inspector-config">{Object.keys(c.config).length === 0 ? 'none' : canonicalJson(c.config)}</dd>
      </dl>
      {own !== undefined && <ConnectionFields connection={c} declaredType={own.type} catalog={doc.catalog} apply={onApply} />}
      {doc.document !== undefined && (
        <button type="button" className="danger" data-testid="delete-connection" onClick={() => onApply({ kind: 'deleteConnection', src: c.src, tgt: c.tgt })}>
          {c.from === '' ? 'Delete connection' : 'Remove here (inherited)'}
        </button>
      )}
    </>
  );
}
