import { indexBytesFor } from '../core/mesh';
import type { Scene } from '../core/scene';
import { VERTEX_STRIDE } from '../gl/vertex-array';
import { piecesOf } from './piece-mesh';
import { getMethod } from './registry';
import type { MeshSize, MethodOptions } from './types';

/**
 * A GPU memory budget, checked BEFORE anything is allocated: a tab that runs out of GPU memory
 * loses its context or dies without an error we could show, so a scene (or a method) whose
 * buffers would not fit is refused with what it needs and what to try instead.
 *
 * What is counted: each distinct model's shared vertex buffer (24 bytes per vertex, position and
 * normal) and stored-order index buffer (3 indices per triangle, 2 or 4 bytes each), plus what
 * each method allocates per mesh (MethodDescriptor.meshBytes: orders, soups, the piece vertex
 * stream of a split mesh drawn raster-neutrally). Size-dependent
 * render targets are not counted (a few bytes per pixel, independent of the mesh).
 */
export const DEFAULT_GPU_BUDGET_BYTES = 2 * 1024 ** 3;

export class GpuBudgetError extends Error {
  constructor(message: string, readonly neededBytes: number, readonly budgetBytes: number) {
    super(message);
    this.name = 'GpuBudgetError';
  }
}

/** The distinct models of a scene (a model placed twice is uploaded once) and their sizes. */
export function sceneMeshSizes(scene: Scene): MeshSize[] {
  const seen = new Set<object>();
  const sizes: MeshSize[] = [];
  for (const o of scene.objects) {
    if (seen.has(o.model)) continue;
    seen.add(o.model);
    const pieces = piecesOf(o.model);
    sizes.push({ triangles: o.model.mesh.indices.length / 3, vertices: o.model.mesh.positions.length / 3, ...(pieces ? { pieces: pieces.source.length } : {}) });
  }
  return sizes;
}

/** Bytes of the shared meshes (GpuMesh: interleaved vertices + stored-order indices). */
export function sharedMeshBytes(size: MeshSize): number {
  return size.vertices * VERTEX_STRIDE + 3 * size.triangles * indexBytesFor(size.vertices);
}

export interface GpuEstimate {
  readonly meshes: number;
  readonly byMethod: ReadonlyArray<{ readonly id: string; readonly bytes: number }>;
  readonly total: number;
}

export function estimateGpuBytes(scene: Scene, methods: ReadonlyArray<{ id: string; options?: MethodOptions }>): GpuEstimate {
  const sizes = sceneMeshSizes(scene);
  const meshes = sizes.reduce((n, s) => n + sharedMeshBytes(s), 0);
  const byMethod = methods.map(({ id, options }) => {
    const d = getMethod(id);
    return { id, bytes: sizes.reduce((n, s) => n + (d.meshBytes?.(s, options) ?? 0), 0) };
  });
  return { meshes, byMethod, total: meshes + byMethod.reduce((n, m) => n + m.bytes, 0) };
}

const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;

/** Throws a GpuBudgetError (what is needed, the budget, what to try) when the estimate exceeds it. */
export function checkGpuBudget(scene: Scene, methods: ReadonlyArray<{ id: string; options?: MethodOptions }>, budgetBytes: number): GpuEstimate {
  const e = estimateGpuBytes(scene, methods);
  if (e.total <= budgetBytes) return e;
  const parts = [`the meshes ${mb(e.meshes)}`, ...e.byMethod.filter((m) => m.bytes > 0).map((m) => `${m.id} ${mb(m.bytes)}`)].join(', ');
  const heavy = e.byMethod.reduce((a, b) => (b.bytes > a.bytes ? b : a), { id: '', bytes: 0 });
  const tips: string[] = [];
  if (heavy.id === 'octosort') tips.push('octosort with fewer resident orders (octosort:outside=slots/outsideSlots=1, or outside=off)');
  if (heavy.id === 'peel') tips.push('the compare view off (its ground truth keeps a triangle soup per mesh)');
  if (heavy.bytes > 0) tips.push('method none or sort (one index buffer)');
  tips.push('a smaller model', 'a larger budget (?gpuBudget=MB in the demo URL) if this device has the memory');
  throw new GpuBudgetError(
    `${scene.name} with ${methods.map((m) => m.id).join(' and ')} needs about ${mb(e.total)} of GPU memory (${parts}), over the ${mb(budgetBytes)} budget; try ${tips.join(', or ')}`,
    e.total,
    budgetBytes,
  );
}
