// The usc reader in a worker thread (Node: the CLI): the worker's heap is
// capped by resourceLimits, and the watchdog of isolated-read.ts ends it
// past the time limit. The worker is dist/node/read-worker.js, also when
// this module runs from src/ (vitest): vitest.config.ts builds dist first.
import { Worker } from 'node:worker_threads';
import { IsolatedReader, type ReadMessage } from '../isolated-read.js';
import { DEFAULT_WORKER_MEMORY_MB } from '../limits.js';

const WORKER_URL = import.meta.url.endsWith('.ts') ? new URL('../../dist/node/read-worker.js', import.meta.url) : new URL('./read-worker.js', import.meta.url);

export interface NodeReaderOptions {
  /** The directory relative paths are read from. */
  cwd: string;
  /** Megabytes of JavaScript heap the worker may use. Default 512. */
  memoryMb?: number | undefined;
  /** See IsolatedReaderOptions.graceMs. */
  graceMs?: number | undefined;
}

/** An IsolatedReader over worker threads that read the file system at `cwd`. Close it when done (else the process stays). */
export function nodeReader({ cwd, memoryMb = DEFAULT_WORKER_MEMORY_MB, graceMs }: NodeReaderOptions): IsolatedReader {
  return new IsolatedReader(
    () => {
      const worker = new Worker(WORKER_URL, { workerData: { cwd }, resourceLimits: { maxOldGenerationSizeMb: memoryMb } });
      // An idle worker does not keep the process alive; a read in progress does, by its watchdog timer.
      worker.unref();
      return {
        post: (request) => worker.postMessage(request),
        listen: (onMessage, onDeath) => {
          let dead = false;
          const die = (why: string): void => {
            if (!dead) onDeath(why);
            dead = true;
          };
          worker.on('message', (m: ReadMessage) => onMessage(m));
          worker.on('error', (e: Error & { code?: string }) => die(e.code === 'ERR_WORKER_OUT_OF_MEMORY' ? 'memory' : e.message));
          worker.on('exit', (code) => die(`the worker exited with status ${code}`));
        },
        terminate: () => void worker.terminate(),
      };
    },
    { memoryMb, graceMs },
  );
}
