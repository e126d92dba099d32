import type { SceneTree } from '../core/scene-tree/build';
import { scenePieceClipPlanes } from '../core/scene-tree/pieces';
import { PIECE_CLIP_FLOATS } from '../core/split/piece-clip';

// Raster-neutral drawing of a scene tree with octosort/webgl (the GPU half of
// core/scene-tree/pieces.ts): the vertex buffer an app uploads for a SceneDrawer made with
// `raster: 'neutral'`. Each tree triangle (a piece) is its source triangle's three corners,
// with the scene's per-vertex data (model position and normal for the shading, world position
// for the octant clip planes, object id) and the piece's three edge tests. The app's program
// adds the piece chunks (OCTOSORT_PIECE_VERTEX_CHUNK: `octosortPieceVertex(e0, e1, e2)`,
// OCTOSORT_PIECE_FRAGMENT_CHUNK: discard where `octosortPieceKeepsFragment()` is false).

/**
 * Interleaved layout of scenePieceVertexData, in floats per vertex (22 floats, 88 bytes;
 * 264 bytes per piece): model position at 0, model normal at 3, world position at 6, object
 * id at 9 (as sceneVertexData), then the piece's edge tests (vec4 each) at 10, 14, 18, the
 * same on the 3 vertices of a piece.
 */
export const SCENE_PIECE_VERTEX_LAYOUT = { floats: 22, position: 0, normal: 3, world: 6, object: 9, edge0: 10, edge1: 14, edge2: 18 } as const;

/**
 * The piece stream of a scene tree (SCENE_PIECE_VERTEX_LAYOUT): vertices 3t..3t+2 are the
 * corners A, B, C of tree triangle t's source (SceneTree.original, SceneTree.source), so
 * gl_VertexID mod 3 is the corner, as the piece chunk expects. The normals are the objects'
 * own (not renormalised), so a fragment is shaded exactly as when its object is drawn alone.
 */
export function scenePieceVertexData(tree: SceneTree): Float32Array {
  const planes = scenePieceClipPlanes(tree);
  const L = SCENE_PIECE_VERTEX_LAYOUT, F = L.floats;
  const o = tree.original;
  const T = tree.triangleCount;
  const out = new Float32Array(T * 3 * F);
  for (let t = 0; t < T; t++) {
    const s = tree.source[t];
    for (let k = 0; k < 3; k++) {
      const v = o.indices[s * 3 + k], w = (t * 3 + k) * F;
      for (let i = 0; i < 3; i++) {
        out[w + L.position + i] = o.modelPositions[v * 3 + i];
        out[w + L.normal + i] = o.normals[v * 3 + i];
        out[w + L.world + i] = o.positions[v * 3 + i];
      }
      out[w + L.object] = o.objectIds[v];
      out.set(planes.subarray(t * PIECE_CLIP_FLOATS, (t + 1) * PIECE_CLIP_FLOATS), w + L.edge0);
    }
  }
  return out;
}
