// The canvas: the flat model of the opened document, laid out by
// canvas/layout.ts, read-only (nothing is dragged or connected yet).
// Clicking a block or a connection selects it in the store; a subsystem's
// toggle collapses it.
import { Background, Controls, MiniMap, ReactFlow } from '@xyflow/react';
import { useMemo } from 'react';
import { blockNodeId, layoutFlat } from '../../canvas/layout';
import type { DocumentState, DocumentStore } from '../../store/documentStore';
import { edgeTypes } from './FeedbackEdge';
import { nodeTypes } from './nodes';

/** React Flow's own problems (an edge to a handle that is not drawn, ...): logged in every build, not only in development, so the e2e tests see them. */
function reportCanvasError(code: string, message: string): void {
  console.warn(`canvas: React Flow error ${code}: ${message}`);
}

export function Canvas({ doc, store }: { doc: DocumentState; store: DocumentStore }) {
  const graph = useMemo(
    () => (doc.flat === undefined ? { nodes: [], edges: [] } : layoutFlat(doc.flat, doc.catalog, { collapsed: doc.collapsed })),
    [doc.flat, doc.catalog, doc.collapsed],
  );
  const selectedId = doc.selected === undefined ? undefined : blockNodeId(doc.selected);
  const nodes = useMemo(() => graph.nodes.map((n) => (n.id === selectedId ? { ...n, selected: true } : n)), [graph, selectedId]);
  const picked = doc.selectedConnection;
  const edges = useMemo(
    () => graph.edges.map((e) => (picked !== undefined && e.data?.src === picked.src && e.data?.tgt === picked.tgt ? { ...e, selected: true } : e)),
    [graph, picked],
  );
  return (
    <ReactFlow
      key={`${doc.root ?? ''}:${doc.status}`}
      nodes={nodes}
      edges={edges}
      nodeTypes={nodeTypes}
      edgeTypes={edgeTypes}
      nodesDraggable={false}
      nodesConnectable={false}
      edgesFocusable={false}
      elementsSelectable
      onNodeClick={(event, node) => {
        if (node.type === 'subsystem' && event.target instanceof Element && event.target.closest('.group-toggle') !== null) store.toggleCollapsed(node.data.path);
        else store.select(node.type === 'block' ? node.data.name : undefined);
      }}
      onEdgeClick={(_, edge) => edge.data && store.selectConnection(edge.data)}
      onPaneClick={() => store.select(undefined)}
      onError={reportCanvasError}
      fitView
      fitViewOptions={{ padding: 0.05 }}
      minZoom={0.1}
    >
      <Background />
      <Controls showInteractive={false} />
      <MiniMap pannable zoomable style={{ width: 160, height: 100 }} />
    </ReactFlow>
  );
}
