// The canvas's node components: a block (name, type, where it comes from,
// input ports left and output ports right as handles), a subsystem group
// (its mount path as label) and the small node of a connection's iblock end.
// Port handles show the port's type and length on hover; dragging from an
// output to an input connects them (the canvas turns it into a command).
// Zoomed out below FAR_ZOOM, where no label can be read, a block draws its
// name and its handles only: far fewer elements to paint while panning.
import { Handle, Position, useStore, type NodeProps } from '@xyflow/react';
import { FAR_ZOOM } from './Overview';
import { STEPPED_HANDLE, STEPS_HANDLE } from '../../canvas/triggerMarks';
import {
  BLOCK_IN,
  BLOCK_OUT,
  inHandle,
  isSmallBlock,
  outHandle,
  portRowY,
  type BlockNode as BlockNodeType,
  type EndNode as EndNodeType,
  type GroupNode as GroupNodeType,
  type PortView,
} from '../../canvas/layout';

function portTitle(p: PortView): string {
  return p.type === null ? `${p.name}: not in the catalog` : `${p.name}: ${p.type}${p.len === 1 ? '' : `[${p.len}]`}`;
}

/** Below FAR_ZOOM a block's type, origin and port labels are left out (12 px text would be under 4 px). */
const isFar = (s: { transform: [number, number, number] }): boolean => s.transform[2] < FAR_ZOOM;

function PortRow({ port, index, side, far }: { port: PortView; index: number; side: 'in' | 'out'; far: boolean }) {
  const top = portRowY(index);
  return (
    <>
      <Handle
        type={side === 'in' ? 'target' : 'source'}
        position={side === 'in' ? Position.Left : Position.Right}
        id={side === 'in' ? inHandle(port.name) : outHandle(port.name)}
        style={{ top }}
        title={portTitle(port)}
        data-testid="handle"
        data-handle={`${side}:${port.name}`}
      />
      {!far && (
        <span
          className={`port port-${side}${port.type === null ? ' untyped' : ''}`}
          style={{ top }}
          title={portTitle(port)}
          data-testid="port"
          data-port={`${side}:${port.name}`}
        >
          {port.name}
        </span>
      )}
    </>
  );
}

/** Handles on the block itself, for connections whose end is the block (an iblock). */
function BlockHandles({ connectable = true }: { connectable?: boolean }) {
  return (
    <>
      <Handle type="target" position={Position.Left} id={BLOCK_IN} isConnectable={connectable} className="block-handle" />
      <Handle type="source" position={Position.Right} id={BLOCK_OUT} isConnectable={connectable} className="block-handle" />
    </>
  );
}

export function BlockNode({ data, selected }: NodeProps<BlockNodeType>) {
  const small = isSmallBlock(data);
  const removed = data.removed === true;
  const far = useStore(isFar);
  return (
    <div
      className={`block-node kind-${data.kind}${small ? ' small' : ''}${data.from === '' ? '' : ' inherited'}${selected ? ' selected' : ''}${removed ? ' removed' : ''}${data.overridden === true ? ' overridden' : ''}${far ? ' far' : ''}`}
      data-testid={removed ? 'removed-node' : 'block-node'}
      data-name={data.name}
      data-from={data.from}
      data-overridden={data.overridden === true}
    >
      {removed && (
        <button type="button" className="block-restore" title={`removed here: restore ${data.name}`} aria-label={`restore ${data.name}`}>
          removed · restore
        </button>
      )}
      <div className="block-title">{data.label}</div>
      {data.step !== undefined && (
        <span className="step-badge" data-testid="step-order" title={data.stepTitle}>
          {data.step}
        </span>
      )}
      {!far && <div className="block-type">{data.type}</div>}
      {!small && !far && (
        <div className="block-from">
          {data.from === '' ? 'root' : `from ${data.from}`}
          {data.overridden === true && (
            <span className="overridden" data-testid="overridden" title="some of its configuration is set above its own system">
              {' '}
              · overridden
            </span>
          )}
        </div>
      )}
      {data.inputs.map((p, i) => (
        <PortRow key={`in:${p.name}`} port={p} index={i} side="in" far={far} />
      ))}
      {data.outputs.map((p, i) => (
        <PortRow key={`out:${p.name}`} port={p} index={i} side="out" far={far} />
      ))}
      {data.blockHandles && <BlockHandles />}
      <StepHandles />
    </div>
  );
}

/** Where trigger relations (dotted, drawn on request) leave a trig and reach what it steps; not for connecting. */
function StepHandles() {
  return (
    <>
      <Handle type="source" position={Position.Bottom} id={STEPS_HANDLE} isConnectable={false} className="step-handle" />
      <Handle type="target" position={Position.Top} id={STEPPED_HANDLE} isConnectable={false} className="step-handle" />
    </>
  );
}

/** A subsystem; its label's toggle (handled by the canvas's node click) collapses and expands it. */
export function GroupNode({ data, selected }: NodeProps<GroupNodeType>) {
  return (
    <div
      className={`group-node${data.collapsed ? ' collapsed' : ''}${selected ? ' selected' : ''}`}
      data-testid="subsystem-node"
      data-path={data.path}
      data-collapsed={data.collapsed}
    >
      <div className="group-label" title={`subsystem mounted at ${data.path}`}>
        <button
          type="button"
          className="group-toggle"
          data-testid="subsystem-toggle"
          aria-expanded={!data.collapsed}
          aria-label={`${data.collapsed ? 'expand' : 'collapse'} ${data.path}`}
        >
          {data.collapsed ? '▸' : '▾'}
        </button>
        {data.path}
        {!data.path.includes('/') && (
          <button type="button" className="group-remove" data-testid="subsystem-unmount" title={`unmount ${data.path}`} aria-label={`unmount ${data.path}`}>
            ×
          </button>
        )}
      </div>
      {data.collapsed && (
        <>
          <div className="group-summary">{data.blocks === 1 ? '1 block' : `${data.blocks} blocks`}</div>
          <BlockHandles connectable={false} />
        </>
      )}
    </div>
  );
}

export function EndNode({ data }: NodeProps<EndNodeType>) {
  return (
    <div className="end-node" data-testid="end-node" title={data.type}>
      <div className="block-title">{data.label}</div>
      <div className="block-type">{data.type}</div>
      <BlockHandles connectable={false} />
    </div>
  );
}

export const nodeTypes = { block: BlockNode, subsystem: GroupNode, end: EndNode };
