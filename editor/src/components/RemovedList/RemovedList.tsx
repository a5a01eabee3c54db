// What the root's `remove` entries take away from its subsystems, each
// with a restore button (the removed elements are no longer in the flat
// model, so they are listed here rather than drawn).
import type { Command, System } from '@usc/shared-schema';

export function RemovedList({ root, onApply }: { root: System | undefined; onApply: (c: Command) => void }) {
  const r = root?.remove;
  if (r === undefined) return null;
  const rows: { label: string; command: Command }[] = [
    ...(r.blocks ?? []).map((name) => ({ label: `block ${name}`, command: { kind: 'restore', what: { kind: 'block', name } } as Command })),
    ...(r.connections ?? []).map((c) => ({
      label: `connection ${c.src ?? '-'} -> ${c.tgt ?? '-'}`,
      command: { kind: 'restore', what: { kind: 'connection', src: c.src ?? null, tgt: c.tgt ?? null } } as Command,
    })),
    ...(r.configurations ?? []).map((c) => ({
      label: `config ${c.name}${c.keys === undefined ? ' (all)' : `.${c.keys.join(', ')}`}`,
      command: { kind: 'restore', what: { kind: 'configuration', name: c.name } } as Command,
    })),
  ];
  if (rows.length === 0) return null;
  return (
    <section className="removed-list" data-testid="removed">
      <h2>Removed here</h2>
      <ul>
        {rows.map((row) => (
          <li key={row.label} data-testid="removed-item" data-label={row.label}>
            <s>{row.label}</s>{' '}
            <button type="button" className="link" onClick={() => onApply(row.command)}>
              restore
            </button>
          </li>
        ))}
      </ul>
    </section>
  );
}
