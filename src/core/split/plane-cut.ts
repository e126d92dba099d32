// Conforming cuts of a triangle set along an axis-aligned plane x_axis = k: the scene
// partition's cutting step (core/scene-tree). Every triangle that has corners strictly on
// both sides is replaced by pieces that each lie on one side (closed), and the pieces of
// neighbouring triangles share their cut points, so the cut adds no crack and no T-junction.
//
// Exactness. k is a float32, and a cut point gets coordinate `axis` set to k itself, so every
// piece's corners satisfy x_axis <= k or x_axis >= k exactly in the float32 positions the GPU
// draws (the other two coordinates are rounded once). The point on an edge is computed from
// its two ends in a canonical order (lower canonical id first, the ids of weldByPosition), so
// the two triangles on either side of an edge, and a seam twin of the edge (same positions,
// other normals), compute it with the same float operations: same bits, shared point.
//
// Sources. Each triangle carries its source (a triangle of the unsplit input) and its corners'
// reference coordinates in that source (6 float64, as PreparedMesh.reference), so the cut mesh
// can be drawn raster-neutrally (split/piece-clip.ts: each piece as its source triangle with
// the piece's fragment test). A cut point's coordinates are made once per (geometric point,
// source) from its edge's canonical ends and parameter, and reused by every piece of that
// source that has the point (the other side of an edge, a conforming fix-up), so the pieces of
// a source share their corners bit for bit, as the piece test needs.
//
// Attributes. Each vertex carries `attributeCount` floats (a model-space position and a
// normal, say) interpolated with the same parameter along the edge, and one integer tag (the
// object it belongs to) that a cut point inherits from its edge (both ends share it: an edge
// never joins two objects).
//
// The same geometric-id and pair-table machinery as the long-edge split (long-edges.ts);
// unlike the intersection split, a plane cut needs no triangulation: a triangle crossing a
// plane falls into one triangle and one quadrilateral (or two triangles through a corner).

import { PairTable } from './long-edges';

/** Growable vertex and triangle store the cuts append to (typed arrays, doubled on demand). */
export class CutGeometry {
  positions: Float32Array;
  attributes: Float32Array;
  tags: Uint32Array;
  /** Geometric id: equal for vertices with bit-identical positions that the cuts must treat as one point. */
  canon: Uint32Array;
  indices: Uint32Array;
  /** Per triangle: its source triangle (in the unsplit input). */
  source: Uint32Array;
  /** Per triangle: its corners' (u, v) in its source, 6 float64 (see the file comment). */
  reference: Float64Array;
  vertexCount: number;
  triangleCount: number;
  /** (geometric id, source) -> index into `pointUV` of the point's coordinates in that source. */
  private readonly pointRef = new Map<number, number>();
  private readonly pointUV: number[] = [];

  constructor(
    readonly attributeCount: number,
    positions: Float32Array,
    attributes: Float32Array,
    tags: Uint32Array,
    canon: Uint32Array,
    indices: Uint32Array,
    /** Default: each triangle its own source, corners (0,0), (1,0), (0,1). */
    source?: Uint32Array,
    reference?: Float64Array,
    /** Source triangles (for the keys of the per-source coordinates). Default: the triangles given. */
    readonly sourceCount: number = indices.length / 3,
  ) {
    this.vertexCount = positions.length / 3;
    this.triangleCount = indices.length / 3;
    if (attributes.length !== this.vertexCount * attributeCount || tags.length !== this.vertexCount || canon.length !== this.vertexCount) {
      throw new RangeError(`cut geometry: ${this.vertexCount} vertices but ${attributes.length / attributeCount} attribute rows, ${tags.length} tags, ${canon.length} ids`);
    }
    const nt = this.triangleCount;
    if ((source && source.length !== nt) || (reference && reference.length !== nt * 6)) {
      throw new RangeError(`cut geometry: ${nt} triangles but ${source?.length} sources, ${(reference?.length ?? 0) / 6} reference triples`);
    }
    this.positions = positions;
    this.attributes = attributes;
    this.tags = tags;
    this.canon = canon;
    this.indices = indices;
    this.source = source ? Uint32Array.from(source) : Uint32Array.from({ length: nt }, (_, t) => t);
    if (reference) this.reference = Float64Array.from(reference);
    else {
      this.reference = new Float64Array(nt * 6);
      for (let t = 0; t < nt; t++) { this.reference[t * 6 + 2] = 1; this.reference[t * 6 + 5] = 1; }
    }
  }

  addVertex(): number {
    const v = this.vertexCount++;
    if (v * 3 + 3 > this.positions.length) {
      const n = Math.max(16, v * 2);
      this.positions = grow(this.positions, n * 3);
      this.attributes = grow(this.attributes, n * this.attributeCount);
      this.tags = grow(this.tags, n);
      this.canon = grow(this.canon, n);
    }
    return v;
  }

  /**
   * A piece (a, b, c) of triangle `of`: same source; each corner's reference coordinates are
   * `of`'s where it is one of `of`'s corners, else the point's recorded ones (pointUV).
   */
  addTriangle(a: number, b: number, c: number, of: number): number {
    const t = this.triangleCount++;
    if (t * 3 + 3 > this.indices.length) {
      this.indices = grow(this.indices, Math.max(48, t * 6));
      this.source = grow(this.source, Math.max(16, t * 2));
      this.reference = grow(this.reference, Math.max(96, t * 12));
    }
    this.indices[t * 3] = a;
    this.indices[t * 3 + 1] = b;
    this.indices[t * 3 + 2] = c;
    const s = this.source[of];
    this.source[t] = s;
    const R = this.reference;
    [a, b, c].forEach((v, k) => {
      const o = t * 6 + k * 2;
      for (let i = 0; i < 3; i++) {
        if (this.indices[of * 3 + i] === v) { R[o] = R[of * 6 + i * 2]; R[o + 1] = R[of * 6 + i * 2 + 1]; return; }
      }
      const at = this.pointRef.get(this.canon[v] * this.sourceCount + s);
      if (at === undefined) throw new Error(`cut geometry: vertex ${v} of a piece of triangle ${of} has no reference coordinates`);
      R[o] = this.pointUV[at]; R[o + 1] = this.pointUV[at + 1];
    });
    return t;
  }

  /** Reference coordinates (u, v) of geometric point `canon` in the source of triangle t, if recorded. */
  pointIn(t: number, canon: number): [number, number] | null {
    const at = this.pointRef.get(canon * this.sourceCount + this.source[t]);
    return at === undefined ? null : [this.pointUV[at], this.pointUV[at + 1]];
  }

  /** Records point `canon`'s (u, v) in the source of triangle t (the first record stands). */
  recordPoint(t: number, canon: number, u: number, v: number): void {
    const key = canon * this.sourceCount + this.source[t];
    if (this.pointRef.has(key)) return;
    this.pointRef.set(key, this.pointUV.length);
    this.pointUV.push(u, v);
  }

  /** Reference coordinates of corner k of triangle t. */
  cornerUV(t: number, k: number): [number, number] {
    return [this.reference[t * 6 + k * 2], this.reference[t * 6 + k * 2 + 1]];
  }
}

function grow<T extends Float32Array | Uint32Array | Float64Array>(a: T, size: number): T {
  const b = new (a.constructor as { new (n: number): T })(size);
  b.set(a);
  return b;
}

/** Which side of the plane triangle t lies on: -1 (all corners <= k), 1 (all >= k), 0 (it crosses). */
export function triangleSide(g: CutGeometry, t: number, axis: number, k: number): -1 | 0 | 1 {
  let lo = false, hi = false;
  for (let i = 0; i < 3; i++) {
    const x = g.positions[g.indices[t * 3 + i] * 3 + axis];
    if (x < k) lo = true;
    else if (x > k) hi = true;
  }
  // A triangle in the plane itself (all corners = k) goes to the low side.
  return lo && hi ? 0 : hi ? 1 : -1;
}

export interface PlaneCutResult {
  /** Triangle ids (in g) on the low side, the high side. */
  readonly low: Uint32Array;
  readonly high: Uint32Array;
  /** Input triangles that were cut. */
  readonly cut: number;
  /** Pieces dropped because two corners came out as one point (zero area). */
  readonly collapsed: number;
}

/**
 * Splits the triangles `ids` of g by the plane x_axis = k (k must be a float32): those on one
 * side go to that side's list as they are, those crossing it are replaced by their pieces
 * (appended to g; the crossing triangle's own id is dropped from both lists).
 */
export function cutByPlane(g: CutGeometry, ids: ArrayLike<number>, axis: number, k: number, roots?: CutRoots): PlaneCutResult {
  if (Math.fround(k) !== k) throw new RangeError(`plane cut: k = ${k} is not a float32`);
  const low: number[] = [], high: number[] = [];
  // Per plane: an edge crossing this plane is present only in triangles crossing it, all in
  // this call, so the tables need not outlive it (and must not: a later plane would find a
  // point of this one under the same edge).
  const byVertices = new PairTable(64);
  const byPoint = new PairTable(64);
  let cut = 0, collapsed = 0;
  const s = [0, 0, 0], v = [0, 0, 0];
  let t = 0;
  const emit = (a: number, b: number, c: number, side: number): void => {
    if (samePoint(g, a, b) || samePoint(g, b, c) || samePoint(g, a, c)) { collapsed++; return; }
    (side < 0 ? low : high).push(g.addTriangle(a, b, c, t));
  };
  // Cut point m on the edge from corner i to corner j of t: its coordinates in t's source.
  const at = (i: number, j: number): number => {
    const m = cutPoint(g, byVertices, byPoint, v[i], v[j], axis, k, roots);
    edgePointUV(g, t, i, j, m, axis, k);
    return m;
  };
  for (let n = 0; n < ids.length; n++) {
    t = ids[n];
    const side = triangleSide(g, t, axis, k);
    if (side !== 0) { (side < 0 ? low : high).push(t); continue; }
    cut++;
    for (let i = 0; i < 3; i++) {
      v[i] = g.indices[t * 3 + i];
      const x = g.positions[v[i] * 3 + axis];
      s[i] = x < k ? -1 : x > k ? 1 : 0;
    }
    const zero = s.indexOf(0);
    if (zero >= 0) {
      // One corner on the plane, the other two on opposite sides: cut the opposite edge.
      const z = v[zero], p = v[(zero + 1) % 3], q = v[(zero + 2) % 3];
      const m = at((zero + 1) % 3, (zero + 2) % 3);
      emit(z, p, m, s[(zero + 1) % 3]);
      emit(z, m, q, s[(zero + 2) % 3]);
      continue;
    }
    // The lone corner (its side differs from the other two) first, orientation kept.
    const lone = s[0] === s[1] ? 2 : s[0] === s[2] ? 1 : 0;
    const a = v[lone], b = v[(lone + 1) % 3], c = v[(lone + 2) % 3];
    const mab = at(lone, (lone + 1) % 3);
    const mca = at((lone + 2) % 3, lone);
    emit(a, mab, mca, s[lone]);
    // The quadrilateral mab b c mca, by its shorter diagonal (better shaped pieces).
    const other = s[(lone + 1) % 3];
    if (distanceSq(g, mab, c) <= distanceSq(g, b, mca)) {
      emit(mab, b, c, other);
      emit(mab, c, mca, other);
    } else {
      emit(mab, b, mca, other);
      emit(b, c, mca, other);
    }
  }
  return { low: Uint32Array.from(low), high: Uint32Array.from(high), cut, collapsed };
}

/**
 * The vertex where edge (a, b) crosses the plane: one per vertex pair (a seam's two sides
 * each get their own, with their own attributes), one geometric id per canonical pair.
 */
function cutPoint(g: CutGeometry, byVertices: PairTable, byPoint: PairTable, a: number, b: number, axis: number, k: number, roots?: CutRoots): number {
  const known = byVertices.get(a, b);
  if (known >= 0) return known;
  // Canonical order: from the lower geometric id (ties cannot happen: the ends are on opposite sides).
  let lo = a, hi = b;
  if (g.canon[b] < g.canon[a]) { lo = b; hi = a; }
  const m = g.addVertex();
  byVertices.getOrAdd(a, b, m);
  const P = g.positions;
  const t = (k - P[lo * 3 + axis]) / (P[hi * 3 + axis] - P[lo * 3 + axis]);
  for (let i = 0; i < 3; i++) P[m * 3 + i] = i === axis ? k : P[lo * 3 + i] + t * (P[hi * 3 + i] - P[lo * 3 + i]);
  const A = g.attributes, n = g.attributeCount;
  for (let i = 0; i < n; i++) A[m * n + i] = A[lo * n + i] + t * (A[hi * n + i] - A[lo * n + i]);
  g.tags[m] = g.tags[lo];
  g.canon[m] = byPoint.getOrAdd(g.canon[lo], g.canon[hi], m);
  if (roots && g.canon[m] === m) roots.record(g.canon[lo], g.canon[hi], m, t);
  return m;
}

/**
 * Records the reference coordinates (in t's source) of cut point m on t's edge from corner i to
 * corner j: from the edge's canonical end (lower geometric id) with the parameter cutPoint
 * uses, so the other triangle of that source on the edge gets the same bits. A point that
 * came out at an end's float32 position gets that end's coordinates exactly: the piece that
 * collapses there (dropped) then has no area in the source either.
 */
function edgePointUV(g: CutGeometry, t: number, i: number, j: number, m: number, axis: number, k: number): void {
  if (g.pointIn(t, g.canon[m])) return;
  let a = i, b = j;
  const ix = g.indices;
  if (g.canon[ix[t * 3 + j]] < g.canon[ix[t * 3 + i]]) { a = j; b = i; }
  const lo = ix[t * 3 + a], hi = ix[t * 3 + b];
  const [ua, va] = g.cornerUV(t, a), [ub, vb] = g.cornerUV(t, b);
  if (samePoint(g, m, lo)) { g.recordPoint(t, g.canon[m], ua, va); return; }
  if (samePoint(g, m, hi)) { g.recordPoint(t, g.canon[m], ub, vb); return; }
  const P = g.positions;
  const s = (k - P[lo * 3 + axis]) / (P[hi * 3 + axis] - P[lo * 3 + axis]);
  g.recordPoint(t, g.canon[m], ua + s * (ub - ua), va + s * (vb - va));
}

function samePoint(g: CutGeometry, a: number, b: number): boolean {
  if (a === b) return true;
  const P = g.positions;
  return P[a * 3] === P[b * 3] && P[a * 3 + 1] === P[b * 3 + 1] && P[a * 3 + 2] === P[b * 3 + 2];
}

function distanceSq(g: CutGeometry, a: number, b: number): number {
  const P = g.positions;
  const dx = P[a * 3] - P[b * 3], dy = P[a * 3 + 1] - P[b * 3 + 1], dz = P[a * 3 + 2] - P[b * 3 + 2];
  return dx * dx + dy * dy + dz * dz;
}

/**
 * Where the cut points went, by the edge of the input they lie on ("root" edge), so that the
 * edges that lie IN a splitting plane can be made conforming afterwards (`conformCuts`). Such an
 * edge (a cut of an earlier plane, or an input edge there) is shared by triangles in the cells
 * on both sides of that plane, and a later plane on one side cuts it there only: without the
 * fix-up the other side keeps the whole edge against the pieces (a T-junction, which the
 * rasteriser may open into a crack). Keyed by geometric ids; a sub-edge maps to its root.
 */
export class CutRoots {
  private readonly rootOf = new PairTable(256);
  private readonly points: Array<Array<{ t: number; v: number }>> = [];
  /** Per root: geometric id -> parameter along the root (its ends 0 and 1 from the lower id). */
  private readonly params: Array<Map<number, number>> = [];
  private readonly lows: number[] = [];

  /** Cut point m (a new geometric point, vertex m) at parameter t from `lo` on edge (lo, hi). */
  record(lo: number, hi: number, m: number, t: number): void {
    let r = this.rootOf.get(lo, hi);
    let tRoot: number;
    if (r < 0) {
      r = this.points.length;
      this.rootOf.getOrAdd(lo, hi, r);
      this.points.push([]);
      this.params.push(new Map([[lo, 0], [hi, 1]]));
      this.lows.push(lo);
      tRoot = t;
    } else {
      const p = this.params[r];
      const tl = p.get(lo)!, th = p.get(hi)!;
      tRoot = tl + t * (th - tl);
    }
    this.points[r].push({ t: tRoot, v: m });
    this.params[r].set(m, tRoot);
    this.rootOf.getOrAdd(lo, m, r);
    this.rootOf.getOrAdd(m, hi, r);
  }

  /**
   * The cut points strictly inside edge (u, v) (geometric ids) that are not on it yet, in order
   * from u to v (vertex ids of the points), or null.
   */
  missing(u: number, v: number): number[] | null {
    const r = this.rootOf.get(u, v);
    if (r < 0) return null;
    const p = this.params[r];
    const tu = p.get(u), tv = p.get(v);
    if (tu === undefined || tv === undefined) return null;
    const lo = Math.min(tu, tv), hi = Math.max(tu, tv);
    const inside = this.points[r].filter((q) => q.t > lo && q.t < hi).sort((a, b) => (tu < tv ? a.t - b.t : b.t - a.t));
    const out: number[] = [];
    let last = NaN;
    for (const q of inside) if (q.t !== last) { out.push(q.v); last = q.t; }
    return out.length ? out : null;
  }
}

/**
 * Makes the cut conforming along edges that lie in a splitting plane (see CutRoots): each
 * triangle of `ids` with cut points inside its edges is replaced by pieces through them (a fan
 * from the opposite corner when one edge has points, else from a new point at its centroid),
 * with its own attributes interpolated at the shared positions. The pieces lie in the triangle,
 * so they stay in its cell. Returns the new id list.
 */
export function conformCuts(g: CutGeometry, ids: Uint32Array, roots: CutRoots): Uint32Array {
  const out: number[] = [];
  const made = new Map<string, number>();
  for (const t of ids) {
    const v = [g.indices[t * 3], g.indices[t * 3 + 1], g.indices[t * 3 + 2]];
    const extra = [0, 1, 2].map((k) => roots.missing(g.canon[v[k]], g.canon[v[(k + 1) % 3]]));
    const withPoints = extra.filter((e) => e !== null).length;
    if (withPoints === 0) { out.push(t); continue; }
    // The boundary polygon, corner k followed by the points on edge (k, k+1).
    const ring: number[] = [];
    const corner: number[] = [];
    for (let k = 0; k < 3; k++) {
      corner.push(ring.length);
      ring.push(v[k]);
      const a = v[k], b = v[(k + 1) % 3];
      for (const q of extra[k] ?? []) ring.push(pointOnEdge(g, made, t, k, q));
    }
    const emit = (a: number, b: number, c: number): void => {
      if (samePoint(g, a, b) || samePoint(g, b, c) || samePoint(g, a, c)) return;
      out.push(g.addTriangle(a, b, c, t));
    };
    const n = ring.length;
    if (withPoints === 1) {
      const k = extra.findIndex((e) => e !== null);
      // Fan from the corner opposite edge k: ring positions from corner k to corner k+1.
      const apex = v[(k + 2) % 3];
      const from = corner[k], to = k === 2 ? n : corner[k + 1];
      for (let i = from; i < to; i++) emit(apex, ring[i], ring[(i + 1) % n]);
    } else {
      const c = g.addVertex();
      const A = g.attributes, m = g.attributeCount;
      for (let i = 0; i < 3; i++) g.positions[c * 3 + i] = (g.positions[v[0] * 3 + i] + g.positions[v[1] * 3 + i] + g.positions[v[2] * 3 + i]) / 3;
      for (let i = 0; i < m; i++) A[c * m + i] = (A[v[0] * m + i] + A[v[1] * m + i] + A[v[2] * m + i]) / 3;
      g.tags[c] = g.tags[v[0]];
      g.canon[c] = c;
      // An interior point of t alone: the mean of t's corners' coordinates.
      const r = g.reference;
      g.recordPoint(t, c, (r[t * 6] + r[t * 6 + 2] + r[t * 6 + 4]) / 3, (r[t * 6 + 1] + r[t * 6 + 3] + r[t * 6 + 5]) / 3);
      for (let i = 0; i < n; i++) emit(c, ring[i], ring[(i + 1) % n]);
    }
  }
  return Uint32Array.from(out);
}

/**
 * A vertex at cut point q's exact position on edge (a, b) of this triangle, with this side's
 * attributes (always a new one: a seam twin or the other object must not borrow q's normal).
 */
function pointOnEdge(g: CutGeometry, made: Map<string, number>, t: number, corner: number, q: number): number {
  const a = g.indices[t * 3 + corner], b = g.indices[t * 3 + (corner + 1) % 3];
  // Its coordinates in t's source: those the cut gave it there if a piece of the same source
  // on the other side of the plane has it (same bits: the pieces' common edge), else from
  // its place on t's edge (then the edge is on the source's boundary).
  if (!g.pointIn(t, g.canon[q])) {
    const P = g.positions;
    let axis = 0, best = -1;
    for (let i = 0; i < 3; i++) {
      const d = Math.abs(P[b * 3 + i] - P[a * 3 + i]);
      if (d > best) { best = d; axis = i; }
    }
    const s = (P[q * 3 + axis] - P[a * 3 + axis]) / (P[b * 3 + axis] - P[a * 3 + axis]);
    const [ua, va] = g.cornerUV(t, corner), [ub, vb] = g.cornerUV(t, (corner + 1) % 3);
    g.recordPoint(t, g.canon[q], ua + s * (ub - ua), va + s * (vb - va));
  }
  const key = a < b ? `${a},${b},${q}` : `${b},${a},${q}`;
  const known = made.get(key);
  if (known !== undefined) return known;
  const m = g.addVertex();
  const P = g.positions;
  for (let i = 0; i < 3; i++) P[m * 3 + i] = P[q * 3 + i];
  // Parameter along (a, b) by the largest coordinate difference (the point is on the edge).
  let axis = 0, best = -1;
  for (let i = 0; i < 3; i++) {
    const d = Math.abs(P[b * 3 + i] - P[a * 3 + i]);
    if (d > best) { best = d; axis = i; }
  }
  const s = (P[q * 3 + axis] - P[a * 3 + axis]) / (P[b * 3 + axis] - P[a * 3 + axis]);
  const A = g.attributes, n = g.attributeCount;
  for (let i = 0; i < n; i++) A[m * n + i] = A[a * n + i] + s * (A[b * n + i] - A[a * n + i]);
  g.tags[m] = g.tags[a];
  g.canon[m] = g.canon[q];
  made.set(key, m);
  return m;
}
