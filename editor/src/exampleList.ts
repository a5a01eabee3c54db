// The list of example systems the server offers (see examples-plugin.ts), and how the sidebar groups it.
export async function fetchExampleList(fetchImpl: typeof fetch = fetch): Promise<string[]> {
  const res = await fetchImpl('/examples/index.json');
  if (!res.ok) throw new Error(`GET /examples/index.json: HTTP ${res.status}`);
  const body: unknown = await res.json();
  if (!Array.isArray(body) || !body.every((x) => typeof x === 'string')) {
    throw new Error('/examples/index.json: expected a JSON array of file names');
  }
  return body;
}

/** Files of the list a user can open as a system (the block catalog is not one), by folder, in list order. */
export function examplesByFolder(names: readonly string[]): [string, string[]][] {
  const folders = new Map<string, string[]>();
  for (const n of names) {
    if (!n.endsWith('.usc') && !(n.endsWith('.json') && n !== 'catalog.json')) continue;
    const folder = n.includes('/') ? n.slice(0, n.lastIndexOf('/')) : '';
    folders.set(folder, [...(folders.get(folder) ?? []), n]);
  }
  return [...folders];
}
