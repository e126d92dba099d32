// Builds outside orders (src/core/orders.ts) off the page's thread, for octosort's resident
// slots (src/core/outside-order-cache.ts). Messages: see outside-order-source.ts.
import { buildOutsideOrder } from '../core/orders';
import { RadixSorter } from '../core/sort/radix';
import { triangleCentroids } from '../core/sort/triangle-keys';
import type { OutsideOrderReply, OutsideOrderRequest } from './outside-order-source';

interface MeshEntry {
  indices: Uint32Array;
  centroids: Float32Array;
}

const meshes = new Map<number, MeshEntry>();
const sorter = new RadixSorter();
const post = (reply: OutsideOrderReply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(reply, transfer);

self.onmessage = (e: MessageEvent<OutsideOrderRequest>) => {
  const m = e.data;
  if (m.type === 'mesh') {
    // Centroids once per mesh; the positions are not kept.
    meshes.set(m.meshId, { indices: m.indices, centroids: triangleCentroids({ positions: m.positions, indices: m.indices }) });
    return;
  }
  if (m.type === 'forget') {
    meshes.delete(m.meshId);
    return;
  }
  try {
    const entry = meshes.get(m.meshId);
    if (!entry) throw new Error(`mesh ${m.meshId} was not sent`);
    const T = entry.indices.length / 3;
    const out = buildOutsideOrder(entry.indices, entry.centroids, m.direction, sorter, new Uint32Array(3 * T));
    post({ type: 'order', requestId: m.requestId, indices: out }, [out.buffer]);
  } catch (error) {
    post({ type: 'error', requestId: m.requestId, message: error instanceof Error ? error.message : String(error) });
  }
};
