// How the inspector names the system an element or value was declared in.

/** "root" for the root system, else the mount path. */
export function systemLabel(from: string): string {
  return from === '' ? 'root' : from;
}
