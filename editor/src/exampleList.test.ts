import { describe, expect, it } from 'vitest';
import { examplesByFolder, fetchExampleList } from './exampleList';

const respond = (status: number, body: unknown): typeof fetch => (async () => new Response(JSON.stringify(body), { status })) as typeof fetch;

describe('fetchExampleList', () => {
  it('returns the file names the server lists', async () => {
    await expect(fetchExampleList(respond(200, ['flat/pid.usc']))).resolves.toEqual(['flat/pid.usc']);
  });
  it('refuses a body that is not a list of names', async () => {
    await expect(fetchExampleList(respond(200, { x: 1 }))).rejects.toThrow(/expected a JSON array/);
  });
  it('reports an HTTP error with its status', async () => {
    await expect(fetchExampleList(respond(404, []))).rejects.toThrow(/HTTP 404/);
  });
});

describe('examplesByFolder', () => {
  it('groups systems by folder in list order, leaving out the block catalog and other files', () => {
    expect(examplesByFolder(['catalog.json', 'a/x.usc', 'a/y.json', 'b/c/z.usc', 'top.usc', 'a/README.md'])).toEqual([
      ['a', ['a/x.usc', 'a/y.json']],
      ['b/c', ['b/c/z.usc']],
      ['', ['top.usc']],
    ]);
  });
});
