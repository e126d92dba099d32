import type { Mesh } from '../mesh';

// Option pieceClip's per-piece data, one implementation for the split meshes of scope=object
// (methods/piece-mesh.ts) and the scene's piece stream (webgl/scene-pieces.ts).

/** GPU bytes of pieceEdgeScales per piece: a vec3 of float32 on each of its 3 vertices. */
export const PIECE_EDGE_SCALE_BYTES_PER_PIECE = 3 * 3 * 4;

/**
 * For option pieceClip: per piece vertex (3 per piece, the same value on each), the length
 * of each edge test's gradient in model space, |g| with g in the source's plane, g·(B - A) =
 * a and g·(C - A) = b for the test a u + b v + c. The vertex shader turns the on-screen margin
 * (model units per clip w) into the test's own units with it. 0 for a source-boundary edge
 * (the test (0, 0, 1): never clipped).
 */
export function pieceEdgeScales(original: Pick<Mesh, 'positions' | 'indices'>, source: Uint32Array, planes: Float32Array): Float32Array {
  const p = original.positions, ix = original.indices, out = new Float32Array(source.length * 9);
  for (let q = 0; q < source.length; q++) {
    const t = source[q], A = ix[t * 3] * 3, B = ix[t * 3 + 1] * 3, C = ix[t * 3 + 2] * 3;
    const e1 = [p[B] - p[A], p[B + 1] - p[A + 1], p[B + 2] - p[A + 2]];
    const e2 = [p[C] - p[A], p[C + 1] - p[A + 1], p[C + 2] - p[A + 2]];
    const g11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    const g12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    const g22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    const det = g11 * g22 - g12 * g12;
    for (let i = 0; i < 3; i++) {
      const a = planes[q * 12 + i * 4], b = planes[q * 12 + i * 4 + 1];
      // |g|^2 = (a, b) G^-1 (a, b)^T with G the Gram matrix of (B - A, C - A).
      const s = det > 0 ? Math.sqrt(Math.max(0, (a * a * g22 - 2 * a * b * g12 + b * b * g11) / det)) : 0;
      for (let k = 0; k < 3; k++) out[q * 9 + k * 3 + i] = s;
    }
  }
  return out;
}
