// Conforming longest-edge refinement (Rivara): no output edge longer than k x the median edge
// length of the input, and no T-junction created.
//
// Each round marks every edge longer than the limit. Rivara's refinement needs the closure "a
// triangle with any marked edge has its longest edge marked"; marking by length gives it for
// free (the longest edge is at least as long as any marked one). Then every triangle is cut by
// the fixed pattern "bisect the longest edge, then each half bisects its remaining marked
// edge", into 2, 3 or 4 pieces.
// Every marked edge is split by every triangle that uses it, at the same midpoint, so the
// result is conforming; longest-edge bisection keeps the angles bounded away from zero, so
// no slivers appear and a few rounds halve the longest edges below the limit. Rounds are
// bounded; what is left over is reported, never looped on.
//
// Edges are identified geometrically: by the canonical (position-welded) ids of their ends,
// so a seam of duplicated vertices (same position, different normals) is split on both sides.
// The midpoint *vertex* is keyed by the actual index pair, so each side of a seam keeps its
// own normal; both midpoints have bit-identical positions ((a + b) / 2 is symmetric in IEEE).

import { weldByPosition } from './bvh';

/** Open-addressing map from an unordered pair of uint32 to a uint32 (no Map, no strings). */
export class PairTable {
  private ka: Uint32Array;
  private kb: Uint32Array;
  private val: Int32Array;
  private mask: number;
  size = 0;

  constructor(expected: number) {
    let cap = 16;
    while (cap < expected * 2) cap *= 2;
    this.ka = new Uint32Array(cap);
    this.kb = new Uint32Array(cap);
    this.val = new Int32Array(cap).fill(-1);
    this.mask = cap - 1;
  }

  private slot(a: number, b: number): number {
    if (a > b) { const t = a; a = b; b = t; }
    let h = (Math.imul(a, 0x9e3779b1) ^ Math.imul(b + 0x7f4a7c15, 0x85ebca77)) >>> 0;
    h = (h ^ (h >>> 16)) & this.mask;
    for (;;) {
      if (this.val[h] < 0 || (this.ka[h] === a && this.kb[h] === b)) return h;
      h = (h + 1) & this.mask;
    }
  }

  get(a: number, b: number): number {
    return this.val[this.slot(a, b)];
  }

  /** The value for (a, b), inserting `next` if absent. */
  getOrAdd(a: number, b: number, next: number): number {
    const h = this.slot(a, b);
    if (this.val[h] >= 0) return this.val[h];
    if (this.size * 2 >= this.mask) { this.rehash(); return this.getOrAdd(a, b, next); }
    this.ka[h] = Math.min(a, b); this.kb[h] = Math.max(a, b); this.val[h] = next;
    this.size++;
    return next;
  }

  private rehash(): void {
    const { ka, kb, val } = this;
    const cap = ka.length * 2;
    this.ka = new Uint32Array(cap); this.kb = new Uint32Array(cap); this.val = new Int32Array(cap).fill(-1);
    this.mask = cap - 1;
    for (let i = 0; i < ka.length; i++) {
      if (val[i] < 0) continue;
      const h = this.slot(ka[i], kb[i]);
      this.ka[h] = ka[i]; this.kb[h] = kb[i]; this.val[h] = val[i];
    }
  }
}

/** k-th smallest of `a` (reorders it). Iterative quickselect, median-of-three pivots. */
export function select(a: Float64Array, k: number): number {
  let lo = 0, hi = a.length - 1;
  while (hi > lo) {
    const mid = (lo + hi) >> 1;
    const x = a[lo], y = a[mid], z = a[hi];
    const pivot = x < y ? (y < z ? y : x < z ? z : x) : (x < z ? x : y < z ? z : y);
    let i = lo, j = hi;
    while (i <= j) {
      while (a[i] < pivot) i++;
      while (a[j] > pivot) j--;
      if (i <= j) { const t = a[i]; a[i] = a[j]; a[j] = t; i++; j--; }
    }
    if (k <= j) hi = j; else if (k >= i) lo = i; else return a[k];
  }
  return a[k];
}

function edgeLength(p: Float32Array, a: number, b: number): number {
  const dx = p[a * 3] - p[b * 3], dy = p[a * 3 + 1] - p[b * 3 + 1], dz = p[a * 3 + 2] - p[b * 3 + 2];
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

/** Median length of the triangles' edges (each side of a shared edge counts), zero-length ones left out. */
export function medianEdgeLength(positions: Float32Array, indices: Uint32Array): number {
  const len = new Float64Array(indices.length);
  let n = 0;
  for (let t = 0; t < indices.length; t += 3) {
    for (let i = 0; i < 3; i++) {
      const l = edgeLength(positions, indices[t + i], indices[t + (i + 1) % 3]);
      if (l > 0) len[n++] = l;
    }
  }
  return n === 0 ? 0 : select(len.subarray(0, n), n >> 1);
}

export interface LongEdgeResult {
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
  /** Edges still longer than the limit when the round bound was reached (0 normally). */
  readonly remaining: number;
  readonly median: number;
  readonly limit: number;
}

/**
 * Splits until no edge is longer than `factor` x the median edge length, or `maxRounds`
 * rounds have run. Returns the input arrays themselves when nothing is long.
 */
export function splitLongEdges(positions: Float32Array, normals: Float32Array, indices: Uint32Array,
  factor: number, maxRounds = 32, ref?: Float64Array): LongEdgeResult {
  const median = medianEdgeLength(positions, indices);
  const limit = factor * median;
  let pos = positions, nrm = normals, idx = indices;
  let origin: Uint32Array = new Uint32Array(indices.length / 3);
  for (let t = 0; t < origin.length; t++) origin[t] = t;
  const splitFlag = new Uint8Array(indices.length / 3);
  let rounds = 0, remaining = 0;
  if (!(limit > 0)) return { positions, normals, indices, origin, split: 0, rounds, remaining, median, limit, ...(ref ? { ref } : {}) };
  let R = ref;
  for (;;) {
    const r = refineOnce(pos, nrm, idx, origin, limit, rounds < maxRounds, splitFlag, R);
    if (r === null) break;
    if (rounds >= maxRounds) { remaining = r.marked; break; }
    pos = r.positions; nrm = r.normals; idx = r.indices; origin = r.origin; R = r.ref;
    rounds++;
  }
  let split = 0;
  for (let t = 0; t < splitFlag.length; t++) split += splitFlag[t];
  return { positions: pos, normals: nrm, indices: idx, origin, split, rounds, remaining, median, limit, ...(R ? { ref: R } : {}) };
}

interface Round {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
  origin: Uint32Array;
  ref?: Float64Array;
  marked: number;
}

/** One round: null when no edge is long; with `apply` false only counts the long edges. */
function refineOnce(pos: Float32Array, nrm: Float32Array, idx: Uint32Array, origin: Uint32Array,
  limit: number, apply: boolean, splitFlag: Uint8Array, ref?: Float64Array): Round | null {
  // Cheap scan first: the common case (a well-shaped mesh) has no long edge at all.
  let any = false;
  for (let i = 0; i < idx.length && !any; i += 3) {
    for (let k = 0; k < 3; k++) if (edgeLength(pos, idx[i + k], idx[i + (k + 1) % 3]) > limit) { any = true; break; }
  }
  if (!any) return null;
  const table = edgeTable(pos, idx);
  const mark = new Uint8Array(table.count);
  let marked = 0;
  for (let e = 0; e < table.count; e++) if (table.len[e] > limit) { mark[e] = 1; marked++; }
  if (!apply) return { positions: pos, normals: nrm, indices: idx, origin, marked, ...(ref ? { ref } : {}) };
  return { ...bisectMarkedEdges(pos, nrm, idx, origin, table, mark, splitFlag, ref), marked };
}

/** Geometric edges of a mesh: triEdge[3t + i] = id of edge i (corner i to i + 1) of triangle t, len[id] its length. */
export interface EdgeTable {
  readonly triEdge: Uint32Array;
  readonly len: Float64Array;
  readonly count: number;
}

export function edgeTable(pos: Float32Array, idx: Uint32Array): EdgeTable {
  // Edges are identified by welded positions, so a seam of duplicated vertices is one edge.
  const canon = weldByPosition(pos);
  const edges = new PairTable(idx.length >> 1);
  const triEdge = new Uint32Array(idx.length);
  for (let i = 0; i < idx.length; i++) {
    const t = i - (i % 3);
    triEdge[i] = edges.getOrAdd(canon[idx[i]], canon[idx[t + ((i % 3) + 1) % 3]], edges.size);
  }
  const len = new Float64Array(edges.size);
  for (let i = 0; i < idx.length; i++) {
    const t = i - (i % 3);
    len[triEdge[i]] = edgeLength(pos, idx[i], idx[t + ((i % 3) + 1) % 3]);
  }
  return { triEdge, len, count: edges.size };
}

/** Longest edge of each triangle, as its local index 0..2 (ties: lowest local index, any choice is conforming). */
function longestEdges(table: EdgeTable, nt: number): Uint8Array {
  const { triEdge, len } = table;
  const longest = new Uint8Array(nt);
  for (let t = 0; t < nt; t++) {
    const l0 = len[triEdge[t * 3]], l1 = len[triEdge[t * 3 + 1]], l2 = len[triEdge[t * 3 + 2]];
    longest[t] = l0 >= l1 && l0 >= l2 ? 0 : l1 >= l2 ? 1 : 2;
  }
  return longest;
}

/**
 * Bisects the flagged triangles at their longest edge, conformingly (Rivara): a neighbour
 * across a marked edge must split too, and a triangle is only split through its own longest
 * edge, so marks spread along longest-edge paths until every triangle with a marked edge has
 * its longest edge marked. The spread is short (paths of increasing length) on any mesh.
 */
export function bisectTriangles(pos: Float32Array, nrm: Float32Array, idx: Uint32Array, origin: Uint32Array,
  flags: Uint8Array, splitFlag: Uint8Array, ref?: Float64Array): Bisected & { marked: number } {
  const nt = idx.length / 3;
  const table = edgeTable(pos, idx);
  const longest = longestEdges(table, nt);
  const { triEdge } = table;
  const mark = new Uint8Array(table.count);
  // Triangles on each edge (2 on a manifold, more where cut pieces meet), for the spread:
  // compressed rows, edgeTri[edgeStart[e] .. edgeStart[e + 1]).
  const edgeStart = new Uint32Array(table.count + 1);
  for (let i = 0; i < idx.length; i++) edgeStart[triEdge[i] + 1]++;
  for (let e = 0; e < table.count; e++) edgeStart[e + 1] += edgeStart[e];
  const fill = edgeStart.slice(0, table.count);
  const edgeTri = new Uint32Array(idx.length);
  for (let i = 0; i < idx.length; i++) edgeTri[fill[triEdge[i]]++] = (i / 3) | 0;
  const queue: number[] = [];
  for (let t = 0; t < nt; t++) if (flags[t]) queue.push(t);
  let marked = 0;
  while (queue.length > 0) {
    const t = queue.pop()!;
    const e = triEdge[t * 3 + longest[t]];
    if (mark[e]) continue;
    mark[e] = 1;
    marked++;
    for (let j = edgeStart[e]; j < edgeStart[e + 1]; j++) {
      const u = edgeTri[j];
      if (u !== t && !mark[triEdge[u * 3 + longest[u]]]) queue.push(u);
    }
  }
  return { ...bisectMarkedEdges(pos, nrm, idx, origin, table, mark, splitFlag, ref), marked };
}

/**
 * What a bisection returns. `ref` (only when the input's was given) holds, per output
 * triangle, its 3 corners' reference coordinates (u, v) in the triangle's SOURCE (6 float64
 * per triangle, see CornerReference in split/index.ts): a midpoint's are the mean of its two
 * ends', which is symmetric in IEEE arithmetic, so every triangle of one source that uses a
 * midpoint gets the same bits for it.
 */
export interface Bisected {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
  origin: Uint32Array;
  ref?: Float64Array;
}

/** Applies edge marks: every triangle whose longest edge is marked splits into 2-4 (see refineOnce's callers). */
function bisectMarkedEdges(pos: Float32Array, nrm: Float32Array, idx: Uint32Array, origin: Uint32Array,
  table: EdgeTable, mark: Uint8Array, splitFlag: Uint8Array, ref?: Float64Array): Bisected {
  const nt = idx.length / 3;
  const { triEdge } = table;
  const longest = longestEdges(table, nt);
  // Midpoint vertices, keyed by the actual index pair.
  const mids = new PairTable(64);
  const vIn = pos.length / 3;
  let outTris = 0, extra = 0;
  for (let t = 0; t < nt; t++) {
    const m = mark[triEdge[t * 3]] + mark[triEdge[t * 3 + 1]] + mark[triEdge[t * 3 + 2]];
    outTris += 1 + m;
    for (let i = 0; i < 3; i++) {
      if (!mark[triEdge[t * 3 + i]]) continue;
      const before = mids.size;
      mids.getOrAdd(idx[t * 3 + i], idx[t * 3 + (i + 1) % 3], vIn + before);
      if (mids.size > before) extra++;
    }
  }
  const P = new Float32Array((vIn + extra) * 3);
  const N = new Float32Array((vIn + extra) * 3);
  P.set(pos); N.set(nrm);
  const I = new Uint32Array(outTris * 3);
  const O = new Uint32Array(outTris);
  const R = ref ? new Float64Array(outTris * 6) : null;
  // Corner reference coordinates of the triangle being split, by vertex: r[0..5] for v0, v1,
  // v2 (in its rotated order), then the midpoints m0 (v0 v1), m1 (v1 v2), m2 (v2 v0) at 6..11.
  const r = new Float64Array(12);
  let w = 0;
  // A piece with two corners at one float32 point is collapsed: its two other edges coincide,
  // so it covers nothing and adds nothing to the surface; emitted, it would use that edge
  // twice more (a closed mesh is no longer closed by position) and, bisected again in a
  // later round, make duplicates (stress:boxes, toGap at 3 rounds). It happens on a sliver of the cut (two corners 1 ulp apart)
  // whose two long edges are both marked: their midpoints round to one point. Leaving the
  // piece out is what the cut does with its own collapsed pieces (split/index.ts, collapsed).
  const samePoint = (a: number, b: number): boolean =>
    P[a * 3] === P[b * 3] && P[a * 3 + 1] === P[b * 3 + 1] && P[a * 3 + 2] === P[b * 3 + 2];
  const emit = (a: number, b: number, c: number, o: number, ra = 0, rb = 0, rc = 0): void => {
    // Only pieces (they hold a midpoint): an unsplit input triangle is kept as it came.
    if ((a >= vIn || b >= vIn || c >= vIn) && (samePoint(a, b) || samePoint(b, c) || samePoint(c, a))) return;
    if (R) {
      R[w * 6] = r[ra * 2]; R[w * 6 + 1] = r[ra * 2 + 1];
      R[w * 6 + 2] = r[rb * 2]; R[w * 6 + 3] = r[rb * 2 + 1];
      R[w * 6 + 4] = r[rc * 2]; R[w * 6 + 5] = r[rc * 2 + 1];
    }
    I[w * 3] = a; I[w * 3 + 1] = b; I[w * 3 + 2] = c; O[w] = o; w++;
  };
  const made = new Uint8Array(extra);
  const mid = (a: number, b: number): number => {
    const v = mids.get(a, b);
    if (made[v - vIn]) return v;
    made[v - vIn] = 1;
    for (let k = 0; k < 3; k++) P[v * 3 + k] = (pos[a * 3 + k] + pos[b * 3 + k]) / 2;
    const nx = nrm[a * 3] + nrm[b * 3], ny = nrm[a * 3 + 1] + nrm[b * 3 + 1], nz = nrm[a * 3 + 2] + nrm[b * 3 + 2];
    const l = Math.hypot(nx, ny, nz);
    // Opposite normals average to zero: keep one end's normal rather than emit NaN.
    const s = l > 0 ? 1 / l : 0;
    N[v * 3] = l > 0 ? nx * s : nrm[a * 3];
    N[v * 3 + 1] = l > 0 ? ny * s : nrm[a * 3 + 1];
    N[v * 3 + 2] = l > 0 ? nz * s : nrm[a * 3 + 2];
    return v;
  };
  for (let t = 0; t < nt; t++) {
    const l = longest[t];
    const v0 = idx[t * 3 + l], v1 = idx[t * 3 + (l + 1) % 3], v2 = idx[t * 3 + (l + 2) % 3];
    const o = origin[t];
    if (ref) {
      for (let k = 0; k < 3; k++) { r[k * 2] = ref[t * 6 + ((l + k) % 3) * 2]; r[k * 2 + 1] = ref[t * 6 + ((l + k) % 3) * 2 + 1]; }
      for (let k = 0; k < 3; k++) {
        const a = k, b = (k + 1) % 3;
        r[6 + k * 2] = (r[a * 2] + r[b * 2]) / 2; r[6 + k * 2 + 1] = (r[a * 2 + 1] + r[b * 2 + 1]) / 2;
      }
    }
    // Corner slots of `r`: 0, 1, 2 = v0, v1, v2; 3, 4, 5 = m0, m1, m2.
    if (!mark[triEdge[t * 3 + l]]) { emit(v0, v1, v2, o, 0, 1, 2); continue; }
    splitFlag[o] = 1;
    const m0 = mid(v0, v1);
    const mark1 = mark[triEdge[t * 3 + (l + 1) % 3]], mark2 = mark[triEdge[t * 3 + (l + 2) % 3]];
    if (mark2) { const m2 = mid(v2, v0); emit(v0, m0, m2, o, 0, 3, 5); emit(m2, m0, v2, o, 5, 3, 2); } else emit(v0, m0, v2, o, 0, 3, 2);
    if (mark1) { const m1 = mid(v1, v2); emit(m0, v1, m1, o, 3, 1, 4); emit(m0, m1, v2, o, 3, 4, 2); } else emit(m0, v1, v2, o, 3, 1, 2);
  }
  // Collapsed pieces left out: the arrays were sized for all of them.
  if (w < outTris) {
    return { positions: P, normals: N, indices: I.slice(0, w * 3), origin: O.slice(0, w), ...(R ? { ref: R.slice(0, w * 6) } : {}) };
  }
  return { positions: P, normals: N, indices: I, origin: O, ...(R ? { ref: R } : {}) };
}
