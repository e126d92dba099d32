import type { Mesh } from '../core/mesh';
import { buildOutsideOrder } from '../core/orders';
import { RadixSorter } from '../core/sort/radix';
import { triangleCentroids } from '../core/sort/triangle-keys';

/** Page -> worker. A mesh is sent once (copies: the page keeps its own), then orders by direction. */
export type OutsideOrderRequest =
  | { type: 'mesh'; meshId: number; positions: Float32Array; indices: Uint32Array }
  | { type: 'forget'; meshId: number }
  | { type: 'build'; meshId: number; direction: number; requestId: number };

/** Worker -> page: the order's 3T indices (transferred), or why not. */
export type OutsideOrderReply =
  | { type: 'order'; requestId: number; indices: Uint32Array }
  | { type: 'error'; requestId: number; message: string };

/** Builds outside orders asynchronously, for octosort's resident slots. */
export interface OutsideOrderSource {
  build(meshId: number, mesh: Mesh, direction: number): Promise<Uint32Array>;
  forget(meshId: number): void;
  dispose(): void;
}

/**
 * One worker (outside-order-worker.ts) for all meshes of a method. A mesh's positions and
 * indices are posted on its first request (a copy, ~24 bytes per triangle), its centroids
 * computed there once. If the worker cannot be created or fails to load (no Worker, a
 * content security policy), the source falls back to MainThreadOutsideOrderSource.
 */
export class WorkerOutsideOrderSource implements OutsideOrderSource {
  private readonly worker: Worker;
  private readonly sent = new Set<number>();
  private readonly waiting = new Map<number, { meshId: number; mesh: Mesh; direction: number; resolve: (i: Uint32Array) => void; reject: (e: Error) => void }>();
  private nextRequest = 1;
  /** Set when the worker failed: this and every later build runs on the page's thread. */
  private fallback: MainThreadOutsideOrderSource | null = null;

  constructor() {
    this.worker = new Worker(new URL('./outside-order-worker.ts', import.meta.url), { type: 'module' });
    this.worker.onmessage = (e: MessageEvent<OutsideOrderReply>) => {
      const r = e.data;
      const w = this.waiting.get(r.requestId);
      if (!w) return;
      this.waiting.delete(r.requestId);
      if (r.type === 'order') w.resolve(r.indices);
      else w.reject(new Error(r.message));
    };
    this.worker.onerror = (e: ErrorEvent) => {
      e.preventDefault();
      console.warn(`octosort: outside order worker failed (${e.message || 'could not load'}); building on the page's thread`);
      const fallback = (this.fallback ??= new MainThreadOutsideOrderSource());
      for (const w of this.waiting.values()) fallback.build(w.meshId, w.mesh, w.direction).then(w.resolve, w.reject);
      this.waiting.clear();
      this.worker.terminate();
    };
  }

  build(meshId: number, mesh: Mesh, direction: number): Promise<Uint32Array> {
    if (this.fallback) return this.fallback.build(meshId, mesh, direction);
    if (!this.sent.has(meshId)) {
      this.worker.postMessage({ type: 'mesh', meshId, positions: mesh.positions.slice(), indices: mesh.indices.slice() } satisfies OutsideOrderRequest);
      this.sent.add(meshId);
    }
    const requestId = this.nextRequest++;
    return new Promise((resolve, reject) => {
      this.waiting.set(requestId, { meshId, mesh, direction, resolve, reject });
      this.worker.postMessage({ type: 'build', meshId, direction, requestId } satisfies OutsideOrderRequest);
    });
  }

  forget(meshId: number): void {
    this.fallback?.forget(meshId);
    if (this.sent.delete(meshId)) this.worker.postMessage({ type: 'forget', meshId } satisfies OutsideOrderRequest);
  }

  dispose(): void {
    this.worker.terminate();
    this.fallback?.dispose();
    const gone = new Error('outside order source disposed');
    for (const w of this.waiting.values()) w.reject(gone);
    this.waiting.clear();
  }
}

/**
 * The fallback: builds on the page's thread, after the current task (so never inside a
 * frame), at the cost of a stall of about 50 ms per million triangles.
 */
export class MainThreadOutsideOrderSource implements OutsideOrderSource {
  private readonly centroids = new Map<number, Float32Array>();
  private readonly sorter = new RadixSorter();
  private disposed = false;

  build(meshId: number, mesh: Mesh, direction: number): Promise<Uint32Array> {
    return new Promise((resolve, reject) => {
      setTimeout(() => {
        if (this.disposed) return reject(new Error('outside order source disposed'));
        try {
          let c = this.centroids.get(meshId);
          if (!c) this.centroids.set(meshId, (c = triangleCentroids(mesh)));
          resolve(buildOutsideOrder(mesh.indices, c, direction, this.sorter, new Uint32Array(mesh.indices.length)));
        } catch (e) {
          reject(e instanceof Error ? e : new Error(String(e)));
        }
      }, 0);
    });
  }

  forget(meshId: number): void {
    this.centroids.delete(meshId);
  }

  dispose(): void {
    this.disposed = true;
    this.centroids.clear();
  }
}

/** A worker where the platform has one, else the page's thread. */
export function createOutsideOrderSource(): OutsideOrderSource {
  if (typeof Worker === 'undefined') return new MainThreadOutsideOrderSource();
  try {
    return new WorkerOutsideOrderSource();
  } catch {
    return new MainThreadOutsideOrderSource();
  }
}
