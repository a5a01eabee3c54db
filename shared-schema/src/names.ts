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
