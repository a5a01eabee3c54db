// The side panel's two views: the inspector (of the selection) and the
// deployment view, one at a time, switched by tabs.
import { useState, type ReactNode } from 'react';

export function SidePanelTabs({ inspector, deploy }: { inspector: ReactNode; deploy: ReactNode }) {
  const [tab, setTab] = useState<'inspector' | 'deploy'>('inspector');
  return (
    <>
      <div className="side-tabs" role="tablist">
        <button type="button" role="tab" aria-selected={tab === 'inspector'} data-testid="tab-inspector" onClick={() => setTab('inspector')}>
          Inspector
        </button>
        <button type="button" role="tab" aria-selected={tab === 'deploy'} data-testid="tab-deploy" onClick={() => setTab('deploy')}>
          Deploy
        </button>
      </div>
      {tab === 'inspector' ? inspector : deploy}
    </>
  );
}
