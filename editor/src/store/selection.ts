// The selection: a set of blocks, connections and subsystems (no React).
// The single-selection fields of the state (`selected`, ...) are derived
// from it: set when exactly one element is selected. Deleting it is one
// batch of the canvas's delete commands (all or none, one undo step).
import type { FlatModel, SingleCommand } from '@usc/shared-schema';
import { deleteCommands } from '../canvas/gestures';
import { blockNodeId, groupNodeId } from '../canvas/layout';
import { NO_SELECTION, type ConnectionKey, type Selection, type SelectionElement, type SingleSelection } from './state';

export const selectionSize = (s: Selection): number => s.blocks.length + s.groups.length + s.connections.length;

/** The selection and the single-selection fields it gives, to set into the state together. */
export function selectionState(selection: Selection): SingleSelection & { selection: Selection } {
  const one = selectionSize(selection) === 1;
  return {
    selection,
    selected: one ? selection.blocks[0] : undefined,
    selectedConnection: one ? selection.connections[0] : undefined,
    selectedGroup: one ? selection.groups[0] : undefined,
  };
}

const sameConnection = (a: ConnectionKey, b: ConnectionKey): boolean => a.src === b.src && a.tgt === b.tgt;

/** Whether `e` is in `s`. */
export function isSelected(s: Selection, e: SelectionElement): boolean {
  if (e.kind === 'block') return s.blocks.includes(e.name);
  if (e.kind === 'group') return s.groups.includes(e.path);
  return s.connections.some((c) => sameConnection(c, e));
}

/** `s` with each element of `changes` added (selected) or taken out (not); an element already so stays where it is. */
export function withChanges(s: Selection, changes: readonly { element: SelectionElement; selected: boolean }[]): Selection {
  let { blocks, groups, connections } = s;
  for (const { element: e, selected } of changes) {
    if (isSelected({ blocks, groups, connections }, e) === selected) continue;
    if (e.kind === 'block') blocks = selected ? [...blocks, e.name] : blocks.filter((b) => b !== e.name);
    else if (e.kind === 'group') groups = selected ? [...groups, e.path] : groups.filter((g) => g !== e.path);
    else connections = selected ? [...connections, { src: e.src, tgt: e.tgt }] : connections.filter((c) => !sameConnection(c, e));
  }
  return blocks === s.blocks && groups === s.groups && connections === s.connections ? s : { blocks, groups, connections };
}

/** What a selection is checked against, made once per flat model (a click must not walk a large model). */
interface FlatNames {
  mounts: string[];
  mountSet: Set<string>;
  blocks: Set<string>;
  connections: Set<string>;
}
const namesOf = new WeakMap<FlatModel, FlatNames>();
const connectionName = (c: { src: string | null; tgt: string | null }): string =>
  `${c.src ?? ''}\u0000${c.tgt ?? ''}\u0000${c.src === null ? 0 : 1}${c.tgt === null ? 0 : 1}`;

function flatNames(flat: FlatModel): FlatNames {
  let names = namesOf.get(flat);
  if (names === undefined) {
    const paths = new Set<string>();
    for (const b of flat.blocks) {
      const parts = b.name.split('/');
      for (let i = 1; i < parts.length; i++) paths.add(parts.slice(0, i).join('/'));
    }
    const mounts = [...paths].sort();
    names = { mounts, mountSet: new Set(mounts), blocks: new Set(flat.blocks.map((b) => b.name)), connections: new Set(flat.connections.map(connectionName)) };
    namesOf.set(flat, names);
  }
  return names;
}

/** Mount paths of the subsystems of `flat` (every path a block's full name lies under), parents first. */
export function mountPaths(flat: FlatModel): string[] {
  return [...flatNames(flat).mounts];
}

const under = (name: string, path: string): boolean => name.startsWith(`${path}/`);

/** The part of `s` that is still in `flat` (undefined: nothing), blocks hidden in a `collapsed` subsystem taken out. */
export function existingSelection(s: Selection, flat: FlatModel | undefined, collapsed: readonly string[] = []): Selection {
  if (flat === undefined) return selectionSize(s) === 0 ? s : NO_SELECTION;
  if (selectionSize(s) === 0) return s;
  const names = flatNames(flat);
  const blocks = s.blocks.filter((b) => names.blocks.has(b) && !collapsed.some((p) => under(b, p)));
  const groups = s.groups.filter((g) => names.mountSet.has(g));
  const connections = s.connections.filter((c) => names.connections.has(connectionName(c)));
  return blocks.length === s.blocks.length && groups.length === s.groups.length && connections.length === s.connections.length
    ? s
    : { blocks, groups, connections };
}

/** Everything of `flat` the canvas draws: the blocks not hidden in a `collapsed` subsystem, every subsystem, every connection. */
export function allOf(flat: FlatModel, collapsed: readonly string[] = []): Selection {
  return {
    blocks: flat.blocks.map((b) => b.name).filter((b) => !collapsed.some((p) => under(b, p))),
    groups: mountPaths(flat),
    connections: flat.connections.map((c) => ({ src: c.src, tgt: c.tgt })),
  };
}

/** The block of `flat` a connection end (`BLOCK.PORT` or `BLOCK`) belongs to, as a canvas node id; '' for none. */
function endNode(flat: FlatModel, end: string | null): string {
  if (end === null) return '';
  const block = flat.blocks.find((b) => end === b.name || end.startsWith(`${b.name}.`));
  return block === undefined ? '' : blockNodeId(block.name);
}

/** The commands that delete `s` from `flat`: the canvas's delete commands of the selected nodes and connections. */
export function selectionDeleteCommands(s: Selection, flat: FlatModel): SingleCommand[] {
  const nodes = [...s.groups.map((g) => ({ id: groupNodeId(g) })), ...s.blocks.map((b) => ({ id: blockNodeId(b) }))];
  const edges = s.connections.map((c) => ({ source: endNode(flat, c.src), target: endNode(flat, c.tgt), data: { src: c.src, tgt: c.tgt, type: undefined } }));
  return deleteCommands(nodes, edges);
}
