import type { SceneTree } from './build';
import { scenePieceLayout, type ScenePieceLayout } from './pieces';
import { PIECE_CLIP_FLOATS } from '../split/piece-clip';
import { pieceEdgeScales } from '../split/piece-edge-scales';

// The scene's vertex buffers, as every backend uploads them (octosort/webgl's SceneDrawer and
// octosort/webgpu's scope=scene draw the same bytes): sceneVertexData for the cut scene drawn
// as it is (raster=retess), scenePieceVertexData for the piece stream (raster=neutral). Both
// start with the same 10 floats, so a shader reads model position, model normal, world
// position and object id at the same offsets in either.

/**
 * The scene's vertex data interleaved as SceneDrawer's documentation suggests, 10 floats per
 * vertex: model-space position (3), model-space normal (3), world position (3), object id (1,
 * exact as a float up to 2^24). Stride 40 bytes.
 */
export function sceneVertexData(tree: SceneTree): Float32Array {
  const n = tree.vertexCount;
  const out = new Float32Array(n * SCENE_VERTEX_FLOATS);
  for (let v = 0; v < n; v++) {
    const o = v * SCENE_VERTEX_FLOATS;
    for (let i = 0; i < 3; i++) {
      out[o + i] = tree.modelPositions[v * 3 + i];
      out[o + 3 + i] = tree.normals[v * 3 + i];
      out[o + 6 + i] = tree.positions[v * 3 + i];
    }
    out[o + 9] = tree.objectIds[v];
  }
  return out;
}

/** Floats per vertex of sceneVertexData. */
export const SCENE_VERTEX_FLOATS = 10;

/**
 * Interleaved layout of scenePieceVertexData, in floats per vertex (22 floats, 88 bytes; a cut
 * piece owns 3 vertices, 264 bytes): model position at 0, model normal at 3, world position at
 * 6, object id at 9 (as sceneVertexData), then the piece's edge tests (vec4 each) at 10, 14, 18,
 * the same on the 3 vertices of a piece ("always keep" on a shared vertex).
 */
export const SCENE_PIECE_VERTEX_LAYOUT = { floats: 22, position: 0, normal: 3, world: 6, object: 9, edge0: 10, edge1: 14, edge2: 18 } as const;

/** Edge test that keeps every fragment (a side of the source: the rasteriser decides). */
const ALWAYS = [0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1];

/**
 * The piece stream of a scene tree (SCENE_PIECE_VERTEX_LAYOUT, ordered as core's
 * ScenePieceLayout, which SceneDrawer's index data with raster 'neutral' uses too): cut piece p
 * as vertices 3p..3p+2, the corners A, B, C of its source (SceneTree.original), so
 * gl_VertexID mod 3 is the corner, as the piece chunk expects; then the shared vertices of the
 * triangles that are their source whole. The normals are the objects' own (not renormalised),
 * so a fragment is shaded exactly as when its object is drawn alone.
 */
export function scenePieceVertexData(tree: SceneTree, layout: ScenePieceLayout = scenePieceLayout(tree)): Float32Array {
  const L = SCENE_PIECE_VERTEX_LAYOUT, F = L.floats;
  const o = tree.original;
  const out = new Float32Array(layout.vertexCount * F);
  const put = (w: number, v: number, edges: ArrayLike<number>): void => {
    for (let i = 0; i < 3; i++) {
      out[w + L.position + i] = o.modelPositions[v * 3 + i];
      out[w + L.normal + i] = o.normals[v * 3 + i];
      out[w + L.world + i] = o.positions[v * 3 + i];
    }
    out[w + L.object] = o.objectIds[v];
    out.set(edges, w + L.edge0);
  };
  for (let t = 0; t < tree.triangleCount; t++) {
    const p = layout.piece[t];
    if (p < 0) continue;
    const edges = layout.planes.subarray(t * PIECE_CLIP_FLOATS, (t + 1) * PIECE_CLIP_FLOATS);
    for (let k = 0; k < 3; k++) put((3 * p + k) * F, o.indices[tree.source[t] * 3 + k], edges);
  }
  for (let v = 0; v < layout.shared.length; v++) if (layout.shared[v] >= 0) put(layout.shared[v] * F, v, ALWAYS);
  return out;
}

/**
 * For option pieceClip (octosort/webgl's SceneDrawer `pieceClip`, octosort/webgpu's
 * scope=scene): a second vertex buffer beside scenePieceVertexData's, 3 floats per stream vertex (the same stream order; bind it at location 7 of scene.vert's layout, or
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
