import type { RasterNeutralGeometry } from '../core/split/piece-clip';
import { PIECE_CLIP_FLOATS } from '../core/split/piece-clip';
import pieceVertexChunk from './shaders/octosort-piece-vertex.glsl?raw';
import pieceFragmentChunk from './shaders/octosort-piece-fragment.glsl?raw';

// Raster-neutral drawing of a split mesh with octosort/webgl (the GPU half of
// core/split/piece-clip.ts). What an app does:
//   1. prepareMesh(mesh, { mode: 'all' }) -> { mesh: split, source, reference }
//   2. rasterNeutralGeometry(mesh, split, source, reference) -> the piece vertex stream and
//      edge tests (built from the split's own corner coordinates, `reference`);
//      upload interleavePieceVertices(it) as the vertex buffer (layout below)
//   3. buildMeshOrders(pieceOrderInput(split)) -> orders whose indices are the stream's vertex
//      ids; give them to an OctosortDrawer as for any mesh
//   4. add the piece chunks to the program beside the octosort chunks.
// The drawer itself needs nothing new: it draws indices, and the pieces are just triangles to it.

/**
 * The GLSL ES 3.00 chunk for the app's vertex shader: declares
 * `void octosortPieceVertex(vec4 edge0, vec4 edge1, vec4 edge2)`, to call with the piece's
 * three edge-test attributes (see PIECE_VERTEX_LAYOUT). Corner k of a piece is vertex id
 * 3t + k (gl_VertexID mod 3 gives its reference coordinates).
 */
export const OCTOSORT_PIECE_VERTEX_CHUNK: string = pieceVertexChunk;

/**
 * The GLSL ES 3.00 chunk for the app's fragment shader: declares
 * `bool octosortPieceKeepsFragment()`; discard where it is false.
 */
export const OCTOSORT_PIECE_FRAGMENT_CHUNK: string = pieceFragmentChunk;

/**
 * Interleaved layout of `interleavePieceVertices`, in floats per vertex (72 bytes): position
 * (xyz) at 0, normal (xyz) at 3, then the piece's three edge tests (vec4 each) at 6, 10, 14,
 * the same on all three vertices of a piece (a flat varying takes the provoking vertex's).
 */
export const PIECE_VERTEX_LAYOUT = { floats: 18, position: 0, normal: 3, edge0: 6, edge1: 10, edge2: 14 } as const;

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
