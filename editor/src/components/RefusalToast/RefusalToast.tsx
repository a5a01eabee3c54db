// Why the last command was refused (the document stayed as it was), until
// the next command or the close button.
import type { DocumentState } from '../../store/state';

export function RefusalToast({ refusal, onClose }: { refusal: DocumentState['refusal']; onClose: () => void }) {
  if (refusal === undefined) return null;
  return (
    <div className="refusal" role="alert" data-testid="refusal" data-command={refusal.command}>
      <strong>refused:</strong> <span data-testid="refusal-reason">{refusal.reason}</span>
      {refusal.path !== '$' && <code className="where"> at {refusal.path}</code>}
      <button type="button" className="close" aria-label="dismiss" onClick={onClose}>
        ×
      </button>
    </div>
  );
}
