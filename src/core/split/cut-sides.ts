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
// The price of a choice, in pieces: a triangle with n_e cut points on its edges and n_i inside
// it is triangulated into 1 + n_e + 2 n_i pieces (Euler), so a segment end costs 0 at a
// corner, 1 on an edge and 2 inside, and once per distinct point per triangle (the segments of
// one intersection curve share their ends bit for bit: intersections.ts computes each point
// canonically). Choosing the cheapest cover is a weighted vertex-cover-like problem; a greedy
// pass followed by two passes of moving single pairs to their cheaper side (each move never
// raises the total) gets close: measured on the assembly scene in docs/notes/issue-15.md.

import { LOC_EDGE, LOC_INSIDE, SLOT_HI, SLOT_LO, type CutSet } from './intersections';

/** Side of a pair record that is not cut: the pair already has one triangle in a closed half-space of the other's plane. */
export const NO_SIDE = -1;

const REFINE_PASSES = 2;

/**
 * Per pair record of `cuts` (found on the mesh `positions`/`indices`), the side (0: cuts.tris[2r], 1: cuts.tris[2r + 1]) to cut along
 * the intersection segment, or NO_SIDE when neither needs it (the segment lies on an edge of
 * one of them: that one is in a closed half-space of the other's plane already).
 */
export function chooseCutSides(cuts: CutSet, positions: Float32Array, indices: Uint32Array): Int8Array {
  const sides = new Int8Array(cuts.count).fill(NO_SIDE);
  // Per triangle: cut point key -> how many chosen segments of that triangle use it.
  const uses = new Map<number, Map<string, number>>();
  const pointsOf = (r: number, s: number): Array<{ key: string; weight: number }> => {
    const out: Array<{ key: string; weight: number }> = [];
    for (const slot of [SLOT_LO, SLOT_HI]) {
      const loc = cuts.loc[12 * r + 6 * s + slot];
      if (loc < LOC_EDGE) continue; // a corner of the triangle: no new piece
      const o = 18 * r + 3 * slot;
      out.push({ key: `${cuts.points[o]},${cuts.points[o + 1]},${cuts.points[o + 2]}`, weight: loc < LOC_INSIDE ? 1 : 2 });
    }
    return out;
  };
  const marginal = (r: number, s: number): number => {
    const used = uses.get(cuts.tris[2 * r + s]);
    let cost = 0;
    for (const p of pointsOf(r, s)) if (!used?.get(p.key)) cost += p.weight;
    return cost;
  };
  const change = (r: number, s: number, by: 1 | -1): void => {
    const t = cuts.tris[2 * r + s];
    let used = uses.get(t);
    if (!used) { used = new Map(); uses.set(t, used); }
    for (const p of pointsOf(r, s)) used.set(p.key, (used.get(p.key) ?? 0) + by);
  };
  for (let pass = 0; pass <= REFINE_PASSES; pass++) {
    for (let r = 0; r < cuts.count; r++) {
      if (!needsCut(cuts, r)) continue;
      const was = sides[r];
      if (was !== NO_SIDE) change(r, was, -1);
      const c0 = marginal(r, 0), c1 = marginal(r, 1);
      // Ties: keep the current side (so a refinement pass only moves for a gain), else the
      // smaller triangle (a raster-neutral piece rasterises its whole source: fewer fragments;
      // measured on the assembly it also made fewer pieces than preferring the triangle in
      // more pairs: +3,548 against +3,734 triangles, docs/notes/issue-15.md).
      let s: number;
      if (c0 !== c1) s = c0 < c1 ? 0 : 1;
      else if (was !== NO_SIDE) s = was;
      else s = areaOf(positions, indices, cuts.tris[2 * r]) <= areaOf(positions, indices, cuts.tris[2 * r + 1]) ? 0 : 1;
      sides[r] = s;
      change(r, s, 1);
    }
  }
  return sides;
}

/** Both triangles cross the segment's line through their interiors (else one is already in a closed half-space). */
function needsCut(cuts: CutSet, r: number): boolean {
  return cuts.cut[2 * r] === 1 && cuts.cut[2 * r + 1] === 1;
}

/** Twice the area of triangle t. */
function areaOf(p: Float32Array, ix: Uint32Array, t: number): number {
  const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}
