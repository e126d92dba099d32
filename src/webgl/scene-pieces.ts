// Raster-neutral drawing of a scene tree with octosort/webgl (the GPU half of
// core/scene-tree/pieces.ts): the vertex buffer an app uploads for a SceneDrawer made with
// `raster: 'neutral'`. Each tree triangle (a piece) is its source triangle's three corners,
// with the scene's per-vertex data (model position and normal for the shading, world position
// for the octant clip planes, object id) and the piece's three edge tests. The app's program
// adds the piece chunks (OCTOSORT_PIECE_VERTEX_CHUNK: `octosortPieceVertex(e0, e1, e2)`,
// OCTOSORT_PIECE_FRAGMENT_CHUNK: discard where `octosortPieceKeepsFragment()` is false).
//
// The vertex data and pieceClip's edge scales are pure (no GL): core, shared with
// octosort/webgpu's scope=scene.
export { SCENE_PIECE_VERTEX_LAYOUT, scenePieceEdgeScales, scenePieceVertexData } from '../core/scene-tree/vertex-data';
