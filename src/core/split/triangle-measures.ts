// Per-triangle measures shared by the close-layer split (close-layers.ts), its order check
// (close-order-check.ts) and the risk test (order-risk.ts). Float64 results from float32
// positions: the tests compare them with bounds, never with each other's rounding.

/** |(x, y, z)| without Math.hypot, which V8 runs several times slower (it guards overflow we cannot have here). */
export function len3(x: number, y: number, z: number): number {
  return Math.sqrt(x * x + y * y + z * z);
}

/** Longest edge of every triangle. */
export function longestEdgeLengths(p: Float32Array, ix: Uint32Array): Float64Array {
  const n = ix.length / 3;
  const out = new Float64Array(n);
  for (let t = 0; t < n; t++) {
    let m = 0;
    for (let k = 0; k < 3; k++) {
      const a = ix[t * 3 + k] * 3, b = ix[t * 3 + (k + 1) % 3] * 3;
      m = Math.max(m, len3(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]));
    }
    out[t] = m;
  }
  return out;
}

/** Unit face normals, 3 per triangle (zero for a degenerate triangle, which then faces nothing). */
export function faceNormals(p: Float32Array, ix: Uint32Array): Float64Array {
  const n = ix.length / 3;
  const out = new Float64Array(n * 3);
  for (let t = 0; t < n; t++) {
    const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
    const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
    const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const l = len3(nx, ny, nz);
    if (l > 0) { out[t * 3] = nx / l; out[t * 3 + 1] = ny / l; out[t * 3 + 2] = nz / l; }
  }
  return out;
}

/** Whether triangles t and u share a corner position (`canon`: each vertex's welded position id). */
export function sharesCorner(canon: Uint32Array, ix: Uint32Array, t: number, u: number): boolean {
  for (let i = 0; i < 3; i++) {
    const a = canon[ix[t * 3 + i]];
    if (a === canon[ix[u * 3]] || a === canon[ix[u * 3 + 1]] || a === canon[ix[u * 3 + 2]]) return true;
  }
  return false;
}

/**
 * Each triangle's L1 radius about its centroid (the largest |v - c|_1 over its corners): the
 * key s·c of any point of the triangle is within it of the centroid's, for every sign vector s.
 */
export function l1Radii(p: Float32Array, ix: Uint32Array, c: Float32Array): Float64Array {
  const n = ix.length / 3;
  const out = new Float64Array(n);
  for (let t = 0; t < n; t++) {
    let r = 0;
    for (let k = 0; k < 3; k++) {
      const v = ix[t * 3 + k] * 3;
      r = Math.max(r, Math.abs(p[v] - c[t * 3]) + Math.abs(p[v + 1] - c[t * 3 + 1]) + Math.abs(p[v + 2] - c[t * 3 + 2]));
    }
    out[t] = r;
  }
  return out;
}
