import type { MeshInput, PreparedOrders } from '../core/prepare-orders';
import { prepareOrders } from '../core/prepare-orders';
import type { SplitMode } from '../core/split/index';
import { OctosortWorker, OctosortWorkerError } from '../worker/client';
import { createDefaultWorker } from './default-worker';

export interface BuildSettings {
  readonly prepare: SplitMode;
  readonly outside: 'auto' | 'all' | 'off';
  readonly onProgress?: (stage: 'prepare' | 'orders', fraction: number) => void;
}

/** Preprocessing and orders for one mesh, somewhere (a worker, or this thread). */
export type OrderBuilder = (mesh: MeshInput, settings: BuildSettings) => Promise<PreparedOrders>;

let shared: OctosortWorker | null = null;
let sharedFailed = false;

/**
 * The adapter's default: one module worker (octosort/worker) for every mesh of the page,
 * made on first use; where Worker does not exist, or the worker cannot load (a content
 * security policy, a bundler that did not emit it), the work runs on this thread, with one
 * warning. The URL form `new Worker(new URL(..., import.meta.url))` is the one Vite, webpack 5
 * and esbuild's bundlers recognise and emit as a worker chunk.
 */
export const defaultBuilder: OrderBuilder = async (mesh, settings) => {
  if (!sharedFailed && typeof Worker !== 'undefined') {
    try {
      shared ??= new OctosortWorker(createDefaultWorker());
      return await workerBuilder(shared)(mesh, settings);
    } catch (e) {
      if (!(e instanceof OctosortWorkerError) && !(e instanceof DOMException) && !(e instanceof TypeError)) throw e;
      // A build error of the mesh itself comes back as OctosortWorkerError too: rerun it here,
      // which either throws the same error or proves the worker was the problem.
      const result = prepareOrders(mesh, settings);
      sharedFailed = true;
      console.warn(`octosort/three: the worker is unavailable (${(e as Error).message}); orders are built on the page's thread`);
      return result;
    }
  }
  return prepareOrders(mesh, settings);
};

export function workerBuilder(worker: OctosortWorker): OrderBuilder {
  return (mesh, s) => worker.build(mesh, { prepare: s.prepare, outside: s.outside, ...(s.onProgress ? { onProgress: s.onProgress } : {}) });
}

export const mainThreadBuilder: OrderBuilder = async (mesh, s) => prepareOrders(mesh, s);
