// The sidebar's list of example systems: clicking one opens it.
import { useEffect, useState } from 'react';
import { fetchExampleList } from '../../exampleList';

/** Files of the list a user can open as a system (the block catalog is not one). */
export function openableExamples(names: readonly string[]): string[] {
  return names.filter((n) => n.endsWith('.usc') || (n.endsWith('.json') && n !== 'catalog.json'));
}

export function ExampleList({ opened, onOpen }: { opened: string | undefined; onOpen: (name: string) => void }) {
  const [examples, setExamples] = useState<string[]>([]);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    fetchExampleList().then((names) => setExamples(openableExamples(names)), (e: unknown) => setError(String(e)));
  }, []);

  return (
    <>
      <h2>Examples</h2>
      {error && <p role="alert">{error}</p>}
      <ul data-testid="example-list">
        {examples.map((name) => (
          <li key={name}>
            <button type="button" data-testid="example-item" data-name={name} className={name === opened ? 'opened' : undefined} onClick={() => onOpen(name)}>
              {name}
            </button>
          </li>
        ))}
      </ul>
    </>
  );
}
