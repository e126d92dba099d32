// Order repair: keys for the 8 octant orders that respect the pairwise order constraints the
// risk test (split/order-risk.ts) can prove, moved from s·centroid by a bounded amount.
//
// Why. Order s sorts by k(t) = s·c_t (c_t the float32 centroid, orders.ts). That is exact for
// points, but two close layers of triangles larger than the gap come out misordered where the
// lateral part of s·c outweighs the gap. Yet for such a pair the true order is often the same
// for every camera of the octant (the risk test's "separable in exactly one direction"): only
// the key is wrong. Repair moves keys so those pairs come out right, and proves that no pair
// whose order matters is broken on the way.
//
// Notation. r_t = max over corners |v - c_t|_1 (L1 radius about the float32 centroid), so for
// every point p of t, |s·p - k(t)| <= |p - c_t|_1 <= r_t (|s_i| = 1).
//
// Lemma. If a camera in octant s can see Q in front of P (points p in P, q in Q on one ray,
// p = q + λd, λ > 0, d in the closed orthant O_s: s_i d_i >= 0), then s·(p - q) = |p - q|_1, and
//   k(P) - k(Q) >= s·p - r_P - s·q - r_Q = |p - q|_1 - (r_P + r_Q)
//              >= |c_P - c_Q|_1 - 2 (r_P + r_Q)           (triangle inequality on p - q)
// and also k(P) - k(Q) > -(r_P + r_Q): the key misorders the pair by at most r_P + r_Q.
// Octant -s negates the keys and the orthant, so the same holds for it with P, Q swapped.
//
// Bounded moves. Each triangle gets a key k'(t) in [k(t) - Δ_t, k(t) + Δ_t] with Δ_t = r_t.
// (Why r_t: by the lemma every single misordered pair needs a relative move below r_P + r_Q,
// and a two-layer component, where all edges go from one layer to the other, is always
// feasible with it: push one layer up by Δ, the other down by Δ.) A pair's relative order can
// change only if |k(X) - k(Y)| <= Δ_X + Δ_Y. So a pair needs attention only when
//   (a) |k(X) - k(Y)| <= Δ_X + Δ_Y (its order may change; else it is kept, and by the lemma's
//       second bound the key is then right for it), and
//   (b) |c_X - c_Y|_1 <= 2 (r_X + r_Y) + Δ_X + Δ_Y = 3 (r_X + r_Y) (else, by the lemma, a pair
//       that can occlude in s or -s has |k(X) - k(Y)| > Δ_X + Δ_Y, contradicting (a): the pair
//       never occludes in either octant and its order does not matter).
// These are the candidate pairs, found with a BVH over boxes of half-size 3 r_t about the
// centroids (a box overlap on every axis is necessary for (b)). Both bounds get a slack η
// (2^-16 of the coordinates' magnitude) that covers float32 rounding of keys and centroids.
//
// Constraints. For a candidate pair and octant pair (s, -s), o = 0..3, the risk test says
// whether "X before Y" is right for every camera of octant s (octantSeparable(X, Y)) and
// whether "Y before X" is. Exactly one: a constraint edge first -> later, k'(first) > k'(later),
// added whether or not the key already agrees, so the moves of other triangles cannot break
// it (octant -s needs the same inequality on -k': one solve per octant pair). Both: the pair
// never occludes in s or -s, no edge. Neither: a conflict (crossing or interleaved triangles,
// or a margin case), left to the key and to the split. Edge neighbours (two shared corner
// positions) are not tested: their corner differences always hold the shared edge and its
// reverse, so the risk test can never separate them either way; they are treated as conflicts
// (order kept) unless coplanar. Coplanar pairs (every corner of one in the other's plane,
// exactly) never occlude and are left out. Corner neighbours keep the risk test's treatment: the shared
// corner's zero difference is left out, the contact point itself is never visibly misordered.
//
// Pass 1: the wrong edges. A pair the key orders wrong is closer than bound (b): if F is drawn
// first (k(F) >= k(N)) but a ray of octant s sees F in front of N, the lemma gives
// 0 >= k(N) - k(F) >= |p_N - p_F|_1 - (r_N + r_F), so |c_N - c_F|_1 <= 2 (r_N + r_F). Pass 1
// self-joins boxes of half-size 2 r and, per candidate and octant pair, asks whether the
// key-later triangle first is right for the whole octant and the key order is not (one risk
// test, a second only when the first says yes; a key tie tests both: a tie puts the lower id
// first in both s and -s, so it is wrong for any edge).
//
// Pass 2: greedy repair, one wrong edge (first -> later, k(first) <= k(later)) at a time: raise
// first's key and lower later's (each within Δ of its unrepaired key), meeting in the middle
// when nothing stops them. Raising first from k_f to n_f changes its order only against
// triangles whose key lies in [k_f, n_f]; of those only a neighbour that must be drawn before
// first (an edge u -> first) and is now can be broken, so each such neighbour caps n_f at
// k(u) - ε (and the mirror for later going down). Those neighbours are the bound-(b) candidates
// of first (rows of one BVH self-join over boxes of half-size 3 r) whose key is in the swept
// range; only they get risk tests (cached beside the row entry). Only [k_f, k_l + ε] is swept
// for first and [k_f - ε, k_l] for later: every value the step can choose lies there, and the
// caps are minima / maxima, so this gives the keys of the full range. Edges of the two that are wrong now may stay wrong. If the
// caps leave no room (n_f - n_l < ε after rounding to float32, re-checked) the edge stays
// wrong: counted unrepaired. Up to 3 sweeps over the wrong edges (a later repair can make room
// for an earlier one). ε = 2^-20 of the coordinates' magnitude keeps edges strict in float32.
// A move never lands exactly on the key of a swept neighbour whose order matters: a tie draws
// the lower id first in both s and -s, so it is wrong in one of them (found by the outside
// property test; the octant test had not hit it).
//
// Soundness: a step changes the order of a pair only if the pair holds one of the two moved
// triangles and the other's key lies in the swept range (bound (a) with the unrepaired keys
// keeps everything else on its side, since every key stays within Δ of its unrepaired value,
// which each step checks). Of those, a constraint edge that holds caps the move; a conflict
// (separable neither way) and a non-coplanar edge-neighbour pair cap it too (their key order is
// kept: neither order is provably right, so the key's stays); only a constraint edge that is
// wrong now, a pair separable both ways, a coplanar pair (never occlude) or a pair outside
// bound (b) (never occludes, by the lemma) may be reordered. By induction the final order
// differs from the key's only on pairs it puts in their provably right order, or on pairs
// whose order cannot be seen: per pair, never worse than the key (the property test).
//
// Why greedy and not one solve per connected component of the constraint graph (difference
// constraints with box bounds, longest paths on a DAG): tried first. On curved meshes most
// wrong edges are near-tangent chords between nearby triangles of one surface (a ray grazing a
// convex patch meets two of its triangles), and the edges link whole layers into one component
// per octant pair that is infeasible as a whole (cycles), so it repaired nothing; the greedy
// repairs most of them (numbers in docs/notes/issue-17.md).
//
// Outside orders (repairOutsideKeys). A camera in a face or edge region outside the box draws
// one order with key k(t) = s·c_t, s with one or two zero components (orders.ts,
// OUTSIDE_DIRECTIONS). The view directions d it serves lie in the flat-sided cone K_s of
// split/order-risk.ts (face e_i: |d_j|, |d_k| <= a d_i, a = sqrt 3; edge s_i e_i + s_j e_j:
// s_i d_i, s_j d_j >= 0, |d_k| <= b s·d, b = sqrt 3.5), and in K_s
//   s·d >= |d|_1 / F,  F = 1 + 2a  (face: |d|_1 <= d_i + 2a d_i; edge: |d|_1 = s·d + |d_k|
//                                    <= (1 + b) s·d, and 1 + b < 1 + 2a),
// F = OUTSIDE_REACH_FACTOR (it carries a small slack). |s·x| <= |x|_1 still holds (|s_i| <= 1), so
// |s·p - k(t)| <= r_t as before, and for p, q on a ray of K_s (p behind q):
//   k(P) - k(Q) >= s·(p - q) - (r_P + r_Q) >= |p - q|_1 / F - (r_P + r_Q)
//              >= (|c_P - c_Q|_1 - (r_P + r_Q)) / F - (r_P + r_Q),
// and k(P) - k(Q) > -(r_P + r_Q) (s·(p - q) > 0): the key error bound is the octants' and the
// moves stay Δ_t = r_t (bound (a) unchanged). With R = r_X + r_Y:
//   (b) a pair with |k(X) - k(Y)| <= R that can occlude has (|c_X - c_Y|_1 - R) / F - R <= R,
//       i.e. |c_X - c_Y|_1 <= (1 + 2F) R (3R for the octants, F = 1);
//   wrong pairs: 0 >= k(N) - k(F) gives |c_N - c_F|_1 <= (1 + F) R (2R for the octants).
// So the candidate boxes grow to half-size (1 + 2F) r and pass 1's to (1 + F) r, and the pair's
// constraints come from the cone test (outsideSeparable: both simplicial cones of K_s) instead
// of the orthant test; everything else (the greedy, the caps, the soundness argument) is the
// same, over the 9 pairs (s, -s): order -s negates keys and cone, which gives the same test.
// The candidate search is (1 + 2F)^2 / 9 ~ 11x larger per pair on a surface, 9 pairs instead
// of 4, 2 cones each: the outside repair costs about 10x the octant repair (measured).
//
// Speed (x17f). The risk tests go through split/pair-separability.ts, which gives `separable`'s
// answers bit for bit for all cones and both directions of a pair from its boxes, interval
// bounds of s·p and shared statistics of the corner differences, and runs the LP only where
// those do not decide (about 5% of the questions on the teapot). The repair as it was before
// is frozen in test/support/order-repair-reference.ts, and a test compares the keys bit for
// bit. The report's `constraints` counts the edges pass 2 tested, so it depends on how lazily
// it tests (fewer now); the keys do not.
//
// Memory (z17r). Pass 2 holds only the neighbour rows it can read (triangles in a wrong edge,
// entries within bound (a) for some order pair, 6 bytes each) and streams the self-join into
// them (nearRows): the join itself is never held, at most `rowStagingPairs` of its pairs are
// staged. Retries whose inputs did not change are skipped (GreedyRepair.touched). Both give the
// same keys (the identity test); neither changes the cost much (docs/notes/issue-17.md).
//
// Reach data (orders.ts) is the suffix maximum along the final order, whatever the keys were,
// so range limiting stays conservative; nothing downstream assumes the keys are s·centroid
// except baked files: a file stores repaired orders with `repaired: true`, and its reader checks
// them against the move bounds of this module (core/repaired-key-bounds.ts: |k' - k| <= r_t + η/4
// is the contract) instead of the key order; the writer mirrors them only where reversing runs
// of equal s·centroid keys gives exactly the repaired pair (io/baked/write.ts).

import type { Mesh } from './mesh';
import {
  buildOrderRanks, expandFixedOrders, fixedOrdersFor, orderRanksFor, OUTSIDE_DIRECTIONS, OUTSIDE_ORDER_COUNT, outsideOrdersFor, outsideOrdersFromTriangleOrders, outsideRanksFor,
  roundUpToFloat32, type FixedOrders, type OrderRanks, type OutsideOrders, type OutsideRanks,
} from './orders';
import { buildBvh, overlappingPairs, weldByPosition, type Bvh } from './split/bvh';
import { OCTANT_PAIR_CONES, OUTSIDE_PAIR_CONES, OUTSIDE_PAIR_KEYS, OUTSIDE_REACH_FACTOR } from './split/order-risk';
import { PairSeparability } from './split/pair-separability';
import { RadixSorter } from './sort/radix';
import { triangleCentroids } from './sort/triangle-keys';

/**
 * A family of order pairs (s, -s) repaired together: their key vectors, the risk test of one
 * pair (far before near right for every view direction s serves), and the reach factor F of
 * the lemma (1 for octants: s·d = |d|_1; OUTSIDE_REACH_FACTOR for the outside cones).
 */
interface OrderFamily {
  readonly keys: readonly (readonly [number, number, number])[];
  readonly reach: number;
  /** The risk test's cones, all pairs' in one list (PairSeparability's input), and the sign vector of each diagonal one. */
  readonly cones: readonly Float64Array[];
  readonly coneSigns: readonly (readonly [number, number, number] | null)[];
  /** Pair o's cones are cones[coneStart[o]] .. cones[coneStart[o + 1] - 1]: the test is "separable in all of them". */
  readonly coneStart: readonly number[];
}

function family(keys: readonly (readonly [number, number, number])[], reach: number, pairCones: readonly (readonly Float64Array[])[], signs: readonly (readonly [number, number, number] | null)[]): OrderFamily {
  const coneStart = [0];
  for (const list of pairCones) coneStart.push(coneStart[coneStart.length - 1] + list.length);
  const coneSigns = pairCones.flatMap((list, o) => list.map(() => signs[o]));
  return { keys, reach, cones: pairCones.flat(), coneSigns, coneStart };
}

const OCTANT_FAMILY = family(OCTANT_PAIR_CONES.map((c) => c.sign), 1, OCTANT_PAIR_CONES.map((c) => c.cones), OCTANT_PAIR_CONES.map((c) => c.sign));

const OUTSIDE_FAMILY = family(OUTSIDE_PAIR_KEYS, OUTSIDE_REACH_FACTOR, OUTSIDE_PAIR_CONES, OUTSIDE_PAIR_KEYS.map(() => null));

/** What order repair found and did, summed over the order pairs (s, -s) repaired: the 4 octant pairs, or the 9 outside pairs. */
export interface OrderRepairReport {
  /** (pair, octant pair) tests that passed both bounds in pass 1. */
  readonly candidatePairs: number;
  /** Pairs sharing an edge, within the bounds: left to the key (see the module comment). */
  readonly edgeNeighbours: number;
  /** Constraint edges the key orders wrong (or ties), found in pass 1. */
  readonly wrongUnderKey: number;
  /** Of those, edges right after repair. */
  readonly repaired: number;
  /** Of those, edges still wrong (their component stayed infeasible and kept its keys). */
  readonly unrepaired: number;
  /** Constraint edges tested in pass 2 (neighbours of moved triangles in the part of a sweep that can matter), all of which hold in the final order. */
  readonly constraints: number;
  /** Candidate pairs separable in neither direction (left to the key): key ties always, the others only with `countConflicts`. */
  readonly conflicts: number;
  /** Greedy steps that moved keys (one per wrong edge repaired by moving its own two triangles). */
  readonly steps: number;
  /** Triangle keys changed (summed over the octant pairs). */
  readonly movedKeys: number;
  /**
   * Neighbour entries pass 2 held (6 bytes each, the largest part of its memory): bound (b)'s
   * neighbours of the triangles in wrong edges that pass bound (a) for some order pair.
   */
  readonly neighbourEntries: number;
}

/** One octant pair's constraint edges (with `keepConstraints`). */
export interface OrderConstraints {
  /** (first, later) triangle ids back to back: first must be drawn before later in order o (later before first in 7 - o). */
  readonly pairs: Uint32Array;
  /** 1 where the final keys draw first before later (strictly). */
  readonly held: Uint8Array;
}

export interface RepairedOctantKeys {
  /**
   * keys[o*T + t], o = 0..3 (the octants with s_z = -1): the key of triangle t in order o;
   * order 7 - o (sign vector -s) sorts by -keys[o*T + t]. Float32 s·centroid where unrepaired.
   */
  readonly keys: Float32Array;
  readonly report: OrderRepairReport;
  /**
   * Per octant pair o = 0..3, only with `keepConstraints`: the wrong edges of pass 1 and every
   * edge of a solved component, with whether it holds.
   */
  readonly constraints?: readonly OrderConstraints[];
}

export interface OrderRepairOptions {
  /** Return the constraint edges and whether each holds (tests, reports). Default false. */
  readonly keepConstraints?: boolean;
  /** Count the conflicts among the candidate pairs (one more risk test per pair). Default false. */
  readonly countConflicts?: boolean;
  /** weldByPosition(positions), when the caller has it (the scene tree's cells share one vertex array). */
  readonly weld?: Uint32Array;
  /**
   * Memory against time while pass 2 builds its neighbour rows: at most this many neighbour
   * pairs (12 bytes each) are staged from one walk of the self-join; beyond it the join is
   * walked a second time instead (slower, only the rows held). Default 4M (48 MiB). The keys
   * are the same either way.
   */
  readonly rowStagingPairs?: number;
}

/** Growable list of uint32 pairs. */
class PairList {
  data = new Uint32Array(256);
  length = 0; // in pairs
  push(a: number, b: number): void {
    if (this.length * 2 + 2 > this.data.length) { const d = new Uint32Array(this.data.length * 2); d.set(this.data); this.data = d; }
    this.data[this.length * 2] = a; this.data[this.length * 2 + 1] = b;
    this.length++;
  }
}

/** The mesh's data every pass reads. */
interface RepairGeometry {
  readonly p: Float32Array;
  readonly ix: Uint32Array;
  readonly T: number;
  readonly c: Float32Array;
  readonly radius: Float64Array;
  /** Each corner's welded vertex id (weldByPosition's, canon[ix[3t + k]]), so the shared-corner count reads one array. */
  readonly corners: Uint32Array;
  /** The keys being repaired (4T, as RepairedOctantKeys.keys). */
  readonly keys: Float32Array;
  /** The unrepaired keys: the move bounds and bound (a) are about these. */
  readonly original: Float32Array;
  readonly eta: number;
  readonly eps: number;
}

/**
 * Whether (t, u) passes bound (b) (centroids within factor x the sum of radii, L1) and is not
 * an edge-neighbour pair: 0 = no, 1 = candidate, 2 = edge neighbours (order kept), 3 = coplanar
 * (they never occlude: left out, neighbours or not).
 */
function nearPair(g: RepairGeometry, t: number, u: number, factor: number): 0 | 1 | 2 | 3 {
  if (!withinReach(g, t, u, factor)) return 0;
  if (coplanar(g, t, u)) return 3;
  return sharesEdge(g, t, u) ? 2 : 1;
}

/** Bound (b)'s distance test of nearPair (symmetric in t, u: |a - b| = |b - a| in IEEE arithmetic). */
function withinReach(g: RepairGeometry, t: number, u: number, factor: number): boolean {
  const { c, radius, eta } = g;
  const l1 = Math.abs(c[t * 3] - c[u * 3]) + Math.abs(c[t * 3 + 1] - c[u * 3 + 1]) + Math.abs(c[t * 3 + 2] - c[u * 3 + 2]);
  return !(l1 > factor * (radius[t] + radius[u]) + 2 * eta);
}

/** Whether t and u share at least two corner positions (edge neighbours). */
function sharesEdge(g: RepairGeometry, t: number, u: number): boolean {
  const k = g.corners, a0 = k[t * 3], a1 = k[t * 3 + 1], a2 = k[t * 3 + 2];
  let shared = 0;
  for (let b = u * 3; b < u * 3 + 3; b++) {
    const v = k[b];
    shared += (v === a0 ? 1 : 0) + (v === a1 ? 1 : 0) + (v === a2 ? 1 : 0);
  }
  return shared >= 2;
}

/**
 * Whether every corner of u lies in the plane of t (orientation determinant exactly 0 in float64
 * on the float32 corners). Coplanar triangles never occlude each other (a ray meets their
 * common plane in one point or lies in it), so a move may reorder them. Exactly 0 only: a
 * determinant that rounds to 0 for a non-coplanar pair would be off by far less than a
 * float32 step, a pair no rasteriser sees at two depths.
 */
function coplanar(g: RepairGeometry, t: number, u: number): boolean {
  const { p, ix } = g;
  const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  for (let k = 0; k < 3; k++) {
    const d = ix[u * 3 + k] * 3;
    if ((p[d] - p[a]) * nx + (p[d + 1] - p[a + 1]) * ny + (p[d + 2] - p[a + 2]) * nz !== 0) return false;
  }
  return true;
}

/** Bound (a) for octant pair o: the pair's relative order can change under the moves. */
function mayReorder(g: RepairGeometry, t: number, u: number, o: number): boolean {
  return Math.abs(g.original[o * g.T + t] - g.original[o * g.T + u]) <= g.radius[t] + g.radius[u] + g.eta;
}

/**
 * Keys for the 8 octant orders (4 octant pairs) repaired as described in the module comment:
 * sort order o (o < 4) by `keys` descending and order 7 - o by their negation (buildOrderRanks'
 * `octantKeys`). Costs a BVH self-join over boxes of 3 L1 radii and one risk test per
 * candidate pair and octant pair, more near the wrong pairs.
 */
export function repairOctantKeys(positions: Float32Array, indices: Uint32Array, options: OrderRepairOptions = {}): RepairedOctantKeys {
  return repairKeys(positions, indices, OCTANT_FAMILY, options);
}

/**
 * Keys for the 18 outside orders (9 pairs (s, -s), OUTSIDE_PAIR_KEYS), repaired the same way
 * with the outside view cones (module comment, "Outside orders"): pair o sorts by `keys[o*T + t]`
 * descending for the key s = OUTSIDE_PAIR_KEYS[o] and by their negation for -s
 * (see outsideTriangleOrdersFromKeys). Costlier than the octants: 9 pairs, 2 cones each, and
 * candidate boxes larger by the reach factor.
 */
export function repairOutsideKeys(positions: Float32Array, indices: Uint32Array, options: OrderRepairOptions = {}): RepairedOctantKeys {
  return repairKeys(positions, indices, OUTSIDE_FAMILY, options);
}

function repairKeys(positions: Float32Array, indices: Uint32Array, family: OrderFamily, options: OrderRepairOptions): RepairedOctantKeys {
  const T = indices.length / 3;
  const P = family.keys.length, reach = family.reach;
  const staging = options.rowStagingPairs;
  if (staging !== undefined && !(Number.isInteger(staging) && staging >= 0)) throw new RangeError(`order repair: rowStagingPairs ${String(staging)} is not a non-negative integer`);
  // The risk test of the loaded pair (t, u) for order pair o: "t far, u near" (separable(t, u))
  // and "u far, t near", each in all of o's cones; every answer is `separable`'s own.
  const ev = new PairSeparability(positions, indices, family.cones, family.coneSigns), coneStart = family.coneStart;
  const tFar = (o: number): boolean => {
    for (let k = coneStart[o]; k < coneStart[o + 1]; k++) if (!ev.forward(k)) return false;
    return true;
  };
  const uFar = (o: number): boolean => {
    for (let k = coneStart[o]; k < coneStart[o + 1]; k++) if (!ev.reverse(k)) return false;
    return true;
  };
  const p = positions, ix = indices;
  const c = triangleCentroids({ positions, indices });
  const radius = new Float64Array(T);
  let magnitude = 0;
  for (let t = 0; t < T; t++) {
    let r = 0;
    for (let k = 0; k < 3; k++) {
      const v = ix[t * 3 + k] * 3;
      r = Math.max(r, Math.abs(p[v] - c[t * 3]) + Math.abs(p[v + 1] - c[t * 3 + 1]) + Math.abs(p[v + 2] - c[t * 3 + 2]));
    }
    radius[t] = r;
    magnitude = Math.max(magnitude, Math.abs(c[t * 3]) + Math.abs(c[t * 3 + 1]) + Math.abs(c[t * 3 + 2]) + r);
  }
  // The same float64 expression as buildOrderRanks, stored as float32: unrepaired keys are its keys.
  const keys = new Float32Array(P * T);
  for (let o = 0; o < P; o++) {
    const [sx, sy, sz] = family.keys[o];
    for (let t = 0; t < T; t++) keys[o * T + t] = sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2];
  }
  const scale = magnitude > 0 ? magnitude : 1;
  const canon = options.weld ?? weldByPosition(p);
  const corners = new Uint32Array(3 * T);
  for (let k = 0; k < 3 * T; k++) corners[k] = canon[ix[k]];
  const g: RepairGeometry = { p, ix, T, c, radius, corners, keys, original: keys.slice(), eta: scale * 2 ** -16, eps: scale * 2 ** -20 };

  // Candidate search: boxes of half-size f r about the centroids, rounded outwards to float32
  // (f = 3 for bound (b), f = 2 for pass 1's wrong pairs, see the module comment).
  const ids: number[] = [];
  for (let t = 0; t < T; t++) if (radius[t] > 0) ids.push(t); // all corners at one point: nothing to see
  const centroidBoxes = (f: number): Float32Array => {
    const boxes = new Float32Array(T * 6);
    for (const t of ids) {
      const h = (f * radius[t] + g.eta) * (1 + 1e-6);
      for (let k = 0; k < 3; k++) {
        boxes[t * 6 + k] = -roundUpToFloat32(-(c[t * 3 + k] - h));
        boxes[t * 6 + 3 + k] = roundUpToFloat32(c[t * 3 + k] + h);
      }
    }
    return boxes;
  };
  const boxes = centroidBoxes(1 + 2 * reach);
  const wrong = Array.from({ length: P }, () => new PairList()); // (first, later) wrong under the key
  let candidatePairs = 0, edgeNeighbours = 0, conflicts = 0;
  const bvh = ids.length > 1 ? buildBvh(boxes, Uint32Array.from(ids)) : null;
  // Pass 1: the wrong edges.
  if (bvh) {
    overlappingPairs(buildBvh(centroidBoxes(1 + reach), Uint32Array.from(ids)), (pairs, count) => {
      for (let i = 0; i < count; i++) {
        const t = pairs[i * 2], u = pairs[i * 2 + 1];
        const near = nearPair(g, t, u, 1 + reach);
        if (near === 0) continue;
        if (near === 3) continue;
        if (near === 2) { edgeNeighbours++; continue; }
        let loaded = false;
        for (let o = 0; o < P; o++) {
          if (!mayReorder(g, t, u, o)) continue;
          candidatePairs++;
          if (!loaded) { ev.load(t, u); loaded = true; }
          const kt = keys[o * T + t], ku = keys[o * T + u];
          if (kt === ku) {
            const tFirst = tFar(o), uFirst = uFar(o);
            if (tFirst !== uFirst) wrong[o].push(tFirst ? t : u, tFirst ? u : t);
            else if (!tFirst) conflicts++;
            continue;
          }
          const F = kt > ku ? t : u, N = kt > ku ? u : t;
          // N far (separable(N, F)) is uFar when N is u, tFar when N is t.
          const nFar = N === u ? uFar(o) : tFar(o);
          if (nFar) {
            if (!(N === u ? tFar(o) : uFar(o))) wrong[o].push(N, F);
          } else if (options.countConflicts && !(N === u ? tFar(o) : uFar(o))) conflicts++;
        }
      }
    });
  }

  let wrongUnderKey = 0, repaired = 0, unrepaired = 0, steps = 0, movedKeys = 0, constraints = 0;
  const kept: OrderConstraints[] = [];
  for (let o = 0; o < P; o++) wrongUnderKey += wrong[o].length;
  // Bound (b)'s neighbours of every triangle, for all order pairs: one self-join of the boxes
  // of half-size (1 + 2F) r, only when some edge is wrong (per-triangle queries found every
  // pair twice and cost more than the risk tests).
  let rows: NeighbourRows | null = null;
  if (wrongUnderKey > 0 && bvh) {
    const needed = new Uint8Array(T);
    for (const w of wrong) for (let i = 0; i < 2 * w.length; i++) needed[w.data[i]] = 1;
    rows = nearRows(g, bvh, 1 + 2 * reach, needed, P, options.rowStagingPairs ?? ROW_STAGING_PAIRS);
  }
  const neighbourEntries = rows ? rows.ids.length : 0;
  const greedy = rows ? new GreedyRepair(g, rows, ev, tFar, uFar) : null;
  for (let o = 0; o < P; o++) {
    if (wrong[o].length === 0 || !greedy) {
      if (options.keepConstraints) kept.push({ pairs: new Uint32Array(0), held: new Uint8Array(0) });
      continue;
    }
    greedy.begin(o);
    // Greedy repair, one wrong edge at a time (sweeps until no progress, at most 3).
    const w = wrong[o];
    const done = new Uint8Array(w.length);
    const failedAt = new Int32Array(w.length).fill(-1);
    for (let sweep = 0, progress = true; sweep < 3 && progress; sweep++) {
      progress = false;
      for (let i = 0; i < w.length; i++) {
        if (done[i]) continue;
        const first = w.data[i * 2], later = w.data[i * 2 + 1];
        if (keys[o * T + first] > keys[o * T + later]) { done[i] = 1; continue; }
        if (failedAt[i] >= 0 && greedy.unchangedSince(first, later, failedAt[i])) continue;
        const moved = greedy.repairEdge(first, later);
        if (moved > 0) { done[i] = 1; progress = true; movedKeys += moved; steps++; } else failedAt[i] = greedy.failed(first, later);
      }
    }
    constraints += greedy.constraints.size;
    // Wrong edges: repaired when the final keys order them right (strictly).
    let bad = 0;
    for (let i = 0; i < w.length; i++) if (!(keys[o * T + w.data[i * 2]] > keys[o * T + w.data[i * 2 + 1]])) bad++;
    repaired += w.length - bad;
    unrepaired += bad;
    if (options.keepConstraints) {
      const all = new PairList();
      for (let i = 0; i < w.length; i++) all.push(w.data[i * 2], w.data[i * 2 + 1]);
      const set = greedy.constraints;
      for (let i = 0; i < set.capacity; i++) if (set.used[i]) all.push(set.first[i], set.later[i]);
      const pairs = all.data.slice(0, all.length * 2);
      const held = new Uint8Array(all.length);
      for (let i = 0; i < all.length; i++) held[i] = keys[o * T + pairs[i * 2]] > keys[o * T + pairs[i * 2 + 1]] ? 1 : 0;
      kept.push({ pairs, held });
    }
  }
  const report: OrderRepairReport = {
    candidatePairs, edgeNeighbours, wrongUnderKey, repaired, unrepaired, constraints, conflicts, steps, movedKeys, neighbourEntries,
  };
  return options.keepConstraints ? { keys, report, constraints: kept } : { keys, report };
}

/**
 * Rows of neighbour ids (CSR): row t is ids[start[t]] .. ids[end[t] - 1]; an edge neighbour u is
 * stored as ~u. reorder[i] has bit o set where the entry passes bound (a) for order pair o
 * (mayReorder with the unrepaired keys; symmetric in the pair, so computed once per pair).
 */
interface NeighbourRows {
  readonly start: Int32Array;
  readonly end: Int32Array;
  readonly ids: Int32Array;
  readonly reorder: Uint16Array;
  /**
   * Triangles t whose row holds u while u's row does not hold t (nearPair's coplanarity test is
   * not symmetric in float64; rare): notify[u] lists them, so a move of u reaches their rows too.
   */
  readonly notify: ReadonlyMap<number, readonly number[]>;
}

/** Bits o (o < P) where the pair passes bound (a) for order pair o: mayReorder, the same expression. */
function reorderMask(g: RepairGeometry, t: number, u: number, P: number): number {
  const orig = g.original, T = g.T, R = g.radius[t] + g.radius[u] + g.eta;
  let mask = 0;
  for (let o = 0, base = 0; o < P; o++, base += T) if (Math.abs(orig[base + t] - orig[base + u]) <= R) mask |= 1 << o;
  return mask;
}

/** Pairs per block of nearRows' staging list. */
const ROW_BLOCK = 1 << 15;

/** Default of OrderRepairOptions.rowStagingPairs: 4M pairs, 48 MiB. */
const ROW_STAGING_PAIRS = 1 << 22;

/**
 * Bound (b)'s neighbours (nearPair 1 or 2 at `factor`) of the triangles pass 2 can move (`needed`:
 * those in a wrong edge), keeping only entries that pass bound (a) for some order pair: the
 * greedy step reads nothing else (GreedyRepair.row filters by bound (a) for its pair, and only a
 * wrong edge's two triangles are ever capped).
 *
 * Memory. The self-join is streamed, never held: one walk counts each row (and, up to
 * `stagingPairs`, stages the kept pairs once each, 12 bytes per pair, in fixed blocks); the
 * rows are then allocated at their exact size (6 bytes per entry) and filled from the staged
 * blocks, each dropped once copied, or, when the staging budget ran out, from a second walk of
 * the join (the same tests). Before, the join's pairs were collected in both directions in a
 * doubling list (8 bytes per entry, up to 3x that while growing) and then copied into rows.
 *
 * Each row's entries come from nearPair(g, t, u) itself (its coplanarity test is not
 * symmetric in float64). Row order does not matter: the greedy step only takes minima, maxima
 * and "any" over a row.
 */
function nearRows(g: RepairGeometry, bvh: Bvh, factor: number, needed: Uint8Array, P: number, stagingPairs: number): NeighbourRows {
  const T = g.T;
  const start = new Int32Array(T + 1);
  const notify = new Map<number, number[]>();
  const tell = (u: number, t: number): void => { const list = notify.get(u); if (list) list.push(t); else notify.set(u, [t]); };
  // The kept pairs of the join, as (t, u, flags) to `visit`: bit 0 u in t's row, bit 1 t in
  // u's row, bit 2 edge neighbours, bits 3.. the bound-(a) mask.
  const walk = (visit: (t: number, u: number, flags: number) => void, first: boolean): void => {
    overlappingPairs(bvh, (found, count) => {
      for (let i = 0; i < count; i++) {
        const t = found[i * 2], u = found[i * 2 + 1];
        if (!(needed[t] | needed[u]) || !withinReach(g, t, u, factor)) continue;
        const mask = reorderMask(g, t, u, P);
        if (mask === 0) continue;
        const tu = nearPair(g, t, u, factor), ut = nearPair(g, u, t, factor);
        const rowT = tu === 1 || tu === 2, rowU = ut === 1 || ut === 2;
        if (first && rowT && !rowU) tell(u, t);
        if (first && rowU && !rowT) tell(t, u);
        const inT = rowT && needed[t] === 1, inU = rowU && needed[u] === 1;
        // nearPair's edge-neighbour answer (2) depends on the shared corners only: symmetric.
        if (inT || inU) visit(t, u, (inT ? 1 : 0) | (inU ? 2 : 0) | (tu === 2 || ut === 2 ? 4 : 0) | (mask << 3));
      }
    });
  };
  const pairBlocks: (Uint32Array | null)[] = [], infoBlocks: (Uint32Array | null)[] = [];
  let pairs = new Uint32Array(2 * ROW_BLOCK), info = new Uint32Array(ROW_BLOCK), fill = 0, staged = 0, staging = stagingPairs > 0;
  walk((t, u, flags) => {
    if (flags & 1) start[t + 1]++;
    if (flags & 2) start[u + 1]++;
    if (!staging) return;
    if (staged === stagingPairs) { staging = false; pairBlocks.length = 0; infoBlocks.length = 0; return; }
    info[fill] = flags; pairs[fill * 2] = t; pairs[fill * 2 + 1] = u;
    staged++;
    if (++fill === ROW_BLOCK) {
      pairBlocks.push(pairs); infoBlocks.push(info);
      pairs = new Uint32Array(2 * ROW_BLOCK); info = new Uint32Array(ROW_BLOCK); fill = 0;
    }
  }, true);
  for (let t = 0; t < T; t++) start[t + 1] += start[t];
  const end = start.slice(0, T), ids = new Int32Array(start[T]), reorder = new Uint16Array(start[T]);
  const put = (t: number, u: number, f: number): void => {
    const mask = f >>> 3, edge = (f & 4) !== 0;
    if (f & 1) { reorder[end[t]] = mask; ids[end[t]++] = edge ? ~u : u; }
    if (f & 2) { reorder[end[u]] = mask; ids[end[u]++] = edge ? ~t : t; }
  };
  if (staging) {
    pairBlocks.push(pairs.subarray(0, 2 * fill)); infoBlocks.push(info.subarray(0, fill));
    for (let b = 0; b < pairBlocks.length; b++) {
      const pb = pairBlocks[b]!, ib = infoBlocks[b]!;
      for (let i = 0; i < ib.length; i++) put(pb[i * 2], pb[i * 2 + 1], ib[i]);
      pairBlocks[b] = null; infoBlocks[b] = null; // copied: let the block go
    }
  } else walk(put, false);
  return { start, end, ids, reorder, notify };
}

/** Set of (first, later) pairs keyed by the unordered pair: the constraint edges tested in pass 2. */
class EdgeSet {
  capacity = 1024;
  size = 0;
  lo = new Uint32Array(this.capacity);
  hi = new Uint32Array(this.capacity);
  first = new Uint32Array(this.capacity);
  later = new Uint32Array(this.capacity);
  used = new Uint8Array(this.capacity);
  add(first: number, later: number): void {
    if (2 * (this.size + 1) > this.capacity) this.grow();
    const lo = first < later ? first : later, hi = first < later ? later : first;
    let i = (Math.imul(lo, 0x9e3779b1) ^ Math.imul(hi, 0x85ebca6b)) & (this.capacity - 1);
    while (this.used[i]) {
      if (this.lo[i] === lo && this.hi[i] === hi) return;
      i = (i + 1) & (this.capacity - 1);
    }
    this.used[i] = 1; this.lo[i] = lo; this.hi[i] = hi; this.first[i] = first; this.later[i] = later;
    this.size++;
  }
  private grow(): void {
    const { capacity, used, first, later } = this;
    this.capacity *= 2; this.size = 0;
    this.lo = new Uint32Array(this.capacity); this.hi = new Uint32Array(this.capacity);
    this.first = new Uint32Array(this.capacity); this.later = new Uint32Array(this.capacity);
    this.used = new Uint8Array(this.capacity);
    for (let i = 0; i < capacity; i++) if (used[i]) this.add(first[i], later[i]);
  }
}

/** Direction codes of a neighbour entry (see GreedyRepair.direction); UNKNOWN until tested. */
const DIRECTION_UNKNOWN = 9;

/**
 * Pass 2 for one order pair at a time (module comment): the greedy step over typed rows. Each
 * triangle's row is filtered lazily by bound (a) for the order pair into a pool, with the
 * pair's direction cached beside each entry (tested only when a move sweeps past it).
 */
class GreedyRepair {
  private o = 0;
  private base = 0;
  private readonly rowStart: Int32Array;
  private readonly rowCount: Int32Array;
  private ids = new Int32Array(4096);
  private dirs = new Int8Array(4096);
  private used = 0;
  /**
   * Per triangle, the step count (`stamp`) at which its key, or the key of a triangle in its row
   * that can matter to one of its failed steps, last changed, in this order pair. A step of edge
   * (first, later) is a function of the two keys kf <= kl and of the keys of their rows' entries
   * that lie in W = [kf - 4ε, kl + 4ε] (the caps read [kf, kl + 2ε] and [kf - 2ε, kl], the
   * re-checks lie inside, float32 rounding adds at most ε/16; the directions are fixed, cached
   * answers). So an edge whose step failed at stamp s fails again while neither triangle is
   * touched after s, where a neighbour's move from key a to b touches t only if a or b lies in
   * `window` (the hull of the W of t's failed steps): such retries are skipped (exact: the same
   * keys; the identity test checks it).
   */
  private readonly touched: Int32Array;
  private readonly windowLo: Float64Array;
  private readonly windowHi: Float64Array;
  private stamp = 0;
  constraints = new EdgeSet();

  constructor(
    private readonly g: RepairGeometry, private readonly rows: NeighbourRows, private readonly ev: PairSeparability,
    private readonly tFar: (o: number) => boolean, private readonly uFar: (o: number) => boolean,
  ) {
    this.rowStart = new Int32Array(g.T).fill(-1);
    this.rowCount = new Int32Array(g.T);
    this.touched = new Int32Array(g.T);
    this.windowLo = new Float64Array(g.T);
    this.windowHi = new Float64Array(g.T);
  }

  /** Records that the step of edge (first, later) failed now: returns the stamp for `unchangedSince`. */
  failed(first: number, later: number): number {
    const key = this.g.keys, base = this.base, e4 = 4 * this.g.eps;
    const lo = key[base + first] - e4, hi = key[base + later] + e4;
    const wl = this.windowLo, wh = this.windowHi;
    if (lo < wl[first]) wl[first] = lo;
    if (hi > wh[first]) wh[first] = hi;
    if (lo < wl[later]) wl[later] = lo;
    if (hi > wh[later]) wh[later] = hi;
    return this.stamp;
  }

  /** Whether nothing the step of edge (first, later) reads has changed since stamp `at`. */
  unchangedSince(first: number, later: number, at: number): boolean {
    return this.touched[first] <= at && this.touched[later] <= at;
  }

  /** After a step moved m's key from a to b: m, and every triangle whose row holds m and whose window holds a or b, are touched. */
  private touch(m: number, a: number, b: number): void {
    const s = this.stamp, touched = this.touched, ids = this.ids, s0 = this.row(m), s1 = s0 + this.rowCount[m];
    const lo = this.windowLo, hi = this.windowHi;
    touched[m] = s;
    for (let i = s0; i < s1; i++) {
      const v = ids[i], t = v < 0 ? ~v : v;
      if ((a >= lo[t] && a <= hi[t]) || (b >= lo[t] && b <= hi[t])) touched[t] = s;
    }
    const also = this.rows.notify.get(m);
    if (also) for (const t of also) if ((a >= lo[t] && a <= hi[t]) || (b >= lo[t] && b <= hi[t])) touched[t] = s;
  }

  begin(o: number): void {
    this.o = o; this.base = o * this.g.T;
    this.rowStart.fill(-1);
    this.touched.fill(0);
    this.windowLo.fill(Infinity);
    this.windowHi.fill(-Infinity);
    this.stamp = 0;
    this.used = 0;
    this.constraints = new EdgeSet();
  }

  /** Builds t's row for the order pair: bound (b)'s neighbours within bound (a). Returns its start. */
  private row(t: number): number {
    let s = this.rowStart[t];
    if (s >= 0) return s;
    const { start, end, ids, reorder } = this.rows, bit = 1 << this.o;
    const r0 = start[t], r1 = end[t];
    if (this.used + (r1 - r0) > this.ids.length) {
      const n = Math.max(this.ids.length * 2, this.used + (r1 - r0));
      const a = new Int32Array(n); a.set(this.ids.subarray(0, this.used)); this.ids = a;
      const d = new Int8Array(n); d.set(this.dirs.subarray(0, this.used)); this.dirs = d;
    }
    s = this.used;
    let n = s;
    for (let i = r0; i < r1; i++) {
      // mayReorder(g, t, u, o), computed when the rows were built.
      if (reorder[i] & bit) { this.ids[n] = ids[i]; this.dirs[n] = DIRECTION_UNKNOWN; n++; }
    }
    this.rowStart[t] = s; this.rowCount[t] = n - s; this.used = n;
    return s;
  }

  /**
   * +1: t must be drawn before u in order o for the whole octant; -1: u before t; 2: either
   * (they never occlude in s or -s); 0: a conflict (neither order is right for the whole
   * octant). Entry i of t's row holds u; edge neighbours (~u) are 0 without a test.
   */
  private direction(t: number, i: number): number {
    let d = this.dirs[i];
    if (d !== DIRECTION_UNKNOWN) return d;
    const v = this.ids[i];
    if (v < 0) d = 0;
    else {
      this.ev.load(t, v);
      const tFirst = this.tFar(this.o), uFirst = this.uFar(this.o);
      d = tFirst === uFirst ? (tFirst ? 2 : 0) : tFirst ? 1 : -1;
      if (d === 1) this.constraints.add(t, v); else if (d === -1) this.constraints.add(v, t);
    }
    this.dirs[i] = d;
    return d;
  }

  /**
   * The lowest (up) / highest (down) key t may move to from kt towards `to` without breaking
   * an edge that holds, a conflict or an edge neighbour (the order of those is kept; a tie
   * with them is not allowed either): module comment, pass 2.
   */
  private cap(t: number, kt: number, to: number, up: boolean, first: number, later: number): number {
    const s = this.row(t), e = s + this.rowCount[t], key = this.g.keys, base = this.base, eps = this.g.eps, ids = this.ids;
    let bound = to;
    // Up: u must be drawn first (d < 0) and is (ku > kt), or u is a conflict or an edge
    // neighbour (its order is kept, a tie included): stay below ku. Down: the mirror. (Two
    // loops: the direction is fixed per call, and this scan is pass 2's hottest loop.)
    if (up) {
      for (let i = s; i < e; i++) {
        const v = ids[i], u = v < 0 ? ~v : v;
        const ku = key[base + u];
        if (!(ku >= kt && ku <= bound + eps) || u === first || u === later) continue;
        const d = this.direction(t, i);
        if ((d === -1 && ku > kt) || d === 0) bound = Math.min(bound, ku - eps);
      }
    } else {
      for (let i = s; i < e; i++) {
        const v = ids[i], u = v < 0 ? ~v : v;
        const ku = key[base + u];
        if (!(ku <= kt && ku >= bound - eps) || u === first || u === later) continue;
        const d = this.direction(t, i);
        if ((d === 1 && ku < kt) || d === 0) bound = Math.max(bound, ku + eps);
      }
    }
    return bound;
  }

  /** Whether moving t from kt to `to` breaks an edge that holds (after float32 rounding). */
  private breaks(t: number, kt: number, to: number, up: boolean, first: number, later: number): boolean {
    const s = this.row(t), e = s + this.rowCount[t], key = this.g.keys, base = this.base, ids = this.ids;
    for (let i = s; i < e; i++) {
      const v = ids[i], u = v < 0 ? ~v : v;
      const ku = key[base + u];
      if (up ? !(ku >= kt && ku <= to) : !(ku <= kt && ku >= to)) continue;
      if (u === first || u === later) continue;
      const d = this.direction(t, i);
      if (d === 2) continue;
      if (d === 0 || (up ? d < 0 && ku > kt : d > 0 && ku < kt)) return true;
      // Landing exactly on a neighbour's key makes a tie, which draws the lower id first in
      // both s and -s: wrong in one of them for a pair whose order matters.
      if (ku === to) return true;
    }
    return false;
  }

  /**
   * One greedy step (module comment): move `first` up and `later` down (their keys only, each
   * within its radius of its unrepaired key) so that first is drawn before later in order o,
   * keeping every constraint edge that holds now. Moving first from kf up to nf can only change
   * its order against neighbours whose key lies in [kf, nf] (the others stay on their side), and
   * of those only a neighbour that must be drawn before it and is now can be broken: it caps nf.
   * Likewise for later moving down. Edges that are wrong now may stay wrong. Returns the number
   * of keys changed (0: not possible, nothing changed).
   */
  repairEdge(first: number, later: number): number {
    const g = this.g, key = g.keys, base = this.base, original = g.original, { radius, eps, eta } = g;
    const kf = key[base + first], kl = key[base + later];
    if (kf > kl) return 0;
    const mid = (kf + kl) / 2;
    // Move bounds: first only up, later only down, each within its radius of its unrepaired key.
    let hiF = original[base + first] + radius[first];
    let loL = original[base + later] - radius[later];
    if (hiF < kf || loL > kl) return 0;
    // Only the part of the range that can matter is swept: first never goes above kl + ε and
    // later never below kf - ε (the meeting point and the fallbacks below all lie inside), and
    // capping at a bound that high gives the same nf, nl as the full range (cap is a min / max),
    // so the keys are exactly those of the full sweep, with far fewer neighbours tested.
    hiF = this.cap(first, kf, Math.min(hiF, kl + eps), true, first, later);
    loL = this.cap(later, kl, Math.max(loL, kf - eps), false, first, later);
    if (!(hiF >= kf && loL <= kl)) return 0;
    // Meet in the middle if the caps allow, else as far as they allow.
    let nf = Math.min(hiF, Math.max(kf, mid + eps / 2)), nl = Math.max(loL, Math.min(kl, mid - eps / 2));
    if (!(nf - nl >= eps)) {
      // One of the two is capped: the other goes the rest of the way, if its own cap allows.
      if (nf >= hiF) nl = Math.max(loL, nf - eps); else nf = Math.min(hiF, nl + eps);
    }
    const f32f = Math.fround(nf), f32l = Math.fround(nl);
    if (!(f32f > f32l) || f32f < kf || f32l > kl) return 0;
    if (Math.abs(f32f - original[base + first]) > radius[first] + eta / 4 || Math.abs(f32l - original[base + later]) > radius[later] + eta / 4) return 0;
    // Re-check after rounding: nothing that held in the swept ranges breaks.
    if (this.breaks(first, kf, f32f, true, first, later) || this.breaks(later, kl, f32l, false, first, later)) return 0;
    const moved = (f32f !== kf ? 1 : 0) + (f32l !== kl ? 1 : 0);
    key[base + first] = f32f;
    key[base + later] = f32l;
    this.stamp++;
    if (f32f !== kf) this.touch(first, kf, f32f);
    if (f32l !== kl) this.touch(later, kl, f32l);
    return moved;
  }
}

/** How the 8 octant orders are keyed: s·centroid, or repaired (this module). */
export type OctantOrderKeys = 'key' | 'repaired';

/** The 8 octant orders of a mesh with repaired keys (rank tables and range data, as buildOrderRanks). */
export function buildRepairedOrderRanks(mesh: Mesh, options: OrderRepairOptions = {}): OrderRanks & { readonly repair: OrderRepairReport } {
  const repaired = repairOctantKeys(mesh.positions, mesh.indices, options);
  return { ...buildOrderRanks(mesh, { octantKeys: repaired.keys }), repair: repaired.report };
}

const repairedRanks = new WeakMap<Mesh, OrderRanks>();

/**
 * orderRanksFor (orders.ts) with the key mode: 'key' is orderRanksFor itself (orders a model
 * arrives with are used as they are); 'repaired' builds the repaired orders once per mesh and
 * shares them, also when the model arrived with key orders (the app's loader builds key orders
 * in its worker, a baked file stores key orders unless it says `repaired`: asking for repair
 * means rebuilding those); orders that arrived marked `repaired` are used as they are.
 */
export function orderRanksWithKeys(model: { readonly mesh: Mesh; readonly fixedOrders?: OrderRanks; readonly orderRanks?: OrderRanks }, keys: OctantOrderKeys): OrderRanks {
  // Orders that arrived repaired (a baked file that says so, checked by its reader) are used.
  if (keys === 'key' || (model.fixedOrders ?? model.orderRanks)?.repaired) return orderRanksFor(model);
  let ranks = repairedRanks.get(model.mesh);
  if (!ranks) {
    ranks = buildRepairedOrderRanks(model.mesh);
    repairedRanks.set(model.mesh, ranks);
  }
  return ranks;
}

/** fixedOrdersFor (orders.ts) with the key mode (see orderRanksWithKeys): the index data too. */
export function fixedOrdersWithKeys(model: { readonly mesh: Mesh; readonly fixedOrders?: OrderRanks; readonly orderRanks?: OrderRanks }, keys: OctantOrderKeys): FixedOrders {
  if (keys === 'key') return fixedOrdersFor(model);
  const ranks = orderRanksWithKeys(model, keys);
  return ranks.indices ? (ranks as FixedOrders) : expandFixedOrders(model.mesh.indices, ranks);
}


/** Outside order k (OUTSIDE_DIRECTIONS) as its pair in OUTSIDE_PAIR_KEYS and the sign of its key (+1: s, -1: -s). */
const OUTSIDE_PAIR_OF: readonly { readonly pair: number; readonly sign: 1 | -1 }[] = OUTSIDE_DIRECTIONS.map((s) => {
  for (let o = 0; o < OUTSIDE_PAIR_KEYS.length; o++) {
    const q = OUTSIDE_PAIR_KEYS[o];
    if (q[0] === s[0] && q[1] === s[1] && q[2] === s[2]) return { pair: o, sign: 1 as const };
    if (q[0] === -s[0] && q[1] === -s[1] && q[2] === -s[2]) return { pair: o, sign: -1 as const };
  }
  throw new Error(`order repair: outside direction ${s} has no risk-test pair`);
});

/**
 * Outside order k as rank -> triangle id from the 9T pair keys of repairOutsideKeys: the same
 * stable descending sort as outsideTriangleOrder (orders.ts), of the keys or their negation
 * (unrepaired keys give exactly the key order, ties in id order in both s and -s).
 */
export function outsideTriangleOrderFromKeys(keys: Float32Array, k: number, sorter: RadixSorter): Uint32Array {
  if (!(k >= 0 && k < OUTSIDE_ORDER_COUNT)) throw new RangeError(`outside order ${k}: expected 0..${OUTSIDE_ORDER_COUNT - 1}`);
  const T = keys.length / OUTSIDE_PAIR_KEYS.length;
  const { pair, sign } = OUTSIDE_PAIR_OF[k];
  const key = keys.slice(pair * T, (pair + 1) * T);
  if (sign < 0) for (let t = 0; t < T; t++) key[t] = -key[t];
  return sorter.sort(key, 'descending', new Uint32Array(T));
}

/** The 18 outside orders with repaired keys, as rank tables (buildOutsideTriangleOrders' layout) and the report. */
export function buildRepairedOutsideRanks(mesh: Mesh, options: OrderRepairOptions = {}): OutsideRanks & { readonly repair: OrderRepairReport } {
  const T = mesh.indices.length / 3;
  const repaired = repairOutsideKeys(mesh.positions, mesh.indices, options);
  const sorter = new RadixSorter(T);
  const triangleOrder = new Uint32Array(OUTSIDE_ORDER_COUNT * T);
  for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) triangleOrder.set(outsideTriangleOrderFromKeys(repaired.keys, k, sorter), k * T);
  return { triangleCount: T, triangleOrder, repair: repaired.report };
}

const repairedOutside = new WeakMap<Mesh, OutsideRanks>();
const repairedOutsideOrders = new WeakMap<Mesh, OutsideOrders>();

type OutsideModel = { readonly mesh: Mesh; readonly outsideOrders?: OutsideOrders; readonly outsideRanks?: OutsideRanks };

/**
 * outsideRanksFor (orders.ts) with the key mode, as orderRanksWithKeys for the octant orders:
 * 'repaired' builds the repaired outside orders once per mesh (ignoring key orders the model
 * arrived with; orders marked `repaired`, from a baked file, are used).
 */
export function outsideRanksWithKeys(model: OutsideModel, keys: OctantOrderKeys): OutsideRanks | OutsideOrders {
  if (keys === 'key' || (model.outsideOrders ?? model.outsideRanks)?.repaired) return outsideRanksFor(model);
  let ranks = repairedOutside.get(model.mesh);
  if (!ranks) {
    ranks = buildRepairedOutsideRanks(model.mesh);
    repairedOutside.set(model.mesh, ranks);
  }
  return ranks;
}

/** outsideOrdersFor (orders.ts) with the key mode (see outsideRanksWithKeys): the index data too. */
export function outsideOrdersWithKeys(model: OutsideModel, keys: OctantOrderKeys): OutsideOrders {
  if (keys === 'key' || (model.outsideOrders ?? model.outsideRanks)?.repaired) return outsideOrdersFor(model);
  let orders = repairedOutsideOrders.get(model.mesh);
  if (!orders) {
    orders = outsideOrdersFromTriangleOrders(model.mesh, (outsideRanksWithKeys(model, keys) as OutsideRanks).triangleOrder);
    repairedOutsideOrders.set(model.mesh, orders);
  }
  return orders;
}

/**
 * One repaired outside order's 3T indices (a fresh array), for octosort's resident slots
 * (`outside=slots`): the repair covers all 18 at once, so it is built once per mesh on the
 * caller's thread and each slot gathers its order from the shared rank tables.
 */
export function repairedOutsideOrder(model: OutsideModel, k: number): Uint32Array {
  const ranks = outsideRanksWithKeys(model, 'repaired') as OutsideRanks;
  const T = ranks.triangleCount, ix = model.mesh.indices, out = new Uint32Array(3 * T);
  const order = ranks.triangleOrder.subarray(k * T, (k + 1) * T);
  for (let r = 0; r < T; r++) {
    const t = order[r];
    out[r * 3] = ix[t * 3]; out[r * 3 + 1] = ix[t * 3 + 1]; out[r * 3 + 2] = ix[t * 3 + 2];
  }
  return out;
}
