// Which triangle of each crossing pair to cut, when only one of them needs it (the one-sided
// intersection cut, PrepareMeshOptions.cutSides 'one').
//
// Why one side is enough for the order: after triangle A is cut along its intersection
// segment with B (the segment becomes edges of A's triangulation), every piece of A that meets
// B meets it along one of its own edges, so that piece lies in a closed half-space of B's
// plane. Two such triangles have one depth order over all the pixels they share, for every
// camera (the ray crosses B's plane once, and the piece is wholly on one side of it), which is
// all a cell's fixed orders need. B can stay whole. What is lost is conformity: B's neighbours
// and A's do not get each other's cut points (T-junctions), which a raster-neutral drawing
// does not see (each piece is rasterised as its source triangle, split/piece-clip.ts), but a
// re-tessellated drawing would (cracks): so the conforming two-sided cut stays the default.
//
// The rule: cut the LARGER triangle (by area), the smaller stays whole. Measured on the
// assembly scene (docs/notes/issue-15.md), against a greedy choice of the side that makes
// fewer pieces (a segment end costs 1 piece on an edge, 2 inside, once per distinct point per
// triangle): both add the same (+3,558 against +3,548 triangles; the conforming cut +6,996),
// but what is left whole matters for the order: a whole triangle meets its partner's pieces
// along the cut, and the fixed orders' centroid key misorders a large whole triangle there
// more often (misordered pixels in the worst inside view, CPU: 2.44% larger cut, 4.09%
// greedy, 1.85% conforming).

import type { CutSet } from './intersections';

/** Side of a pair record that is not cut: the pair already has one triangle in a closed half-space of the other's plane. */
export const NO_SIDE = -1;

/**
 * Per pair record of `cuts` (found on the mesh `positions`/`indices`), the side (0:
 * cuts.tris[2r], 1: cuts.tris[2r + 1]) to cut along the intersection segment: the larger
 * triangle (ties: side 0); NO_SIDE when neither needs it (the segment lies on an edge of one
 * of them: that one is in a closed half-space of the other's plane already).
 */
export function chooseCutSides(cuts: CutSet, positions: Float32Array, indices: Uint32Array): Int8Array {
  const sides = new Int8Array(cuts.count).fill(NO_SIDE);
  for (let r = 0; r < cuts.count; r++) {
    if (!(cuts.cut[2 * r] === 1 && cuts.cut[2 * r + 1] === 1)) continue;
    sides[r] = areaOf(positions, indices, cuts.tris[2 * r]) >= areaOf(positions, indices, cuts.tris[2 * r + 1]) ? 0 : 1;
  }
  return sides;
}

/** Twice the area of triangle t. */
function areaOf(p: Float32Array, ix: Uint32Array, t: number): number {
  const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}
