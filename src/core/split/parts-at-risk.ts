// The cross-part at-risk split: where two different parts of a scene (objects of an assembly)
// lie close, bisect the larger triangle of every pair that the fixed orders can draw in the
// wrong order (order-risk.ts), round after round.
//
// Why parts, and why not the close-layer rule: inside a scene cell every misordered pair left
// after the intersection cut is two triangles of one pass, mostly of two different parts
// (docs/notes/issue-15.md: a small bunny triangle behind a larger sponge triangle whose
// centroid is farther in the octant's key). Their key difference is off by at most the sum of
// their L1 radii, so smaller triangles where parts come close is the one fix the key allows.
// The close-layer stage (close-layers.ts) asks for a facing gap under a quarter of the longest
// edge and splits only the coarser half of the mesh, once; the pairs here are at larger gaps
// (about the triangles' size) and of median-sized triangles, so it leaves nearly all of them
// (measured: prepare=all moves the assembly's inside error from 0.309% to 0.271%).
// Within one part the same test would split every smooth surface (two faces of a convex
// surface are at risk for some camera whenever their keys are close), which the per-object
// preprocessing already handles where it is needed; across parts the risky pairs are where
// the surfaces of two parts approach each other, a small share of the scene.
//
// Which triangle: the larger of the pair (longest edge), and the other too when it is nearly
// as large (REFINE_BOTH), so a pair of equal triangles shrinks in one round. The bisection is
// the conforming longest-edge one (long-edges.ts: no T-junction), and the corner reference
// coordinates are carried through it (a piece is drawn as its source, split/piece-clip.ts).
// Where two parts interpenetrate, the pieces along the intersection curve stay at risk at
// every size (their gap goes to zero): the rounds bound, and the minimum edge, stop it there.

import { buildBvh, overlappingPairs, triangleBoxes, weldByPosition } from './bvh';
import { bisectTriangles } from './long-edges';
import { OCTANT_PAIR_CONES, OrderRisk } from './order-risk';
import { PairSeparability } from './pair-separability';
import { triangleDistance } from './triangle-distance';

export interface PartSplitOptions {
  /** Rounds of flag-and-bisect at most (each about halves a flagged triangle). */
  readonly maxRounds: number;
  /** A triangle whose longest edge is at most this is never split (world units). */
  readonly minEdge: number;
  /** A partner at least this fraction of the larger triangle's longest edge is split with it (default REFINE_BOTH; > 1: never). */
  readonly refineBoth?: number;
  /**
   * Split a pair only when its larger triangle is at least this many times as long as the
   * smaller (default 0: every pair at risk): brings coarse triangles down to the size of the
   * finer part beside them, and leaves pairs of like size to the rounds that follow.
   */
  readonly minRatio?: number;
  /** Leave pairs that touch (a shared corner, or distance 0: they cross or meet at an intersection curve). Default false. */
  readonly skipTouching?: boolean;
}

export interface PartSplitResult {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  /** Output triangle -> input triangle. */
  readonly origin: Uint32Array;
  /** With `ref` given: the output's corner reference coordinates (see CornerReference, split/index.ts). */
  readonly ref?: Float64Array;
  /** Input triangles subdivided. */
  readonly split: number;
  readonly rounds: number;
  /**
   * Cross-part pairs at risk that the first round decided on (before any split; a pair whose
   * triangles were already flagged by another is not tested, so a lower bound of all at risk).
   */
  readonly pairsAtRisk: number;
  /** Triangles still flagged when the round bound stopped the split. */
  readonly remaining: number;
}

/** A partner at least this fraction of the larger triangle's longest edge is split with it. */
const REFINE_BOTH = 0.7;

/** Longest edge of every triangle. */
function longestEdges(p: Float32Array, ix: Uint32Array): Float64Array {
  const n = ix.length / 3;
  const out = new Float64Array(n);
  for (let t = 0; t < n; t++) {
    let m = 0;
    for (let k = 0; k < 3; k++) {
      const a = ix[t * 3 + k] * 3, b = ix[t * 3 + (k + 1) % 3] * 3;
      const dx = p[a] - p[b], dy = p[a + 1] - p[b + 1], dz = p[a + 2] - p[b + 2];
      m = Math.max(m, dx * dx + dy * dy + dz * dz);
    }
    out[t] = Math.sqrt(m);
  }
  return out;
}

/** How many corner positions triangles t and u share (canon: weldByPosition). */
function sharedCorners(canon: Uint32Array, ix: Uint32Array, t: number, u: number): number {
  let n = 0;
  for (let i = 0; i < 3; i++) {
    const a = canon[ix[t * 3 + i]];
    if (a === canon[ix[u * 3]] || a === canon[ix[u * 3 + 1]] || a === canon[ix[u * 3 + 2]]) n++;
  }
  return n;
}

/**
 * One round's flags: for every pair of triangles of different parts within reach (boxes grown
 * by the L1 radius overlap: a misordered pair is never farther apart) that some octant's key
 * can misorder (OrderRisk.pairAtRisk), the larger one, and the smaller when nearly as large,
 * unless at most minEdge long. Edge neighbours are skipped (no split separates them).
 */
export function flagPartsAtRisk(p: Float32Array, ix: Uint32Array, part: Uint32Array, minEdge: number, both = REFINE_BOTH, skipTouching = false, minRatio = 0): { flags: Uint8Array; flagged: number; pairs: number } {
  const n = ix.length / 3;
  const flags = new Uint8Array(n);
  const L = longestEdges(p, ix);
  const risk = new OrderRisk(p, ix);
  // OrderRisk.pairAtRisk's answers, most of them without the clipping (pair-separability.ts
  // answers `separable` bit for bit from boxes and corner-difference statistics): the
  // candidate pairs number about 1.5M per round on the assembly, and this test was most of
  // the build.
  const separability = new PairSeparability(p, ix, OCTANT_PAIR_CONES.map((o) => o.cones[0]), OCTANT_PAIR_CONES.map((o) => o.sign));
  const c = risk.centroids;
  const atRisk = (t: number, u: number): boolean => {
    separability.load(t, u);
    for (let o = 0; o < OCTANT_PAIR_CONES.length; o++) {
      const [sx, sy, sz] = OCTANT_PAIR_CONES[o].sign;
      // As pairAtRisk: order s draws the larger key first; a tie counts as both orders.
      const kt = Math.fround(sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2]);
      const ku = Math.fround(sx * c[u * 3] + sy * c[u * 3 + 1] + sz * c[u * 3 + 2]);
      if (kt >= ku && !separability.forward(o)) return true;
      if (ku >= kt && !separability.reverse(o)) return true;
    }
    return false;
  };
  const canon = weldByPosition(p);
  const boxes = triangleBoxes(p, ix);
  const ids: number[] = [];
  for (let t = 0; t < n; t++) {
    // Grown outward, and rounded outward (a float32 box must never shrink the bound).
    const r = risk.radius[t] * (1 + 1e-6);
    if (!(r > 0)) continue;
    ids.push(t);
    for (let k = 0; k < 3; k++) {
      boxes[t * 6 + k] = Math.fround(boxes[t * 6 + k] - r) - Math.abs(boxes[t * 6 + k]) * 1e-7;
      boxes[t * 6 + 3 + k] = Math.fround(boxes[t * 6 + 3 + k] + r) + Math.abs(boxes[t * 6 + 3 + k]) * 1e-7;
    }
  }
  // Only flat triangles: they draw no fragment, so no order can be wrong.
  if (ids.length === 0) return { flags, flagged: 0, pairs: 0 };
  let flagged = 0, pairs = 0;
  const flag = (t: number): void => {
    if (!flags[t] && L[t] > minEdge) { flags[t] = 1; flagged++; }
  };
  // Every box-overlapping pair once (the BVH self-join). The flags do not depend on the
  // order pairs come in (a pair is skipped only when it could flag nothing new), only the
  // `pairs` count does.
  overlappingPairs(buildBvh(boxes, Uint32Array.from(ids)), (found, count) => {
    for (let i = 0; i < count; i++) {
      // Smaller id first, as the per-triangle queries had it: of two equally long triangles
      // the first is the one flagged, so the flags are those of the order-free rule below.
      const a = found[i * 2], b = found[i * 2 + 1], t = a < b ? a : b, u = a < b ? b : a;
      // Parts that differ, not edge neighbours.
      if (part[u] === part[t]) continue;
      // Both already flagged, or neither can be split: nothing to decide.
      const big = L[t] >= L[u] ? t : u, small = big === t ? u : t;
      if (L[big] < minRatio * L[small]) continue;
      if ((flags[big] || L[big] <= minEdge) && (flags[small] || L[small] < both * L[big] || L[small] <= minEdge)) continue;
      const shared = sharedCorners(canon, ix, t, u);
      if (shared >= 2 || (skipTouching && shared > 0) || !atRisk(t, u)) continue;
      if (skipTouching && !(triangleDistance(p, ix, t, u) > 0)) continue;
      pairs++;
      flag(big);
      if (L[small] >= both * L[big]) flag(small);
    }
  });
  return { flags, flagged, pairs };
}

/**
 * Bisects, round by round, the triangles flagged by flagPartsAtRisk (part: per input triangle
 * its part, e.g. its object) until none is flagged or maxRounds ran; every piece keeps its
 * source's part. Returns the input arrays themselves when nothing was flagged.
 */
export function splitPartsAtRisk(positions: Float32Array, normals: Float32Array, indices: Uint32Array, part: Uint32Array,
  options: PartSplitOptions, ref?: Float64Array): PartSplitResult {
  const n0 = indices.length / 3;
  if (part.length !== n0) throw new RangeError(`parts at risk: ${part.length} parts for ${n0} triangles`);
  if (!(Number.isInteger(options.maxRounds) && options.maxRounds >= 0)) throw new RangeError(`parts at risk: maxRounds=${options.maxRounds} must be an integer >= 0`);
  if (!(options.minEdge >= 0)) throw new RangeError(`parts at risk: minEdge=${options.minEdge} must be >= 0`);
  let pos = positions, nrm = normals, idx = indices, R = ref;
  let origin: Uint32Array = new Uint32Array(n0);
  for (let t = 0; t < n0; t++) origin[t] = t;
  const splitFlag = new Uint8Array(n0);
  let rounds = 0, remaining = 0, pairsAtRisk = 0;
  let parts = part;
  for (;;) {
    const f = flagPartsAtRisk(pos, idx, parts, options.minEdge, options.refineBoth ?? REFINE_BOTH, options.skipTouching ?? false, options.minRatio ?? 0);
    if (rounds === 0) pairsAtRisk = f.pairs;
    if (f.flagged === 0) break;
    if (rounds >= options.maxRounds) { remaining = f.flagged; break; }
    const r = bisectTriangles(pos, nrm, idx, origin, f.flags, splitFlag, R);
    pos = r.positions; nrm = r.normals; idx = r.indices; origin = r.origin; R = r.ref;
    parts = origin.map((t) => part[t]);
    rounds++;
  }
  let split = 0;
  for (let t = 0; t < splitFlag.length; t++) split += splitFlag[t];
  return { positions: pos, normals: nrm, indices: idx, origin, split, rounds, pairsAtRisk, remaining, ...(R ? { ref: R } : {}) };
}
