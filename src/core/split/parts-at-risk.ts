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

import { buildBvh, overlappingPairs, triangleBoxes, weldByPosition, type Bvh } from './bvh';
import { bisectTriangles } from './long-edges';
import { OCTANT_PAIR_CONES, OrderRisk } from './order-risk';
import { PairSeparability } from './pair-separability';
import { triangleDistance } from './triangle-distance';
import { longestEdgeLengths } from './triangle-measures';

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
  /**
   * Test every pair again in every round instead of only the pairs with a piece that the
   * previous round changed (default false). The flags, and so the output, are the same either
   * way (see `changedTriangles`); this is the reference path the tests compare with.
   */
  readonly retestAll?: boolean;
  /**
   * Whether a last flagging pass counts `remaining` after the round bound (default true). It is
   * a whole pass of risk tests (about a third of the split's time on the assembly) for a figure
   * only reports read: the scene build turns it off (remaining is then 0).
   */
  readonly countRemaining?: boolean;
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
  /** Triangles still flagged when the round bound stopped the split (0 with countRemaining false). */
  readonly remaining: number;
}

/** A partner at least this fraction of the larger triangle's longest edge is split with it. */
const REFINE_BOTH = 0.7;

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
 * With `changed` (per triangle, 1: changed by the previous round, see changedTriangles) only
 * the pairs with at least one changed triangle are tested; the others could flag nothing.
 */
export function flagPartsAtRisk(p: Float32Array, ix: Uint32Array, part: Uint32Array, minEdge: number, both = REFINE_BOTH, skipTouching = false, minRatio = 0,
  changed?: Uint8Array): { flags: Uint8Array; flagged: number; pairs: number } {
  const n = ix.length / 3;
  const flags = new Uint8Array(n);
  const L = longestEdgeLengths(p, ix);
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
  // The flags do not depend on the order pairs come in (a pair is skipped only when it could
  // flag nothing new), only the `pairs` count does.
  const decide = (a: number, b: number): void => {
    // Smaller id first, as the per-triangle queries had it: of two equally long triangles
    // the first is the one flagged, so the flags are those of the order-free rule below.
    const t = a < b ? a : b, u = a < b ? b : a;
    // Parts that differ, not edge neighbours.
    if (part[u] === part[t]) return;
    // Both already flagged, or neither can be split: nothing to decide.
    const big = L[t] >= L[u] ? t : u, small = big === t ? u : t;
    if (L[big] < minRatio * L[small]) return;
    if ((flags[big] || L[big] <= minEdge) && (flags[small] || L[small] < both * L[big] || L[small] <= minEdge)) return;
    const shared = sharedCorners(canon, ix, t, u);
    if (shared >= 2 || (skipTouching && shared > 0) || !atRisk(t, u)) return;
    if (skipTouching && !(triangleDistance(p, ix, t, u) > 0)) return;
    pairs++;
    flag(big);
    if (L[small] >= both * L[big]) flag(small);
  };
  const bvh = buildBvh(boxes, Uint32Array.from(ids));
  // Node pairs that cannot hold a pair to decide are pruned (exact: each test below is one
  // `decide` would make on every triangle pair under them): both nodes of one and the same
  // part; every triangle of both at most minEdge long (none can be flagged); with `changed`,
  // no changed triangle in either.
  const { nodePart, nodeLong, nodeChanged } = nodeSummaries(bvh, part, L, changed);
  const descend = (a: number, b: number): boolean => {
    if (nodePart[a] >= 0 && nodePart[a] === nodePart[b]) return false;
    if (nodeLong[a] <= minEdge && nodeLong[b] <= minEdge) return false;
    return !nodeChanged || nodeChanged[a] + nodeChanged[b] > 0;
  };
  overlappingPairs(bvh, (found, count) => {
    for (let i = 0; i < count; i++) {
      const t = found[i * 2], u = found[i * 2 + 1];
      if (!changed || changed[t] || changed[u]) decide(t, u);
    }
  }, descend);
  return { flags, flagged, pairs };
}

/**
 * Per BVH node: its triangles' part if they all have one (else -1), their longest edge's
 * maximum, and with `changed` whether any of them changed (1) or not (0). Children are at
 * nodeLeft and nodeLeft + 1 with higher indices than their parent (buildBvh), so one pass from
 * the last node up fills every parent after its children.
 */
function nodeSummaries(bvh: Bvh, part: Uint32Array, L: Float64Array, changed?: Uint8Array): { nodePart: Int32Array; nodeLong: Float64Array; nodeChanged?: Uint8Array } {
  const { nodeCount, nodeLeft, nodeStart, nodeSize, order } = bvh;
  const nodePart = new Int32Array(nodeCount), nodeLong = new Float64Array(nodeCount);
  const nodeChanged = changed ? new Uint8Array(nodeCount) : undefined;
  for (let k = nodeCount - 1; k >= 0; k--) {
    const l = nodeLeft[k];
    if (l >= 0) {
      nodePart[k] = nodePart[l] === nodePart[l + 1] ? nodePart[l] : -1;
      nodeLong[k] = Math.max(nodeLong[l], nodeLong[l + 1]);
      if (nodeChanged) nodeChanged[k] = nodeChanged[l] | nodeChanged[l + 1];
      continue;
    }
    const s0 = nodeStart[k], s1 = s0 + nodeSize[k];
    let p = s1 > s0 ? part[order[s0]] : -1, m = 0, c = 0;
    for (let i = s0; i < s1; i++) {
      const t = order[i];
      if (part[t] !== p) p = -1;
      m = Math.max(m, L[t]);
      if (changed) c |= changed[t];
    }
    nodePart[k] = p; nodeLong[k] = m;
    if (nodeChanged) nodeChanged[k] = c;
  }
  return { nodePart, nodeLong, nodeChanged };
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
  // Per triangle of the current mesh, 1 where the last bisection changed it (undefined: the
  // first round, or retestAll: every pair tested).
  let changed: Uint8Array | undefined;
  for (;;) {
    if (rounds >= options.maxRounds && options.countRemaining === false) break;
    const f = flagPartsAtRisk(pos, idx, parts, options.minEdge, options.refineBoth ?? REFINE_BOTH, options.skipTouching ?? false, options.minRatio ?? 0, changed);
    if (rounds === 0) pairsAtRisk = f.pairs;
    if (f.flagged === 0) break;
    if (rounds >= options.maxRounds) { remaining = f.flagged; break; }
    const r = bisectTriangles(pos, nrm, idx, origin, f.flags, splitFlag, R);
    if (!options.retestAll) changed = changedTriangles(idx, pos.length / 3, r.indices);
    pos = r.positions; nrm = r.normals; idx = r.indices; origin = r.origin; R = r.ref;
    parts = origin.map((t) => part[t]);
    rounds++;
  }
  let split = 0;
  for (let t = 0; t < splitFlag.length; t++) split += splitFlag[t];
  return { positions: pos, normals: nrm, indices: idx, origin, split, rounds, pairsAtRisk, remaining, ...(R ? { ref: R } : {}) };
}

/**
 * Per triangle of a bisection's output (`after`, from `before` with `vertices` vertices), 1
 * unless it is a triangle of `before` with the very same corners in the same order.
 *
 * Why the pairs of two unchanged triangles need no new test: a pair's flags are a function of
 * its two triangles alone (their corners in order: keys, L1 radii, longest edges, the exact
 * `separable` answers of PairSeparability, whose slack only picks the path, shared corners by
 * position), of their parts (inherited) and of the options; boxes that overlapped still do.
 * Every flagged triangle is bisected (its longest edge is marked), so if the pair had flagged
 * either one in the round before, that one would have changed. It flagged neither then, so it
 * flags neither now, and the round's flags (the union over pairs, order-free) are those of
 * the pairs with a changed triangle. Same order matters: bisectMarkedEdges re-emits an
 * unsplit triangle rotated to start at its longest edge, and a rotated triangle's float
 * centroid ((a + b + c) / 3) may round differently, so a rotated one counts as changed (most
 * unsplit triangles in the first round, none after: the rotation is idempotent).
 *
 * The output lists the pieces in the order of their inputs, 1 triangle for an unsplit input
 * and 2-4 for a split one, each with a midpoint (index >= vertices); so the outputs without
 * a midpoint are the unsplit inputs, in order, and a walk pairs them up. (A split input with
 * the same 3 corners as an unsplit one cannot exist: the same corners are the same edges and
 * the same marks.)
 */
export function changedTriangles(before: Uint32Array, vertices: number, after: Uint32Array): Uint8Array {
  const n = after.length / 3, nb = before.length / 3;
  const changed = new Uint8Array(n);
  let t = 0;
  for (let j = 0; j < n; j++) {
    const a = after[j * 3], b = after[j * 3 + 1], c = after[j * 3 + 2];
    if (a >= vertices || b >= vertices || c >= vertices) { changed[j] = 1; continue; }
    // The next input that is a rotation of (a, b, c).
    for (; t < nb; t++) {
      const x = before[t * 3], y = before[t * 3 + 1], z = before[t * 3 + 2];
      if ((x === a && y === b && z === c) || (x === b && y === c && z === a) || (x === c && y === a && z === b)) break;
    }
    if (t === nb) throw new Error(`parts at risk: output triangle ${j} without a midpoint matches no input triangle (bisection order changed?)`);
    changed[j] = before[t * 3] === a && before[t * 3 + 1] === b ? 0 : 1;
    t++;
  }
  return changed;
}
