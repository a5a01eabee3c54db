import { describe, expect, it } from 'vitest';
import { FetchedFiles, httpFetchText } from './readFetched';

const respond = (status: number, body: string, seen: string[] = []): typeof fetch =>
  (async (url: string) => {
    seen.push(url);
    return new Response(body, { status });
  }) as typeof fetch;

describe('FetchedFiles', () => {
  it('finds a bd.load whose path is computed at run time', async () => {
    const texts: Record<string, string> = {
      'a/root.usc': 'local bd = require("blockdiagram")\nlocal n = "le" .. "af"\nreturn bd.system { subsystems = { x = bd.load("sub/" .. n .. ".usc") } }\n',
      'a/sub/leaf.usc': 'local bd = require("blockdiagram")\nreturn bd.system { subsystems = { y = bd.load("../../b.usc") } }\n',
      'b.usc': 'local bd = require("blockdiagram")\nreturn bd.system { blocks = { { name = "t", type = "ubx/trig" } } }\n',
    };
    const asked: string[] = [];
    const files = new FetchedFiles(async (p) => {
      asked.push(p);
      return texts[p];
    });
    const read = await files.read(['a/root.usc']);
    expect(read.diagnostics).toEqual([]);
    expect(Object.keys(read.files).sort()).toEqual(['a/root.usc', 'a/sub/leaf.usc', 'b.usc']);
    expect(asked).toEqual(['a/root.usc', 'a/sub/leaf.usc', 'b.usc']);
    expect(files.texts()).toEqual(texts);
  });

  it('stops when a missing file stays missing', async () => {
    const files = new FetchedFiles(async (p) =>
      p === 'r.usc' ? 'local bd = require("blockdiagram")\nreturn bd.system { subsystems = { x = bd.load("gone.usc") } }\n' : undefined,
    );
    const read = await files.read(['r.usc']);
    expect(read.diagnostics[0]?.code).toBe('file-not-found');
  });

  it('fetches a file once across reads', async () => {
    const asked: string[] = [];
    const files = new FetchedFiles(async (p) => {
      asked.push(p);
      return 'local bd = require("blockdiagram")\nreturn bd.system {}\n';
    });
    await files.read(['r.usc']);
    await files.read(['./r.usc']);
    expect(asked).toEqual(['r.usc']);
  });
});

describe('httpFetchText', () => {
  it('fetches below the base, each path segment escaped', async () => {
    const seen: string[] = [];
    await expect(httpFetchText('/examples/', respond(200, 'x', seen))('a b/c.usc')).resolves.toBe('x');
    expect(seen).toEqual(['/examples/a%20b/c.usc']);
  });
  it('takes a 404 as a file that does not exist', async () => {
    await expect(httpFetchText('/examples/', respond(404, 'no'))('x.usc')).resolves.toBeUndefined();
  });
  it('rejects other HTTP errors with the status', async () => {
    await expect(httpFetchText('/examples/', respond(500, ''))('x.usc')).rejects.toThrow(/HTTP 500/);
  });
  it('does not leave the served root', async () => {
    const seen: string[] = [];
    await expect(httpFetchText('/examples/', respond(200, 'x', seen))('../secret.usc')).resolves.toBeUndefined();
    await expect(httpFetchText('/examples/', respond(200, 'x', seen))('/etc/x.usc')).resolves.toBeUndefined();
    expect(seen).toEqual([]);
  });
});
