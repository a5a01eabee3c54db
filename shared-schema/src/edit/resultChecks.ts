// Checks of a command's composed result against the document before it:
// what compose() takes but the runtime or the editor's own rules do not (a
// connection a value change breaks, an input a restore drives twice, a
// trigger that would step itself). Each names only what the command made
// new, so a document opened with such a problem can still be edited.
import type { Catalog } from '../catalog.js';
import type { FlatModel } from '../flat.js';
import { isTrig } from './chains.js';
import type { ComposedDocument } from './document.js';
import type { Refusal } from './result.js';

const PORT_CODES = new Set(['unknown-port', 'port-direction', 'port-mismatch', 'not-an-iblock']);

/**
 * A connection problem the result has and the document before it had not:
 * a value that changes a port (its length or type config) under an existing
 * connection, said as the reason the value is refused.
 */
export function brokenConnection(current: ComposedDocument, next: ComposedDocument, path: string): Refusal | undefined {
  const before = new Set(current.connectionChecks.filter((d) => PORT_CODES.has(d.code)).map((d) => d.message));
  const found = next.connectionChecks.find((d) => PORT_CODES.has(d.code) && !before.has(d.message));
  return found === undefined
    ? undefined
    : { reason: `the change would break a connection: ${found.message} (to change both ends, delete the connection, change them, connect again)`, path };
}

/**
 * An input port that `next` drives by two connections and `now` did not:
 * restoring a removed block or connection brings its connections back,
 * also into an input the user has connected anew since (connect refuses that).
 */
export function drivenTwice(now: FlatModel, next: FlatModel): Refusal | undefined {
  const drivers = (flat: FlatModel): Map<string, string[]> => {
    const m = new Map<string, string[]>();
    for (const k of flat.connections) if (k.tgt !== null && k.tgt.includes('.')) m.set(k.tgt, [...(m.get(k.tgt) ?? []), k.src ?? k.type ?? '?']);
    return m;
  };
  const before = drivers(now);
  for (const [tgt, srcs] of drivers(next)) {
    if (srcs.length > 1 && (before.get(tgt)?.length ?? 0) < srcs.length) {
      return { reason: `input '${tgt}' would be driven by both '${srcs[0] ?? ''}' and '${srcs[1] ?? ''}'; delete one of these connections first`, path: '$' };
    }
  }
  return undefined;
}

/** `T.chainN` of every trigger block of `flat` whose chain steps the trigger itself (the runtime refuses to start it). */
function selfStepping(flat: FlatModel, catalog: Catalog | undefined): string[] {
  // The chains first, the (slower) trigger test only for a block whose chain names it: linear in the model's size.
  return flat.configurations.flatMap((c) => {
    const chains = Object.entries(c.config).flatMap(([k, v]) =>
      /^chain[0-9]+$/.test(k) && Array.isArray(v) && v.some((e) => typeof e === 'object' && !Array.isArray(e) && e['b'] === `#${c.name}`)
        ? [`${c.name}.${k}`]
        : [],
    );
    return chains.length > 0 && isTrig({ flat, catalog }, c.name) ? chains : [];
  });
}

/** A trigger that `next` makes step itself (a chain written so, or a schedule that counts the trig among its nodes). */
export function stepsItself(current: ComposedDocument, next: ComposedDocument, catalog: Catalog | undefined): Refusal | undefined {
  const before = new Set(current.composed.flat === undefined ? [] : selfStepping(current.composed.flat, catalog));
  const found = next.composed.flat === undefined ? undefined : selfStepping(next.composed.flat, catalog).find((x) => !before.has(x));
  if (found === undefined) return undefined;
  const [trig, chain] = [found.slice(0, found.lastIndexOf('.')), found.slice(found.lastIndexOf('.') + 1)];
  return { reason: `${chain} of '${trig}' would step '${trig}' itself: a trigger cannot step itself`, path: '$' };
}
