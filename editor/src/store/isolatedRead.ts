// The usc reader of the page, in a Web Worker (readWorker.ts) stopped by
// shared-schema's watchdog: a hostile file that runs past the time limit
// is reported at the file, and the page stays responsive meanwhile. Where
// there is no Worker (tests in Node), FetchedFiles reads in the page.
import { IsolatedReader, type ReadMessage } from '@usc/shared-schema';

let reader: IsolatedReader | undefined;

/** The page's reader (one worker, started on the first read), or undefined where workers do not exist. */
export function pageReader(): IsolatedReader | undefined {
  if (typeof Worker === 'undefined') return undefined;
  reader ??= new IsolatedReader(() => {
    const worker = new Worker(new URL('./readWorker.ts', import.meta.url), { type: 'module' });
    return {
      post: (request) => worker.postMessage(request),
      listen: (onMessage, onDeath) => {
        worker.onmessage = (e: MessageEvent<ReadMessage>) => onMessage(e.data);
        // A browser cannot cap a worker's heap; an error event is the worker failing (its script, or the tab's memory).
        worker.onerror = (e) => {
          e.preventDefault();
          onDeath(e.message === '' ? 'its worker failed' : e.message);
        };
      },
      terminate: () => worker.terminate(),
    };
  });
  return reader;
}
