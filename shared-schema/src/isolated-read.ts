// The usc reader where it can be stopped from outside: readModel() runs in
// a worker (a Web Worker in the browser, a worker thread in Node), and a
// watchdog here ends the worker when a read runs past its time limit, or
// reports it when the worker dies of its memory limit. The in-VM step,
// memory and time limits stay the first line (they name the usc line); the
// watchdog is the bound for what they cannot see: C work in the Lua VM (a
// 16 MB file compiling), the JavaScript side of a read. This module is the
// protocol and the watchdog, browser-safe; the workers themselves are
// src/node/read-worker.ts and the editor's store/readWorker.ts.
import { diagnostic, type Diagnostic } from './diagnostics.js';
import { DEFAULT_MAX_TIME, DEFAULT_WORKER_MEMORY_MB, secondsText } from './limits.js';
import { normalizePath, type FileProvider } from './paths.js';
import { readModel, timeLimitMessage, type ReadOptions, type ReadResult } from './usc-reader.js';

/** The options that cross to the worker (functions do not: print and onFile come back as messages). */
export type WorkerReadOptions = Pick<ReadOptions, 'searchPath' | 'maxSteps' | 'maxMemory' | 'maxTime' | 'wasmUri'>;

/** One read for the worker. `files`: the texts it may read (null: known not to exist); without, the worker's own provider (Node: the disk). */
export interface ReadRequest {
  roots: string[];
  files?: Record<string, string | null> | undefined;
  options: WorkerReadOptions;
}

/** What the worker posts back while and when it has read: `started` as the read begins (the time limit counts from there), `asked`: paths read that `files` did not have. */
export type ReadMessage =
  { kind: 'started' } | { kind: 'file'; path: string } | { kind: 'print'; line: string } | { kind: 'done'; result: ReadResult; asked: string[] };

/**
 * The worker side: reads one request and posts its progress, print lines
 * and result. `provider` is used when the request brings no files.
 */
export async function serveRead(request: ReadRequest, provider: FileProvider | undefined, post: (message: ReadMessage) => void): Promise<void> {
  const asked = new Set<string>();
  const given = request.files;
  const files: FileProvider =
    given === undefined && provider !== undefined
      ? provider
      : {
          read: (path) => {
            const p = normalizePath(path);
            const text = given?.[p];
            if (text === undefined) asked.add(p);
            return text ?? undefined;
          },
        };
  post({ kind: 'started' });
  const result = await readModel(request.roots, files, {
    ...request.options,
    print: (line) => post({ kind: 'print', line }),
    onFile: (path) => post({ kind: 'file', path }),
  });
  post({ kind: 'done', result, asked: [...asked] });
}

/** A worker as the watchdog drives it (Node's worker_threads.Worker and the browser's Worker, wrapped). */
export interface ReaderWorker {
  post(request: ReadRequest): void;
  /** `onMessage` for each message; `onDeath` once if the worker dies: `memory` for its memory limit, else what happened. */
  listen(onMessage: (message: ReadMessage) => void, onDeath: (why: 'memory' | string) => void): void;
  terminate(): void;
}

export interface IsolatedReaderOptions {
  /** Megabytes the worker may use, as its spawn function set it: only for the message. */
  memoryMb?: number | undefined;
  /** Milliseconds the watchdog waits past maxTime before ending the worker (the VM's own check names the line first). Default 1,000. */
  graceMs?: number | undefined;
  /** Milliseconds a worker may take to start a read (to load and compile its code). Default 30,000. */
  startMs?: number | undefined;
}

/** A read's answer: the reader's result, and the paths the worker asked for that the request did not have. */
export interface IsolatedResult {
  result: ReadResult;
  asked: string[];
}

/** The message of a read whose worker died of its memory limit. */
export function memoryLimitMessage(mb: number): string {
  return `needed more than ${mb} MB (the usc reader's memory limit)`;
}

/**
 * Reads through workers from `spawn`, one read at a time, one worker
 * reused until a read has to be stopped. A read past its time limit or
 * killed by the memory limit is a `lua-limit` diagnostic at the file being
 * read then (`FILE: took longer than 10 s ...`), never a rejection; only a
 * worker that cannot start rejects.
 */
export class IsolatedReader {
  private worker: ReaderWorker | undefined;
  private current: ((m: ReadMessage) => void) | undefined;
  private died: ((why: string) => void) | undefined;
  private queue: Promise<unknown> = Promise.resolve();

  constructor(
    private readonly spawn: () => ReaderWorker,
    private readonly options: IsolatedReaderOptions = {},
  ) {}

  /** Reads `roots` in the worker; `print` and `onFile` as readModel's options. */
  read(
    roots: readonly string[],
    files: Record<string, string | null> | undefined,
    options: WorkerReadOptions & Pick<ReadOptions, 'print' | 'onFile'> = {},
  ): Promise<IsolatedResult> {
    const run = this.queue.then(() => this.readNow(roots, files, options));
    this.queue = run.catch(() => undefined);
    return run;
  }

  /** Ends the worker (a Node process exits only then). */
  close(): void {
    this.worker?.terminate();
    this.worker = undefined;
  }

  private ensureWorker(): ReaderWorker {
    if (this.worker !== undefined) return this.worker;
    const worker = this.spawn();
    // A worker ended by the watchdog is no longer this.worker: what it still says is dropped.
    worker.listen(
      (m) => {
        if (this.worker === worker) this.current?.(m);
      },
      (why) => {
        if (this.worker !== worker) return;
        this.worker = undefined;
        this.died?.(why);
      },
    );
    this.worker = worker;
    return worker;
  }

  private readNow(
    roots: readonly string[],
    files: Record<string, string | null> | undefined,
    { print, onFile, ...options }: WorkerReadOptions & Pick<ReadOptions, 'print' | 'onFile'>,
  ): Promise<IsolatedResult> {
    const worker = this.ensureWorker();
    const maxTime = options.maxTime ?? DEFAULT_MAX_TIME;
    const normalized = roots.map(normalizePath);
    let reading = normalized[0] ?? '';
    return new Promise<IsolatedResult>((resolve) => {
      const stopped = (message: string): void => {
        finish();
        const d: Diagnostic = diagnostic('lua-limit', '', message, { file: reading });
        resolve({ result: { roots: normalized, files: {}, diagnostics: [d] }, asked: [] });
      };
      const stop = (message: string): void => {
        worker.terminate();
        if (this.worker === worker) this.worker = undefined;
        stopped(message);
      };
      // Until the worker says it started: its start-up; then the read's own time limit.
      let timer = setTimeout(() => stop(`the usc reader did not start within ${secondsText(this.options.startMs ?? 30_000)}`), this.options.startMs ?? 30_000);
      const finish = (): void => {
        clearTimeout(timer);
        this.current = undefined;
        this.died = undefined;
      };
      this.current = (m) => {
        if (m.kind === 'started') {
          clearTimeout(timer);
          timer = setTimeout(() => stop(timeLimitMessage(maxTime)), maxTime + (this.options.graceMs ?? 1000));
        } else if (m.kind === 'file') {
          reading = m.path;
          onFile?.(m.path);
        } else if (m.kind === 'print') print?.(m.line);
        else {
          finish();
          resolve({ result: m.result, asked: m.asked });
        }
      };
      this.died = (why) => stopped(why === 'memory' ? memoryLimitMessage(this.options.memoryMb ?? DEFAULT_WORKER_MEMORY_MB) : `the usc reader stopped: ${why}`);
      worker.post({ roots: [...roots], files, options });
    });
  }
}
