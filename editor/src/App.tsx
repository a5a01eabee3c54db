import { Background, Controls, ReactFlow } from '@xyflow/react';
import { useEffect, useState } from 'react';
import { fetchExampleList } from './exampleList';

export function App() {
  const [examples, setExamples] = useState<string[]>([]);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    fetchExampleList().then(setExamples, (e: unknown) => setError(String(e)));
  }, []);

  return (
    <div className="app">
      <header>usc editor</header>
      <aside>
        <h2>Examples</h2>
        {error && <p role="alert">{error}</p>}
        <ul data-testid="example-list">
          {examples.map((name) => (
            <li key={name}>{name}</li>
          ))}
        </ul>
      </aside>
      <main>
        <ReactFlow nodes={[]} edges={[]} fitView>
          <Background />
          <Controls />
        </ReactFlow>
      </main>
    </div>
  );
}
