// The editor's Web Worker for reading usc models (isolatedRead.ts starts
// it): the Lua VM runs here, off the page's thread, where the watchdog can
// end it. The request brings every file text the reader may need.
import { serveRead, type ReadMessage, type ReadRequest } from '@usc/shared-schema';

// The worker's global scope, typed by what is used (the DOM lib types `self` as a Window).
const scope = self as unknown as {
  onmessage: ((e: MessageEvent<ReadRequest>) => void) | null;
  postMessage(message: ReadMessage): void;
};

scope.onmessage = (e) => {
  void serveRead(e.data, undefined, (m) => scope.postMessage(m));
};
