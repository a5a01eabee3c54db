// Marks the active blocks the deploy document binds on the canvas while it
// draws the merge: a style keyed by the block nodes' data-name, so the
// canvas's own node components need not know of deploy documents.
import { deployViewOf } from '../../store/deployEditing';
import type { DocumentState } from '../../store/state';

export function DeployMarks({ doc }: { doc: DocumentState }) {
  const view = doc.showDeployed ? deployViewOf(doc) : undefined;
  if (view?.merged === undefined || view.bindings.length === 0) return null;
  const selector = view.bindings.map((b) => `.block-node[data-name="${b.block}"]`).join(', ');
  const after = view.bindings.map((b) => `.block-node[data-name="${b.block}"]::after`).join(', ');
  return (
    <style data-testid="deploy-marks">
      {`${selector} { border: 2px solid #ea580c; background: #fff7ed; }
${after} { content: "deploy-time thread"; position: absolute; top: -16px; left: 4px; font-size: 10px; color: #c2410c; font-weight: 600; }`}
    </style>
  );
}
