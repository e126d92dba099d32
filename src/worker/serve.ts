import { prepareOrders } from '../core/prepare-orders';
import { resultTransferables, type BuildRequest, type WorkerReply } from './protocol';

/** The part of a worker's global scope the server uses. */
export interface WorkerScopeLike {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (e: MessageEvent) => void): void;
}

/** Progress at most this often: a message per step would flood the page on a big mesh. */
const PROGRESS_INTERVAL_MS = 50;

/**
 * Answers octosort build requests on a worker scope (octosort/worker calls it on `self`). Other
 * messages are left alone, so an app can serve its own messages on the same worker.
 */
export function serveOrderRequests(scope: WorkerScopeLike): void {
  scope.addEventListener('message', (e: MessageEvent) => {
    const request = e.data as BuildRequest | undefined;
    if (!request || request.type !== 'octosort:build') return;
    const post = (reply: WorkerReply, transfer: Transferable[] = []) => scope.postMessage(reply, transfer);
    let last = 0;
    try {
      const result = prepareOrders(
        { positions: request.positions, indices: request.indices, ...(request.normals ? { normals: request.normals } : {}) },
        {
          prepare: request.prepare,
          outside: request.outside,
          ...(request.indexData ? { indexData: request.indexData } : {}),
          ...(request.memoryBudget !== undefined ? { memoryBudget: request.memoryBudget } : {}),
          onProgress: (stage, fraction) => {
            const now = Date.now();
            if (fraction > 0 && fraction < 1 && now - last < PROGRESS_INTERVAL_MS) return;
            last = now;
            post({ type: 'octosort:progress', id: request.id, stage, fraction });
          },
        },
      );
      post({ type: 'octosort:done', id: request.id, result }, resultTransferables(result));
    } catch (error) {
      post({ type: 'octosort:error', id: request.id, message: error instanceof Error ? error.message : String(error) });
    }
  });
}
