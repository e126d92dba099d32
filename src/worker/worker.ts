// octosort/worker: a ready Web Worker entry. Create it as a module worker the way your
// bundler likes, e.g. with a one-line file of your own
//   // orders-worker.ts
//   import 'octosort/worker';
// and `new OctosortWorker(new Worker(new URL('./orders-worker.ts', import.meta.url), { type: 'module' }))`
// on the page (OctosortWorker is in the core entry, `octosort`).
/**
 * octosort/worker: a ready module Web Worker that runs the preprocessing and the order building
 * off the main thread (progress messages, transferable results). It exports nothing: import it
 * from a worker file of your own and talk to it with `OctosortWorker` from `octosort`.
 * @packageDocumentation
 * @module octosort/worker
 */
import { serveOrderRequests, type WorkerScopeLike } from './serve';

serveOrderRequests(self as unknown as WorkerScopeLike);
