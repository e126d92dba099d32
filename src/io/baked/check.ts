// Checks stored triangle orders against the geometry they claim to order. A baked file is
// input like any other: an order that is the wrong length, names a triangle that does not
// exist, names one twice (so another is never drawn) or is not sorted by its key would draw
// a wrong image, so each is refused with a message naming the accessor, and the caller
// builds the orders itself. Cost: one centroid pass, then per order one pass over T ranks
// (a mark array for the permutation test, one gathered key per rank): no sort.
//
// Repaired orders (the file's `keys: "repaired"`) are sorted by keys that order repair moved
// within per-triangle bounds of s·centroid (core/repaired-key-bounds.ts). The key check is then
// "some keys within the bounds sort the order": the same running-minimum pass, with each rank
// allowed down to its key minus its bound, and each rank's key plus its bound as the ceiling
// it sets for the ranks after it.
import type { Mesh } from '../../core/mesh';
import { OUTSIDE_DIRECTIONS, octantSign } from '../../core/orders';
import { triangleCentroids } from '../../core/sort/triangle-keys';
import type { Vec3 } from '../../core/vec';

/** One stored order as the reader found it: its values and the name messages should use. */
export interface StoredOrder {
  /** e.g. 'accessor 7 (octant 3)'. */
  readonly name: string;
  readonly values: ArrayLike<number>;
}

/**
 * The largest tolerated key inversion between adjacent ranks, in the units of `mesh`, for a
 * file whose positions had magnitude up to `magnitude` times the mesh's half-extent where
 * they were stored (see the specification: keys are float32 of float32 centroids, and a
 * reader's positions may differ from the writer's by float32 rounding of a translation and a
 * uniform scale). 2^-16 of the coordinate scale is far above that rounding (about 2^-21) and
 * far below any real misorder (a triangle's own size).
 */
export function keyTolerance(mesh: Mesh, magnitude = 1): number {
  let m = 0;
  for (let i = 0; i < 3; i++) m = Math.max(m, Math.abs(mesh.bounds.min[i]), Math.abs(mesh.bounds.max[i]));
  return 2 ** -16 * m * Math.max(1, magnitude);
}

/**
 * Null when every order is a permutation of the mesh's T triangles sorted by descending key
 * s·centroid (within `tolerance`), with s = signs[i] for order i; otherwise the first
 * problem found, naming the order. With `bounds` (repairedKeyBounds: the orders are repaired),
 * the key order holds when some keys within bounds[t] of each s·centroid sort the order.
 */
export function checkOrders(
  mesh: Mesh, orders: readonly StoredOrder[], signs: readonly Vec3[], tolerance: number,
  centroids = triangleCentroids(mesh),
  /** When given, keysOut[i][r] receives order i's float32 key at rank r (what mirroring needs). */
  keysOut?: readonly Float32Array[],
  bounds?: ArrayLike<number>,
): string | null {
  const T = mesh.indices.length / 3;
  if (orders.length !== signs.length) return `expected ${signs.length} orders, found ${orders.length}`;
  const seen = new Uint32Array(T); // seen[t] === i + 1: triangle t already met in order i (no reset between orders)
  for (let i = 0; i < orders.length; i++) {
    const { name, values } = orders[i];
    if (values.length !== T) return `${name} has ${values.length} entries; the primitive has ${T} triangles`;
    const [sx, sy, sz] = signs[i];
    const stamp = i + 1;
    // Against the running minimum, not the previous rank: steps each inside the tolerance
    // must not add up to an order that climbs (a reversed order of a dense mesh would).
    // `ceiling` is the largest key rank r may have: the smallest (key + allowance) so far,
    // which is the greedy assignment of the largest feasible key to every rank (so a rank
    // whose lowest possible key is above it cannot be placed by any keys within the bounds).
    let ceiling = Infinity;
    for (let r = 0; r < T; r++) {
      const t = values[r];
      if (!(t < T)) return `${name}[${r}] = ${t} is not a triangle of the primitive (0..${T - 1})`;
      if (seen[t] === stamp) return `${name} is not a permutation: triangle ${t} appears twice (again at rank ${r})`;
      seen[t] = stamp;
      const key = sx * centroids[t * 3] + sy * centroids[t * 3 + 1] + sz * centroids[t * 3 + 2];
      if (keysOut) keysOut[i][r] = key;
      const up = bounds ? bounds[t] : tolerance, down = bounds ? bounds[t] : 0;
      if (key - down > ceiling) {
        return bounds
          ? `${name} is not a repaired order: rank ${r} (triangle ${t}) has key ${key}, more than its bound ${down} above the bound ${ceiling} set by an earlier rank`
          : `${name} is not sorted farthest first: rank ${r} (triangle ${t}) has key ${key}, above the key ${ceiling - tolerance} of an earlier rank`;
      }
      if (key + up < ceiling) ceiling = key + up;
    }
  }
  return null;
}

export const OCTANT_SIGNS: readonly Vec3[] = Array.from({ length: 8 }, (_, o) => octantSign(o));
export const OUTSIDE_SIGNS: readonly Vec3[] = OUTSIDE_DIRECTIONS;
