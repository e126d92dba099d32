import type { Mesh } from '../mesh';
import { buildMeshOrders, type MeshOrders } from '../mesh-orders';
import { expandFixedOrders, outsideOrdersFromTriangleOrders, type OrderRanks, type OutsideOrders, type OutsideRanks } from '../orders';
import type { PreparedModel } from '../prepared-model';
import type { PieceOrderKeys } from './piece-keys';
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
 *
 * `given`: the orders the model arrived with (a baked file's), over the split mesh's triangles.
 * Piece t is split triangle t with the same corner positions, so those orders (and their reach
 * data) are the soup's too: they are used instead of a build when they are what `keys` asks
 * for (key orders for 'key'; orders marked repaired for either, as orderRanksWithKeys does) and
 * hold every order wanted. So a baked split is drawn in its stored orders, repaired ones included.
 * Otherwise, with `keys` 'key', the pieces' chosen keys (`given.pieces.keys`, prepareMesh's
 * pieceKeys 'chosen', split/piece-keys.ts) when the split made them, else s·centroid.
 */
export function pieceMeshOrders(
  split: Mesh, outside: boolean, indexData: 'ranks' | 'expanded' = 'ranks', keys: 'key' | 'repaired' = 'key', given: GivenOrders = {},
): { orders: MeshOrders; soup: Mesh } {
  const input = pieceOrderInput(split);
  const soup: Mesh = { positions: input.positions, normals: new Float32Array(0), indices: input.indices, bounds: input.bounds };
  const stored = storedPieceOrders(split, soup, outside, indexData, keys, given);
  if (stored) return { orders: stored, soup };
  const chosen = keys === 'key' ? given.pieces?.keys : undefined;
  if (chosen && (chosen.octant.length !== 4 * (soup.indices.length / 3) || chosen.outside.length !== 18 * (soup.indices.length / 3))) {
    throw new RangeError(`raster-neutral orders: chosen piece keys for ${chosen.octant.length / 4} pieces, the split has ${soup.indices.length / 3}`);
  }
  const orders = buildMeshOrders(soup, { outside: outside ? 'all' : 'off', indexData, orders: keys, ...(chosen ? { octantKeys: chosen.octant, outsideKeys: chosen.outside } : {}) });
  return { orders, soup };
}

/** The order fields of a Model (core/mesh.ts). */
export interface GivenOrders {
  readonly fixedOrders?: OrderRanks;
  readonly orderRanks?: OrderRanks;
  readonly outsideOrders?: OutsideOrders;
  readonly outsideRanks?: OutsideRanks;
  /** The split's pieces, for their chosen keys (PreparedModel.pieces.keys). */
  readonly pieces?: { readonly keys?: PieceOrderKeys };
}

/** MeshOrders over the soup from `given`, or null when they do not serve (see pieceMeshOrders). */
function storedPieceOrders(split: Mesh, soup: Mesh, outside: boolean, indexData: 'ranks' | 'expanded', keys: 'key' | 'repaired', given: GivenOrders): MeshOrders | null {
  const T = split.indices.length / 3;
  const ranks = given.fixedOrders ?? given.orderRanks;
  const out = given.outsideOrders ?? given.outsideRanks;
  if (!ranks || ranks.triangleCount !== T || (keys === 'repaired' && !ranks.repaired)) return null;
  if (outside && (!out || out.triangleCount !== T || (keys === 'repaired' && !out.repaired))) return null;
  const outsideOrder = outside && out ? (out.indices ? triangleOrdersOf(split.indices, out.indices) : (out as OutsideRanks).triangleOrder) : null;
  if (outsideOrder === null && outside) return null;
  // The soup's own rank tables (no index data of the split mesh's vertex ids may leak into them).
  const octants: OrderRanks = { triangleCount: T, triangleOrder: ranks.triangleOrder, reach: ranks.reach, ...(ranks.repaired ? { repaired: true } : {}) };
  const base = { vertexCount: 3 * T, triangleCount: T, bounds: soup.bounds };
  if (indexData === 'expanded') {
    return { ...base, orders: expandFixedOrders(soup.indices, octants), ...(outsideOrder ? { outside: outsideOrdersFromTriangleOrders(soup, outsideOrder) } : {}) };
  }
  return { ...base, orders: octants, triangles: soup.indices, ...(outsideOrder ? { outside: { triangleCount: T, triangleOrder: outsideOrder } } : {}) };
}

/**
 * Rank -> triangle id of orders stored as index data (3 vertex ids per rank, several orders
 * back to back) over `meshIndices`, or null when some rank is no unused triangle of the mesh.
 * Triangles are found by their first corner (a per-vertex list), so a repeated triangle is
 * matched once per order.
 */
function triangleOrdersOf(meshIndices: Uint32Array, orderIndices: Uint32Array): Uint32Array | null {
  const T = meshIndices.length / 3;
  let V = 0;
  for (let i = 0; i < meshIndices.length; i += 3) V = Math.max(V, meshIndices[i] + 1);
  const start = new Uint32Array(V + 1), byFirst = new Uint32Array(T);
  for (let t = 0; t < T; t++) start[meshIndices[t * 3] + 1]++;
  for (let v = 0; v < V; v++) start[v + 1] += start[v];
  const fill = start.slice(0, V);
  for (let t = 0; t < T; t++) byFirst[fill[meshIndices[t * 3]]++] = t;
  const out = new Uint32Array(orderIndices.length / 3);
  const used = new Uint32Array(T); // used[t] === n + 1: taken in order n
  for (let r = 0; r < out.length; r++) {
    const n = Math.floor(r / T) + 1, a = orderIndices[r * 3], b = orderIndices[r * 3 + 1], c = orderIndices[r * 3 + 2];
    let found = -1;
    for (let i = a < V ? start[a] : 0, end = a < V ? start[a + 1] : 0; i < end; i++) {
      const t = byFirst[i];
      if (used[t] !== n && meshIndices[t * 3 + 1] === b && meshIndices[t * 3 + 2] === c) { found = t; break; }
    }
    if (found < 0) return null;
    used[found] = n;
    out[r] = found;
  }
  return out;
}
