// Half of the orders are free. Octant 7 - o has the sign vector -s of octant o, and outside
// direction 17 - k is -D_k (both lists are symmetric under negation, in reverse), so its keys
// are exactly the negated keys: float32(-a) = -float32(a), and the sum is evaluated in the same
// order. The orders are stable sorts, descending by key, ties by ascending triangle id; so the
// order for -s is the order for s reversed, except that each run of equal keys must be
// reversed back to keep ids ascending. One key pass and one scan: no sort.
//
// A file whose orders are mirrored (see the specification) stores only the first half.
import type { Vec3 } from '../../core/vec';

/**
 * The order for sign vector -s, from `order` (descending by s·centroid, ties by id) into a
 * new array. Keys are float32 of the same float64 expression the builder uses (orders.ts),
 * so for the builder's own centroids the result is the very order it would build.
 */
export function mirroredOrder(order: ArrayLike<number>, centroids: Float32Array, s: Vec3): Uint32Array {
  const T = order.length;
  const [sx, sy, sz] = s;
  const key = new Float32Array(T);
  for (let r = 0; r < T; r++) {
    const t = order[r] * 3;
    key[r] = sx * centroids[t] + sy * centroids[t + 1] + sz * centroids[t + 2];
  }
  return mirroredOrderByKeys(order, key);
}

/** As mirroredOrder, given the float32 keys of `order` by rank (checkOrders collects them). */
export function mirroredOrderByKeys(order: ArrayLike<number>, key: Float32Array): Uint32Array {
  const T = order.length;
  const out = new Uint32Array(T);
  // Walk runs of equal keys from the back of `order`; each run is copied forwards (ids ascending).
  let w = 0;
  for (let end = T; end > 0;) {
    let start = end - 1;
    while (start > 0 && key[start - 1] === key[end - 1]) start--;
    for (let r = start; r < end; r++) out[w++] = order[r];
    end = start;
  }
  return out;
}
