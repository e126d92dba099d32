import type { Mesh } from '../mesh';
import { buildMeshOrders, type MeshOrders } from '../mesh-orders';
import type { PreparedModel } from '../prepared-model';
import { PIECE_CLIP_FLOATS, pieceOrderInput, type RasterNeutralGeometry } from './piece-clip';

// The piece vertex stream of a raster-neutral draw and the orders over it, shared by the
// WebGL2 (octosort/webgl, src/methods/piece-mesh.ts) and WebGPU (src/webgpu/methods/
// octosort-pieces.ts) drawings, so both draw the very same vertices in the very same orders.

/**
 * Interleaved layout of `interleavePieceVertices`, in floats per vertex (72 bytes): position
 * (xyz) at 0, normal (xyz) at 3, then the piece's three edge tests (vec4 each) at 6, 10, 14,
 * the same on all three vertices of a piece (a flat varying takes the provoking vertex's).
 */
export const PIECE_VERTEX_LAYOUT = { floats: 18, position: 0, normal: 3, edge0: 6, edge1: 10, edge2: 14 } as const;

/** GPU bytes of the piece vertex stream per piece: 3 vertices of PIECE_VERTEX_LAYOUT (216). */
export const PIECE_STREAM_BYTES_PER_PIECE = 3 * PIECE_VERTEX_LAYOUT.floats * 4;

/**
 * One vertex buffer for a raster-neutral draw (PIECE_VERTEX_LAYOUT): 3 vertices per piece,
 * 216 bytes per piece.
 */
export function interleavePieceVertices(g: RasterNeutralGeometry): Float32Array {
  const n = g.positions.length / 3;
  const L = PIECE_VERTEX_LAYOUT.floats;
  if (g.normals.length !== n * 3 || g.planes.length !== (n / 3) * PIECE_CLIP_FLOATS) {
    throw new RangeError(`raster-neutral geometry: ${n} vertices, ${g.normals.length / 3} normals and ${g.planes.length / PIECE_CLIP_FLOATS} pieces do not match`);
  }
  const out = new Float32Array(n * L);
  for (let v = 0; v < n; v++) {
    const o = v * L;
    out.set(g.positions.subarray(v * 3, v * 3 + 3), o);
    out.set(g.normals.subarray(v * 3, v * 3 + 3), o + 3);
    const t = (v / 3) | 0;
    out.set(g.planes.subarray(t * PIECE_CLIP_FLOATS, (t + 1) * PIECE_CLIP_FLOATS), o + 6);
  }
  return out;
}

/** The split a model carries, or null where it has none (drawn as it is). */
export function piecesOf(model: PreparedModel): PreparedModel['pieces'] | null {
  const p = model.pieces;
  if (!p || p.source.length * 3 !== model.mesh.indices.length) return null;
  return p;
}

/**
 * The orders of a raster-neutral draw: built from the split mesh unwelded (pieceOrderInput),
 * so index 3t + k is corner k of piece t, which is the piece vertex stream's numbering.
 * `outside` builds the 18 outside orders too; `indexData` as buildMeshOrders' (rank tables
 * for WebGL2's drawer, expanded index data for WebGPU's buffers: the same orders either way);
 * `keys` the octant orders' keys (key or repaired, core/order-repair.ts).
 */
export function pieceMeshOrders(split: Mesh, outside: boolean, indexData: 'ranks' | 'expanded' = 'ranks', keys: 'key' | 'repaired' = 'key'): { orders: MeshOrders; soup: Mesh } {
  const input = pieceOrderInput(split);
  const soup: Mesh = { positions: input.positions, normals: new Float32Array(0), indices: input.indices, bounds: input.bounds };
  const orders = buildMeshOrders(soup, { outside: outside ? 'all' : 'off', indexData, orders: keys });
  return { orders, soup };
}
