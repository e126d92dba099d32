// The contract between order repair (order-repair.ts) and anyone who must accept or refuse a
// repaired order without redoing the repair (a baked file's reader): how far a repaired key
// may be from s·centroid. The repair moves triangle t's key in order s within
// [k_t - r_t - η/4, k_t + r_t + η/4] (k_t = float32 s·centroid, r_t the L1 radius about the
// float32 centroid, η = 2^-16 · max_t (|c_t|_1 + r_t)); so a stored order is a repaired order
// of this mesh only if some keys k'_t within those bounds sort it. Whether such keys exist is
// one pass (checkOrders in io/baked/check.ts): greedily give each rank the largest key its
// bound and the ranks before it allow; the order is feasible iff no rank's lower bound is
// above that.
//
// Why not rerun the repair and compare: it costs 0.4-10 ms per triangle (docs/notes/issue-17.md),
// a load should cost a pass. What the bound check does not catch: a reordering among
// triangles whose bounds overlap (a swap of two close, large triangles). Those are the pairs the
// repair itself may reorder; their worst case is the order an unrepaired key could also give
// within the same error bound (the lemma in order-repair.ts: the key misorders a pair by at
// most r_P + r_Q), not an arbitrary permutation.
import type { Mesh } from './mesh';

/**
 * Per triangle, how far a repaired key may lie from s·centroid (any sign vector s with
 * |s_i| <= 1): its L1 radius r_t = max over corners |v - c_t|_1 about the float32 centroid
 * `centroids` (triangleCentroids), plus 2^-16 of the largest |c_t|_1 + r_t (the repair's
 * rounding slack η, with margin), plus `tolerance` (the reader's float32 rounding of the
 * positions, keyTolerance in io/baked/check.ts).
 */
export function repairedKeyBounds(mesh: Pick<Mesh, 'positions' | 'indices'>, centroids: Float32Array, tolerance: number): Float64Array {
  const { positions: p, indices: ix } = mesh;
  const T = ix.length / 3;
  const bound = new Float64Array(T);
  let magnitude = 0;
  for (let t = 0; t < T; t++) {
    const cx = centroids[t * 3], cy = centroids[t * 3 + 1], cz = centroids[t * 3 + 2];
    let r = 0;
    for (let k = 0; k < 3; k++) {
      const v = ix[t * 3 + k] * 3;
      r = Math.max(r, Math.abs(p[v] - cx) + Math.abs(p[v + 1] - cy) + Math.abs(p[v + 2] - cz));
    }
    bound[t] = r;
    magnitude = Math.max(magnitude, Math.abs(cx) + Math.abs(cy) + Math.abs(cz) + r);
  }
  const slack = 2 ** -16 * magnitude + tolerance;
  for (let t = 0; t < T; t++) bound[t] += slack;
  return bound;
}

