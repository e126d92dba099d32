import { buildRepairedOutsideRanks, repairOctantKeys, type OrderRepairReport } from './order-repair';
import { RadixSorter } from './sort/radix';
import { weldByPosition } from './split/bvh';
import { computeBounds, indexBytesFor, indexTypeFor, type Bounds } from './mesh';
import {
  allOutsideOrdersFit,
  buildOrderRanks,
  buildOutsideTriangleOrders,
  expandFixedOrders,
  OCTANTS,
  OUTSIDE_ORDER_COUNT,
  outsideOrdersFromTriangleOrders,
  type OrderRanks,
  type OutsideOrders,
  type OutsideRanks,
} from './orders';

/**
 * Everything octosort needs per mesh at run time: the 8 octant orders with their range data,
 * optionally the 18 outside orders, and the mesh's bounds and vertex count (for the plan and
 * for the index type). Plain data and typed arrays only, so it crosses postMessage as is (see
 * `meshOrdersTransferables`).
 *
 * Two forms of the same orders (`BuildMeshOrdersOptions.indexData`):
 * - rank tables (the default after 0.2.0): each order is a permutation of the triangles
 *   (`orders.triangleOrder`, `outside.triangleOrder`) and the GPU's index data is gathered
 *   from `triangles` while it is uploaded, a chunk at a time (`forEachOrderIndexChunk`). The
 *   CPU keeps 64 B per triangle (rank tables 32, range data 32) plus 72 B with all 18
 *   outside orders, and no copy of what the GPU holds.
 * - expanded (as in 0.2.0): `orders.indices` and `outside.indices` hold every order's
 *   vertex ids, 96 B (and 216 B) per triangle more on the CPU.
 * Both give byte-identical index buffers (`orderIndexData`).
 */
export interface MeshOrders {
  readonly vertexCount: number;
  readonly triangleCount: number;
  readonly bounds: Bounds;
  /** The 8 octant orders: rank tables and range data, and in expanded form their index data too (a FixedOrders). */
  readonly orders: OrderRanks;
  /**
   * The mesh's triangles (3 vertex ids each) that the rank tables list: the input's own
   * `indices` array, not a copy. Required when `orders.indices` is absent.
   */
  readonly triangles?: Uint32Array;
  /** The 18 outside orders (rank tables, or expanded index data), or undefined when they were not built (see BuildMeshOrdersOptions). */
  readonly outside?: OutsideRanks | OutsideOrders;
  /** With `orders: 'repaired'`: what order repair did to the 8 octant orders (core/order-repair.ts). */
  readonly repair?: OrderRepairReport;
  /** With `orders: 'repaired'` and the outside orders built: what order repair did to the 18 outside orders (9 pairs). */
  readonly outsideRepair?: OrderRepairReport;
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
  /**
   * 'ranks' (default): the orders as rank tables, the index data made at upload (see
   * MeshOrders); 'expanded': also every order's index data on the CPU (`orders.indices`,
   * `outside.indices`), as in 0.2.0, for code that reads those arrays itself.
   */
  readonly indexData?: 'ranks' | 'expanded';
  /**
   * The 8 octant orders' keys: 'key' (default) s·centroid; 'repaired' moved by at most each
   * triangle's L1 radius so that every close pair whose true order is the same for all cameras
   * of the octant (the risk test's constraints) is drawn in it, where that is feasible
   * (core/order-repair.ts; `MeshOrders.repair` says how many were repaired and how many not).
   * Costs a BVH self-join over the mesh at build time (0.4-10 ms per triangle measured: far
   * slower than the sort) and scratch that `meshOrdersBuildBytes` does not count (boxes, two
   * BVHs, per-pair caches: a few hundred bytes per triangle); and the 18 outside orders (when built) repaired the same way over their view cones
   * (`MeshOrders.outsideRepair`), which costs several times the octant repair.
   */
  readonly orders?: 'key' | 'repaired';
  /**
   * With orders 'key': the keys to sort by instead of s·centroid, as buildOrderRanks'
   * `octantKeys` (4T floats; octant o < 4 sorts by octantKeys[o*T + t] descending, 7 - o by the
   * negation). What a split's chosen piece keys give (core/split/piece-keys.ts). Not with
   * orders 'repaired' (a RangeError), which makes its own keys.
   */
  readonly octantKeys?: Float32Array;
  /**
   * With orders 'key': the outside orders' keys, 18T floats (outside order k,
   * OUTSIDE_DIRECTIONS[k], sorts by outsideKeys[k*T + t] descending, ties in id order). Not
   * with orders 'repaired'.
   */
  readonly outsideKeys?: Float32Array;
  /**
   * Bytes the build may allocate at its peak (`meshOrdersBuildBytes`); over it the build is
   * refused with a MeshOrdersBudgetError before anything is allocated. Default: no limit.
   */
  readonly memoryBudget?: number;
}

/** A build refused before allocating: it would need `neededBytes`, over `budgetBytes`. */
export class MeshOrdersBudgetError extends RangeError {
  constructor(message: string, readonly neededBytes: number, readonly budgetBytes: number) {
    super(message);
    this.name = 'MeshOrdersBudgetError';
  }
}

/** Whether a build of `options` for this mesh size makes the 18 outside orders. */
export function buildsOutsideOrders(triangleCount: number, vertexCount: number, options: BuildMeshOrdersOptions = {}): boolean {
  const mode = options.outside ?? 'auto';
  return mode === 'all' || (mode === 'auto' && allOutsideOrdersFit(triangleCount, indexBytesFor(vertexCount)));
}

/**
 * CPU bytes of what buildMeshOrders returns for a mesh of this size (its own arrays; the
 * mesh's `triangles` are the caller's and not counted): rank tables 32 B and range data 32 B
 * per triangle, 72 B more with the outside orders, and in expanded form the index data (96 B,
 * and 216 B for the outside orders) instead of the outside rank tables.
 */
export function meshOrdersBytes(triangleCount: number, vertexCount: number, options: BuildMeshOrdersOptions = {}): number {
  const T = triangleCount;
  const outside = buildsOutsideOrders(T, vertexCount, options);
  const expanded = options.indexData === 'expanded';
  const octant = OCTANTS * T * (4 + 4) + (expanded ? OCTANTS * 3 * T * 4 : 0);
  const out = outside ? OUTSIDE_ORDER_COUNT * T * 4 * (expanded ? 3 : 1) : 0;
  return octant + out;
}

/**
 * The peak CPU bytes of buildMeshOrders for a mesh of this size: its result
 * (`meshOrdersBytes`) plus the build's scratch at its largest, 36 B per triangle: the
 * triangle centroids (12 B), one order's keys (4 B), the radix sorter's four arrays (16 B) and
 * one order's ranks or range values before they are placed (4 B); in expanded form with the
 * outside orders, also their rank tables while they are gathered into index data (72 B).
 */
export function meshOrdersBuildBytes(triangleCount: number, vertexCount: number, options: BuildMeshOrdersOptions = {}): number {
  const T = triangleCount;
  const transient = options.indexData === 'expanded' && buildsOutsideOrders(T, vertexCount, options) ? OUTSIDE_ORDER_COUNT * T * 4 : 0;
  return meshOrdersBytes(T, vertexCount, options) + 36 * T + transient;
}

const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;

/** Builds a mesh's orders (about a second per million triangles on one core: use the worker). */
export function buildMeshOrders(mesh: OrderInput, options: BuildMeshOrdersOptions = {}): MeshOrders {
  const vertexCount = mesh.positions.length / 3;
  const triangleCount = mesh.indices.length / 3;
  if (!Number.isInteger(vertexCount) || !Number.isInteger(triangleCount)) {
    throw new RangeError(`octosort: positions (${mesh.positions.length}) and indices (${mesh.indices.length}) must hold 3 values per vertex and per triangle`);
  }
  const mode = options.indexData ?? 'ranks';
  if (mode !== 'ranks' && mode !== 'expanded') throw new RangeError(`octosort: indexData '${String(mode)}' is not 'ranks' or 'expanded'`);
  const wantOutside = buildsOutsideOrders(triangleCount, vertexCount, options);
  if (options.memoryBudget !== undefined) {
    const need = meshOrdersBuildBytes(triangleCount, vertexCount, options);
    if (need > options.memoryBudget) {
      const tips = [wantOutside ? "outside: 'off' (the 18 outside orders are most of it)" : '', mode === 'expanded' ? "indexData: 'ranks'" : '', 'a smaller mesh', 'a larger memoryBudget if this device has the memory'].filter(Boolean);
      throw new MeshOrdersBudgetError(
        `octosort: the orders of ${triangleCount.toLocaleString('en-US')} triangles need about ${mb(need)} to build (${mb(meshOrdersBytes(triangleCount, vertexCount, options))} kept), over the ${mb(options.memoryBudget)} memory budget; try ${tips.join(', or ')}`,
        need,
        options.memoryBudget,
      );
    }
  }
  const bounds = mesh.bounds ?? computeBounds(mesh.positions);
  const geometry = { positions: mesh.positions, indices: mesh.indices, normals: new Float32Array(0), bounds };
  const keyMode = options.orders ?? 'key';
  if (keyMode !== 'key' && keyMode !== 'repaired') throw new RangeError(`octosort: orders '${String(keyMode)}' is not 'key' or 'repaired'`);
  if (keyMode === 'repaired' && (options.octantKeys || options.outsideKeys)) throw new RangeError("octosort: octantKeys / outsideKeys are keys of orders 'key', not of orders 'repaired'");
  if (options.outsideKeys && options.outsideKeys.length !== OUTSIDE_ORDER_COUNT * triangleCount) {
    throw new RangeError(`octosort: ${options.outsideKeys.length} outside keys for ${triangleCount} triangles, need ${OUTSIDE_ORDER_COUNT * triangleCount}`);
  }
  const weld = keyMode === 'repaired' ? weldByPosition(mesh.positions) : undefined;
  const repaired = weld ? repairOctantKeys(mesh.positions, mesh.indices, { weld }) : undefined;
  const octantKeys = repaired?.keys ?? options.octantKeys;
  const ranks = buildOrderRanks(geometry, octantKeys ? { octantKeys } : {});
  // The outside orders: repaired the same way when the octant orders are (one option, all 26).
  const outsideRepaired = weld && wantOutside ? buildRepairedOutsideRanks(geometry, { weld }) : undefined;
  const outsideOrder = (): Uint32Array => outsideRepaired?.triangleOrder ?? (options.outsideKeys ? outsideOrdersFromKeys(options.outsideKeys, triangleCount) : buildOutsideTriangleOrders(geometry));
  const base = repaired
    ? { vertexCount, triangleCount, bounds, repair: repaired.report, ...(outsideRepaired ? { outsideRepair: outsideRepaired.repair } : {}) }
    : { vertexCount, triangleCount, bounds };
  if (mode === 'expanded') {
    const orders = expandFixedOrders(mesh.indices, ranks);
    return wantOutside ? { ...base, orders, outside: outsideOrdersFromTriangleOrders(geometry, outsideOrder()) } : { ...base, orders };
  }
  const triangles = mesh.indices;
  return wantOutside
    ? { ...base, orders: ranks, triangles, outside: { triangleCount, triangleOrder: outsideOrder() } }
    : { ...base, orders: ranks, triangles };
}

/** The 18 outside orders (rank tables, buildOutsideTriangleOrders' layout) from 18T keys, the same stable descending sort. */
function outsideOrdersFromKeys(keys: Float32Array, T: number): Uint32Array {
  const sorter = new RadixSorter(T);
  const all = new Uint32Array(OUTSIDE_ORDER_COUNT * T);
  for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) all.set(sorter.sort(keys.subarray(k * T, (k + 1) * T), 'descending', new Uint32Array(T)), k * T);
  return all;
}

/**
 * The buffers of a MeshOrders, each once (listing one twice is a DataCloneError). `triangles`
 * is included: it is the mesh's own indices, so transfer the mesh with it (a Set of buffers).
 */
export function meshOrdersTransferables(m: MeshOrders): ArrayBuffer[] {
  const buffers = new Set<ArrayBufferLike>();
  addMeshOrdersBuffers(buffers, m);
  return [...buffers] as ArrayBuffer[];
}

/** Adds every buffer of a MeshOrders to `set` (shared by the worker protocol). */
export function addMeshOrdersBuffers(set: Set<ArrayBufferLike>, m: MeshOrders): void {
  set.add(m.orders.reach.buffer);
  for (const t of m.orders.triangleOrder) set.add(t.buffer);
  if (m.orders.indices) set.add(m.orders.indices.buffer);
  if (m.orders.keys) set.add(m.orders.keys.buffer);
  if (m.triangles) set.add(m.triangles.buffer);
  if (m.outside) set.add((m.outside.indices ?? (m.outside as OutsideRanks).triangleOrder).buffer);
}

/**
 * CPU bytes a MeshOrders holds in its own arrays (each buffer once; `triangles`, the mesh's
 * own indices, is not counted): what an OctosortDrawer keeps for the plan and for restore().
 */
export function meshOrdersByteLength(m: MeshOrders): number {
  const set = new Set<ArrayBufferLike>();
  addMeshOrdersBuffers(set, m);
  if (m.triangles) set.delete(m.triangles.buffer);
  let n = 0;
  for (const b of set) n += b.byteLength;
  return n;
}

/** The stored orders: 8 octant orders, then the 18 outside orders when built. */
export function storedOrderCount(m: MeshOrders): number {
  return OCTANTS + (m.outside ? OUTSIDE_ORDER_COUNT : 0);
}

/**
 * Checks that a MeshOrders is whole (every stored order holds T triangles, and the rank
 * tables have the triangles they list); throws a RangeError naming what is wrong.
 */
export function checkMeshOrders(m: MeshOrders, label = 'octosort'): void {
  const T = m.triangleCount;
  const o = m.orders;
  if (o.triangleCount !== T || o.triangleOrder.length !== OCTANTS || o.triangleOrder.some((t) => t.length !== T) || o.reach.length !== OCTANTS * T) {
    throw new RangeError(`${label}: the orders hold ${o.triangleOrder.length} rank tables for ${o.triangleCount} triangles, expected ${OCTANTS} of ${T}`);
  }
  if (o.indices && o.indices.length !== OCTANTS * 3 * T) {
    throw new RangeError(`${label}: the orders hold ${o.indices.length} indices, expected ${OCTANTS * 3 * T} for ${T} triangles`);
  }
  if (!o.indices && (!m.triangles || m.triangles.length !== 3 * T)) {
    throw new RangeError(`${label}: orders in rank-table form need the mesh's triangles (MeshOrders.triangles, ${3 * T} indices), got ${m.triangles ? m.triangles.length : 'none'}`);
  }
  const out = m.outside;
  if (out) {
    if (out.indices ? out.indices.length !== OUTSIDE_ORDER_COUNT * 3 * T : (out as OutsideRanks).triangleOrder?.length !== OUTSIDE_ORDER_COUNT * T) {
      throw new RangeError(`${label}: the outside orders hold ${out.indices ? `${out.indices.length} indices` : `${(out as OutsideRanks).triangleOrder?.length ?? 0} ranks`}, expected ${OUTSIDE_ORDER_COUNT} orders of ${T} triangles`);
    }
    if (!out.indices && (!m.triangles || m.triangles.length !== 3 * T)) {
      throw new RangeError(`${label}: outside orders in rank-table form need the mesh's triangles (MeshOrders.triangles)`);
    }
  }
}

/**
 * Writes the vertex ids of stored order `order` (0..7 octant, 8.. outside, as in
 * orderIndexData's layout), ranks [firstRank, firstRank + out.length / 3), into `out`.
 */
export function writeOrderIndices(m: MeshOrders, order: number, firstRank: number, out: Uint16Array | Uint32Array): void {
  const T = m.triangleCount;
  const count = out.length / 3;
  if (!(order >= 0 && order < storedOrderCount(m)) || firstRank < 0 || firstRank + count > T || !Number.isInteger(count)) {
    throw new RangeError(`octosort: ranks [${firstRank}, ${firstRank + count}) of stored order ${order} are outside ${storedOrderCount(m)} orders of ${T} triangles`);
  }
  const outside = order >= OCTANTS;
  const expanded = outside ? m.outside!.indices : m.orders.indices;
  const k = outside ? order - OCTANTS : order;
  if (expanded) {
    // Typed-array set converts each value; every vertex id fits the narrower type (indexTypeFor).
    out.set(expanded.subarray((k * T + firstRank) * 3, (k * T + firstRank + count) * 3));
    return;
  }
  const ranks = outside ? (m.outside as OutsideRanks).triangleOrder.subarray(k * T, (k + 1) * T) : m.orders.triangleOrder[k];
  const ix = m.triangles!;
  for (let r = 0; r < count; r++) {
    const t = ranks[firstRank + r] * 3;
    out[r * 3] = ix[t];
    out[r * 3 + 1] = ix[t + 1];
    out[r * 3 + 2] = ix[t + 2];
  }
}

/**
 * Triangles per chunk of forEachOrderIndexChunk by default: 2^18, so the scratch is 3 MiB at
 * 32-bit indices (1.5 MiB at 16-bit) whatever the mesh size, and a 5M-triangle mesh's
 * 8 orders are 160 bufferSubData calls.
 */
export const ORDER_CHUNK_TRIANGLES = 1 << 18;

/**
 * Visits the index data of every stored order in orderIndexData's layout, a chunk at a time:
 * `visit(at, data)` gets the chunk's position (in indices from the start of the layout) and
 * its vertex ids, as 16-bit values when every vertex id fits (indexTypeFor), else 32-bit.
 * `data` is one scratch array reused for every chunk: upload or copy it before returning.
 * This is how an index buffer is filled without the CPU ever holding all of it.
 */
export function forEachOrderIndexChunk(m: MeshOrders, visit: (at: number, data: Uint16Array | Uint32Array) => void, chunkTriangles = ORDER_CHUNK_TRIANGLES): void {
  const T = m.triangleCount;
  if (T === 0) return;
  const chunk = Math.max(1, Math.min(T, Math.floor(chunkTriangles)));
  const scratch = indexTypeFor(m.vertexCount) === 'uint32' ? new Uint32Array(3 * chunk) : new Uint16Array(3 * chunk);
  const orders = storedOrderCount(m);
  for (let o = 0; o < orders; o++) {
    for (let first = 0; first < T; first += chunk) {
      const n = Math.min(chunk, T - first);
      const data = n === chunk ? scratch : scratch.subarray(0, 3 * n);
      writeOrderIndices(m, o, first, data);
      visit((o * T + first) * 3, data);
    }
  }
}

/**
 * The index data a GPU draws the orders from: the 8 octant orders back to back (order o at
 * index o * 3T), then the 18 outside orders when built (order 8 + k), or else `freeSlots`
 * orders of zeros (degenerate triangles, filled later by resident outside orders). 16-bit
 * when every vertex index fits (indexTypeFor). One layout for octosort/webgl's index buffer
 * and octosort/three's index attribute; the same bytes from either form of MeshOrders.
 */
export function orderIndexData(m: MeshOrders, freeSlots = 0): Uint16Array | Uint32Array {
  checkMeshOrders(m);
  const T = m.triangleCount;
  const orderCount = m.outside ? storedOrderCount(m) : OCTANTS + freeSlots;
  const data = indexTypeFor(m.vertexCount) === 'uint32' ? new Uint32Array(orderCount * 3 * T) : new Uint16Array(orderCount * 3 * T);
  for (let o = 0; o < storedOrderCount(m); o++) writeOrderIndices(m, o, 0, data.subarray(o * 3 * T, (o + 1) * 3 * T));
  return data;
}
