// The inspector of a subsystem: its mount path, the file it loads (for a
// mount of the root) or the subsystem that mounts it, how many blocks it
// holds, and for the root's own mounts a name field and "Unmount".
import { systemMounts, type Command, type Refusal } from '@usc/shared-schema';
import { useState } from 'react';
import type { DocumentState } from '../../store/state';

function MountName({ path, onApply }: { path: string; onApply: (c: Command) => Refusal | undefined }) {
  const [draft, setDraft] = useState(path);
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const rename = (): void => {
    if (draft !== path) setProblem(onApply({ kind: 'renameMount', name: path, to: draft })?.reason);
  };
  return (
    <div className="block-actions">
      <label>
        name{' '}
        <input
          value={draft}
          data-testid="rename-mount"
          aria-label="mount name"
          onChange={(e) => setDraft(e.target.value)}
          onBlur={rename}
          onKeyDown={(e) => e.key === 'Enter' && rename()}
        />
      </label>
      {problem !== undefined && <div className="field-problem">{problem}</div>}
    </div>
  );
}

export function GroupInspector({ doc, path, onApply }: { doc: DocumentState; path: string; onApply: (c: Command) => Refusal | undefined }) {
  const own = doc.document === undefined ? undefined : systemMounts(doc.document.root).find((m) => m.name === path);
  const blocks = doc.flat?.blocks.filter((b) => b.name.startsWith(`${path}/`)).length ?? 0;
  const parent = path.includes('/') ? path.slice(0, path.lastIndexOf('/')) : '';
  return (
    <>
      <h3 data-testid="inspector-name">{path}</h3>
      <dl>
        <dt>subsystem</dt>
        <dd data-testid="inspector-from">
          {own !== undefined
            ? `mounted here${own.load !== undefined ? ` from ${own.load}` : ' (inline)'}`
            : `inherited (mounted in ${parent === '' ? 'an unnamed merge' : parent})`}
        </dd>
        <dt>blocks</dt>
        <dd>{blocks}</dd>
      </dl>
      {own !== undefined && <MountName path={path} onApply={onApply} />}
      {own !== undefined && (
        <button type="button" className="danger" data-testid="unmount" onClick={() => onApply({ kind: 'unmount', name: path })}>
          Unmount
        </button>
      )}
    </>
  );
}
