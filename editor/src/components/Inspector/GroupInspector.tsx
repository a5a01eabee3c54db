// The inspector of a subsystem: its mount path, the file it loads (for a
// mount of the root) or the subsystem that mounts it, how many blocks it
// holds, and "Unmount" for the root's own mounts.
import { systemMounts, type Command } from '@usc/shared-schema';
import type { DocumentState } from '../../store/documentStore';

export function GroupInspector({ doc, path, onApply }: { doc: DocumentState; path: string; onApply: (c: Command) => void }) {
  const own = doc.document === undefined ? undefined : systemMounts(doc.document.root).find((m) => m.name === path);
  const blocks = doc.flat?.blocks.filter((b) => b.name.startsWith(`${path}/`)).length ?? 0;
  const parent = path.includes('/') ? path.slice(0, path.lastIndexOf('/')) : '';
  return (
    <section className="inspector" data-testid="inspector" data-group={path}>
      <h2>Inspector</h2>
      <h3 data-testid="inspector-name">{path}</h3>
      <dl>
        <dt>subsystem</dt>
        <dd data-testid="inspector-from">{own !== undefined ? `mounted here${own.load !== undefined ? ` from ${own.load}` : ' (inline)'}` : `inherited (mounted in ${parent === '' ? 'an unnamed merge' : parent})`}</dd>
        <dt>blocks</dt>
        <dd>{blocks}</dd>
      </dl>
      {own !== undefined && (
        <button type="button" className="danger" data-testid="unmount" onClick={() => onApply({ kind: 'unmount', name: path })}>
          Unmount
        </button>
      )}
    </section>
  );
}
