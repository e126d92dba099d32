import type { PreparedOrders, MeshInput } from '../core/prepare-orders';
import type { SplitMode } from '../core/split/index';
import type { SceneBuildStage, SceneTree, SceneTreeOptions } from '../core/scene-tree/build';
import { checkSceneObjects, type SceneInputLimits } from '../core/scene-tree/check-input';
import type { SceneTreeObject } from '../core/scene-tree/world-geometry';
import type { BuildRequest, SceneBuildRequest, WorkerReply } from './protocol';

/** The part of a Worker the client uses (a browser Worker fits; so does a test double). */
export interface WorkerLike {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (e: MessageEvent) => void): void;
  addEventListener(type: 'error', listener: (e: ErrorEvent) => void): void;
  terminate(): void;
}

export interface WorkerBuildOptions {
  /** Preprocessing: 'none' (default), 'long', 'intersections' or 'all' (see prepareOrders). */
  readonly prepare?: SplitMode;
  /** Outside orders: 'auto' (default), 'all' or 'off' (see buildMeshOrders). */
  readonly outside?: 'auto' | 'all' | 'off';
  /** Rank tables ('ranks', default) or the expanded index data too ('expanded'); see BuildMeshOrdersOptions.indexData. */
  readonly indexData?: 'ranks' | 'expanded';
  /** Refuse a build whose peak would exceed this many bytes (see BuildMeshOrdersOptions.memoryBudget); the promise rejects with the message. */
  readonly memoryBudget?: number;
  /** With a split: the pieces' keys, 'own' (default) or 'chosen' (see PrepareOrdersOptions.pieceKeys). */
  readonly pieceKeys?: 'own' | 'chosen';
  readonly onProgress?: (stage: 'prepare' | 'orders', fraction: number) => void;
  /**
   * Transfer the input arrays to the worker instead of copying them (they are detached here
   * afterwards; the result holds the mesh again). Default false.
   */
  readonly transferInput?: boolean;
}

/** Options of OctosortWorker.buildScene: the tree's (SceneTreeOptions, without its callback), the input limits, progress. */
export interface WorkerSceneOptions extends Omit<SceneTreeOptions, 'onProgress'>, SceneInputLimits {
  readonly onProgress?: (stage: SceneBuildStage, fraction: number) => void;
  /** Transfer the objects' arrays to the worker instead of copying them (detached here afterwards). Default false. */
  readonly transferInput?: boolean;
}

export class OctosortWorkerError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'OctosortWorkerError';
  }
}

interface Waiting {
  resolve(r: PreparedOrders | SceneTree): void;
  reject(e: Error): void;
  onProgress?: (stage: string, fraction: number) => void;
}

/**
 * The page's side of octosort/worker: `build` posts a mesh and resolves with the prepared
 * mesh and its orders (transferred back). Several builds may be in flight; each has its id.
 * A worker that fails to load (a content security policy, a bad URL) rejects every pending
 * and later build with the reason, so the app can fall back to `prepareOrders` on its thread.
 */
export class OctosortWorker {
  private readonly waiting = new Map<number, Waiting>();
  private nextId = 1;
  private failure: string | null = null;

  constructor(private readonly worker: WorkerLike) {
    worker.addEventListener('message', (e: MessageEvent) => this.receive(e.data as WorkerReply));
    worker.addEventListener('error', (e: ErrorEvent) => {
      e.preventDefault?.();
      this.fail(`octosort worker failed: ${e.message || 'the worker script could not be loaded'}`);
    });
  }

  build(mesh: MeshInput, options: WorkerBuildOptions = {}): Promise<PreparedOrders> {
    if (this.failure) return Promise.reject(new OctosortWorkerError(this.failure));
    const id = this.nextId++;
    const give = options.transferInput === true;
    const positions = give ? mesh.positions : mesh.positions.slice();
    const indices = give ? mesh.indices : mesh.indices.slice();
    const normals = mesh.normals ? (give ? mesh.normals : mesh.normals.slice()) : undefined;
    const request: BuildRequest = {
      type: 'octosort:build',
      id,
      positions,
      indices,
      ...(normals ? { normals } : {}),
      prepare: options.prepare ?? 'none',
      outside: options.outside ?? 'auto',
      indexData: options.indexData ?? 'ranks',
      ...(options.memoryBudget !== undefined ? { memoryBudget: options.memoryBudget } : {}),
      ...(options.pieceKeys !== undefined ? { pieceKeys: options.pieceKeys } : {}),
    };
    const transfer = new Set<ArrayBufferLike>([positions.buffer, indices.buffer]);
    if (normals) transfer.add(normals.buffer);
    return new Promise<PreparedOrders>((resolve, reject) => {
      this.waiting.set(id, { resolve: resolve as (r: PreparedOrders | SceneTree) => void, reject, ...(options.onProgress ? { onProgress: options.onProgress as (stage: string, fraction: number) => void } : {}) });
      this.worker.postMessage(request, [...transfer] as ArrayBuffer[]);
    });
  }

  /**
   * Builds a scene's partition (core `buildSceneTree`) in the worker and resolves with the tree,
   * its arrays transferred back: the same tree, bit for bit, as a build on this thread. The
   * input is checked here first (non-finite values, `maxObjects`, `memoryBudget`: a clear
   * SceneTreeInputError before anything is posted) and again in the worker; a build error
   * rejects with an OctosortWorkerError carrying the worker's message.
   */
  buildScene(objects: readonly SceneTreeObject[], options: WorkerSceneOptions = {}): Promise<SceneTree> {
    try {
      checkSceneObjects(objects, options);
    } catch (e) {
      return Promise.reject(e);
    }
    if (this.failure) return Promise.reject(new OctosortWorkerError(this.failure));
    const id = this.nextId++;
    const give = options.transferInput === true;
    const transfer = new Set<ArrayBufferLike>();
    const sent = objects.map((o) => {
      const m = o.mesh;
      const arrays = give ? { positions: m.positions, normals: m.normals, indices: m.indices } : { positions: m.positions.slice(), normals: m.normals.slice(), indices: m.indices.slice() };
      transfer.add(arrays.positions.buffer).add(arrays.normals.buffer).add(arrays.indices.buffer);
      return { ...arrays, modelMatrix: Float64Array.from(o.modelMatrix) };
    });
    const request: SceneBuildRequest = {
      type: 'octosort:scene',
      id,
      objects: sent,
      ...(options.leafTriangles !== undefined ? { leafTriangles: options.leafTriangles } : {}),
      ...(options.rule !== undefined ? { rule: options.rule } : {}),
      ...(options.prepare !== undefined ? { prepare: options.prepare } : {}),
      ...(options.cutSides !== undefined ? { cutSides: options.cutSides } : {}),
      ...(options.partSplit !== undefined ? { partSplit: options.partSplit } : {}),
      ...(options.orders !== undefined ? { orders: options.orders } : {}),
      ...(options.maxDepth !== undefined ? { maxDepth: options.maxDepth } : {}),
      ...(options.maxObjects !== undefined ? { maxObjects: options.maxObjects } : {}),
      ...(options.memoryBudget !== undefined ? { memoryBudget: options.memoryBudget } : {}),
    };
    return new Promise<SceneTree>((resolve, reject) => {
      this.waiting.set(id, { resolve: resolve as (r: PreparedOrders | SceneTree) => void, reject, ...(options.onProgress ? { onProgress: options.onProgress as (stage: string, fraction: number) => void } : {}) });
      this.worker.postMessage(request, [...transfer] as ArrayBuffer[]);
    });
  }

  /** Why this worker no longer works (it failed to load, or was terminated), or null while it does. */
  get failureReason(): string | null {
    return this.failure;
  }

  /** Stops the worker; pending builds reject. */
  terminate(): void {
    this.worker.terminate();
    this.fail('octosort worker terminated');
  }

  private receive(reply: WorkerReply): void {
    if (!reply || typeof reply.type !== 'string' || !reply.type.startsWith('octosort:')) return;
    const w = this.waiting.get(reply.id);
    if (!w) return;
    if (reply.type === 'octosort:progress' || reply.type === 'octosort:scene-progress') {
      w.onProgress?.(reply.stage, reply.fraction);
      return;
    }
    this.waiting.delete(reply.id);
    if (reply.type === 'octosort:done') w.resolve(reply.result);
    else if (reply.type === 'octosort:scene-done') w.resolve(reply.tree);
    else w.reject(new OctosortWorkerError(reply.message));
  }

  private fail(message: string): void {
    this.failure ??= message;
    for (const w of this.waiting.values()) w.reject(new OctosortWorkerError(message));
    this.waiting.clear();
  }
}
