// A stored piece table (OCTOSORT_fixed_orders `pieces`, extension.ts PieceTableDef) checked
// against the primitive it belongs to, and made into what raster-neutral drawing takes
// (core SplitPieces): the one path from a file's piece accessors to pieces a renderer may
// draw, for octosort's loader (read.ts) and for octosort/three's GLTFLoader plugin. Like the
// orders (check.ts), a piece table is input: a source id out of range, a corner that is not a
// vertex, a non-finite edge test or a piece that does not lie in its source would draw a
// wrong image, so each is refused with a message naming the accessor, and the caller draws
// the split mesh re-tessellated instead. No gltf-transform here (octosort/three uses it).
import { PIECE_CLIP_FLOATS, pieceKeepsNothing } from '../../core/split/piece-clip';
import { PACKED_PIECE_CLIP_FLOATS, unpackPieceClipPlanes } from '../../core/split/piece-clip-pack';

/**
 * The piece table's layout version (`pieces.version`). A reader that does not know a file's
 * version ignores the table (and draws the split mesh re-tessellated); a file without a
 * table (every file before it, and every unsplit bake) loads as before.
 */
export const PIECE_TABLE_VERSION = 1;

/** One stored accessor as the reader found it: its values, element size and the name messages should use. */
export interface StoredValues {
  /** e.g. 'accessor 12 (pieces.source)'. */
  readonly name: string;
  readonly values: ArrayLike<number>;
  /** Components per element (1 for SCALAR, 3 for VEC3, 4 for VEC4). */
  readonly components: number;
}

export interface StoredPieceTable {
  readonly source: StoredValues;
  readonly sourceIndices: StoredValues;
  readonly edges: StoredValues;
}

/** A checked piece table of one primitive, in its own ids (triangles, vertices). */
export interface CheckedPieces {
  /** Per drawn triangle, its source triangle (0..S-1). */
  readonly source: Uint32Array;
  /** The unsplit mesh's triangles, 3 vertex ids of the primitive each. */
  readonly sourceIndices: Uint32Array;
  /** The fragment tests, 12 floats per drawn triangle (pieceClipPlanes' layout). */
  readonly planes: Float32Array;
}

/**
 * How far outside its source (in the source's reference coordinates, fractions of the
 * triangle) a piece's centroid may seem to be, before the table is called corrupt; and how far
 * beyond one of its own edge lines. The centroid is inside the piece, so exact arithmetic
 * gives 0; it is computed here from float32 corners, which moves it by about 6e-8 of the
 * coordinates' magnitude, i.e. below 1e-4 of a source 1e-3 of the mesh's size. A wrong source
 * id is off by whole triangles; a damaged edge test by the piece's size, which this catches
 * unless the piece is smaller than EDGE_SLACK of its source.
 */
const SOURCE_SLACK = 0.05, EDGE_SLACK = 1e-3;
/**
 * A piece that keeps nothing (the split's flat pieces, pieceKeepsNothing) is accepted only if
 * it covers at most this much of its source in reference coordinates (the source is 1/2): the
 * split makes such pieces only where cut points are one float32 point apart, so what the file's
 * float32 positions give is rounding, ~1e-7; a damaged table that empties a real piece fails.
 */
const FLAT_PIECE_AREA = 1e-5;

/**
 * The piece table of a primitive with T drawn triangles (`indices`, 3 per triangle, into
 * `positions`, 3 floats per vertex, in any space that is the file's up to an affine map that
 * keeps orientation), or a message naming the first problem. The primitive's vertices are
 * `vertexCount` vertices from `vertexBase` on in `positions` (its source indices count from
 * there; `indices` are into `positions` as they are).
 */
export function checkStoredPieces(
  positions: ArrayLike<number>, indices: ArrayLike<number>, table: StoredPieceTable,
  vertexBase = 0, vertexCount = positions.length / 3 - vertexBase,
): CheckedPieces | string {
  const T = indices.length / 3, V = vertexCount;
  const { source: s, sourceIndices: si, edges: e } = table;
  if (s.components !== 1 || si.components !== 1) return `${s.components !== 1 ? s.name : si.name} is not a SCALAR accessor`;
  if (s.values.length !== T) return `${s.name} has ${s.values.length} entries; the primitive has ${T} triangles`;
  if (si.values.length % 3 !== 0 || si.values.length === 0) return `${si.name} has ${si.values.length} entries, not 3 per source triangle`;
  const S = si.values.length / 3;
  const source = new Uint32Array(T);
  for (let t = 0; t < T; t++) {
    const v = s.values[t];
    if (!(v < S)) return `${s.name}[${t}] = ${v} is not a source triangle (0..${S - 1})`;
    source[t] = v;
  }
  const sourceIndices = new Uint32Array(S * 3);
  for (let i = 0; i < S * 3; i++) {
    const v = si.values[i];
    if (!(v < V)) return `${si.name}[${i}] = ${v} is not a vertex of the primitive (0..${V - 1})`;
    sourceIndices[i] = v;
  }
  const floats = e.components === 3 ? PACKED_PIECE_CLIP_FLOATS : e.components === 4 ? PIECE_CLIP_FLOATS : 0;
  if (!floats) return `${e.name} is not a VEC3 or VEC4 accessor`;
  if (e.values.length !== T * floats) return `${e.name} has ${e.values.length / e.components} entries; the primitive's ${T} triangles need ${3 * T}`;
  for (let i = 0; i < e.values.length; i++) {
    const x = e.values[i];
    if (!Number.isFinite(x)) return `${e.name} holds ${x} at entry ${Math.floor(i / e.components)} (piece ${Math.floor(i / floats)})`;
    if (floats === PIECE_CLIP_FLOATS && i % 4 === 3 && x !== 0 && x !== 1) return `${e.name}: piece ${Math.floor(i / floats)}'s tie flag is ${x}, not 0 or 1`;
  }
  const planes = floats === PIECE_CLIP_FLOATS ? Float32Array.from(e.values) : unpackPieceClipPlanes(e.values);
  const bad = checkPiecesInSources(positions, indices, source, sourceIndices, planes, vertexBase);
  if (bad !== null) return `${bad.byEdges ? e.name : s.name}: piece ${bad.piece} ${bad.byEdges ? 'rejects its own centroid' : `does not lie in its source triangle ${source[bad.piece]}`}`;
  return { source, sourceIndices, planes };
}

/**
 * The first piece whose centroid, projected into its source, is not inside the source (a
 * wrong source id) or is rejected by the piece's own edge tests (damaged tests), beyond the
 * slack above; null when every piece passes.
 */
function checkPiecesInSources(
  p: ArrayLike<number>, ix: ArrayLike<number>, source: Uint32Array, sourceIndices: Uint32Array, planes: Float32Array, base: number,
): { piece: number; byEdges: boolean } | null {
  for (let t = 0; t < source.length; t++) {
    const s = source[t] * 3;
    const a = (base + sourceIndices[s]) * 3, b = (base + sourceIndices[s + 1]) * 3, c = (base + sourceIndices[s + 2]) * 3;
    const e1 = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const e2 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    const d = [0, 0, 0];
    for (let k = 0; k < 3; k++) {
      const v = ix[t * 3 + k] * 3;
      for (let i = 0; i < 3; i++) d[i] += (p[v + i] - p[a + i]) / 3;
    }
    const g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), b1 = dot(e1, d), b2 = dot(e2, d);
    const det = g11 * g22 - g12 * g12;
    // A source of zero area has no reference coordinates; it covers no pixel either.
    if (!(det > 0)) continue;
    const u = (g22 * b1 - g12 * b2) / det, v = (g11 * b2 - g12 * b1) / det;
    if (u < -SOURCE_SLACK || v < -SOURCE_SLACK || u + v > 1 + SOURCE_SLACK) return { piece: t, byEdges: false };
    if (pieceKeepsNothing(planes, t)) {
      if (pieceAreaInSource(p, ix, t, a, e1, e2, g11, g12, g22, det) > FLAT_PIECE_AREA) return { piece: t, byEdges: true };
      continue;
    }
    for (let k = 0; k < 3; k++) {
      const o = t * PIECE_CLIP_FLOATS + k * 4;
      // Distance to the edge line (a boundary edge (0, 0, 1) is 1 everywhere: always kept).
      const length = Math.hypot(planes[o], planes[o + 1]) || 1;
      if ((planes[o] * u + planes[o + 1] * v + planes[o + 2]) / length < -EDGE_SLACK) return { piece: t, byEdges: true };
    }
  }
  return null;
}

/** |area| of piece t in its source's reference coordinates (the source's own is 1/2). */
function pieceAreaInSource(
  p: ArrayLike<number>, ix: ArrayLike<number>, t: number, a: number,
  e1: readonly number[], e2: readonly number[], g11: number, g12: number, g22: number, det: number,
): number {
  const uv = [0, 0, 0, 0, 0, 0];
  for (let k = 0; k < 3; k++) {
    const v = ix[t * 3 + k] * 3;
    const d = [p[v] - p[a], p[v + 1] - p[a + 1], p[v + 2] - p[a + 2]];
    const b1 = dot(e1, d), b2 = dot(e2, d);
    uv[k * 2] = (g22 * b1 - g12 * b2) / det;
    uv[k * 2 + 1] = (g11 * b2 - g12 * b1) / det;
  }
  return Math.abs((uv[2] - uv[0]) * (uv[5] - uv[1]) - (uv[4] - uv[0]) * (uv[3] - uv[1])) / 2;
}

function dot(x: readonly number[], y: readonly number[]): number {
  return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}

/**
 * The piece table of an unsplit primitive among split ones (octosort's loader merges them
 * into one mesh): each triangle its own source, every edge its source's boundary.
 */
export function wholePieces(indices: ArrayLike<number>, vertexBase: number): CheckedPieces {
  const T = indices.length / 3;
  const source = new Uint32Array(T), sourceIndices = new Uint32Array(T * 3), planes = new Float32Array(T * PIECE_CLIP_FLOATS);
  for (let t = 0; t < T; t++) source[t] = t;
  for (let i = 0; i < T * 3; i++) sourceIndices[i] = indices[i] - vertexBase;
  for (let e = 0; e < T * 3; e++) { planes[e * 4 + 2] = 1; planes[e * 4 + 3] = 1; }
  return { source, sourceIndices, planes };
}
