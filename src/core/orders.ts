import type { Mesh } from './mesh';
import { RadixSorter } from './sort/radix';
import { triangleCentroids, writeSortedIndices } from './sort/triangle-keys';
import type { Vec3 } from './vec';

/**
 * The 8 fixed orders of the method (report section 5.4.1).
 *
 * Sign convention. Octant index o in 0..7 is a bit mask; its sign vector s has
 *   s_x = (o & 1) ? +1 : -1,  s_y = (o & 2) ? +1 : -1,  s_z = (o & 4) ? +1 : -1,
 * i.e. a set bit means "the positive side of the camera on that axis". This is the original's
 * order vector (Listings 3-5): its fragment shader keeps a fragment in pass o iff
 * (p_i > c_i) == bit_i(o) on every axis. For a fragment p and model-space camera c, the
 * octant is therefore o = [p_x > c_x] | [p_y > c_y] << 1 | [p_z > c_z] << 2 (`octantOf`).
 *
 * Order o lists triangles by key s·centroid, DESCENDING. Inside octant o every point has
 * s_i (p_i - c_i) >= 0, so s·p - s·c = |p - c|_1 (the Manhattan distance to the camera):
 * largest key first is farthest first, i.e. back to front, for every camera whose octant o
 * holds the fragment. Order o and order 7 - o are reverses of each other up to ties; all 8
 * are built by a stable sort so ties always keep triangle-id order.
 *
 * Range data ("reach"). For the pass of octant o we also want to skip the tail of the order
 * that cannot touch the octant. A triangle has a point p in octant o only if
 *   s·p >= s·c       (sum the three per-axis inequalities s_i (p_i - c_i) >= 0)
 * and since p is a convex combination of the vertices, s·p <= m_o(t) := max_v s·v. So
 *   m_o(t) < s·c  =>  triangle t cannot reach octant o.
 * m_o is not monotone along the order (only s·centroid is), so we store the SUFFIX maximum
 *   reach[o*T + r] = max over ranks j >= r of m_o(order_o[j]),
 * which is non-increasing in r. For a camera c the pass needs ranks [0, count) where count
 * is the smallest r with reach[o*T + r] < s·c (count = T if none): every rank >= count has
 * m_o <= reach[count] < s·c, so nothing dropped can reach the octant (conservative), and
 * count is found by binary search. Because m_o(t) >= s·centroid(t), the cut lies at most
 * one "triangle radius" past the rank where the key itself drops below s·c, so it is tight.
 * The front of the order is never cut: the octant is unbounded in the direction s, so a
 * large key never proves a triangle unreachable; passes always start at rank 0.
 *
 * Tighter threshold with the mesh bounds. Every point of every triangle lies in the mesh
 * AABB, so a point in octant o also lies in the sub-box B_o = AABB ∩ octant, where
 * s·p >= s·c' with c'_i = max(min_i, c_i) for s_i = +1 and min(max_i, c_i) for s_i = -1
 * (the sub-box corner nearest the camera; c' = c when c is inside the box). s·c' >= s·c, so
 * this cuts more, and it is what makes range limiting useful for a camera OUTSIDE the
 * bounds: there the plain s·c threshold lies below every triangle and cuts nothing.
 * Values are rounded UP to float32 (never down), so storing them in float32 keeps the test
 * conservative.
 *
 * Memory, per triangle T: triangleOrder 8 x 4 = 32 B, reach 8 x 4 = 32 B, keys (optional)
 * 8 x 4 = 32 B; the expanded index data (FixedOrders.indices) 8 x 3 x 4 = 96 B more. The GPU
 * holds only the index buffers (narrowed to 16 bits when the vertices allow), which can be
 * gathered from the rank tables and the mesh's triangles while they are uploaded, so the
 * CPU need not keep them (OrderRanks, MeshOrders); reach stays on the CPU for the plan.
 */

export const OCTANTS = 8;

/**
 * The 8 octant orders as rank tables and range data: everything the per-frame plan reads
 * (`reach`) and what the index data is made of (`triangleOrder`, gathered from the mesh's
 * triangles on upload). 64 B per triangle, against 160 B with the expanded index data
 * (FixedOrders); see MeshOrders for the layout a GPU draws.
 */
export interface OrderRanks {
  readonly triangleCount: number;
  /** Per order, rank -> triangle id (views into one 8T buffer). */
  readonly triangleOrder: readonly Uint32Array[];
  /** Suffix maximum of m_o along each order, 8T floats, order o at [o*T, (o+1)*T). */
  readonly reach: Float32Array;
  /** Only with `keepKeys`: keys[o*T + r] = s_o·centroid of the triangle at rank r. */
  readonly keys?: Float32Array;
  /** The expanded index data, when present (FixedOrders); absent in rank-table form. */
  readonly indices?: Uint32Array;
  /**
   * True when these orders are repaired (core/order-repair.ts), e.g. read from a baked file
   * that says so (checked against core/repaired-key-bounds.ts): `orders: 'repaired'` then draws
   * them as they are instead of repairing again. Absent: sorted by s·centroid, or unknown.
   */
  readonly repaired?: boolean;
}

/** OrderRanks with the expanded index data of all 8 orders (96 B per triangle more). */
export interface FixedOrders extends OrderRanks {
  /** 8 index buffers back to back: order o is [o*3T, (o+1)*3T), 3 vertex ids per triangle. */
  readonly indices: Uint32Array;
}

export interface BuildOrdersOptions {
  /** Keep the sort keys (by rank) for inspection; costs 32 B per triangle. Default false. */
  keepKeys?: boolean;
  /**
   * Keys to sort by instead of s·centroid, 4T floats: octant o < 4 sorts by octantKeys[o*T + t]
   * descending, octant 7 - o (sign vector -s) by its negation. What order repair
   * (core/order-repair.ts, repairOctantKeys) makes; the reach data does not depend on them.
   */
  octantKeys?: Float32Array;
}

/** Sign vector of octant o: +1 where the bit is set (positive side of the camera). */
export function octantSign(o: number): Vec3 {
  return [o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1];
}

/**
 * Octant of point p around camera c, using the fragment shader's own test (p_i > c_i sets
 * bit i), so a point exactly on a clip plane is on the negative side, as on the GPU.
 */
export function octantOf(p: ArrayLike<number>, c: ArrayLike<number>): number {
  return (p[0] > c[0] ? 1 : 0) | (p[1] > c[1] ? 2 : 0) | (p[2] > c[2] ? 4 : 0);
}

// Float32 scratch to step to the next float32 above a value (conservative rounding).
const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);

/** The smallest float32 >= x (Math.fround rounds to nearest, which may go down). */
export function roundUpToFloat32(x: number): number {
  const f = Math.fround(x);
  if (f >= x || Number.isNaN(x)) return f;
  if (f === 0) return 1.401298464324817e-45; // x is a tiny positive: the smallest denormal
  f32[0] = f;
  u32[0] += f > 0 ? 1 : -1; // positive: next magnitude up; negative: next magnitude down
  return f32[0];
}

/** Builds the 8 orders with the radix sorter: 8 key passes, 8 sorts, typed arrays only. */
export function buildFixedOrders(mesh: Mesh, options: BuildOrdersOptions = {}): FixedOrders {
  return expandFixedOrders(mesh.indices, buildOrderRanks(mesh, options));
}

/** The 8 orders as rank tables and range data only (buildFixedOrders without the index data). */
export function buildOrderRanks(mesh: Mesh, options: BuildOrdersOptions = {}): OrderRanks {
  const T = mesh.indices.length / 3;
  const centroids = triangleCentroids(mesh);
  const sorter = new RadixSorter(T);
  const key = new Float32Array(T);
  const orderAll = new Uint32Array(OCTANTS * T);
  const keys = options.keepKeys ? new Float32Array(OCTANTS * T) : undefined;
  const given = options.octantKeys;
  if (given && given.length !== 4 * T) throw new RangeError(`fixed orders: ${given.length} octant keys for ${T} triangles, need ${4 * T}`);
  for (let o = 0; o < OCTANTS; o++) {
    const [sx, sy, sz] = octantSign(o);
    if (given) {
      // Octants 0..3 have s_z = -1; 7 - o is the mirror (float32 negation is exact).
      const base = (o < 4 ? o : 7 - o) * T, sign = o < 4 ? 1 : -1;
      for (let t = 0; t < T; t++) key[t] = sign * given[base + t];
    } else {
      for (let t = 0; t < T; t++) {
        key[t] = sx * centroids[t * 3] + sy * centroids[t * 3 + 1] + sz * centroids[t * 3 + 2];
      }
    }
    const order = orderAll.subarray(o * T, (o + 1) * T);
    sorter.sort(key, 'descending', order);
    if (keys) for (let r = 0; r < T; r++) keys[o * T + r] = key[order[r]];
  }
  const ranks = orderRanksFromTriangleOrders(mesh, orderAll);
  return keys ? { ...ranks, keys } : ranks;
}

/** FixedOrders from rank tables: the index data of the 8 orders, one gather each from `meshIndices`. */
export function expandFixedOrders(meshIndices: Uint32Array, ranks: OrderRanks): FixedOrders {
  const T = ranks.triangleCount;
  const indices = new Uint32Array(OCTANTS * 3 * T);
  for (let o = 0; o < OCTANTS; o++) writeSortedIndices(meshIndices, ranks.triangleOrder[o], indices.subarray(o * 3 * T, (o + 1) * 3 * T));
  return { ...ranks, indices };
}

/**
 * The rest of FixedOrders from the 8 triangle orders alone (rank -> triangle id, order o at
 * [o*T, (o+1)*T) of `orderAll`, which is kept, not copied): the index buffers (one gather) and
 * the reach data (one pass over the triangles, one suffix maximum per order). This is what a
 * reader of stored orders runs instead of the sorts; it trusts `orderAll` to be 8 permutations
 * (the caller checks that).
 */
export function fixedOrdersFromTriangleOrders(mesh: Mesh, orderAll: Uint32Array): FixedOrders {
  return expandFixedOrders(mesh.indices, orderRanksFromTriangleOrders(mesh, orderAll));
}

/** As fixedOrdersFromTriangleOrders without the index data: the reach data of the 8 orders. */
export function orderRanksFromTriangleOrders(mesh: Mesh, orderAll: Uint32Array): OrderRanks {
  const { positions: p, indices: ix } = mesh;
  const T = ix.length / 3;
  if (orderAll.length !== OCTANTS * T) throw new RangeError(`fixed orders: ${orderAll.length} ranks for ${T} triangles, need ${OCTANTS * T}`);
  const reach = new Float32Array(OCTANTS * T);
  const triangleOrder: Uint32Array[] = [];

  // Pass 1, in triangle-id order (the mesh's own vertex locality, one gather of 9
  // coordinates per triangle for all 8 orders): m_o(t), rounded up to float32, stored by
  // triangle id in reach[o*T + t]. Octant 7 - o has the negated sign vector, so
  // m_{7-o}(t) = -min_v s_o·v: four sign patterns give all eight values.
  for (let t = 0; t < T; t++) {
    const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
    const ax = p[a], ay = p[a + 1], az = p[a + 2];
    const bx = p[b], by = p[b + 1], bz = p[b + 2];
    const cx = p[c], cy = p[c + 1], cz = p[c + 2];
    for (let o = 0; o < 4; o++) {
      // o < 4 has s_z = -1.
      const sx = o & 1 ? 1 : -1, sy = o & 2 ? 1 : -1;
      const da = sx * ax + sy * ay - az, db = sx * bx + sy * by - bz, dc = sx * cx + sy * cy - cz;
      const hi = da > db ? (da > dc ? da : dc) : db > dc ? db : dc;
      const lo = -(da < db ? (da < dc ? da : dc) : db < dc ? db : dc);
      const fh = Math.fround(hi), fl = Math.fround(lo);
      reach[o * T + t] = fh >= hi ? fh : roundUpToFloat32(hi);
      reach[(7 - o) * T + t] = fl >= lo ? fl : roundUpToFloat32(lo);
    }
  }

  const mt = new Float32Array(T);
  for (let o = 0; o < OCTANTS; o++) {
    const order = orderAll.subarray(o * T, (o + 1) * T);
    triangleOrder.push(order);

    // Replace m_o by triangle id with its suffix maximum by rank. The max of float32 values
    // is one of them, so no further rounding is needed.
    const seg = reach.subarray(o * T, (o + 1) * T);
    mt.set(seg);
    let running = -Infinity;
    for (let r = T - 1; r >= 0; r--) {
      const m = mt[order[r]];
      if (m > running) running = m;
      seg[r] = running;
    }
  }
  return { triangleCount: T, triangleOrder, reach };
}

/**
 * Number of leading triangles of order o that can reach octant o around `camera`: the
 * smallest r with reach[o*T + r] < threshold (binary search; T if none), where threshold is
 * s·c, or s·c' with c' the camera clamped into `bounds` as described above when `bounds`
 * (which must contain every vertex) is given, minus `slack`. `slack` >= 0 widens the range
 * to absorb GPU rounding of interpolated positions (see `reachSlack`).
 */
export function reachCount(
  orders: OrderRanks,
  o: number,
  camera: ArrayLike<number>,
  slack = 0,
  bounds?: { min: ArrayLike<number>; max: ArrayLike<number> },
): number {
  const T = orders.triangleCount;
  let threshold = -slack;
  for (let i = 0; i < 3; i++) {
    const positive = (o >> i) & 1;
    let ci = camera[i];
    if (bounds) ci = positive ? Math.max(bounds.min[i], ci) : Math.min(bounds.max[i], ci);
    threshold += positive ? ci : -ci;
  }
  const reach = orders.reach;
  const base = o * T;
  // Invariant: reach[base + r] >= threshold for r < lo; < threshold for r >= hi.
  let lo = 0, hi = T;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (reach[base + mid] < threshold) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

/**
 * A slack for `reachCount` that covers float32 rounding on the GPU: the fragment's model
 * position is interpolated in float32 (relative error ~1e-7 per operation) and the camera
 * uniform is rounded to float32. 1e-5 of the magnitudes involved is far above that and still
 * keeps essentially no extra triangles.
 */
export function reachSlack(bounds: { min: ArrayLike<number>; max: ArrayLike<number> }, camera: ArrayLike<number>): number {
  return 3e-5 * largestCoordinate(bounds, camera);
}

/** The largest coordinate magnitude of a box and a camera: the scale of their float32 rounding. */
export function largestCoordinate(bounds: { min: ArrayLike<number>; max: ArrayLike<number> }, camera: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < 3; i++) {
    m = Math.max(m, Math.abs(bounds.min[i]), Math.abs(bounds.max[i]), Math.abs(camera[i]));
  }
  return m;
}

const builtRanks = new WeakMap<Mesh, OrderRanks>();
const builtOrders = new WeakMap<Mesh, FixedOrders>();

/**
 * The 8 orders of a model's mesh as rank tables and range data, built once and shared: what
 * octosort's drawer needs (it makes the index data while uploading). A model that arrives with
 * `fixedOrders` (built in the app's loading worker, so a 1M-triangle mesh does not stall the
 * page for a second) uses those.
 */
export function orderRanksFor(model: { readonly mesh: Mesh; readonly fixedOrders?: OrderRanks; readonly orderRanks?: OrderRanks }): OrderRanks {
  const given = model.fixedOrders ?? model.orderRanks;
  if (given) {
    if (given.triangleCount * 3 !== model.mesh.indices.length) {
      throw new Error(`fixed orders for ${given.triangleCount} triangles do not fit a mesh of ${model.mesh.indices.length / 3}`);
    }
    return given;
  }
  return builtOrders.get(model.mesh) ?? builtOnce(builtRanks, model.mesh, buildOrderRanks);
}

/**
 * The 8 orders of a model's mesh with their index data on the CPU (`mcfo` and the WebGPU
 * renderer upload it as one array), built or expanded once per mesh and shared.
 */
export function fixedOrdersFor(model: { readonly mesh: Mesh; readonly fixedOrders?: OrderRanks; readonly orderRanks?: OrderRanks }): FixedOrders {
  const ranks = orderRanksFor(model);
  if (ranks.indices) return ranks as FixedOrders;
  return builtOnce(builtOrders, model.mesh, (mesh) => expandFixedOrders(mesh.indices, ranks));
}

/** What `build` makes of a mesh, made once per mesh object and kept as long as the mesh lives. */
function builtOnce<T>(cache: WeakMap<Mesh, T>, mesh: Mesh, build: (mesh: Mesh) => T): T {
  let value = cache.get(mesh);
  if (value === undefined) {
    value = build(mesh);
    cache.set(mesh, value);
  }
  return value;
}

/**
 * Outside orders: one full order per camera region outside the mesh AABB that is not a
 * corner region.
 *
 * For a model-space camera c outside the box, let s_i = +1 where bounds.min_i > c_i, -1 where
 * bounds.max_i < c_i, else 0 (c inside the box's slab on axis i). Every box point p then has
 * s_i (p_i - c_i) > 0 on each nonzero axis, so s·(p - c) > 0; along a view ray p = c + t d
 * that reaches the box, s·d > 0 and the key s·p grows with the distance t. The order sorted
 * by s·centroid DESCENDING is therefore back to front for points along every ray into the
 * box, exactly as an octant order is inside its octant: ONE pass of it, with no clip planes
 * and no ray test, replaces the 2 (edge region) or 4 (face region) octant passes.
 *
 * Corner regions (all three s_i nonzero) are octant regions: the existing octant order with
 * that sign vector is the same order, and the octant plan already draws it as one pass, so
 * `outsideDirection` returns -1 for them (and for a camera inside all three slabs, i.e. in
 * or on the box). The 18 remaining sign vectors (at least one zero, not all zero) are the
 * 6 face directions (one nonzero) and the 12 edge directions (two nonzero).
 *
 * Memory: 18 x 3T indices, 2.25x the 8 octant orders, so octant + outside orders hold 3.25x
 * the index memory of the 8 orders alone (26 x 3T x 2 or 4 bytes on the GPU).
 */
export const OUTSIDE_ORDER_COUNT = 18;

/** The 18 sign vectors in {-1, 0, 1}^3 with at least one zero and not all zero. */
export const OUTSIDE_DIRECTIONS: readonly Vec3[] = (() => {
  const out: Vec3[] = [];
  for (let z = -1; z <= 1; z++) {
    for (let y = -1; y <= 1; y++) {
      for (let x = -1; x <= 1; x++) {
        const zeros = (x === 0 ? 1 : 0) + (y === 0 ? 1 : 0) + (z === 0 ? 1 : 0);
        if (zeros >= 1 && zeros <= 2) out.push([x, y, z]);
      }
    }
  }
  return out;
})();

// (sx + 1) + 3 (sy + 1) + 9 (sz + 1) -> index into OUTSIDE_DIRECTIONS, or -1.
const directionByCode: Int8Array = (() => {
  const t = new Int8Array(27).fill(-1);
  OUTSIDE_DIRECTIONS.forEach(([x, y, z], k) => {
    t[x + 1 + 3 * (y + 1) + 9 * (z + 1)] = k;
  });
  return t;
})();

/**
 * Index into OUTSIDE_DIRECTIONS of the region of `camera` around `bounds` (see above), or -1
 * when the camera is inside the box's slab on every axis (in or on the box) or in a corner
 * region (all three axes outside the slab: the octant orders serve those with one pass).
 */
export function outsideDirection(bounds: { min: ArrayLike<number>; max: ArrayLike<number> }, camera: ArrayLike<number>): number {
  let code = 0, nonzero = 0;
  for (let i = 0, w = 1; i < 3; i++, w *= 3) {
    const s = bounds.min[i] > camera[i] ? 1 : bounds.max[i] < camera[i] ? -1 : 0;
    if (s) nonzero++;
    code += (s + 1) * w;
  }
  return nonzero === 0 || nonzero === 3 ? -1 : directionByCode[code];
}

/**
 * How steeply the flattest ray from `camera` into the box meets the outside direction k:
 * min over the box corners p of s·(p - c) / |p - c| (s = OUTSIDE_DIRECTIONS[k]). The key s·p
 * grows along every ray into the box, but at a rate proportional to this: for rays grazing a
 * face (a camera just outside a thin box) depth differences along the ray become tiny key
 * differences and the centroid key misorders layers that the octant orders still get right.
 */
export function outsideRayCosine(bounds: { min: ArrayLike<number>; max: ArrayLike<number> }, camera: ArrayLike<number>, k: number): number {
  const s = OUTSIDE_DIRECTIONS[k];
  let min = Infinity;
  for (let corner = 0; corner < 8; corner++) {
    const dx = (corner & 1 ? bounds.max[0] : bounds.min[0]) - camera[0];
    const dy = (corner & 2 ? bounds.max[1] : bounds.min[1]) - camera[1];
    const dz = (corner & 4 ? bounds.max[2] : bounds.min[2]) - camera[2];
    const len = Math.hypot(dx, dy, dz);
    if (len > 0) min = Math.min(min, (s[0] * dx + s[1] * dy + s[2] * dz) / len);
  }
  return min;
}

/**
 * Below this ray cosine the outside order is not used (the octant plan is drawn instead).
 * 0.5 keeps every ray within 60 degrees of the direction: a camera a box-size away or more
 * always qualifies; one just beside a thin part (fandisk seen from its face, inside the
 * quality views) does not.
 */
export const OUTSIDE_MIN_RAY_COSINE = 0.5;

export interface OutsideOrders {
  readonly triangleCount: number;
  /** 18 index buffers back to back: order k (OUTSIDE_DIRECTIONS[k]) is [k*3T, (k+1)*3T). */
  readonly indices: Uint32Array;
  /** As OrderRanks.repaired. */
  readonly repaired?: boolean;
}

/**
 * The 18 outside orders as rank tables (72 B per triangle against 216 B of index data): order
 * k's triangle at rank r is triangleOrder[k*T + r] (what buildOutsideTriangleOrders returns).
 */
export interface OutsideRanks {
  readonly triangleCount: number;
  readonly triangleOrder: Uint32Array;
  /** Never present: lets `outside.indices` be read (as undefined) on either form. */
  readonly indices?: undefined;
  /** As OrderRanks.repaired. */
  readonly repaired?: boolean;
}

/**
 * Outside order k of a mesh into `out` (3T indices): key s·centroid with s =
 * OUTSIDE_DIRECTIONS[k], stable descending radix sort. `centroids` (triangleCentroids) and
 * the sorter are the caller's, so building several orders computes them once.
 */
export function buildOutsideOrder(meshIndices: Uint32Array, centroids: Float32Array, k: number, sorter: RadixSorter, out: Uint32Array): Uint32Array {
  writeSortedIndices(meshIndices, outsideTriangleOrder(centroids, k, sorter), out);
  return out;
}

/** Outside order k as rank -> triangle id (see buildOutsideOrder); a fresh array (the sorter's own is reused). */
export function outsideTriangleOrder(centroids: Float32Array, k: number, sorter: RadixSorter): Uint32Array {
  const T = centroids.length / 3;
  if (!(k >= 0 && k < OUTSIDE_ORDER_COUNT)) throw new RangeError(`outside order ${k}: expected 0..${OUTSIDE_ORDER_COUNT - 1}`);
  const [sx, sy, sz] = OUTSIDE_DIRECTIONS[k];
  const key = new Float32Array(T);
  for (let t = 0; t < T; t++) {
    key[t] = sx * centroids[t * 3] + sy * centroids[t * 3 + 1] + sz * centroids[t * 3 + 2];
  }
  return sorter.sort(key, 'descending', new Uint32Array(T));
}

/** Builds the 18 outside orders back to back (see buildOutsideOrder). */
export function buildOutsideOrders(mesh: Mesh): OutsideOrders {
  return outsideOrdersFromTriangleOrders(mesh, buildOutsideTriangleOrders(mesh));
}

/** The 18 outside orders as rank -> triangle id, order k at [k*T, (k+1)*T): what the baked format stores. */
export function buildOutsideTriangleOrders(mesh: Mesh): Uint32Array {
  const T = mesh.indices.length / 3;
  const centroids = triangleCentroids(mesh);
  const sorter = new RadixSorter(T);
  const all = new Uint32Array(OUTSIDE_ORDER_COUNT * T);
  for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) all.set(outsideTriangleOrder(centroids, k, sorter), k * T);
  return all;
}

/** OutsideOrders from the 18 triangle orders (one gather each); trusts them to be permutations. */
export function outsideOrdersFromTriangleOrders(mesh: Mesh, orderAll: Uint32Array): OutsideOrders {
  const ix = mesh.indices;
  const T = ix.length / 3;
  if (orderAll.length !== OUTSIDE_ORDER_COUNT * T) throw new RangeError(`outside orders: ${orderAll.length} ranks for ${T} triangles, need ${OUTSIDE_ORDER_COUNT * T}`);
  const indices = new Uint32Array(OUTSIDE_ORDER_COUNT * 3 * T);
  for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) {
    writeSortedIndices(ix, orderAll.subarray(k * T, (k + 1) * T), indices.subarray(k * 3 * T, (k + 1) * 3 * T));
  }
  return { triangleCount: T, indices };
}

/**
 * GPU memory budget for keeping all 18 outside orders of one mesh resident: 64 MiB, i.e.
 * up to 621k triangles with 16-bit indices or 310k with 32-bit ones. Above it octosort keeps
 * only a few of them, built when the camera first needs them (octosort's `outside=auto`).
 */
export const OUTSIDE_ALL_MAX_BYTES = 64 * 1024 * 1024;

/** Whether all 18 outside orders of a mesh of T triangles with 2- or 4-byte indices fit OUTSIDE_ALL_MAX_BYTES. */
export function allOutsideOrdersFit(triangleCount: number, indexBytes: number): boolean {
  return OUTSIDE_ORDER_COUNT * 3 * triangleCount * indexBytes <= OUTSIDE_ALL_MAX_BYTES;
}

const builtOutsideOrders = new WeakMap<Mesh, OutsideOrders>();
const builtOutsideRanks = new WeakMap<Mesh, OutsideRanks>();

/**
 * The 18 outside orders of a model's mesh as given (rank tables or expanded) or built as rank
 * tables, once per mesh and shared (like orderRanksFor); a model that arrives with
 * `outsideOrders` (built in the app's loading worker) uses those.
 */
export function outsideRanksFor(model: { readonly mesh: Mesh; readonly outsideOrders?: OutsideOrders; readonly outsideRanks?: OutsideRanks }): OutsideRanks | OutsideOrders {
  const given = model.outsideOrders ?? model.outsideRanks;
  if (given) {
    const T = given.triangleCount;
    const length = given.indices ? given.indices.length / 3 : (given as OutsideRanks).triangleOrder.length;
    if (T * 3 !== model.mesh.indices.length || length !== OUTSIDE_ORDER_COUNT * T) {
      throw new Error(`outside orders for ${T} triangles do not fit a mesh of ${model.mesh.indices.length / 3}`);
    }
    return given;
  }
  return builtOutsideOrders.get(model.mesh) ?? builtOnce(builtOutsideRanks, model.mesh, (mesh) => ({ triangleCount: mesh.indices.length / 3, triangleOrder: buildOutsideTriangleOrders(mesh) }));
}

/**
 * The 18 outside orders of a model's mesh with their index data on the CPU, built (or
 * expanded from given rank tables) once per mesh and shared (like fixedOrdersFor).
 */
export function outsideOrdersFor(model: { readonly mesh: Mesh; readonly outsideOrders?: OutsideOrders; readonly outsideRanks?: OutsideRanks }): OutsideOrders {
  const given = model.outsideOrders || model.outsideRanks ? outsideRanksFor(model) : undefined;
  if (given?.indices) return given as OutsideOrders;
  return builtOnce(builtOutsideOrders, model.mesh, (mesh) => (given ? outsideOrdersFromTriangleOrders(mesh, (given as OutsideRanks).triangleOrder) : buildOutsideOrders(mesh)));
}
