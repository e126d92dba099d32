// The page's side of the loading worker: one worker per job (a failure or a runaway parse
// is confined to it, and it is gone afterwards), progress reported as it comes. The worker
// parses; then, as octosort/worker, it splits and builds the orders of each model through
// the library's own client (OctosortWorker), as any app would.
import type { Model } from '../src/core/mesh';
import type { FixedOrders, OutsideOrders, OutsideRanks } from '../src/core/orders';
import type { PreparedModel, SplitMode } from '../src/core/prepared-model';
import type { Scene } from '../src/core/scene';
import { DEFAULT_MEMORY_BUDGET } from '../src/io/budget';
import { OctosortWorker } from '../src/worker/client';
import { receivedScene, type LoadJob, type LoadReply, type LoadStage } from './load-protocol';

/** How often the loader asked octosort/worker for orders (a baked file needs none; tests). */
export const loaderStats = { orderBuilds: 0 };

export interface LoadProgress {
  stage: LoadStage;
  /** 0..1 within the stage; null where the stage cannot tell (parsing, splitting). */
  fraction: number | null;
}

export async function loadInWorker(job: LoadJob, onProgress: (p: LoadProgress) => void, onNotice: (message: string) => void = () => {}): Promise<Scene> {
  const what = job.kind === 'file' ? job.file.name : job.name;
  const worker = new Worker(new URL('./load-worker.ts', import.meta.url), { type: 'module' });
  try {
    const orders = new OctosortWorker(worker);
    const scene = await parseInWorker(worker, job, what, onProgress, onNotice);
    return await withOrders(scene, orders, job.prepare, what, onProgress);
  } finally {
    worker.terminate();
  }
}

function parseInWorker(worker: Worker, job: LoadJob, what: string, onProgress: (p: LoadProgress) => void, onNotice: (message: string) => void): Promise<Scene> {
  return new Promise<Scene>((resolve, reject) => {
    const onMessage = (e: MessageEvent<LoadReply>) => {
      const r = e.data;
      if (r.type === 'progress') {
        onProgress({ stage: r.stage, fraction: r.stage === 'read' && r.total > 0 ? r.loaded / r.total : null });
        return;
      }
      if (r.type === 'notice') {
        onNotice(r.message);
        return;
      }
      if (r.type !== 'parsed' && r.type !== 'error') return; // octosort/worker's replies
      worker.removeEventListener('message', onMessage);
      if (r.type === 'parsed') resolve(receivedScene(r.scene));
      else reject(new Error(r.message));
    };
    worker.addEventListener('message', onMessage);
    // A worker that fails to start or throws outside its handler (a bundling error, out of
    // memory) reports here, outside our message protocol.
    worker.addEventListener('error', (e) => reject(new Error(`${what}: the loader stopped (${e.message || 'worker error'})`)));
    worker.postMessage(job);
  });
}

/**
 * Each distinct model split (when `prepare` asks) and given its orders by octosort/worker.
 * The parsed arrays are transferred to the worker and come back as the prepared mesh (and,
 * when split, as the unsplit mesh of its pieces).
 */
async function withOrders(scene: Scene, orders: OctosortWorker, prepare: SplitMode, what: string, onProgress: (p: LoadProgress) => void): Promise<Scene> {
  const done = new Map<Model, Model>();
  const objects = [];
  for (const o of scene.objects) {
    let model = done.get(o.model);
    // A baked file (docs/OCTOSORT_fixed_orders) arrives with its orders, checked by the
    // reader: without preprocessing there is nothing to build.
    if (!model && prepare === 'none' && (o.model.fixedOrders ?? o.model.orderRanks)) model = o.model;
    if (!model) {
      loaderStats.orderBuilds++;
      const r = await orders
        .build(o.model.mesh, { prepare, outside: 'auto', memoryBudget: DEFAULT_MEMORY_BUDGET, transferInput: true, onProgress: (stage) => onProgress({ stage: stage === 'prepare' ? 'split' : 'orders', fraction: null }) })
        .catch((e: unknown) => {
          throw new Error(`${what}: ${e instanceof Error ? e.message : String(e)}`);
        });
      const built: PreparedModel = {
        ...o.model,
        mesh: { positions: r.positions, normals: r.normals ?? o.model.mesh.normals, indices: r.indices, bounds: r.orders.bounds },
        // Rank tables (MeshOrders' default form): the index data is made while it is uploaded.
        ...(r.orders.orders.indices ? { fixedOrders: r.orders.orders as FixedOrders } : { orderRanks: r.orders.orders }),
        ...(r.orders.outside ? (r.orders.outside.indices ? { outsideOrders: r.orders.outside as OutsideOrders } : { outsideRanks: r.orders.outside as OutsideRanks }) : {}),
        ...(r.split ? { split: r.split } : {}),
        // The split's pieces (PreparedModel.pieces): method octosort draws each as its source
        // triangle (raster-neutral), as it does for a scene split on the page by loadScene.
        pieces: r.pieces && r.sourceTriangles
          ? { original: { ...r.pieces.original, bounds: o.model.mesh.bounds }, source: r.sourceTriangles, ...(r.pieces.reference ? { reference: r.pieces.reference } : {}) }
          : keptPieces(o.model as PreparedModel, prepare, r.positions, r.normals),
      };
      model = built;
      done.set(o.model, model);
    }
    objects.push({ ...o, model });
  }
  return { ...scene, objects };
}

/**
 * A baked split whose stored orders were refused (built again in the worker, prepare none)
 * keeps the file's pieces: the same vertices, whose arrays went to the worker (transferred,
 * so the model's are detached now) and came back as the result's. Any other build replaces
 * the mesh, and its pieces with it.
 */
function keptPieces(model: PreparedModel, prepare: SplitMode, positions: Float32Array, normals: Float32Array | null): PreparedModel['pieces'] {
  const p = model.pieces;
  if (!p || prepare !== 'none' || p.original.positions !== model.mesh.positions) return undefined;
  return { ...p, original: { ...p.original, positions, normals: p.original.normals === model.mesh.normals && normals ? normals : p.original.normals } };
}
