// The canvas: the flat model of the document, laid out by canvas/layout.ts
// with the user's own positions over it (the layout sidecar). Its gestures
// are document commands: a palette item dropped adds a block or mounts a
// subsystem (the store puts it at the free spot nearest to the drop), a
// drag from handle to handle connects, a root-level node (or a selection of
// them) dragged keeps exactly its new place. The selection is the
// store's: clicking a block, a subsystem or a connection selects it,
// Ctrl/Meta+click adds or takes it out, Shift+drag selects what the box
// holds (React Flow's select changes, fed into the store); the keys are
// useSelectionKeys'. A subsystem's toggle collapses it. ELK lays the
// levels out in a worker (useLevelLayout): until it has answered for a
// document, a spinner shows and the last graph laid out stays drawn; only
// the nodes and edges in view are rendered, and those that did not change
// keep their objects (keepUnchanged), so an edit re-renders what it changed.
// Each block a trigger steps shows its place in the cycle; a toggle draws
// the trigger relations as dotted edges (canvas/triggerMarks.ts).
import { Background, ControlButton, Controls, MiniMap, Panel, ReactFlow, type EdgeChange, type NodeChange, type ReactFlowInstance } from '@xyflow/react';
import { stepOrder, type FlatModel } from '@usc/shared-schema';
import { useEffect, useMemo, useRef, useState, type DragEvent } from 'react';
import { DRAG_BLOCK_TYPE, DRAG_MOUNT_FILE } from '../../canvas/dragData';
import { canvasGraph, connectCommand, handlePair, placeNodes } from '../../canvas/gestures';
import { blockNodeId, EDGE_Z, groupNodeId, NODE_Z, type CanvasEdge, type CanvasGraph, type CanvasNode } from '../../canvas/layout';
import { markSteps, triggerEdges } from '../../canvas/triggerMarks';
import { recentMemo } from '../../canvas/recentMemo';
import { keepUnchanged } from '../../canvas/unchanged';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState, SelectionElement } from '../../store/state';
import { isSelected } from '../../store/selection';
import { edgeTypes } from './FeedbackEdge';
import { nodeTypes } from './nodes';
import { boxesOf, hitTest } from '../../canvas/overviewBoxes';
import { outsideHidden, viewWindow, type Rect } from '../../canvas/viewWindow';
import { FAR_ZOOM, Overview, OVERVIEW_NODES } from './Overview';
import { layoutRunner, useLayoutVersion } from './useLevelLayout';

/** The least zoom: "fit view" shows every node of a 4,000-block system (about 0.06 on a laptop's screen). */
export const MIN_ZOOM = 0.02;
const NO_GRAPH: CanvasGraph = { nodes: [], edges: [] };
const EMPTY_FLAT: FlatModel = { version: 1, imports: [], blocks: [], node_configurations: {}, configurations: [], connections: [] };
/** Hidden nodes (under the overview) count: "fit view" frames every node. */
const FIT = { padding: 0.05, maxZoom: 1.2, minZoom: MIN_ZOOM, includeHiddenNodes: true };

/** React Flow's own problems (an edge to a handle that is not drawn, ...): logged in every build, not only in development, so the e2e tests see them. */
function reportCanvasError(code: string, message: string): void {
  console.warn(`canvas: React Flow error ${code}: ${message}`);
}

export function Canvas({ doc, store }: { doc: DocumentState; store: DocumentStore }) {
  const flow = useRef<ReactFlowInstance<CanvasNode, CanvasEdge> | null>(null);
  // Where a node is while it is dragged (the document gets the place when it is dropped).
  const [moving, setMoving] = useState<Record<string, { x: number; y: number }>>({});
  const layoutVersion = useLayoutVersion();
  // The last few graphs by their inputs: an undo draws the graph built for that flat model before.
  const graphs = useRef(recentMemo<ReturnType<typeof canvasGraph>>()).current;
  const laidOut = useMemo(
    () =>
      graphs([doc.flat, doc.removed, doc.catalog, doc.collapsed, doc.layout, layoutVersion], () =>
        canvasGraph(doc.flat, doc.removed, doc.catalog, doc.collapsed, doc.layout),
      ),
    // layoutVersion: placements arrived from ELK, the same document is drawn with them
    [graphs, doc.flat, doc.removed, doc.catalog, doc.collapsed, doc.layout, layoutVersion],
  );
  useEffect(() => layoutRunner.run(laidOut.pending), [laidOut]);
  const settled = layoutRunner.settled(laidOut.pending);
  const flowKey = `${doc.root ?? ''}:${doc.status}`;
  // While ELK lays out, the last graph laid out for this document stays drawn (none for a document just opened).
  const lastSettled = useRef<{ key: string; graph: CanvasGraph }>({ key: '', graph: NO_GRAPH });
  if (settled) lastSettled.current = { key: flowKey, graph: laidOut };
  const graph = settled ? laidOut : lastSettled.current.key === flowKey ? lastSettled.current.graph : NO_GRAPH;
  // The step order of the model drawn (a number on each stepped block; the trigger relations on request).
  const orders = useRef(recentMemo<ReturnType<typeof stepOrder>>()).current;
  const order = useMemo(() => orders([doc.flat, doc.catalog], () => stepOrder(doc.flat ?? EMPTY_FLAT, doc.catalog)), [orders, doc.flat, doc.catalog]);
  const placed = useMemo(() => markSteps(placeNodes(graph.nodes, { ...doc.layout, ...moving }), order), [graph, doc.layout, moving, order]);
  const triggers = useMemo(() => (doc.showTriggers ? triggerEdges(placed, order, doc.collapsed) : []), [doc.showTriggers, placed, order, doc.collapsed]);
  const selection = doc.selection;
  const shownNodes = useRef<CanvasNode[]>([]);
  const nodes = useMemo(() => {
    const ids = new Set([...selection.blocks.map(blockNodeId), ...selection.groups.map(groupNodeId)]);
    return (shownNodes.current = keepUnchanged(
      shownNodes.current,
      // A selected block is drawn over the other blocks (one dragged over another stays on top).
      placed.map((n) => (ids.has(n.id) ? { ...n, selected: true, ...(n.type === 'subsystem' ? {} : { zIndex: NODE_Z + 1 }) } : n)),
    ));
  }, [placed, selection]);
  const shownEdges = useRef<CanvasEdge[]>([]);
  const edges = useMemo(
    () =>
      (shownEdges.current = keepUnchanged(shownEdges.current, [
        ...graph.edges.map((e) =>
          e.data !== undefined && isSelected(selection, { kind: 'connection', src: e.data.src, tgt: e.data.tgt })
            ? { ...e, selected: true, zIndex: EDGE_Z + 1 }
            : e,
        ),
        ...triggers,
      ])),
    [graph, selection, triggers],
  );
  // Zoomed out over a large system, an overview draws the nodes and edges (React Flow keeps them, hidden).
  const [zoomedOut, setZoomedOut] = useState(false);
  const editable = doc.document !== undefined;
  // Framed once per document, when its layout is first drawn with something to frame; a new system never is (its
  // first drop stays under the pointer instead of being zoomed to, and its blocks are where the user put them).
  const framed = useRef('');
  const frame = settled && graph.nodes.length > 0 && doc.origin !== '' && framed.current !== flowKey;
  // A large system about to be framed is the overview from its first drawing: React Flow would mount (and measure)
  // every node of it at the zoom it was left at, to hide them all a frame later.
  const overview = (zoomedOut || frame) && nodes.length > OVERVIEW_NODES;
  // Beyond the overview, a large system gives React Flow the nodes in and around the view as of the last pan or zoom
  // (canvas/viewWindow.ts: it would mount every node it never measured); the edges of the others are hidden too.
  const large = nodes.length > OVERVIEW_NODES;
  const pane = useRef<HTMLDivElement>(null);
  const [around, setAround] = useState<Rect | undefined>(undefined);
  const follow = (viewport: { x: number; y: number; zoom: number }): void => {
    const r = pane.current?.getBoundingClientRect();
    // In the overview React Flow draws nothing: the window waits until it is left.
    if (large && viewport.zoom >= FAR_ZOOM && r !== undefined && r.width > 0) setAround(viewWindow(viewport, r));
  };
  const allHidden = useMemo(() => (large ? nodes.map((n) => ({ ...n, hidden: true })) : nodes), [nodes, large]);
  const absolute = useMemo(() => (large ? new Map(boxesOf(nodes).map((b) => [b.id, b])) : undefined), [nodes, large]);
  const windowed = useMemo(
    () => (absolute === undefined || around === undefined ? allHidden : outsideHidden(nodes, absolute, around)),
    [nodes, allHidden, absolute, around],
  );
  const flowNodes = overview ? allHidden : large ? windowed : nodes;
  const allEdgesHidden = useMemo(() => edges.map((e) => ({ ...e, hidden: true })), [edges]);
  const windowedEdges = useMemo(() => {
    const hidden = new Set(windowed.filter((n) => n.hidden === true).map((n) => n.id));
    return hidden.size === 0 ? edges : edges.map((e) => (hidden.has(e.source) || hidden.has(e.target) ? { ...e, hidden: true } : e));
  }, [edges, windowed]);
  const flowEdges = overview ? allEdgesHidden : large ? windowedEdges : edges;
  const boxes = useMemo(() => (overview ? boxesOf(nodes) : []), [nodes, overview]);
  // "Fit view" asked for by its control (counted, so each click frames once).
  const [fitAsked, askFit] = useState(0);
  const fitDone = useRef(0);
  useEffect(() => {
    if ((!frame && fitAsked === fitDone.current) || flow.current === null) return;
    // A large system is framed zoomed out: the overview takes over first, so React Flow never mounts every node at once.
    if (nodes.length > OVERVIEW_NODES && !zoomedOut) {
      setZoomedOut(true);
      return;
    }
    if (frame) framed.current = flowKey;
    fitDone.current = fitAsked;
    const instance = flow.current;
    void instance.fitView(FIT).then(() => {
      setZoomedOut(instance.getZoom() < FAR_ZOOM);
      follow(instance.getViewport());
    });
  });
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
  // The other root-level nodes are kept where they are drawn too: a node the user placed is left out of the layout, and
  // the others must not move for it.
  const dropMoved = (): void => {
    setMoving({});
    if (Object.keys(moving).length === 0) return;
    const drawn = Object.fromEntries(placed.filter((n) => n.parentId === undefined && n.type !== 'end').map((n) => [n.id, n.position]));
    store.moveNodes({ ...drawn, ...moving });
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
      ref={pane}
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
        nodes={flowNodes}
        edges={flowEdges}
        nodeTypes={nodeTypes}
        edgeTypes={edgeTypes}
        nodesDraggable={editable}
        nodesConnectable={editable}
        edgesFocusable={false}
        elementsSelectable
        // The stacking order is the layout's (groups, then edges, then blocks: canvas/layout.ts EDGE_Z, NODE_Z), not
        // React Flow's, which lifts the edges of a nested or selected block over the blocks around it.
        zIndexMode="manual"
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
        onPaneClick={(event) => {
          // In the overview, a click on a box selects what it draws.
          const at = overview ? flow.current?.screenToFlowPosition({ x: event.clientX, y: event.clientY }) : undefined;
          const hit = at === undefined ? undefined : hitTest(boxes, at.x, at.y);
          if (hit?.kind === 'block') store.select(hit.id.slice('block:'.length));
          else if (hit?.kind === 'subsystem') store.selectGroup(hit.id.slice('group:'.length));
          else store.select(undefined);
        }}
        onMove={(_, viewport) => {
          // Out of the overview: React Flow gets the nodes around the view at once.
          if (zoomedOut && viewport.zoom >= FAR_ZOOM) follow(viewport);
          setZoomedOut(viewport.zoom < FAR_ZOOM);
        }}
        onMoveEnd={(_, viewport) => follow(viewport)}
        onError={reportCanvasError}
        onlyRenderVisibleElements={nodes.length > OVERVIEW_NODES}
        minZoom={MIN_ZOOM}
      >
        <Background />
        <Panel position="top-left" className="canvas-toggles">
          <label title="dotted edges from each trig to the blocks and trigs its chain steps; the numbers are the order one cycle steps them">
            <input type="checkbox" data-testid="show-triggers" checked={doc.showTriggers} onChange={(e) => store.setShowTriggers(e.target.checked)} /> trigger
            relations
          </label>
        </Panel>
        <Controls showInteractive={false} showFitView={false}>
          <ControlButton className="react-flow__controls-fitview" onClick={() => askFit((n) => n + 1)} title="Fit View" aria-label="Fit View">
            <svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 32 30" aria-hidden="true">
              <path d="M3.692 4.63c0-.53.4-.938.939-.938h5.215V0H4.708C2.13 0 0 2.054 0 4.63v5.216h3.692V4.631zM27.354 0h-5.2v3.692h5.17c.53 0 .984.4.984.939v5.215H32V4.631A4.624 4.624 0 0027.354 0zm.954 24.83c0 .532-.4.94-.939.94h-5.215v3.768h5.215c2.577 0 4.631-2.13 4.631-4.707v-5.139h-3.692v5.139zm-23.677.94c-.531 0-.939-.4-.939-.94v-5.138H0v5.139c0 2.577 2.13 4.707 4.708 4.707h5.138V25.77H4.631z" />
            </svg>
          </ControlButton>
        </Controls>
        {overview ? <Overview boxes={boxes} edges={edges} /> : <MiniMap pannable zoomable style={{ width: 160, height: 100 }} />}
      </ReactFlow>
      {!settled && (
        <div className="layout-running" data-testid="layout-running" role="status">
          <span className="spinner" aria-hidden="true" /> laying out…
        </div>
      )}
    </div>
  );
}
