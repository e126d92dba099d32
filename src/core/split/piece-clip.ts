// Raster-neutral drawing of a split mesh: the data for it. Each piece of the split is drawn
// as its SOURCE triangle (the very same three vertices the unsplit mesh has, so the
// rasteriser snaps and covers exactly what it covers for the unsplit mesh), at the piece's
// place in the order, and a fragment test in the source's own reference coordinates keeps
// only the piece's part. Coverage is then the unsplit mesh's exactly; only the order changes.
// The cost is fragments: a source cut into k pieces is rasterised k times.
//
// Reference coordinates: a point X of source triangle (A, B, C) is A + u (B - A) + v (C - A);
// on the GPU (u, v) are two interpolated varyings, (0,0), (1,0), (0,1) at A, B, C.
//
// Layout: 12 floats per piece (output triangle), for each of its 3 edges (a, b, c, inclusive):
// the piece keeps a fragment where a u + b v + c > 0, or = 0 when inclusive is 1. An edge on
// the source's boundary is (0, 0, 1, 1): always kept, the rasteriser's own coverage decides.
//
// Exactly one piece keeps each fragment, with no gap and no double cover along an internal
// cut: the two pieces on either side of an internal edge compute its line from the same two
// corners, in a canonical order (lexicographically smaller endpoint first, as the reference
// rasteriser does for edges), round (a, b, c) to float32 once and store it with opposite signs
// (negation is exact), so they evaluate exactly opposite values; a tie (= 0) belongs to the
// piece on the positive side of the canonical line alone.

import type { Mesh } from '../mesh';
import { weldByPosition } from './bvh';
import { PairTable } from './long-edges';

/** Floats per piece in `pieceClipPlanes`' output. */
export const PIECE_CLIP_FLOATS = 12;

/**
 * An edge test no fragment passes (0·u + 0·v - 1 < 0 everywhere): a piece with it keeps
 * nothing. Its tie flag is 1 only so that the baked format's 9-float packing
 * (piece-clip-pack.ts: a = b = 0 means inclusive) can store it; no fragment ties at -1.
 */
const KEEP_NOTHING = [0, 0, -1, 1];

/** Whether piece t's tests (pieceClipPlanes' layout) are the keep-nothing tests of a flat piece. */
export function pieceKeepsNothing(planes: ArrayLike<number>, t: number): boolean {
  for (let k = 0; k < 3; k++) {
    const o = t * PIECE_CLIP_FLOATS + k * 4;
    for (let i = 0; i < 4; i++) if (planes[o + i] !== KEEP_NOTHING[i]) return false;
  }
  return true;
}

/**
 * The fragment tests of every piece (see the file comment). `source[t]` is the source triangle
 * of output triangle t in `original` (PreparedMesh.source); every piece must lie in its
 * source's plane, as every piece the split makes does. `reference` (PreparedMesh.reference,
 * 6 per piece) gives the corners' reference coordinates as the split made them; without it
 * they are found by projecting the piece's float32 corners into the source, which can fold a
 * piece thinner than float32 rounding over its neighbour.
 */
export function pieceClipPlanes(original: Mesh, split: Mesh, source: Uint32Array, reference?: Float64Array): Float32Array {
  const np = split.indices.length / 3;
  if (source.length !== np) throw new Error(`piece clip planes: ${source.length} sources for ${np} pieces`);
  if (reference && reference.length !== np * 6) throw new Error(`piece clip planes: ${reference.length / 6} reference triples for ${np} pieces`);
  const out = new Float32Array(np * PIECE_CLIP_FLOATS);
  const op = original.positions, oi = original.indices, sp = split.positions, si = split.indices;
  const uv = new Float64Array(6);
  const boundary = sourceBoundaryEdges(split, source);
  // How far from a source side (in reference coordinates, fractions of the triangle) a corner
  // may be and still count as on it: the split's own coordinates are float64 means and
  // canonical edge interpolations, exact on u = 0 and v = 0 and within a few ulps on u + v = 1.
  // Re-projected float32 corners are too coarse for any such bound (measured: 1e-6 loses
  // fragments on the teapot), so without `reference` topology alone decides, as before.
  const eps = reference ? 1e-9 : Infinity;
  for (let t = 0; t < np; t++) {
    const s = source[t];
    const a = oi[s * 3] * 3, b = oi[s * 3 + 1] * 3, c = oi[s * 3 + 2] * 3;
    const e1x = op[b] - op[a], e1y = op[b + 1] - op[a + 1], e1z = op[b + 2] - op[a + 2];
    const e2x = op[c] - op[a], e2y = op[c + 1] - op[a + 1], e2z = op[c + 2] - op[a + 2];
    const g11 = e1x * e1x + e1y * e1y + e1z * e1z, g12 = e1x * e2x + e1y * e2y + e1z * e2z, g22 = e2x * e2x + e2y * e2y + e2z * e2z;
    const det = g11 * g22 - g12 * g12;
    for (let k = 0; k < 3 && reference; k++) { uv[k * 2] = reference[t * 6 + k * 2]; uv[k * 2 + 1] = reference[t * 6 + k * 2 + 1]; }
    for (let k = 0; k < 3 && !reference; k++) {
      const v = si[t * 3 + k] * 3;
      const x = sp[v], y = sp[v + 1], z = sp[v + 2];
      // The source's own corners exactly (same bits), other points by projection on the plane.
      if (x === op[a] && y === op[a + 1] && z === op[a + 2]) { uv[k * 2] = 0; uv[k * 2 + 1] = 0; continue; }
      if (x === op[b] && y === op[b + 1] && z === op[b + 2]) { uv[k * 2] = 1; uv[k * 2 + 1] = 0; continue; }
      if (x === op[c] && y === op[c + 1] && z === op[c + 2]) { uv[k * 2] = 0; uv[k * 2 + 1] = 1; continue; }
      const dx = x - op[a], dy = y - op[a + 1], dz = z - op[a + 2];
      const b1 = e1x * dx + e1y * dy + e1z * dz, b2 = e2x * dx + e2y * dy + e2z * dz;
      uv[k * 2] = (g22 * b1 - g12 * b2) / det;
      uv[k * 2 + 1] = (g11 * b2 - g12 * b1) / det;
    }
    // A piece that is flat (or folded) in reference coordinates covers nothing of its source.
    // It must keep nothing: were all its edges on the source's sides (a sliver along one side,
    // left by contracting points that are one float32 point, see the split's
    // unifyCollapsedReferences), the side tests below would make it keep the whole source.
    if (!((uv[2] - uv[0]) * (uv[5] - uv[1]) - (uv[4] - uv[0]) * (uv[3] - uv[1]) > 0)) {
      for (let k = 0; k < 3; k++) out.set(KEEP_NOTHING, t * PIECE_CLIP_FLOATS + k * 4);
      continue;
    }
    for (let k = 0; k < 3; k++) {
      const o = t * PIECE_CLIP_FLOATS + k * 4;
      const p = k, q = (k + 1) % 3;
      const pu = uv[p * 2], pv = uv[p * 2 + 1], qu = uv[q * 2], qv = uv[q * 2 + 1];
      // Boundary only where topology AND geometry agree: a piece edge that no other piece of
      // the source shares but that runs inside the source (a T-junction left by the cut near
      // a source edge) must still be tested, or its piece would keep the whole source there.
      if (boundary[t * 3 + k] && onSourceSide(pu, pv, qu, qv, eps)) { out[o] = 0; out[o + 1] = 0; out[o + 2] = 1; out[o + 3] = 1; continue; }
      // Canonical line through the lexicographically smaller endpoint first.
      const swap = pu > qu || (pu === qu && pv > qv);
      const x0 = swap ? qu : pu, y0 = swap ? qv : pv, x1 = swap ? pu : qu, y1 = swap ? pv : qv;
      const la = Math.fround(-(y1 - y0)), lb = Math.fround(x1 - x0), lc = Math.fround((y1 - y0) * x0 - (x1 - x0) * y0);
      // The piece lies to the left of its own directed edge p -> q (pieces keep their source's
      // counter-clockwise winding), and the canonical line is positive to the left of x0 -> x1.
      // From the winding, not from the third corner: a piece that rounding folded over its
      // neighbour (clockwise in reference coordinates) then keeps nothing instead of claiming
      // its neighbour's side of their common edge too.
      const sign = swap ? -1 : 1;
      out[o] = sign * la; out[o + 1] = sign * lb; out[o + 2] = sign * lc; out[o + 3] = sign > 0 ? 1 : 0;
    }
  }
  return out;
}

/** Whether the segment (pu, pv) - (qu, qv) lies on one side of the reference triangle. */
function onSourceSide(pu: number, pv: number, qu: number, qv: number, eps: number): boolean {
  return (Math.abs(pu) <= eps && Math.abs(qu) <= eps) || (Math.abs(pv) <= eps && Math.abs(qv) <= eps)
    || (Math.abs(pu + pv - 1) <= eps && Math.abs(qu + qv - 1) <= eps);
}

/**
 * Per piece edge (3 per piece): 1 where no other piece of the same source uses that edge (by
 * position), i.e. it lies on the source's boundary. Decided by topology, not by how close its
 * reference coordinates come to an edge: the pieces of one source tile it conformingly (the
 * cut's triangulation and the bisections make no T-junction inside a source).
 */
function sourceBoundaryEdges(split: Mesh, source: Uint32Array): Uint8Array {
  const canon = weldByPosition(split.positions);
  const ix = split.indices, np = source.length;
  // Edge ids over the whole mesh, then uses per (edge, source): the uses of one edge by pieces
  // of different sources never cancel.
  const edges = new PairTable(ix.length);
  const id = new Uint32Array(ix.length);
  for (let i = 0; i < ix.length; i++) {
    const t = i - (i % 3);
    id[i] = edges.getOrAdd(canon[ix[i]], canon[ix[t + ((i % 3) + 1) % 3]], edges.size);
  }
  // (edge id, source) as one exact number: edge ids x sources stays far below 2^53.
  let maxSource = 1;
  for (let t = 0; t < np; t++) if (source[t] + 1 > maxSource) maxSource = source[t] + 1;
  const uses = new Map<number, number>();
  for (let i = 0; i < ix.length; i++) {
    const key = id[i] * maxSource + source[(i / 3) | 0];
    uses.set(key, (uses.get(key) ?? 0) + 1);
  }
  const out = new Uint8Array(np * 3);
  for (let i = 0; i < ix.length; i++) out[i] = uses.get(id[i] * maxSource + source[(i / 3) | 0]) === 1 ? 1 : 0;
  return out;
}

/** Whether piece t keeps a fragment at reference coordinates (u, v) (the GPU test's CPU twin). */
export function pieceKeeps(planes: Float32Array, t: number, u: number, v: number): boolean {
  for (let k = 0; k < 3; k++) {
    const o = t * PIECE_CLIP_FLOATS + k * 4;
    const e = planes[o] * u + planes[o + 1] * v + planes[o + 2];
    if (e < 0 || (e === 0 && planes[o + 3] === 0)) return false;
  }
  return true;
}

/**
 * The vertex stream of a raster-neutral draw, for a GPU path to upload as it is. Piece t owns
 * vertices 3t, 3t + 1, 3t + 2: its source's corners A, B, C in that order (positions and
 * normals copied from `original`), so a vertex's reference coordinates follow from its id
 * (corner k = id mod 3: (0,0), (1,0), (0,1)), and its fragment test (`planes`, 12 floats per
 * piece as pieceClipPlanes) is per-piece data for a flat varying. Draw order: order o of the
 * split mesh's fixed orders lists pieces (FixedOrders.triangleOrder[o][rank] = piece t); piece t
 * is drawn as vertices 3t..3t+2 (the split mesh's centroids give the keys, the source's
 * corners the coverage).
 * Memory: 9 vertices' worth of position and normal (72 B) plus 48 B of planes per piece.
 */
export interface RasterNeutralGeometry {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly planes: Float32Array;
}

/** The raster-neutral vertex stream and fragment tests of a split mesh (see RasterNeutralGeometry). */
export function rasterNeutralGeometry(original: Mesh, split: Mesh, source: Uint32Array, reference?: Float64Array): RasterNeutralGeometry {
  return pieceVertexStream(original, source, pieceClipPlanes(original, split, source, reference));
}

/**
 * The raster-neutral vertex stream from fragment tests already made (pieceClipPlanes' output,
 * e.g. as a baked file stores them): piece t as its source's corners A, B, C.
 */
export function pieceVertexStream(original: Pick<Mesh, 'positions' | 'normals' | 'indices'>, source: Uint32Array, planes: Float32Array): RasterNeutralGeometry {
  const np = source.length;
  if (planes.length !== np * PIECE_CLIP_FLOATS) throw new RangeError(`raster-neutral geometry: ${planes.length / PIECE_CLIP_FLOATS} piece tests for ${np} pieces`);
  const positions = new Float32Array(np * 9), normals = new Float32Array(np * 9);
  for (let t = 0; t < np; t++) {
    for (let k = 0; k < 3; k++) {
      const v = original.indices[source[t] * 3 + k] * 3, o = (t * 3 + k) * 3;
      positions[o] = original.positions[v]; positions[o + 1] = original.positions[v + 1]; positions[o + 2] = original.positions[v + 2];
      normals[o] = original.normals[v]; normals[o + 1] = original.normals[v + 1]; normals[o + 2] = original.normals[v + 2];
    }
  }
  return { positions, normals, planes };
}

/**
 * The geometry the fixed orders of a raster-neutral draw are built from: the split mesh
 * unwelded, piece t as vertices 3t, 3t + 1, 3t + 2 (its own corners). Orders built from it
 * (buildMeshOrders, buildFixedOrders) sort pieces by the piece's centroid, as for the split
 * mesh itself, and their indices are then directly the vertex ids of the
 * `rasterNeutralGeometry` stream, whose vertex 3t + k is corner k of piece t's source. The
 * range data (reach) is the piece's, which is right: a piece keeps fragments only inside
 * itself, though its source is rasterised.
 */
export function pieceOrderInput(split: Mesh): { positions: Float32Array; indices: Uint32Array; bounds: Mesh['bounds'] } {
  const si = split.indices, sp = split.positions;
  const positions = new Float32Array(si.length * 3);
  const indices = new Uint32Array(si.length);
  for (let i = 0; i < si.length; i++) {
    const v = si[i] * 3;
    positions[i * 3] = sp[v]; positions[i * 3 + 1] = sp[v + 1]; positions[i * 3 + 2] = sp[v + 2];
    indices[i] = i;
  }
  return { positions, indices, bounds: split.bounds };
}

/**
 * What a model carries of its split for raster-neutral drawing (PreparedModel.pieces): the
 * unsplit mesh, each drawn triangle's source in it, and either the corners' reference
 * coordinates (an in-memory split: the tests are made from them) or the tests themselves
 * (a baked file stores those, 12 floats per piece as pieceClipPlanes makes them).
 */
export interface SplitPieces {
  readonly original: Pick<Mesh, 'positions' | 'normals' | 'indices'>;
  readonly source: Uint32Array;
  readonly reference?: Float64Array;
  readonly planes?: Float32Array;
}

/** The raster-neutral vertex stream of `split` from the pieces it carries (stored tests first). */
export function splitPiecesGeometry(pieces: SplitPieces, split: Mesh): RasterNeutralGeometry {
  if (pieces.planes) return pieceVertexStream(pieces.original, pieces.source, pieces.planes);
  return rasterNeutralGeometry(pieces.original as Mesh, split, pieces.source, pieces.reference);
}
