// The watchdog of the isolated reader, with workers made here: what it
// forwards, when it ends a worker and what it reports then. The real
// workers: node/isolated.test.ts (worker threads) and the editor's e2e.
import { describe, expect, it } from 'vitest';
import { formatDiagnostic } from './diagnostics.js';
import { IsolatedReader, serveRead, type ReadMessage, type ReadRequest, type ReaderWorker } from './isolated-read.js';

/** A worker that answers each request with `script` (messages posted in order, each after a tick). */
function fakeWorker(script: (request: ReadRequest) => ReadMessage[] | 'hang' | 'die', log: string[]): () => ReaderWorker {
  let n = 0;
  return () => {
    const id = ++n;
    let onMessage: (m: ReadMessage) => void = () => {};
    let onDeath: (why: string) => void = () => {};
    log.push(`spawn ${id}`);
    return {
      post: (request) => {
        const answer = script(request);
        if (answer === 'die') setTimeout(() => onDeath('memory'), 1);
        else if (answer !== 'hang') answer.forEach((m, i) => setTimeout(() => onMessage(m), i + 1));
      },
      listen: (m, d) => {
        onMessage = m;
        onDeath = d;
      },
      terminate: () => log.push(`terminate ${id}`),
    };
  };
}

const done = (root: string): ReadMessage => ({ kind: 'done', result: { roots: [root], files: {}, diagnostics: [] }, asked: ['x.usc'] });

describe('IsolatedReader', () => {
  it('forwards print and file messages and answers with the result and what was asked', async () => {
    const log: string[] = [];
    const reader = new IsolatedReader(
      fakeWorker((r) => [{ kind: 'started' }, { kind: 'file', path: 'a.usc' }, { kind: 'print', line: 'hi' }, done(r.roots[0] ?? '')], log),
    );
    const printed: string[] = [];
    const files: string[] = [];
    const r = await reader.read(['./a.usc'], { 'a.usc': 'text' }, { print: (l) => printed.push(l), onFile: (f) => files.push(f) });
    expect(r).toEqual({ result: { roots: ['./a.usc'], files: {}, diagnostics: [] }, asked: ['x.usc'] });
    expect(printed).toEqual(['hi']);
    expect(files).toEqual(['a.usc']);
    await reader.read(['b.usc'], undefined);
    expect(log).toEqual(['spawn 1']);
  });

  it('ends a worker past the time limit, reports the file it was reading, and starts a new one', async () => {
    const log: string[] = [];
    const reader = new IsolatedReader(
      fakeWorker(
        (r) => (r.roots[0] === 'slow.usc' ? [{ kind: 'started' }, { kind: 'file', path: 'lib/deep.usc' }] : [{ kind: 'started' }, done('ok.usc')]),
        log,
      ),
      { graceMs: 0 },
    );
    const slow = await reader.read(['slow.usc'], undefined, { maxTime: 20 });
    expect(slow.result.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["lib/deep.usc: took longer than 0.02 s (the usc reader's time limit)"]);
    expect((await reader.read(['ok.usc'], undefined)).result.diagnostics).toEqual([]);
    expect(log).toEqual(['spawn 1', 'terminate 1', 'spawn 2']);
  });

  it('reports a worker that does not start, and one that dies of its memory limit', async () => {
    const log: string[] = [];
    const hanging = new IsolatedReader(
      fakeWorker(() => 'hang', log),
      { startMs: 20 },
    );
    expect((await hanging.read(['a.usc'], undefined)).result.diagnostics.map((d) => formatDiagnostic(d))).toEqual([
      'a.usc: the usc reader did not start within 0.02 s',
    ]);
    const dying = new IsolatedReader(
      fakeWorker(() => 'die', log),
      { memoryMb: 64 },
    );
    expect((await dying.read(['b.json'], undefined)).result.diagnostics.map((d) => formatDiagnostic(d))).toEqual([
      "b.json: needed more than 64 MB (the usc reader's memory limit)",
    ]);
  });

  it('reads one request at a time, in order', async () => {
    const log: string[] = [];
    const reader = new IsolatedReader(
      fakeWorker((r) => {
        log.push(`read ${r.roots[0]}`);
        return [{ kind: 'started' }, done(r.roots[0] ?? '')];
      }, log),
    );
    const all = await Promise.all(['a.usc', 'b.usc', 'c.usc'].map((f) => reader.read([f], undefined)));
    expect(all.map((r) => r.result.roots[0])).toEqual(['a.usc', 'b.usc', 'c.usc']);
    expect(log).toEqual(['spawn 1', 'read a.usc', 'read b.usc', 'read c.usc']);
  });
});

describe('serveRead', () => {
  it('reads the texts of the request and names the paths it lacked', async () => {
    const posted: ReadMessage[] = [];
    await serveRead(
      { roots: ['a.usc'], files: { 'a.usc': 'return bd.system { subsystems = { b = bd.load("b.usc") } }', 'b.usc': null }, options: {} },
      undefined,
      (m) => posted.push(m),
    );
    expect(posted[0]).toEqual({ kind: 'started' });
    const last = posted[posted.length - 1];
    expect(last?.kind === 'done' && last.result.diagnostics.map((d) => formatDiagnostic(d))).toEqual(["a.usc:1: cannot find usc file 'b.usc' (tried: b.usc)"]);
    const missing: ReadMessage[] = [];
    await serveRead({ roots: ['a.usc'], files: { 'a.usc': 'return bd.system { subsystems = { c = bd.load("c.usc") } }' }, options: {} }, undefined, (m) =>
      missing.push(m),
    );
    const answer = missing[missing.length - 1];
    expect(answer?.kind === 'done' && answer.asked).toEqual(['c.usc']);
  });

  it("posts the usc files' print lines and each file it reads, between started and done", async () => {
    const posted: ReadMessage[] = [];
    await serveRead(
      {
        roots: ['a.usc'],
        files: { 'a.usc': 'print("from a")\nreturn bd.system { subsystems = { b = bd.load("b.usc") } }', 'b.usc': 'print("from b", 2)\nreturn bd.system {}' },
        options: {},
      },
      undefined,
      (m) => posted.push(m),
    );
    const progress = posted.filter((m) => m.kind === 'print' || m.kind === 'file').map((m) => (m.kind === 'print' ? `print ${m.line}` : `file ${m.path}`));
    expect(progress).toContain('print from a');
    expect(progress).toContain('print from b\t2');
    expect(progress.indexOf('print from a')).toBeLessThan(progress.indexOf('print from b\t2'));
    expect(progress.some((p) => p.startsWith('file ') && p.endsWith('b.usc'))).toBe(true);
    expect(posted[0]).toEqual({ kind: 'started' });
    expect(posted[posted.length - 1]?.kind).toBe('done');
  });
});
