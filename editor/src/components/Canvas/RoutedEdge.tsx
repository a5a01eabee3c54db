// An edge ELK routed (orthogonally, around the boxes of its level): its
// route is relative to the source handle, so it follows when the subsystem
// around it moves. If its ends no longer are where the route ends (a node
// being dragged), it is drawn as React Flow's default edge.
import { BaseEdge, getBezierPath, type EdgeProps } from '@xyflow/react';
import type { CanvasEdge } from '../../canvas/layout';

const SLACK = 6; // px the handles may lie off the route's ends

export function RoutedEdge({
  sourceX,
  sourceY,
  targetX,
  targetY,
  sourcePosition,
  targetPosition,
  data,
  markerEnd,
  style,
  interactionWidth,
}: EdgeProps<CanvasEdge>) {
  const route = data?.route ?? [];
  const last = route[route.length - 1];
  const fits = last !== undefined && Math.abs(sourceX + last.x - targetX) <= SLACK && Math.abs(sourceY + last.y - targetY) <= SLACK;
  let path: string;
  if (fits) {
    // The bends as ELK placed them; the first and last leg meet the handles level with them.
    const bends = route.slice(1, -1).map((p) => ({ x: sourceX + p.x, y: sourceY + p.y }));
    const first = bends[0];
    const end = bends[bends.length - 1];
    if (first !== undefined && Math.abs(first.y - sourceY) <= SLACK) first.y = sourceY;
    if (end !== undefined && Math.abs(end.y - targetY) <= SLACK) end.y = targetY;
    path = [`M ${sourceX} ${sourceY}`, ...bends.map((p) => `L ${p.x} ${p.y}`), `L ${targetX} ${targetY}`].join(' ');
  } else {
    [path] = getBezierPath({ sourceX, sourceY, targetX, targetY, sourcePosition, targetPosition });
  }
  // A straight level edge has no height of its own: the dot at its source gives it a box to point at.
  return (
    <>
      <BaseEdge path={path} markerEnd={markerEnd} style={style} interactionWidth={interactionWidth} />
      <circle cx={sourceX} cy={sourceY} r={3} fill="transparent" />
    </>
  );
}
