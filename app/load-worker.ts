// Reads, parses and preprocesses models off the main thread: a 1M-triangle file takes
// seconds to tokenise, weld and normalise, and splitting (src/core/split) takes as long
// again, while the page must keep rendering. The result's buffers are transferred back.
import { indexBytesFor, type Model } from '../src/core/mesh';
import { allOutsideOrdersFit, fixedOrdersFor, outsideOrdersFor } from '../src/core/orders';
import { prepareForOrdering } from '../src/core/prepared-model';
import { singleModelScene } from '../src/core/scenes/default-scene';
import type { Scene } from '../src/core/scene';
import { loadModelFile } from '../src/io/load';
import { loadScene } from '../src/io/scenes';
import { transferList, type LoadJob, type LoadReply } from './load-protocol';

const post = (reply: LoadReply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(reply, transfer);

/** At most this often: one message per 64 KiB chunk would flood the page on a big file. */
const PROGRESS_INTERVAL_MS = 50;

async function readWithProgress(file: File): Promise<Uint8Array> {
  const bytes = new Uint8Array(file.size);
  const reader = file.stream().getReader();
  let loaded = 0;
  let lastPost = 0;
  post({ type: 'progress', stage: 'read', loaded: 0, total: file.size });
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    // A file that grew while being read would overflow: stop at the size it had.
    const n = Math.min(value.byteLength, bytes.byteLength - loaded);
    bytes.set(value.subarray(0, n), loaded);
    loaded += n;
    const now = performance.now();
    if (now - lastPost >= PROGRESS_INTERVAL_MS) {
      lastPost = now;
      post({ type: 'progress', stage: 'read', loaded, total: file.size });
    }
  }
  post({ type: 'progress', stage: 'read', loaded, total: file.size });
  return loaded === bytes.byteLength ? bytes : bytes.subarray(0, loaded);
}

async function run(job: LoadJob): Promise<Scene> {
  if (job.kind === 'scene') {
    post({ type: 'progress', stage: 'split', loaded: 0, total: 1 });
    return loadScene(job.name, undefined, { prepare: job.prepare });
  }
  const bytes = await readWithProgress(job.file);
  post({ type: 'progress', stage: 'parse', loaded: 0, total: 1 });
  let model = await loadModelFile(job.file.name, bytes);
  if (job.prepare !== 'none') {
    post({ type: 'progress', stage: 'split', loaded: 0, total: 1 });
    model = prepareForOrdering(model, job.prepare);
  }
  return singleModelScene(model);
}

/**
 * Builds the 8 fixed orders here too (about a second per million triangles), so the
 * fixed-order methods find them ready instead of building them on the page's thread; and
 * octosort's 18 outside orders where it keeps them all (its default 'auto' residency, when
 * they fit the memory budget; larger meshes get theirs one at a time from octosort's own
 * worker, src/methods/outside-order-worker.ts).
 */
function withFixedOrders(scene: Scene): Scene {
  post({ type: 'progress', stage: 'orders', loaded: 0, total: 1 });
  const done = new Map<Model, Model>();
  const objects = scene.objects.map((o) => {
    let model = done.get(o.model);
    if (!model) {
      const triangles = o.model.mesh.indices.length / 3;
      const indexBytes = indexBytesFor(o.model.mesh.positions.length / 3);
      const outsideOrders = allOutsideOrdersFit(triangles, indexBytes) ? outsideOrdersFor(o.model) : undefined;
      model = { ...o.model, fixedOrders: fixedOrdersFor(o.model), ...(outsideOrders ? { outsideOrders } : {}) };
      done.set(o.model, model);
    }
    return { ...o, model };
  });
  return { ...scene, objects };
}

self.onmessage = async (e: MessageEvent<LoadJob>) => {
  const job = e.data;
  const what = job.kind === 'file' ? job.file.name : job.name;
  try {
    const scene = withFixedOrders(await run(job));
    post({ type: 'done', scene }, transferList(scene));
  } catch (error) {
    // ModelLoadError messages already start with the file name.
    const text = error instanceof Error ? error.message : String(error);
    post({ type: 'error', message: text.startsWith(what) ? text : `${what}: ${text}` });
  }
};
