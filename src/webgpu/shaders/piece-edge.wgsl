// The piece test of WebGPU octosort's raster-neutral drawing (pieceKeeps of
// src/core/split/piece-clip.ts), shared by the split mesh's pieces (octosort-piece.wgsl) and
// the scene's (octosort-scene.wgsl): r is the fragment's reference coordinates (u, v) in its
// source triangle, each edge a piece's edge test (a, b, c, w).
//
// Keep where a u + b v + c > 0, or = 0 when w = 1 (pieceKeeps' rule). A source-boundary edge
// is (0, 0, 1, 1): always kept, the rasteriser's own coverage decides. The two pieces on
// either side of an internal cut hold the same float32 line with opposite signs (negation is
// exact and rounding symmetric, so they evaluate exactly opposite values at the same (u, v)),
// and only one of them keeps the tie: every fragment of the source is kept by exactly one piece.
fn pieceEdgeKeeps(edge: vec4f, r: vec2f) -> bool {
  let e = edge.x * r.x + edge.y * r.y + edge.z;
  return e > 0.0 || (e == 0.0 && edge.w > 0.5);
}

// Whether the piece with these three edge tests keeps the fragment at (u, v) = r.
fn pieceKeeps(e0: vec4f, e1: vec4f, e2: vec4f, r: vec2f) -> bool {
  return pieceEdgeKeeps(e0, r) && pieceEdgeKeeps(e1, r) && pieceEdgeKeeps(e2, r);
}
