// The sidebar's list of example systems: clicking one opens it.
import { useEffect, useState } from 'react';
import { examplesByFolder, fetchExampleList } from '../../exampleList';

/** The deploy-time file a folder offers to merge over its systems (`-c system.usc,deploy.usc`). */
const DEPLOY = 'deploy.usc';

/** `opened`: the roots open now; `onOpen`: opens a `-c` list (a system, or a system and its folder's deploy.usc). */
export function ExampleList({ opened, onOpen }: { opened: readonly string[]; onOpen: (roots: string[]) => void }) {
  const [examples, setExamples] = useState<[string, string[]][]>([]);
  const [error, setError] = useState<string | null>(null);
  const [merging, setMerging] = useState<ReadonlySet<string>>(new Set());
  const toggleMerge = (folder: string): void => setMerging((m) => (m.has(folder) ? new Set([...m].filter((f) => f !== folder)) : new Set([...m, folder])));

  useEffect(() => {
    fetchExampleList().then(
      (names) => setExamples(examplesByFolder(names)),
      (e: unknown) => setError(String(e)),
    );
  }, []);

  return (
    <>
      <h2>Examples</h2>
      {error && <p role="alert">{error}</p>}
      <ul data-testid="example-list">
        {examples.map(([folder, names]) => {
          const deploy = folder === '' ? DEPLOY : `${folder}/${DEPLOY}`;
          const merge = merging.has(folder) && names.includes(deploy);
          return (
            <li key={folder} className="folder">
              {folder !== '' && <div className="folder-name">{folder}/</div>}
              {names.includes(deploy) && (
                <label className="merge" title={`open each system with ${DEPLOY} merged over it (ubx-launch -c FILE,${DEPLOY})`}>
                  <input type="checkbox" data-testid="merge-deploy" data-folder={folder} checked={merge} onChange={() => toggleMerge(folder)} /> with {DEPLOY}
                </label>
              )}
              <ul>
                {names.map((name) => {
                  const roots = merge && name !== deploy ? [name, deploy] : [name];
                  return (
                    <li key={name}>
                      <button
                        type="button"
                        data-testid="example-item"
                        data-name={name}
                        title={roots.join(',')}
                        className={opened[0] === name ? 'opened' : undefined}
                        onClick={() => onOpen(roots)}
                      >
                        {name.slice(folder === '' ? 0 : folder.length + 1)}
                      </button>
                    </li>
                  );
                })}
              </ul>
            </li>
          );
        })}
      </ul>
    </>
  );
}
