import type { SceneTree } from '../core/scene-tree/build';
import { scenePieceLayout, type ScenePieceLayout } from '../core/scene-tree/pieces';
import { pieceEdgeScales } from '../core/split/piece-edge-scales';

// The vertex data is pure (no GL): core, shared with octosort/webgpu's scope=scene.
export { SCENE_PIECE_VERTEX_LAYOUT, scenePieceVertexData } from '../core/scene-tree/vertex-data';

// Raster-neutral drawing of a scene tree with octosort/webgl (the GPU half of
// core/scene-tree/pieces.ts): the vertex buffer an app uploads for a SceneDrawer made with
// `raster: 'neutral'`. Each tree triangle (a piece) is its source triangle's three corners,
// with the scene's per-vertex data (model position and normal for the shading, world position
// for the octant clip planes, object id) and the piece's three edge tests. The app's program
// adds the piece chunks (OCTOSORT_PIECE_VERTEX_CHUNK: `octosortPieceVertex(e0, e1, e2)`,
// OCTOSORT_PIECE_FRAGMENT_CHUNK: discard where `octosortPieceKeepsFragment()` is false).

/**
 * For SceneDrawer's `pieceClip`: a second vertex buffer beside scenePieceVertexData's, 3 floats
 * per stream vertex (the same stream order; bind it at location 7 of scene.vert's layout, or
 * wherever the app's shader reads it): each edge test's gradient length in world units
 * (core pieceEdgeScales over the uncut scene, world space), which the vertex stage multiplies
 * by the margin to push the clip distances out. 0 on the shared vertices (their tests never
 * clip).
 */
export function scenePieceEdgeScales(tree: SceneTree, layout: ScenePieceLayout = scenePieceLayout(tree)): Float32Array {
  const out = new Float32Array(layout.vertexCount * 3);
  const o = tree.original;
  // Per tree triangle (9 floats: 3 corners x 3 edges), laid out as its piece's 3 vertices.
  const perTriangle = pieceEdgeScales({ positions: o.positions, indices: o.indices }, tree.source, layout.planes);
  for (let t = 0; t < tree.triangleCount; t++) {
    const p = layout.piece[t];
    if (p >= 0) out.set(perTriangle.subarray(t * 9, t * 9 + 9), 9 * p);
  }
  return out;
}
