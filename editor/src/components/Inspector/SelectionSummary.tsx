// With several elements selected: how many (blocks, subsystems,
// connections) and a Delete button that deletes them as one batch.
import type { Selection } from '../../store/state';
import { selectionSize } from '../../store/selection';

export function SelectionSummary({ selection, onDelete }: { selection: Selection; onDelete: (() => void) | undefined }) {
  const { blocks, groups, connections } = selection;
  const parts = [
    [blocks.length, 'block'],
    [groups.length, 'subsystem'],
    [connections.length, 'connection'],
  ] as const;
  return (
    <>
      <h3 data-testid="inspector-selection">{selectionSize(selection)} selected</h3>
      <p className="hint" data-testid="inspector-selection-parts">
        {parts
          .filter(([n]) => n > 0)
          .map(([n, what]) => `${n} ${what}${n === 1 ? '' : 's'}`)
          .join(', ')}
      </p>
      {onDelete !== undefined && (
        <button type="button" data-testid="delete-selection" onClick={onDelete}>
          Delete
        </button>
      )}
    </>
  );
}
