// The close-layer split: refines triangles that are large compared with their distance to
// another, non-adjacent part of the mesh, because there the fixed orders' centroid key can
// misorder two layers that no ray sees in the wrong order.
//
// Why the size/gap ratio decides: in octant s, a ray meets layer A at pA before layer B at pB,
// so s·pA < s·pB, and the key difference s·(pB - pA) is at least |pB - pA| >= dist(A, B).
// The fixed order compares s·centroid instead, which is off from s·p by at most
// sqrt(3) x (centroid-to-point distance) per triangle. So once both triangles are small
// compared with their gap (size x ~1.7 each below the gap, for the worst ray), no ray can see
// them in the wrong order; a triangle of size L at gap d can, when L exceeds d by some factor.
// Bisection halves the size each round. Neighbours that touch (a shared vertex, the pieces of
// a cut, coplanar overlaps: distance zero) are left out: no split separates them.
//
// Cost control: only triangles whose longest edge exceeds `minEdge` are split (the default is
// the median edge of the mesh: a mesh is refined only where it is coarse AND close to another
// layer), and at most `maxRounds` rounds run.

import { buildBvh, queryBox, triangleBoxes, weldByPosition } from './bvh';
import { bisectTriangles, select } from './long-edges';
import { triangleCentroids } from '../sort/triangle-keys';
import { closest, triangleDistance } from './triangle-distance';
import { OrderRisk } from './order-risk';
import { introducedMisorders } from './close-order-check';
import { faceNormals, len3, longestEdgeLengths, sharesCorner } from './triangle-measures';

export interface CloseLayerOptions {
  /** Split a triangle while its longest edge exceeds this many times its gap to another layer. */
  readonly factor: number;
  /** Never split a triangle whose longest edge is at most this (model units). */
  readonly minEdge: number;
  readonly maxRounds: number;
  /**
   * Only a gap that faces a layer counts: the closest-point direction must make at least this
   * cosine with one of the two face normals. Neighbours on one smooth surface (the ring
   * beyond the adjacent triangles) meet sideways, along the surface, and are no layers.
   */
  readonly minFacing: number;
  /**
   * Flag a close pair only when the fixed orders can draw it wrong for some camera
   * (order-risk.ts). Default false here (the rule alone); prepareMesh turns it on.
   */
  readonly onlyAtRisk?: boolean;
  /** With onlyAtRisk: also count the outside orders' risk (order-risk.ts). Default false. */
  readonly riskOutside?: boolean;
  /**
   * Also split the partner of a flagged pair when it is below `minEdge`, by its own size/gap
   * rule (longest edge over factor x gap). Without it only the coarser layer of a close pair
   * is refined: its pieces' centroids move sideways past the partner's, and a pair the key
   * ordered right unsplit comes out wrong (CloseLayerSettings.partners). Default false.
   */
  readonly splitPartners?: boolean;
  /**
   * What to do with a round's bisection of a triangle when one of its pieces and an unsplit
   * facing layer come out definitely misordered (some fixed order, octant or outside, draws
   * them wrong for every camera it serves) although the key ordered the unsplit pair right
   * (close-order-check.ts): 'reject' leaves the triangle whole (its flag cleared, the round
   * bisected again), 'split' bisects that unsplit layer too (up to 6 passes). Default: neither.
   */
  readonly orderCheck?: CloseOrderCheck;
  /**
   * Refine the close region to the gap: after a round, every piece of a triangle that round
   * bisected (flagged, or split by the conforming spread of a neighbour's bisection) may be
   * flagged in later rounds whatever its size (`minEdge` only decides where a region starts),
   * and partners are split too. Without it the second round sees the first round's halves
   * below the median and stops, leaving both layers of a close pair coarser than factor x the
   * gap; with it the rounds go on until the pieces of both layers are below it (or maxRounds).
   * Default false (CloseLayerSettings.toGap).
   */
  readonly toGap?: boolean;
  /**
   * Stop before a round whose bisection would take the mesh past this many triangles (its
   * flagged triangles counted: each adds at least one piece), and report `exceeded`: the
   * caller's growth budget (CloseLayerSettings.maxGrowth). Default: no limit.
   */
  readonly maxTriangles?: number;
  /**
   * With onlyAtRisk: a second, smaller factor for close pairs at risk in an outside order (a
   * camera outside the box, OctosortOptions.outside): a triangle is also flagged while its longest
   * edge exceeds outsideFactor x its gap to a facing layer that some outside order can draw
   * wrong (order-risk.ts pairAtRiskOutside), whatever riskOutside says. The outside cones are
   * wider than an octant, so the key needs pieces smaller against the gap there:
   * factor / OUTSIDE_CLOSE_SIZE_RATIO (sqrt 3, derived in order-risk.ts) is the size the octant
   * rule's factor stands for. Undefined: no such tier (the default).
   */
  readonly outsideFactor?: number;
}

/** See CloseLayerOptions.orderCheck. */
export type CloseOrderCheck = 'reject' | 'split';

export interface CloseLayerResult {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  /** Output triangle -> input triangle. */
  readonly origin: Uint32Array;
  /** With `ref` given: the output's corner reference coordinates (see CornerReference). */
  readonly ref?: Float64Array;
  /** Input triangles that were subdivided. */
  readonly split: number;
  readonly rounds: number;
  /** Non-adjacent triangle pairs whose gap was measured (over all rounds). */
  readonly pairsMeasured: number;
  /** Pairs close enough to be flagged that every octant's key orders right (left whole, onlyAtRisk). */
  readonly safePairs: number;
  /** Flags cleared (orderCheck 'reject') or added ('split') by the order check, over all rounds. */
  readonly rejected: number;
  /** A round was left out because it would have passed `maxTriangles` (the rounds before it are the result). */
  readonly exceeded: boolean;
}

/**
 * Flags every triangle t with longest edge L > minEdge that has a non-adjacent triangle u at
 * a distance d with 0 < d < L / factor, facing it (see minFacing). Candidates: a query of a
 * BVH over the triangles' boxes with t's box grown by L / factor; only the triangles that may
 * be flagged query, so a mesh that is fine everywhere costs one tree and a scan.
 */
export function flagCloseLayers(p: Float32Array, ix: Uint32Array, factor: number, minEdge: number, minFacing: number,
  onlyAtRisk = false, riskOutside = false, splitPartners = false, region?: Uint8Array, outsideFactor?: number): { flags: Uint8Array; flagged: number; pairsMeasured: number; safePairs: number } {
  if (outsideFactor !== undefined && !(outsideFactor > 0 && outsideFactor <= factor && onlyAtRisk)) {
    throw new RangeError(`close layers: outsideFactor ${outsideFactor} needs the risk test (onlyAtRisk) and 0 < outsideFactor <= factor (${factor})`);
  }
  // The outside tier's reach (L / outsideFactor) is at least the octant rule's (L / factor):
  // candidates are gathered with it, and each pair is then judged against both.
  const reachFactor = outsideFactor ?? factor, tiered = outsideFactor !== undefined;
  const n = ix.length / 3;
  const L = longestEdgeLengths(p, ix);
  const flags = new Uint8Array(n);
  const ids: number[] = [];
  for (let t = 0; t < n; t++) if (L[t] > 0) ids.push(t);
  let flagged = 0, pairsMeasured = 0;
  let anyLarge = false;
  for (let t = 0; t < n && !anyLarge; t++) anyLarge = L[t] > minEdge * (1 + 1e-5) || (region !== undefined && region[t] !== 0 && L[t] > 0);
  let safePairs = 0;
  if (!anyLarge) return { flags, flagged, pairsMeasured, safePairs };
  const normal = faceNormals(p, ix);
  const boxes = triangleBoxes(p, ix);
  const bvh = buildBvh(boxes, Uint32Array.from(ids));
  const canon = weldByPosition(p);
  const query = new Float32Array(6);
  let found = new Uint32Array(256);
  const scratch = { stack: new Int32Array(256) };
  // Centroids and radii (largest centroid-corner distance): |cT - cU| - rT - rU is the
  // cheapest lower bound of the distance, and it rejects the ring of triangles just beyond
  // the adjacent ones on a smooth surface, the bulk of the candidates.
  // (The bound holds for any centre whose radius is measured from it, so float32 centroids do.)
  const risk = onlyAtRisk ? new OrderRisk(p, ix, { outside: riskOutside }) : null;
  const cen = risk ? risk.centroids : triangleCentroids({ positions: p, indices: ix }), rad = new Float64Array(n);
  for (let t = 0; t < n; t++) {
    let r = 0;
    for (let c = 0; c < 3; c++) {
      const v = ix[t * 3 + c] * 3;
      r = Math.max(r, len3(p[v] - cen[t * 3], p[v + 1] - cen[t * 3 + 1], p[v + 2] - cen[t * 3 + 2]));
    }
    rad[t] = r;
  }
  // A zero-area triangle draws no fragment: no order can be wrong against it. role[t]: 0 flat
  // (skipped), 1 a partner only, 2 large enough to be flagged.
  const role = new Uint8Array(n);
  // "Larger than minEdge" beyond float32 rounding: in a mesh of equal triangles (the sponges)
  // every longest edge equals the median up to the last bits, and none is coarser than it.
  const coarse = minEdge * (1 + 1e-5);
  for (let t = 0; t < n; t++) {
    const flat = normal[t * 3] === 0 && normal[t * 3 + 1] === 0 && normal[t * 3 + 2] === 0;
    // In a region being refined to the gap (toGap) every piece may be flagged: the minimum
    // size only decides where a region starts.
    role[t] = flat ? 0 : L[t] > coarse || (region !== undefined && region[t] !== 0) ? 2 : 1;
  }
  // One query per BVH leaf (up to 8 neighbouring triangles): the union of its coarse
  // triangles' grown boxes; each triangle then tests the candidates against its own box. A
  // query per triangle spent most of its time walking the same tree path 8 times.
  const { nodeLeft, nodeStart, nodeSize, order } = bvh;
  const grown = new Float32Array(6);
  for (let node = 0; node < bvh.nodeCount; node++) {
    if (nodeLeft[node] >= 0) continue;
    const s0 = nodeStart[node], s1 = s0 + nodeSize[node];
    let any = false;
    for (let k = 0; k < 3; k++) { query[k] = Infinity; query[3 + k] = -Infinity; }
    for (let i = s0; i < s1; i++) {
      const t = order[i];
      if (role[t] !== 2) continue;
      any = true;
      const margin = L[t] / reachFactor;
      for (let k = 0; k < 3; k++) {
        query[k] = Math.min(query[k], boxes[t * 6 + k] - margin);
        query[3 + k] = Math.max(query[3 + k], boxes[t * 6 + 3 + k] + margin);
      }
    }
    if (!any) continue;
    let count = queryBox(bvh, query, 0, found, scratch);
    while (count === found.length) {
      found = new Uint32Array(found.length * 2);
      count = queryBox(bvh, query, 0, found, scratch);
    }
    for (let li = s0; li < s1; li++) {
      const t = order[li];
      if (role[t] !== 2) continue;
      const margin = L[t] / reachFactor;
      for (let k = 0; k < 3; k++) {
        grown[k] = boxes[t * 6 + k] - margin;
        grown[3 + k] = boxes[t * 6 + 3 + k] + margin;
      }
      flagAgainst(t, L[t] / factor, margin, grown, count);
    }
  }
  // margin: t's octant-rule reach (L / factor); marginO: the outside tier's (L / outsideFactor,
  // = margin without the tier). The same for u (marginU, marginUO).
  function flagAgainst(t: number, margin: number, marginO: number, grown: Float32Array, count: number): void {
    for (let i = 0; i < count; i++) {
      const u = found[i];
      if (boxes[u * 6] > grown[3] || boxes[u * 6 + 3] < grown[0] || boxes[u * 6 + 1] > grown[4] ||
        boxes[u * 6 + 4] < grown[1] || boxes[u * 6 + 2] > grown[5] || boxes[u * 6 + 5] < grown[2]) continue;
      // A pair of two large triangles is decided once, from the smaller id, for both.
      const ru = role[u];
      if (u === t || ru === 0 || (ru === 2 && u < t)) continue;
      const marginU = ru === 2 || splitPartners ? L[u] / factor : 0;
      const marginUO = ru === 2 || splitPartners ? L[u] / reachFactor : 0;
      const reach = marginO > marginUO ? marginO : marginUO;
      // (Math.hypot is several times slower than the plain square root in V8.)
      const dx = cen[t * 3] - cen[u * 3], dy = cen[t * 3 + 1] - cen[u * 3 + 1], dz = cen[t * 3 + 2] - cen[u * 3 + 2];
      const far = reach + rad[t] + rad[u];
      if (dx * dx + dy * dy + dz * dz >= far * far) continue;
      if (boxGapSq(boxes, t, u) >= reach * reach) continue;
      if (sharesCorner(canon, ix, t, u)) continue;
      // Separation along the line of centroids (projection on any axis bounds the distance
      // from below): rejects the ring just beyond the adjacent triangles, side by side on one
      // surface, which the boxes and the centroid radii cannot.
      const along = axisGap(p, ix, t, u, dx, dy, dz);
      if (along >= reach) continue;
      // How far u lies off t's plane and t off u's (a bound when wholly on one side).
      const offT = planeOffset(p, ix, normal, t, u), offTMax = offset.max;
      const offU = planeOffset(p, ix, normal, u, t), offUMax = offset.max;
      // Both in one plane: the gap runs along it, facing neither normal (see minFacing).
      if (offTMax <= COPLANAR * L[t] && offUMax <= COPLANAR * L[u]) continue;
      if (Math.max(offT, offU) >= reach) continue;
      // Facing needs the gap to lean toward a normal: |w·nT| <= offTMax / d (u's corners lie
      // within offTMax of t's plane) and likewise for u, with d >= `along`. Side-by-side
      // neighbours on one smooth surface (nearly coplanar, apart sideways) end here.
      if (Math.max(offTMax, offUMax) < minFacing * along) continue;
      pairsMeasured++;
      const d = triangleDistance(p, ix, t, u);
      if (!(d > 0) || d >= reach) continue;
      const wx = (closest.b[0] - closest.a[0]) / d, wy = (closest.b[1] - closest.a[1]) / d, wz = (closest.b[2] - closest.a[2]) / d;
      const facing = Math.max(
        Math.abs(wx * normal[t * 3] + wy * normal[t * 3 + 1] + wz * normal[t * 3 + 2]),
        Math.abs(wx * normal[u * 3] + wy * normal[u * 3 + 1] + wz * normal[u * 3 + 2]),
      );
      if (facing < minFacing) continue;
      const wantT = d < margin && !flags[t], wantU = d < marginU && !flags[u];
      // Outside tier: closer than L / outsideFactor (which includes L / factor: a pair the
      // octant tier finds safe may still be at risk in an outside order).
      const wantTO = tiered && d < marginO && !flags[t], wantUO = tiered && d < marginUO && !flags[u];
      if (!wantT && !wantU && !wantTO && !wantUO) continue;
      const octantRisk = (wantT || wantU) && (!risk || risk.pairAtRisk(t, u));
      const needOutside = (wantTO && !(wantT && octantRisk)) || (wantUO && !(wantU && octantRisk));
      const outsideRisk = needOutside && risk !== null && risk.pairAtRiskOutside(t, u);
      if (!octantRisk && !outsideRisk) { safePairs++; continue; }
      if (((wantT && octantRisk) || (wantTO && outsideRisk)) && !flags[t]) { flags[t] = 1; flagged++; }
      if (((wantU && octantRisk) || (wantUO && outsideRisk)) && !flags[u]) { flags[u] = 1; flagged++; }
    }
  }
  return { flags, flagged, pairsMeasured, safePairs };
}

/** Below this plane offset (relative to the triangle's size) two triangles count as coplanar. */
const COPLANAR = 1e-6;
const offset = { min: 0, max: 0 };

/**
 * Distances of u's corners from t's plane: returns the smallest when all are on one side (a
 * lower bound on the triangles' distance), else 0; leaves the largest in `offset.max`.
 */
function planeOffset(p: Float32Array, ix: Uint32Array, normal: Float64Array, t: number, u: number): number {
  const nx = normal[t * 3], ny = normal[t * 3 + 1], nz = normal[t * 3 + 2];
  const a = ix[t * 3] * 3;
  let lo = Infinity, hi = -Infinity;
  for (let k = 0; k < 3; k++) {
    const v = ix[u * 3 + k] * 3;
    const h = (p[v] - p[a]) * nx + (p[v + 1] - p[a + 1]) * ny + (p[v + 2] - p[a + 2]) * nz;
    if (h < lo) lo = h;
    if (h > hi) hi = h;
  }
  offset.max = Math.max(Math.abs(lo), Math.abs(hi));
  offset.min = lo > 0 ? lo : hi < 0 ? -hi : 0;
  return offset.min;
}

/**
 * Gap between the projections of t and u on the axis (dx, dy, dz) = cT - cU (not normalised
 * here): max over u's corners minus min over t's... i.e. how far apart the two are along it,
 * 0 when the projections overlap.
 */
function axisGap(p: Float32Array, ix: Uint32Array, t: number, u: number, dx: number, dy: number, dz: number): number {
  const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
  if (!(len > 0)) return 0;
  const ax = dx / len, ay = dy / len, az = dz / len;
  let tMin = Infinity, uMax = -Infinity;
  for (let k = 0; k < 3; k++) {
    const a = ix[t * 3 + k] * 3, b = ix[u * 3 + k] * 3;
    const pt = p[a] * ax + p[a + 1] * ay + p[a + 2] * az;
    const pu = p[b] * ax + p[b + 1] * ay + p[b + 2] * az;
    if (pt < tMin) tMin = pt;
    if (pu > uMax) uMax = pu;
  }
  // The axis points from u to t, so t lies on its high side.
  const gap = tMin - uMax;
  return gap > 0 ? gap : 0;
}

/** Squared distance between the boxes of triangles t and u (0 when they overlap). */
function boxGapSq(b: Float32Array, t: number, u: number): number {
  let s = 0;
  for (let k = 0; k < 3; k++) {
    const g1 = b[t * 6 + k] - b[u * 6 + 3 + k], g2 = b[u * 6 + k] - b[t * 6 + 3 + k];
    const g = g1 > g2 ? g1 : g2;
    if (g > 0) s += g * g;
  }
  return s;
}

export function splitCloseLayers(positions: Float32Array, normals: Float32Array, indices: Uint32Array, options: CloseLayerOptions, ref?: Float64Array): CloseLayerResult {
  let R = ref;
  let pos = positions, nrm = normals, idx = indices;
  let origin: Uint32Array = new Uint32Array(indices.length / 3);
  for (let t = 0; t < origin.length; t++) origin[t] = t;
  const splitFlag = new Uint8Array(indices.length / 3);
  let rounds = 0, pairsMeasured = 0, safePairs = 0, rejected = 0, exceeded = false;
  // toGap: per current triangle, 1 when it is a piece of a triangle an earlier round bisected.
  let region: Uint8Array | undefined = options.toGap ? new Uint8Array(indices.length / 3) : undefined;
  const partners = (options.splitPartners ?? false) || (options.toGap ?? false);
  while (rounds < options.maxRounds) {
    const f = flagCloseLayers(pos, idx, options.factor, options.minEdge, options.minFacing, options.onlyAtRisk ?? false, options.riskOutside ?? false, partners, region, options.outsideFactor);
    pairsMeasured += f.pairsMeasured;
    safePairs += f.safePairs;
    if (f.flagged === 0) break;
    if (options.maxTriangles !== undefined && idx.length / 3 + f.flagged > options.maxTriangles) { exceeded = true; break; }
    const r = options.orderCheck ? checkedBisection(pos, nrm, idx, f.flags, options.minFacing, options.orderCheck, R) : null;
    if (options.orderCheck) rejected += r?.rejected ?? 0;
    const b = options.orderCheck ? r?.bisected : bisectTriangles(pos, nrm, idx, identity(idx.length / 3), f.flags, new Uint8Array(idx.length / 3), R);
    if (!b) break;
    // The bisection ran with round-local parents: compose with the stage's origin.
    const kids = new Uint32Array(idx.length / 3);
    for (let i = 0; i < b.origin.length; i++) kids[b.origin[i]]++;
    for (let t = 0; t < kids.length; t++) if (kids[t] > 1) splitFlag[origin[t]] = 1;
    if (region) {
      const next = new Uint8Array(b.origin.length);
      for (let i = 0; i < next.length; i++) next[i] = region[b.origin[i]] || kids[b.origin[i]] > 1 ? 1 : 0;
      region = next;
    }
    const o2 = new Uint32Array(b.origin.length);
    for (let i = 0; i < o2.length; i++) o2[i] = origin[b.origin[i]];
    pos = b.positions; nrm = b.normals; idx = b.indices; origin = o2; R = b.ref;
    rounds++;
  }
  let split = 0;
  for (let t = 0; t < splitFlag.length; t++) split += splitFlag[t];
  return { positions: pos, normals: nrm, indices: idx, origin, split, rounds, pairsMeasured, safePairs, rejected, exceeded, ...(R ? { ref: R } : {}) };
}

/** Passes of "check, clear the flags behind a misordering split, bisect again" per bisection round at most. */
const MAX_CHECK_PASSES = 6;

/**
 * One round's bisection under `orderCheck`: bisect the flagged triangles, find the split
 * triangles whose pieces leave an unsplit facing layer definitely misordered where the two
 * unsplit triangles were not (close-order-check.ts), and bisect again, until none is left or
 * MAX_CHECK_PASSES. 'split' flags that unsplit layer (one per offending split and pass; the
 * last pass's additions are bisected and kept unchecked). 'reject' clears the offender's flag. A bad triangle split only because a flagged neighbour's bisection spread to
 * it (longest-edge refinement stays conforming) has no flag of its own: then the flags of the
 * triangles around it are cleared, one more vertex ring on every later pass. Flags only ever
 * clear, so this ends; null when every flag was cleared.
 */
function checkedBisection(pos: Float32Array, nrm: Float32Array, idx: Uint32Array, flags0: Uint8Array, minFacing: number, mode: CloseOrderCheck, ref?: Float64Array):
  { bisected: ReturnType<typeof bisectTriangles> | null; rejected: number } {
  const nt = idx.length / 3;
  const flags = flags0.slice();
  const parent = identity(nt);
  const canon = weldByPosition(pos);
  let ring: VertexRing | null = null;
  let rejected = 0;
  for (let pass = 0; ; pass++) {
    let any = false;
    for (let t = 0; t < nt && !any; t++) any = flags[t] !== 0;
    if (!any) return { bisected: null, rejected };
    const b = bisectTriangles(pos, nrm, idx, parent, flags, new Uint8Array(nt), ref);
    const bad = introducedMisorders(pos, idx, b.positions, b.indices, b.origin, minFacing);
    if (bad.length === 0 || pass >= MAX_CHECK_PASSES) return { bisected: b, rejected };
    if (mode === 'split') {
      // Flag the unsplit layer each offending split faces: the two layers' pieces line up again.
      let added = 0;
      for (let i = 1; i < bad.length; i += 2) if (!flags[bad[i]]) { flags[bad[i]] = 1; added++; }
      rejected += added;
      if (added === 0) return { bisected: b, rejected };
      if (pass + 1 >= MAX_CHECK_PASSES) return { bisected: bisectTriangles(pos, nrm, idx, parent, flags, new Uint8Array(nt), ref), rejected };
      continue;
    }
    ring ??= vertexRing(canon, idx);
    let cleared = 0;
    for (let i = 0; i < bad.length; i += 2) {
      const t = bad[i];
      if (flags[t]) { flags[t] = 0; cleared++; rejected++; continue; }
      for (const u of around(ring, idx, canon, t, 1 + pass)) if (flags[u]) { flags[u] = 0; cleared++; rejected++; }
    }
    if (cleared === 0) return { bisected: b, rejected };
  }
}

/** Triangles of each welded vertex (compressed rows). */
interface VertexRing { readonly start: Uint32Array; readonly tris: Uint32Array }

function vertexRing(canon: Uint32Array, idx: Uint32Array): VertexRing {
  const nv = canon.length;
  const start = new Uint32Array(nv + 1);
  for (let i = 0; i < idx.length; i++) start[canon[idx[i]] + 1]++;
  for (let v = 0; v < nv; v++) start[v + 1] += start[v];
  const fill = start.slice(0, nv);
  const tris = new Uint32Array(idx.length);
  for (let i = 0; i < idx.length; i++) tris[fill[canon[idx[i]]]++] = (i / 3) | 0;
  return { start, tris };
}

/** The triangles within `depth` vertex rings of t (t included). */
function around(ring: VertexRing, idx: Uint32Array, canon: Uint32Array, t: number, depth: number): number[] {
  const seen = new Set<number>([t]);
  let front = [t];
  for (let d = 0; d < depth; d++) {
    const next: number[] = [];
    for (const a of front) for (let k = 0; k < 3; k++) {
      const v = canon[idx[a * 3 + k]];
      for (let j = ring.start[v]; j < ring.start[v + 1]; j++) {
        const u = ring.tris[j];
        if (!seen.has(u)) { seen.add(u); next.push(u); }
      }
    }
    front = next;
  }
  return [...seen];
}

function identity(n: number): Uint32Array {
  const o = new Uint32Array(n);
  for (let t = 0; t < n; t++) o[t] = t;
  return o;
}

/**
 * The default minimum size: the median over the triangles of their longest edge, so only the
 * coarser half of a mesh is refined (and only where it lies close to another layer). The
 * median of all edges would be smaller than nearly every triangle's longest edge.
 */
export function defaultCloseMinEdge(positions: Float32Array, indices: Uint32Array): number {
  const L = longestEdgeLengths(positions, indices);
  const nonzero = L.filter((x) => x > 0);
  return nonzero.length ? select(nonzero, nonzero.length >> 1) : 0;
}

