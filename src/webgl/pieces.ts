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

// The stream's layout and builder live in core (shared with octosort/webgpu); re-exported here
// as part of octosort/webgl's piece API.
export { interleavePieceVertices, PIECE_VERTEX_LAYOUT } from '../core/split/piece-stream';
