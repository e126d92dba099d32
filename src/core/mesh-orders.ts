import { computeBounds, indexBytesFor, type Bounds } from './mesh';
import { allOutsideOrdersFit, buildFixedOrders, buildOutsideOrders, type FixedOrders, type OutsideOrders } from './orders';

/**
 * Everything octosort needs per mesh at run time: the 8 octant orders with their range data,
 * optionally the 18 outside orders, and the mesh's bounds and vertex count (for the plan and
 * for the index type). Plain data and typed arrays only, so it crosses postMessage as is (see
 * `meshOrdersTransferables`).
 */
export interface MeshOrders {
  readonly vertexCount: number;
  readonly triangleCount: number;
  readonly bounds: Bounds;
  readonly orders: FixedOrders;
  /** The 18 outside orders, or undefined when they were not built (see BuildMeshOrdersOptions). */
  readonly outside?: OutsideOrders;
}

/** The geometry the orders are built from: 3 floats per vertex, 3 indices per triangle. */
export interface OrderInput {
  readonly positions: Float32Array;
  readonly indices: Uint32Array;
  /** Computed from the positions when absent. */
  readonly bounds?: Bounds;
}

export interface BuildMeshOrdersOptions {
  /**
   * 'auto' (default): the 18 outside orders too when they fit OUTSIDE_ALL_MAX_BYTES on the GPU
   * (64 MiB, about 620k triangles at 16-bit or 310k at 32-bit indices); 'all': always; 'off':
   * never (a camera outside the box then draws 2-4 clipped octant passes instead of one).
   */
  readonly outside?: 'auto' | 'all' | 'off';
}

/** Builds a mesh's orders (about a second per million triangles on one core: use the worker). */
export function buildMeshOrders(mesh: OrderInput, options: BuildMeshOrdersOptions = {}): MeshOrders {
  const vertexCount = mesh.positions.length / 3;
  const triangleCount = mesh.indices.length / 3;
  if (!Number.isInteger(vertexCount) || !Number.isInteger(triangleCount)) {
    throw new RangeError(`octosort: positions (${mesh.positions.length}) and indices (${mesh.indices.length}) must hold 3 values per vertex and per triangle`);
  }
  const bounds = mesh.bounds ?? computeBounds(mesh.positions);
  const geometry = { positions: mesh.positions, indices: mesh.indices, normals: new Float32Array(0), bounds };
  const orders = buildFixedOrders(geometry);
  const mode = options.outside ?? 'auto';
  const wantOutside = mode === 'all' || (mode === 'auto' && allOutsideOrdersFit(triangleCount, indexBytesFor(vertexCount)));
  return wantOutside ? { vertexCount, triangleCount, bounds, orders, outside: buildOutsideOrders(geometry) } : { vertexCount, triangleCount, bounds, orders };
}

/** The buffers of a MeshOrders, each once (listing one twice is a DataCloneError). */
export function meshOrdersTransferables(m: MeshOrders): ArrayBuffer[] {
  const buffers = new Set<ArrayBufferLike>([m.orders.indices.buffer, m.orders.reach.buffer]);
  for (const t of m.orders.triangleOrder) buffers.add(t.buffer);
  if (m.orders.keys) buffers.add(m.orders.keys.buffer);
  if (m.outside) buffers.add(m.outside.indices.buffer);
  return [...buffers] as ArrayBuffer[];
}
