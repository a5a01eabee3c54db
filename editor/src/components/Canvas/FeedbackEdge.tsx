// An edge whose target is not right of its source (a feedback loop, a
// block feeding itself): out of the source to the right, back along the
// canvas y the layout gave it under both nodes, into the target from the left.
import { BaseEdge, type EdgeProps } from '@xyflow/react';
import { FEEDBACK_LEAD as LEAD, type CanvasEdge } from '../../canvas/layout';
import { RoutedEdge } from './RoutedEdge';

export function FeedbackEdge({ sourceX, sourceY, targetX, targetY, data, markerEnd, style, interactionWidth }: EdgeProps<CanvasEdge>) {
  const below = data?.below ?? Math.max(sourceY, targetY) + 40;
  const path = `M ${sourceX} ${sourceY} H ${sourceX + LEAD} V ${below} H ${targetX - LEAD} V ${targetY} H ${targetX}`;
  return <BaseEdge path={path} markerEnd={markerEnd} style={style} interactionWidth={interactionWidth} />;
}

export const edgeTypes = { feedback: FeedbackEdge, routed: RoutedEdge };
