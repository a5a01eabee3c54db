// The problems of the opened model (read, compose and catalog-check
// diagnostics) as the runtime prints them: FILE:LINE: message.
import type { Problem } from '../../store/documentStore';

export function ProblemsPanel({ problems }: { problems: readonly Problem[] }) {
  if (problems.length === 0) return null;
  const errors = problems.some((p) => p.severity === 'error');
  return (
    <section className="problems" data-testid="problems" role={errors ? 'alert' : 'status'}>
      <h2>Problems</h2>
      <ul>
        {problems.map((p, i) => (
          <li key={i} data-testid="problem" className={p.severity}>
            <span className="severity">{p.severity}</span> <code>{p.text}</code>
          </li>
        ))}
      </ul>
    </section>
  );
}
