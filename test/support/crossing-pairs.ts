// Pairs of triangles that still CROSS after a cut: they meet in a segment longer than
// `tolerance` and each has corners on both sides of the other's plane, deeper than `tolerance`. Such a pair has no single depth
// order over the pixels it shares (the order swaps along the intersection line), so no fixed
// order can draw it right; a pair where one triangle lies in a closed half-space of the
// other's plane (touching along its own edge, or apart) has one order for every camera.
//
// Why a tolerance: the cut points are rounded to float32, so a piece whose edge lies exactly
// on its partner's plane in float64 has its corners a few ulps off it, on either side, and the
// exact predicates see a crossing of that depth (along the whole edge); and where a cut point
// is a corner of one triangle's pieces but not a vertex of the other (the one-sided cut), the
// rounded corner can sit a few ulps past the other's edge: a crossing segment of that length.
// The uncut scene's crossings are orders of magnitude longer and deeper (a tolerance of 1e-6
// of the scene's size separates them).
import { findIntersections } from '../../src/core/split/intersections';

export interface CrossingPairs {
  /** Pairs the exact test reports meeting in a segment through both interiors. */
  readonly touching: number;
  /** Of those, pairs meeting in a segment longer than the tolerance, each through the other's plane deeper than it. */
  readonly crossing: number;
  /** The largest min(segment length, depth, depth) among the crossing pairs, 0 when none. */
  readonly deepest: number;
}

/** Crossing pairs of a triangle mesh (see the file comment); tolerance in the positions' units. */
export function crossingPairs(positions: Float32Array, indices: Uint32Array, tolerance: number): CrossingPairs {
  const { cuts } = findIntersections(positions, indices);
  let touching = 0, crossing = 0, deepest = 0;
  for (let r = 0; r < cuts.count; r++) {
    if (!(cuts.cut[2 * r] && cuts.cut[2 * r + 1])) continue;
    touching++;
    const a = cuts.tris[2 * r], b = cuts.tris[2 * r + 1];
    const o = 18 * r; // slots LO (0) and HI (1) of the record's points: the intersection segment
    const length = Math.hypot(cuts.points[o + 3] - cuts.points[o], cuts.points[o + 4] - cuts.points[o + 1], cuts.points[o + 5] - cuts.points[o + 2]);
    const depth = Math.min(length, penetration(positions, indices, a, b), penetration(positions, indices, b, a));
    if (depth > tolerance) { crossing++; deepest = Math.max(deepest, depth); }
  }
  return { touching, crossing, deepest };
}

/** How deep triangle t reaches through the plane of triangle p on its shallower side (float64). */
function penetration(P: Float32Array, ix: Uint32Array, t: number, p: number): number {
  const a = ix[p * 3] * 3, b = ix[p * 3 + 1] * 3, c = ix[p * 3 + 2] * 3;
  const ux = P[b] - P[a], uy = P[b + 1] - P[a + 1], uz = P[b + 2] - P[a + 2];
  const vx = P[c] - P[a], vy = P[c + 1] - P[a + 1], vz = P[c + 2] - P[a + 2];
  let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const l = Math.hypot(nx, ny, nz);
  nx /= l; ny /= l; nz /= l;
  let above = 0, below = 0;
  for (let k = 0; k < 3; k++) {
    const v = ix[t * 3 + k] * 3;
    const d = (P[v] - P[a]) * nx + (P[v + 1] - P[a + 1]) * ny + (P[v + 2] - P[a + 2]) * nz;
    above = Math.max(above, d);
    below = Math.max(below, -d);
  }
  return Math.min(above, below);
}
