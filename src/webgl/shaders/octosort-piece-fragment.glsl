// octosort's raster-neutral piece chunk, fragment side (octosort/webgl): include it after the
// precision statements (highp float: the edge tests need float32) and start main() with
//   if (!octosortPieceKeepsFragment()) discard;
// (with the octant ray test of OCTOSORT_FRAGMENT_CHUNK beside it in octant passes).
//
// Edge test layout (core piece-clip.ts, one vec4 per piece edge): keep where
// a u + b v + c > 0, or = 0 when w = 1. A source-boundary edge is (0, 0, 1, 1): always kept,
// the rasteriser's own coverage decides. The two pieces on either side of an internal cut hold
// the same float32 line with opposite signs (negation is exact, rounding is symmetric, so they
// evaluate exactly opposite values at the same (u, v)), and only one of them keeps the tie:
// every fragment of the source is kept by exactly one piece.
in vec2 octosort_vPieceRef;
flat in vec4 octosort_vPieceEdge0;
flat in vec4 octosort_vPieceEdge1;
flat in vec4 octosort_vPieceEdge2;

bool octosortPieceEdgeKeeps(vec4 edge, vec2 ref) {
    float e = edge.x * ref.x + edge.y * ref.y + edge.z;
    return e > 0.0 || (e == 0.0 && edge.w > 0.5);
}

bool octosortPieceKeepsFragment(void) {
    return octosortPieceEdgeKeeps(octosort_vPieceEdge0, octosort_vPieceRef)
        && octosortPieceEdgeKeeps(octosort_vPieceEdge1, octosort_vPieceRef)
        && octosortPieceEdgeKeeps(octosort_vPieceEdge2, octosort_vPieceRef);
}
