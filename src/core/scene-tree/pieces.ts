import { computeBounds, type Mesh } from '../mesh';
import { OCTANTS } from '../orders';
import { pieceClipPlanes } from '../split/piece-clip';
import { SCENE_CELL_ORDERS, type SceneTree } from './build';

// Raster-neutral drawing of the scene's cut mesh: the core half. Each triangle of the tree
// (a piece of the intersection split and the plane cuts) is drawn as its SOURCE triangle of
// the unsplit scene (SceneTree.original), so the rasteriser covers exactly what it covers for
// the scene drawn uncut, with the split's fragment test (split/piece-clip.ts: one
// implementation for the split and the scene) keeping the piece's part. Piece t of the tree
// is vertices 3t, 3t + 1, 3t + 2 of the piece stream: its source's corners A, B, C.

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
 * The index data of a raster-neutral draw, laid out as sceneOrderIndices (26 orders per cell,
 * so scenePassOffset holds for both): the same orders, with triangle t written as the piece
 * stream's vertices 3t, 3t + 1, 3t + 2 instead of its own vertex ids. 16-bit while the stream
 * has at most 65,536 vertices (21,845 pieces), else 32-bit.
 *
 * The orders hold vertex ids; each is mapped back to its triangle by its (ordered) corner
 * triple, among the cell's triangles with that first corner (a table by first corner), each
 * triangle taken once per order: identical triples are interchangeable in the order.
 */
export function scenePieceOrderIndices(tree: SceneTree): Uint16Array | Uint32Array {
  const T = tree.triangleCount, ix = tree.indices;
  const n = SCENE_CELL_ORDERS * 3 * T;
  const out = 3 * T <= 65536 ? new Uint16Array(n) : new Uint32Array(n);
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
          out[base + i] = 3 * found; out[base + i + 1] = 3 * found + 1; out[base + i + 2] = 3 * found + 2;
        }
      }
      base += count * 3 * c.count;
    }
  }
  return out;
}
