// The sidebar's list of example systems: clicking one opens it.
import { useEffect, useState } from 'react';
import { examplesByFolder, fetchExampleList } from '../../exampleList';

export function ExampleList({ opened, onOpen }: { opened: string | undefined; onOpen: (name: string) => void }) {
  const [examples, setExamples] = useState<[string, string[]][]>([]);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    fetchExampleList().then((names) => setExamples(examplesByFolder(names)), (e: unknown) => setError(String(e)));
  }, []);

  return (
    <>
      <h2>Examples</h2>
      {error && <p role="alert">{error}</p>}
      <ul data-testid="example-list">
        {examples.map(([folder, names]) => (
          <li key={folder} className="folder">
            {folder !== '' && <div className="folder-name">{folder}/</div>}
            <ul>
              {names.map((name) => (
                <li key={name}>
                  <button type="button" data-testid="example-item" data-name={name} title={name} className={name === opened ? 'opened' : undefined} onClick={() => onOpen(name)}>
                    {name.slice(folder === '' ? 0 : folder.length + 1)}
                  </button>
                </li>
              ))}
            </ul>
          </li>
        ))}
      </ul>
    </>
  );
}
