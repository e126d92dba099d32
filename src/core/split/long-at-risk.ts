// The long-edge split, restricted to where it can matter: a triangle longer than the limit
// is bisected only while some other triangle near it is at risk of being drawn in the wrong
// order by the fixed orders (order-risk.ts). A long triangle with nothing near it, or with
// neighbours that every octant's key already orders right, stays whole: splitting it would
// change nothing in the order, and every new edge vertex moves the rasterised contour by the
// rounding of its own snap (the re-tessellation error the issue measured).
//
// Candidates: a misordered pair is at most r_t + r_u apart (L1 radii about the centroids,
// OrderRisk), so the boxes grown by their radius must overlap: one BVH over the grown boxes,
// one query per long triangle. Bisection is the conforming longest-edge one of long-edges.ts
// (bisectTriangles), so no T-junction is made; rounds are bounded and what is left is counted.

import { buildBvh, queryBox, triangleBoxes, weldByPosition } from './bvh';
import { bisectTriangles } from './long-edges';
import { OrderRisk, type OrderRiskOptions } from './order-risk';

export interface LongAtRiskResult {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  readonly origin: Uint32Array;
  /** With `ref` given: the output's corner reference coordinates (see CornerReference). */
  readonly ref?: Float64Array;
  /** Input triangles subdivided. */
  readonly split: number;
  readonly rounds: number;
  /** Long triangles of the input left whole because nothing near them is at risk. */
  readonly keptWhole: number;
  /** Long triangles still at risk when the round bound stopped the split. */
  readonly remaining: number;
}

/** Longest edge of triangle t. */
function longestEdge(p: Float32Array, ix: Uint32Array, t: number): number {
  let m = 0;
  for (let k = 0; k < 3; k++) {
    const a = ix[t * 3 + k] * 3, b = ix[t * 3 + (k + 1) % 3] * 3;
    const dx = p[a] - p[b], dy = p[a + 1] - p[b + 1], dz = p[a + 2] - p[b + 2];
    m = Math.max(m, dx * dx + dy * dy + dz * dz);
  }
  return Math.sqrt(m);
}

/** How many corner positions triangles t and u share. */
function sharedCorners(canon: Uint32Array, ix: Uint32Array, t: number, u: number): number {
  let n = 0;
  for (let i = 0; i < 3; i++) {
    const a = canon[ix[t * 3 + i]];
    if (a === canon[ix[u * 3]] || a === canon[ix[u * 3 + 1]] || a === canon[ix[u * 3 + 2]]) n++;
  }
  return n;
}

/**
 * Flags triangles longer than `limit` that have a partner at risk (order-risk.ts): edge
 * neighbours are skipped (no split separates them), everything else is tested exactly.
 * Returns the flags and how many long triangles there were.
 */
export function flagLongAtRisk(p: Float32Array, ix: Uint32Array, limit: number, riskOptions: OrderRiskOptions = {}): { flags: Uint8Array; flagged: number; long: number } {
  const n = ix.length / 3;
  const flags = new Uint8Array(n);
  const long: number[] = [];
  for (let t = 0; t < n; t++) if (longestEdge(p, ix, t) > limit) long.push(t);
  if (long.length === 0) return { flags, flagged: 0, long: 0 };
  const risk = new OrderRisk(p, ix, riskOptions);
  const canon = weldByPosition(p);
  const boxes = triangleBoxes(p, ix);
  // Grown by the L1 radius (times the outside orders' reach factor when they are tested), rounded
  // outward (float32 boxes must never shrink the bound).
  const ids: number[] = [];
  for (let t = 0; t < n; t++) {
    const r = risk.radius[t] * risk.reachFactor * (1 + 1e-6);
    if (!(r > 0)) continue;
    ids.push(t);
    for (let k = 0; k < 3; k++) {
      boxes[t * 6 + k] = Math.fround(boxes[t * 6 + k] - r) - Math.abs(boxes[t * 6 + k]) * 1e-7;
      boxes[t * 6 + 3 + k] = Math.fround(boxes[t * 6 + 3 + k] + r) + Math.abs(boxes[t * 6 + 3 + k]) * 1e-7;
    }
  }
  const bvh = buildBvh(boxes, Uint32Array.from(ids));
  let found = new Uint32Array(256);
  const scratch = { stack: new Int32Array(256) };
  let flagged = 0;
  for (const t of long) {
    if (!(risk.radius[t] > 0)) continue;
    let count = queryBox(bvh, boxes, t * 6, found, scratch);
    while (count === found.length) {
      found = new Uint32Array(found.length * 2);
      count = queryBox(bvh, boxes, t * 6, found, scratch);
    }
    for (let i = 0; i < count && !flags[t]; i++) {
      const u = found[i];
      if (u === t || sharedCorners(canon, ix, t, u) >= 2) continue;
      if (!risk.pairAtRisk(t, u)) continue;
      flags[t] = 1;
      flagged++;
    }
  }
  return { flags, flagged, long: long.length };
}

export function splitLongAtRisk(positions: Float32Array, normals: Float32Array, indices: Uint32Array,
  limit: number, maxRounds: number, ref?: Float64Array, riskOptions: OrderRiskOptions = {}): LongAtRiskResult {
  let pos = positions, nrm = normals, idx = indices;
  let origin: Uint32Array = new Uint32Array(indices.length / 3);
  for (let t = 0; t < origin.length; t++) origin[t] = t;
  const splitFlag = new Uint8Array(indices.length / 3);
  let rounds = 0, keptWhole = 0, remaining = 0;
  if (!(limit > 0)) return { positions, normals, indices, origin, split: 0, rounds, keptWhole, remaining, ...(ref ? { ref } : {}) };
  let R = ref;
  for (;;) {
    const f = flagLongAtRisk(pos, idx, limit, riskOptions);
    if (rounds === 0) keptWhole = f.long - f.flagged;
    if (f.flagged === 0) break;
    if (rounds >= maxRounds) { remaining = f.flagged; break; }
    const r = bisectTriangles(pos, nrm, idx, origin, f.flags, splitFlag, R);
    pos = r.positions; nrm = r.normals; idx = r.indices; origin = r.origin; R = r.ref;
    rounds++;
  }
  let split = 0;
  for (let t = 0; t < splitFlag.length; t++) split += splitFlag[t];
  return { positions: pos, normals: nrm, indices: idx, origin, split, rounds, keptWhole, remaining, ...(R ? { ref: R } : {}) };
}
