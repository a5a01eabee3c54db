// Names of blocks and ports (composition.md section 2): the grammar every
// reference obeys, in one place for the validator, compose() and the editor.

/** A block or subsystem name: `[A-Za-z_][A-Za-z0-9_-]*`. */
export const NAME_PATTERN = /^[A-Za-z_][A-Za-z0-9_-]*$/;

export function isValidName(name: string): boolean {
  return NAME_PATTERN.test(name);
}

/** Full name of an element declared at `mountPath` ("" is the root). */
export function joinFqn(mountPath: string, name: string): string {
  return mountPath === '' ? name : `${mountPath}/${name}`;
}

/** A block reference: names joined by `/` (`basic/kin`). */
export function isBlockRef(ref: string): boolean {
  return ref.split('/').every(isValidName);
}

/** A connection end: `BLOCK.PORT` (split at the first `.`) or an iblock `BLOCK`. */
export interface PortRef {
  block: string;
  port: string | undefined;
}

/** Splits a connection end; undefined when it is not `BLOCK.PORT` or `BLOCK`. */
export function parsePortRef(ref: string): PortRef | undefined {
  const dot = ref.indexOf('.');
  const block = dot === -1 ? ref : ref.slice(0, dot);
  const port = dot === -1 ? undefined : ref.slice(dot + 1);
  if (!isBlockRef(block) || (port !== undefined && !isValidName(port))) return undefined;
  return { block, port };
}

/** Depth of a mount path: the number of `/`-separated segments ("" is 0). */
export function pathDepth(mountPath: string): number {
  if (mountPath === '') return 0;
  let n = 1;
  for (let i = mountPath.indexOf('/'); i !== -1; i = mountPath.indexOf('/', i + 1)) n++;
  return n;
}

/** Whether `declared` is `at` or below it (every path is below the root ""). */
export function isAtOrBelow(declared: string, at: string): boolean {
  return at === '' || declared === at || declared.startsWith(`${at}/`);
}
