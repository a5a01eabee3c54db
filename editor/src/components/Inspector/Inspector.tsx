// The inspector of the selection: a block (BlockInspector), a connection,
// a subsystem, or, with several selected, how many and a Delete button
// (one batch); the node configurations below. Each element's part is
// mounted once per element and per document (keyed by what it shows and
// by `doc.opened`), so no field, draft or reason typed for one element
// stays on screen, or acts, for another.
import type { Command, Refusal } from '@usc/shared-schema';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState, SourceLine } from '../../store/state';
import { selectionSize } from '../../store/selection';
import { BlockInspector } from './BlockInspector';
import { ConnectionInspector } from './ConnectionInspector';
import { GroupInspector } from './GroupInspector';
import { NodeConfigurations } from './NodeConfigurations';
import { SelectionSummary } from './SelectionSummary';
import { systemLabel } from './systemLabel';

export { systemLabel };

export function Inspector({ doc, store, onShow }: { doc: DocumentState; store: DocumentStore; onShow: (at: SourceLine) => void }) {
  const apply = (c: Command): Refusal | undefined => store.apply(c);
  if (selectionSize(doc.selection) > 1) {
    return (
      <section className="inspector" data-testid="inspector">
        <h2>Inspector</h2>
        <SelectionSummary selection={doc.selection} onDelete={doc.document === undefined ? undefined : () => store.deleteSelection()} />
      </section>
    );
  }
  const picked = doc.selectedConnection;
  const connection = picked === undefined ? undefined : doc.flat?.connections.find((x) => x.src === picked.src && x.tgt === picked.tgt);
  const group = doc.selectedGroup;
  const block = doc.selected === undefined ? undefined : doc.flat?.blocks.find((b) => b.name === doc.selected);
  const connectionId = connection === undefined ? undefined : `${connection.src ?? ''}->${connection.tgt ?? ''}`;
  return (
    <section className="inspector" data-testid="inspector" data-block={block?.name} data-group={group} data-connection={connectionId}>
      <h2>Inspector</h2>
      {connection !== undefined ? (
        <ConnectionInspector key={`connection:${doc.opened}:${connectionId}`} doc={doc} connection={connection} onShow={onShow} onApply={apply} />
      ) : group !== undefined ? (
        <GroupInspector key={`group:${doc.opened}:${group}`} doc={doc} path={group} onApply={apply} />
      ) : block !== undefined ? (
        <BlockInspector key={`block:${doc.opened}:${block.name}`} block={block} doc={doc} store={store} onShow={onShow} apply={apply} />
      ) : (
        <p className="hint">
          {doc.flat === undefined ? 'Open an example from the list.' : 'Click a block to see its configuration and ports, a subsystem, or a connection.'}
        </p>
      )}
      {doc.flat !== undefined && (
        <NodeConfigurations key={`node-configurations:${doc.opened}`} flat={doc.flat} root={doc.document?.root} catalog={doc.catalog} apply={apply} />
      )}
    </section>
  );
}
