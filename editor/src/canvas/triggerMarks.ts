// The step order on the canvas (no React): each block a trigger steps gets
// its position in one cycle of its top trigger (`3`, or `trig·3` when the
// model has several top triggers; `2, 5` when two chains step it), and,
// when asked, one dotted edge per trigger relation (a trig -> each block
// and trig its chain0 steps), from the bottom of the trig to the top of
// the block, or to the collapsed subsystem that hides either end.
import type { StepOrder } from '@usc/shared-schema';
import { MarkerType } from '@xyflow/react';
import { blockNodeId, EDGE_Z, groupNodeId, type CanvasEdge, type CanvasNode } from './layout';

/** The handles trigger edges attach to (drawn invisible on every block node, and on a collapsed subsystem). */
export const STEPS_HANDLE = 'steps';
export const STEPPED_HANDLE = 'stepped';

/** The badge text and tooltip of a stepped block. */
export function stepBadge(order: StepOrder, block: string): { text: string; title: string } | undefined {
  const at = order.steps.get(block);
  if (at === undefined || at.length === 0) return undefined;
  const several = order.tops.length > 1;
  return {
    text: at.map((p) => (several ? `${p.top}·${p.index}` : String(p.index))).join(', '),
    title: at.map((p) => `step ${p.index} of a cycle of ${p.top}`).join('; '),
  };
}

/** The nodes with each stepped block's badge in its data (`step`, `stepTitle`); the same objects for the others. */
export function markSteps(nodes: readonly CanvasNode[], order: StepOrder): CanvasNode[] {
  return nodes.map((n) => {
    if (n.type !== 'block') return n;
    const badge = stepBadge(order, n.data.name);
    return badge === undefined ? n : { ...n, data: { ...n.data, step: badge.text, stepTitle: badge.title } };
  });
}

/** The node a block is drawn as: its own, or the outermost collapsed subsystem that hides it; undefined when not drawn. */
function drawnAs(block: string, drawn: ReadonlySet<string>, collapsed: readonly string[]): string | undefined {
  const hiding = [...collapsed].sort((a, b) => a.length - b.length).find((p) => block.startsWith(`${p}/`));
  if (hiding !== undefined) return groupNodeId(hiding);
  const id = blockNodeId(block);
  return drawn.has(id) ? id : undefined;
}

/** One dotted edge per trigger relation whose ends are drawn (on distinct nodes); not selectable, not deletable. */
export function triggerEdges(nodes: readonly CanvasNode[], order: StepOrder, collapsed: readonly string[]): CanvasEdge[] {
  const drawn = new Set(nodes.map((n) => n.id));
  const out: CanvasEdge[] = [];
  const seen = new Set<string>();
  for (const r of order.relations) {
    const source = drawnAs(r.trig, drawn, collapsed);
    const target = drawnAs(r.block, drawn, collapsed);
    const id = `trigger:${source ?? ''}->${target ?? ''}`;
    if (source === undefined || target === undefined || source === target || seen.has(id)) continue;
    seen.add(id);
    out.push({
      id,
      source,
      target,
      sourceHandle: source.startsWith('group:') ? 'out' : STEPS_HANDLE,
      targetHandle: target.startsWith('group:') ? 'in' : STEPPED_HANDLE,
      className: 'trigger-relation',
      markerEnd: { type: MarkerType.ArrowClosed, color: '#0f766e' },
      ariaLabel: `trigger ${r.trig} steps ${r.block}${r.num_steps === 1 ? '' : ` ×${r.num_steps}`}`,
      selectable: false,
      deletable: false,
      focusable: false,
      zIndex: EDGE_Z,
    });
  }
  return out;
}
