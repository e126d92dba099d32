import { prepareOrders } from '../core/prepare-orders';
import { buildSceneTree } from '../core/scene-tree/build';
import { checkSceneObjects } from '../core/scene-tree/check-input';
import { sceneTreeTransferables } from '../core/scene-tree/transfer';
import { resultTransferables, type BuildRequest, type SceneBuildRequest, type WorkerReply } from './protocol';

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
    const scene = e.data as SceneBuildRequest | undefined;
    if (scene && scene.type === 'octosort:scene') {
      serveScene(scene, (reply, transfer = []) => scope.postMessage(reply, transfer));
      return;
    }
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
          ...(request.pieceKeys !== undefined ? { pieceKeys: request.pieceKeys } : {}),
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

/** One scene build: the input checked, the tree built, every buffer of it transferred back. */
function serveScene(request: SceneBuildRequest, post: (reply: WorkerReply, transfer?: Transferable[]) => void): void {
  let last = 0;
  try {
    const objects = request.objects.map((o) => ({ mesh: { positions: o.positions, normals: o.normals, indices: o.indices }, modelMatrix: o.modelMatrix }));
    checkSceneObjects(objects, {
      ...(request.maxObjects !== undefined ? { maxObjects: request.maxObjects } : {}),
      ...(request.memoryBudget !== undefined ? { memoryBudget: request.memoryBudget } : {}),
    });
    const tree = buildSceneTree(objects, {
      ...(request.leafTriangles !== undefined ? { leafTriangles: request.leafTriangles } : {}),
      ...(request.rule !== undefined ? { rule: request.rule } : {}),
      ...(request.prepare !== undefined ? { prepare: request.prepare } : {}),
      ...(request.cutSides !== undefined ? { cutSides: request.cutSides } : {}),
      ...(request.partSplit !== undefined ? { partSplit: request.partSplit } : {}),
      ...(request.orders !== undefined ? { orders: request.orders } : {}),
      ...(request.maxDepth !== undefined ? { maxDepth: request.maxDepth } : {}),
      onProgress: (stage, fraction) => {
        const now = Date.now();
        if (fraction > 0 && fraction < 1 && now - last < PROGRESS_INTERVAL_MS) return;
        last = now;
        post({ type: 'octosort:scene-progress', id: request.id, stage, fraction });
      },
    });
    post({ type: 'octosort:scene-done', id: request.id, tree }, sceneTreeTransferables(tree));
  } catch (error) {
    post({ type: 'octosort:error', id: request.id, message: error instanceof Error ? error.message : String(error) });
  }
}
