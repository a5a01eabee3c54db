// Where an element was declared (FILE:LINE from compose()'s positions), as a
// link that shows the line in the source view.
import { formatPosition, type Where } from '@usc/shared-schema';
import type { SourceLine } from '../../store/state';

/** Where an element was declared, as a link that shows the line (a JSON path stays text). */
export function DeclaredAt({ where, onShow }: { where: Where | undefined; onShow: (at: SourceLine) => void }) {
  if (where === undefined) return null;
  const { file, line } = where;
  if (file === undefined || line === undefined) return <div className="where">{formatPosition(where)}</div>;
  return (
    <button type="button" className="where link" data-testid="declared-at" title="show this line" onClick={() => onShow({ file, line })}>
      {formatPosition(where)}
    </button>
  );
}
