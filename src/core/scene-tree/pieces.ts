import { computeBounds, type Mesh } from '../mesh';
import { OCTANTS } from '../orders';
import { PIECE_CLIP_FLOATS, pieceClipPlanes } from '../split/piece-clip';
import { SCENE_CELL_ORDERS, type SceneTree } from './build';

// Raster-neutral drawing of the scene's cut mesh: the core half. Each triangle of the tree
// (a piece of the intersection split and the plane cuts) is drawn as its SOURCE triangle of
// the unsplit scene (SceneTree.original), so the rasteriser covers exactly what it covers for
// the scene drawn uncut, with the split's fragment test (split/piece-clip.ts: one
// implementation for the split and the scene) keeping the piece's part; a triangle that is
// its source whole is drawn from shared vertices, as uncut (ScenePieceLayout below).

/** The unsplit scene and the cut scene as piece-clip.ts takes them (world space). */
function meshes(tree: SceneTree): { original: Mesh; split: Mesh } {
  const o = tree.original;
  return {
    original: { positions: o.positions, normals: o.normals, indices: o.indices, bounds: computeBounds(o.positions) },
    split: { positions: tree.positions, normals: tree.normals, indices: tree.indices, bounds: tree.bounds },
  };
}

/** Every piece's fragment test (PIECE_CLIP_FLOATS = 12 floats per tree triangle), from the reference coordinates the cuts exported. */
export function scenePieceClipPlanes(tree: SceneTree): Float32Array {
  const { original, split } = meshes(tree);
  return pieceClipPlanes(original, split, tree.source, tree.reference);
}

/**
 * How the piece stream is laid out. A tree triangle that is its source whole (the only piece
 * of its source, every edge test "always keep") needs no test and no reference coordinates,
 * so it is drawn from SHARED vertices of the uncut scene, like an uncut mesh; only the pieces
 * of cut sources get their own 3 vertices (3p, 3p + 1, 3p + 2: corner = id mod 3, the piece
 * chunk's rule). The stream: 3 x pieceCount piece vertices, then the shared ones, whose edge
 * tests are all "always keep" (so their id mod 3 does not matter).
 */
export interface ScenePieceLayout {
  /** Per tree triangle: its index among the cut pieces, or -1 (drawn from shared vertices). */
  readonly piece: Int32Array;
  readonly pieceCount: number;
  /** Per vertex of SceneTree.original: its shared stream vertex, or -1 (unused). */
  readonly shared: Int32Array;
  /** Stream vertices: 3 x pieceCount + the shared ones. */
  readonly vertexCount: number;
  /** The fragment tests, 12 floats per TREE triangle (scenePieceClipPlanes). */
  readonly planes: Float32Array;
}

/** The layout of the piece stream (see ScenePieceLayout). */
export function scenePieceLayout(tree: SceneTree): ScenePieceLayout {
  const planes = scenePieceClipPlanes(tree);
  const T = tree.triangleCount, o = tree.original;
  const perSource = new Uint32Array(o.indices.length / 3);
  for (let t = 0; t < T; t++) perSource[tree.source[t]]++;
  const piece = new Int32Array(T);
  let pieceCount = 0;
  for (let t = 0; t < T; t++) {
    let whole = perSource[tree.source[t]] === 1;
    for (let k = 0; k < 3 && whole; k++) {
      const e = t * PIECE_CLIP_FLOATS + k * 4;
      whole = planes[e] === 0 && planes[e + 1] === 0 && planes[e + 2] === 1 && planes[e + 3] === 1;
    }
    piece[t] = whole ? -1 : pieceCount++;
  }
  const shared = new Int32Array(o.positions.length / 3).fill(-1);
  let vertexCount = 3 * pieceCount;
  for (let t = 0; t < T; t++) {
    if (piece[t] >= 0) continue;
    for (let k = 0; k < 3; k++) {
      const v = o.indices[tree.source[t] * 3 + k];
      if (shared[v] < 0) shared[v] = vertexCount++;
    }
  }
  return { piece, pieceCount, shared, vertexCount, planes };
}

/**
 * The index data of a raster-neutral draw, laid out as sceneOrderIndices (26 orders per cell,
 * so scenePassOffset holds for both): the same orders, with each triangle written as the piece
 * stream draws it (`layout`: a cut piece as its 3 own vertices, a whole source as its shared
 * vertices). 16-bit while the stream has at most 65,536 vertices, else 32-bit.
 *
 * The orders hold vertex ids; each is mapped back to its triangle by its (ordered) corner
 * triple, among the cell's triangles with that first corner (a table by first corner), each
 * triangle taken once per order: identical triples are interchangeable in the order.
 */
export function scenePieceOrderIndices(tree: SceneTree, layout: ScenePieceLayout = scenePieceLayout(tree)): Uint16Array | Uint32Array {
  const T = tree.triangleCount, ix = tree.indices, oi = tree.original.indices;
  const n = SCENE_CELL_ORDERS * 3 * T;
  const out = layout.vertexCount <= 65536 ? new Uint16Array(n) : new Uint32Array(n);
  // Triangles by first corner (CSR).
  const start = new Uint32Array(tree.vertexCount + 1);
  for (let t = 0; t < T; t++) start[ix[t * 3] + 1]++;
  for (let v = 0; v < tree.vertexCount; v++) start[v + 1] += start[v];
  const fill = start.slice(0, tree.vertexCount);
  const byFirst = new Uint32Array(T);
  for (let t = 0; t < T; t++) byFirst[fill[ix[t * 3]]++] = t;
  const usedIn = new Int32Array(T).fill(-1);
  let serial = 0;
  for (const c of tree.cells) {
    const orders = [{ data: c.orders.indices, count: OCTANTS }, { data: c.outside.indices, count: SCENE_CELL_ORDERS - OCTANTS }];
    let base = SCENE_CELL_ORDERS * 3 * c.first;
    for (const { data, count } of orders) {
      for (let o = 0; o < count; o++, serial++) {
        for (let r = 0; r < c.count; r++) {
          const i = (o * c.count + r) * 3;
          const a = data[i], b = data[i + 1], d = data[i + 2];
          let found = -1;
          for (let j = start[a]; j < start[a + 1]; j++) {
            const t = byFirst[j];
            if (t < c.first || t >= c.first + c.count || usedIn[t] === serial) continue;
            if (ix[t * 3 + 1] === b && ix[t * 3 + 2] === d) { found = t; break; }
          }
          if (found < 0) throw new Error(`scene pieces: order ${o} of cell at ${c.first} lists a triangle the cell does not hold`);
          usedIn[found] = serial;
          const p = layout.piece[found];
          for (let k = 0; k < 3; k++) out[base + i + k] = p >= 0 ? 3 * p + k : layout.shared[oi[tree.source[found] * 3 + k]];
        }
      }
      base += count * 3 * c.count;
    }
  }
  return out;
}
