// The problems of the opened model (read, compose and catalog-check
// diagnostics) as the runtime prints them: FILE:LINE: message; clicking
// one that names a line shows it.
import type { Problem, SourceLine } from '../../store/state';

/** `onShow`: show the line a problem names in the source view. */
export function ProblemsPanel({ problems, onShow }: { problems: readonly Problem[]; onShow: (at: SourceLine) => void }) {
  if (problems.length === 0) return null;
  const errors = problems.some((p) => p.severity === 'error');
  return (
    <section className="problems" data-testid="problems" role={errors ? 'alert' : 'status'}>
      <h2>Problems</h2>
      <ul>
        {problems.map((p, i) => (
          <li key={i} data-testid="problem" className={p.severity}>
            <span className="severity">{p.severity}</span>{' '}
            {p.file !== undefined && p.line !== undefined ? (
              <button type="button" className="link" title="show this line" onClick={() => onShow({ file: p.file as string, line: p.line as number })}>
                <code>{p.text}</code>
              </button>
            ) : (
              <code>{p.text}</code>
            )}
          </li>
        ))}
      </ul>
    </section>
  );
}
