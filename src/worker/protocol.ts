// Messages between a page and octosort/worker. Only plain data and typed arrays cross; the
// large arrays are transferred (moved, not copied) both ways, so the sender's arrays are
// detached afterwards (the client copies first unless told it may give them away).
import { addMeshOrdersBuffers } from '../core/mesh-orders';
import type { PreparedOrders } from '../core/prepare-orders';
import type { CutSides, SplitMode } from '../core/split/index';
import type { SceneBuildStage, SceneTree, SplitRule } from '../core/scene-tree/build';
import type { ScenePartSplit } from '../core/scene-tree/world-geometry';
import type { OctantOrderKeys } from '../core/order-repair';

export interface BuildRequest {
  readonly type: 'octosort:build';
  readonly id: number;
  readonly positions: Float32Array;
  readonly indices: Uint32Array;
  readonly normals?: Float32Array;
  readonly prepare: SplitMode;
  readonly outside: 'auto' | 'all' | 'off';
  /** Absent from requests of 0.2.0 clients: the server's default ('ranks') applies. */
  readonly indexData?: 'ranks' | 'expanded';
  readonly memoryBudget?: number;
  /** Absent: 'own' (PrepareOrdersOptions.pieceKeys). */
  readonly pieceKeys?: 'own' | 'chosen';
}

/** A scene build (buildSceneTree): each object's arrays and its model matrix (float64, as the build reads it). */
export interface SceneBuildRequest {
  readonly type: 'octosort:scene';
  readonly id: number;
  readonly objects: ReadonlyArray<{ readonly positions: Float32Array; readonly normals: Float32Array; readonly indices: Uint32Array; readonly modelMatrix: Float64Array }>;
  readonly leafTriangles?: number;
  readonly rule?: SplitRule;
  readonly prepare?: SplitMode;
  readonly cutSides?: CutSides;
  /** Absent: the build's default; null: off (SceneTreeOptions.partSplit). */
  readonly partSplit?: ScenePartSplit | null;
  readonly orders?: OctantOrderKeys;
  readonly maxDepth?: number;
  readonly maxObjects?: number;
  readonly memoryBudget?: number;
}

export type WorkerReply =
  | { readonly type: 'octosort:progress'; readonly id: number; readonly stage: 'prepare' | 'orders'; readonly fraction: number }
  | { readonly type: 'octosort:scene-progress'; readonly id: number; readonly stage: SceneBuildStage; readonly fraction: number }
  | { readonly type: 'octosort:done'; readonly id: number; readonly result: PreparedOrders }
  | { readonly type: 'octosort:scene-done'; readonly id: number; readonly tree: SceneTree }
  | { readonly type: 'octosort:error'; readonly id: number; readonly message: string };

/** Every buffer of a result, once (a buffer listed twice is a DataCloneError). */
export function resultTransferables(r: PreparedOrders): ArrayBuffer[] {
  const set = new Set<ArrayBufferLike>([r.positions.buffer, r.indices.buffer]);
  if (r.normals) set.add(r.normals.buffer);
  if (r.sourceTriangles) set.add(r.sourceTriangles.buffer);
  if (r.pieces) {
    const o = r.pieces.original;
    set.add(o.positions.buffer).add(o.normals.buffer).add(o.indices.buffer);
    if (r.pieces.reference) set.add(r.pieces.reference.buffer);
    if (r.pieces.planes) set.add(r.pieces.planes.buffer);
    if (r.pieces.keys) set.add(r.pieces.keys.octant.buffer).add(r.pieces.keys.outside.buffer);
  }
  addMeshOrdersBuffers(set, r.orders);
  return [...set] as ArrayBuffer[];
}
