// The worker thread of the Node reader (node/isolated.ts): reads each
// request with readModel over the file system at workerData.cwd.
import { parentPort, workerData } from 'node:worker_threads';
import { serveRead, type ReadRequest } from '../isolated-read.js';
import { nodeFiles } from './files.js';

const port = parentPort;
if (port === null) throw new Error('read-worker.js runs as a worker thread (node/isolated.ts starts it)');
const files = nodeFiles((workerData as { cwd: string }).cwd);
port.on('message', (request: ReadRequest) => {
  void serveRead(request, files, (m) => port.postMessage(m));
});
