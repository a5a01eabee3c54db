// Fetches the list of example systems the server offers (see examples-plugin.ts).
export async function fetchExampleList(fetchImpl: typeof fetch = fetch): Promise<string[]> {
  const res = await fetchImpl('/examples/index.json');
  if (!res.ok) throw new Error(`GET /examples/index.json: HTTP ${res.status}`);
  const body: unknown = await res.json();
  if (!Array.isArray(body) || !body.every((x) => typeof x === 'string')) {
    throw new Error('/examples/index.json: expected a JSON array of file names');
  }
  return body;
}
