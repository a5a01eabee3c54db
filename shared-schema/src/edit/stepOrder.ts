// The step order of a flat model, as the canvas draws it: which trigger
// steps which block (each entry of a trigger's chain0, the chain a trig
// runs unless switched), and the position at which one cycle of each top
// trigger (one that no trigger steps) reaches every block, the chains of
// the trigs it steps followed in place. A chain entry is one position
// (num_steps repeats it there); a trigger stepped again while its own chain
// is being followed (a cycle the runtime would recurse into) is not
// followed again.
import { compareBytes } from '../canonical.js';
import type { Catalog } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import { chainOf, isTrig } from './chains.js';

/** `trig` steps `block` (an entry of its chain0), `num_steps` times at that place. */
export interface TriggerRelation {
  trig: string;
  block: string;
  num_steps: number;
}

/** Where one cycle of the top trigger `top` steps a block: its `index`-th step (from 1). */
export interface StepPosition {
  top: string;
  index: number;
}

export interface StepOrder {
  /** Trigger blocks no trigger steps, in byte order. */
  tops: string[];
  /** Every chain0 entry of every trigger block, in chain order per trigger, triggers in byte order. */
  relations: TriggerRelation[];
  /** The positions of each stepped block (several when more than one chain steps it), tops in byte order. */
  steps: Map<string, StepPosition[]>;
}

/** The trigger relations and step positions of `flat`. Never throws. */
export function stepOrder(flat: FlatModel, catalog: Catalog | undefined): StepOrder {
  const triggers = flat.blocks
    .map((b) => b.name)
    .filter((n) => isTrig({ flat, catalog }, n))
    .sort(compareBytes);
  const chains = new Map(triggers.map((t) => [t, chainOf(flat, t)]));
  const relations = triggers.flatMap((trig) => (chains.get(trig) ?? []).map((e) => ({ trig, block: e.block, num_steps: e.num_steps })));
  const stepped = new Set(relations.map((r) => r.block));
  const tops = triggers.filter((t) => !stepped.has(t));
  const steps = new Map<string, StepPosition[]>();
  for (const top of tops) {
    let index = 0;
    const follow = (trig: string, path: readonly string[]): void => {
      for (const e of chains.get(trig) ?? []) {
        index += 1;
        steps.set(e.block, [...(steps.get(e.block) ?? []), { top, index }]);
        if (chains.has(e.block) && !path.includes(e.block)) follow(e.block, [...path, e.block]);
      }
    };
    follow(top, [top]);
  }
  return { tops, relations, steps };
}
