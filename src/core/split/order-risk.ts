// Can the fixed orders draw two triangles in the wrong order, for some camera? The test that
// decides where the preprocessing splits at all: a pair whose key order is right for every
// camera in every octant is left whole, however long or close its triangles are.
//
// Octant s (sign vector, orders.ts): order s draws triangles by key s·centroid, largest
// first, i.e. as farther. Call F the one drawn first and N the other. The order is wrong
// where a ray of that octant meets F in front of N: a camera c with both fragments in its
// octant s sees pF then pN = pF + λd, d in the closed orthant O_s = {d : s_i d_i >= 0}. Any
// difference pN - pF in O_s is such a ray (put the camera just behind pF on it). So
//
//     the order of F before N is wrong for some camera in octant s
//         <=>  the difference set D = N ⊖ F = {pN - pF} meets O_s.
//
// D is the convex hull of the 9 corner differences. By separation (O_s is a convex cone and
// its own dual), D misses O_s exactly when some w in O_s has w·h < 0 for every corner
// difference h, i.e. when a plane with normal w in O_s has all of N strictly in front of all
// of F. With w = (s_x a, s_y b, s_z c), (a, b, c) on the unit simplex, this is a 2D linear
// feasibility problem: clip the simplex by the 9 half-planes (a, b, c)·(s ⊙ h) < 0. Exact up
// to a margin that makes "separable" the rarer answer: a pair is only called safe with room.
//
// Order s and order 7 - s (= -s) need one test: the keys negate, so F and N swap, and the
// orthant negates, which gives the same set D ∩ O_s. `pairAtRisk` therefore tests the 4
// octant pairs (s, -s), each once (twice on a key tie, once per possible F).
//
// Triangles sharing a corner position: D contains 0, and the contact point itself is never
// misordered visibly, so the shared corner's zero differences are left out (see `separable`);
// a pair sharing only a corner can then still be found at risk away from it, and a split
// does separate those parts. Edge neighbours (two shared corners) always have the edge
// direction and its reverse among the differences, so they are never separable, and no split
// separates them along that edge: callers skip them.
//
// What this leaves out on purpose:
// - The outside orders (orders.ts, cameras outside the box in a face or edge region) use keys
//   s·centroid with zeros in s and rays in a cone; their risk is not decided here.
//
// Ties: equal float32 keys keep triangle-id order, and ids change when the mesh is split
// around the pair, so a tie counts as both orders.

import { triangleCentroids } from '../sort/triangle-keys';

const poly = new Float64Array(3 * 16);
const next = new Float64Array(3 * 16);
const g = new Float64Array(27);

/**
 * Whether some plane normal w in the orthant of s has every corner of `near` strictly in
 * front of every corner of `far` (w·(pN - pF) < 0): then the order drawing `far` first is
 * right for every camera in octant s.
 */
function separable(p: Float32Array, ix: Uint32Array, far: number, near: number, sx: number, sy: number, sz: number): boolean {
  let scale = 0, m = 0;
  for (let i = 0; i < 3; i++) {
    const n = ix[near * 3 + i] * 3;
    for (let j = 0; j < 3; j++) {
      const f = ix[far * 3 + j] * 3;
      const gx = sx * (p[n] - p[f]), gy = sy * (p[n + 1] - p[f + 1]), gz = sz * (p[n + 2] - p[f + 2]);
      // A shared corner (difference 0): D is the hull of 0 and the other differences, and a
      // w strictly separating those leaves D ∩ O_s = {0}, the contact point alone.
      if (gx === 0 && gy === 0 && gz === 0) continue;
      // A corner difference in the orthant is itself a wrong ray.
      if (gx >= 0 && gy >= 0 && gz >= 0) return false;
      g[m * 3] = gx; g[m * 3 + 1] = gy; g[m * 3 + 2] = gz;
      m++;
      scale = Math.max(scale, Math.abs(gx), Math.abs(gy), Math.abs(gz));
    }
  }
  // Margin: w·h must be below -MARGIN x the pair's extent; float rounding of the corner
  // differences (float32 inputs, exact in float64) and of the clipping stays far below it.
  const margin = MARGIN * scale;
  // The simplex (a, b, c >= 0, a + b + c = 1) as a polygon in barycentric 3-vectors.
  let src = poly, dst = next;
  src.fill(0, 0, 9);
  src[0] = 1; src[4] = 1; src[8] = 1;
  let count = 3;
  for (let k = 0; k < m && count > 0; k++) {
    const hx = g[k * 3], hy = g[k * 3 + 1], hz = g[k * 3 + 2];
    let out = 0;
    for (let v = 0; v < count; v++) {
      const w = (v + 1) % count;
      const va = src[v * 3] * hx + src[v * 3 + 1] * hy + src[v * 3 + 2] * hz + margin;
      const wa = src[w * 3] * hx + src[w * 3 + 1] * hy + src[w * 3 + 2] * hz + margin;
      if (va < 0) { dst[out * 3] = src[v * 3]; dst[out * 3 + 1] = src[v * 3 + 1]; dst[out * 3 + 2] = src[v * 3 + 2]; out++; }
      if ((va < 0) !== (wa < 0)) {
        const t = va / (va - wa);
        for (let c = 0; c < 3; c++) dst[out * 3 + c] = src[v * 3 + c] + t * (src[w * 3 + c] - src[v * 3 + c]);
        out++;
      }
    }
    count = out;
    const swap = src; src = dst; dst = swap;
  }
  return count > 0;
}

/** Relative margin of `separable` (fraction of the pair's extent). */
const MARGIN = 1e-9;

/** The fixed orders' keys and each triangle's reach around its centroid, for risk queries. */
export class OrderRisk {
  /** Float32 centroids, as orders.ts computes them (the keys are s·centroid). */
  readonly centroids: Float32Array;
  /**
   * L1 radius: max over corners of |corner - centroid|_1. A misordered pair is never farther
   * apart than the sum of its radii (see `mayMisorder`), so this bounds the candidate search.
   */
  readonly radius: Float64Array;

  constructor(readonly positions: Float32Array, readonly indices: Uint32Array) {
    this.centroids = triangleCentroids({ positions, indices });
    const n = indices.length / 3, c = this.centroids, p = positions;
    this.radius = new Float64Array(n);
    for (let t = 0; t < n; t++) {
      let r = 0;
      for (let k = 0; k < 3; k++) {
        const v = indices[t * 3 + k] * 3;
        r = Math.max(r, Math.abs(p[v] - c[t * 3]) + Math.abs(p[v + 1] - c[t * 3 + 1]) + Math.abs(p[v + 2] - c[t * 3 + 2]));
      }
      this.radius[t] = r;
    }
  }

  /**
   * Whether some octant's fixed order can draw t and u in the wrong order for some camera,
   * away from any corner they share. Exact, with a margin towards true. Callers leave out
   * edge neighbours (always true, and no split helps).
   *
   * Necessary condition first (cheap): if F in front of N on a ray of octant s while
   * s·cF >= s·cN, then |pN - pF|_1 = s·(pN - pF) <= (s·pN - s·cN) + (s·cF - s·pF) <= rN + rF.
   */
  pairAtRisk(t: number, u: number): boolean {
    const { positions: p, indices: ix, centroids: c } = this;
    // (Box gap on each axis is at most the L1 distance; the caller's box query already
    // guaranteed this bound on the boxes, so no extra test here.)
    for (let o = 0; o < 4; o++) {
      // Octants o and 7 - o: s and -s. For s, F is the larger key s·c; for -s the smaller.
      const sx = o & 1 ? 1 : -1, sy = o & 2 ? 1 : -1, sz = -1;
      const kt = Math.fround(sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2]);
      const ku = Math.fround(sx * c[u * 3] + sy * c[u * 3 + 1] + sz * c[u * 3 + 2]);
      // Order s draws the larger key first; order -s the smaller one first (its key negated).
      // Order s draws the larger key first. Order -s draws the other one first, but its
      // condition, (t ⊖ u) ∩ O_-s = -((u ⊖ t) ∩ O_s), is the same set: one test per pair.
      if (kt >= ku && !separable(p, ix, t, u, sx, sy, sz)) return true;
      if (ku >= kt && !separable(p, ix, u, t, sx, sy, sz)) return true;
    }
    return false;
  }
}
