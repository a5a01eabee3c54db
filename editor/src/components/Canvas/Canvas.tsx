// The canvas: the flat model of the document, laid out by canvas/layout.ts
// with the user's own positions over it (the layout sidecar). Its gestures
// are document commands: a palette item dropped adds a block or mounts a
// subsystem (the store puts it at the free spot nearest to the drop), a
// drag from handle to handle connects, a root-level node (or a selection of
// them) dragged keeps exactly its new place. The selection is the
// store's: clicking a block, a subsystem or a connection selects it,
// Ctrl/Meta+click adds or takes it out, Shift+drag selects what the box
// holds (React Flow's select changes, fed into the store); the keys are
// useSelectionKeys'. A subsystem's toggle collapses it.
import { Background, Controls, MiniMap, ReactFlow, type EdgeChange, type NodeChange, type ReactFlowInstance } from '@xyflow/react';
import { useMemo, useRef, useState, type DragEvent } from 'react';
import { DRAG_BLOCK_TYPE, DRAG_MOUNT_FILE } from '../../canvas/dragData';
import { canvasGraph, connectCommand, handlePair, placeNodes } from '../../canvas/gestures';
import { blockNodeId, groupNodeId, type CanvasEdge, type CanvasNode } from '../../canvas/layout';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState, SelectionElement } from '../../store/state';
import { isSelected } from '../../store/selection';
import { edgeTypes } from './FeedbackEdge';
import { nodeTypes } from './nodes';

/** React Flow's own problems (an edge to a handle that is not drawn, ...): logged in every build, not only in development, so the e2e tests see them. */
function reportCanvasError(code: string, message: string): void {
  console.warn(`canvas: React Flow error ${code}: ${message}`);
}

export function Canvas({ doc, store }: { doc: DocumentState; store: DocumentStore }) {
  const flow = useRef<ReactFlowInstance<CanvasNode, CanvasEdge> | null>(null);
  // Where a node is while it is dragged (the document gets the place when it is dropped).
  const [moving, setMoving] = useState<Record<string, { x: number; y: number }>>({});
  const graph = useMemo(() => canvasGraph(doc.flat, doc.removed, doc.catalog, doc.collapsed), [doc.flat, doc.removed, doc.catalog, doc.collapsed]);
  const placed = useMemo(() => placeNodes(graph.nodes, { ...doc.layout, ...moving }), [graph, doc.layout, moving]);
  const selection = doc.selection;
  const nodes = useMemo(() => {
    const ids = new Set([...selection.blocks.map(blockNodeId), ...selection.groups.map(groupNodeId)]);
    return placed.map((n) => (ids.has(n.id) ? { ...n, selected: true } : n));
  }, [placed, selection]);
  const edges = useMemo(
    () =>
      graph.edges.map((e) =>
        e.data !== undefined && isSelected(selection, { kind: 'connection', src: e.data.src, tgt: e.data.tgt }) ? { ...e, selected: true } : e,
      ),
    [graph, selection],
  );
  const editable = doc.document !== undefined;
  const flowKey = `${doc.root ?? ''}:${doc.status}`;
  // Framed once per document, when it opens with something to frame; a new system never is (its first drop stays
  // under the pointer instead of being zoomed to, and its blocks are where the user put them).
  const frame = useMemo(() => graph.nodes.length > 0 && doc.origin !== '', [flowKey]); // on purpose only per document, not per edit
  const droppable = editable || doc.status === 'empty';

  const onDrop = (e: DragEvent<HTMLDivElement>): void => {
    const type = e.dataTransfer.getData(DRAG_BLOCK_TYPE);
    const file = e.dataTransfer.getData(DRAG_MOUNT_FILE);
    if (type === '' && file === '') return;
    e.preventDefault();
    // The store moves the node to the free spot nearest to this one once it knows its size (a subsystem's, once its file is composed).
    const at = flow.current?.screenToFlowPosition({ x: e.clientX, y: e.clientY }) ?? { x: 0, y: 0 };
    // Nothing open yet: the first drop starts a new system.
    if (doc.document === undefined && doc.status === 'empty') store.newSystem();
    if (type !== '') store.apply({ kind: 'addBlock', type }, at);
    else void store.mount(file, at);
  };
  const onNodesChange = (changes: NodeChange<CanvasNode>[]): void => {
    const picked: { element: SelectionElement; selected: boolean }[] = [];
    for (const c of changes) {
      if (c.type !== 'select') continue;
      const node = nodes.find((n) => n.id === c.id);
      if (node?.type === 'block') picked.push({ element: { kind: 'block', name: node.data.name }, selected: c.selected });
      else if (node?.type === 'subsystem') picked.push({ element: { kind: 'group', path: node.data.path }, selected: c.selected });
    }
    if (picked.length > 0) store.changeSelection(picked);
    for (const c of changes) {
      if (c.type !== 'position' || c.position === undefined) continue;
      const to = c.position;
      if (c.dragging === true) setMoving((m) => ({ ...m, [c.id]: to }));
    }
  };

  // Every node dragged along (a multi-selection, by a node or by the box around a selection) keeps its place, as one undo
  // step, exactly (a drag is never moved clear of other nodes: only a palette drop is).
  const dropMoved = (): void => {
    setMoving({});
    store.moveNodes(moving);
  };
  const onEdgesChange = (changes: EdgeChange<CanvasEdge>[]): void => {
    const picked: { element: SelectionElement; selected: boolean }[] = [];
    for (const c of changes) {
      const data = c.type === 'select' ? edges.find((e) => e.id === c.id)?.data : undefined;
      if (c.type === 'select' && data !== undefined) picked.push({ element: { kind: 'connection', src: data.src, tgt: data.tgt }, selected: c.selected });
    }
    if (picked.length > 0) store.changeSelection(picked);
  };

  return (
    <div
      className="canvas-drop"
      data-testid="canvas"
      onDragOver={(e) => {
        if (droppable) {
          e.preventDefault();
          e.dataTransfer.dropEffect = 'copy';
        }
      }}
      onDrop={onDrop}
    >
      <ReactFlow
        key={flowKey}
        nodes={nodes}
        edges={edges}
        nodeTypes={nodeTypes}
        edgeTypes={edgeTypes}
        nodesDraggable={editable}
        nodesConnectable={editable}
        edgesFocusable={false}
        elementsSelectable
        deleteKeyCode={null}
        onInit={(instance) => {
          flow.current = instance;
        }}
        onNodesChange={onNodesChange}
        onEdgesChange={onEdgesChange}
        onNodeDragStop={dropMoved}
        onSelectionDragStop={dropMoved}
        // While a connection is dragged, a handle it would be refused at shows as invalid; dropped there, the refusal says why.
        isValidConnection={(c) => {
          const command = connectCommand(c);
          return command !== undefined && store.preview(command) === undefined;
        }}
        onConnect={(c) => {
          const command = connectCommand(c);
          if (command !== undefined) store.apply(command);
        }}
        onConnectEnd={(_, state) => {
          if (state.isValid !== false || state.fromHandle === null || state.toHandle === null) return;
          const command = connectCommand(handlePair(state.fromHandle, state.toHandle));
          if (command !== undefined) store.apply(command);
        }}
        onNodeClick={(event, node) => {
          const on = (cls: string): boolean => event.target instanceof Element && event.target.closest(cls) !== null;
          if (node.type === 'subsystem' && on('.group-toggle')) store.toggleCollapsed(node.data.path);
          else if (node.type === 'subsystem' && on('.group-remove')) store.apply({ kind: 'unmount', name: node.data.path });
          else if (node.type === 'block' && node.data.removed === true && on('.block-restore'))
            store.apply({ kind: 'restore', what: { kind: 'block', name: node.data.name } });
        }}
        onPaneClick={() => store.select(undefined)}
        onError={reportCanvasError}
        fitView={frame}
        fitViewOptions={{ padding: 0.05, maxZoom: 1.2 }}
        minZoom={0.1}
      >
        <Background />
        <Controls showInteractive={false} />
        <MiniMap pannable zoomable style={{ width: 160, height: 100 }} />
      </ReactFlow>
    </div>
  );
}
