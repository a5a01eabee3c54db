// Rename (the root's own blocks only: an inherited block keeps its
// subsystem's name) and delete (an inherited block: a remove entry here).
import type { Command, Refusal } from '@usc/shared-schema';
import { useState } from 'react';

export function BlockActions({ name, own, apply }: { name: string; own: boolean; apply: (c: Command) => Refusal | undefined }) {
  const [draft, setDraft] = useState(name);
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const rename = (): void => {
    if (draft === name) return;
    const refused = apply({ kind: 'renameBlock', name, to: draft });
    setProblem(refused?.reason);
  };
  return (
    <div className="block-actions">
      {own && (
        <label>
          name{' '}
          <input
            value={draft}
            data-testid="rename-input"
            aria-label="block name"
            onChange={(e) => setDraft(e.target.value)}
            onBlur={rename}
            onKeyDown={(e) => e.key === 'Enter' && rename()}
          />
        </label>
      )}
      <button type="button" className="danger" data-testid="delete-block" onClick={() => apply({ kind: 'deleteBlock', name })}>
        {own ? 'Delete block' : 'Remove here (inherited)'}
      </button>
      {problem !== undefined && <div className="field-problem">{problem}</div>}
    </div>
  );
}
